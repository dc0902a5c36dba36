// Memory: nodes, triples and tags, FILTERS queries (memory::parse_filters + execute), events;
// and Memory backends written in Python (PyMemory forwards the storage hooks to a subclass).
#include <pybind11/eigen.h>
#include <pybind11/functional.h>

#include <cmath>

#include "common.hpp"
#include "droidlet/memory/memory.hpp"
#include "droidlet/memory/nodes.hpp"
#include "droidlet/memory/query.hpp"
#include "droidlet/memory/in_memory_memory.hpp"
#include "droidlet/memory/sqlite_memory.hpp"
#include "droidlet/testing/memory_contract.hpp"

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

std::vector<double> vec3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

Eigen::Vector3d vec3_from(const std::vector<double>& v, const char* what) {
  if (v.size() != 3) throw ConfigError(what, "expected 3 numbers, got " + std::to_string(v.size()));
  return {v[0], v[1], v[2]};
}

bool term_matches(const std::optional<memory::TripleTerm>& want, const memory::TripleTerm& have) {
  if (!want) return true;
  if (want->is_node()) return have.node == want->node;
  return !have.is_node() && have.text == want->text;
}

/// Forwards Memory's storage hooks to a Python subclass; the drivers, the generic FILTERS
/// engine and the default acceleration hooks stay in C++. Arguments are handed to call_hook as
/// C++ values: they become Python objects (copies) only under the GIL it takes, since queries
/// run with the GIL released.
class PyMemory : public Memory {
 public:
  using Memory::Memory;

 protected:
  NodeId on_insert(const memory::Node& node) override {
    return call_hook<Memory>(this, "on_insert", [](const py::object& r, bool found) {
      if (!found) missing("on_insert");
      return r.cast<NodeId>();
    }, node);
  }
  void on_replace(const memory::Node& node) override {
    call_hook<Memory>(this, "on_replace", [](const py::object&, bool found) {
      if (!found) missing("on_replace");
    }, node);
  }
  std::optional<memory::Node> on_get(NodeId id) const override {
    return call_hook<Memory>(this, "on_get", [](const py::object& r, bool found) -> std::optional<memory::Node> {
      if (!found) missing("on_get");
      if (r.is_none()) return std::nullopt;
      return r.cast<memory::Node>();
    }, id);
  }
  std::optional<memory::NodeInfo> on_info(NodeId id) const override {
    // A Python class may leave on_info out: the node's own kind and archive link answer it.
    std::optional<memory::NodeInfo> info;
    bool found = call_hook<Memory>(this, "on_info", [&](const py::object& r, bool has) {
      if (has && !r.is_none()) info = memory::NodeInfo{kind_from(r.attr("kind").cast<std::string>()), r.attr("archive_of").cast<NodeId>()};
      return has;
    }, id);
    if (found) return info;
    auto n = on_get(id);
    if (!n) return std::nullopt;
    return memory::NodeInfo{n->kind, n->archive_of};
  }
  void on_erase(NodeId id) override {
    call_hook<Memory>(this, "on_erase", [](const py::object&, bool found) {
      if (!found) missing("on_erase");
    }, id);
  }
  std::vector<NodeId> on_find(const memory::NodeFilter& f) const override {
    return call_hook<Memory>(this, "on_find", [](const py::object& r, bool found) {
      if (!found) missing("on_find");
      return r.cast<std::vector<NodeId>>();
    }, f);
  }
  std::size_t on_count() const override {
    return call_hook<Memory>(this, "on_count", [](const py::object& r, bool found) {
      if (!found) missing("on_count");
      return r.cast<std::size_t>();
    });
  }
  std::int64_t on_add_triple(const memory::Triple& t) override {
    return call_hook<Memory>(this, "on_add_triple", [](const py::object& r, bool found) {
      if (!found) missing("on_add_triple");
      return r.cast<std::int64_t>();
    }, t);
  }
  std::vector<memory::Triple> on_triples(const memory::TripleFilter& f) const override {
    return call_hook<Memory>(this, "on_triples", [](const py::object& r, bool found) {
      if (!found) missing("on_triples");
      return r.cast<std::vector<memory::Triple>>();
    }, f);
  }
  std::size_t on_remove_triples(const memory::TripleFilter& f) override {
    return call_hook<Memory>(this, "on_remove_triples", [](const py::object& r, bool found) {
      if (!found) missing("on_remove_triples");
      return r.cast<std::size_t>();
    }, f);
  }
  void on_store_archived_tags(NodeId archive, const std::vector<std::string>& tags) override {
    call_hook<Memory>(this, "on_store_archived_tags", [](const py::object&, bool found) {
      if (!found) missing("on_store_archived_tags");
    }, archive, tags);
  }
  std::vector<std::string> on_archived_tags(NodeId archive) const override {
    return call_hook<Memory>(this, "on_archived_tags", [](const py::object& r, bool found) {
      if (!found) missing("on_archived_tags");
      return r.cast<std::vector<std::string>>();
    }, archive);
  }
  std::vector<std::pair<NodeId, Eigen::Vector3d>> on_in_box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) const override {
    return call_hook<Memory>(this, "on_in_box", [](const py::object& r, bool found) {
      if (!found) missing("on_in_box");
      std::vector<std::pair<NodeId, Eigen::Vector3d>> out;
      for (const auto& e : r.cast<std::vector<std::pair<NodeId, std::vector<double>>>>())
        out.emplace_back(e.first, vec3_from(e.second, "on_in_box"));
      return out;
    }, vec3(lo), vec3(hi));
  }

 private:
  [[noreturn]] static void missing(const char* hook) {
    throw LogicError(std::string("memory: the Python class does not define ") + hook);
  }
};

