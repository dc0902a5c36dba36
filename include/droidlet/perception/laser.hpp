#pragma once
/// @file Laser-pointer dot: colour threshold + morphology + contours, lifted to the 3-D point a
/// person points at ("look at where I am pointing").

#include <optional>
#include <string>

#include "droidlet/core/component.hpp"
#include "droidlet/core/registry.hpp"
#include "droidlet/perception/perception_module.hpp"

namespace droidlet::perception {

/// Where the dot is.
struct LaserDot {
  double u = 0, v = 0;  ///< image position, pixels
  double radius = 0;    ///< pixels
  std::optional<Eigen::Vector3d> world;  ///< 3-D point when the frame has depth there
};

/// Finds a red or green laser dot: a small, round, very bright blob with a coloured halo.
class LaserPointerDetector : public PerceptionModule {
 public:
  /// Options.
  struct Config {
    int every = 1;               ///< run every N agent steps
    std::string colour = "red";  ///< "red" or "green"
    double min_value = 0.85;     ///< brightness of the dot, 0..1
    double min_saturation = 0.3;  ///< saturation of the halo, 0..1
    double min_radius = 1.0;     ///< pixels
    double max_radius = 12.0;    ///< pixels; bigger bright regions are lamps, not dots
    double min_circularity = 0.55;  ///< 4*pi*area/perimeter^2
    std::string who = "speaker";  ///< who the attention is credited to
    /// Reads the fields above.
    void load(ConfigReader& r);
  };
  /// A detector with `config`.
  LaserPointerDetector(const ComponentArgs& args, Config config);
  /// The dot in one frame (kNotFound when there is none).
  Result<LaserDot> find(const RgbdFrame& frame) const;

 protected:
  PerceptionOutput on_perceive(const PerceptionContext& ctx) override;

 private:
  Config config_;
};

}  // namespace droidlet::perception
