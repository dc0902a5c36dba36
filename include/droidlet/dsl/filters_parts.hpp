#pragma once
/// @file Readers of the parts of a FILTERS dict on their own (an ATTRIBUTE, a location), for the
/// memory module's JSON front-end; the same code parse_filters runs on them inside a query.

#include <nlohmann/json.hpp>
#include <string>

#include "droidlet/dsl/logical_form.hpp"

namespace droidlet::dsl {

/// Reads an ATTRIBUTE: a name ("HEIGHT"), {"attribute": ...} as droidlet wraps it, or a
/// linear_extent / num_blocks / task_info dict. Errors name paths under `path`.
Attribute parse_attribute(const nlohmann::json& json, const std::string& path);

/// Reads a location dict (reference_object(s), relative_direction, steps, ...) or "OTHER".
Location parse_location(const nlohmann::json& json, const std::string& path);

}  // namespace droidlet::dsl
