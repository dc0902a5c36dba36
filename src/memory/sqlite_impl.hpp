#pragma once
// SqliteMemory's state, shared by the storage hooks (sqlite_memory.cpp) and the query engine
// (sqlite_query.cpp).
#include <unordered_map>

#include "droidlet/memory/sqlite_memory.hpp"
#include "memory/sqlite_db.hpp"

namespace droidlet::memory {

/// What the backend keeps in process about every node: kind, archive link, whether it has a
/// position in the R*Tree. Loaded at open, so kind tests never touch SQL.
struct NodeMeta {
  NodeKind kind = NodeKind::kReferenceObject;
  NodeId archive_of = 0;
  bool has_pos = false;
  bool archive() const { return archive_of != 0; }
};

struct SqliteMemory::Impl {
  explicit Impl(Config c) : config(std::move(c)), db(config.path) {}
  Config config;
  mutable detail::Db db;
  NodeId self = 0;
  std::unordered_map<NodeId, NodeMeta> meta;
  std::size_t live_count = 0;
  std::size_t positioned = 0;
  Eigen::Vector3d world_lo = Eigen::Vector3d::Constant(1e300);
  Eigen::Vector3d world_hi = Eigen::Vector3d::Constant(-1e300);

  const NodeMeta* find(NodeId id) const {
    auto it = meta.find(id);
    return it == meta.end() ? nullptr : &it->second;
  }
  void grow_world(const Eigen::Vector3d& p) {
    world_lo = world_lo.cwiseMin(p);
    world_hi = world_hi.cwiseMax(p);
  }
  /// Rebuilds `meta` and the counters from the tables (after open or a rollback).
  void reload_meta();
};

}  // namespace droidlet::memory
