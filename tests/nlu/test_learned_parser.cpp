#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <set>

#include "droidlet/core/component.hpp"
#include "droidlet/core/error.hpp"
#include "droidlet/core/registry.hpp"
#include "droidlet/dsl/tokenize.hpp"
#include "droidlet/nlu/generator.hpp"
#include "droidlet/nlu/learned_parser.hpp"

using namespace droidlet;
using nlohmann::json;

namespace {

// A small model trained once for the whole file: seconds, not minutes.
nlu::LearnedTrainOptions tiny_options() {
  nlu::LearnedTrainOptions o;
  o.n = 12000;
  o.held_out = 400;
  o.seed = 7;
  o.epochs = 6;
  o.hash_bits = 18;
  return o;
}

const std::vector<std::uint8_t>& tiny_model(nlu::LearnedTrainReport* report = nullptr) {
  static nlu::LearnedTrainReport r;
  static const std::vector<std::uint8_t> bytes = nlu::train_learned_model(tiny_options(), &r);
  if (report) *report = r;
  return bytes;
}

bool same(const json& pred, const nlu::GeneratedExample& e) {
  std::vector<std::string> turns = e.history;
  turns.push_back(e.utterance);
  return nlu::scoring_key(nlu::to_text_form(pred, turns)) == nlu::scoring_key(nlu::to_text_form(e.logical_form, turns));
}

}  // namespace

TEST_CASE("the shipped learned model reads every family of held-out generated commands, a small one most", "[nlu][learned]") {
  nlu::LearnedTrainReport report;
  const auto& bytes = tiny_model(&report);
  CHECK(report.train_examples == 12000);
  CHECK(report.held_out_examples == 400);
  CHECK(report.model_bytes == bytes.size());
  CHECK(report.held_out_exact > 0.3);  // a 12,000-pair model; the shipped one is trained on far more
  nlu::LearnedParser small(bytes);
  // The shipped model reads every family on held-out pairs (a seed its training never saw);
  // the small one only has to read most of them.
  REQUIRE(nlu::LearnedParser::has_embedded_model());
  auto shipped = nlu::LearnedParser::embedded();
  nlu::TemplateGenerator gen(424242);
  std::map<std::string, std::pair<int, int>> by_kind;  // kind → (right, total) of the shipped model
  int small_right = 0;
  for (const auto& e : gen.generate(20 * nlu::TemplateGenerator::kinds().size())) {
    auto& [right, total] = by_kind[e.kind];
    ++total;
    right += same(shipped->parse(e.utterance, e.history), e);
    small_right += same(small.parse(e.utterance, e.history), e);
  }
  REQUIRE(by_kind.size() == nlu::TemplateGenerator::kinds().size());
  int right = 0, total = 0;
  for (const auto& [kind, rt] : by_kind) {
    INFO(kind << ": " << rt.first << " of " << rt.second);
    CHECK(rt.first >= 1);  // every family, composites and two-turn dialogues included, is read
    right += rt.first;
    total += rt.second;
  }
  CHECK(right * 10 >= total * 4);
  CHECK(small_right * 10 >= total * 3);
}

TEST_CASE("the learned parser writes spans into the chat and values the DSL accepts", "[nlu][learned]") {
  nlu::LearnedParser parser(tiny_model());
  nlu::TemplateGenerator gen(99);
  for (const auto& e : gen.generate(60)) {
    auto p = parser.parse_scored(e.utterance, e.history);
    INFO(e.utterance);
    CHECK(p.valid);
    CHECK(nlu::check_logical_form(p.logical_form).empty());
  }
}

TEST_CASE("training is reproducible from the seed", "[nlu][learned]") {
  auto o = tiny_options();
  o.n = 400;
  o.held_out = 20;
  o.epochs = 2;
  o.hash_bits = 16;
  auto a = nlu::train_learned_model(o);
  auto b = nlu::train_learned_model(o);
  CHECK(a == b);
  o.seed = 8;
  auto c = nlu::train_learned_model(o);
  CHECK(a != c);
}

TEST_CASE("a corrupt or missing model file is a clear error", "[nlu][learned]") {
  auto bytes = tiny_model();
  auto dir = std::filesystem::temp_directory_path() / "droidlet_learned_parser_test";
  std::filesystem::create_directories(dir);
  auto write = [&](const std::string& name, const std::vector<std::uint8_t>& b) {
    std::ofstream out(dir / name, std::ios::binary);
    out.write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
    return dir / name;
  };
  CHECK(nlu::LearnedParser::from_file(write("good.bin", bytes))->parse("build a cube")["dialogue_type"] ==
        "HUMAN_GIVE_COMMAND");
  auto flipped = bytes;
  flipped[flipped.size() / 2] ^= 0x40;
  REQUIRE_THROWS_AS(nlu::LearnedParser::from_file(write("flipped.bin", flipped)), ParseError);
  REQUIRE_THROWS_WITH(nlu::LearnedParser::from_file(write("flipped.bin", flipped)), Catch::Contains("checksum mismatch"));
  auto cut = std::vector<std::uint8_t>(bytes.begin(), bytes.begin() + static_cast<long>(bytes.size() / 3));
  REQUIRE_THROWS_WITH(nlu::LearnedParser::from_file(write("cut.bin", cut)), Catch::Contains("cut.bin"));
  REQUIRE_THROWS_WITH(nlu::LearnedParser(std::vector<std::uint8_t>{'h', 'e', 'l', 'l', 'o'}),
                      Catch::Contains("not a model file"));
  REQUIRE_THROWS_AS(nlu::LearnedParser::from_file(dir / "missing.bin"), NotFoundError);
  // the registry names the config path of a bad model
  auto reg = ComponentRegistry::with_builtins();
  ComponentArgs args;
  args.base_dir = dir;
  auto p = reg.of<nlu::SemanticParser>().create("nlu/learned", args, json{{"model", "good.bin"}}, "parser");
  CHECK(p->parse("destroy the red house")["action_sequence"][0]["action_type"] == "DESTROY");
  REQUIRE_THROWS(reg.of<nlu::SemanticParser>().create("nlu/learned", args, json{{"model", "cut.bin"}}, "parser"));
  auto d = reg.of<nlu::SemanticParser>().create("nlu/default", args, json{{"model", "good.bin"}, {"learned", true}}, "parser");
  CHECK(d->parse("destroy the red house")["action_sequence"][0]["action_type"] == "DESTROY");
  std::filesystem::remove_all(dir);
}

