// Registration of the perception module's components: one line per family of modules.
#include "droidlet/perception/voxel_perception.hpp"

namespace droidlet::perception {

void register_components(ComponentRegistry& registry) { register_voxel_perception(registry); }

}  // namespace droidlet::perception
