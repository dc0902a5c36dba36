"""A robot body written in Python, driven by chat through the C++ interpreter.

The body implements the base, camera and arm facets (the C++ method names); commands take a
few steps each, so the C++ tasks poll them as they would a real robot.

Run from the repository root:  ./droidlet python examples/python/python_body.py
"""
import math

import numpy as np

import droidlet


class ToyRobot(droidlet.LowLevelMover):
    """A point robot on the floor: every command finishes after `steps` polls."""

    def __init__(self, steps=3):
        super().__init__()
        self.steps = steps
        self.pending = {}  # handle id -> (polls left, what to do when done)
        self.next_id = 0
        self.pose = droidlet.Pose2(0.0, 0.0, 0.0)
        self._pan, self._tilt = 0.0, 0.0
        self.held = ""
        self.log = []

    def _issue(self, what, finish):
        self.next_id += 1
        self.pending[self.next_id] = [self.steps, finish]
        self.log.append(what)
        return self.next_id

    def on_poll(self, handle_id):
        entry = self.pending.get(handle_id)
        if entry is None:
            return droidlet.CommandStatus.SUCCEEDED
        entry[0] -= 1
        if entry[0] > 0:
            return droidlet.CommandStatus.RUNNING
        entry[1]()
        del self.pending[handle_id]
        return droidlet.CommandStatus.SUCCEEDED

    def on_stop(self):
        self.pending.clear()

    def on_observe(self, ctx):
        obs = droidlet.Observation()
        me = droidlet.SelfState()
        me.position = [self.pose.x, 0.0, self.pose.z]
        me.yaw, me.pan, me.tilt, me.holding = self.pose.yaw, self._pan, self._tilt, self.held
        obs.self = me
        return obs

    # base facet
    def move_absolute(self, target):
        def arrive():
            self.pose = droidlet.Pose2(target.x, target.z, self.pose.yaw)
        return self._issue(f"drive to ({target.x:.1f}, {target.z:.1f})", arrive)

    def move_relative(self, forward, left, dyaw):
        return self._issue(f"drive {forward:.1f} m forward, {left:.1f} m left", lambda: None)

    def turn(self, dyaw):
        def turned():
            self.pose.yaw += dyaw
        return self._issue(f"turn {math.degrees(dyaw):+.0f} degrees", turned)

    def base_state(self):
        return self.pose

    # camera facet
    def look_at(self, target):
        return self._issue(f"look at {np.round(target, 1).tolist()}", lambda: None)

    def set_pan_tilt(self, pan, tilt):
        def moved():
            self._pan, self._tilt = pan, tilt
        return self._issue(f"pan {pan:+.2f} tilt {tilt:+.2f}", moved)

    def pan(self):
        return self._pan

    def tilt(self):
        return self._tilt

    def get_rgb_depth(self):
        return np.zeros((48, 64, 3), np.uint8), np.full((48, 64), 2.0, np.float32)

    # arm facet
    def point_at(self, target):
        return self._issue(f"point at {np.round(target, 1).tolist()}", lambda: None)

    def grasp(self, target):
        def got():
            self.held = "ball"
        return self._issue(f"grasp at {np.round(target, 1).tolist()}", got)

    def drop(self):
        def dropped():
            self.held = ""
        return self._issue("open the gripper", dropped)

    def holding(self):
        return self.held


def main():
    agent = droidlet.Agent({
        "agent": {"name": "pybody", "seed": 1},
        "memory": {"type": "memory/sqlite"},
        "controller": {"type": "dialogue/manager"},
    })
    robot = ToyRobot()
    agent.set_mover(robot)
    agent.install_actions("robot")
    ball = agent.memory.add_node("detected_object", name="ball", position=[2.0, 0.1, 1.0])
    agent.memory.tag(ball, "ball")

    caps = robot.capabilities()
    print(f"facets: base={caps.base} camera={caps.camera} arm={caps.arm} voxel={caps.voxel}")
    for text in ["turn left", "look up", "get the ball", "drop it"]:
        agent.chat("alice", text)
        agent.run(20)
        print(f"{text!r:16} -> {robot.log[-1] if robot.log else '(nothing)'}")
    print("body commands:", robot.log)
    print(f"pose: x={robot.pose.x:.1f} z={robot.pose.z:.1f} yaw={math.degrees(robot.pose.yaw):.0f} deg, "
          f"holding: {robot.held or 'nothing'}")
    print("agent said:", [text for _, text in agent.said])
    if agent.errors:
        print("errors:", agent.errors)


if __name__ == "__main__":
    main()
