// The learned parser's model bytes (what `droidlet nlu train` writes and --model loads): any
// bytes load as a model or throw droidlet::Error; a model that loads parses a chat.
#include <cstdlib>
#include <exception>
#include <vector>

#include "droidlet/core/error.hpp"
#include "droidlet/nlu/learned_parser.hpp"
#include "fuzz/fuzz_target.hpp"

DROIDLET_FUZZ_TARGET(model_file) {
  using namespace droidlet;
  try {
    nlu::LearnedParser parser(std::vector<std::uint8_t>(data, data + size));
    (void)parser.parse("build a red cube");
  } catch (const Error&) {
  } catch (const std::exception&) {
    std::abort();
  }
  return 0;
}
