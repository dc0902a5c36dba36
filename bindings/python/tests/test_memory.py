"""Memory from Python: nodes, triples, tags, FILTERS queries and update events."""
import pytest

import droidlet


def tag(t):
    return {"pred_text": "has_tag", "obj_text": t}


@pytest.fixture
def world():
    m = droidlet.SqliteMemory()
    ids = {}
    ids["red"] = m.add_node("reference_object", position=[2, 0, 0])
    m.tag(ids["red"], "cube")
    m.tag(ids["red"], "red")
    ids["blue"] = m.add_node("reference_object", position=[-3, 0, 0])
    m.tag(ids["blue"], "cube")
    m.tag(ids["blue"], "blue")
    ids["sphere"] = m.add_node("reference_object", name="sphere", position=[0, 0, 5])
    return m, ids


def test_nodes_and_tags(world):
    m, ids = world
    assert set(m.nodes_with_tag("cube")) == {ids["red"], ids["blue"]}
    assert sorted(m.tags_of(ids["red"])) == ["cube", "red"]
    assert m.untag(ids["red"], "red")
    assert m.tags_of(ids["red"]) == ["cube"]
    node = m.get_node(ids["sphere"])
    assert node["kind"] == "reference_object" and node["name"] == "sphere"
    assert node["position"] == pytest.approx([0, 0, 5])
    assert m.get_node(987654) is None
    with pytest.raises(droidlet.ConfigError, match="unknown node kind 'chairs'"):
        m.add_node("chairs")


def test_triples_with_node_and_text_terms(world):
    m, ids = world
    m.add_triple(ids["red"], "near", ids["sphere"])
    m.add_triple("alice", "owns", ids["blue"])
    near = m.get_triples(predicate="near")
    assert len(near) == 1
    assert near[0]["subject"] == ids["red"] and near[0]["object"] == ids["sphere"]
    owns = m.get_triples(subject="alice")
    assert [t["object"] for t in owns] == [ids["blue"]]
    assert m.remove_triples(predicate="owns") == 1
    assert m.get_triples(subject="alice") == []


def test_filters_queries(world):
    m, ids = world
    r = m.query({"triples": [tag("cube")]})
    assert set(r["ids"]) == {ids["red"], ids["blue"]}
    assert r["kinds"] == ["reference_object", "reference_object"]
    assert m.query({"triples": [tag("cube"), tag("blue")]})["ids"] == [ids["blue"]]
    assert m.query({"triples": [tag("green")]})["ids"] == []
    assert m.query({"output": "COUNT", "triples": [tag("cube")]})["count"] == 2
    x = m.query({"output": {"attribute": "X"}, "triples": [tag("blue")]})
    assert x["values"] == [-3.0]
    name = m.query({"output": {"attribute": "NAME"},
                    "triples": [{"pred_text": "has_name", "obj_text": "sphere"}]})
    assert name["values"] == ["sphere"]
    m.add_triple(ids["red"], "near", ids["sphere"])
    nested = {"triples": [{"pred_text": "near",
                           "obj": {"filters": {"triples": [{"pred_text": "has_name", "obj_text": "sphere"}]}}}]}
    assert m.query(nested)["ids"] == [ids["red"]]


def test_bad_filters_raise_with_path():
    m = droidlet.SqliteMemory()
    with pytest.raises(droidlet.Error, match="filters.triples: expected a list of triples, got a string"):
        m.query({"triples": "nope"})
    with pytest.raises(droidlet.ConfigError, match="cannot convert"):
        m.query({"triples": [object()]})


def test_update_events():
    m = droidlet.SqliteMemory()
    events = []
    h = m.subscribe(events.append)
    n = m.add_node("reference_object", name="box")
    m.tag(n, "heavy")
    m.set_position(n, [1, 2, 3])
    kinds = [e["kind"] for e in events]
    assert kinds[0] == "insert" and events[0]["node"] == n
    assert "tag" in kinds and "update" in kinds
    tag_event = next(e for e in events if e["kind"] == "tag" and e["triple"]["object"] == "heavy")
    assert tag_event["node"] == n
    assert m.unsubscribe(h)
    before = len(events)
    m.tag(n, "blue")
    assert len(events) == before
