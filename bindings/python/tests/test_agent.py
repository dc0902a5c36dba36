"""Agent construction from JSON and Python tasks driven by the C++ scheduler."""
import gc
import json

import pytest

import droidlet
from conftest import AGENT_CONFIG


class CountTo3(droidlet.Task):
    def __init__(self):
        super().__init__("count")
        self.count = 0
        self.started = False

    def on_start(self, ctx):
        self.started = True

    def on_step(self, ctx):
        self.count += 1
        return droidlet.StepStatus.FINISHED if self.count == 3 else droidlet.StepStatus.RUNNING


def test_agent_from_dict_and_string_run_the_same():
    a = droidlet.Agent(AGENT_CONFIG)
    b = droidlet.Agent(json.dumps(AGENT_CONFIG))
    a.run(5)
    b.run(5)
    assert a.step_count == b.step_count == 5
    assert a.now == pytest.approx(0.5)
    assert a.memory is not None and b.memory is not None


def test_bad_config_raises_config_error_naming_the_path():
    with pytest.raises(droidlet.ConfigError, match="memory"):
        droidlet.Agent({"memory": {"type": "memory/nope"}})
    with pytest.raises(droidlet.ConfigError, match="invalid JSON"):
        droidlet.Agent("{not json")


def test_python_task_counts_to_3_and_finishes(agent):
    t = CountTo3()
    tid = agent.add_task(t)
    assert tid > 0 and t.id == tid
    agent.run(10)
    assert t.started
    assert t.count == 3
    assert t.status == "finished"
    assert t.steps_run == 3
    assert agent.errors == []


def test_task_survives_when_python_drops_its_reference(agent):
    tid = agent.add_task(CountTo3())  # no Python reference kept
    gc.collect()
    agent.run(2)
    gc.collect()
    agent.run(5)
    t = agent.task(tid)
    # The same Python object (with its attribute) is still behind the C++ task.
    assert isinstance(t, CountTo3)
    assert t.count == 3
    assert t.status == "finished"
    assert agent.errors == []


def test_exception_in_task_hook_marks_it_failed_and_agent_goes_on(agent):
    class Boom(droidlet.Task):
        def __init__(self):
            super().__init__("boom")

        def on_step(self, ctx):
            raise ValueError("kaboom from python")

    bad = Boom()
    good = CountTo3()
    agent.add_task(bad)
    agent.add_task(good)
    agent.run(6)
    assert bad.status == "failed"
    assert "ValueError: kaboom from python" in bad.failure
    assert "test_agent.py" in bad.failure  # the traceback text comes along
    assert good.status == "finished"
    assert agent.step_count == 6


def test_task_fail_helper_and_bad_return_value(agent):
    class Refuses(droidlet.Task):
        def __init__(self):
            super().__init__("refuse")

        def on_step(self, ctx):
            return self.fail("cannot do that")

    class Weird(droidlet.Task):
        def __init__(self):
            super().__init__("weird")

        def on_step(self, ctx):
            return "yes"

    r, w = Refuses(), Weird()
    agent.add_task(r)
    agent.add_task(w)
    agent.run(2)
    assert r.status == "failed" and r.failure == "cannot do that"
    assert w.status == "failed" and "must return a droidlet.StepStatus" in w.failure


def test_task_hook_sees_context_and_memory(agent):
    seen = {}

    class Look(droidlet.Task):
        def __init__(self):
            super().__init__("look")

        def on_step(self, ctx):
            seen["step"] = ctx.step
            seen["self"] = ctx.memory.self_id
            ctx.say("looking")
            return True

    agent.add_task(Look())
    agent.run(1)
    assert seen["self"] == agent.memory.self_id
    assert any(t == "looking" for _, t in agent.said)
