#pragma once
// `droidlet run FILE --check`: the report against the NAME.expect.json beside the scenario.
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

namespace droidlet::cli {

/// One check's outcome.
struct CheckResult {
  bool ok = false;      ///< the check held
  std::string message;  ///< why not (or why it could not be evaluated)
};

/// Evaluates one check of an expect file on `report` of `scenario`. A check kind this program
/// does not know fails with a message saying so, never passes.
CheckResult evaluate_check(const nlohmann::json& scenario, const nlohmann::json& report,
                           const nlohmann::json& check);

/// Prints `PASS`/`FAIL` per check of `expect` to `out`, then a summary; returns the number failed.
int print_checks(std::FILE* out, const nlohmann::json& scenario, const nlohmann::json& report,
                 const nlohmann::json& expect);

}  // namespace droidlet::cli
