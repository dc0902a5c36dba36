// The tokenizer and the grammar parser on arbitrary chat text (any bytes, any length): they
// answer a logical form, never crash, and the answer dumps as JSON.
#include "droidlet/core/json_limits.hpp"
#include "droidlet/dsl/tokenize.hpp"
#include "droidlet/nlu/semantic_parser.hpp"
#include "fuzz/fuzz_target.hpp"

#include <memory>

DROIDLET_FUZZ_TARGET(semantic_parser) {
  using namespace droidlet;
  static const std::unique_ptr<nlu::SemanticParser> parser = nlu::make_grammar_parser();
  const std::string text = repair_utf8(droidlet_fuzz::text(data, size));
  (void)dsl::tokenize(droidlet_fuzz::text(data, size));  // the raw bytes, too
  const nlohmann::json lf = parser->parse(text);
  (void)lf.dump();
  return 0;
}
