// What every WebSocket message, request body, scenario and config goes through first: the
// bounded JSON reader. Whatever it accepts must be safe for the recursive code after it (copy,
// dump, compare), and it must refuse anything nested past the limit.
#include <cstdlib>

#include "droidlet/core/json_limits.hpp"
#include "fuzz/fuzz_target.hpp"

DROIDLET_FUZZ_TARGET(json_message) {
  using namespace droidlet;
  std::string error;
  auto j = try_parse_json(droidlet_fuzz::text(data, size), error);
  if (!j) {
    if (error.empty()) std::abort();  // a refusal always says why
    return 0;
  }
  if (find_too_deep(*j, kMaxJsonDepth)) std::abort();
  nlohmann::json copy = *j;  // recursive copy and compare: bounded by the depth limit
  if (copy != *j) std::abort();
  const std::string text = copy.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::string again_error;
  if (!try_parse_json(text, again_error)) std::abort();
  (void)spoken_reason(text);
  return 0;
}
