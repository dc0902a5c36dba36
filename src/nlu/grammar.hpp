#pragma once
// Private entry of the rule parser, shared by the registered parsers.
#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace droidlet::nlu::detail {

/// Rule parse of pre-processed tokens → span-form logical form (NOOP when nothing fits).
nlohmann::json grammar_parse(const std::vector<std::string>& tokens);

}  // namespace droidlet::nlu::detail
