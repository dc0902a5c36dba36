#!/usr/bin/env python3
"""A real Minetest client joins `droidlet play minetest` under Xvfb as the player "alice", chats
"build a red cube" through its chat window (xdotool), and the test checks the game's own map
(through a second bridge connection) for the red wool the agent built. A screenshot taken by the
client (F12) goes to ARTIFACTS/minetest_client.png. Run inside a private network namespace:
    unshare -n sh -c 'ip link set lo up && python3 real_client.py --droidlet build/bin/droidlet --artifacts build/artifacts'
"""
import argparse, glob, json, os, shutil, socket, subprocess, sys, tempfile, time

ap = argparse.ArgumentParser()
ap.add_argument("--droidlet", required=True)
ap.add_argument("--artifacts", required=True)
ap.add_argument("--display", default=":77")
args = ap.parse_args()

for prog in ("Xvfb", "xdotool", "minetest"):
    if not shutil.which(prog) and not os.path.exists("/usr/games/" + prog):
        print("FAIL: %s is missing: install the Debian packages xvfb, xdotool and minetest" % prog)
        sys.exit(1)
client = shutil.which("minetest") or "/usr/games/minetest"
home = tempfile.mkdtemp(prefix="droidlet-mtclient-")
shots = os.path.join(home, "shots")
os.makedirs(os.path.join(home, ".minetest"))
os.makedirs(shots)
with open(os.path.join(home, ".minetest", "minetest.conf"), "w") as f:
    f.write("screenshot_path = %s\nscreenshot_format = png\nenable_sound = false\nmenu_last_game = minetest\n"
            "viewing_range = 60\nenable_shaders = false\nscreen_w = 1024\nscreen_h = 768\n" % shots)
procs = []
def start(cmd, **kw):
    p = subprocess.Popen(cmd, **kw)
    procs.append(p)
    return p
def bridge(cmds):
    s = socket.create_connection(("127.0.0.1", 30100), timeout=5)
    f = s.makefile("rw")
    f.write(json.dumps({"id": 1, "cmds": cmds}) + "\n")
    f.flush()
    r = json.loads(f.readline())
    s.close()
    return r["results"]
env = dict(os.environ, HOME=home, DISPLAY=args.display, LIBGL_ALWAYS_SOFTWARE="1")
ok = False
try:
    play = start([args.droidlet, "play", "minetest", "--seconds", "120", "--dashboard-port", "8077",
                  "--world-dir", os.path.join(home, "world")],
                 stdout=open(os.path.join(home, "play.log"), "w"), stderr=subprocess.STDOUT)
    start(["Xvfb", args.display, "-screen", "0", "1024x768x24", "-nolisten", "tcp"], stderr=subprocess.DEVNULL)
    for _ in range(100):
        try:
            bridge([{"op": "ping"}])
            break
        except OSError:
            time.sleep(0.2)
    start([client, "--address", "127.0.0.1", "--port", "30000", "--name", "alice", "--password", "", "--go"],
          env=env, stdout=open(os.path.join(home, "client.log"), "w"), stderr=subprocess.STDOUT)
    joined = False
    for _ in range(150):
        obs = bridge([{"op": "observe"}])[0]
        if any(p.get("name") == "alice" and p.get("real") for p in (obs.get("players") or [])):
            joined = True
            break
        time.sleep(0.2)
    if not joined:
        print("FAIL: the client did not join within 30 s")
        sys.exit(1)
    time.sleep(3)
    # alice looks down at the ground a few nodes in front of her
    bridge([{"op": "set_player", "name": "alice", "pos": [0, 62.5, 6], "yaw": 3.14159, "pitch": -0.5}])
    time.sleep(1)
    xd = dict(os.environ, DISPLAY=args.display)
    # no window manager under Xvfb: give the client's window the keyboard focus ourselves
    win = subprocess.run(["xdotool", "search", "--name", "Minetest"], env=xd, capture_output=True, text=True).stdout.split()
    if win:
        subprocess.run(["xdotool", "windowfocus", "--sync", win[-1]], env=xd)
    subprocess.run(["xdotool", "key", "t"], env=xd)
    time.sleep(0.8)
    subprocess.run(["xdotool", "type", "--delay", "40", "build a red cube"], env=xd)
    subprocess.run(["xdotool", "key", "Return"], env=xd)
    red = 0
    for _ in range(120):
        time.sleep(0.5)
        box = bridge([{"op": "read_box", "p1": [-16, 63, -16], "p2": [16, 75, 16]}])[0]
        pal = box["palette"]
        red = sum(1 for i in box["data"] if pal[int(i)] == "red wool")
        if red >= 27 + 27:  # the default world's red cube (27) plus the new one
            break
    print("red wool nodes in the game's map: %d" % red)
    subprocess.run(["xdotool", "key", "F12"], env=xd)
    time.sleep(2)
    os.makedirs(args.artifacts, exist_ok=True)
    # NOTE: under Xvfb with software GL this picture has come out black so far; the map check
    # above is the evidence, the picture is kept for whoever runs this with a working GL.
    pngs = sorted(glob.glob(os.path.join(shots, "*.png")))
    if pngs:
        shutil.copy(pngs[-1], os.path.join(args.artifacts, "minetest_client.png"))
        print("screenshot: %s" % os.path.join(args.artifacts, "minetest_client.png"))
    else:
        print("no screenshot was written")
    ok = red >= 54
    print("PASS" if ok else "FAIL: the agent did not build a red cube in the game")
finally:
    for p in reversed(procs):
        p.terminate()
    for p in procs:
        try:
            p.wait(timeout=10)
        except subprocess.TimeoutExpired:
            p.kill()
    for log in ("play.log", "client.log", "world/server.log"):
        path = os.path.join(home, log)
        if not ok and os.path.exists(path):
            print("--- %s (last lines)" % log)
            print("".join(open(path, errors="replace").readlines()[-15:]))
    if os.environ.get("DROIDLET_KEEP_CLIENT_HOME"):
        print("kept %s" % home)
    else:
        shutil.rmtree(home, ignore_errors=True)
sys.exit(0 if ok else 1)
