#pragma once
/// @file The perception suite: every module's header, and the registration of its types.

#include "droidlet/core/registry.hpp"
#include "droidlet/perception/async_module.hpp"
#include "droidlet/perception/coco_export.hpp"
#include "droidlet/perception/dedup.hpp"
#include "droidlet/perception/detectors.hpp"
#include "droidlet/perception/faces.hpp"
#include "droidlet/perception/grasp.hpp"
#include "droidlet/perception/laser.hpp"
#include "droidlet/perception/model_pipeline.hpp"
#include "droidlet/perception/pose.hpp"
#include "droidlet/perception/recording.hpp"
#include "droidlet/perception/self_perception.hpp"
#include "droidlet/perception/tracking.hpp"
#include "droidlet/perception/zoo.hpp"

namespace droidlet::perception {

/// Registers the perception modules ("perception/centernet", "perception/colour_blobs", ...).
void register_components(ComponentRegistry& registry);

}  // namespace droidlet::perception
