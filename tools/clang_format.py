#!/usr/bin/env python3
"""clang-format for every tracked .cpp/.hpp file of the checkout (style: .clang-format).

    tools/clang_format.py --check   list the files clang-format would change; exit 1 if any that
                                    is not in tools/clang_format_pending.txt (or if a listed file
                                    is already clean: take it off the list)
    tools/clang_format.py           format them in place (what `./droidlet format` runs)

The files are the ones git tracks (outside a git checkout: every .cpp/.hpp under include/, src/,
tests/, examples/ and bindings/). CLANG_FORMAT names the program (default: clang-format, then
clang-format-14).
"""
import argparse
import os
import shutil
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TOPS = ("include", "src", "tests", "examples", "bindings")


def tracked_files(root):
    try:
        out = subprocess.run(["git", "-C", root, "ls-files", "-z", "--", "*.cpp", "*.hpp"],
                             check=True, capture_output=True).stdout.decode()
        files = [f for f in out.split("\0") if f]
        if files:
            return sorted(files)
    except (OSError, subprocess.CalledProcessError):
        pass
    files = []
    for top in TOPS:
        for dirpath, dirnames, names in os.walk(os.path.join(root, top)):
            dirnames[:] = [d for d in dirnames if d != "node_modules"]
            files += [os.path.relpath(os.path.join(dirpath, n), root) for n in names if n.endswith((".cpp", ".hpp"))]
    return sorted(files)


def read_pending(root):
    path = os.path.join(root, "tools", "clang_format_pending.txt")
    if not os.path.exists(path):
        return set()
    with open(path) as f:
        return {line.strip() for line in f if line.strip() and not line.startswith("#")}


def find_clang_format():
    for name in filter(None, [os.environ.get("CLANG_FORMAT"), "clang-format", "clang-format-14"]):
        path = shutil.which(name)
        if path:
            return path
    return None


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0], epilog=__doc__.split("\n\n", 1)[1],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--check", action="store_true", help="only report files that are not formatted")
    ap.add_argument("--root", default=ROOT, help="the checkout (default: this script's parent folder)")
    args = ap.parse_args()
    exe = find_clang_format()
    if not exe:
        print("error: clang-format not found: install the Debian package clang-format "
              "(./droidlet installs it) or set CLANG_FORMAT", file=sys.stderr)
        return 2
    if not os.path.exists(os.path.join(args.root, ".clang-format")):
        print(f"error: {args.root} has no .clang-format", file=sys.stderr)
        return 2
    files = tracked_files(args.root)
    files = [f for f in files if os.path.exists(os.path.join(args.root, f))]
    version = subprocess.run([exe, "--version"], capture_output=True, text=True).stdout.strip()
    if not args.check:
        for i in range(0, len(files), 50):
            subprocess.run([exe, "-i", "--style=file", *files[i:i + 50]], cwd=args.root, check=True)
        print(f"formatted {len(files)} files ({version})")
        return 0
    counts = {}
    for i in range(0, len(files), 50):
        batch = files[i:i + 50]
        r = subprocess.run([exe, "--style=file", "--dry-run", *batch], cwd=args.root,
                           capture_output=True, text=True)
        # Each place is reported as "<file>:<line>:<col>: warning: code should be clang-formatted".
        for line in r.stderr.splitlines():
            if "code should be clang-formatted" in line:
                f = line.split(":", 1)[0]
                counts[f] = counts.get(f, 0) + 1
        if r.returncode != 0:
            print(r.stderr, file=sys.stderr)
            return 2
    unclean = sorted(counts.items())
    pending = read_pending(args.root)
    failed = False
    for f, n in unclean:
        if f not in pending:
            print(f"not clang-format clean: {f} ({n} places)")
            failed = True
    for f in sorted(pending):
        if f in files and f not in counts:
            print(f"clean, but still listed as pending: {f} (take it off tools/clang_format_pending.txt)")
            failed = True
    waiting = sum(1 for f, _ in unclean if f in pending)
    print(f"clang-format: {len(files) - len(unclean)} of {len(files)} files clean, {waiting} pending ({version})")
    if failed:
        print("fix: clang-format -i --style=file FILE (./droidlet format formats every file), then commit")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
