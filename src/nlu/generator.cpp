// The project's own template generator. Every family writes its words into a Sentence while it
// builds the logical form, so spans are the positions the words really got, and the logical
// form is HEAD from the start (no legacy intermediate format to rewrite).
#include "droidlet/nlu/generator.hpp"

#include <sstream>
#include <utility>

namespace droidlet::nlu {
namespace {

using nlohmann::json;
using Strings = std::vector<std::string>;

// Word lists of the generator (its own; the parser keeps separate, wider lists).
const Strings kShapes = {"cube", "sphere", "tower", "wall", "house", "pyramid", "dome", "arch", "bridge", "hut",
                         "circle", "square", "rectangle", "platform", "staircase", "fence", "pillar", "statue",
                         "castle", "tunnel", "ring", "column", "igloo"};
const Strings kObjects = {"cube", "house", "tower", "wall", "tree", "chair", "table", "box", "pillar", "statue",
                          "hut", "bridge", "lamp", "toy", "ball", "sword", "bed", "door", "window", "shed", "barn"};
const std::vector<std::pair<std::string, std::string>> kMobs = {
    {"sheep", "sheep"}, {"pig", "pigs"},         {"cow", "cows"},       {"chicken", "chickens"},
    {"horse", "horses"}, {"rabbit", "rabbits"}, {"llama", "llamas"},   {"cat", "cats"},
    {"zombie", "zombies"}, {"spider", "spiders"}, {"villager", "villagers"}, {"bee", "bees"}};
const Strings kSizes = {"tiny", "small", "little", "big", "large", "huge", "gigantic", "medium"};
const Strings kColours = {"red", "blue", "green", "yellow", "orange", "purple", "black", "white", "brown", "pink",
                          "grey"};
const Strings kMaterials = {"gold", "stone", "wood", "dirt", "iron", "glass", "sand", "brick", "cobblestone",
                            "diamond", "wool", "obsidian"};
const Strings kTags = {"fluffy", "shiny", "pretty", "ugly", "old", "scary", "cool", "soft", "mine", "special"};
const Strings kDances = {"dance", "wave", "jump", "hop", "spin", "fly", "nod", "bounce"};
const Strings kPrefixes = {"", "", "", "please ", "can you ", "could you ", "help me ", "let 's ", "i want you to "};
const Strings kNoops = {"the weather is good today", "hello", "hi there", "i like pizza", "how are you",
                        "what a nice day", "my name is alex", "i am tired", "see you later", "thanks",
                        "that movie was great", "where did you grow up", "i do n't know", "good morning",
                        "tell me a joke", "nice to meet you", "it is raining outside", "bye", "yes", "no",
                        "maybe later", "i think so", "whatever you say", "my dog is sleeping"};
const std::vector<std::pair<std::string, std::string>> kDirections = {
    {"to the left of", "LEFT"}, {"to the right of", "RIGHT"}, {"in front of", "FRONT"}, {"behind", "BACK"},
    {"above", "UP"}, {"below", "DOWN"}, {"near", "NEAR"}, {"next to", "NEAR"}, {"away from", "AWAY"},
    {"inside", "INSIDE"}, {"on top of", "UP"}, {"under", "DOWN"}, {"around", "AROUND"}};
const std::vector<std::pair<std::string, std::string>> kBareDirections = {
    {"left", "LEFT"}, {"right", "RIGHT"}, {"forward", "FRONT"}, {"back", "BACK"}, {"up", "UP"}, {"down", "DOWN"}};
const Strings kNumbers = {"2", "3", "4", "5", "6", "7", "8", "10", "12", "15", "20", "two", "three", "four", "five"};

json sp(int s, int e, int sentence = 0) { return json::array({sentence, json::array({s, e})}); }
json fixed(const std::string& v) { return {{"fixed_value", v}}; }
json special(const std::string& v) { return {{"special_reference", fixed(v)}}; }
json triple(const std::string& p, std::pair<int, int> s, int sentence = 0) {
  return {{"pred_text", p}, {"obj_text", sp(s.first, s.second, sentence)}};
}

// Words written so far; add() returns the inclusive token span the words took.
struct Sentence {
  Strings tokens;
  std::pair<int, int> add(const std::string& words) {
    int s = static_cast<int>(tokens.size());
    std::istringstream in(words);
    std::string w;
    while (in >> w) tokens.push_back(w);
    return {s, static_cast<int>(tokens.size()) - 1};
  }
  std::string text() const {
    std::string out;
    for (const auto& t : tokens) out += (out.empty() ? "" : " ") + t;
    return out;
  }
};

// Adds words and returns their span; one statement so the span never precedes the words.
json add_span(Sentence& s, const std::string& words, int sentence = 0) {
  auto r = s.add(words);
  return sp(r.first, r.second, sentence);
}

class Gen {
 public:
  explicit Gen(std::mt19937_64& rng) : rng_(rng) {}

