#pragma once
/// @file The perception suite: every module's header, and the registration of its types.

#include "droidlet/core/registry.hpp"
#include "droidlet/perception/detectors.hpp"
#include "droidlet/perception/zoo.hpp"

namespace droidlet::perception {

/// Registers the perception modules ("perception/centernet", "perception/colour_blobs", ...).
void register_components(ComponentRegistry& registry);

}  // namespace droidlet::perception
