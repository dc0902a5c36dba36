"""An agent with a Python task, a Python perception module and a Python memory writer.

Run from the repository root:  ./droidlet python examples/python/agent_with_python_parts.py
"""
import droidlet


class Patrol(droidlet.Task):
    """Counts steps and finishes after `n` of them."""

    def __init__(self, n):
        super().__init__("patrol")
        self.n = n
        self.done = 0

    def on_step(self, ctx):
        self.done += 1
        if self.done == self.n:
            ctx.say(f"patrol done after {self.n} steps")
            return droidlet.StepStatus.FINISHED
        return droidlet.StepStatus.RUNNING


class ToyDetector(droidlet.PerceptionModule):
    """Sees a red chair every third step (a stand-in for a real detector)."""

    def __init__(self):
        super().__init__("toy_detector", every=3)

    def on_perceive(self, ctx):
        x = float(ctx.step)
        return droidlet.PerceptionOutput(
            [droidlet.ObjectPercept("chair", position=[x, 0.0, 1.0], colour="red", track_id=ctx.step)])


class Writer(droidlet.OutputWriter):
    """Writes each detection as a detected_object node tagged with its colour and label."""

    def on_commit(self, ctx, output):
        for obj in output.objects:
            node = ctx.memory.add_node("detected_object", name=obj.label, position=obj.position,
                                       eid=obj.track_id)
            ctx.memory.tag(node, obj.colour)
            ctx.memory.tag(node, obj.label)


def main():
    agent = droidlet.Agent({
        "agent": {"name": "pyexample", "seed": 3},
        "memory": {"type": "memory/sqlite"},
        "controller": {"type": "dialogue/manager"},
    })
    agent.add_task(Patrol(5))
    agent.add_perception(ToyDetector())
    agent.set_perception_writer(Writer())
    agent.run(10)

    chairs = agent.memory.query({"triples": [{"pred_text": "has_tag", "obj_text": "chair"},
                                             {"pred_text": "has_tag", "obj_text": "red"}]})
    print(f"steps: {agent.step_count}, time: {agent.now:.1f}s")
    print(f"red chairs in memory: {len(chairs['ids'])}")
    xs = agent.memory.query({"output": {"attribute": "X"},
                             "triples": [{"pred_text": "has_tag", "obj_text": "chair"}]})
    print(f"their x positions: {sorted(xs['values'])}")
    print("agent said:", [text for _, text in agent.said])
    print("parse('move to 1 2 3'):", droidlet.parse("move to 1 2 3")["dialogue_type"])
    if agent.errors:
        print("errors:", agent.errors)


if __name__ == "__main__":
    main()
