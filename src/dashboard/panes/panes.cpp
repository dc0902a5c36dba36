// The table of panes with a C++ side, and the memory row every pane shows nodes as.
#include <cmath>

#include "dashboard/pane.hpp"
#include "droidlet/memory/memory.hpp"

namespace droidlet::dashboard {

void install_chat_pane(PaneContext& ctx);
void install_tasks_pane(PaneContext& ctx);
void install_memory_pane(PaneContext& ctx);
void install_voxels_pane(PaneContext& ctx);
void install_camera_pane(PaneContext& ctx);
void install_teleop_pane(PaneContext& ctx);
void install_map_pane(PaneContext& ctx);

const std::vector<PaneEntry>& pane_table() {
  static const std::vector<PaneEntry> kPanes = {
      {"chat", install_chat_pane},     {"tasks", install_tasks_pane},   {"memory", install_memory_pane},
      {"voxels", install_voxels_pane}, {"camera", install_camera_pane}, {"teleop", install_teleop_pane},
      {"map", install_map_pane},
  };
  return kPanes;
}

namespace {
double finite(double v) { return std::isfinite(v) ? v : 0.0; }
nlohmann::json vec3(const Eigen::Vector3d& v) { return {finite(v.x()), finite(v.y()), finite(v.z())}; }
}  // namespace

nlohmann::json node_row(const memory::Memory& memory, std::int64_t id) {
  auto n = memory.get_node(id);
  if (!n) return nullptr;
  nlohmann::json row = {{"id", n->id},
                        {"kind", memory::to_string(n->kind)},
                        {"name", n->name},
                        {"ref_type", n->ref_type},
                        {"eid", n->eid},
                        {"yaw", finite(n->yaw)},
                        {"updated", n->updated_time},
                        {"tags", memory.tags_of(n->id)}};
  if (n->archive_of) row["archive_of"] = n->archive_of;
  if (n->position) row["position"] = vec3(*n->position);
  if (n->bounds && !n->bounds->isEmpty()) row["bounds"] = {vec3(n->bounds->min()), vec3(n->bounds->max())};
  // Small kind-specific fields only: block maps and vectors stay on the server.
  if (n->data.is_object()) {
    nlohmann::json extra = nlohmann::json::object();
    for (const auto& [k, v] : n->data.items()) {
      if (v.is_primitive() && !(v.is_string() && v.get_ref<const std::string&>().size() > 200)) extra[k] = v;
      else if (v.is_array() || v.is_object()) extra[k + "_size"] = v.size();
    }
    row["data"] = std::move(extra);
  }
  return row;
}

}  // namespace droidlet::dashboard