  std::size_t below(std::size_t n) { return static_cast<std::size_t>(rng_() % n); }
  bool chance(int percent) { return static_cast<int>(below(100)) < percent; }
  template <class T>
  const T& pick(const std::vector<T>& v) { return v[below(v.size())]; }

  // "the big red cube", "all the houses", "3 towers", "that", "the fluffy object", ...
  json ref_filters(Sentence& s, bool allow_location = true, bool allow_coref = true, int sentence = 0) {
    json f = json::object();
    json triples = json::array();
    int form = static_cast<int>(below(10));
    if (allow_coref && form == 0) {
      s.add(pick(Strings{"that", "this", "it"}));
      return {{"contains_coreference", "yes"}};
    }
    if (form == 1) {
      s.add(pick(Strings{"that", "this"}));
      triples.push_back(triple("has_name", s.add(pick(kObjects)), sentence));
      f["contains_coreference"] = "yes";
      f["triples"] = triples;
      return f;
    }
    bool plural = false;
    if (form == 2) {
      s.add(pick(Strings{"all the", "every", "each", "all of the"}));
      plural = s.tokens.back() != "every" && s.tokens.back() != "each";
      f["selector"]["return_quantity"] = "ALL";
    } else if (form == 3) {
      f["selector"]["return_quantity"] = {{"random", add_span(s, pick(kNumbers), sentence)}};
      f["selector"]["same"] = "DISALLOWED";
      plural = true;
    } else {
      s.add("the");
    }
    if (chance(35)) triples.push_back(triple("has_size", s.add(pick(kSizes)), sentence));
    if (chance(35)) triples.push_back(triple("has_colour", s.add(pick(kColours)), sentence));
    if (form == 4 && triples.empty()) {
      triples.push_back(triple("has_tag", s.add(pick(kTags)), sentence));
      s.add(pick(Strings{"thing", "object", "structure"}));
    } else if (chance(15) && !triples.empty()) {
      s.add(pick(Strings{"thing", "object", "one"}));
    } else {
      std::string name = pick(kObjects);
      if (plural) name = name == "box" ? "boxes" : name + "s";
      triples.push_back(triple("has_name", s.add(name), sentence));
    }
    if (!triples.empty()) f["triples"] = triples;
    if (allow_location && chance(20)) {
      auto [words, dir] = pick(kDirections);
      s.add(words);
      s.add("the");
      json inner = {{"triples", json::array({triple("has_name", s.add(pick(kObjects)), sentence)})}};
      f["selector"]["location"] = {{"relative_direction", dir}, {"reference_object", {{"filters", inner}}}};
    }
    return f;
  }

  json reference(Sentence& s) { return {{"filters", ref_filters(s, false, false)}}; }

