"""A Memory backend written in Python: the storage hooks over dicts, the drivers and the FILTERS
engine from C++. It passes the same contract as SqliteMemory and InMemoryMemory."""
import pytest

import droidlet


class DictMemory(droidlet.Memory):
    """Nodes and triples in dicts; every hook the C++ drivers call."""

    def __init__(self, agent_name="agent"):
        super().__init__()
        self.nodes = {}
        self.triples = {}
        self.keys = {}
        self.archived = {}
        self.next_id = 1
        self.next_triple = 1
        self.calls = {}
        self.open(agent_name)

    def _count(self, hook):
        self.calls[hook] = self.calls.get(hook, 0) + 1

    def on_insert(self, node):
        self._count("on_insert")
        node.id = self.next_id
        self.next_id += 1
        self.nodes[node.id] = node
        return node.id

    def on_replace(self, node):
        self.nodes[node.id] = node

    def on_get(self, id):
        node = self.nodes.get(id)
        return node.copy() if node is not None else None

    def on_info(self, id):
        return self.nodes.get(id)  # anything with .kind and .archive_of

    def on_erase(self, id):
        self.nodes.pop(id, None)
        self.archived.pop(id, None)

    def on_find(self, node_filter):
        return sorted(i for i, n in self.nodes.items() if node_filter.matches(n))

    def on_count(self):
        return sum(1 for n in self.nodes.values() if n.archive_of == 0)

    def on_add_triple(self, triple):
        self._count("on_add_triple")
        key = triple.key()
        if key in self.keys:
            self.triples[self.keys[key]].confidence = triple.confidence
            return self.keys[key]
        triple.id = self.next_triple
        self.next_triple += 1
        self.triples[triple.id] = triple
        self.keys[key] = triple.id
        return triple.id

    def on_triples(self, triple_filter):
        return [t.copy() for i, t in sorted(self.triples.items()) if triple_filter.matches(t)]

    def on_remove_triples(self, triple_filter):
        gone = [i for i, t in self.triples.items() if triple_filter.matches(t)]
        for i in gone:
            del self.keys[self.triples.pop(i).key()]
        return len(gone)

    def on_store_archived_tags(self, archive, tags):
        self.archived[archive] = sorted(tags)

    def on_archived_tags(self, archive):
        return self.archived.get(archive, [])

    def on_in_box(self, lo, hi):
        out = []
        for i, n in self.nodes.items():
            p = n.position
            if n.archive_of == 0 and p is not None and all(lo[k] <= p[k] <= hi[k] for k in range(3)):
                out.append((i, p))
        return out


def tag(t):
    return {"pred_text": "has_tag", "obj_text": t}


def test_python_backend_keeps_the_memory_contract():
    assert droidlet.check_memory_contract(DictMemory()) == []


def test_python_backend_stores_and_queries_through_the_drivers():
    m = DictMemory("robot")
    assert m.self_id in m.nodes and m.nodes[m.self_id].kind == "self"
    m.time = 4.0
    red = m.add_node("reference_object", name="box", position=[2, 0, 0])
    m.tag(red, "red")
    blue = m.add_node("reference_object", position=[-3, 0, 0])
    m.tag(blue, "blue")
    # The driver stamped the times and wrote the implied has_name triple into our dicts.
    assert m.nodes[red].create_time == 4.0
    assert ("has_name" in {t.predicate for t in m.triples.values() if t.subject == red})
    assert m.calls["on_add_triple"] >= 3

    assert m.query({"triples": [tag("red")]})["ids"] == [red]
    assert m.query({"triples": [{"pred_text": "has_name", "obj_text": "box"}]})["ids"] == [red]
    assert m.query({"triples": [tag("red")], "output": "COUNT"})["count"] == 1
    nearest = m.query({"selector": {"location": {"reference_object": {"special_reference": {"coordinates_span": "-2 0 0"}}}}})
    assert nearest["ids"] == [blue]  # a location selector alone picks the nearest
    assert m.nearest([1.5, 0, 0], 1) == [red]

    a = m.archive(red)
    assert m.nodes[a].archive_of == red and m.archived_tags(a) == ["red"]
    assert m.remove_node(red)
    assert red not in m.nodes and a not in m.nodes
    assert all(t.subject != red for t in m.triples.values())
    assert m.query({"triples": [tag("red")]})["ids"] == []


def test_a_missing_hook_is_reported_by_name():
    class Partial(droidlet.Memory):
        def __init__(self):
            super().__init__()

    m = Partial()
    with pytest.raises(droidlet.Error, match="does not define on_find"):
        m.open()


def test_python_exceptions_in_hooks_reach_the_caller():
    class Broken(DictMemory):
        def on_triples(self, triple_filter):
            raise ValueError("disk on fire")

    m = Broken()
    with pytest.raises(droidlet.Error, match="disk on fire"):
        m.tags_of(m.self_id)