TEST_CASE("texts with nothing to parse are NOOP and never throw", "[nlu][learned]") {
  nlu::LearnedParser parser(tiny_model());
  for (const std::string& text : {std::string(""), std::string("   "), std::string("?!?"), std::string("\xff\xfe\x80"),
                                 std::string(". , ; :")}) {
    CHECK(parser.parse(text) == nlu::noop());
  }
  std::string long_text;
  for (int i = 0; i < 400; ++i) long_text += "build a cube and ";
  CHECK_NOTHROW(parser.parse(long_text));
  CHECK(nlu::check_logical_form(parser.parse(long_text)).empty());
  CHECK_NOTHROW(parser.parse("to the left of", {"", "\x01\x02"}));
}

TEST_CASE("a word the model never saw and no span copies is counted as unexplained", "[nlu][learned]") {
  nlu::LearnedParser parser(tiny_model());
  // The training vocabulary, rebuilt from the same generator run the tiny model was trained on.
  std::set<std::string> vocab;
  nlu::TemplateGenerator gen(tiny_options().seed);
  for (const auto& e : gen.generate(tiny_options().n)) {
    for (const auto& t : dsl::tokenize(e.utterance)) vocab.insert(t);
    for (const auto& h : e.history)
      for (const auto& t : dsl::tokenize(h)) vocab.insert(t);
  }
  for (const std::string text : {"build a cube", "destroy the zorblax", "zorblax quibbled fervently with grommets",
                                 "go forward 3 steps", "the grommets are fervently blue"}) {
    INFO(text);
    auto p = parser.parse_scored(text);
    if (!p.valid || p.logical_form == nlu::noop()) continue;
    auto words = dsl::tokenize(text);
    std::vector<bool> covered(words.size(), false);
    std::function<void(const json&)> mark = [&](const json& v) {
      if (v.is_array() && v.size() == 2 && v[0].is_number_integer() && v[1].is_array()) {
        if (v[0] == 0)
          for (int i = v[1][0].get<int>(); i <= v[1][1].get<int>(); ++i) covered[static_cast<std::size_t>(i)] = true;
      } else if (v.is_structured()) {
        for (const auto& x : v) mark(x);
      }
    };
    mark(p.logical_form);
    int expected = 0;
    for (std::size_t i = 0; i < words.size(); ++i) expected += !covered[i] && !vocab.count(words[i]) && words[i] != "3";
    CHECK(p.unexplained == expected);
  }
  CHECK(parser.parse_scored("build a cube").unexplained == 0);
}

TEST_CASE("a learned parse never repeats a triple", "[nlu][learned]") {
  auto shipped = nlu::LearnedParser::embedded();
  nlu::TemplateGenerator gen(99);
  int with_triples = 0;
  std::function<void(const json&)> check = [&](const json& v) {
    if (v.is_object()) {
      if (v.contains("triples") && v["triples"].is_array()) {
        ++with_triples;
        const auto& t = v["triples"];
        for (std::size_t i = 0; i < t.size(); ++i)
          for (std::size_t j = i + 1; j < t.size(); ++j) CHECK(t[i] != t[j]);
      }
      for (const auto& x : v) check(x);
    } else if (v.is_array()) {
      for (const auto& x : v) check(x);
    }
  };
  for (const auto& e : gen.generate(300)) check(shipped->parse(e.utterance, e.history));
  CHECK(with_triples > 50);
}

TEST_CASE("labelled extra pairs are trained on, and the model stays reproducible", "[nlu][learned]") {
  // A made-up verb no generator writes: only the labelled pairs can teach it.
  auto o = tiny_options();
  o.n = 2000;
  o.held_out = 20;
  o.epochs = 3;
  o.hash_bits = 16;
  const auto plain = nlu::train_learned_model(o);
  nlu::GeneratedExample e;
  e.utterance = "zorble the house";
  e.logical_form = json::parse(R"({"dialogue_type": "HUMAN_GIVE_COMMAND", "action_sequence": [{"action_type": "DESTROY",
      "reference_object": {"filters": {"triples": [{"pred_text": "has_name", "obj_text": [0, [2, 2]]}]}}}]})");
  e.kind = "extra";
  o.extra.assign(40, e);
  const auto taught = nlu::train_learned_model(o);
  CHECK(taught != plain);
  CHECK(nlu::train_learned_model(o) == taught);
  nlu::LearnedParser p(taught);
  auto lf = p.parse("zorble the house");
  REQUIRE(lf.contains("action_sequence"));
  CHECK(lf["action_sequence"][0]["action_type"] == "DESTROY");
}
