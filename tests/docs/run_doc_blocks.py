#!/usr/bin/env python3
"""Runs or validates the non-code blocks of README.md and docs/*.md, by their marker line.

tools/check_doc_examples.py makes sure every fenced block carries one marker; this runs what the
markers promise, against the built program (--bin) and the built Python module (PYTHONPATH):

  <!-- run -->             sh: every line runs (`./droidlet CMD` is the built program, `./droidlet
                           python` the module's interpreter, `./droidlet fuzz --list` the launcher)
                           and must exit 0
  <!-- commands -->        sh: commands a test cannot run (they build, run the whole suite or run
                           for minutes): each command must exist and every flag it passes must be
                           in that command's usage (`droidlet CMD --help`, the launcher's usage);
                           a `ninja -C build TARGET` target must exist, a `ctest -R RE` must match
  <!-- config: agent -->   json: Agent::from_json builds an agent from it (droidlet.Agent)
  <!-- config: perception --> json: an entry of a config's `perception` list, built the same way
  <!-- output: COMMAND --> the block's lines are in what COMMAND prints (`droidlet` = --bin)
  <!-- illustration -->    not a command: a drawing or a sample of messages; nothing to run

Exit 1 naming each block (page:line) that failed and why.
"""
import argparse
import json
import os
import pathlib
import re
import shlex
import subprocess
import sys

MARK = re.compile(r"^<!-- (run|commands|config: \w+|output: .+|illustration) -->\s*$")
LAUNCHER_ONLY = {"test", "fuzz", "python", "format"}


def blocks(page):
    lines = page.read_text(encoding="utf-8").splitlines()
    i = 0
    while i < len(lines):
        if lines[i].startswith("```"):
            j = i + 1
            while j < len(lines) and not lines[j].startswith("```"):
                j += 1
            m = MARK.match(lines[i - 1]) if i > 0 else None
            if m:
                yield m.group(1), i + 1, lines[i + 1:j]
            i = j + 1
        else:
            i += 1


