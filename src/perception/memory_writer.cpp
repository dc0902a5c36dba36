// MemoryWriter: commits perception outputs to memory in one transaction per output. The robot
// agents' writer until it was made a component; the logic is theirs, now reachable by name.
#include "droidlet/perception/memory_writer.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <functional>
#include <unordered_map>
#include <utility>
#include <vector>

#include "droidlet/core/agent_context.hpp"
#include "droidlet/core/config.hpp"
#include "droidlet/memory/memory.hpp"
#include "droidlet/memory/nodes.hpp"
#include "droidlet/perception/dedup.hpp"
#include "droidlet/perception/gestures.hpp"

namespace droidlet::perception {

using memory::Node;
using memory::NodeId;

void MemoryWriter::Config::load(ConfigReader& r) {
  r.get("dedup", dedup)
      .get("max_distance", max_distance)
      .get("max_height_difference", max_height_difference)
      .get("size_relative_distance", size_relative_distance);
  r.get("carried_tag", carried_tag)
      .get("identity_similarity", identity_similarity)
      .get("pointing_reach", pointing_reach);
  if (!(pointing_reach > 0))
    throw ConfigError(json_path(r.path(), "pointing_reach"), "must be > 0");
  if (!(identity_similarity > 0 && identity_similarity <= 1))
    throw ConfigError(json_path(r.path(), "identity_similarity"), "must be in (0, 1]");
  if (!(max_distance > 0)) throw ConfigError(json_path(r.path(), "max_distance"), "must be > 0");
  if (!(size_relative_distance >= 0))
    throw ConfigError(json_path(r.path(), "size_relative_distance"), "must be >= 0");
  if (!(max_height_difference > 0))
    throw ConfigError(json_path(r.path(), "max_height_difference"), "must be > 0");
}

struct MemoryWriter::Impl {
  Config config;
  ObjectMatcher matcher;
  std::vector<KnownObject> known;
  std::unordered_map<std::int64_t, std::pair<NodeId, Eigen::Vector3d>> objects;
  std::unordered_map<std::string, std::pair<NodeId, Eigen::Vector3d>> humans;
  std::unordered_map<std::string, Eigen::Vector3d> looks;
  std::unordered_map<NodeId, NodeId> poses;  // person node -> its pose node
  Eigen::Vector3d self = Eigen::Vector3d::Constant(1e300);
  double self_yaw = 1e300;
  std::size_t created = 0;

  static MatchConfig match_config(const Config& c) {
    MatchConfig m;
    m.max_distance = c.max_distance;
    m.max_height_difference = c.max_height_difference;
    m.size_relative_distance = c.size_relative_distance;
    return m;
  }
  explicit Impl(Config c) : config(std::move(c)), matcher(match_config(config)) {}

  bool carried(const ObjectPercept& o) const {
    return !config.carried_tag.empty() &&
           std::find(o.tags.begin(), o.tags.end(), config.carried_tag) != o.tags.end();
  }

  NodeId add_object(memory::Memory& m, const ObjectPercept& o, std::int64_t track) {
    memory::DetectedObjectNode d;
    d.label = o.label;
    d.colour = o.colour;
    d.properties = o.properties;
    d.position = o.position;
    d.bounds = o.bounds;
    d.track_id = track;
    if (!o.feature.empty())
      d.feature = Eigen::Map<const Eigen::VectorXf>(o.feature.data(),
                                                    static_cast<Eigen::Index>(o.feature.size()));
    const NodeId id = m.add(d);
    m.tag(id, "_physical_object");
    for (const auto& t : o.tags) m.tag(id, t);
    ++created;
    return id;
  }

