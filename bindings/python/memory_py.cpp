// Memory: nodes, triples and tags, FILTERS queries (memory::parse_filters + execute), events.
#include <pybind11/eigen.h>
#include <pybind11/functional.h>

#include "common.hpp"
#include "droidlet/memory/memory.hpp"
#include "droidlet/memory/nodes.hpp"
#include "droidlet/memory/query.hpp"
#include "droidlet/memory/sqlite_memory.hpp"

namespace droidlet::python {

namespace {

using memory::Memory;
using memory::NodeId;

memory::NodeKind kind_from(const std::string& name) {
  auto k = memory::node_kind_from_string(name);
  if (!k) {
    std::string known;
    for (auto kind : memory::all_node_kinds()) known += (known.empty() ? "" : ", ") + std::string(memory::to_string(kind));
    throw ConfigError("kind", "unknown node kind '" + name + "'; known: " + known);
  }
  return *k;
}

memory::TripleTerm term_from(const py::handle& v, const char* what) {
  if (py::isinstance<py::bool_>(v)) throw ConfigError(what, "expected a node id (int) or a text (str), got bool");
  if (py::isinstance<py::int_>(v)) return memory::TripleTerm::of(v.cast<NodeId>());
  if (py::isinstance<py::str>(v)) return memory::TripleTerm::of(v.cast<std::string>());
  throw ConfigError(what, "expected a node id (int) or a text (str)");
}

py::object term_to(const memory::TripleTerm& t) {
  if (t.is_node()) return py::int_(t.node);
  return py::str(t.text);
}

py::dict triple_to(const memory::Triple& t) {
  py::dict d;
  d["id"] = t.id;
  d["subject"] = term_to(t.subject);
  d["predicate"] = t.predicate;
  d["object"] = term_to(t.object);
  d["confidence"] = t.confidence;
  return d;
}

memory::TripleFilter filter_from(const py::object& subject, const py::object& predicate, const py::object& object) {
  memory::TripleFilter f;
  if (!subject.is_none()) f.subject = term_from(subject, "subject");
  if (!predicate.is_none()) f.predicate = predicate.cast<std::string>();
  if (!object.is_none()) f.object = term_from(object, "object");
  return f;
}

py::dict node_to(const memory::Node& n) {
  py::dict d;
  d["id"] = n.id;
  d["kind"] = memory::to_string(n.kind);
  d["name"] = n.name;
  d["eid"] = n.eid;
  d["ref_type"] = n.ref_type;
  d["position"] = n.position ? py::cast(std::vector<double>{n.position->x(), n.position->y(), n.position->z()})
                             : py::object(py::none());
  d["create_time"] = n.create_time;
  d["updated_time"] = n.updated_time;
  return d;
}

py::dict event_to(const memory::MemoryEvent& e) {
  py::dict d;
  d["kind"] = memory::to_string(e.kind);
  d["node"] = e.node;
  d["node_kind"] = memory::to_string(e.node_kind);
  d["time"] = e.time;
  d["triple"] = e.triple ? py::object(triple_to(*e.triple)) : py::object(py::none());
  d["archive"] = e.archive;
  return d;
}

}  // namespace

void init_memory(py::module_& m) {
  py::class_<Memory, std::shared_ptr<Memory>>(m, "Memory", "The agent's memory (nodes, triples, queries)")
      .def_property("time", &Memory::time, &Memory::set_time)
      .def(
          "add_node",
          [](Memory& mem, const std::string& kind, const std::string& name, std::optional<Eigen::Vector3d> position,
             std::int64_t eid, const std::string& ref_type) {
            memory::Node n;
            n.kind = kind_from(kind);
            n.name = name;
            n.position = position;
            n.eid = eid;
            n.ref_type = ref_type;
            return mem.add_node(n);
          },
          py::arg("kind"), py::arg("name") = "", py::arg("position") = py::none(), py::arg("eid") = -1,
          py::arg("ref_type") = "", "Adds a node of `kind` (e.g. 'reference_object'); returns its id")
      .def(
          "get_node",
          [](const Memory& mem, NodeId id) -> py::object {
            auto n = mem.get_node(id);
            return n ? py::object(node_to(*n)) : py::object(py::none());
          },
          py::arg("id"), "The node as a dict, or None")
      .def("remove_node", &Memory::remove_node, py::arg("id"))
      .def("set_position", &Memory::set_position, py::arg("id"), py::arg("position"))
      .def(
          "nodes_of_kind", [](const Memory& mem, const std::string& kind) { return mem.nodes_of_kind(kind_from(kind)); },
          py::arg("kind"))
      .def_property_readonly("node_count", &Memory::node_count)
      .def_property_readonly("self_id", &Memory::self_id)
      .def("tag", &Memory::tag, py::arg("node"), py::arg("tag"))
      .def("untag", &Memory::untag, py::arg("node"), py::arg("tag"))
      .def("tags_of", &Memory::tags_of, py::arg("node"))
      .def("nodes_with_tag", &Memory::nodes_with_tag, py::arg("tag"))
      .def(
          "add_triple",
          [](Memory& mem, const py::object& subject, const std::string& predicate, const py::object& object,
             double confidence) {
            memory::Triple t;
            t.subject = term_from(subject, "subject");
            t.predicate = predicate;
            t.object = term_from(object, "object");
            t.confidence = confidence;
            return mem.add_triple(t);
          },
          py::arg("subject"), py::arg("predicate"), py::arg("object"), py::arg("confidence") = 1.0,
          "Adds a fact; subject and object are node ids (int) or texts (str)")
      .def(
          "get_triples",
          [](const Memory& mem, const py::object& s, const py::object& p, const py::object& o) {
            py::list out;
            for (const auto& t : mem.get_triples(filter_from(s, p, o))) out.append(triple_to(t));
            return out;
          },
          py::arg("subject") = py::none(), py::arg("predicate") = py::none(), py::arg("object") = py::none())
      .def(
          "remove_triples",
          [](Memory& mem, const py::object& s, const py::object& p, const py::object& o) {
            return mem.remove_triples(filter_from(s, p, o));
          },
          py::arg("subject") = py::none(), py::arg("predicate") = py::none(), py::arg("object") = py::none())
      .def(
          "query",
          [](const Memory& mem, const py::object& filters, const std::string& speaker, std::optional<double> now,
             std::uint64_t seed) {
            auto q = memory::parse_filters(to_json(filters, "filters"));
            memory::QueryContext ctx{speaker, now ? *now : mem.time(), seed};
            memory::QueryResult r;
            {
              py::gil_scoped_release release;
              r = mem.execute(q, ctx);
            }
            py::dict d;
            d["ids"] = r.ids;
            py::list kinds;
            for (auto k : r.kinds) kinds.append(memory::to_string(k));
            d["kinds"] = kinds;
            d["count"] = r.count;
            py::list values;
            for (const auto& v : r.values) values.append(from_json(v));
            d["values"] = values;
            return d;
          },
          py::arg("filters"), py::arg("speaker") = "", py::arg("now") = py::none(), py::arg("seed") = 0,
          "Runs a droidlet FILTERS dict; returns {'ids', 'kinds', 'count', 'values'}")
      .def(
          "subscribe",
          [](Memory& mem, py::function callback) {
            // The callback runs on whatever thread changes memory (the agent loop runs without
            // the GIL): take the GIL per event and release the function under it too.
            auto fn = keep_alive_function(std::move(callback));
            return mem.subscribe([fn](const memory::MemoryEvent& e) {
              std::string failure;
              {
                py::gil_scoped_acquire gil;
                try {
                  (*fn)(event_to(e));
                  return;
                } catch (py::error_already_set& err) {
                  failure = python_error_text(err);
                }
              }
              throw Error("memory subscriber: " + failure);
            });
          },
          py::arg("callback"), "Calls callback(event_dict) after each change; returns a handle")
      .def("unsubscribe", &Memory::unsubscribe, py::arg("handle"));

  py::class_<memory::SqliteMemory, Memory, std::shared_ptr<memory::SqliteMemory>>(m, "SqliteMemory",
                                                                                 "The SQLite memory (in RAM)")
      .def(py::init<>());
}

}  // namespace droidlet::python
