#pragma once
// SqliteMemory's state, shared by the storage code (sqlite_memory.cpp) and the query engine
// (sqlite_query.cpp).
#include <map>
#include <unordered_map>

#include "droidlet/memory/sqlite_memory.hpp"
#include "memory/sqlite_db.hpp"

namespace droidlet::memory {

/// What the engine keeps in process about every node: kind, archive flag, whether it has a
/// position in the R*Tree. Loaded at open, so kind tests never touch SQL.
struct NodeMeta {
  NodeKind kind = NodeKind::kReferenceObject;
  bool archive = false;
  bool has_pos = false;
};

struct SqliteMemory::Impl {
  explicit Impl(Config c) : config(std::move(c)), db(config.path) {}
  Config config;
  mutable detail::Db db;
  double now = 0;
  NodeId self = 0;
  std::unordered_map<NodeId, NodeMeta> meta;
  std::size_t live_count = 0;
  std::size_t positioned = 0;
  Eigen::Vector3d world_lo = Eigen::Vector3d::Constant(1e300);
  Eigen::Vector3d world_hi = Eigen::Vector3d::Constant(-1e300);
  std::map<int, MemorySubscriber> subscribers;
  int next_handle = 1;
  ForgetPolicy policy;
  double last_forget = -1e300;
  int tx_depth = 0;

  const NodeMeta* find(NodeId id) const {
    auto it = meta.find(id);
    return it == meta.end() ? nullptr : &it->second;
  }
  void grow_world(const Eigen::Vector3d& p) {
    world_lo = world_lo.cwiseMin(p);
    world_hi = world_hi.cwiseMax(p);
  }
  void notify(const MemoryEvent& e) const {
    if (subscribers.empty()) return;
    auto subs = subscribers;  // a subscriber may unsubscribe while being called
    for (auto& [_, fn] : subs) fn(e);
  }
  bool has_subscribers() const { return !subscribers.empty(); }
  /// Rebuilds `meta` and the counters from the tables (after open or a rollback).
  void reload_meta();
};

/// Begins a transaction unless one is open; commits on commit(), rolls back otherwise.
class TxGuard {
 public:
  explicit TxGuard(SqliteMemory::Impl& m) : m_(m), own_(m.tx_depth == 0) {
    if (own_) m_.db.exec("BEGIN");
    ++m_.tx_depth;
  }
  ~TxGuard() {
    --m_.tx_depth;
    if (own_ && !done_) {
      try {
        m_.db.exec("ROLLBACK");
        m_.reload_meta();
      } catch (...) {
      }
    }
  }
  void commit() {
    if (own_) m_.db.exec("COMMIT");
    done_ = true;
  }
  TxGuard(const TxGuard&) = delete;
  TxGuard& operator=(const TxGuard&) = delete;

 private:
  SqliteMemory::Impl& m_;
  bool own_;
  bool done_ = false;
};

}  // namespace droidlet::memory
