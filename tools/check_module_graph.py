#!/usr/bin/env python3
"""Checks that libdroidlet's modules depend on each other the way docs/architecture.md says.

Reads every `#include "droidlet/<module>/..."` line (and the private `#include "<module>/..."`
form of src/) under include/ and src/, where a module is a folder, builds the module graph and
fails (exit 1, one line per problem) on:
  - a cycle between modules;
  - core including any other module;
  - an interface module (memory, perception, lowlevel) including a body (sim, transport, minetest)
    or an assembly module (runtime, agents, scenario, dashboard, cli, testing);
  - an include that points up the layers (LAYERS below, the order of DESIGN.md);
  - a module that is not in LAYERS (add it there, at the layer its includes allow).
It writes the graph as DOT (--dot FILE) and prints it as text (one "module -> deps" line each).

    tools/check_module_graph.py [--root DIR] [--dot FILE] [--quiet] [--self-test]
"""
import argparse
import os
import re
import sys

# Lower layers never include higher ones; modules of one layer may include each other (no cycles).
LAYERS = {
    "core": 0,
    "geometry": 1, "memory": 1, "dsl": 1,
    "nlu": 2, "task": 2, "dialogue": 2, "interpreter": 2, "perception": 2, "lowlevel": 2,
    "sim": 3, "transport": 3, "minetest": 3,
    "runtime": 4,
    "agents": 5, "scenario": 5, "dashboard": 5, "cli": 5, "testing": 5,
}
INTERFACES = {"memory", "perception", "lowlevel"}
BODIES = {"sim", "transport", "minetest"}
ASSEMBLY = {"runtime", "agents", "scenario", "dashboard", "cli", "testing"}

INCLUDE = re.compile(r'^\s*#\s*include\s*"([^"]+)"')


def source_files(root):
    for top in ("include", "src"):
        base = os.path.join(root, top)
        for dirpath, _, names in os.walk(base):
            for n in sorted(names):
                if n.endswith((".hpp", ".cpp", ".h", ".ipp")):
                    yield os.path.join(dirpath, n)


def module_of(root, path):
    rel = os.path.relpath(path, root).split(os.sep)
    if rel[0] == "include":  # include/droidlet/<module>/...; include/droidlet/x.hpp is the umbrella
        return rel[2] if len(rel) > 3 else None
    return rel[1] if len(rel) > 2 else None


def build_graph(root):
    """{module: {dep: [(file, line number, include text)]}} and the set of modules."""
    modules = set()
    for top in ("include/droidlet", "src"):
        d = os.path.join(root, top)
        if os.path.isdir(d):
            modules |= {m for m in os.listdir(d) if os.path.isdir(os.path.join(d, m))}
    graph = {m: {} for m in modules}
    for path in source_files(root):
        mod = module_of(root, path)
        if mod is None:
            continue
        with open(path, encoding="utf-8", errors="replace") as f:
            for lineno, line in enumerate(f, 1):
                m = INCLUDE.match(line)
                if not m:
                    continue
                parts = m.group(1).split("/")
                if parts[0] == "droidlet" and len(parts) > 2:
                    dep = parts[1]
                elif len(parts) > 1 and parts[0] in modules and os.path.exists(os.path.join(root, "src", m.group(1))):
                    dep = parts[0]  # a private header of src/<module>/
                else:
                    continue
                if dep != mod:
                    graph[mod].setdefault(dep, []).append((os.path.relpath(path, root), lineno, m.group(1)))
    return modules, graph


def find_cycles(graph):
    """Every elementary cycle found by depth-first search, each once (as a list of modules)."""
    cycles, seen = [], set()
    colour = {}

    def dfs(node, stack):
        colour[node] = 1
        stack.append(node)
        for dep in sorted(graph.get(node, {})):
            if colour.get(dep) == 1:
                cyc = stack[stack.index(dep):]
                key = frozenset(cyc)
                if key not in seen:
                    seen.add(key)
                    cycles.append(cyc + [dep])
            elif colour.get(dep) is None:
                dfs(dep, stack)
        stack.pop()
        colour[node] = 2

    for n in sorted(graph):
        if colour.get(n) is None:
            dfs(n, [])
    return cycles


def check(modules, graph):
    problems = []

    def where(mod, dep):
        f, line, text = graph[mod][dep][0]
        more = len(graph[mod][dep]) - 1
        return f"{f}:{line} includes \"{text}\"" + (f" (and {more} more)" if more else "")

    for mod in sorted(modules - set(LAYERS)):
        problems.append(f"module '{mod}' is not in LAYERS of tools/check_module_graph.py: add it at the "
                        f"layer its includes allow (it includes: {', '.join(sorted(graph[mod])) or 'nothing'})")
    for cyc in find_cycles(graph):
        problems.append("cycle: " + " -> ".join(cyc) + "; " + where(cyc[0], cyc[1]))
    for mod in sorted(graph):
        for dep in sorted(graph[mod]):
            if mod == "core":
                problems.append(f"core includes module '{dep}' (core includes no other module): {where(mod, dep)}")
            elif mod in INTERFACES and dep in BODIES | ASSEMBLY:
                kind = "a body module" if dep in BODIES else "an assembly module"
                problems.append(f"interface module '{mod}' includes {kind} '{dep}': {where(mod, dep)}")
            elif mod in LAYERS and dep in LAYERS and LAYERS[dep] > LAYERS[mod]:
                problems.append(f"'{mod}' (layer {LAYERS[mod]}) includes '{dep}' (layer {LAYERS[dep]}), "
                                f"which sits above it: {where(mod, dep)}")
    return problems


