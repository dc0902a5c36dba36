"""Python perception modules and writers inside the agent loop; images as numpy arrays."""
import numpy as np
import pytest

import droidlet


class Detector(droidlet.PerceptionModule):
    def __init__(self):
        super().__init__("pydetector", every=2)
        self.calls = 0

    def on_perceive(self, ctx):
        self.calls += 1
        return droidlet.PerceptionOutput(
            [droidlet.ObjectPercept("chair", position=[1.0, 0.0, 2.0], colour="red", track_id=7)])


class MemoryWriter(droidlet.OutputWriter):
    def __init__(self):
        super().__init__()
        self.outputs = []

    def on_commit(self, ctx, output):
        self.outputs.append((output.source, ctx.step))
        for obj in output.objects:
            node = ctx.memory.add_node("detected_object", name=obj.label, position=obj.position,
                                       eid=obj.track_id)
            ctx.memory.tag(node, obj.colour)


def test_detections_reach_the_writer_and_memory(agent):
    det, writer = Detector(), MemoryWriter()
    agent.add_perception(det)
    agent.set_perception_writer(writer)
    del det, writer  # the agent keeps both alive
    agent.run(4)
    det = agent.perception[0]
    assert isinstance(det, Detector) and det.calls == 2 and det.runs == 2
    mem = agent.memory
    red = mem.nodes_with_tag("red")
    assert len(red) == 2
    node = mem.get_node(red[0])
    assert node["kind"] == "detected_object" and node["name"] == "chair" and node["eid"] == 7
    assert node["position"] == pytest.approx([1.0, 0.0, 2.0])


def test_exception_in_perception_module_is_recorded(agent):
    class Broken(droidlet.PerceptionModule):
        def __init__(self):
            super().__init__("broken")

        def on_perceive(self, ctx):
            raise RuntimeError("camera on fire")

    agent.add_perception(Broken())
    agent.run(3)
    assert agent.step_count == 3
    errs = agent.errors
    assert len(errs) == 1 and errs[0]["count"] == 3  # the same failure again is counted, not stored
    assert errs[0]["component"] == "broken"
    assert "RuntimeError: camera on fire" in errs[0]["message"]


def test_python_mover_images_round_trip_as_numpy(agent):
    class Body(droidlet.LowLevelMover):
        def on_observe(self, ctx):
            o = droidlet.Observation()
            o.rgb = np.full((4, 6, 3), 200, dtype=np.uint8)
            o.depth = np.arange(24, dtype=np.float32).reshape(4, 6)
            return o

    seen = {}

    class Eye(droidlet.PerceptionModule):
        def __init__(self):
            super().__init__("eye")

        def on_perceive(self, ctx):
            obs = ctx.observation
            seen["rgb"], seen["depth"] = obs.rgb, obs.depth
            return None

    agent.set_mover(Body())
    agent.add_perception(Eye())
    agent.run(1)
    rgb, depth = seen["rgb"], seen["depth"]
    assert rgb.shape == (4, 6, 3) and rgb.dtype == np.uint8 and int(rgb[3, 5, 2]) == 200
    assert depth.shape == (4, 6) and depth.dtype == np.float32 and float(depth[2, 3]) == 15.0
    assert not rgb.flags.writeable
    with pytest.raises(droidlet.ConfigError, match="unsupported dtype"):
        droidlet.Observation().rgb = np.zeros((2, 2), dtype=np.float64)