  void commit_deduplicated(memory::Memory& m, const PerceptionOutput& out) {
    std::vector<ObjectPercept> seen;
    for (const auto& o : out.objects) {
      if (!carried(o)) {
        seen.push_back(o);
        continue;
      }
      // The carried object is the known one of that label nearest to the gripper; it jumps there.
      KnownObject* best = nullptr;
      for (auto& k : known)
        if (k.percept.label == o.label &&
            (!best || horizontal_distance(k.percept.position, o.position) <
                          horizontal_distance(best->percept.position, o.position)))
          best = &k;
      if (!best || (best->percept.position - o.position).squaredNorm() < 1e-10) continue;
      best->percept.position = o.position;
      if (auto n = m.get_node(static_cast<NodeId>(best->id))) {
        n->position = o.position;
        m.update_node(*n);
      }
    }
    const auto decisions = matcher.match_frame(seen, known);
    std::vector<NodeId> ids(seen.size(), 0);
    for (std::size_t i = 0; i < seen.size(); ++i) {
      const auto& o = seen[i];
      const auto& dec = decisions[i];
      if (dec.is_new) {
        KnownObject k;
        k.id = static_cast<std::int64_t>(add_object(m, o, o.track_id));
        k.percept = o;
        inherit_identity(m, k);
        ids[i] = static_cast<NodeId>(k.id);
        known.push_back(std::move(k));
        continue;
      }
      auto k = std::find_if(known.begin(), known.end(),
                            [&](const KnownObject& x) { return x.id == dec.id; });
      if (k == known.end()) continue;
      ids[i] = static_cast<NodeId>(k->id);
      // The first view that shows the face gives the object its identity (a person may first be
      // seen from behind, or with the face hidden).
      if (k->percept.feature.empty() && !o.feature.empty()) {
        k->percept.feature = o.feature;
        inherit_identity(m, *k);
      }
      // Later views win over a running average: the closest, fullest view is usually the newest.
      const double w = 1.0 / std::min(k->views + 1, 3);
      const Eigen::Vector3d merged = (1 - w) * k->percept.position + w * o.position;
      ++k->views;
      if (o.bounds) k->percept.bounds = o.bounds;  // the radius follows the object's latest extent
      if ((merged - k->percept.position).squaredNorm() > 1e-10) {
        k->percept.position = merged;
        if (auto n = m.get_node(static_cast<NodeId>(k->id))) {
          n->position = merged;
          if (o.bounds) n->bounds = o.bounds;
          m.update_node(*n);
        }
      } else {
        m.attend(static_cast<NodeId>(k->id));  // last seen
      }
    }
    commit_poses(m, out, seen, ids);
  }

  // Each pose belongs to the person percept of the same output whose box it was computed on
  // (largest overlap): its keypoints become that person's pose node, and the gestures they show
  // become tags on both ("is anyone waving" is then a memory question); a pointing arm's ray
  // becomes the person's attention ("point").
  void commit_poses(memory::Memory& m, const PerceptionOutput& out,
                    const std::vector<ObjectPercept>& seen, const std::vector<NodeId>& ids) {
    for (std::size_t p = 0; p < out.poses.size(); ++p) {
      const auto& pose = out.poses[p];
      if (!pose.box) continue;
      std::size_t best = seen.size();
      double best_iou = 0.5;
      for (std::size_t i = 0; i < seen.size(); ++i) {
        if (!seen[i].box || !ids[i]) continue;
        const double v = box_iou(*pose.box, *seen[i].box);
        if (v > best_iou) best_iou = v, best = i;
      }
      if (best == seen.size())
        continue;  // its person was not written (e.g. carried): no orphan pose
      const NodeId person = ids[best];
      memory::HumanPoseNode node;
      node.keypoints = pose.keypoints;
      node.position = seen[best].position;
      node.track_id = static_cast<std::int64_t>(person);
      NodeId& pose_id = poses[person];
      if (pose_id) {
        if (auto n = m.get_node(pose_id)) {
          node.id = pose_id;
          Node updated = node.to_node();
          updated.create_time = n->create_time;
          m.update_node(updated);
        } else {
          pose_id = 0;
        }
      }
      if (!pose_id) {
        pose_id = m.add(node);
        memory::Triple t;
        t.subject = memory::TripleTerm::of(pose_id);
        t.predicate = "pose_of";
        t.object = memory::TripleTerm::of(person);
        m.add_triple(t);
      }
      const Gestures g = read_gestures(pose.keypoints);
      for (NodeId id : {person, pose_id}) {
        set_tag(m, id, "waving", g.waving);
        set_tag(m, id, "pointing", g.pointing.has_value());
      }
      if (const auto* ray = out.extra.contains("pointing") ? &out.extra["pointing"] : nullptr;
          ray && g.pointing && ray->contains(std::to_string(p))) {
        const auto& r = (*ray)[std::to_string(p)];
        const Eigen::Vector3d from(r["from"][0].get<double>(), r["from"][1].get<double>(),
                                   r["from"][2].get<double>());
        const Eigen::Vector3d dir(r["direction"][0].get<double>(), r["direction"][1].get<double>(),
                                  r["direction"][2].get<double>());
        m.set_attention(person, from + config.pointing_reach * dir, "point");
      }
    }
  }

  static void set_tag(memory::Memory& m, NodeId id, const std::string& tag, bool on) {
    if (on && !m.has_tag(id, tag)) m.tag(id, tag);
    if (!on && m.has_tag(id, tag)) m.untag(id, tag);
  }

