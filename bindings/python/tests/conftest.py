"""Shared fixtures: an agent with SQLite memory and a dialogue manager."""
import pytest

import droidlet

AGENT_CONFIG = {
    "agent": {"name": "pyagent", "seed": 1},
    "clock": {"type": "simulated", "dt": 0.1},
    "memory": {"type": "memory/sqlite"},
    "controller": {"type": "dialogue/manager"},
}


@pytest.fixture
def agent():
    return droidlet.Agent(AGENT_CONFIG)
