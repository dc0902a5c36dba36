"""The example agents, a parser and dialogue-type handlers of one's own, and the dashboard, from
Python as from C++."""
import json
import urllib.request

import pytest

import droidlet

VOXEL_WORLD = {
    "ground": {"top": 62, "block": "dirt", "surface": "grass"},
    "players": [{"name": "speaker", "at": [5, 63, 5], "look_at": [0, 62, 0]}],
    "agent": {"at": [0, 63, -4], "yaw": 0},
}

ROBOT_WORLD = {
    "objects": [{"name": "toy", "at": [2, 0, 4], "size": [0.2, 0.2, 0.2], "tags": ["toy"],
                 "graspable": True, "colour": "yellow"}],
    "humans": [{"name": "speaker", "at": [-3, 0, 2], "yaw": 0.0}],
    "agent": {"at": [0, 0, 0], "yaw": 0.0},
    "perception": "ground_truth",
}


def texts(agent):
    return [t for s, t in agent.said if s == "agent"] or [t for _, t in agent.said]


class CountLetters(droidlet.DialogueObject):
    """Answers a chat of a dialogue type of our own: how many letters it has."""

    def __init__(self, speaker, text):
        super().__init__("count_letters", speaker=speaker)
        self.text = text

    def on_step(self, ctx, incoming):
        n = sum(c.isalpha() for c in self.text)
        return droidlet.DialogueStep(say=[f"{n} letters"], finished=True)


def test_own_parser_routes_a_dialogue_type_of_our_own_to_its_handler(agent):
    seen = []

    def parse(text, history):
        seen.append((text, list(history)))
        if text.startswith("count "):
            return {"dialogue_type": "COUNT_LETTERS", "text": text[len("count "):]}
        return json.dumps({"dialogue_type": "NOOP"})  # a JSON string is a logical form too

    made = []

    def handle(ctx, chat, lf):
        made.append((chat.speaker, lf["text"]))
        return CountLetters(chat.speaker, lf["text"])

    agent.set_parser(parse)
    agent.set_dialogue_handler("COUNT_LETTERS", handle)
    agent.chat("alice", "count abc de")
    agent.run(3)
    assert made == [("alice", "abc de")]
    assert "5 letters" in texts(agent)
    agent.chat("alice", "what now")
    agent.run(3)
    assert seen[-1][0] == "what now"
    assert agent.errors == []


def test_a_handler_may_decline_and_a_bad_parser_is_an_error_not_a_crash(agent):
    agent.set_parser(lambda text, history: {"dialogue_type": "MINE"} if text == "mine" else 42)
    agent.set_dialogue_handler("MINE", lambda ctx, chat, lf: None)  # nothing to do
    agent.chat("bob", "mine")
    agent.run(2)
    assert agent.errors == []
    agent.chat("bob", "other")
    agent.run(2)
    assert agent.step_count == 4
    assert any("must return a logical form" in e["message"] and "int" in e["message"] for e in agent.errors)


def test_voxel_world_and_agent_build_from_a_chat():
    world = droidlet.VoxelWorld(VOXEL_WORLD)
    a = droidlet.VoxelAgent(world, seed=3)
    a.agent.chat("speaker", "build a red cube")
    assert a.agent.run_until(lambda ag: ag.idle, 300)
    assert world.block_at([0, 63, 0]) == "red wool"
    assert world.block_at([2, 65, 2]) == "red wool"
    names = [ro["name"] for ro in a.memory_report()["reference_objects"]]
    assert names == ["cube"]
    assert len(world.report()["changes"]) == 27
    # The speaker walks off and the agent follows with the same parts a C++ user has.
    a.agent.chat("speaker", "come here")
    world.move_player("speaker", [-5, 63, 6])
    a.agent.run_until(lambda ag: ag.idle, 300)
    at = world.report()["agent"]["at"]
    assert abs(at[0] + 5) + abs(at[2] - 6) <= 3


def test_voxel_agent_with_a_python_parser():
    world = droidlet.VoxelWorld(VOXEL_WORLD)
    a = droidlet.VoxelAgent(world)
    gold = {"dialogue_type": "HUMAN_GIVE_COMMAND", "action_sequence": [{
        "action_type": "BUILD",
        "schematic": {"filters": {"triples": [{"pred_text": "has_name", "obj_text": "cube"},
                                              {"pred_text": "has_block_type", "obj_text": "gold"},
                                              {"pred_text": "has_size", "obj_text": "1"}]}}}]}
    a.agent.set_parser(lambda text, history: gold)
    a.agent.chat("speaker", "anything at all")
    assert a.agent.run_until(lambda ag: ag.idle, 100)
    assert world.block_at([0, 63, 0]) == "gold"


def test_robot_world_and_agent():
    world = droidlet.RobotWorld(ROBOT_WORLD)
    a = droidlet.RobotAgent(world, name="locobot")
    a.agent.step()  # ground-truth perception puts what the world holds into memory
    assert "toy" in [ro["name"] for ro in a.memory_report()["reference_objects"]]
    a.agent.chat("speaker", "move to 1 0 2")
    assert a.agent.run_until(lambda ag: ag.idle, 600)
    at = world.report()["agent"]["at"]
    assert abs(at[0] - 1) <= 1 and abs(at[2] - 2) <= 1
    assert a.agent.errors == []


def test_bad_worlds_name_the_json_path():
    with pytest.raises(droidlet.ConfigError, match=r"world\.players\[0\]\.at"):
        droidlet.VoxelWorld({"players": [{"name": "p", "at": [1, 2]}]})
    with pytest.raises(droidlet.ConfigError, match="world"):
        droidlet.RobotWorld({"humans": "nobody"})
    with pytest.raises(droidlet.ConfigError, match="dt"):
        droidlet.VoxelAgent(droidlet.VoxelWorld(VOXEL_WORLD), dt=0)


def test_dashboard_serves_an_agent_on_a_loopback_port():
    d = droidlet.Dashboard(agent="voxel", port=0)
    assert d.agent_kind == "voxel"
    d.start()
    try:
        assert d.port > 0
        assert d.url == f"http://127.0.0.1:{d.port}/"
        with urllib.request.urlopen(d.url + "api/info", timeout=5) as r:
            info = json.loads(r.read())
            assert info["agent"] == "voxel"
            assert "build" in info["capabilities"]["actions"]
        with urllib.request.urlopen(d.url, timeout=5) as r:
            assert b"<html" in r.read().lower()
        d.agent.chat("you", "build a red cube")
        d.run(60)
        assert d.agent.step_count == 60
        assert any(t == "ok" for _, t in d.agent.said)
    finally:
        d.stop()
    with pytest.raises(droidlet.ConfigError):
        droidlet.Dashboard(agent="submarine")
    with pytest.raises(droidlet.ConfigError, match="token"):
        droidlet.Dashboard(host="0.0.0.0", port=0)
