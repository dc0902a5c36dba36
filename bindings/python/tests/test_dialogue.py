"""Python dialogue objects answering through the dialogue manager."""
import droidlet


class Ask(droidlet.DialogueObject):
    def __init__(self):
        super().__init__("ask_colour", speaker="alice")
        self.asked = False

    def on_step(self, ctx, incoming):
        if not self.asked:
            self.asked = True
            return droidlet.DialogueStep(say=["which colour?"], awaiting_response=True)
        if incoming is None:
            return droidlet.DialogueStep(awaiting_response=True)
        return droidlet.DialogueStep(say=["you said " + incoming.text], finished=True)


def texts(agent):
    return [t for _, t in agent.said]


def test_python_dialogue_object_answers(agent):
    agent.push_dialogue(Ask())
    agent.run(2)
    assert "which colour?" in texts(agent)
    agent.chat("alice", "blue")
    agent.run(3)
    assert "you said blue" in texts(agent)
    assert agent.errors == []


def test_exception_in_dialogue_object_is_reported_and_agent_goes_on(agent):
    class Bad(droidlet.DialogueObject):
        def __init__(self):
            super().__init__("bad", speaker="bob")

        def on_step(self, ctx, incoming):
            raise KeyError("no such thing")

    agent.push_dialogue(Bad())
    agent.run(3)
    assert agent.step_count == 3
    errs = [e for e in agent.errors if e["component"] == "dialogue bad"]
    assert len(errs) == 1  # finished after the failure, not stepped again
    assert "KeyError" in errs[0]["message"] and "no such thing" in errs[0]["message"]
    assert any(t.startswith("Sorry, I ran into a problem: python: KeyError") for t in texts(agent))
    assert not any("At:" in t or "\n" in t for t in texts(agent))  # the traceback goes to the log only


def test_push_dialogue_without_manager_raises():
    a = droidlet.Agent({"memory": {"type": "memory/sqlite"}})
    try:
        a.push_dialogue(Ask())
    except droidlet.Error as e:
        assert "no dialogue manager" in str(e)
    else:
        raise AssertionError("expected droidlet.Error")