  // A location phrase for MOVE/BUILD/DIG/DANCE.
  json location(Sentence& s, bool for_move) {
    switch (below(8)) {
      case 0:
        if (for_move) { s.add(pick(Strings{"here", "there", "over there"})); return {{"contains_coreference", "yes"}}; }
        s.add("there");
        return {{"contains_coreference", "yes"}};
      case 1: {
        s.add(pick(Strings{"to", "at"}));
        int a = static_cast<int>(below(40)) - 20, b = 60 + static_cast<int>(below(8)), c = static_cast<int>(below(40)) - 20;
        auto span = s.add(std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(c));
        return {{"reference_object", {{"special_reference", {{"coordinates_span", sp(span.first, span.second)}}}}}};
      }
      case 2:
        s.add(pick(Strings{"where i am looking", "at where i am looking"}));
        return {{"reference_object", special("SPEAKER_LOOK")}};
      case 3: {
        auto steps = s.add(pick(kNumbers));
        s.add("steps");
        auto [w, dir] = pick(kBareDirections);
        s.add(w);
        return {{"steps", sp(steps.first, steps.second)}, {"relative_direction", dir}, {"reference_object", special("AGENT")}};
      }
      case 4: {
        s.add("between the");
        auto a = s.add(pick(kObjects));
        s.add("and the");
        auto b = s.add(pick(kObjects));
        return {{"relative_direction", "BETWEEN"},
                {"reference_object_1", {{"filters", {{"triples", json::array({triple("has_name", a)})}}}}},
                {"reference_object_2", {{"filters", {{"triples", json::array({triple("has_name", b)})}}}}}};
      }
      case 5:
        if (for_move) { s.add("to me"); return {{"reference_object", special("SPEAKER")}}; }
        [[fallthrough]];
      default: {
        auto [w, dir] = pick(kDirections);
        s.add(w);
        json ref = reference(s);
        json loc = {{"reference_object", ref}};
        if (dir != "NEAR" || w != "to") loc["relative_direction"] = dir;
        return loc;
      }
    }
  }

