// `droidlet bench memory [--n 1000,10000,100000] [--json] [--seed S]`: the memory workload of
// issue 3 on SqliteMemory and, in the same run, on a hand-written raw SQLite C API baseline
// (one table per kind, the same indexes, prepared statements, bulk insert in one transaction).
#include <sqlite3.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>

#include "cli/bench.hpp"
#include "cli/commands.hpp"
#include "droidlet/runtime/agent.hpp"
#include "droidlet/memory/query.hpp"
#include "droidlet/memory/sqlite_memory.hpp"

namespace droidlet::cli {

namespace {

using Clock = std::chrono::steady_clock;
constexpr int kVocabulary = 100;
constexpr double kWorldSide = 200.0;  // objects are spread uniformly in a cube of this side

double micros(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double, std::micro>(b - a).count(); }

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

std::string tag_name(int i) { return "tag" + std::to_string(i); }

// The workload's random inputs, shared by both implementations so they do the same work.
struct Workload {
  std::vector<Eigen::Vector3d> positions;
  std::vector<std::vector<int>> tags;
  std::vector<int> search_tags;
  std::vector<Eigen::Vector3d> probe_points;
  std::vector<std::pair<std::size_t, int>> tag_ops;  // (object index, extra tag)
  std::vector<std::size_t> lookups;
  Workload(std::size_t n, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0, kWorldSide);
    std::uniform_int_distribution<int> tag(0, kVocabulary - 1), ntags(1, 3);
    std::uniform_int_distribution<std::size_t> obj(0, n - 1);
    for (std::size_t i = 0; i < n; ++i) {
      positions.emplace_back(u(rng), u(rng), u(rng));
      std::vector<int> ts;
      int k = ntags(rng);
      while (static_cast<int>(ts.size()) < k) {
        int t = tag(rng);
        if (std::find(ts.begin(), ts.end(), t) == ts.end()) ts.push_back(t);
      }
      tags.push_back(ts);
    }
    for (int i = 0; i < 200; ++i) {
      search_tags.push_back(tag(rng));
      probe_points.emplace_back(u(rng), u(rng), u(rng));
    }
    for (int i = 0; i < 5000; ++i) tag_ops.emplace_back(obj(rng), tag(rng));
    for (int i = 0; i < 10000; ++i) lookups.push_back(obj(rng));
  }
};

// ---- the raw SQLite baseline --------------------------------------------------------------

class Raw {
 public:
  Raw() {
    sqlite3_open(":memory:", &db_);
    exec("CREATE TABLE objects(id INTEGER PRIMARY KEY, x REAL, y REAL, z REAL);"
         "CREATE VIRTUAL TABLE positions USING rtree(id, minx, maxx, miny, maxy, minz, maxz);"
         "CREATE TABLE triples(id INTEGER PRIMARY KEY, subj INTEGER NOT NULL, pred TEXT NOT NULL, obj_text TEXT NOT NULL,"
         " confidence REAL NOT NULL DEFAULT 1, UNIQUE(subj, pred, obj_text));"
         "CREATE INDEX triples_pred_obj ON triples(pred, obj_text, subj);"
         "CREATE TABLE chats(id INTEGER PRIMARY KEY, speaker TEXT, text TEXT, time REAL);"
         "CREATE INDEX chats_time ON chats(time);");
    insert_obj_ = prep("INSERT INTO objects(x, y, z) VALUES(?1, ?2, ?3)");
    insert_pos_ = prep("INSERT INTO positions VALUES(?1, ?2, ?2, ?3, ?3, ?4, ?4)");
    insert_tag_ = prep("INSERT OR IGNORE INTO triples(subj, pred, obj_text) VALUES(?1, 'has_tag', ?2)");
    delete_tag_ = prep("DELETE FROM triples WHERE subj = ?1 AND pred = 'has_tag' AND obj_text = ?2");
    search_ = prep("SELECT subj FROM triples WHERE pred = 'has_tag' AND obj_text = ?1");
    nearest_ = prep(
        "SELECT r.id, r.minx, r.miny, r.minz FROM positions r WHERE r.minx >= ?1 AND r.maxx <= ?2 AND r.miny >= ?3 "
        "AND r.maxy <= ?4 AND r.minz >= ?5 AND r.maxz <= ?6 AND EXISTS(SELECT 1 FROM triples t WHERE t.subj = r.id "
        "AND t.pred = 'has_tag' AND t.obj_text = ?7)");
    insert_chat_ = prep("INSERT INTO chats(speaker, text, time) VALUES(?1, ?2, ?3)");
    recent_chat_ = prep("SELECT id, speaker, text, time FROM chats WHERE speaker != 'agent' ORDER BY time DESC, id DESC LIMIT 1");
    triples_of_ = prep("SELECT id, subj, pred, obj_text, confidence FROM triples WHERE subj = ?1");
  }
  ~Raw() {
    for (auto* s : {insert_obj_, insert_pos_, insert_tag_, delete_tag_, search_, nearest_, insert_chat_, recent_chat_, triples_of_})
      sqlite3_finalize(s);
    sqlite3_close(db_);
  }
  void exec(const char* sql) { sqlite3_exec(db_, sql, nullptr, nullptr, nullptr); }
  std::int64_t insert(const Eigen::Vector3d& p, const std::vector<std::string>& tags) {
    sqlite3_bind_double(insert_obj_, 1, p.x());
    sqlite3_bind_double(insert_obj_, 2, p.y());
    sqlite3_bind_double(insert_obj_, 3, p.z());
    sqlite3_step(insert_obj_);
    sqlite3_reset(insert_obj_);
    std::int64_t id = sqlite3_last_insert_rowid(db_);
    sqlite3_bind_int64(insert_pos_, 1, id);
    sqlite3_bind_double(insert_pos_, 2, p.x());
    sqlite3_bind_double(insert_pos_, 3, p.y());
    sqlite3_bind_double(insert_pos_, 4, p.z());
    sqlite3_step(insert_pos_);
    sqlite3_reset(insert_pos_);
    for (const auto& t : tags) tag(id, t);
    return id;
  }
  void tag(std::int64_t id, const std::string& t) {
    sqlite3_bind_int64(insert_tag_, 1, id);
    sqlite3_bind_text(insert_tag_, 2, t.data(), static_cast<int>(t.size()), SQLITE_TRANSIENT);
    sqlite3_step(insert_tag_);
    sqlite3_reset(insert_tag_);
  }
  void untag(std::int64_t id, const std::string& t) {
    sqlite3_bind_int64(delete_tag_, 1, id);
    sqlite3_bind_text(delete_tag_, 2, t.data(), static_cast<int>(t.size()), SQLITE_TRANSIENT);
    sqlite3_step(delete_tag_);
    sqlite3_reset(delete_tag_);
  }
  std::vector<std::int64_t> search(const std::string& t) {
    std::vector<std::int64_t> out;
    sqlite3_bind_text(search_, 1, t.data(), static_cast<int>(t.size()), SQLITE_TRANSIENT);
    while (sqlite3_step(search_) == SQLITE_ROW) out.push_back(sqlite3_column_int64(search_, 0));
    sqlite3_reset(search_);
    return out;
  }
  std::int64_t nearest(const Eigen::Vector3d& p, const std::string& t, std::size_t total) {
    double r = 1;
    while (true) {
      double best = 1e300;
      std::int64_t best_id = 0;
      std::size_t rows = 0;
      sqlite3_bind_double(nearest_, 1, p.x() - r);
      sqlite3_bind_double(nearest_, 2, p.x() + r);
      sqlite3_bind_double(nearest_, 3, p.y() - r);
      sqlite3_bind_double(nearest_, 4, p.y() + r);
      sqlite3_bind_double(nearest_, 5, p.z() - r);
      sqlite3_bind_double(nearest_, 6, p.z() + r);
      sqlite3_bind_text(nearest_, 7, t.data(), static_cast<int>(t.size()), SQLITE_TRANSIENT);
      while (sqlite3_step(nearest_) == SQLITE_ROW) {
        ++rows;
        Eigen::Vector3d q(sqlite3_column_double(nearest_, 1), sqlite3_column_double(nearest_, 2), sqlite3_column_double(nearest_, 3));
        double d = (q - p).norm();
        if (d < best) best = d, best_id = sqlite3_column_int64(nearest_, 0);
      }
      sqlite3_reset(nearest_);
      if (best <= r || r > 2 * kWorldSide || rows >= total) return best_id;
      r = best_id ? best * (1 + 1e-9) : 2 * r;  // the best so far bounds the answer
    }
  }
  void add_chat(const std::string& speaker, const std::string& text, double time) {
    sqlite3_bind_text(insert_chat_, 1, speaker.data(), static_cast<int>(speaker.size()), SQLITE_TRANSIENT);
    sqlite3_bind_text(insert_chat_, 2, text.data(), static_cast<int>(text.size()), SQLITE_TRANSIENT);
    sqlite3_bind_double(insert_chat_, 3, time);
    sqlite3_step(insert_chat_);
    sqlite3_reset(insert_chat_);
  }
  struct ChatRow {
    std::int64_t id;
    std::string speaker, text;
    double time;
  };
  std::optional<ChatRow> recent_chat() {
    std::optional<ChatRow> out;
    if (sqlite3_step(recent_chat_) == SQLITE_ROW)
      out = ChatRow{sqlite3_column_int64(recent_chat_, 0), reinterpret_cast<const char*>(sqlite3_column_text(recent_chat_, 1)),
                    reinterpret_cast<const char*>(sqlite3_column_text(recent_chat_, 2)), sqlite3_column_double(recent_chat_, 3)};
    sqlite3_reset(recent_chat_);
    return out;
  }
  struct TripleRow {
    std::int64_t id, subj;
    std::string pred, obj;
    double confidence;
  };
  std::vector<TripleRow> triples_of(std::int64_t id) {
    std::vector<TripleRow> out;
    sqlite3_bind_int64(triples_of_, 1, id);
    while (sqlite3_step(triples_of_) == SQLITE_ROW)
      out.push_back({sqlite3_column_int64(triples_of_, 0), sqlite3_column_int64(triples_of_, 1),
                     reinterpret_cast<const char*>(sqlite3_column_text(triples_of_, 2)),
                     reinterpret_cast<const char*>(sqlite3_column_text(triples_of_, 3)), sqlite3_column_double(triples_of_, 4)});
    sqlite3_reset(triples_of_);
    return out;
  }