  static double box_iou(const Box2& a, const Box2& b) {
    const double ix = std::max(0.0, std::min(a.x1, b.x1) - std::max(a.x0, b.x0));
    const double iy = std::max(0.0, std::min(a.y1, b.y1) - std::max(a.y0, b.y0));
    const double inter = ix * iy, uni = a.width() * a.height() + b.width() * b.height() - inter;
    return uni > 0 ? inter / uni : 0;
  }

  static double cosine(const std::vector<float>& a, const std::vector<float>& b) {
    if (a.empty() || a.size() != b.size()) return -1;
    double ab = 0, aa = 0, bb = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
      ab += double(a[i]) * b[i], aa += double(a[i]) * a[i], bb += double(b[i]) * b[i];
    return aa > 0 && bb > 0 ? ab / std::sqrt(aa * bb) : -1;
  }

  // The tags others gave the most similar known object of the same label (never the writer's
  // own, which every view carries), copied to the new one.
  void inherit_identity(memory::Memory& m, const KnownObject& fresh) {
    if (fresh.percept.feature.empty()) return;
    const KnownObject* best = nullptr;
    double best_sim = config.identity_similarity;
    for (const auto& k : known) {
      if (k.id == fresh.id || k.percept.label != fresh.percept.label) continue;
      const double sim = cosine(k.percept.feature, fresh.percept.feature);
      if (sim >= best_sim) best_sim = sim, best = &k;
    }
    if (!best) return;
    const auto& own = best->percept.tags;
    for (const auto& t : m.tags_of(static_cast<NodeId>(best->id)))
      if (!t.empty() && t[0] != '_' && std::find(own.begin(), own.end(), t) == own.end())
        m.tag(static_cast<NodeId>(fresh.id), t);
  }

  void commit_keyed(memory::Memory& m, const PerceptionOutput& out) {
    for (const auto& o : out.objects) {
      const auto key = o.source_id >= 0
                           ? o.source_id
                           : static_cast<std::int64_t>(std::hash<std::string>{}(o.label));
      auto it = objects.find(key);
      if (it == objects.end()) {
        objects[key] = {add_object(m, o, key), o.position};
      } else if ((it->second.second - o.position).squaredNorm() > 1e-10) {
        if (auto n = m.get_node(it->second.first)) {
          n->position = o.position;
          if (o.bounds) n->bounds = o.bounds;
          m.update_node(*n);
        }
        it->second.second = o.position;
      } else {
        m.attend(it->second.first);
      }
    }
  }

  void commit_people_and_self(memory::Memory& m, const PerceptionOutput& out) {
    for (const auto& e : out.entities) {
      auto& [id, pos] = humans[e.name];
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
        if (auto n = m.get_node(id)) {
          n->position = e.position;
          n->yaw = e.yaw;
          m.update_node(*n);
        }
      }
      pos = e.position;
      if (e.look_target) {
        auto& last = looks[e.name];
        if ((last - *e.look_target).squaredNorm() > 1e-12) {
          m.set_attention(id, *e.look_target);
          last = *e.look_target;
        }
      }
    }
    if (out.self) {
      if ((self - out.self->position).squaredNorm() > 1e-12 ||
          std::abs(self_yaw - out.self->yaw) > 1e-9) {
        if (auto n = m.get_node(m.self_id())) {
          n->position = out.self->position;
          n->yaw = out.self->yaw;
          n->pitch = out.self->tilt;
          m.update_node(*n);
        }
        self = out.self->position;
        self_yaw = out.self->yaw;
      }
    }
  }
};

MemoryWriter::MemoryWriter(Config config) : impl_(std::make_unique<Impl>(std::move(config))) {}
MemoryWriter::MemoryWriter(const ComponentArgs&, Config config) : MemoryWriter(std::move(config)) {}
MemoryWriter::~MemoryWriter() = default;
std::size_t MemoryWriter::objects_created() const noexcept { return impl_->created; }

void MemoryWriter::on_commit(AgentContext& ctx, const PerceptionOutput& out) {
  memory::Memory& m = ctx.memory();
  m.set_time(ctx.now());
  m.transaction([&] {
    if (impl_->config.dedup)
      impl_->commit_deduplicated(m, out);
    else
      impl_->commit_keyed(m, out);
    impl_->commit_people_and_self(m, out);
  });
}

void register_memory_writer(ComponentRegistry& registry) {
  registry.of<OutputWriter>("perception writer")
      .add<MemoryWriter>("perception/memory_writer",
                         "Objects (de-duplicated or keyed by source id), people and their looks, "
                         "the agent's pose -> memory",
                         {"writer"});
}

}  // namespace droidlet::perception