  json act_build(Sentence& s) {
    s.add(pick(Strings{"build", "make", "construct", "build", "make"}));
    json f = json::object();
    json triples = json::array();
    bool plural = false;
    if (chance(20)) {
      auto n = s.add(pick(kNumbers));
      f["selector"] = {{"return_quantity", {{"random", sp(n.first, n.second)}}}, {"same", "ALLOWED"}};
      plural = true;
    } else {
      s.add("a");
    }
    if (chance(25)) {
      auto l = s.add(std::to_string(2 + below(9)));
      s.add("x");
      auto w = s.add(std::to_string(2 + below(9)));
      triples.push_back(triple("has_length", l));
      triples.push_back(triple("has_width", w));
    }
    if (chance(35)) triples.push_back(triple("has_size", s.add(pick(kSizes))));
    if (chance(30)) triples.push_back(triple("has_colour", s.add(pick(kColours))));
    if (chance(35)) triples.push_back(triple("has_block_type", s.add(pick(kMaterials))));
    std::string shape = pick(kShapes);
    if (plural) shape += (shape.back() == 'h' ? "es" : "s");
    triples.push_back(triple("has_name", s.add(shape)));
    f["triples"] = triples;
    json a = {{"action_type", "BUILD"}, {"schematic", {{"filters", f}}}};
    if (chance(50)) a["location"] = location(s, false);
    return a;
  }
  json act_copy(Sentence& s) {
    s.add(pick(Strings{"copy", "make a copy of", "duplicate", "replicate"}));
    json a = {{"action_type", "BUILD"}};
    if (chance(25)) {
      s.add("where i am looking");
      a["reference_object"] = {{"filters", {{"selector", {{"location", {{"reference_object", special("SPEAKER_LOOK")}}}}}}}};
    } else {
      a["reference_object"] = {{"filters", ref_filters(s, false)}};
    }
    if (chance(60)) a["location"] = location(s, false);
    return a;
  }
  json act_destroy(Sentence& s) {
    s.add(pick(Strings{"destroy", "remove", "break", "demolish", "tear down", "get rid of"}));
    return {{"action_type", "DESTROY"}, {"reference_object", {{"filters", ref_filters(s)}}}};
  }
  json act_dig(Sentence& s) {
    s.add(pick(Strings{"dig", "dig", "excavate"}));
    s.add("a");
    json triples = json::array();
    if (chance(50)) {
      triples.push_back(triple("has_length", s.add(std::to_string(1 + below(9)))));
      s.add("x");
      triples.push_back(triple("has_width", s.add(std::to_string(1 + below(9)))));
      if (chance(40)) {
        s.add("x");
        triples.push_back(triple("has_depth", s.add(std::to_string(1 + below(9)))));
      }
    } else if (chance(40)) {
      triples.push_back(triple("has_size", s.add(pick(kSizes))));
    }
    triples.push_back(triple("has_name", s.add(pick(Strings{"hole", "pit", "tunnel", "mine", "trench", "cave"}))));
    json a = {{"action_type", "DIG"}, {"schematic", {{"filters", {{"triples", triples}}}}}};
    if (chance(40)) a["location"] = location(s, false);
    else if (chance(25)) {
      s.add("until you find");
      json block = add_span(s, pick(kMaterials));
      a["stop_condition"] = {{"condition_type", "ADJACENT_TO_BLOCK_TYPE"}, {"block_type", block}};
    }
    return a;
  }
  json act_fill(Sentence& s) {
    s.add(pick(Strings{"fill", "fill up", "fill in", "cover up"}));
    json a = {{"action_type", "FILL"}};
    if (chance(40)) {
      s.add(pick(Strings{"that", "this"}));
      s.add("hole");
      a["reference_object"] = {{"filters", {{"contains_coreference", "yes"}}}};
    } else {
      s.add("the");
      json triples = json::array();
      if (chance(30)) triples.push_back(triple("has_size", s.add(pick(kSizes))));
      triples.push_back(triple("has_name", s.add(pick(Strings{"hole", "pit", "trench", "ditch"}))));
      a["reference_object"] = {{"filters", {{"triples", triples}}}};
    }
    if (chance(60)) {
      s.add(pick(Strings{"with", "using"}));
      a["schematic"] = {{"filters", {{"triples", json::array({triple("has_block_type", s.add(pick(kMaterials)))})}}}};
    }
    return a;
  }
  json act_spawn(Sentence& s) {
    s.add(pick(Strings{"spawn", "spawn", "summon"}));
    auto [one, many] = pick(kMobs);
    json f = json::object();
    if (chance(60)) {
      auto n = s.add(pick(kNumbers));
      f["selector"] = {{"return_quantity", {{"random", sp(n.first, n.second)}}}, {"same", "ALLOWED"}};
      f["triples"] = json::array({triple("has_name", s.add(many))});
    } else {
      s.add("a");
      f["triples"] = json::array({triple("has_name", s.add(one))});
    }
    return {{"action_type", "SPAWN"}, {"reference_object", {{"filters", f}}}};
  }
  json act_freebuild(Sentence& s) {
    s.add(pick(Strings{"complete", "finish"}));
    return {{"action_type", "FREEBUILD"}, {"reference_object", {{"filters", ref_filters(s)}}}};
  }
  json act_move(Sentence& s, json* removal) {
    switch (below(5)) {
      case 0: {
        s.add("follow");
        json ref = chance(40) ? (s.add("me"), special("SPEAKER")) : reference(s);
        return {{"action_type", "MOVE"}, {"location", {{"reference_object", ref}}}, {"stop_condition", {{"condition_type", "NEVER"}}}};
      }
      case 1: {
        s.add(pick(Strings{"go", "move", "walk"}));
        auto [w, dir] = pick(kBareDirections);
        s.add(w);
        json loc = {{"relative_direction", dir}, {"reference_object", special("AGENT")}};
        if (chance(60)) {
          loc["steps"] = add_span(s, pick(kNumbers));
          auto unit = s.add(pick(Strings{"steps", "meters", "blocks"}));
          if (s.tokens.back() != "steps") loc["has_measure"] = sp(unit.first, unit.second);
        }
        return {{"action_type", "MOVE"}, {"location", loc}};
      }
      case 2:
        s.add(pick(Strings{"come here", "come back here"}));
        return {{"action_type", "MOVE"}, {"location", {{"contains_coreference", "yes"}}}};
      default: {
        s.add(pick(Strings{"go", "move", "walk", "head"}));
        json a = {{"action_type", "MOVE"}, {"location", location(s, true)}};
        (void)removal;
        return a;
      }
    }
  }
  json act_dance(Sentence& s, json* removal) {
    switch (below(4)) {
      case 0: {
        s.add("turn");
        auto [w, sign] = pick(std::vector<std::pair<std::string, std::string>>{{"left", ""}, {"right", "-"}});
        s.add(w);
        std::string angle = "90";
        if (chance(50)) {
          angle = pick(Strings{"45", "90", "135", "180"});
          s.add(angle + " degrees");
        }
        return {{"action_type", "DANCE"}, {"dance_type", {{"body_turn", {{"relative_yaw", fixed(sign + angle)}}}}}};
      }
      case 1: {
        std::string verb = pick(Strings{"look", "point"});
        s.add(verb + " at");
        json loc = {{"reference_object", reference(s)}};
        return {{"action_type", "DANCE"}, {"dance_type", {{verb == "look" ? "look_turn" : "point", {{"location", loc}}}}}};
      }
      default: {
        auto v = s.add(pick(kDances));
        json a = {{"action_type", "DANCE"}, {"dance_type", {{"filters", {{"triples", json::array({triple("has_name", v)})}}}}}};
        if (chance(30)) {
          s.add("around the");
          auto n = s.add(pick(kObjects));
          a["location"] = {{"relative_direction", chance(50) ? "CLOCKWISE" : "ANTICLOCKWISE"},
                           {"reference_object", {{"filters", {{"triples", json::array({triple("has_name", n)})}}}}}};
          s.add(a["location"]["relative_direction"] == "CLOCKWISE" ? "clockwise" : "anticlockwise");
        }
        if (removal && chance(30)) {
          auto n = s.add(pick(kNumbers));
          s.add("times");
          *removal = {{"condition_type", "COMPARATOR"},
                      {"condition", {{"comparison_type", "EQUAL"},
                                     {"input_left", {{"filters", {{"output", {{"attribute", "RUN_COUNT"}}}, {"special", fixed("THIS")}}}}},
                                     {"input_right", {{"value", sp(n.first, n.second)}}}}}};
        }
        return a;
      }
    }
  }
  json act_get(Sentence& s) {
    bool bring = chance(40);
    s.add(bring ? pick(Strings{"bring", "give"}) : pick(Strings{"get", "fetch", "grab", "pick up"}));
    json a = {{"action_type", "GET"}};
    if (bring && chance(50)) {
      s.add("me");
      a["reference_object"] = reference(s);
      a["receiver"] = {{"reference_object", special("SPEAKER")}};
      return a;
    }
    a["reference_object"] = reference(s);
    if (bring) {
      s.add("to me");
      a["receiver"] = {{"reference_object", special("SPEAKER")}};
    }
    return a;
  }
  json act_scout(Sentence& s) {
    s.add(pick(Strings{"find", "look for", "search for"}));
    return {{"action_type", "SCOUT"}, {"reference_object", reference(s)}};
  }
  json act_control(Sentence& s, const std::string& type) {
    static const std::vector<std::pair<std::string, std::string>> kTargets = {
        {"building", "BUILD"}, {"digging", "DIG"}, {"moving", "MOVE"}, {"dancing", "DANCE"}, {"walking", "MOVE"}};
    json a = {{"action_type", type}};
    if (type == "STOP") s.add(pick(Strings{"stop", "halt", "pause", "stop", "freeze"}));
    else if (type == "RESUME") s.add(pick(Strings{"resume", "continue", "keep going", "carry on"}));
    else s.add(pick(Strings{"undo", "undo that", "revert that"}));
    if (type != "UNDO" && s.tokens.size() == 1 && chance(40)) {
      a["target_action_type"] = add_span(s, pick(kTargets).first);
    }
    return a;
  }

