// The voxel memory writer.
#include "agents/voxel_writer.hpp"

#include <set>

#include "droidlet/core/agent_context.hpp"
#include "droidlet/memory/nodes.hpp"
#include "droidlet/geometry/block_types.hpp"

namespace droidlet::agents {

using memory::NodeId;

namespace {
bool boring(const std::string& block) {
  static const std::set<std::string> kGround = {"dirt", "grass", "stone", "bedrock", "sand", "gravel", "cobblestone"};
  return kGround.count(block) > 0;
}

memory::Cell cell_key(const Eigen::Vector3i& c) { return {c.x(), c.y(), c.z()}; }
}  // namespace

NodeId VoxelMemoryWriter::owner(const Eigen::Vector3i& cell) const {
  auto it = owner_.find(cell);
  return it == owner_.end() ? 0 : it->second;
}

void VoxelMemoryWriter::adopt(memory::Memory& m, NodeId object) {
  auto v = m.get<memory::VoxelObjectNode>(object);
  if (!v) return;
  for (const auto& [c, _] : v->blocks) owner_[Eigen::Vector3i(c[0], c[1], c[2])] = object;
}

memory::VoxelObjectNode* VoxelMemoryWriter::pending(memory::Memory& m, NodeId id) {
  if (auto it = pending_.find(id); it != pending_.end()) return &it->second;
  auto v = m.get<memory::VoxelObjectNode>(id);
  if (!v) return nullptr;
  return &pending_.emplace(id, std::move(*v)).first->second;
}

void VoxelMemoryWriter::drop(memory::Memory& m, NodeId id) {
  pending_.erase(id);
  build_of_.erase(id);
  m.remove_node(id);
}

void VoxelMemoryWriter::flush(memory::Memory& m) {
  for (auto& [id, v] : pending_) m.update(v);
  pending_.clear();
}

void VoxelMemoryWriter::apply_change(memory::Memory& m, const Eigen::Vector3i& cell, const std::string& before,
                                     const std::string& after, bool agent_placed) {
  change(m, cell, before, after, agent_placed);
  flush(m);
}

// One change, with the objects it touches kept in pending_ until flush(): an object growing by one
// block per change is read and written once per batch, not once per block (which made loading a
// box of n blocks cost n^2).
void VoxelMemoryWriter::change(memory::Memory& m, const Eigen::Vector3i& cell, const std::string& before,
                               const std::string& after, bool agent_placed, std::uint64_t build) {
  if (before != "air") {
    if (NodeId o = owner(cell)) {
      owner_.erase(cell);
      if (auto* v = pending(m, o)) {
        v->blocks.erase(cell_key(cell));
        if (v->blocks.empty()) drop(m, o);
      }
    }
  }
  if (after == "air") return;
  if (cell.y() <= ground_top_ && boring(after)) return;
  std::set<NodeId> near;
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dz = -1; dz <= 1; ++dz) {
        if (!dx && !dy && !dz) continue;
        NodeId o = owner(cell + Eigen::Vector3i(dx, dy, dz));
        if (!o) continue;
        // A build's block joins its own build only; any other block joins anything but a build.
        auto b = build_of_.find(o);
        if ((b == build_of_.end() ? 0 : b->second) == build) near.insert(o);
      }
  if (near.empty()) {
    memory::VoxelObjectNode v;
    v.blocks[cell_key(cell)] = after;
    v.agent_placed = agent_placed;
    v.player_placed = !agent_placed;
    NodeId id = m.add(v);
    if (build) build_of_[id] = build;
    for (const char* t : {"_block_object", "VOXEL_OBJECT", "_physical_object", "_destructible", "_not_location"}) m.tag(id, t);
    std::string colour = geometry::colour_of(after);
    if (!colour.empty()) m.add_triple({0, memory::TripleTerm::of(id), "has_colour", memory::TripleTerm::of(colour), 1.0});
    owner_[cell] = id;
    return;
  }
  NodeId keep = *near.begin();
  auto* v = pending(m, keep);
  if (!v) return;
  v->blocks[cell_key(cell)] = after;
  owner_[cell] = keep;
  for (auto it = std::next(near.begin()); it != near.end(); ++it) {
    // Two objects joined: one object with every block and every tag of both.
    auto* other = pending(m, *it);
    if (!other) continue;
    for (const auto& [c, b] : other->blocks) {
      v->blocks[c] = b;
      owner_[Eigen::Vector3i(c[0], c[1], c[2])] = keep;
    }
    for (const auto& t : m.get_triples({memory::TripleTerm::of(*it), std::nullopt, std::nullopt}))
      m.add_triple({0, memory::TripleTerm::of(keep), t.predicate, t.object, t.confidence});
    if (v->name.empty()) v->name = other->name;
    drop(m, *it);
    v = pending(m, keep);  // the map may have rehashed
  }
  if (std::string colour = geometry::colour_of(after); !colour.empty() && !m.has_colour(keep, colour))
    m.add_triple({0, memory::TripleTerm::of(keep), "has_colour", memory::TripleTerm::of(colour), 1.0});
}

