// Writes every canonical logical form the dsl tests produce, in both styles, as JSON Lines for
// tests/dsl/test_schema.py, which validates them against droidlet's schema. The file is named by
// DROIDLET_DSL_FORMS_OUT (set by that script); without it this test only checks the forms.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <vector>
#include <fstream>
#include <string>

#include "droidlet/dsl/logical_form.hpp"
#include "droidlet/dsl/tokenize.hpp"
#include "dsl/examples.hpp"

using nlohmann::json;
namespace dsl = droidlet::dsl;

TEST_CASE("canonical forms of every example, both styles, for the schema check", "[schema]") {
  json lines = json::array();
  for (const auto& ex : dsl_test::examples()) {
    auto lf = dsl::parse_logical_form(json::parse(ex.json));
    lines.push_back({{"name", ex.name}, {"style", "spans"}, {"expect_valid", ex.schema_valid_spans},
                     {"logical_form", dsl::to_json(lf, dsl::JsonStyle::kSpans)}});
    dsl::resolve_spans(lf, {dsl::tokenize(ex.chat)}, dsl::SpanText::kLemmas);
    const json text = dsl::to_json(lf, dsl::JsonStyle::kText);
    // no span is left once resolved
    CHECK(text.dump().find("[0,[") == std::string::npos);
    lines.push_back({{"name", ex.name}, {"style", "text"}, {"expect_valid", ex.schema_valid_text}, {"logical_form", text}});
  }
  for (const auto& ex : dsl_test::legacy_examples()) {
    const auto lf = dsl::parse_logical_form(json::parse(ex.legacy));
    lines.push_back({{"name", std::string("legacy: ") + ex.name}, {"style", "spans"}, {"expect_valid", true},
                     {"logical_form", dsl::to_json(lf, dsl::JsonStyle::kSpans)}});
  }
  CHECK(lines.size() == 2 * dsl_test::examples().size() + dsl_test::legacy_examples().size());
  // A sample of droidlet's own HEAD records: canonicalising must never make a valid form invalid.
  const char* dir = std::getenv("DROIDLET_NSP_DATA_DIR");
  if (!dir)
    FAIL("DROIDLET_NSP_DATA_DIR is not set: export it to the shared data/nsp directory (./droidlet test sets it from "
         "DROIDLET_SHARED_DIR)");
  {
    namespace fs = std::filesystem;
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(fs::path(dir) / "templated"))
      if (entry.path().extension() == ".jsonl") files.push_back(entry.path());
    std::sort(files.begin(), files.end());
    files.push_back(fs::path(dir) / "annotated.jsonl");
    std::size_t index = 0;
    for (const auto& path : files) {
      std::ifstream in(path);
      if (!in) FAIL(path.string() + " is missing: DROIDLET_NSP_DATA_DIR does not point at the shared data/nsp");
      std::string line;
      while (std::getline(in, line)) {
        const json r = json::parse(line);
        if (r.contains("kind") && r["kind"] != "command") continue;
        if (r.contains("format") && r["format"] != "head_spans" && r["format"] != "head_resolved_text") continue;
        if (index++ % 20 != 0 && !r.contains("format")) continue;  // every human record, 1 in 20 templated
        const auto lf = dsl::parse_logical_form(r["logical_form"]);
        lines.push_back({{"name", path.filename().string() + ": " + r["utterance"].get<std::string>()},
                         {"style", "spans"}, {"original", r["logical_form"]},
                         {"logical_form", dsl::to_json(lf, dsl::JsonStyle::kSpans)}});
      }
    }
  }
  const char* out = std::getenv("DROIDLET_DSL_FORMS_OUT");
  if (!out) {
    SUCCEED("DROIDLET_DSL_FORMS_OUT is not set; the forms are not written");
    return;
  }
  std::ofstream file(out);
  REQUIRE(file.good());
  for (const auto& line : lines) file << line.dump() << '\n';
  REQUIRE(file.good());
}