  json action(Sentence& s, const std::string& kind, json* removal) {
    if (kind == "build") return act_build(s);
    if (kind == "copy") return act_copy(s);
    if (kind == "destroy") return act_destroy(s);
    if (kind == "dig") return act_dig(s);
    if (kind == "fill") return act_fill(s);
    if (kind == "spawn") return act_spawn(s);
    if (kind == "freebuild") return act_freebuild(s);
    if (kind == "move") return act_move(s, removal);
    if (kind == "dance") return act_dance(s, removal);
    if (kind == "get") return act_get(s);
    if (kind == "scout") return act_scout(s);
    if (kind == "stop") return act_control(s, "STOP");
    if (kind == "resume") return act_control(s, "RESUME");
    return act_control(s, "UNDO");
  }

  json command(Sentence& s, const std::string& kind) {
    s.add(pick(kPrefixes));
    json removal;
    json a = action(s, kind, &removal);
    json lf = {{"dialogue_type", "HUMAN_GIVE_COMMAND"}, {"action_sequence", json::array({a})}};
    if (!removal.is_null()) lf["remove_condition"] = removal;
    return lf;
  }

  json composite(Sentence& s) {
    static const Strings kParts = {"build", "destroy", "dig", "fill", "spawn", "move", "dance", "get", "copy"};
    s.add(pick(kPrefixes));
    json seq = json::array();
    seq.push_back(action(s, pick(kParts), nullptr));
    int more = chance(20) ? 2 : 1;
    for (int i = 0; i < more; ++i) {
      s.add(pick(Strings{"and then", "then", "and"}));
      seq.push_back(action(s, pick(kParts), nullptr));
    }
    return {{"dialogue_type", "HUMAN_GIVE_COMMAND"}, {"action_sequence", seq}};
  }

