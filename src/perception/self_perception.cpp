// Self-perception: own pose plus where the camera is and looks.
#include "droidlet/perception/self_perception.hpp"

#include "droidlet/core/config.hpp"

namespace droidlet::perception {

void SelfPerception::Config::load(ConfigReader& r) { r.get("every", every); }

SelfPerception::SelfPerception(const ComponentArgs& args, Config config)
    : PerceptionModule(args.name.empty() ? "self" : args.name, PerceptionModule::Config{config.every}) {}

PerceptionOutput SelfPerception::on_perceive(const PerceptionContext& ctx) {
  PerceptionOutput out;
  out.self = ctx.observation.self;
  if (ctx.observation.rgbd) {
    const auto& p = ctx.observation.rgbd->world_from_camera;
    Eigen::Vector3d pos = p.translation(), fwd = p.linear() * Eigen::Vector3d::UnitZ();  // optical axis
    out.extra["camera"] = {{"position", {pos.x(), pos.y(), pos.z()}}, {"forward", {fwd.x(), fwd.y(), fwd.z()}}};
  }
  return out;
}

}  // namespace droidlet::perception
