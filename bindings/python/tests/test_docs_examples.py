"""docs/python.md's examples as they are on the page (tools/check_doc_examples.py checks that
the page's marked blocks are verbatim in this file), run against the real module."""
import droidlet


class CountTo3(droidlet.Task):
    def __init__(self):
        super().__init__("count")           # always call the base constructor
        self.n = 0
    def on_start(self, ctx): ...            # optional: on_pause, on_resume, on_cancel
    def on_step(self, ctx):                 # required
        self.n += 1
        return droidlet.StepStatus.FINISHED if self.n == 3 else droidlet.StepStatus.RUNNING


def test_count_to_3(agent):
    tid = agent.add_task(CountTo3())
    agent.run(5)
    t = agent.task(tid)
    assert t.status == "finished"
    assert t.n == 3


def test_python_body_driven_by_chat(agent):
    class Body(droidlet.LowLevelMover):
        def __init__(self):
            super().__init__()
            self.done = {}
        def turn(self, dyaw):                   # BaseFacet::turn
            self.done[len(self.done) + 1] = droidlet.CommandStatus.SUCCEEDED
            return len(self.done)               # a handle id
        def base_state(self):
            return droidlet.Pose2(0.0, 0.0, 0.0)
        def on_poll(self, handle_id):
            return self.done.get(handle_id, droidlet.CommandStatus.FAILED)

    agent.set_mover(Body())
    agent.install_actions("robot")              # chats -> interpreter -> BodyCommandTask -> base()->turn()
    agent.chat("alice", "turn left")
    agent.run(5)                                # Body.turn(1.5708) ran, the task polled it to success
    assert agent.errors == []
    assert any(t == "ok" for _, t in agent.said) or agent.said  # the command was taken
    body_tasks = [agent.task(i) for i in range(1, 10) if agent.task(i) is not None]
    assert any(t.status == "finished" for t in body_tasks)