  json get_memory(Sentence& s) {
    switch (below(4)) {
      case 0: {
        s.add("how many");
        std::string name = pick(kObjects);
        json triples = json::array();
        if (chance(30)) triples.push_back(triple("has_colour", s.add(pick(kColours))));
        triples.push_back(triple("has_name", s.add(name == "box" ? "boxes" : name + "s")));
        s.add(pick(Strings{"are there", "do you see", "are there"}));
        return {{"dialogue_type", "GET_MEMORY"}, {"filters", {{"triples", triples}, {"output", "COUNT"}, {"memory_type", "REFERENCE_OBJECT"}}}};
      }
      case 1: {
        s.add(pick(Strings{"what color is", "what colour is"}));
        json f = ref_filters(s, false);
        f["output"] = {{"attribute", "COLOUR"}};
        return {{"dialogue_type", "GET_MEMORY"}, {"filters", f}};
      }
      case 2:
        s.add("what are you doing");
        return {{"dialogue_type", "GET_MEMORY"},
                {"filters", {{"memory_type", "TASKS"},
                             {"triples", json::array({{{"pred_text", "has_tag"}, {"obj_text", fixed("CURRENTLY_RUNNING")}}})},
                             {"output", {{"attribute", "NAME"}}}}}};
      default: {
        s.add("what is");
        json f = ref_filters(s, false);
        f["output"] = {{"attribute", "NAME"}};
        f["memory_type"] = "REFERENCE_OBJECT";
        return {{"dialogue_type", "GET_MEMORY"}, {"filters", f}};
      }
    }
  }

