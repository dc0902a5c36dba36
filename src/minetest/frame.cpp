// Frame conversion helpers that need JSON.
#include "droidlet/minetest/frame.hpp"

#include "droidlet/core/error.hpp"

namespace droidlet::minetest {

nlohmann::json game_point(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }
nlohmann::json game_point(const Eigen::Vector3i& p) { return {p.x(), p.y(), p.z()}; }

Eigen::Vector3d read_game_point(const nlohmann::json& j, const char* path) {
  if (!j.is_array() || j.size() != 3 || !j[0].is_number() || !j[1].is_number() || !j[2].is_number())
    throw ConfigError(path, "expected [x, y, z] numbers from the bridge, got " + j.dump());
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

}  // namespace droidlet::minetest