def to_dot(modules, graph):
    lines = ["digraph droidlet_modules {", "  rankdir=BT;", "  node [shape=box];"]
    by_layer = {}
    for m in sorted(modules):
        by_layer.setdefault(LAYERS.get(m, 99), []).append(m)
    for layer, mods in sorted(by_layer.items()):
        lines.append("  { rank=same; " + " ".join(f'"{m}";' for m in mods) + " }")
    for m in sorted(graph):
        for d in sorted(graph[m]):
            lines.append(f'  "{m}" -> "{d}";')
    lines.append("}")
    return "\n".join(lines) + "\n"


def to_text(modules, graph):
    out = []
    for layer in sorted({LAYERS.get(m, 99) for m in modules}):
        for m in sorted(x for x in modules if LAYERS.get(x, 99) == layer):
            deps = sorted(graph[m], key=lambda d: (LAYERS.get(d, 99), d))
            out.append(f"{m:<12} -> {' '.join(deps) if deps else '(nothing)'}")
    return "\n".join(out) + "\n"


def self_test():
    """Builds small trees that break each rule and checks that each is reported."""
    import tempfile

    cases = {
        "cycle: dialogue -> task -> dialogue": {"src/task/a.cpp": "dialogue/x.hpp", "src/dialogue/x.hpp": "",
                                            "include/droidlet/dialogue/b.hpp": "droidlet/task/t.hpp",
                                            "include/droidlet/task/t.hpp": ""},
        "core includes module 'memory'": {"src/core/a.cpp": "droidlet/memory/m.hpp", "include/droidlet/memory/m.hpp": ""},
        "interface module 'perception' includes a body module 'sim'": {
            "src/perception/a.cpp": "droidlet/sim/w.hpp", "include/droidlet/sim/w.hpp": ""},
        "interface module 'lowlevel' includes an assembly module 'runtime'": {
            "include/droidlet/lowlevel/a.hpp": "droidlet/runtime/agent.hpp", "include/droidlet/runtime/agent.hpp": ""},
        "'geometry' (layer 1) includes 'task' (layer 2)": {
            "src/geometry/a.cpp": "droidlet/task/t.hpp", "include/droidlet/task/t.hpp": ""},
        "module 'gadgets' is not in LAYERS": {"src/gadgets/a.cpp": "droidlet/core/c.hpp", "include/droidlet/core/c.hpp": ""},
    }
    failed = 0
    for expect, files in cases.items():
        with tempfile.TemporaryDirectory() as root:
            os.makedirs(os.path.join(root, "include", "droidlet"))
            for rel, inc in files.items():
                path = os.path.join(root, rel)
                os.makedirs(os.path.dirname(path), exist_ok=True)
                with open(path, "w") as f:
                    f.write(f'#include "{inc}"\n' if inc else "// empty\n")
            problems = check(*build_graph(root))
            if not any(expect in p for p in problems):
                failed += 1
                print(f"self-test FAIL: expected a problem containing {expect!r}, got {problems}")
    # A clean tree has no problems.
    with tempfile.TemporaryDirectory() as root:
        for rel, inc in {"src/memory/a.cpp": "droidlet/core/c.hpp", "include/droidlet/core/c.hpp": ""}.items():
            path = os.path.join(root, rel)
            os.makedirs(os.path.dirname(path), exist_ok=True)
            with open(path, "w") as f:
                f.write(f'#include "{inc}"\n' if inc else "")
        problems = check(*build_graph(root))
        if problems:
            failed += 1
            print(f"self-test FAIL: a clean tree reported {problems}")
    print(f"self-test: {len(cases) + 1 - failed} of {len(cases) + 1} cases as expected")
    return 1 if failed else 0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--root", default=os.path.dirname(os.path.dirname(os.path.abspath(__file__))),
                    help="the checkout (default: this script's parent folder)")
    ap.add_argument("--dot", help="write the module graph as DOT to this file")
    ap.add_argument("--quiet", action="store_true", help="print only the problems")
    ap.add_argument("--self-test", action="store_true", help="check that every rule fires on a tree that breaks it")
    args = ap.parse_args()
    if args.self_test:
        return self_test()
    if not os.path.isdir(os.path.join(args.root, "include", "droidlet")):
        print(f"error: {args.root} has no include/droidlet: pass the checkout with --root", file=sys.stderr)
        return 2
    modules, graph = build_graph(args.root)
    if args.dot:
        with open(args.dot, "w") as f:
            f.write(to_dot(modules, graph))
    if not args.quiet:
        sys.stdout.write(to_text(modules, graph))
    problems = check(modules, graph)
    for p in problems:
        print("FAIL: " + p)
    edges = sum(len(d) for d in graph.values())
    print(f"module graph: {len(modules)} modules, {edges} edges, {len(problems)} problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