/// Exposes the protected driver a Python constructor calls.
class MemoryPublicist : public Memory {
 public:
  using Memory::open;
};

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
  py::class_<memory::Node>(m, "Node", "A stored memory node, as a backend's hooks see it")
      .def(py::init<>())
      .def_readwrite("id", &memory::Node::id)
      .def_property(
          "kind", [](const memory::Node& n) { return std::string(memory::to_string(n.kind)); },
          [](memory::Node& n, const std::string& k) { n.kind = kind_from(k); })
      .def_readwrite("create_time", &memory::Node::create_time)
      .def_readwrite("updated_time", &memory::Node::updated_time)
      .def_readwrite("attended_time", &memory::Node::attended_time)
      .def_readwrite("archive_of", &memory::Node::archive_of)
      .def_readwrite("name", &memory::Node::name)
      .def_readwrite("eid", &memory::Node::eid)
      .def_readwrite("ref_type", &memory::Node::ref_type)
      .def_readwrite("yaw", &memory::Node::yaw)
      .def_readwrite("pitch", &memory::Node::pitch)
      .def_property(
          "position",
          [](const memory::Node& n) -> py::object { return n.position ? py::cast(vec3(*n.position)) : py::object(py::none()); },
          [](memory::Node& n, std::optional<std::vector<double>> p) {
            n.position = p ? std::optional<Eigen::Vector3d>(vec3_from(*p, "position")) : std::nullopt;
          })
      .def_property(
          "bounds",
          [](const memory::Node& n) -> py::object {
            if (!n.bounds) return py::none();
            return py::make_tuple(vec3(n.bounds->min()), vec3(n.bounds->max()));
          },
          [](memory::Node& n, std::optional<std::pair<std::vector<double>, std::vector<double>>> b) {
            n.bounds = b ? std::optional<Eigen::AlignedBox3d>(Eigen::AlignedBox3d(vec3_from(b->first, "bounds"), vec3_from(b->second, "bounds")))
                         : std::nullopt;
          })
      .def_property(
          "data", [](const memory::Node& n) { return from_json(n.data); },
          [](memory::Node& n, const py::object& v) { n.data = to_json(v, "data"); })
      .def_property(
          "vec", [](const memory::Node& n) { return std::vector<float>(n.vec.data(), n.vec.data() + n.vec.size()); },
          [](memory::Node& n, const std::vector<float>& v) {
            n.vec.resize(static_cast<Eigen::Index>(v.size()));
            for (std::size_t i = 0; i < v.size(); ++i) n.vec[static_cast<Eigen::Index>(i)] = v[i];
          })
      .def("copy", [](const memory::Node& n) { return n; }, "An independent copy (store copies, not the argument)");

  py::class_<memory::Triple>(m, "Triple", "A stored (subject, predicate, object) fact")
      .def(py::init<>())
      .def_readwrite("id", &memory::Triple::id)
      .def_property(
          "subject", [](const memory::Triple& t) { return term_to(t.subject); },
          [](memory::Triple& t, const py::object& v) { t.subject = term_from(v, "subject"); })
      .def_readwrite("predicate", &memory::Triple::predicate)
      .def_property(
          "object", [](const memory::Triple& t) { return term_to(t.object); },
          [](memory::Triple& t, const py::object& v) { t.object = term_from(v, "object"); })
      .def_readwrite("confidence", &memory::Triple::confidence)
      .def("key", [](const memory::Triple& t) { return py::make_tuple(term_to(t.subject), t.predicate, term_to(t.object)); },
           "(subject, predicate, object): triples with the same key are one fact")
      .def("copy", [](const memory::Triple& t) { return t; });

  py::class_<memory::TripleFilter>(m, "TripleFilter", "Which triples a hook reads or removes; None matches anything")
      .def_property_readonly("subject", [](const memory::TripleFilter& f) -> py::object { return f.subject ? term_to(*f.subject) : py::none(); })
      .def_property_readonly("predicate", [](const memory::TripleFilter& f) { return f.predicate; })
      .def_property_readonly("object", [](const memory::TripleFilter& f) -> py::object { return f.object ? term_to(*f.object) : py::none(); })
      .def("matches", [](const memory::TripleFilter& f, const memory::Triple& t) {
        return term_matches(f.subject, t.subject) && (!f.predicate || *f.predicate == t.predicate) && term_matches(f.object, t.object);
      }, py::arg("triple"));

  py::class_<memory::NodeFilter>(m, "NodeFilter", "Which nodes on_find returns; None matches anything")
      .def_property_readonly("archives", [](const memory::NodeFilter& f) { return f.scope == memory::NodeFilter::Scope::kArchives; })
      .def_readonly("archive_of", &memory::NodeFilter::archive_of)
      .def_property_readonly("kind", [](const memory::NodeFilter& f) -> py::object {
        return f.kind ? py::str(memory::to_string(*f.kind)) : py::object(py::none());
      })
      .def_readonly("name", &memory::NodeFilter::name)
      .def_readonly("eid", &memory::NodeFilter::eid)
      .def("matches", [](const memory::NodeFilter& f, const memory::Node& n) {
        bool scope = f.scope == memory::NodeFilter::Scope::kLive ? n.archive_of == 0
                                                                  : n.archive_of != 0 && (!f.archive_of || n.archive_of == f.archive_of);
        return scope && (!f.kind || n.kind == *f.kind) && (!f.name || n.name == *f.name) && (!f.eid || n.eid == *f.eid);
      }, py::arg("node"));

  py::class_<Memory, PyMemory, std::shared_ptr<Memory>>(m, "Memory",
                                                        "The agent's memory (nodes, triples, queries). Subclass it and "
                                                        "define the on_* storage hooks for a backend in Python; call "
                                                        "self.open() at the end of __init__")
      .def(py::init<>())
      .def("open", &MemoryPublicist::open, py::arg("agent_name") = "agent",
           "Finds or creates the self node; a Python backend calls it once its storage is ready")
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
      .def("unsubscribe", &Memory::unsubscribe, py::arg("handle"))
      .def("find_nodes",
           [](const Memory& mem, std::optional<std::string> kind, std::optional<std::string> name) {
             memory::NodeFilter f;
             if (kind) f.kind = kind_from(*kind);
             f.name = name;
             return mem.find_nodes(f);
           },
           py::arg("kind") = py::none(), py::arg("name") = py::none(), "Live nodes of a kind and/or name, in id order")
      .def("archive", &Memory::archive, py::arg("id"), "Snapshots a node; returns the archive id")
      .def("archives_of", &Memory::archives_of, py::arg("id"))
      .def("archived_tags", &Memory::archived_tags, py::arg("archive"))
      .def(
          "nearest",
          [](const Memory& mem, const std::vector<double>& p, std::size_t k) { return mem.nearest(vec3_from(p, "p"), k); },
          py::arg("p"), py::arg("k") = 1, "The k live nodes nearest p, closest first")
      .def(
          "within_radius",
          [](const Memory& mem, const std::vector<double>& p, double r) { return mem.within_radius(vec3_from(p, "p"), r); },
          py::arg("p"), py::arg("radius"))
      .def("add_chat", &Memory::add_chat, py::arg("speaker"), py::arg("text"), py::arg("time"))
      .def(
          "recent_chats",
          [](const Memory& mem, std::size_t n) {
            py::list out;
            for (const auto& c : mem.recent_chats(n)) {
              py::dict d;
              d["id"] = c.id;
              d["speaker"] = c.speaker;
              d["text"] = c.text;
              d["time"] = c.time;
              out.append(d);
            }
            return out;
          },
          py::arg("n"));

  m.def(
      "check_memory_contract", [](Memory& mem) { return droidlet::testing::check_memory_contract(mem); }, py::arg("memory"),
      "Runs the backend contract on a fresh memory; returns one line per failed expectation");

  py::class_<memory::SqliteMemory, Memory, std::shared_ptr<memory::SqliteMemory>>(m, "SqliteMemory",
                                                                                 "The SQLite memory (in RAM)")
      .def(py::init<>());

  py::class_<memory::InMemoryMemory, Memory, std::shared_ptr<memory::InMemoryMemory>>(
      m, "InMemoryMemory", "The memory in standard containers (no SQLite)")
      .def(py::init<>());
}

}  // namespace droidlet::python