  json put_memory(Sentence& s) {
    switch (below(3)) {
      case 0: {
        bool good = chance(60);
        s.add(good ? pick(Strings{"good job", "well done", "great job", "nice work"}) : pick(Strings{"bad job", "wrong", "that is wrong"}));
        return {{"dialogue_type", "PUT_MEMORY"},
                {"upsert", {{"memory_data", {{"memory_type", "REWARD"}, {"reward_value", good ? "POSITIVE" : "NEGATIVE"}}}}}};
      }
      case 1: {
        s.add(pick(Strings{"that is", "this is"}));
        auto t = s.add(pick(kTags));
        return {{"dialogue_type", "PUT_MEMORY"},
                {"filters", {{"contains_coreference", "yes"}}},
                {"upsert", {{"memory_data", {{"memory_type", "TRIPLE"}, {"triples", json::array({triple("has_tag", t)})}}}}}};
      }
      default: {
        s.add(pick(Strings{"tag", "label"}));
        json f = ref_filters(s, false);
        s.add("as");
        auto t = s.add(pick(kTags));
        return {{"dialogue_type", "PUT_MEMORY"},
                {"filters", f},
                {"upsert", {{"memory_data", {{"memory_type", "TRIPLE"}, {"triples", json::array({triple("has_tag", t)})}}}}}};
      }
    }
  }

  // Two turns: an object named in the earlier turn, the action in the current one.
  GeneratedExample multi_turn() {
    Sentence first, now;
    first.add(pick(Strings{"i want a", "i need a", "there should be a"}));
    json triples = json::array();
    if (chance(60)) triples.push_back(triple("has_colour", first.add(pick(kColours)), 1));
    triples.push_back(triple("has_name", first.add(pick(kShapes)), 1));
    now.add(pick(Strings{"build it", "make it", "build one"}));
    json a = {{"action_type", "BUILD"}, {"schematic", {{"filters", {{"triples", triples}}}}}};
    if (chance(50)) {
      now.add("here");
      a["location"] = {{"contains_coreference", "yes"}};
    }
    GeneratedExample ex;
    ex.history = {first.text()};
    ex.utterance = now.text();
    ex.logical_form = {{"dialogue_type", "HUMAN_GIVE_COMMAND"}, {"action_sequence", json::array({a})}};
    ex.kind = "multi_turn";
    return ex;
  }

 private:
  std::mt19937_64& rng_;
};

}  // namespace

TemplateGenerator::TemplateGenerator(std::uint64_t seed) : rng_(seed) {}

const std::vector<std::string>& TemplateGenerator::kinds() {
  static const std::vector<std::string> k = {"build", "copy", "destroy", "dig", "fill", "spawn", "freebuild",
                                             "move", "dance", "get", "scout", "stop", "resume", "undo",
                                             "get_memory", "put_memory", "noop", "get_capabilities",
                                             "composite", "multi_turn"};
  return k;
}

GeneratedExample TemplateGenerator::next() {
  const std::string kind = kinds()[counter_++ % kinds().size()];
  Gen g(rng_);
  if (kind == "multi_turn") return g.multi_turn();
  Sentence s;
  json lf;
  if (kind == "get_memory") lf = g.get_memory(s);
  else if (kind == "put_memory") lf = g.put_memory(s);
  else if (kind == "noop") { s.add(g.pick(kNoops)); lf = {{"dialogue_type", "NOOP"}}; }
  else if (kind == "get_capabilities") {
    s.add(g.pick(Strings{"what can you do", "what are your capabilities"}));
    lf = {{"dialogue_type", "GET_CAPABILITIES"}, {"action_type", "ANY"}};
  } else if (kind == "composite") lf = g.composite(s);
  else lf = g.command(s, kind);
  return GeneratedExample{s.text(), {}, std::move(lf), kind};
}

std::vector<GeneratedExample> TemplateGenerator::generate(std::size_t n) {
  std::vector<GeneratedExample> out;
  out.reserve(n);
  for (std::size_t i = 0; i < n; ++i) out.push_back(next());
  return out;
}

nlohmann::json to_record(const GeneratedExample& e) {
  json r = {{"utterance", e.utterance}, {"logical_form", e.logical_form}};
  if (!e.history.empty()) r["history"] = e.history;
  return r;
}

}  // namespace droidlet::nlu