class Runner:
    def __init__(self, root, binary, build):
        self.root, self.bin, self.build = root, binary, build
        self.helps = {}

    def run(self, argv, timeout=300, cwd=None):
        # ../shared (beside the checkout, as the pages say) is $DROIDLET_SHARED_DIR when that is set.
        shared = os.environ.get("DROIDLET_SHARED_DIR")
        if shared:
            argv = [shared + a[len("../shared"):] if a.startswith("../shared/") else a for a in argv]
        p = subprocess.run(argv, cwd=cwd or self.root, capture_output=True, text=True, timeout=timeout,
                           stdin=subprocess.DEVNULL)
        return p.returncode, p.stdout + p.stderr

    def program(self, words):
        """A documented `./droidlet ...` command line as the argv that runs it here."""
        if words[:1] != ["./droidlet"]:
            return words
        if words[1:2] == ["python"]:
            return [sys.executable] + words[2:]
        if words[1:2] and words[1] in LAUNCHER_ONLY:
            return ["bash", str(self.root / "droidlet")] + words[1:]
        return [self.bin] + words[1:]

    def usage(self, words):
        """The usage text a `./droidlet CMD [SUB]` line is checked against."""
        cmd = words[1] if len(words) > 1 else "help"
        if cmd in LAUNCHER_ONLY:
            key = ("launcher", cmd)
            if key not in self.helps:
                text = "\n".join(l for l in (self.root / "droidlet").read_text().splitlines() if l.startswith("#   ./droidlet"))
                if cmd == "fuzz":
                    text += "\n" + self.run(["bash", str(self.root / "droidlet"), "fuzz", "--help"])[1]
                    text += "\n" + self.run(["bash", str(self.root / "droidlet"), "fuzz", "--list"])[1]
                self.helps[key] = text
            return self.helps[key]
        sub = [cmd]
        if cmd in ("bench", "zoo", "nlu") and len(words) > 2 and not words[2].startswith("-"):
            sub.append(words[2])
        key = tuple(sub)
        if key not in self.helps:
            rc, out = self.run([self.bin] + sub + ["--help"], timeout=60)
            self.helps[key] = out if rc == 0 else ""
        return self.helps[key]

    def line(self, text):
        """The command of one line: the comment after `  #` dropped; None for a blank line."""
        text = re.sub(r"\s+#\s.*$", "", text).strip()
        return shlex.split(text) if text else None

    def check_run(self, body):
        problems = []
        for text in body:
            words = self.line(text)
            if not words:
                continue
            env_cwd = None
            if words[:2] == ["cd", "build"] and "&&" in words:
                env_cwd, words = self.build, words[words.index("&&") + 1:]
            rc, out = self.run(self.program(words), cwd=env_cwd)
            if rc != 0:
                problems.append(f"`{text.strip()}` exited {rc}: {out[-600:]}")
        return problems

    def check_commands(self, body):
        problems = []
        joined = []  # an indented line goes on with the command above it
        for text in body:
            text = re.sub(r"(^|\s)#\s.*$", "", text)
            if text[:1].isspace() and joined:
                joined[-1] += " " + text.strip()
            else:
                joined.append(text)
        for text in joined:
            words = self.line(text)
            if not words:
                continue
            if words[:2] == ["cd", "build"] and "&&" in words:
                words = words[words.index("&&") + 1:]
            if words[0] == "droidlet":
                words[0] = "./droidlet"
            if words[0] == "./droidlet":
                # Usage notation: [--flag X], --a|--b, --backend sim|minetest]
                words = words[:2] + [p for w in words[2:] for p in w.strip("[]").split("|")]
                usage = self.usage(words)
                if not usage:
                    problems.append(f"`{text.strip()}`: `droidlet {words[1]} --help` printed no usage")
                    continue
                if words[1] in LAUNCHER_ONLY and f"./droidlet {words[1]}" not in usage:
                    problems.append(f"`{text.strip()}`: the launcher has no command '{words[1]}'")
                for w in words[2:]:
                    flag = w.split("=")[0]
                    if flag.startswith("--") and not re.search(re.escape(flag) + r"\b", usage):
                        problems.append(f"`{text.strip()}`: {flag} is not in the usage of droidlet {words[1]}")
                if words[1] == "fuzz" and len(words) > 2 and not words[2].startswith("-") and \
                        not re.search(r"^" + re.escape(words[2]) + r"$", usage, re.M):
                    problems.append(f"`{text.strip()}`: no fuzz harness '{words[2]}'")
                if words[1] == "test" and "--sanitize" in words:
                    kind = words[words.index("--sanitize") + 1]
                    if kind not in ("address,undefined", "thread"):
                        problems.append(f"`{text.strip()}`: --sanitize takes address,undefined or thread")
            elif words[:2] == ["ninja", "-C"]:
                rc, out = self.run(["ninja", "-C", str(self.build), "-t", "query", words[3]], timeout=60)
                if rc != 0:
                    problems.append(f"`{text.strip()}`: no ninja target {words[3]}: {out[-300:]}")
            elif words[0] == "ctest" and "-R" in words:
                rc, out = self.run(["ctest", "-N", "-R", words[words.index("-R") + 1]], cwd=self.build, timeout=60)
                if rc != 0 or not re.search(r"Total Tests: [1-9]", out):
                    problems.append(f"`{text.strip()}`: ctest -R matches no test")
            elif words[:2] == ["cmake", "--install"]:
                # What it installs is the install tests' business ("install: ..."); here: it has rules.
                if not (self.build / "cmake_install.cmake").is_file():
                    problems.append(f"`{text.strip()}`: the build has no install rules (cmake_install.cmake)")
            else:
                problems.append(f"`{text.strip()}`: no rule to check this command")
        return problems

    def check_config(self, kind, body):
        try:
            config = json.loads("\n".join(body))
        except ValueError as e:
            return [f"not JSON: {e}"]
        if kind == "perception":
            config = {"perception": [config]}
        elif kind != "agent":
            return [f"unknown config kind '{kind}'"]
        try:
            import droidlet
        except ImportError as e:
            return [f"the droidlet Python module does not import ({e}): build droidlet_python, set PYTHONPATH"]
        try:
            droidlet.Agent(config)
        except Exception as e:  # the reader's own error, with its JSON path
            return [f"Agent::from_json rejects it: {type(e).__name__}: {e}"]
        return []

    def check_output(self, command, body):
        words = shlex.split(command)
        argv = [self.bin] + words[1:] if words[0] == "droidlet" else words
        rc, out = self.run(argv)
        if rc != 0:
            return [f"`{command}` exited {rc}: {out[-400:]}"]
        have = [l.rstrip() for l in out.splitlines()]
        want = [l.rstrip() for l in body]
        n = len(want)
        if not any(have[i:i + n] == want for i in range(len(have) - n + 1)):
            return [f"the block is not what `{command}` prints now:\n{out[-1500:]}"]
        return []


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--root", required=True)
    ap.add_argument("--bin", required=True, help="the built droidlet program")
    ap.add_argument("--build", required=True, help="the build directory")
    args = ap.parse_args()
    root = pathlib.Path(args.root)
    r = Runner(root, args.bin, pathlib.Path(args.build))
    pages = [root / "README.md"] + sorted((root / "docs").glob("*.md"))
    problems, counts = [], {}
    for page in pages:
        for mark, line, body in blocks(page):
            kind = mark.split(":")[0]
            counts[kind] = counts.get(kind, 0) + 1
            if kind == "run":
                found = r.check_run(body)
            elif kind == "commands":
                found = r.check_commands(body)
            elif kind == "config":
                found = r.check_config(mark.split(": ", 1)[1], body)
            elif kind == "output":
                found = r.check_output(mark.split(": ", 1)[1], body)
            else:
                found = []
            problems += [f"{page.relative_to(root)}:{line}: {p}" for p in found]
    for p in problems:
        print(p, file=sys.stderr)
    print("doc blocks: " + ", ".join(f"{n} {k}" for k, n in sorted(counts.items())))
    if not counts.get("run") and not counts.get("commands"):
        problems.append("no block is marked; nothing was run")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
