"""Python bodies with the C++ facets (base, camera, arm, voxel actuator): C++ tasks and the
interpreter calling mover.base()->turn() etc. reach the Python methods."""
import gc
import math

import numpy as np
import pytest

import droidlet
from conftest import AGENT_CONFIG


class Commands:
    """Bookkeeping shared by the test bodies: every command is recorded and succeeds at once
    (or fails, when `fail` names it)."""

    def init_commands(self):
        self.calls = []
        self.states = {}
        self.stopped = 0
        self.fail = set()

    def issue(self, name, *args):
        self.calls.append((name,) + args)
        hid = len(self.calls)
        if name in self.fail:
            self.states[hid] = (droidlet.CommandStatus.FAILED, name + " is broken")
        else:
            self.states[hid] = droidlet.CommandStatus.SUCCEEDED
        return hid

    def names(self):
        return [c[0] for c in self.calls]

    def on_poll(self, handle_id):
        return self.states.get(handle_id, (droidlet.CommandStatus.FAILED, "unknown handle"))

    def on_stop(self):
        self.stopped += 1


class RobotBody(Commands, droidlet.LowLevelMover):
    """Base, camera (with numpy RGB-D) and arm in Python."""

    def __init__(self):
        droidlet.LowLevelMover.__init__(self)
        self.init_commands()
        self.pose = droidlet.Pose2(0.0, 0.0, 0.0)
        self._pan, self._tilt = 0.0, 0.0
        self.held = ""

    # base
    def move_absolute(self, target):
        self.pose = droidlet.Pose2(target.x, target.z, self.pose.yaw)
        return self.issue("move_absolute", target.x, target.z)

    def move_relative(self, forward, left, dyaw):
        return self.issue("move_relative", forward, left, dyaw)

    def turn(self, dyaw):
        self.pose.yaw += dyaw
        return self.issue("turn", dyaw)

    def base_state(self):
        return self.pose

    # camera
    def look_at(self, target):
        return self.issue("look_at", tuple(target))

    def set_pan_tilt(self, pan, tilt):
        self._pan, self._tilt = pan, tilt
        return self.issue("set_pan_tilt", pan, tilt)

    def pan(self):
        return self._pan

    def tilt(self):
        return self._tilt

    def get_rgb_depth(self):
        rgb = np.zeros((4, 6, 3), np.uint8)
        rgb[1, 2] = (255, 0, 0)
        return rgb, np.full((4, 6), 1.5, np.float32)

    # arm
    def point_at(self, target):
        return self.issue("point_at", tuple(target))

    def grasp(self, target):
        self.held = "cup"
        return self.issue("grasp", tuple(target))

    def drop(self):
        self.held = ""
        return self.issue("drop")

    def holding(self):
        return self.held


class VoxelBody(Commands, droidlet.LowLevelMover):
    """A voxel actuator in Python."""

    def __init__(self):
        droidlet.LowLevelMover.__init__(self)
        self.init_commands()
        self.at = (0, 63, 0)
        self._yaw, self._pitch = 0.0, 0.0

    def step_to(self, cell):
        self.at = tuple(int(c) for c in cell)
        return self.issue("step_to", self.at)

    def place_block(self, cell, block):
        return self.issue("place_block", tuple(int(c) for c in cell), block)

    def remove_block(self, cell):
        return self.issue("remove_block", tuple(int(c) for c in cell))

    def set_look(self, yaw, pitch):
        self._yaw, self._pitch = yaw, pitch
        return self.issue("set_look", yaw, pitch)

    def look_at(self, target):
        return self.issue("look_at", tuple(target))

    def point_at(self, from_cell, to_cell):
        return self.issue("point_at", tuple(int(c) for c in from_cell), tuple(int(c) for c in to_cell))

    def hold(self, item):
        return self.issue("hold", item)

    def cell(self):
        return self.at

    def yaw(self):
        return self._yaw

    def pitch(self):
        return self._pitch


def robot_agent(body):
    agent = droidlet.Agent(AGENT_CONFIG)
    agent.set_mover(body)
    agent.install_actions("robot")
    return agent


