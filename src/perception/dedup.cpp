// De-duplication: gates on label, colour, height and appearance, nearest on the ground plane.
#include "droidlet/perception/dedup.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "droidlet/core/config.hpp"
#include "droidlet/perception/tracking.hpp"

namespace droidlet::perception {

void MatchConfig::load(ConfigReader& r) {
  r.get("max_distance", max_distance).get("max_height_difference", max_height_difference);
  r.get("size_relative_distance", size_relative_distance);
  if (size_relative_distance < 0) throw ConfigError(json_path(r.path(), "size_relative_distance"), "must be >= 0");
  r.get("min_feature_similarity", min_feature_similarity).get("same_label", same_label).get("same_colour", same_colour);
  if (max_distance <= 0) throw ConfigError(json_path(r.path(), "max_distance"), "must be positive");
  if (max_height_difference <= 0) throw ConfigError(json_path(r.path(), "max_height_difference"), "must be positive");
  if (min_feature_similarity < -1 || min_feature_similarity > 1)
    throw ConfigError(json_path(r.path(), "min_feature_similarity"), "must be in [-1, 1]");
}

double horizontal_distance(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::hypot(a.x() - b.x(), a.z() - b.z());
}

double match_radius(const ObjectPercept& d, const ObjectPercept& k, const MatchConfig& c) {
  double extent = 0;
  for (const auto* b : {&d.bounds, &k.bounds})
    if (*b && !(*b)->isEmpty()) extent = std::max({extent, (*b)->sizes().x(), (*b)->sizes().z()});
  return std::max(c.max_distance, c.size_relative_distance * extent);
}

namespace {
double cosine(const std::vector<float>& a, const std::vector<float>& b) {
  if (a.empty() || b.empty() || a.size() != b.size()) return 1;
  double ab = 0, aa = 0, bb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) ab += double(a[i]) * b[i], aa += double(a[i]) * a[i], bb += double(b[i]) * b[i];
  return aa > 0 && bb > 0 ? ab / std::sqrt(aa * bb) : 0;
}
}  // namespace

bool ObjectMatcher::compatible(const ObjectPercept& d, const KnownObject& k, double* distance, double* similarity) const {
  const auto& c = config_;
  if (c.same_label && d.label != k.percept.label) return false;
  if (c.same_colour && !d.colour.empty() && !k.percept.colour.empty() && d.colour != k.percept.colour) return false;
  double dist = horizontal_distance(d.position, k.percept.position);
  if (dist > match_radius(d, k.percept, c)) return false;
  if (std::abs(d.position.y() - k.percept.position.y()) > c.max_height_difference) return false;
  double sim = cosine(d.feature, k.percept.feature);
  if (sim < c.min_feature_similarity) return false;
  if (distance) *distance = dist;
  if (similarity) *similarity = sim;
  return true;
}

MatchDecision ObjectMatcher::match(const ObjectPercept& d, const std::vector<KnownObject>& known) const {
  MatchDecision best;
  double best_dist = std::numeric_limits<double>::infinity();
  for (const auto& k : known) {
    double dist = 0, sim = 1;
    if (compatible(d, k, &dist, &sim) && dist < best_dist) {
      best_dist = dist;
      best = {false, k.id, dist, sim};
    }
  }
  return best;
}

std::vector<MatchDecision> ObjectMatcher::match_frame(const std::vector<ObjectPercept>& dets,
                                                      const std::vector<KnownObject>& known) const {
  std::vector<MatchDecision> out(dets.size());
  if (dets.empty() || known.empty()) return out;
  const double kNo = 1e6;  // incompatible pairs
  Eigen::MatrixXd cost(dets.size(), known.size());
  std::vector<std::vector<MatchDecision>> cand(dets.size(), std::vector<MatchDecision>(known.size()));
  for (std::size_t i = 0; i < dets.size(); ++i)
    for (std::size_t j = 0; j < known.size(); ++j) {
      double dist = 0, sim = 1;
      bool ok = compatible(dets[i], known[j], &dist, &sim);
      cost(i, j) = ok ? dist : kNo;
      cand[i][j] = {false, known[j].id, dist, sim};
    }
  auto a = assign_min_cost(cost);
  for (std::size_t i = 0; i < dets.size(); ++i)
    if (a[i] >= 0 && cost(i, a[i]) < kNo) out[i] = cand[i][a[i]];
  return out;
}

std::vector<std::int64_t> ObjectStore::add_frame(const std::vector<ObjectPercept>& dets) {
  auto decisions = matcher_.match_frame(dets, objects_);
  std::vector<std::int64_t> ids;
  for (std::size_t i = 0; i < dets.size(); ++i) {
    if (decisions[i].is_new) {
      objects_.push_back({next_id_++, dets[i], 1});
      ids.push_back(objects_.back().id);
      continue;
    }
    for (auto& k : objects_)
      if (k.id == decisions[i].id) {
        double w = 1.0 / (k.views + 1);
        k.percept.position = (1 - w) * k.percept.position + w * dets[i].position;
        if (k.percept.feature.size() == dets[i].feature.size())
          for (std::size_t f = 0; f < k.percept.feature.size(); ++f)
            k.percept.feature[f] = static_cast<float>((1 - w) * k.percept.feature[f] + w * dets[i].feature[f]);
        if (k.percept.colour.empty()) k.percept.colour = dets[i].colour;
        ++k.views;
        ids.push_back(k.id);
      }
  }
  return ids;
}

}  // namespace droidlet::perception
