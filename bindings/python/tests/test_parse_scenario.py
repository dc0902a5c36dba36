"""droidlet.parse and droidlet.run_scenario."""
import json
import os
import pathlib

import pytest

import droidlet


def test_parse_move_command():
    lf = droidlet.parse("move to 1 2 3")
    assert lf["dialogue_type"] == "HUMAN_GIVE_COMMAND"
    assert "MOVE" in json.dumps(lf)


def test_parse_never_raises_on_nonsense():
    lf = droidlet.parse("qwxz plorf")
    assert isinstance(lf, dict) and "dialogue_type" in lf


def test_run_scenario_from_a_file(tmp_path):
    scn = {
        "name": "py-turn-left",
        "agent": "voxel",
        "seed": 0,
        "world": {
            "ground": {"top": 62, "block": "dirt", "surface": "grass"},
            "players": [{"name": "speaker", "at": [5, 63, 5], "look_at": [0, 63, 0]}],
            "agent": {"at": [0, 63, 0], "yaw": 0},
        },
        "events": [{"chat": "turn left"}],
    }
    path = tmp_path / "turn.json"
    path.write_text(json.dumps(scn))
    report = droidlet.run_scenario(str(path))
    assert report["scenario"] == "py-turn-left"
    assert report["agent"] == "voxel"
    assert report["finished"] is True
    assert report["steps"] > 0


def test_run_scenario_bad_file_raises(tmp_path):
    path = tmp_path / "bad.json"
    path.write_text('{"name": "x", "agent": "no-such-agent"}')
    with pytest.raises(droidlet.Error):
        droidlet.run_scenario(str(path))


def test_shared_scenario():
    shared = os.environ.get("DROIDLET_SHARED_DIR")
    if not shared:
        pytest.fail("DROIDLET_SHARED_DIR is not set: export it to the shared project data (./droidlet test sets it, default ../shared beside the checkout)")
    path = pathlib.Path(shared) / "scenarios" / "voxel" / "move-to-coordinates-chat.json"
    if not path.exists():
        pytest.fail(f"{path} is missing: DROIDLET_SHARED_DIR does not point at the shared project data")
    report = droidlet.run_scenario(str(path))
    assert report["scenario"] == "move-to-coordinates-chat"
    assert report["finished"] is True
