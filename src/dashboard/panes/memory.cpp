// Memory pane (table with search) and memory map: changed nodes are collected from the memory's
// subscriber and sent once per step as one `memory` message with their new rows; details of one
// node (tags, triples, archives) are fetched on click.
#include <algorithm>
#include <cctype>
#include <set>
#include <utility>

#include "dashboard/pane.hpp"
#include "droidlet/runtime/agent.hpp"
#include "droidlet/core/error.hpp"
#include "droidlet/memory/memory.hpp"

namespace droidlet::dashboard {

using json = nlohmann::json;

namespace {

constexpr std::size_t kMaxRowsPerMessage = 500;

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

struct Changes {
  std::set<memory::NodeId> changed, removed;
};

json search(const memory::Memory& mem, const std::string& q_raw, const std::string& kind, std::size_t limit) {
  const std::string q = lower(q_raw);
  json rows = json::array();
  std::size_t total = 0;
  for (auto k : memory::all_node_kinds()) {
    if (!kind.empty() && kind != memory::to_string(k)) continue;
    for (auto id : mem.nodes_of_kind(k)) {
      json row = node_row(mem, id);
      if (row.is_null()) continue;
      if (!q.empty()) {
        std::string hay = lower(row["kind"].get<std::string>() + " " + row["name"].get<std::string>() + " " +
                                row["ref_type"].get<std::string>() + " " + std::to_string(id));
        for (const auto& t : row["tags"]) hay += " " + lower(t.get<std::string>());
        if (hay.find(q) == std::string::npos) continue;
      }
      ++total;
      if (rows.size() < limit) rows.push_back(std::move(row));
    }
  }
  return {{"rows", rows}, {"total", total}};
}

json term(const memory::Memory& mem, const memory::TripleTerm& t) {
  if (!t.is_node()) return {{"text", t.text}};
  auto n = mem.get_node(t.node);
  return {{"node", t.node}, {"name", n ? n->name : std::string()}};
}

json details(const memory::Memory& mem, memory::NodeId id) {
  json row = node_row(mem, id);
  if (row.is_null()) throw NotFoundError("no memory node " + std::to_string(id));
  json triples = json::array();
  auto add = [&](const std::vector<memory::Triple>& ts) {
    for (const auto& t : ts)
      triples.push_back({{"id", t.id}, {"subject", term(mem, t.subject)}, {"predicate", t.predicate},
                         {"object", term(mem, t.object)}, {"confidence", t.confidence}});
  };
  memory::TripleFilter as_subject, as_object;
  as_subject.subject = memory::TripleTerm::of(id);
  as_object.object = memory::TripleTerm::of(id);
  add(mem.get_triples(as_subject));
  add(mem.get_triples(as_object));
  json archives = json::array();
  for (auto a : mem.archives_of(id)) {
    auto n = mem.get_node(a);
    json ar = {{"id", a}, {"tags", mem.archived_tags(a)}, {"time", n ? n->create_time : 0.0}};
    if (n && n->position) ar["position"] = {n->position->x(), n->position->y(), n->position->z()};
    archives.push_back(std::move(ar));
  }
  return {{"node", row}, {"triples", triples}, {"archives", archives}};
}

std::size_t parse_limit(const std::string& s) {
  if (s.empty()) return 200;
  try {
    long v = std::stol(s);
    return static_cast<std::size_t>(std::clamp(v, 1L, 2000L));
  } catch (const std::exception&) {
    throw ParseError("limit must be a number");
  }
}

memory::NodeId parse_id(const json& v) {
  if (v.is_number_integer()) return v.get<memory::NodeId>();
  if (v.is_string()) {
    try {
      return std::stoll(v.get<std::string>());
    } catch (const std::exception&) {
    }
  }
  throw ParseError("needs an integer node 'id'");
}

}  // namespace

void install_memory_pane(PaneContext& ctx) {
  Agent* agent = &ctx.agent;
  memory::Memory* mem = agent->memory();
  if (!mem) return;
  auto changes = std::make_shared<Changes>();
  mem->subscribe([changes](const memory::MemoryEvent& e) {
    if (e.node == 0) return;
    if (e.kind == memory::MemoryEventKind::kDelete) {
      changes->removed.insert(e.node);
      changes->changed.erase(e.node);
    } else {
      changes->changed.insert(e.node);
    }
  });
  DashboardServer* server = &ctx.server;
  ctx.server.add_pump_hook([changes, mem, server] {
    if (changes->changed.empty() && changes->removed.empty()) return;
    if (server->client_count() == 0) {  // nobody to tell; a new browser gets a snapshot anyway
      changes->changed.clear();
      changes->removed.clear();
      return;
    }
    json rows = json::array();
    // A full message leaves the rest of the changes for the next flush: none is dropped.
    auto it = changes->changed.begin();
    for (; it != changes->changed.end() && rows.size() < kMaxRowsPerMessage; ++it) {
      auto k = mem->kind_of(*it);
      if (!k || *k == memory::NodeKind::kChat) continue;  // chats arrive as chat events
      json row = node_row(*mem, *it);
      if (row.is_null() || row.contains("archive_of")) continue;
      rows.push_back(std::move(row));
    }
    changes->changed.erase(changes->changed.begin(), it);
    json removed(std::vector<memory::NodeId>(changes->removed.begin(), changes->removed.end()));
    changes->removed.clear();
    if (rows.empty() && removed.empty()) return;
    json msg = {{"type", "memory"}};
    msg["nodes"] = std::move(rows);
    msg["removed"] = std::move(removed);
    server->broadcast(std::move(msg));
  }, kBulkUpdateMs);
  ctx.snapshot_part("memory", [mem] {
    json rows = json::array();
    for (auto k : memory::all_node_kinds()) {
      if (!memory::is_reference_object(k)) continue;
      for (auto id : mem->nodes_of_kind(k)) rows.push_back(node_row(*mem, id));
    }
    return rows;
  });
  ctx.snapshot_part("self_id", [mem] { return json(mem->self_id()); });
  ctx.server.add_agent_route("GET", "/api/memory/node", [mem](const HttpRequest& r) {
    return json_response(details(*mem, parse_id(json(query_param(r.query, "id")))));
  });
  ctx.server.add_agent_route("GET", "/api/memory", [mem](const HttpRequest& r) {
    return json_response(search(*mem, query_param(r.query, "q"), query_param(r.query, "kind"),
                                parse_limit(query_param(r.query, "limit"))));
  });
  ctx.server.add_message_handler("query_memory", [mem](const json& m) -> json {
    if (m.contains("id")) return details(*mem, parse_id(m["id"]));
    std::string q = m.contains("q") && m["q"].is_string() ? m["q"].get<std::string>() : "";
    std::string kind = m.contains("kind") && m["kind"].is_string() ? m["kind"].get<std::string>() : "";
    return search(*mem, q, kind, 200);
  });
}

}  // namespace droidlet::dashboard
