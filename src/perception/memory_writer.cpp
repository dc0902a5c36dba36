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

namespace droidlet::perception {

using memory::NodeId;

void MemoryWriter::Config::load(ConfigReader& r) {
  r.get("dedup", dedup)
      .get("max_distance", max_distance)
      .get("max_height_difference", max_height_difference);
  r.get("carried_tag", carried_tag).get("identity_similarity", identity_similarity);
  if (!(identity_similarity > 0 && identity_similarity <= 1))
    throw ConfigError(json_path(r.path(), "identity_similarity"), "must be in (0, 1]");
  if (!(max_distance > 0)) throw ConfigError(json_path(r.path(), "max_distance"), "must be > 0");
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
  Eigen::Vector3d self = Eigen::Vector3d::Constant(1e300);
  double self_yaw = 1e300;
  std::size_t created = 0;

  static MatchConfig match_config(const Config& c) {
    MatchConfig m;
    m.max_distance = c.max_distance;
    m.max_height_difference = c.max_height_difference;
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
    for (std::size_t i = 0; i < seen.size(); ++i) {
      const auto& o = seen[i];
      const auto& dec = decisions[i];
      if (dec.is_new) {
        KnownObject k;
        k.id = static_cast<std::int64_t>(add_object(m, o, o.track_id));
        k.percept = o;
        inherit_identity(m, k);
        known.push_back(std::move(k));
        continue;
      }
      auto k = std::find_if(known.begin(), known.end(),
                            [&](const KnownObject& x) { return x.id == dec.id; });
      if (k == known.end()) continue;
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