def test_facets_are_present_when_the_python_class_defines_their_methods():
    class Plain(droidlet.LowLevelMover):
        def on_observe(self, ctx):
            return None

    caps = RobotBody().capabilities()
    assert (caps.base, caps.camera, caps.arm, caps.voxel) == (True, True, True, False)
    caps = VoxelBody().capabilities()
    assert (caps.base, caps.camera, caps.arm, caps.voxel) == (False, False, False, True)
    plain = Plain()
    caps = plain.capabilities()
    assert not (caps.base or caps.camera or caps.arm or caps.voxel)
    assert plain.base() is None and plain.camera() is None and plain.arm() is None and plain.voxel() is None


def test_base_facet_called_from_cpp_reaches_python():
    body = RobotBody()
    base = body.base()
    assert isinstance(base, droidlet.BaseFacet)
    h = base.turn(0.25)  # the C++ virtual BaseFacet::turn -> the Python method
    assert isinstance(h, droidlet.MoveHandle) and h.valid()
    assert body.calls == [("turn", 0.25)]
    assert body.poll(h).status == droidlet.CommandStatus.SUCCEEDED
    base.move_relative(1.0, 0.5, 0.1)
    base.move_absolute(droidlet.Pose2(2.0, 3.0, 0.0))
    assert body.names() == ["turn", "move_relative", "move_absolute"]
    s = base.base_state()
    assert (s.x, s.z, s.yaw) == (2.0, 3.0, 0.25)


def test_robot_interpreter_drives_the_python_base_and_camera():
    body = RobotBody()
    agent = robot_agent(body)
    agent.chat("alice", "turn left")
    agent.run(5)
    assert body.names() == ["turn"], agent.said
    assert body.calls[0][1] == pytest.approx(math.pi / 2)
    agent.chat("alice", "look up")
    agent.run(5)
    assert body.names()[-1] == "set_pan_tilt", agent.said
    assert body.tilt() > 0 and body.pan() == 0.0
    assert agent.errors == []


def test_robot_interpreter_drives_the_python_arm():
    body = RobotBody()
    agent = robot_agent(body)
    cup = agent.memory.add_node("detected_object", name="cup", position=[1.0, 0.5, 2.0])
    agent.memory.tag(cup, "cup")
    agent.chat("alice", "get the cup")
    agent.run(10)
    assert body.names() == ["move_absolute", "grasp"], agent.said
    assert body.calls[1][1] == pytest.approx((1.0, 0.5, 2.0))
    assert body.arm().holding() == "cup"
    agent.chat("alice", "drop it")
    agent.run(5)
    assert body.names()[-1] == "drop"
    assert body.arm().holding() == ""


def test_camera_facet_returns_numpy_frames_through_cpp():
    body = RobotBody()
    frame = body.camera().get_rgb_depth()  # C++ converts the Python arrays into an RgbdFrame
    assert isinstance(frame, droidlet.RgbdFrame)
    assert frame.rgb.shape == (4, 6, 3) and frame.rgb.dtype == np.uint8
    assert tuple(frame.rgb[1, 2]) == (255, 0, 0)
    assert frame.depth.shape == (4, 6) and float(frame.depth[0, 0]) == pytest.approx(1.5)
    h = body.camera().look_at([1.0, 2.0, 3.0])
    assert h.valid() and body.calls[-1] == ("look_at", (1.0, 2.0, 3.0))


def test_python_task_drives_the_body_through_ctx_mover():
    results = {}

    class Spin(droidlet.Task):
        def __init__(self):
            super().__init__("spin")
            self.handle = None

        def on_step(self, ctx):
            m = ctx.mover
            if self.handle is None:
                self.handle = m.base().turn(1.0)
                return droidlet.StepStatus.RUNNING
            state = m.poll(self.handle)
            results["status"] = state.status
            results["same"] = isinstance(m, RobotBody)
            return state.done()

    agent = robot_agent(RobotBody())
    agent.add_task(Spin())
    agent.run(4)
    assert results == {"status": droidlet.CommandStatus.SUCCEEDED, "same": True}


