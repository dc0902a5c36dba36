#!/usr/bin/env python3
"""Runs the shared scenario checker on a scenario folder with the agent in a Minetest server
(each run starts and stops its own server on free loopback ports), prints every failure, and
passes when at least --min-pass of the scenarios pass. Run it inside a private network namespace:
    unshare -n sh -c 'ip link set lo up && python3 run_game_scenarios.py ...'
"""
import argparse
import os
import re
import subprocess
import sys

ap = argparse.ArgumentParser()
ap.add_argument("--shared-dir", required=True, help="the shared folder (DROIDLET_SHARED_DIR wins)")
ap.add_argument("--scenarios", default="scenarios/voxel", help="scenario folder inside the shared folder")
ap.add_argument("--droidlet", required=True, help="the droidlet program")
ap.add_argument("--min-pass", type=float, default=0.9)
ap.add_argument("--jobs", default="2")
ap.add_argument("--timeout", default="300")
args = ap.parse_args()
shared = os.environ.get("DROIDLET_SHARED_DIR") or args.shared_dir
args.checker = os.path.join(shared, "scenarios", "check_scenarios.py")
args.scenarios = os.path.join(shared, args.scenarios)

if not os.path.exists(args.checker):
    print("SKIP: no scenario checker at %s (set DROIDLET_SHARED_DIR)" % args.checker)
    sys.exit(0)
here = os.path.dirname(os.path.abspath(__file__))
env = dict(os.environ, DROIDLET_BIN=args.droidlet)
proc = subprocess.run([sys.executable, args.checker, args.scenarios, "--droidlet",
                       os.path.join(here, "droidlet_on_minetest.sh"), "--jobs", args.jobs,
                       "--timeout", args.timeout, "--build-timeout", args.timeout],
                      env=env, capture_output=True, text=True)
out = proc.stdout
for line in out.splitlines():
    if not line.startswith("PASS "):
        print(line)
if proc.stderr.strip():
    print(proc.stderr[-4000:], file=sys.stderr)
m = re.search(r"(\d+) passed, (\d+) failed", out)
if not m:
    print("the checker printed no summary", file=sys.stderr)
    sys.exit(1)
passed, failed = int(m.group(1)), int(m.group(2))
total = passed + failed
rate = passed / total if total else 0.0
print("on minetest: %d of %d scenarios pass (%.1f%%; at least %.0f%% needed)" % (passed, total, 100 * rate, 100 * args.min_pass))
sys.exit(0 if total and rate >= args.min_pass else 1)
