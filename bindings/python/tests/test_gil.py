"""The agent loop runs with the GIL released: another Python thread runs while C++ steps.

The switch interval is raised to 60 s for the test, so a thread can only take the GIL when its
holder gives it up (a blocking call, or C++ releasing it). Had `agent.run` kept the GIL, the
helper thread could not run a single bytecode until `run` returned.
"""
import sys
import threading

import droidlet
from conftest import AGENT_CONFIG


class Probe(droidlet.PerceptionModule):
    """Runs every `every` steps (pure C++ steps in between): the first call wakes the helper
    thread; later calls note whether the helper has finished its Python work yet."""

    def __init__(self, go, worked, every):
        super().__init__("gil_probe", every=every)
        self.go, self.worked = go, worked
        self.calls = 0
        self.seen_at_call = None

    def on_perceive(self, ctx):
        self.calls += 1
        if not self.go.is_set():
            self.go.set()
        elif self.seen_at_call is None and self.worked.is_set():
            self.seen_at_call = self.calls
        return None


def test_other_python_threads_run_while_cpp_runs_the_loop():
    go, worked = threading.Event(), threading.Event()
    counter = {"n": 0}

    def helper():
        if not go.wait(timeout=30):  # blocks without the GIL
            return
        for _ in range(20000):  # pure-Python work: needs the GIL
            counter["n"] += 1
        worked.set()

    agent = droidlet.Agent(AGENT_CONFIG)
    probe = Probe(go, worked, every=2000)
    agent.add_perception(probe)
    thread = threading.Thread(target=helper, daemon=True)
    old = sys.getswitchinterval()
    sys.setswitchinterval(60.0)
    try:
        thread.start()
        # 500 probe calls separated by 2000 C++-only steps each; the helper needs one window.
        agent.run(1_000_000)
    finally:
        sys.setswitchinterval(old)
        go.set()
        thread.join(timeout=30)
    assert not thread.is_alive()
    assert counter["n"] == 20000
    assert agent.errors == []
    # The helper finished its Python work while run() was still stepping (seen by a later probe).
    assert probe.seen_at_call is not None, f"helper never ran during run() ({probe.calls} probe calls)"
    assert probe.seen_at_call < probe.calls


def test_python_hooks_take_the_gil_back_from_cpp_threads_of_the_loop():
    # Every hook below runs inside agent.run (GIL released) and touches Python objects.
    seen = []

    class T(droidlet.Task):
        def __init__(self):
            super().__init__("gil_task")

        def on_step(self, ctx):
            seen.append(("task", ctx.step, threading.current_thread() is threading.main_thread()))
            return len(seen) >= 5

    agent = droidlet.Agent(AGENT_CONFIG)
    agent.add_task(T())
    agent.run(10)
    assert [s for _, s, _ in seen] == [0, 1, 2, 3, 4]
    assert all(main for _, _, main in seen)  # the agent thread is the caller's thread
