// The typed logical-form reader and writer: any text is a logical form or a ParseError, and a
// form that reads writes back to JSON that reads again to the same canonical JSON.
#include "droidlet/core/error.hpp"
#include "droidlet/dsl/logical_form.hpp"
#include "fuzz/fuzz_target.hpp"

#include <cstdlib>

DROIDLET_FUZZ_TARGET(dsl_reader) {
  using namespace droidlet;
  try {
    const dsl::LogicalForm lf = dsl::read_logical_form(droidlet_fuzz::text(data, size));
    const nlohmann::json once = dsl::to_json(lf);
    const nlohmann::json twice = dsl::to_json(dsl::parse_logical_form(once));
    if (once != twice) std::abort();  // canonical JSON must be a fixed point
  } catch (const ParseError&) {
  }
  return 0;
}
