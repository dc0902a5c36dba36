// RobotMemoryWriter: commits robot perception to memory in one transaction per output.
#include "agents/robot_writer.hpp"

#include <algorithm>
#include <cmath>
#include <functional>

#include "agents/robot_perception.hpp"
#include "droidlet/core/agent_context.hpp"
#include "droidlet/memory/nodes.hpp"

namespace droidlet::agents {

using memory::NodeId;

void RobotMemoryWriter::commit_deduplicated(memory::Memory& m, const perception::PerceptionOutput& out) {
  std::vector<perception::ObjectPercept> seen;
  for (const auto& o : out.objects) {
    bool held = std::find(o.tags.begin(), o.tags.end(), kHeldTag) != o.tags.end();
    if (!held) {
      seen.push_back(o);
      continue;
    }
    // The held object is the known one of that label nearest to the gripper; it jumps there.
    perception::KnownObject* best = nullptr;
    for (auto& k : known_)
      if (k.percept.label == o.label &&
          (!best || perception::horizontal_distance(k.percept.position, o.position) <
                        perception::horizontal_distance(best->percept.position, o.position)))
        best = &k;
    if (!best || (best->percept.position - o.position).squaredNorm() < 1e-10) continue;
    best->percept.position = o.position;
    if (auto n = m.get_node(static_cast<NodeId>(best->id))) {
      n->position = o.position;
      m.update_node(*n);
    }
  }
  auto decisions = matcher_.match_frame(seen, known_);
  for (std::size_t i = 0; i < seen.size(); ++i) {
    const auto& o = seen[i];
    const auto& dec = decisions[i];
    if (dec.is_new) {
      memory::DetectedObjectNode d;
      d.label = o.label;
      d.colour = o.colour;
      d.properties = o.properties;
      d.position = o.position;
      d.bounds = o.bounds;
      NodeId id = m.add(d);
      m.tag(id, "_physical_object");
      for (const auto& t : o.tags) m.tag(id, t);
      perception::KnownObject k;
      k.id = static_cast<std::int64_t>(id);
      k.percept = o;
      known_.push_back(std::move(k));
      continue;
    }
    auto k = std::find_if(known_.begin(), known_.end(), [&](const perception::KnownObject& x) { return x.id == dec.id; });
    if (k == known_.end()) continue;
    // Later views win over a running average: the closest, fullest view is usually the newest.
    double w = 1.0 / std::min(k->views + 1, 3);
    Eigen::Vector3d merged = (1 - w) * k->percept.position + w * o.position;
    ++k->views;
    if ((merged - k->percept.position).squaredNorm() > 1e-10) {
      k->percept.position = merged;
      if (auto n = m.get_node(static_cast<NodeId>(k->id))) {
        n->position = merged;
        if (o.bounds) n->bounds = o.bounds;
        m.update_node(*n);
      }
    } else {
      m.attend(static_cast<NodeId>(k->id));
    }
  }
}

void RobotMemoryWriter::on_commit(AgentContext& ctx, const perception::PerceptionOutput& out) {
  memory::Memory& m = ctx.memory();
  m.set_time(ctx.now());
  m.transaction([&] {
    if (dedup_) commit_deduplicated(m, out);
    for (const auto& o : out.objects) {
      if (dedup_) break;
      auto key = o.source_id >= 0 ? o.source_id : static_cast<std::int64_t>(std::hash<std::string>{}(o.label));
      auto it = objects_.find(key);
      if (it == objects_.end()) {
        memory::DetectedObjectNode d;
        d.label = o.label;
        d.colour = o.colour;
        d.properties = o.properties;
        d.position = o.position;
        d.bounds = o.bounds;
        d.track_id = key;
        if (!o.feature.empty()) d.feature = Eigen::Map<const Eigen::VectorXf>(o.feature.data(), static_cast<Eigen::Index>(o.feature.size()));
        NodeId id = m.add(d);
        m.tag(id, "_physical_object");
        for (const auto& t : o.tags) m.tag(id, t);
        objects_[key] = {id, o.position};
      } else if ((it->second.second - o.position).squaredNorm() > 1e-10) {
        auto n = m.get_node(it->second.first);
        if (n) {
          n->position = o.position;
          if (o.bounds) n->bounds = o.bounds;
          m.update_node(*n);
        }
        it->second.second = o.position;
      } else {
        m.attend(it->second.first);
      }
    }
    for (const auto& e : out.entities) {
      auto& [id, pos] = humans_[e.name];
      if (!id) id = m.player_by_name(e.name);
      if (!id) {
        memory::PlayerNode p;
        p.name = e.name;
        p.eid = e.eid;
        p.position = e.position;
        p.yaw = e.yaw;
        p.ref_type = e.kind;
        id = m.add(p);
      } else if ((pos - e.position).squaredNorm() > 1e-12) {
        auto n = m.get_node(id);
        if (n) {
          n->position = e.position;
          n->yaw = e.yaw;
          m.update_node(*n);
        }
      }
      pos = e.position;
      if (e.look_target) {
        auto& last = looks_[e.name];
        if ((last - *e.look_target).squaredNorm() > 1e-12) {
          m.set_attention(id, *e.look_target);
          last = *e.look_target;
        }
      }
    }
    if (out.self) {
      if ((self_ - out.self->position).squaredNorm() > 1e-12 || std::abs(self_yaw_ - out.self->yaw) > 1e-9) {
        auto n = m.get_node(m.self_id());
        if (n) {
          n->position = out.self->position;
          n->yaw = out.self->yaw;
          n->pitch = out.self->tilt;
          m.update_node(*n);
        }
        self_ = out.self->position;
        self_yaw_ = out.self->yaw;
      }
    }
  });
}

}  // namespace droidlet::agents
