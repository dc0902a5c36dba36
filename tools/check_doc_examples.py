#!/usr/bin/env python3
"""Checks that every fenced block of README.md and docs/*.md is backed by a test.

Each block is preceded by one marker line saying how:
  <!-- example: PATH -->   the block appears verbatim (line for line, after the block's own
                           common indentation is removed) in PATH, a file the build compiles and a
                           test runs (or the scenario / CMake file the tests read)
  <!-- tested: PATH -->    PATH, a test script, takes the block from the page and runs it
  <!-- run -->, <!-- commands -->, <!-- config: KIND -->, <!-- output: COMMAND -->,
  <!-- illustration -->    tests/docs/run_doc_blocks.py runs, checks or validates it (see there)
A ```cpp or ```python block must be an `example` or `tested` one: every code example on the
pages is code a test runs. README.md links every page of docs/ and names every tutorial; a file a page names exists. Exit 1 naming each block that drifted or is not backed, or when no
block is marked.
"""
import argparse
import pathlib
import re
import sys
import textwrap

MARK = re.compile(r"^<!-- example: (\S+) -->\s*$")
OTHER = re.compile(r"^<!-- (tested: \S+|run|commands|config: (agent|perception)|output: .+|illustration) -->\s*$")
CODE = re.compile(r"^```\s*(cpp|c\+\+|python|py)\s*$")


ROOT = pathlib.Path(".")
PATH_REF = re.compile(r"(?<![\w/.$-])(?:tests|examples|src|include|tools|cmake|bindings|docs)/[A-Za-z0-9_./*{},-]+")


def blocks(doc):
    lines = doc.read_text(encoding="utf-8").splitlines()
    i = 0
    while i < len(lines):
        m = MARK.match(lines[i])
        if not m:
            i += 1
            continue
        j = i + 1
        if j >= len(lines) or not lines[j].startswith("```"):
            yield m.group(1), i + 1, None
            i = j
            continue
        k = j + 1
        while k < len(lines) and not lines[k].startswith("```"):
            k += 1
        yield m.group(1), i + 1, lines[j + 1:k]
        i = k + 1


def unmarked_blocks(doc):
    """(line, problem) of blocks without a marker, or whose marker does not fit the block."""
    lines = doc.read_text(encoding="utf-8").splitlines()
    i, out = 0, []
    while i < len(lines):
        if lines[i].startswith("```"):
            prev = lines[i - 1] if i > 0 else ""
            other = OTHER.match(prev)
            if CODE.match(lines[i]) and not MARK.match(prev) and not (other and other.group(1).startswith("tested:")):
                out.append((i + 1, "a code example no test runs (take it from a tutorial or test and mark it "
                                   "`<!-- example: PATH -->`)"))
            elif not MARK.match(prev) and not other:
                out.append((i + 1, "a block without a marker (example, tested, run, commands, config, output or "
                                   "illustration; see tools/check_doc_examples.py)"))
            elif other and other.group(1).startswith("tested:"):
                path = other.group(1).split(": ", 1)[1]
                if not (doc.parent / path).is_file() and not (ROOT / path).is_file():
                    out.append((i + 1, f"{path} does not exist"))
            j = i + 1
            while j < len(lines) and not lines[j].startswith("```"):
                j += 1
            i = j + 1
        else:
            i += 1
    return out


def appears_in(body, lines):
    want = textwrap.dedent("\n".join(body))
    n = len(body)
    return any(textwrap.dedent("\n".join(lines[i:i + n])) == want for i in range(len(lines) - n + 1))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--root", required=True)
    args = ap.parse_args()
    global ROOT
    root = ROOT = pathlib.Path(args.root)
    problems, checked = [], 0
    for doc in [root / "README.md"] + sorted((root / "docs").glob("*.md")):
        for line, problem in unmarked_blocks(doc):
            problems.append(f"{doc.relative_to(root)}:{line}: {problem}")
        for path, line, body in blocks(doc):
            where = f"{doc.relative_to(root)}:{line}"
            if body is None:
                problems.append(f"{where}: the example marker is not followed by a ``` block")
                continue
            src = root / path
            if not src.is_file():
                problems.append(f"{where}: {path} does not exist")
                continue
            if not appears_in(body, src.read_text(encoding="utf-8").splitlines()):
                problems.append(f"{where}: the block is not in {path} verbatim (copy it from the file)")
                continue
            checked += 1
    # Files the pages name are there (not a build output, another tree's file or a placeholder).
    for doc in [root / "README.md"] + sorted((root / "docs").glob("*.md")):
        text = doc.read_text(encoding="utf-8")
        for m in PATH_REF.finditer(text):
            path = m.group(0).rstrip(".,:;)")
            if re.search(r"[*{}]|(?<![a-z])[A-Z]{2,}(?![a-z])", path) or (root / path).exists():
                continue
            line = text.count("\n", 0, m.start()) + 1
            problems.append(f"{doc.relative_to(root)}:{line}: names {path}, which does not exist")
    # A newcomer starts at README.md: every page is linked from there.
    readme = (root / "README.md").read_text(encoding="utf-8")
    for doc in sorted((root / "docs").glob("*.md")):
        if f"]({doc.relative_to(root)})" not in readme:
            problems.append(f"README.md does not link {doc.relative_to(root)} (add it to its Documentation list)")
    for t in sorted((root / "examples" / "tutorials").glob("t[0-9][0-9]_*.cpp")):
        if not re.search(r"\b" + t.name[:3] + r"\b", readme):
            problems.append(f"README.md does not name the tutorial {t.name} (add it to its Documentation list)")
    if checked == 0 and not problems:
        problems.append("no docs/*.md block is marked `<!-- example: PATH -->`; nothing was checked")
    for p in problems:
        print(p, file=sys.stderr)
    print(f"{checked} doc examples match their files")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
