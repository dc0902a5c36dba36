// Malformed input never crashes and never leaks a non-droidlet exception: every sub-value of
// every example is replaced by values of the wrong type, and every object loses each key in turn.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "droidlet/core/error.hpp"
#include "droidlet/dsl/logical_form.hpp"
#include "droidlet/dsl/tokenize.hpp"
#include "dsl/examples.hpp"

using nlohmann::json;
namespace dsl = droidlet::dsl;

namespace {

// Every JSON pointer in `j`.
void pointers(const json& j, const json::json_pointer& at, std::vector<json::json_pointer>& out) {
  out.push_back(at);
  if (j.is_object())
    for (const auto& [k, v] : j.items()) pointers(v, at / k, out);
  else if (j.is_array())
    for (std::size_t i = 0; i < j.size(); ++i) pointers(j[i], at / i, out);
}

// "ok", "parse error" or the name of whatever else escaped.
std::string outcome(const json& j) {
  try {
    auto lf = dsl::parse_logical_form(j);
    const json out = dsl::to_json(lf);
    dsl::parse_logical_form(out);  // what we write we can read
    dsl::resolve_spans(lf, {dsl::tokenize("a b c")}, dsl::SpanText::kLemmas);
    (void)dsl::to_json(lf, dsl::JsonStyle::kText);
    (void)dsl::canonical_key(lf);
    return "ok";
  } catch (const droidlet::ParseError&) {
    return "parse error";
  } catch (const std::exception& e) {
    return std::string("escaped: ") + e.what();
  }
}

}  // namespace

TEST_CASE("wrong types and missing keys give ParseError and never crash") {
  const std::vector<json> wrong = {json(5), json("x"), json::array(), json::object(), json(nullptr), json(true),
                                   json::parse("[0,[1]]"), json::parse(R"({"fixed_value":3})")};
  std::size_t tried = 0;
  std::size_t rejected = 0;
  for (const auto& ex : dsl_test::examples()) {
    const json base = json::parse(ex.json);
    std::vector<json::json_pointer> ptrs;
    pointers(base, json::json_pointer(), ptrs);
    for (const auto& p : ptrs) {
      for (const auto& w : wrong) {
        json mutated = base;
        mutated[p] = w;
        const std::string result = outcome(mutated);
        INFO(ex.name << " with " << p.to_string() << " = " << w.dump());
        CHECK(result != std::string("escaped"));
        CHECK(result.rfind("escaped", 0) != 0);
        ++tried;
        rejected += result == "parse error";
      }
      if (!p.empty() && base.at(p.parent_pointer()).is_object()) {
        json mutated = base;
        mutated.at(p.parent_pointer()).erase(p.back());
        const std::string result = outcome(mutated);
        INFO(ex.name << " without " << p.to_string());
        CHECK(result.rfind("escaped", 0) != 0);
        ++tried;
      }
    }
  }
  CHECK(tried > 2000);
  CHECK(rejected > tried / 2);  // most wrong-typed values are errors, not silently accepted
}

TEST_CASE("JSON that is not a logical form is rejected with a message") {
  for (const char* text : {"null", "3", "\"NOOP\"", "[]", "{}", R"({"dialogue_type":5})"}) {
    INFO(text);
    CHECK_THROWS_AS(dsl::parse_logical_form(json::parse(text)), droidlet::ParseError);
  }
  CHECK_THROWS_WITH(dsl::parse_logical_form(json::parse(R"({"dialogue_type":5})")),
                    "dialogue_type: expected a string, got a number");
}

TEST_CASE("logical forms read from text: syntax errors name the byte") {
  CHECK(dsl::read_logical_form(R"({"dialogue_type":"NOOP"})").dialogue_type == dsl::DialogueType::kNoop);
  try {
    dsl::read_logical_form(R"({"dialogue_type":"NOOP")");
    FAIL("no error");
  } catch (const droidlet::ParseError& e) {
    CHECK(std::string(e.what()).rfind("invalid JSON at byte 24: ", 0) == 0);
  }
  CHECK_THROWS_AS(dsl::read_logical_form(""), droidlet::ParseError);
  CHECK_THROWS_AS(dsl::read_logical_form("\xff\xfe"), droidlet::ParseError);
  CHECK_THROWS_WITH(dsl::read_logical_form(R"({"dialogue_type":"HUMAN_GIVE_COMMAND","action_sequence":[{"action_type":"MOVE","location":{"relative_direction":"LEFTT"}}]})"),
                    R"(action_sequence[0].location.relative_direction: unknown value "LEFTT")");
}