 private:
  sqlite3_stmt* prep(const char* sql) {
    sqlite3_stmt* s = nullptr;
    sqlite3_prepare_v2(db_, sql, -1, &s, nullptr);
    return s;
  }
  sqlite3* db_ = nullptr;
  sqlite3_stmt *insert_obj_, *insert_pos_, *insert_tag_, *delete_tag_, *search_, *nearest_, *insert_chat_, *recent_chat_, *triples_of_;
};

struct Row {
  std::string op;
  std::size_t n;
  double median_us;
  double raw_median_us;
};

// Keeps results alive so the compiler cannot drop the work.
std::size_t g_sink = 0;

// Each operation runs on both stores in alternation (memory, raw, memory, raw, ...), so load
// from other processes on the machine hits both sides alike.
void run_n(std::size_t n, std::uint64_t seed, std::vector<Row>& rows) {
  Workload w(n, seed);
  std::vector<std::vector<std::string>> tag_text(n);
  for (std::size_t i = 0; i < n; ++i)
    for (int t : w.tags[i]) tag_text[i].push_back(tag_name(t));

  auto mem = std::make_shared<memory::SqliteMemory>();
  Raw raw;
  std::vector<memory::NodeId> ids(n);
  std::vector<std::int64_t> raw_ids(n);
  std::vector<double> t_insert, t_search, t_nearest, t_chat, t_recent, t_tag, t_triples, t_step;
  std::vector<double> r_insert, r_search, r_nearest, r_chat, r_recent, r_tag, r_triples, r_step;

  // 1. insert N objects with 1-3 tags, each side in one transaction.
  raw.exec("BEGIN");
  mem->transaction([&] {
    for (std::size_t i = 0; i < n; ++i) {
      auto a = Clock::now();
      memory::ReferenceObjectNode o;
      o.position = w.positions[i];
      memory::NodeId id = mem->add(o);
      for (const auto& t : tag_text[i]) mem->tag(id, t);
      ids[i] = id;
      auto b = Clock::now();
      raw_ids[i] = raw.insert(w.positions[i], tag_text[i]);
      auto c = Clock::now();
      t_insert.push_back(micros(a, b));
      r_insert.push_back(micros(b, c));
    }
  });
  raw.exec("COMMIT");

  // 2. tag searches.
  memory::QueryContext ctx;
  for (int t : w.search_tags) {
    memory::Query q;
    q.triples.push_back({"has_tag", tag_name(t), nullptr, std::nullopt, nullptr});
    auto a = Clock::now();
    auto r = mem->execute(q, ctx);
    auto b = Clock::now();
    auto rr = raw.search(tag_name(t));
    auto c = Clock::now();
    t_search.push_back(micros(a, b));
    r_search.push_back(micros(b, c));
    if (r.ids.size() != rr.size()) std::fprintf(stderr, "bench memory: tag search sizes differ (%zu vs %zu)\n", r.ids.size(), rr.size());
    g_sink += r.ids.size() + rr.size();
  }

  // 3. nearest object with tag T to p.
  std::size_t disagree = 0;
  for (std::size_t i = 0; i < w.search_tags.size(); ++i) {
    memory::Query q;
    q.triples.push_back({"has_tag", tag_name(w.search_tags[i]), nullptr, std::nullopt, nullptr});
    memory::Selector sel;
    memory::LocationRef loc;
    loc.kind = memory::LocationRef::Kind::kCoordinates;
    loc.coordinates = w.probe_points[i];
    sel.location = loc;
    sel.quantity = memory::Selector::Quantity::kArgval;
    sel.polarity_max = false;
    sel.argval_quantity.kind = memory::Attribute::Kind::kLinearExtent;
    sel.argval_quantity.relative_direction = "AWAY";
    sel.argval_quantity.source = loc;
    q.selector = sel;
    auto a = Clock::now();
    auto r = mem->execute(q, ctx);
    auto b = Clock::now();
    auto id = raw.nearest(w.probe_points[i], tag_name(w.search_tags[i]), n);
    auto c = Clock::now();
    t_nearest.push_back(micros(a, b));
    r_nearest.push_back(micros(b, c));
    // Both stores number objects in insertion order after their own first rows.
    if (id && !r.ids.empty() && (r.ids[0] - ids[0]) != (id - raw_ids[0])) ++disagree;
  }
  if (disagree) std::fprintf(stderr, "bench memory: %zu nearest-with-tag answers differ from the baseline\n", disagree);

  // 4. chats: insert 10,000, then the most recent incoming one 1,000 times.
  for (int i = 0; i < 10000; ++i) {
    std::string speaker = i % 2 ? "alice" : kAgentSpeaker;
    std::string text = "chat number " + std::to_string(i);
    auto a = Clock::now();
    mem->add_chat(speaker, text, i * 0.1);
    auto b = Clock::now();
    raw.add_chat(speaker, text, i * 0.1);
    auto c = Clock::now();
    t_chat.push_back(micros(a, b));
    r_chat.push_back(micros(b, c));
  }
  for (int i = 0; i < 1000; ++i) {
    auto a = Clock::now();
    auto m = mem->most_recent_incoming_chat();
    auto b = Clock::now();
    auto rc = raw.recent_chat();
    auto c = Clock::now();
    t_recent.push_back(micros(a, b));
    r_recent.push_back(micros(b, c));
    g_sink += (m ? m->text.size() : 0) + (rc ? rc->text.size() : 0);
  }

  // 5. 10,000 tag/untag calls and 10,000 get_triples(subject).
  for (const auto& [obj, t] : w.tag_ops) {
    std::string extra = "extra" + std::to_string(t);
    auto a = Clock::now();
    mem->tag(ids[obj], extra);
    auto b = Clock::now();
    raw.tag(raw_ids[obj], extra);
    auto c = Clock::now();
    mem->untag(ids[obj], extra);
    auto d = Clock::now();
    raw.untag(raw_ids[obj], extra);
    auto e = Clock::now();
    t_tag.push_back(micros(a, b));
    r_tag.push_back(micros(b, c));
    t_tag.push_back(micros(c, d));
    r_tag.push_back(micros(d, e));
  }
  for (std::size_t obj : w.lookups) {
    auto a = Clock::now();
    auto ts = mem->get_triples({memory::TripleTerm::of(ids[obj]), std::nullopt, std::nullopt});
    auto b = Clock::now();
    auto rt = raw.triples_of(raw_ids[obj]);
    auto c = Clock::now();
    t_triples.push_back(micros(a, b));
    r_triples.push_back(micros(b, c));
    g_sink += ts.size() + rt.size();
  }

  // 6. idle agent steps over the full memory; baseline: the same loop with no memory.
  {
    Agent with_memory, bare;
    with_memory.set_memory(mem);
    for (int i = 0; i < 2000; ++i) {
      auto a = Clock::now();
      with_memory.step();
      auto b = Clock::now();
      bare.step();
      auto c = Clock::now();
      t_step.push_back(micros(a, b));
      r_step.push_back(micros(b, c));
    }
  }
  rows.push_back({"insert", n, median(t_insert), median(r_insert)});
  rows.push_back({"tag_search", n, median(t_search), median(r_search)});
  rows.push_back({"nearest_with_tag", n, median(t_nearest), median(r_nearest)});
  rows.push_back({"chat_insert", n, median(t_chat), median(r_chat)});
  rows.push_back({"recent_chat", n, median(t_recent), median(r_recent)});
  rows.push_back({"tag_untag", n, median(t_tag), median(r_tag)});
  rows.push_back({"get_triples", n, median(t_triples), median(r_triples)});
  rows.push_back({"agent_step", n, median(t_step), median(r_step)});
}

// droidlet's Python memory, same workload, N = 100,000 (from issue 3), in µs.
double droidlet_reference(const std::string& op) {
  if (op == "insert") return 343;
  if (op == "tag_search") return 46000;
  if (op == "nearest_with_tag") return 120000;
  if (op == "tag_untag") return 83;
  if (op == "chat_insert") return 35;
  if (op == "agent_step") return 188;
  return 0;
}

}  // namespace