def test_failed_command_and_missing_method_fail_the_task():
    class HalfBase(Commands, droidlet.LowLevelMover):
        def __init__(self):
            droidlet.LowLevelMover.__init__(self)
            self.init_commands()

        def move_relative(self, forward, left, dyaw):
            return self.issue("move_relative", forward, left, dyaw)

    half = HalfBase()
    assert half.capabilities().base
    with pytest.raises(droidlet.Error, match="does not define turn"):
        half.base().turn(1.0)

    body = RobotBody()
    body.fail.add("turn")
    agent = robot_agent(body)
    agent.chat("alice", "turn right")
    agent.run(5)
    assert body.names() == ["turn"]
    # The command's failure message comes back to the task through poll.
    t = agent.task(1)
    assert t is not None and t.status == "failed" and t.failure == "turn is broken"

    class Raises(RobotBody):
        def turn(self, dyaw):
            raise ValueError("motor on fire")

    agent = robot_agent(Raises())
    tid = agent.add_task(SpinOnce())
    agent.run(3)
    t = agent.task(tid)
    assert t.status == "failed" and "ValueError: motor on fire" in t.failure


class SpinOnce(droidlet.Task):
    def __init__(self):
        super().__init__("spin_once")

    def on_step(self, ctx):
        ctx.mover.base().turn(0.5)
        return True


def test_bad_handle_type_is_an_error_naming_the_method():
    class Bad(RobotBody):
        def turn(self, dyaw):
            return "soon"

    with pytest.raises(droidlet.Error, match="turn must return a droidlet.MoveHandle"):
        Bad().base().turn(0.1)

    class CannotDo(RobotBody):
        def turn(self, dyaw):
            return None  # the body cannot do it: an invalid handle

    assert not CannotDo().base().turn(0.1).valid()


def test_voxel_facet_called_from_cpp_and_the_voxel_interpreter():
    body = VoxelBody()
    v = body.voxel()
    assert isinstance(v, droidlet.VoxelActuator)
    assert v.place_block([1, 64, 2], "red wool").valid()
    assert v.remove_block([1, 64, 2]).valid()
    assert v.step_to([1, 63, 0]).valid()
    assert v.hold("shovel").valid()
    assert v.point_at([0, 63, 0], [2, 64, 1]).valid()
    assert v.look_at([0.5, 64.0, 3.0]).valid()
    assert list(v.cell()) == [1, 63, 0]
    assert body.calls[:3] == [("place_block", (1, 64, 2), "red wool"), ("remove_block", (1, 64, 2)),
                              ("step_to", (1, 63, 0))]
    assert body.calls[4] == ("point_at", (0, 63, 0), (2, 64, 1))

    agent = droidlet.Agent(AGENT_CONFIG)
    agent.set_mover(body)
    agent.install_actions("voxel")
    body.calls.clear()
    agent.chat("alice", "turn left")
    agent.run(5)
    assert body.names() == ["set_look"], agent.said
    assert body.yaw() == pytest.approx(math.pi / 2)
    agent.chat("alice", "dance")
    agent.run(30)
    assert body.names().count("set_look") == 5
    assert agent.errors == []


def test_body_lives_while_cpp_holds_it():
    agent = droidlet.Agent(AGENT_CONFIG)
    agent.set_mover(RobotBody())  # no Python reference kept
    agent.install_actions("robot")
    gc.collect()
    agent.chat("alice", "turn left")
    agent.run(5)
    gc.collect()
    seen = {}

    class Peek(droidlet.Task):
        def __init__(self):
            super().__init__("peek")

        def on_step(self, ctx):
            seen["body"] = ctx.mover
            return True

    agent.add_task(Peek())
    agent.run(1)
    body = seen.pop("body")
    assert isinstance(body, RobotBody) and body.names() == ["turn"]


def test_unknown_action_set_is_a_config_error(agent):
    with pytest.raises(droidlet.ConfigError, match="unknown action set 'nope'"):
        agent.install_actions("nope")


def test_the_agent_activates_and_deactivates_a_python_body():
    events = []

    class Tracked(droidlet.LowLevelMover):
        def __init__(self, name):
            super().__init__()
            self.name = name

        def on_activate(self, ctx):
            events.append(("activate", self.name))

        def on_deactivate(self, ctx):
            events.append(("deactivate", self.name))

    agent = droidlet.Agent(AGENT_CONFIG)
    agent.set_mover(Tracked("first"))
    agent.set_mover(Tracked("second"))
    assert events == [("activate", "first"), ("deactivate", "first"), ("activate", "second")]