void VoxelMemoryWriter::on_commit(AgentContext& ctx, const perception::PerceptionOutput& out) {
  memory::Memory& m = ctx.memory();
  m.set_time(ctx.now());
  auto moved = [](const Seen& s, const Eigen::Vector3d& p, double yaw, double pitch) {
    return (s.position - p).squaredNorm() > 1e-12 || std::abs(s.yaw - yaw) > 1e-9 || std::abs(s.pitch - pitch) > 1e-9;
  };
  m.transaction([&] {
    for (const auto& c : out.voxel_changes) {
      const bool by_agent = c.cause == kAgentSpeaker;
      // The ledger, not the cause, says which build: a game server may not report who placed it.
      const std::uint64_t build = ledger_ && c.after != "air" ? ledger_->take(c.cell) : 0;
      change(m, c.cell, c.before, c.after, by_agent, build);
    }
    flush(m);
    for (const auto& e : out.entities) {
      if (e.kind == "player" || e.kind == "human") {
        Seen& s = players_[e.name];
        if (!s.id) s.id = m.player_by_name(e.name);
        if (!s.id) {
          memory::PlayerNode p;
          p.name = e.name;
          p.eid = e.eid;
          p.position = e.position;
          p.yaw = e.yaw;
          p.pitch = e.pitch;
          p.ref_type = e.kind;
          s.id = m.add(p);
        } else if (moved(s, e.position, e.yaw, e.pitch)) {
          auto n = m.get_node(s.id);
          if (n) {
            n->position = e.position;
            n->yaw = e.yaw;
            n->pitch = e.pitch;
            m.update_node(*n);
          }
        }
        s.position = e.position;
        s.yaw = e.yaw;
        s.pitch = e.pitch;
        if (e.look_target) {
          auto it = attention_.find(e.name);
          if (it == attention_.end() || (it->second - *e.look_target).squaredNorm() > 1e-12) {
            m.set_attention(s.id, *e.look_target);
            attention_[e.name] = *e.look_target;
          }
        }
      } else if (e.kind == "mob") {
        Seen& s = mobs_[e.eid];
        if (!s.id) {
          memory::MobNode mob;
          mob.eid = e.eid;
          mob.mob_type = e.name;
          mob.position = e.position;
          s.id = m.add(mob);
          s.position = e.position;
        } else if ((s.position - e.position).squaredNorm() > 1e-12) {
          m.set_position(s.id, e.position);
          s.position = e.position;
        }
      }
    }
    for (const auto& a : out.attention) {
      Seen& s = players_[a.who];
      if (!s.id) s.id = m.player_by_name(a.who);
      if (!s.id) continue;
      auto it = attention_.find(a.who);
      if (it == attention_.end() || (it->second - a.target).squaredNorm() > 1e-12) {
        m.set_attention(s.id, a.target, a.how);
        attention_[a.who] = a.target;
      }
    }
    if (out.self && moved(self_, out.self->position, out.self->yaw, out.self->pitch)) {
      auto n = m.get_node(m.self_id());
      if (n) {
        n->position = out.self->position;
        n->yaw = out.self->yaw;
        n->pitch = out.self->pitch;
        m.update_node(*n);
      }
      self_.position = out.self->position;
      self_.yaw = out.self->yaw;
      self_.pitch = out.self->pitch;
    }
  });
}

}  // namespace droidlet::agents