int bench_memory(const std::vector<std::string>& args) {
  bool json = false;
  std::vector<std::size_t> ns = {1000, 10000, 100000};
  std::uint64_t seed = 1;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--json") {
      json = true;
    } else if (args[i] == "--n" && i + 1 < args.size()) {
      ns.clear();
      std::stringstream in(args[++i]);
      std::string part;
      while (std::getline(in, part, ',')) {
        try {
          std::size_t used = 0;
          long long v = std::stoll(part, &used);
          if (used != part.size() || v < 1) throw std::invalid_argument(part);
          ns.push_back(static_cast<std::size_t>(v));
        } catch (const std::exception&) {
          return usage_error("bench memory: --n takes positive counts separated by commas, got '" + part + "'");
        }
      }
      if (ns.empty()) return usage_error("bench memory: --n needs at least one count");
    } else if (args[i] == "--seed" && i + 1 < args.size()) {
      seed = std::stoull(args[++i]);
    } else {
      return usage_error("bench memory: unknown argument '" + args[i] + "'");
    }
  }
  std::vector<Row> rows;
  for (std::size_t n : ns) run_n(n, seed, rows);
  if (json) {
    nlohmann::json out = {{"rows", nlohmann::json::array()}};
    for (const auto& r : rows)
      out["rows"].push_back({{"op", r.op}, {"n", r.n}, {"median_us", r.median_us}, {"raw_median_us", r.raw_median_us},
                             {"ratio", r.raw_median_us > 0 ? r.median_us / r.raw_median_us : 0.0}});
    std::printf("%s\n", out.dump().c_str());
    return 0;
  }
  std::printf("memory benchmark: SqliteMemory vs raw SQLite C API (median per op; agent_step baseline = agent with no memory)\n");
  std::printf("%-18s %8s %12s %12s %12s %8s %14s\n", "op", "N", "median us", "ops/s", "raw us", "ratio", "vs droidlet");
  for (const auto& r : rows) {
    double ref = r.n == 100000 ? droidlet_reference(r.op) : 0;
    std::string vs = ref > 0 ? fmt::format("{:.0f}x faster", ref / std::max(r.median_us, 1e-9)) : "";
    std::printf("%-18s %8zu %12.2f %12.0f %12.2f %8.2f %14s\n", r.op.c_str(), r.n, r.median_us,
                r.median_us > 0 ? 1e6 / r.median_us : 0.0, r.raw_median_us,
                r.raw_median_us > 0 ? r.median_us / r.raw_median_us : 0.0, vs.c_str());
  }
  return g_sink == 0 ? 1 : 0;
}

}  // namespace droidlet::cli
