// "nlu/grammar": a rule parser over the pre-processed tokens. Clause = optional politeness
// prefix, a verb from the action lexicon, then noun phrases and location phrases whose words
// are classified by small vocabularies (colours, sizes, materials, generic nouns). It is the
// strong, predictable parser for the commands the agents need; anything it cannot read is NOOP.
#include <algorithm>
#include <cctype>
#include <optional>
#include <set>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "droidlet/dsl/tokenize.hpp"
#include "droidlet/nlu/semantic_parser.hpp"
#include "nlu/grammar.hpp"
#include "nlu/lexicon.hpp"

namespace droidlet::nlu {
namespace {

using nlohmann::json;
using Words = std::unordered_set<std::string>;

const Words kColours = {"red", "blue", "green", "yellow", "orange", "purple", "pink", "black", "white", "grey",
                        "gray", "brown", "cyan", "magenta", "silver", "violet", "golden", "turquoise", "beige"};
const Words kSizes = {"tiny", "small", "little", "big", "large", "huge", "gigantic", "giant", "enormous", "medium",
                      "massive", "short", "tall", "long", "wide", "thin", "thick", "narrow", "mini", "colossal",
                      "humongous", "biggest", "smallest", "largest", "tallest", "miniature", "sized", "microscopic",
                      "deep", "shallow"};
const Words kIntensifiers = {"very", "really", "super", "extremely", "quite", "so", "fairly", "pretty"};
const Words kMaterials = {"gold", "stone", "wood", "wooden", "dirt", "iron", "glass", "sand", "cobblestone", "brick",
                          "bricks", "diamond", "emerald", "wool", "plank", "planks", "oak", "spruce", "birch",
                          "granite", "obsidian", "clay", "ice", "snow", "concrete", "quartz", "lapis", "redstone",
                          "coal", "gravel", "netherrack", "marble", "cobble", "sandstone", "terracotta", "lava",
                          "water", "bedrock", "mud", "copper", "steel", "golden", "jungle", "acacia", "sponge",
                          "andesite", "diorite", "prismarine", "purpur", "glowstone", "bookshelf", "mycelium",
                          "podzol", "cobweb", "tnt", "netherite", "air"};
// Words that start a block type only when one follows ("dark oak", "polished granite").
const Words kBlockStarters = {"dark", "polished", "smooth", "coarse", "wet", "flowing", "still", "mossy", "cracked",
                              "chiseled", "packed", "nether", "soul", "stained", "cut"};
const Words kGeneric = {"thing", "things", "object", "objects", "structure", "structures", "shape", "shapes", "one",
                        "ones", "stuff", "item", "items", "block", "blocks"};
// Object names whose first word would otherwise read as a colour or a material ("iron farm").
const std::set<std::pair<std::string, std::string>> kCompoundNames = {
    {"red", "dwarf"}, {"iron", "farm"}, {"air", "balloon"}};
const Words kMobs = {"sheep", "pig", "pigs", "cow", "cows", "chicken", "chickens", "horse", "horses", "zombie",
                     "zombies", "skeleton", "skeletons", "creeper", "creepers", "spider", "spiders", "wolf", "wolves",
                     "cat", "cats", "rabbit", "rabbits", "llama", "llamas", "villager", "villagers", "bee", "bees",
                     "fox", "foxes", "enderman", "endermen", "mooshroom", "mooshrooms", "ocelot", "ocelots",
                     "parrot", "parrots", "squid", "bat", "bats", "dog", "dogs", "goat", "goats", "mob", "mobs",
                     "animal", "animals", "slime", "slimes", "witch", "witches", "donkey", "donkeys", "mule",
                     "mules", "guardian", "guardians", "silverfish", "parrot", "vex", "stray", "strays", "endermite",
                     "endermites", "shulker", "shulkers", "ghast", "ghasts", "blaze", "blazes", "pillager",
                     "pillagers", "husk", "husks", "phantom", "phantoms", "golem", "golems", "dolphin", "dolphins",
                     "turtle", "turtles", "panda", "pandas", "evoker", "evokers", "vindicator", "vindicators"};
// Two-word Minecraft mob names whose last word alone is not a mob ("magma cube" vs "cube").
const std::set<std::pair<std::string, std::string>> kMobPairs = {
    {"magma", "cube"}, {"magma", "cubes"}, {"polar", "bear"}, {"polar", "bears"}, {"zombie", "pigman"},
    {"zombie", "pigmen"}, {"iron", "golem"}, {"snow", "golem"}, {"wither", "skeleton"}, {"elder", "guardian"},
    {"ender", "dragon"}, {"tropical", "fish"}, {"sea", "turtle"}, {"wandering", "trader"}, {"trader", "llama"},
    {"cave", "spider"}, {"cave", "spiders"}, {"skeleton", "horse"}, {"zombie", "horse"}, {"zombie", "villager"},
    {"puffer", "fish"}, {"glow", "squid"}, {"iron", "golems"}, {"snow", "golems"}};
const Words kMoreMobs = {"bear", "bears", "pigman", "pigmen", "piglin", "piglins", "hoglin", "hoglins", "wither",
                         "dragon", "pufferfish", "salmon", "cod", "axolotl", "axolotls", "strider", "striders",
                         "trader", "traders", "ravager", "ravagers", "drowned", "zoglin", "illager", "illagers"};
// Shapes the voxel agent builds, as droidlet's templates name them.
const Words kShapes = {"cube", "cuboid", "box", "rectanguloid", "sphere", "ball", "dome", "pyramid", "square",
                       "rectangle", "circle", "disk", "triangle", "ellipsoid", "tower", "stack", "slab", "platform",
                       "block", "arch", "shell", "wall", "ring", "column", "pillar"};
// Words that continue a block type name after its first word ("gold ore", "oak wood plank").
const Words kBlockWords = {"ore", "block", "blocks", "wood", "plank", "planks", "sapling", "saplings", "leaves", "log",
                           "logs", "oak", "lazuli", "stone", "brick", "bricks", "sandstone", "water", "lava", "dirt",
                           "sponge", "granite", "diorite", "andesite", "quartz", "glass", "pane", "wool", "concrete",
                           "powder", "terracotta", "slab", "stairs", "fence", "cobblestone", "ice", "sand", "gravel",
                           "prismarine", "lamp", "spruce", "birch", "jungle", "acacia"};
// "with radius 4": the attribute words of a schematic and their predicates.
const std::unordered_map<std::string, std::string> kSchematicAttrs = {
    {"height", "has_height"}, {"radius", "has_radius"}, {"base", "has_base"}, {"thickness", "has_thickness"},
    {"width", "has_width"}, {"length", "has_length"}, {"depth", "has_depth"}, {"size", "has_size"},
    {"slope", "has_slope"}, {"distance", "has_distance"}, {"orientation", "has_orientation"}};
const Words kHoles = {"hole", "holes", "tunnel", "tunnels", "cave", "caves", "pit", "pits", "mine", "mines",
                      "trench", "trenches", "ditch", "ditches", "pond", "ponds", "well", "wells"};
const Words kNumberWords = {"one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten",
                            "eleven", "twelve", "thirteen", "fourteen", "fifteen", "sixteen", "seventeen",
                            "eighteen", "nineteen", "twenty", "thirty", "forty", "fifty", "sixty", "seventy",
                            "eighty", "ninety", "hundred", "dozen"};
const Words kVagueCounts = {"few", "several", "many", "some", "couple"};
const Words kUnits = {"steps", "step", "blocks", "block", "meters", "meter", "metres", "metre", "spaces", "space",
                      "feet", "foot", "squares", "square", "units", "unit", "m", "tile", "tiles", "cm",
                      "centimeters", "centimeter", "centimetres", "centimetre", "inches", "inch", "yards", "yard"};
const Words kDemonstratives = {"that", "this", "those", "these", "it", "them"};
// Words that never sit inside an object description: they mark chit-chat, not commands.
const Words kChatWords = {"me", "i", "he", "she", "her", "him", "his", "they", "we", "us", "our", "their", "my",
                          "your", "yours", "you", "who", "why", "ass", "fucking", "damn", "goddammit", "what"};
// Statement values that are opinions about the conversation, not properties of an object.
const Words kChatValues = {"right", "true", "nuts", "it", "wrong", "fine", "ok", "okay", "enough", "all", "that",
                           "this", "crazy", "funny", "great", "good", "bad", "fair", "possible", "impossible",
                           "serious", "important", "suicide", "bullshit", "disaster", "interesting", "weird",
                           "amazing", "terrible", "awful", "perfect", "correct", "incorrect", "ridiculous", "insane",
                           "not", "so", "why", "what", "how", "over", "done", "mine", "yours"};

bool is_int(const std::string& w) {
  std::size_t i = (w.size() > 1 && (w[0] == '-' || w[0] == '+')) ? 1 : 0;
  if (i >= w.size()) return false;
  for (; i < w.size(); ++i)
    if (!std::isdigit(static_cast<unsigned char>(w[i]))) return false;
  return true;
}
// "0.2" (meters): a distance may be a decimal
bool is_decimal(const std::string& w) {
  const auto dot = w.find('.');
  return dot != std::string::npos && dot > 0 && dot + 1 < w.size() && is_int(w.substr(0, dot)) &&
         std::all_of(w.begin() + static_cast<long>(dot) + 1, w.end(), [](char c) { return c >= '0' && c <= '9'; });
}
bool is_count_word(const std::string& w) { return is_int(w) || is_decimal(w) || kNumberWords.count(w) > 0; }

json sp(int s, int e) { return json::array({0, json::array({s, e})}); }
json fixed(const std::string& v) { return {{"fixed_value", v}}; }
json special(const std::string& v) { return {{"special_reference", fixed(v)}}; }
json triple(const std::string& pred, int s, int e) { return {{"pred_text", pred}, {"obj_text", sp(s, e)}}; }

// One direction cue: the words, the relative_direction, and whether a landmark follows.
struct Cue {
  std::vector<std::string> words;
  const char* direction;  // nullptr: plain "to/at"
};
const std::vector<Cue>& cues() {
  static const std::vector<Cue> k = {
      {{"to", "the", "left", "of"}, "LEFT"},   {{"on", "the", "left", "of"}, "LEFT"},
      {{"to", "the", "right", "of"}, "RIGHT"}, {{"on", "the", "right", "of"}, "RIGHT"},
      {{"towards", "the", "left", "of"}, "LEFT"}, {{"towards", "the", "right", "of"}, "RIGHT"},
      {{"in", "front", "of"}, "FRONT"},        {{"in", "the", "front", "of"}, "FRONT"},
      {{"to", "the", "top", "of"}, "UP"},      {{"at", "the", "top", "of"}, "UP"},
      {{"on", "top", "of"}, "UP"},             {{"in", "back", "of"}, "BACK"},
      {{"at", "the", "back", "of"}, "BACK"},   {{"in", "the", "middle", "of"}, "BETWEEN"},
      {{"in", "between"}, "BETWEEN"},          {{"between"}, "BETWEEN"},
      {{"away", "from"}, "AWAY"},              {{"next", "to"}, "NEAR"},
      {{"close", "to"}, "NEAR"},               {{"near"}, "NEAR"},
      {{"nearby"}, "NEAR"},                    {{"beside"}, "NEAR"},
      {{"left", "of"}, "LEFT"},                {{"right", "of"}, "RIGHT"},
      {{"to", "the", "left"}, "LEFT"},         {{"to", "the", "right"}, "RIGHT"},
      {{"to", "your", "left"}, "LEFT"},        {{"to", "your", "right"}, "RIGHT"},
      {{"to", "my", "left"}, "LEFT"},          {{"to", "my", "right"}, "RIGHT"},
      {{"behind"}, "BACK"},                    {{"above"}, "UP"},
      {{"over"}, "UP"},                        {{"below"}, "DOWN"},
      {{"under"}, "DOWN"},                     {{"underneath"}, "DOWN"},
      {{"beneath"}, "DOWN"},                   {{"inside", "of"}, "INSIDE"},
      {{"inside"}, "INSIDE"},                  {{"within"}, "INSIDE"},
      {{"outside", "of"}, "OUTSIDE"},          {{"outside"}, "OUTSIDE"},
      {{"around"}, "AROUND"},                  {{"left"}, "LEFT"},
      {{"right"}, "RIGHT"},                    {{"forward"}, "FRONT"},
      {{"forwards"}, "FRONT"},                 {{"ahead"}, "FRONT"},
      {{"backward"}, "BACK"},                  {{"backwards"}, "BACK"},
      {{"back"}, "BACK"},                      {{"up"}, "UP"},
      {{"upwards"}, "UP"},                     {{"down"}, "DOWN"},
      {{"downwards"}, "DOWN"},                 {{"towards"}, nullptr},
      {{"toward"}, nullptr},                   {{"to"}, nullptr},
      {{"at"}, nullptr},                       {{"in"}, "INSIDE"},
      {{"on"}, "UP"},                          {{"by"}, "NEAR"},
  };
  return k;
}

class Parser {
 public:
  explicit Parser(std::vector<std::string> tokens, detail::Lexicon* lexicon = nullptr, std::set<int> restrictive = {})
      : t_(std::move(tokens)), lex_(lexicon), restrictive_(std::move(restrictive)) {}

  json run() {
    int b = 0, e = static_cast<int>(t_.size());
    while (e > b && is_punct(t_[e - 1])) --e;
    while (b < e && is_punct(t_[b])) ++b;
    if (b >= e || e - b > 60) return noop();
    if (auto r = reward(b, e)) return *r;
    if (auto c = control_idiom(b, e)) return *c;
    if (auto q = question(b, e)) return *q;
    if (auto p = put_memory(strip_prefix(b, e), e)) return *p;
    return command(b, e);
  }

  // The action type of the verb (the tables' or WordNet's) at token i, or "".
  std::string verb_type_at(int i) const {
    auto v = verb_of(i, static_cast<int>(t_.size()), true);
    return v ? v->type : "";
  }

  // The whole chat read as a clarifying location ("behind the spider") for `action_type`.
  std::optional<json> as_location(const std::string& action_type) {
    int b = 0, e = static_cast<int>(t_.size());
    e = strip_suffix(b, e);
    b = strip_prefix(b, e);
    if (b >= e || e - b > 30 || !cue_at(b, e)) return std::nullopt;
    return location(b, e, action_type);
  }
  // What a follow-up turn adds to the last command, whose family is `type` (BUILD for anything
  // built or copied, FILL, DIG, MOVE): a material ("use stone", "build using sand") or a
  // location with its stop condition ("to the left of until you see sand"), after an optional
  // verb restating that command ("replicate behind that"). Keys: block_type, location, stop_condition.
  std::optional<json> as_addition(const std::string& type) {
    int b = 0, e = static_cast<int>(t_.size());
    e = strip_suffix(b, e);
    b = strip_prefix(b, e);
    if (b >= e || e - b > 30) return std::nullopt;
    if (seq(b, e, {"do", "the", "construction"})) {
      b += 3;
    } else if (auto v = verb_of(b, e); v && b + v->length < e) {
      const bool same = v->type == type || (type == "BUILD" && v->type == "COPY");
      if (!same) return std::nullopt;
      b += v->length;
    }
    json out = json::object();
    if (in(b, e, {"use", "using", "with"}) && (type == "BUILD" || type == "FILL")) {
      int s = b + 1;
      if (at(s, e, "some")) ++s;
      if (s >= e) return std::nullopt;
      for (int i = s; i < e; ++i)
        if (!std::isalpha(static_cast<unsigned char>(t_[i][0])) || kChatWords.count(t_[i])) return std::nullopt;
      out["block_type"] = triple("has_block_type", s, e - 1);
      return out;
    }
    json stop;
    int x = take_until(b, e, stop);
    if (stop.is_null() && type == "MOVE") x = take_dig_target(b, x, stop);
    if (b >= x || !cue_at(b, x)) return std::nullopt;
    auto loc = location(b, x, type);
    if (!loc) return std::nullopt;
    out["location"] = *loc;
    if (!stop.is_null()) out["stop_condition"] = stop;
    return out;
  }
  // The whole chat read as a clarifying description ("the medium green ones").
  std::optional<json> as_reference() {
    int b = 0, e = static_cast<int>(t_.size());
    e = strip_suffix(b, e);
    if (b >= e || e - b > 30 || !in(b, e, {"the", "that", "this", "those", "these"})) return std::nullopt;
    return ref_filters(b, e);
  }

 private:
  std::vector<std::string> t_;
  detail::Lexicon* lex_ = nullptr;  // WordNet: verbs outside the tables below (may be absent)
  bool helped_ = false;  // the clause being read began with "help me"
  bool look_mobs_ = false;
  // token positions where a location phrase began a relative clause ("the tower that is next to
  // the tree"): it says which object, never where a copy goes
  std::set<int> restrictive_;
  int clause_b_ = 0;  // where the clause being read starts, politeness included  // a pointed-at mob resolves by the speaker's look (statements, following)

  // The name span of a filters' has_name triple: {start, end}, or {-1, -1}.
  static std::pair<int, int> name_span(const json& filters) {
    if (!filters.contains("triples")) return {-1, -1};
    for (const auto& t : filters["triples"])
      if (t["pred_text"] == "has_name" && t["obj_text"].is_array())
        return {t["obj_text"][1][0].get<int>(), t["obj_text"][1][1].get<int>()};
    return {-1, -1};
  }
  // Only a counted plain shape ("5 hollow cubes"), nothing else said of it.
  bool bare_shape(const json& filters) const {
    if (!filters.contains("triples") || filters["triples"].size() != 1) return false;
    auto [s, x] = name_span(filters);
    if (s < 0 || !kShapes.count(dsl::lemmatize(t_[x]))) return false;
    for (int k = s; k < x; ++k)
      if (!in(k, x, {"hollow", "empty", "spherical"})) return false;
    return true;
  }
  bool plural_schematic(const json& filters) const {
    if (filters.contains("selector")) return true;
    auto [s, x] = name_span(filters);
    return s >= 0 && dsl::lemmatize(t_[x]) != t_[x];
  }

  // Does a schematic attribute phrase start at k ("with ...", "of size", "using", "out of")?
  bool attribute_start(int k, int e) const {
    if (in(k, e, {"with", "using", "from"})) return true;
    if (seq(k, e, {"out", "of"}) || seq(k, e, {"made", "of"})) return true;
    return at(k, e, "of") && k + 1 < e;
  }

  // Does a mob name end just before x ("sheep", "polar bears")?
  bool is_mob_end(int x) const {
    if (x <= 0) return false;
    const std::string& w = t_[x - 1];
    const std::string lemma = dsl::lemmatize(w);  // "vexes", "silverfishes", "pigmans"
    if (kMobs.count(w) || kMoreMobs.count(w) || kMobs.count(lemma) || kMoreMobs.count(lemma)) return true;
    return x >= 2 && (kMobPairs.count({t_[x - 2], w}) > 0 || kMobPairs.count({t_[x - 2], lemma}) > 0);
  }

  static bool is_punct(const std::string& w) {
    return w.size() == 1 && std::ispunct(static_cast<unsigned char>(w[0])) && w != "-";
  }
  bool at(int i, int e, const char* w) const { return i < e && t_[i] == w; }
  bool in(int i, int e, const Words& ws) const { return i < e && ws.count(t_[i]) > 0; }
  bool seq(int i, int e, const std::vector<std::string>& ws) const {
    if (i + static_cast<int>(ws.size()) > e) return false;
    for (std::size_t k = 0; k < ws.size(); ++k)
      if (t_[i + k] != ws[k]) return false;
    return true;
  }
  // The whole range [b, e) equals `ws`.
  bool exactly(int b, int e, const std::vector<std::string>& ws) const {
    return e - b == static_cast<int>(ws.size()) && seq(b, e, ws);
  }
  static json hgc(json actions) {
    return {{"dialogue_type", "HUMAN_GIVE_COMMAND"}, {"action_sequence", std::move(actions)}};
  }

  // ---- idioms of control ---------------------------------------------------------------------
  // Fixed English phrasings of stop / resume / undo whose words are not the action's verb
  // ("cut it out", "pick up where you left off", "take that back"): idioms, not synonyms.
  std::optional<json> control_idiom(int b, int e) const {
    static const std::vector<std::pair<std::vector<std::string>, const char*>> kIdioms = {
        {{"hold", "it"}, "STOP"}, {{"cut", "it", "out"}, "STOP"}, {{"knock", "it", "off"}, "STOP"},
        {{"that", "is", "enough"}, "STOP"}, {{"that", "'s", "enough"}, "STOP"}, {{"enough"}, "STOP"},
        {{"stop", "right", "there"}, "STOP"}, {{"stop", "there"}, "STOP"}, {{"stop", "right", "now"}, "STOP"},
        {{"hang", "on"}, "STOP"}, {{"stay", "put"}, "STOP"}, {{"stay", "still"}, "STOP"}, {{"that", "will", "do"}, "STOP"},
        {{"stop", "what", "you", "are", "doing"}, "STOP"}, {{"stop", "what", "you", "'re", "doing"}, "STOP"},
        {{"pick", "up", "where", "you", "left", "off"}, "RESUME"}, {{"pick", "up", "where", "you", "stopped"}, "RESUME"},
        {{"continue", "where", "you", "stopped"}, "RESUME"}, {{"continue", "where", "you", "left", "off"}, "RESUME"},
        {{"carry", "on", "where", "you", "left", "off"}, "RESUME"}, {{"as", "you", "were"}, "RESUME"},
        {{"get", "back", "to", "work"}, "RESUME"}, {{"back", "to", "work"}, "RESUME"}, {{"keep", "at", "it"}, "RESUME"},
        {{"take", "that", "back"}, "UNDO"}, {{"take", "it", "back"}, "UNDO"}, {{"reverse", "that"}, "UNDO"},
        {{"reverse", "it"}, "UNDO"}, {{"undo", "the", "last", "thing"}, "UNDO"}, {{"undo", "your", "last", "change"}, "UNDO"},
        {{"undo", "what", "you", "did"}, "UNDO"}, {{"undo", "what", "you", "just", "did"}, "UNDO"}};
    for (const auto& [ws, type] : kIdioms)
      if (exactly(b, e, ws)) return hgc(json::array({{{"action_type", type}}}));
    return std::nullopt;
  }

  // The grammar of asking what the agent can do: "what / which [else] [kinds of] [things | tasks
  // | jobs] can you | are you able to | do you know how to  do | handle | perform | help [me]
  // with [for me]", "what are you capable of / good at", "what are your skills", "list your
  // abilities"; [s, e) after an optional "tell me".
  bool compositional_capability(int s, int e) const {
    static const Words kKinds = {"sort", "sorts", "kind", "kinds", "type", "types"};
    static const Words kTasks = {"things", "tasks", "jobs", "stuff", "actions", "activities", "chores", "commands"};
    static const Words kSkills = {"capabilities", "abilities", "skills", "functions", "talents", "features"};
    if (in(s, e, {"what", "which"})) {
      int k = s + 1;
      if (at(k, e, "else")) ++k;
      if (in(k, e, kKinds) && at(k + 1, e, "of")) k += 2;
      if (in(k, e, kTasks)) ++k;
      if (at(k, e, "else")) ++k;
      bool asked = true;
      if (seq(k, e, {"can", "you"}) || seq(k, e, {"could", "you"}) || seq(k, e, {"you", "can"})) k += 2;
      else if (seq(k, e, {"are", "you", "able", "to"}) || seq(k, e, {"you", "are", "able", "to"})) k += 4;
      else if (seq(k, e, {"do", "you", "know", "how", "to"})) k += 5;
      else asked = false;
      if (asked) {
        if (in(k, e, {"do", "handle", "perform", "manage"})) {
          ++k;
        } else if (at(k, e, "help")) {
          ++k;
          if (in(k, e, {"me", "us"})) ++k;
          if (!at(k, e, "with")) return false;
          ++k;
        } else {
          return false;
        }
        if (seq(k, e, {"for", "me"}) || seq(k, e, {"for", "us"})) k += 2;
        return k == e;
      }
      if (seq(s + 1, e, {"are", "you", "capable", "of"}) || seq(s + 1, e, {"are", "you", "good", "at"})) return s + 5 == e;
      if (seq(s + 1, e, {"are", "your"}) && in(s + 3, e, kSkills)) return s + 4 == e;
      return false;
    }
    if (in(s, e, {"list", "name", "describe"}) && at(s + 1, e, "your") && in(s + 2, e, kSkills)) return s + 3 == e;
    return false;
  }

  // "what can you do" and the ways English asks it.
  bool capability_question(int b, int e) const {
    static const std::vector<std::vector<std::string>> kAsks = {
        {"what", "can", "you", "do"}, {"what", "are", "your", "capabilities"}, {"what", "are", "your", "abilities"},
        {"what", "are", "your", "skills"}, {"what", "are", "your", "functions"}, {"what", "are", "you", "able", "to", "do"},
        {"what", "are", "you", "capable", "of"}, {"what", "do", "you", "know", "how", "to", "do"},
        {"what", "else", "can", "you", "do"}, {"what", "things", "can", "you", "do"}, {"how", "can", "you", "help"},
        {"what", "can", "you", "help", "with"}, {"what", "can", "you", "help", "me", "with"}};
    int s = b;
    if (seq(s, e, {"tell", "me"})) s += 2;  // "tell me what you can do"
    if (compositional_capability(s, e)) return true;
    if (exactly(s, e, {"what", "you", "can", "do"}) || exactly(s, e, {"what", "you", "are", "able", "to", "do"})) return true;
    // "what sort of things can you do", "what kinds of stuff are you able to do"
    if (at(s, e, "what") && in(s + 1, e, {"sort", "sorts", "kind", "kinds", "type", "types"}) && at(s + 2, e, "of")) {
      s += 3;
      if (in(s, e, {"things", "stuff", "tasks", "jobs", "actions"})) ++s;
      return exactly(s, e, {"can", "you", "do"}) || exactly(s, e, {"are", "you", "able", "to", "do"});
    }
    for (const auto& a : kAsks)
      if (seq(s, e, a)) return true;
    return false;
  }

  // ---- rewards, questions, statements ------------------------------------------------------
  std::optional<json> reward(int b, int e) const {
    static const std::vector<std::vector<std::string>> kPos = {
        {"good", "job"}, {"great", "job"}, {"nice", "job"}, {"well", "done"}, {"good", "work"},
        {"great", "work"}, {"nice", "work"}, {"good", "bot"}, {"good", "boy"}, {"awesome"}, {"excellent"},
        {"perfect"}, {"nicely", "done"}, {"that", "is", "good"}, {"that", "was", "good"}, {"good", "job", "bot"},
        {"nice"}, {"great"}, {"that", "is", "amazing"}, {"that", "was", "amazing"}, {"you", "did", "well"},
        {"you", "did", "great"}, {"that", "is", "great"}};
    static const std::vector<std::vector<std::string>> kNeg = {
        {"bad", "job"}, {"bad", "bot"}, {"wrong"}, {"that", "is", "wrong"}, {"that", "'s", "wrong"},
        {"that", "was", "wrong"}, {"terrible"}, {"not", "good"}, {"poor", "job"}, {"bad", "work"}, {"failure"},
        {"you", "failed"}, {"not", "that"}, {"that", "was", "completely", "wrong"}, {"that", "is", "completely", "wrong"},
        {"not", "what", "i", "asked", "for"}, {"that", "is", "not", "what", "i", "asked", "for"},
        {"that", "'s", "not", "what", "i", "asked", "for"}};
    // "that was bad", "that's really terrible": a judgement of what was just done, by the
    // one-word judgements above and their plain pair good / bad
    if (in(b, e, {"that", "this"}) && in(b + 1, e, {"is", "was", "'s"})) {
      int k = b + 2;
      while (k + 1 < e && kIntensifiers.count(t_[k])) ++k;
      if (k + 1 == e) {
        const std::vector<std::string> one = {t_[k]};
        const bool pos = t_[k] == "good" || std::find(kPos.begin(), kPos.end(), one) != kPos.end();
        const bool neg = t_[k] == "bad" || std::find(kNeg.begin(), kNeg.end(), one) != kNeg.end();
        if (pos != neg)
          return json{{"dialogue_type", "PUT_MEMORY"},
                      {"upsert", {{"memory_data", {{"memory_type", "REWARD"}, {"reward_value", pos ? "POSITIVE" : "NEGATIVE"}}}}}};
      }
    }
    for (const auto& p : kPos)
      if (exactly(b, e, p)) return json{{"dialogue_type", "PUT_MEMORY"},
                                        {"upsert", {{"memory_data", {{"memory_type", "REWARD"}, {"reward_value", "POSITIVE"}}}}}};
    for (const auto& p : kNeg)
      if (exactly(b, e, p)) return json{{"dialogue_type", "PUT_MEMORY"},
                                        {"upsert", {{"memory_data", {{"memory_type", "REWARD"}, {"reward_value", "NEGATIVE"}}}}}};
    return std::nullopt;
  }

  std::optional<json> question(int b, int e) {
    // "what size do you think is X" reads as "what size is X" (spans keep the real positions)
    int think = 0;
    if (at(b, e, "what") && seq(b + 1, e, {"do", "you", "think"})) think = 1;
    else if (at(b, e, "what") && seq(b + 2, e, {"do", "you", "think"})) think = 2;
    if (capability_question(b, e)) return json{{"dialogue_type", "GET_CAPABILITIES"}, {"action_type", "ANY"}};
    if (seq(b, e, {"how", "many", "blocks", "are", "in"}) && b + 5 < e) {  // the size of one object in blocks
      auto f = ref_filters(b + 5, e);
      if (!f) return std::nullopt;
      json filters = *f;
      filters["output"] = {{"attribute", {{"num_blocks", {{"block_filters", json::object()}}}}}};
      filters["memory_type"] = "REFERENCE_OBJECT";
      return json{{"dialogue_type", "GET_MEMORY"}, {"filters", filters}};
    }
    if (seq(b, e, {"how", "many"})) {
      int s = b + 2, x = e;
      bool tail_found = false;
      for (const auto& tail : std::vector<std::vector<std::string>>{
               {"are", "there"}, {"do", "you", "see"}, {"can", "you", "see"}, {"are", "here"}, {"exist"}, {"there", "are"}}) {
        int n = static_cast<int>(tail.size());
        if (x - n > s && seq(x - n, x, tail)) { x -= n; tail_found = true; break; }
      }
      if (!tail_found) {
        // "how many chairs are in the kitchen": the ones there
        for (int k = s + 1; k + 1 < x; ++k)
          if (in(k, x, {"are", "is"}) && cue_at(k + 1, x)) {
            auto f = noun_phrase(s, k, Kind::kRef);
            auto loc = location(k + 1, x, "");
            if (!f || !loc || f->contains("selector")) return std::nullopt;
            json filters = *f;
            filters["selector"]["location"] = *loc;
            filters["output"] = "COUNT";
            filters["memory_type"] = "REFERENCE_OBJECT";
            return json{{"dialogue_type", "GET_MEMORY"}, {"filters", filters}};
          }
      }
      if (!tail_found && x - s > 2) return std::nullopt;
      if (at(s, x, "times")) return std::nullopt;
      auto f = noun_phrase(s, x, Kind::kRef);
      if (!f) return std::nullopt;
      json filters = *f;
      filters["output"] = "COUNT";
      filters["memory_type"] = "REFERENCE_OBJECT";  // the scenarios' count question has it
      return json{{"dialogue_type", "GET_MEMORY"}, {"filters", filters}};
    }
    static const std::unordered_map<std::string, std::string> kAttr = {
        {"color", "COLOUR"}, {"colour", "COLOUR"}, {"size", "SIZE"}, {"name", "NAME"}};
    int attr_is = think == 2 ? b + 5 : b + 2;
    if (at(b, e, "what") && attr_is < e && kAttr.count(t_[b + 1]) && (t_[attr_is] == "is" || t_[attr_is] == "are")) {
      auto f = ref_filters(attr_is + 1, e);
      if (!f) return std::nullopt;
      json filters = *f;
      filters["output"] = {{"attribute", kAttr.at(t_[b + 1])}};
      // droidlet's templates add the memory type to every colour question about a located or
      // pointed-at object; the plain "what colour is the chair" (human data, scenarios) has none
      if (kAttr.at(t_[b + 1]) == "NAME" ? !described_only(filters)
                                         : (filters.contains("contains_coreference") || !described_only(filters) || think))
        filters["memory_type"] = "REFERENCE_OBJECT";
      return json{{"dialogue_type", "GET_MEMORY"}, {"filters", filters}};
    }
    // "what is the colour of X"
    if (seq(b, e, {"what", "is", "the"}) && b + 4 < e && kAttr.count(t_[b + 3]) && t_[b + 4] == "of") {
      auto f = ref_filters(b + 5, e);
      if (!f) return std::nullopt;
      json filters = *f;
      filters["output"] = {{"attribute", kAttr.at(t_[b + 3])}};
      if (kAttr.at(t_[b + 3]) != "NAME" || !described_only(filters)) filters["memory_type"] = "REFERENCE_OBJECT";
      return json{{"dialogue_type", "GET_MEMORY"}, {"filters", filters}};
    }
    // "is the pond to the left of the cow orange", "is the structure ... a station"
    if (at(b, e, "is") && in(b + 1, e, {"the", "each", "every", "all"}) && e - b >= 4) {
      int ys = e - 1;
      const bool sized = seq(e - 2, e, {"medium", "sized"});
      bool adjective = kColours.count(t_[e - 1]) || kSizes.count(t_[e - 1]) || sized;
      if (adjective) {
        if (sized) --ys;
        while (ys - 1 > b + 1 && kIntensifiers.count(t_[ys - 1])) --ys;
      } else {
        int art = -1;
        for (int k = e - 2; k > b + 1; --k)
          if (t_[k] == "a" || t_[k] == "an") { art = k; break; }
        if (art < 0) return std::nullopt;
        ys = art + 1;
      }
      int np_end = adjective ? ys : ys - 1;
      auto f = ref_filters(b + 1, np_end);
      if (!f) return std::nullopt;
      json tr = value_triple(ys, e);
      if (tr["pred_text"] == "has_tag") tr["pred_text"] = "has_name";
      json filters = *f;
      filters["triples"].push_back(tr);
      filters["memory_type"] = "REFERENCE_OBJECT";
      filters["output"] = "MEMORY";
      return json{{"dialogue_type", "GET_MEMORY"}, {"filters", filters}};
    }
    // "is that thing a kiosk", "is this very tall"
    if (at(b, e, "is") && in(b + 1, e, {"that", "this"})) {
      int s = b + 2;
      for (int i = s; i < e; ++i)
        if (kChatWords.count(t_[i]) || kChatValues.count(t_[i]) || t_[i] == "there" || t_[i] == "fact") return std::nullopt;
      json extra = json::array();
      // "is this cemetery (very) large": the words before the size or colour name the object
      int ys = e - 1;
      const bool sized = seq(e - 2, e, {"medium", "sized"});
      const bool adjective = kColours.count(t_[e - 1]) || kSizes.count(t_[e - 1]) || sized;
      if (adjective) {
        if (sized) --ys;
        while (ys - 1 >= s && kIntensifiers.count(t_[ys - 1])) --ys;
      }
      if (in(s, e, kGeneric)) ++s;
      else if (adjective && ys > s && !at(s, e, "a") && !at(s, e, "an")) {
        extra.push_back(triple("has_name", s, ys - 1));
        s = ys;
      }
      if (at(s, e, "a") || at(s, e, "an")) ++s;
      if (s >= e || e - s > 3) return std::nullopt;
      for (int i = s; i < e; ++i)
        if (!std::isalpha(static_cast<unsigned char>(t_[i][0]))) return std::nullopt;
      json tr = value_triple(s, e);
      if (sized && tr["pred_text"] == "has_tag") tr["pred_text"] = "has_size";
      if (tr["pred_text"] == "has_tag") tr["pred_text"] = "has_name";
      extra.push_back(tr);
      return json{{"dialogue_type", "GET_MEMORY"},
                  {"filters", {{"contains_coreference", "yes"}, {"memory_type", "REFERENCE_OBJECT"}, {"output", "MEMORY"},
                               {"triples", extra}}}};
    }
    if (exactly(b, e, {"what", "are", "you", "building"}) || exactly(b, e, {"what", "are", "you", "making"}) ||
        exactly(b, e, {"where", "are", "you", "going"}) || exactly(b, e, {"where", "are", "you", "heading"})) {
      // what the running build makes, where the running move goes
      const bool build = t_[b] == "what";
      json output = {{"attribute", {{"task_info", {{"reference_object", {{"attribute", build ? "NAME" : "LOCATION"}}}}}}}};
      json triples = json::array({{{"pred_text", "has_tag"}, {"obj_text", fixed("CURRENTLY_RUNNING")}},
                                  {{"pred_text", "has_name"}, {"obj_text", fixed(build ? "BUILD" : "MOVE")}}});
      return json{{"dialogue_type", "GET_MEMORY"},
                  {"filters", {{"memory_type", "TASKS"}, {"triples", triples}, {"output", output}}}};
    }
    if (exactly(b, e, {"what", "are", "you", "doing"}) || exactly(b, e, {"what", "are", "you", "doing", "now"}) ||
        exactly(b, e, {"what", "are", "you", "doing", "right", "now"}) ||
        exactly(b, e, {"what", "are", "you", "doing", "at", "the", "moment"}) || exactly(b, e, {"what", "are", "you", "up", "to"}) ||
        exactly(b, e, {"what", "'re", "you", "doing"})) {
      return json{{"dialogue_type", "GET_MEMORY"},
                  {"filters", {{"memory_type", "TASKS"},
                               {"triples", json::array({{{"pred_text", "has_tag"}, {"obj_text", fixed("CURRENTLY_RUNNING")}}})},
                               {"output", {{"attribute", "NAME"}}}}}};
    }
    if (at(b, e, "what") && (seq(b + 1, e, {"do", "you", "see"}) || seq(b + 1, e, {"can", "you", "see"})) &&
        (b + 4 == e || exactly(b + 4, e, {"now"}) || exactly(b + 4, e, {"right", "now"}))) {
      // "what do you see" on its own: the names of what is near the agent (the question issue 19
      // asks an agent that perceives; droidlet's NEAR AGENT selector)
      json near = {{"reference_object", {{"special_reference", "AGENT"}}}, {"relative_direction", "NEAR"}};
      json filters = {{"memory_type", "REFERENCE_OBJECT"}, {"output", {{"attribute", "NAME"}}}};
      filters["selector"] = {{"location", near}};
      return json{{"dialogue_type", "GET_MEMORY"}, {"filters", filters}};
    }
    if (at(b, e, "what") && seq(b + 1, e, {"do", "you"}) && in(b + 3, e, {"see", "observe", "notice"}) && b + 4 < e &&
        cue_at(b + 4, e) && cue_at(b + 4, e)->direction) {
      // "what do you see behind the tree": the names of what is there
      auto loc = location(b + 4, e, "");
      if (!loc) return std::nullopt;
      return json{{"dialogue_type", "GET_MEMORY"},
                  {"filters", {{"memory_type", "REFERENCE_OBJECT"}, {"output", {{"attribute", "NAME"}}}, {"selector", {{"location", *loc}}}}}};
    }
    // "what are those", "what do you call this": the pointed-at things' name
    if (exactly(b, e, {"what", "are", "those"}) || exactly(b, e, {"what", "are", "these"}) ||
        (seq(b, e, {"what", "do", "you", "call"}) && b + 5 == e && in(b + 4, e, kDemonstratives)))
      return json{{"dialogue_type", "GET_MEMORY"},
                  {"filters", {{"memory_type", "REFERENCE_OBJECT"}, {"contains_coreference", "yes"}, {"output", {{"attribute", "NAME"}}}}}};
    const int what_is = think == 1 ? b + 4 : b + 1;
    if (at(b, e, "what") && at(what_is, e, "is") && seq(what_is + 1, e, {"where", "i"})) {  // "what is it where I am pointing"
      auto ref = reference(what_is + 1, e, "");
      if (!ref || !ref->contains("special_reference")) return std::nullopt;
      return json{{"dialogue_type", "GET_MEMORY"},
                  {"filters", {{"memory_type", "REFERENCE_OBJECT"}, {"output", {{"attribute", "NAME"}}},
                               {"selector", {{"location", {{"reference_object", *ref}}}}}}}};
    }
    if (at(b, e, "what") && what_is + 1 < e && t_[what_is] == "is" && cue_at(what_is + 1, e) &&
        cue_at(what_is + 1, e)->direction) {
      // "what is under the bedroom"
      auto loc = location(what_is + 1, e, "");
      if (!loc) return std::nullopt;
      return json{{"dialogue_type", "GET_MEMORY"},
                  {"filters", {{"memory_type", "REFERENCE_OBJECT"}, {"output", {{"attribute", "NAME"}}}, {"selector", {{"location", *loc}}}}}};
    }
    if (at(b, e, "what") && what_is + 1 < e && t_[what_is] == "is" && !(what_is + 2 <= e && t_[what_is + 1] == "it")) {
      auto f = ref_filters(what_is + 1, e);
      if (!f) return std::nullopt;
      json filters = *f;
      filters["output"] = {{"attribute", "NAME"}};
      if (!described_only(filters)) filters["memory_type"] = "REFERENCE_OBJECT";
      return json{{"dialogue_type", "GET_MEMORY"}, {"filters", filters}};
    }
    // "where is the cup", "have you seen my keys", "show me to the kitchen": where it is
    {
      int s = -1;
      int w = b;  // "do you know where ...", "can you tell me where ...": the question asked
      for (const auto& frame : std::vector<std::vector<std::string>>{
               {"do", "you", "know"}, {"can", "you", "tell", "me"}, {"could", "you", "tell", "me"}, {"tell", "me"}, {"i", "wonder"},
               {"do", "you", "remember"}, {"any", "idea"}, {"do", "you", "have", "any", "idea"}})
        if (seq(w, e, frame) && at(w + static_cast<int>(frame.size()), e, "where")) { w += static_cast<int>(frame.size()); break; }
      if (at(w, e, "where") && e - w >= 3 && in(e - 1, e, {"is", "are"}) && !in(w + 1, e, {"is", "are"})) {
        // "where the remote is", "where my keys are": the embedded question
        int x = w + 1;
        if (in(x, e, {"my", "your"}) && x + 1 < e - 1) ++x;
        auto f = ref_filters(x, e - 1);
        if (f && f->contains("triples")) {
          json filters = *f;
          filters["output"] = {{"attribute", "LOCATION"}};
          return json{{"dialogue_type", "GET_MEMORY"}, {"filters", filters}};
        }
      }
      // "where did I leave my glasses", "where did you put the cup"
      if (seq(w, e, {"where", "did"}) && in(w + 2, e, {"i", "you", "we"}) && in(w + 3, e, {"leave", "put", "see", "drop"}) &&
          w + 4 < e)
        s = w + 4;
      if (s < 0) b = w;
      if (seq(b, e, {"where", "is"}) || seq(b, e, {"where", "are"})) s = b + 2;
      else if (seq(b, e, {"have", "you", "seen"})) s = b + 3;
      // "where can I find the scissors", "where would I find my keys"
      else if (at(b, e, "where") && in(b + 1, e, {"can", "could", "would", "do", "will"}) && in(b + 2, e, {"i", "we"}) &&
               at(b + 3, e, "find"))
        s = b + 4;
      else if (seq(b, e, {"show", "me", "to"})) s = b + 3;
      if (s > 0 && s < e && e - s <= 6) {
        if (in(s, e, {"my", "your"}) && s + 1 < e) ++s;  // "my keys": the speaker's, named as usual
        for (int i = s; i < e; ++i) {
          const std::string& w = t_[i];
          if (w.size() > 4 && w.compare(w.size() - 3, 3, "ing") == 0) return std::nullopt;  // "where is this going"
        }
        auto f = ref_filters(s, e);
        if (!f || !f->contains("triples")) return std::nullopt;
        json filters = *f;
        filters["output"] = {{"attribute", "LOCATION"}};
        return json{{"dialogue_type", "GET_MEMORY"}, {"filters", filters}};
      }
    }
    // "is there a chair", "are there any red cubes", "do you see a dog": does such a thing
    // exist. Only things one can see count ("is there a problem" is talk): a WordNet noun must
    // be a physical object in one of its first senses.
    {
      int s = -1;
      if (seq(b, e, {"is", "there"}) || seq(b, e, {"are", "there"})) s = b + 2;
      else if (seq(b, e, {"do", "you", "see"}) || seq(b, e, {"can", "you", "see"})) s = b + 3;
      if (s > 0 && in(s, e, {"a", "an", "any"}) && s + 1 < e && e - s <= 8) {
        auto f = ref_filters(s + 1, e);
        if (f && f->contains("triples") && !f->contains("contains_coreference")) {
          auto [ns, nx] = name_span(*f);
          // a name of one or two words ("a door marked core unit" is a description)
          const bool thing = ns >= 0 && nx - ns <= 1 && !kChatWords.count(t_[nx]) &&
                             !(lex_ && lex_->is_noun(t_[nx]) && !lex_->can_be_object(t_[nx]));
          if (thing) {
            json filters = *f;
            filters["output"] = "MEMORY";
            return json{{"dialogue_type", "GET_MEMORY"}, {"filters", filters}};
          }
        }
      }
    }
    // "is there anything yellow": does something so described exist
    if (seq(b, e, {"is", "there", "anything"}) && b + 3 < e && e - b <= 6) {
      json tr = value_triple(b + 3, e);
      if (tr["pred_text"] == "has_tag") return std::nullopt;
      return json{{"dialogue_type", "GET_MEMORY"}, {"filters", {{"output", "MEMORY"}, {"triples", json::array({tr})}}}};
    }
    // "how tall is the blue cube": one of its measures
    if (at(b, e, "how") && in(b + 1, e, {"tall", "high", "wide", "long", "deep", "big"}) && in(b + 2, e, {"is", "are"}) &&
        b + 3 < e) {
      static const std::unordered_map<std::string, std::string> kMeasure = {
          {"tall", "HEIGHT"}, {"high", "HEIGHT"}, {"wide", "WIDTH"}, {"long", "LENGTH"}, {"deep", "DEPTH"}, {"big", "SIZE"}};
      auto f = ref_filters(b + 3, e);
      if (!f) return std::nullopt;
      json filters = *f;
      filters["output"] = {{"attribute", kMeasure.at(t_[b + 1])}};
      return json{{"dialogue_type", "GET_MEMORY"}, {"filters", filters}};
    }
    return std::nullopt;
  }
  // droidlet's name questions carry the memory type unless the object is described by its
  // properties alone ("what is that green thing", "what is the name of the red shape")
  static bool described_only(const json& filters) {
    const bool located = filters.contains("selector") && filters["selector"].contains("location");
    const bool ordered = filters.contains("selector") && filters["selector"].contains("return_quantity") &&
                         filters["selector"]["return_quantity"].is_object() &&
                         filters["selector"]["return_quantity"].contains("argval");
    return !located && (filters.contains("triples") || ordered) && !(filters.contains("selector") && !ordered);
  }

  std::optional<json> put_memory(int b, int e) {
    look_mobs_ = true;
    auto r = put_memory_statement(b, e);
    look_mobs_ = false;
    return r;
  }
  std::optional<json> put_memory_statement(int b, int e) {
    // "that is shiny", "this is a tower"
    int subj = b + 1;
    if (in(b, e, {"that", "this"}) && in(subj, e, kGeneric)) ++subj;
    int verb_len = 0;
    if (at(subj, e, "is")) verb_len = 1;
    // "that's red", "this's huge": a colour or size said of the pointed-at thing ("that's the
    // whole point" is talk, so only a bare value word)
    else if (at(subj, e, "'s") && subj + 2 == e && in(b, e, {"that", "this", "it"}) &&
             value_triple(subj + 1, e, true)["pred_text"] != "has_tag")
      verb_len = 1;
    else if (seq(subj, e, {"looks", "like"})) verb_len = 2;
    else if (at(subj, e, "looks")) verb_len = 1;
    // "these are my shoes": the plural says the same of what is pointed at
    // (of things, as below: "those are reflections" is talk)
    if (in(b, e, {"these", "those"}) && at(subj, e, "are") && subj + 1 < e && lex_ &&
        std::isalpha(static_cast<unsigned char>(t_[e - 1][0])) &&
        (value_triple(e - 1, e, true)["pred_text"] != "has_tag" ||
         (lex_->noun_is(t_[e - 1], detail::NounClass::kThing) && !lex_->noun_is(t_[e - 1], detail::NounClass::kLocation))))
      verb_len = 1;
    // "that's the fridge", "that's my chair": only of a thing (WordNet: a physical object, no
    // location, in its first senses), since "that's the point" and "that's the spirit" are talk
    if (!verb_len && at(subj, e, "'s") && in(b, e, {"that", "this"}) && in(subj + 1, e, {"a", "an", "the", "my", "our", "your"}) &&
        subj + 2 < e && e - subj <= 4 && lex_ && std::isalpha(static_cast<unsigned char>(t_[e - 1][0])) &&
        lex_->noun_is(t_[e - 1], detail::NounClass::kThing) && !lex_->noun_is(t_[e - 1], detail::NounClass::kLocation))
      verb_len = 1;
    if (in(b, e, {"that", "this", "it", "these", "those"}) && verb_len && subj + verb_len < e) {
      int s = subj + verb_len;
      // "that is my mug": a possessive names the thing as an article does
      const bool article = at(s, e, "a") || at(s, e, "an") || at(s, e, "the") || in(s, e, {"my", "our", "your"});
      if (article) ++s;
      if (s >= e || e - s > (article ? 4 : 2)) return std::nullopt;
      for (int i = s; i < e; ++i) {
        const std::string& w = t_[i];
        if (!std::isalpha(static_cast<unsigned char>(w[0]))) return std::nullopt;
        if (w.size() > 4 && w.compare(w.size() - 3, 3, "ing") == 0) return std::nullopt;
        if (kChatValues.count(w) || kChatWords.count(w)) return std::nullopt;
      }
      return json{{"dialogue_type", "PUT_MEMORY"},
                  {"filters", {{"contains_coreference", "yes"}}},
                  {"upsert", {{"memory_data", {{"memory_type", "TRIPLE"}, {"triples", json::array({value_triple(s, e, true)})}}}}}};
    }
    // "the shape to the left of the mule is very gigantic", "the red thing looks like a ladder"
    if (in(b, e, {"the", "that", "this"})) {
      for (int v = b + 2; v < e - 1; ++v) {
        int len = t_[v] == "is" ? 1 : seq(v, e, {"looks", "like"}) ? 2 : t_[v] == "looks" ? 1 : 0;
        if (!len) continue;
        int s = v + len;
        bool article = at(s, e, "a") || at(s, e, "an");
        if (article) ++s;
        if (s >= e || e - s > (article ? 4 : 3)) return std::nullopt;
        for (int i = s; i < e; ++i)
          if (!std::isalpha(static_cast<unsigned char>(t_[i][0]))) return std::nullopt;
        for (int i = s; i < e; ++i)
          if (kChatValues.count(t_[i]) || kChatWords.count(t_[i])) return std::nullopt;
        json tr = value_triple(s, e, true);
        // "the lamp is wobbly" says one thing of it; "the weather is nice today" is chat
        if (t_[v] == "is" && !article && tr["pred_text"] == "has_tag" && e - s > 1) return std::nullopt;
        auto f = ref_filters(b, v);
        if (!f) return std::nullopt;
        // a tag is said of a thing one can point at: "the weather is nice" (a WordNet noun that
        // is no physical object) is talk
        if (auto [ns, nx] = name_span(*f); tr["pred_text"] == "has_tag" && !article && ns >= 0 && lex_ && lex_->is_noun(t_[nx]) &&
                                           !lex_->can_be_object(t_[nx]))
          return std::nullopt;
        return json{{"dialogue_type", "PUT_MEMORY"},
                    {"filters", *f},
                    {"upsert", {{"memory_data", {{"memory_type", "TRIPLE"}, {"triples", json::array({tr})}}}}}};
      }
    }
    // "call that the fortress", "name it bob": a pointed-at thing and its name, with no "as"
    if (in(b, e, {"call", "name"}) && in(b + 1, e, {"that", "this", "it"}) && b + 2 < e) {
      bool as = false;
      for (int k = b + 2; k < e; ++k) as = as || in(k, e, {"as", "with"});
      int s = b + 2;
      if (in(s, e, {"the", "a", "an"})) ++s;
      if (!as && s < e && e - s <= 2) {
        for (int i = s; i < e; ++i)
          if (!std::isalpha(static_cast<unsigned char>(t_[i][0])) || kChatWords.count(t_[i])) return std::nullopt;
        return json{{"dialogue_type", "PUT_MEMORY"},
                    {"filters", {{"contains_coreference", "yes"}}},
                    {"upsert", {{"memory_data", {{"memory_type", "TRIPLE"}, {"triples", json::array({triple("has_tag", s, e - 1)})}}}}}};
      }
    }
    // "tag that as fluffy", "label the cube with red", "mark that as mine"
    if (in(b, e, {"tag", "label", "call", "name", "mark"})) {
      for (int k = b + 2; k < e; ++k) {
        if (t_[k] == "as" || t_[k] == "with") {
          auto f = ref_filters(b + 1, k);
          if (!f || k + 1 >= e) return std::nullopt;
          int s = k + 1;
          if (at(s, e, "a") || at(s, e, "an")) ++s;
          if (s >= e) return std::nullopt;
          return json{{"dialogue_type", "PUT_MEMORY"},
                      {"filters", *f},
                      {"upsert", {{"memory_data", {{"memory_type", "TRIPLE"}, {"triples", json::array({value_triple(s, e, true)})}}}}}};
        }
      }
    }
    return std::nullopt;
  }

  // What is said of an object: a colour, a size, or else a tag. In a statement ("tag it as
  // tall") droidlet's templates count only the plain size scale (tiny .. gigantic, or any size
  // word with an intensifier) as a size; "tall", "deep", "long" and, by majority, bare "large"
  // are tags there, while a question ("is it tall") reads every size word as a size.
  json value_triple(int s, int e, bool statement = false) const {
    static const Words kScale = {"tiny", "small", "little", "medium", "big", "huge", "gigantic"};
    int k = s;
    while (k < e - 1 && kIntensifiers.count(t_[k])) ++k;
    if (k == e - 1 && kColours.count(t_[k])) return triple("has_colour", s, e - 1);
    if (k == e - 2 && t_[k] == "medium" && t_[k + 1] == "sized") return triple("has_size", s, e - 1);
    if (k == e - 1 && kSizes.count(t_[k]) && (!statement || k > s || kScale.count(t_[k])))
      return triple("has_size", s, e - 1);
    return triple("has_tag", s, e - 1);
  }

  // ---- commands ----------------------------------------------------------------------------
  int strip_prefix(int b, int e) const {
    static const std::vector<std::vector<std::string>> kPrefixes = {
        {"can", "you"}, {"could", "you"}, {"would", "you"}, {"will", "you"}, {"please"}, {"help", "me"},
        {"let", "'s"}, {"lets"}, {"i", "want", "you", "to"}, {"i", "need", "you", "to"}, {"i", "would", "like", "you", "to"},
        {"you", "should"}, {"go", "ahead", "and"}, {"try", "to"}, {"now"}, {"just"}, {"bot"}, {"hey"}, {"okay"}, {"ok"},
        {"you", "need", "to"}, {"you", "have", "to"}, {"you", "must"}};
    bool changed = true;
    while (changed) {
      changed = false;
      for (const auto& p : kPrefixes) {
        int n = static_cast<int>(p.size());
        if (e - b > n && seq(b, e, p)) { b += n; changed = true; }
        if (b < e && t_[b] == ",") ++b;
      }
    }
    return b;
  }
  int strip_suffix(int b, int e) const {
    bool changed = true;
    while (changed && e > b + 1) {
      changed = false;
      if (t_[e - 1] == "please" || t_[e - 1] == "now" || t_[e - 1] == ",") { --e; changed = true; }
      else if (e - 2 > b && t_[e - 2] == "for" && t_[e - 1] == "me") { e -= 2; changed = true; }
    }
    return e;
  }

  json command(int b, int e) {
    std::vector<std::pair<int, int>> clauses;
    int start = b;
    for (int i = b + 1; i < e; ++i) {
      int skip = 0;
      if (seq(i, e, {"and", "then"})) skip = 2;
      else if (seq(i, e, {",", "then"})) skip = 2;
      else if (seq(i, e, {"then"})) skip = 1;
      else if (seq(i, e, {"and"}) && i + 1 < e && starts_clause(i + 1, e)) skip = 1;
      else if (seq(i, e, {",", "and"}) && i + 2 < e) skip = 2;
      // "move to 1 0 4 then 5 0 2": a bare point after "then" is the next stop of the same move
      const bool next_point = skip == 1 && t_[i] == "then" && coordinates(i + 1, e);
      if (skip && i + skip < e && (starts_clause(i + skip, e) || next_point)) {
        clauses.emplace_back(start, i);
        start = i + skip;
        i = start;
      }
    }
    clauses.emplace_back(start, e);
    json actions = json::array();
    json top_remove;
    for (auto [cb, ce] : clauses) {
      const int said = cb;
      clause_b_ = said;
      cb = strip_prefix(cb, ce);
      helped_ = false;  // "help me build something": building together is FREEBUILD
      for (int k = said; k < cb; ++k)  // "let's build something" is building together too
        helped_ = helped_ || seq(k, cb, {"help", "me"}) || seq(k, cb, {"let", "'s"}) || t_[k] == "lets";
      ce = strip_suffix(cb, ce);
      json removal;
      auto a = action(cb, ce, removal);
      if (!a && !actions.empty() && actions.back().value("action_type", "") == "MOVE" && coordinates(cb, ce)) {
        auto point = reference(cb, ce, "MOVE");
        if (point) a = json{{"action_type", "MOVE"}, {"location", {{"reference_object", *point}}}};
      }
      if (!a) return noop();
      if (!removal.is_null()) {
        if (clauses.size() == 1) top_remove = removal;
        else (*a)["remove_condition"] = removal;
      }
      actions.push_back(*a);
    }
    json out = hgc(actions);
    if (!top_remove.is_null()) out["remove_condition"] = top_remove;
    return out;
  }

  bool starts_clause(int i, int e) const {
    int s = strip_prefix(i, e);
    if (verb_of(s, e).has_value()) return true;
    // "... and behind the pigs we need a wall", "... and using stone build a cube": a fronted
    // location or material before a building verb
    if (!cue_at(s, e) && !in(s, e, {"with", "using", "of", "from"}) && !seq(s, e, {"out", "of"})) return false;
    for (int k = s + 2; k < e && k < s + 16; ++k) {
      if (in(k, e, {"and", "then"})) return false;
      auto v = verb_of(strip_prefix(k, e), e);
      if (v && (v->type == "BUILD" || v->type == "DIG")) return true;
    }
    return false;
  }

  struct Verb {
    std::string type;  // action type, or COPY
    int length;
    bool lexicon = false;  // read through WordNet, not from the table
  };
  // `lexicon`: also WordNet's verbs (only where a clause's verb must stand, never while looking
  // for clause boundaries, where a noun that is also a verb would split a phrase)
  std::optional<Verb> verb_of(int i, int e, bool lexicon = false) const {
    static const std::vector<std::pair<std::vector<std::string>, std::string>> kVerbs = {
        {{"drop"}, "DROP"}, {{"put", "down"}, "DROP"}, {{"let", "go", "of"}, "DROP"}, {{"release"}, "DROP"},
        {{"make", "me", "a", "copy", "of"}, "COPY"}, {{"make", "me", "copies", "of"}, "COPY"},
        {{"create", "copies", "of"}, "COPY"}, {{"create", "a", "copy", "of"}, "COPY"}, {{"build", "a", "copy", "of"}, "COPY"},
        {{"build", "copies", "of"}, "COPY"}, {{"emulate"}, "COPY"}, {{"we", "need"}, "BUILD"}, {{"build", "me"}, "BUILD"},
        {{"make", "me"}, "BUILD"},
        {{"make", "a", "copy", "of"}, "COPY"}, {{"make", "copies", "of"}, "COPY"}, {{"make", "another", "one", "of"}, "COPY"},
        {{"make", "another", "of"}, "COPY"}, {{"build", "another", "one", "of"}, "COPY"}, {{"copy"}, "COPY"},
        {{"replicate"}, "COPY"}, {{"duplicate"}, "COPY"}, {{"clone"}, "COPY"}, {{"reproduce"}, "COPY"},
        {{"pick", "up"}, "GET"}, {{"keep", "following"}, "FOLLOW"}, {{"i", "do", "n't", "want"}, "DESTROY"},
        {{"cut", "down"}, "DESTROY"}, {{"move", "around"}, "AROUND"}, {{"go", "around"}, "AROUND"},
        {{"walk", "around"}, "AROUND"}, {{"put", "up"}, "BUILD"}, {{"set", "up"}, "BUILD"}, {{"stack"}, "BUILD"},
        {{"install"}, "BUILD"}, {{"generate"}, "SPAWN"}, {{"show", "me", "a"}, "SHOWDANCE"}, {{"do", "a"}, "SHOWDANCE"}, {{"chop", "down"}, "DESTROY"}, {{"chop"}, "DESTROY"}, {{"look", "for"}, "SCOUT"}, {{"search", "for"}, "SCOUT"}, {{"find"}, "SCOUT"},
        {{"blow", "up"}, "DESTROY"}, {{"tear", "down"}, "DESTROY"}, {{"knock", "down"}, "DESTROY"},
        {{"take", "down"}, "DESTROY"}, {{"get", "rid", "of"}, "DESTROY"}, {{"cover", "up"}, "FILL"},
        {{"fill", "up"}, "FILL"}, {{"fill", "in"}, "FILL"}, {{"keep", "walking", "with"}, "FOLLOW"}, {{"keep", "moving", "with"}, "FOLLOW"},
        {{"keep", "walking"}, "MOVE"}, {{"keep", "moving"}, "MOVE"}, {{"keep", "going"}, "RESUME"}, {{"go", "on"}, "RESUME"},
        {{"carry", "on"}, "RESUME"}, {{"keep", "on"}, "RESUME"}, {{"keep"}, "RESUME"}, {{"continue"}, "RESUME"},
        {{"resume"}, "RESUME"}, {{"stop"}, "STOP"}, {{"do", "n't"}, "STOP_ANY"}, {{"stay"}, "STOP_ANY"}, {{"hold", "on"}, "STOP"},
        {{"wait"}, "STOP"}, {{"halt"}, "STOP"}, {{"pause"}, "STOP"}, {{"freeze"}, "STOP"},
        {{"quit"}, "STOP"}, {{"cease"}, "STOP"}, {{"cancel"}, "STOP"}, {{"abort"}, "STOP"}, {{"undo"}, "UNDO"}, {{"forget"}, "UNDO"}, {{"reset"}, "UNDO"}, {{"restart"}, "RESUME"}, {{"start", "again"}, "RESUME"},
        {{"go", "back", "to", "doing", "what", "you", "were", "doing"}, "RESUME"},
        {{"go", "back", "to", "what", "you", "were", "doing"}, "RESUME"}, {{"revert"}, "UNDO"}, {{"build"}, "BUILD"}, {{"rebuild"}, "BUILD"},
        {{"make"}, "BUILD"}, {{"construct"}, "BUILD"}, {{"place"}, "BUILD"}, {{"put"}, "BUILD"},
        {{"assemble"}, "BUILD"}, {{"erect"}, "BUILD"}, {{"create"}, "BUILD"}, {{"form"}, "BUILD"},
        {{"spawn"}, "SPAWN"}, {{"summon"}, "SPAWN"}, {{"produce"}, "SPAWN"}, {{"destroy"}, "DESTROY"},
        {{"remove"}, "DESTROY"}, {{"break"}, "DESTROY"}, {{"destruct"}, "DESTROY"}, {{"demolish"}, "DESTROY"}, {{"delete"}, "DESTROY"},
        {{"explode"}, "DESTROY"}, {{"dismantle"}, "DESTROY"}, {{"erase"}, "DESTROY"}, {{"raze"}, "DESTROY"},
        {{"wreck"}, "DESTROY"}, {{"dig"}, "DIG"}, {{"clear"}, "DIG"}, {{"cover"}, "FILL"}, {{"excavate"}, "DIG"}, {{"mine"}, "DIG"}, {{"fill"}, "FILL"},
        {{"plug"}, "FILL"}, {{"complete"}, "FREEBUILD"}, {{"finish"}, "FREEBUILD"}, {{"follow"}, "FOLLOW"},
        {{"get", "down", "from"}, "GETDOWN"}, {{"get", "over"}, "MOVE"}, {{"go", "get"}, "GET"}, {{"go", "fetch"}, "GET"},
        {{"go", "stand"}, "MOVE"}, {{"stand"}, "MOVE"}, {{"climb"}, "MOVE"}, {{"catch"}, "FOLLOW"}, {{"go"}, "MOVE"}, {{"move"}, "MOVE"}, {{"walk"}, "MOVE"}, {{"come"}, "MOVE"}, {{"head"}, "MOVE"},
        {{"run"}, "MOVE"}, {{"travel"}, "MOVE"}, {{"step"}, "MOVE"}, {{"get"}, "GET"}, {{"bring"}, "GET"},
        {{"fetch"}, "GET"}, {{"grab"}, "GET"}, {{"give"}, "GET"}, {{"turn"}, "TURN"}, {{"rotate"}, "TURN"},
        {{"look"}, "LOOK"}, {{"point"}, "POINT"}, {{"face"}, "LOOK"}, {{"wave"}, "DANCE"}, {{"dance"}, "DANCE"},
        {{"jump"}, "DANCE"}, {{"hop"}, "DANCE"}, {{"fly"}, "DANCE"}, {{"spin"}, "DANCE"}, {{"nod"}, "DANCE"},
        {{"shake"}, "DANCE"}, {{"bounce"}, "DANCE"}, {{"wiggle"}, "DANCE"}, {{"wobble"}, "DANCE"}};
    for (const auto& [ws, type] : kVerbs)
      if (seq(i, e, ws)) {
        // a particle that only completes the verb ("put together a bridge", "dig out a pond"):
        // WordNet's collocation, of the table's own class for any particle but "together" /
        // "apart" (never for moving, where "up the stairs" is a direction)
        if (ws.size() == 1 && lex_ && in(i + 1, e, {"together", "apart", "out", "down", "up", "over", "off"}) &&
            type != "MOVE" && in(i + 2, e, {"the", "a", "an", "that", "this", "my", "your", "some"}))
          if (auto c = lex_->verb_action(ws[0] + "_" + t_[i + 1]);
              c && c != "STOP" && (in(i + 1, e, {"together", "apart"}) || *c == type))
            return Verb{*c, 2, true};
        return Verb{type, static_cast<int>(ws.size())};
      }
    if (lexicon && lex_ && i < e) return lexicon_verb(i, e);
    return std::nullopt;
  }

  // A verb outside the table: its class through WordNet's senses and hypernyms ("wander" is a
  // kind of travelling, "raze" of destroying); a collocation first ("pull down", "hollow out").
  std::optional<Verb> lexicon_verb(int i, int e) const {
    static const std::unordered_map<std::string, std::string> kTypes = {
        {"MOVE", "MOVE"}, {"FOLLOW", "FOLLOW"}, {"DESTROY", "DESTROY"}, {"BUILD", "BUILD"}, {"DIG", "DIG"}, {"FILL", "FILL"},
        {"COPY", "COPY"}, {"LOOK", "LOOK"}, {"SCOUT", "SCOUT"}, {"GET", "GET"}, {"STOP", "STOP"}, {"DANCE", "DANCE"}};
    const std::string& w = t_[i];
    if (w.empty() || !std::isalpha(static_cast<unsigned char>(w[0])) || kChatWords.count(w) || kDemonstratives.count(w))
      return std::nullopt;
    // a command's verb is in its base form and has something to act on ("walked away", "fine"
    // are not commands); the front end puts an inflected verb after "if you" back in base form
    if (i + 1 >= e || lex_->verb_base(w) != w) return std::nullopt;
    if (i + 1 < e && std::isalpha(static_cast<unsigned char>(t_[i + 1][0])))
      if (auto c = lex_->verb_action(w + "_" + t_[i + 1]); c && kTypes.count(*c)) return Verb{kTypes.at(*c), 2, true};
    if (auto c = lex_->verb_action(w); c && kTypes.count(*c)) return Verb{kTypes.at(*c), 1, true};
    // right before its object a word is the imperative's verb even where English uses it more as
    // a noun ("level the castle", "tail me", "trail the cat"); a verb of pursuing or looking with
    // "for" is searching ("hunt for my glasses")
    static const Words kObjectStarts = {"the", "a", "an", "that", "this", "those", "these", "my", "your", "our",
                                        "his", "her", "their", "me", "it", "him", "them", "us"};
    if (in(i + 1, e, kObjectStarts) || at(i + 1, e, "for")) {
      auto c = lex_->verb_action_before_object(w);
      if (c && at(i + 1, e, "for") && (*c == "FOLLOW" || *c == "LOOK" || *c == "SCOUT") && i + 2 < e)
        return Verb{"SCOUT", 2, true};
      if (c && kTypes.count(*c) && !at(i + 1, e, "for")) return Verb{kTypes.at(*c), 1, true};
    }
    return std::nullopt;
  }

  // Pulls "N times" off the end of [b, e) into a RUN_COUNT remove condition.
  int take_times(int b, int e, json& removal) const {
    if (e - b >= 2 && t_[e - 1] == "times") {
      int k = e - 2;
      // "forty two times" is one count, "a 10 30 times" a size then a count: digits stand alone
      while (k > b && !is_int(t_[k]) && is_count_word(t_[k - 1]) && !is_int(t_[k - 1])) --k;
      if (is_count_word(t_[k]) && k >= b) {
        removal = {{"condition_type", "COMPARATOR"},
                   {"condition", {{"comparison_type", "EQUAL"},
                                  {"input_left", {{"filters", {{"output", {{"attribute", "RUN_COUNT"}}}, {"special", fixed("THIS")}}}}},
                                  {"input_right", {{"value", sp(k, e - 2)}}}}}};
        return k;
      }
    }
    return e;
  }
  // "until you find dirt" at the end of [b, e).
  int take_until(int b, int e, json& stop) const {
    for (int k = b; k + 3 < e; ++k) {
      if (t_[k] == "until" && t_[k + 1] == "you" && in(k + 2, e, {"find", "see", "reach", "hit", "get"})) {
        int s = k + 3;
        if (at(s, e, "some") || at(s, e, "a") || at(s, e, "the")) ++s;
        if (s >= e) return e;
        stop = {{"condition_type", "ADJACENT_TO_BLOCK_TYPE"}, {"block_type", sp(s, e - 1)}};
        return k;
      }
    }
    return e;
  }

  // "dig for sand", "mine down to stone" at the end of [b, e): dig until that block is next to us.
  int take_dig_target(int b, int e, json& stop) const {
    for (int k = e - 2; k >= b; --k) {
      int s = -1;
      if (t_[k] == "for") s = k + 1;
      else if (k > b && t_[k] == "to" && t_[k - 1] == "down") s = k + 1;
      if (s < 0) continue;
      if (e - s > 4) return e;
      for (int i = s; i < e && t_[k] == "for"; ++i)
        if (!kMaterials.count(t_[i]) && !kBlockWords.count(t_[i]) && !kBlockStarters.count(t_[i])) return e;
      stop = {{"condition_type", "ADJACENT_TO_BLOCK_TYPE"}, {"block_type", sp(s, e - 1)}};
      return t_[k] == "to" ? k - 1 : k;
    }
    return e;
  }

  // MODIFY in droidlet's modify_dict forms: "make the cube red" / "paint the tower blue"
  // (REPLACE new_block), "make the top half of the cube gold" (replace_geometry), "make it
  // bigger / taller" (SCALE), "make the wall thicker" (THICKER / THINNER), "rotate the house
  // (left | right | around)" and "turn it around" (RIGIDMOTION), "flip the house" (mirror).
  std::optional<json> modify(int b, int e) {
    static const Words kVerbs = {"make", "paint", "colour", "color", "turn", "rotate", "flip", "change", "dye"};
    static const Words kRefStarts = {"the", "that", "this", "it", "those", "these", "your", "my", "me", "yourself"};
    static const std::map<std::string, std::string> kScale = {
        {"bigger", "BIGGER"}, {"larger", "BIGGER"}, {"smaller", "SMALLER"}, {"taller", "TALLER"},
        {"higher", "TALLER"}, {"shorter", "SHORTER"}, {"lower", "SHORTER"}, {"wider", "WIDER"},
        {"narrower", "NARROWER"}, {"fatter", "FATTER"}, {"skinnier", "SKINNIER"}};
    static const std::map<std::string, std::string> kThickness = {{"thicker", "THICKER"}, {"thinner", "THINNER"}};
    static const std::map<std::string, std::string> kAngles = {
        {"left", "LEFT"}, {"right", "RIGHT"}, {"around", "AROUND"}, {"clockwise", "RIGHT"},
        {"anticlockwise", "LEFT"}, {"counterclockwise", "LEFT"}};
    static const std::map<std::string, std::string> kParts = {{"top", "TOP"}, {"bottom", "BOTTOM"}, {"left", "LEFT"},
                                                              {"right", "RIGHT"}, {"front", "FRONT"}, {"back", "BACK"}};
    if (e - b < 3 || !in(b, e, kVerbs) || !in(b + 1, e, kRefStarts)) return std::nullopt;
    const std::string verb = t_[b];
    int a = b + 1;
    int x = e - 1;  // the object phrase is [a, x)
    const std::string& last = t_[e - 1];
    json md;
    json geometry;
    // "the top half of the cube"
    if (at(a, e, "the") && a + 3 < e && kParts.count(t_[a + 1]) && in(a + 2, e, {"half", "quarter"}) && at(a + 3, e, "of")) {
      geometry = {{"relative_direction", fixed(kParts.at(t_[a + 1]))},
                  {"amount", fixed(t_[a + 2] == "half" ? "HALF" : "QUARTER")}};
      a += 4;
    }
    const bool block_word = kColours.count(last) || kMaterials.count(last);
    if (block_word && verb != "rotate" && verb != "flip") {
      if (x - 1 > a && in(x - 1, e, {"to", "into"})) --x;  // "change the cube to red"
      md = {{"modify_type", fixed("REPLACE")},
            {"new_block", {{kColours.count(last) ? "has_colour" : "has_block_type", sp(e - 1, e - 1)}}}};
      if (!geometry.is_null()) md["replace_geometry"] = geometry;
    } else if (!geometry.is_null()) {
      return std::nullopt;
    } else if (verb == "make" && kScale.count(last)) {
      md = {{"modify_type", fixed("SCALE")}, {"categorical_scale_factor", fixed(kScale.at(last))}};
      // "make the cube 3 times bigger", "a billion times bigger": a numerical factor
      static const Words kLarge = {"a", "hundred", "thousand", "million", "billion"};
      if (x - 1 > a && t_[x - 1] == "times") {
        int k = x - 1;
        while (k - 1 > a && (is_count_word(t_[k - 1]) || kLarge.count(t_[k - 1]))) --k;
        if (k < x - 1) {
          md = {{"modify_type", fixed("SCALE")}, {"numerical_scale_factor", sp(k, x - 2)}};
          x = k;
        }
      }
    } else if (verb == "make" && kThickness.count(last)) {
      md = {{"modify_type", fixed(kThickness.at(last))}};
    } else if ((verb == "rotate" || verb == "turn") && kAngles.count(last) && e - 1 > a) {
      md = {{"modify_type", fixed("RIGIDMOTION")}, {"categorical_angle", fixed(kAngles.at(last))}};
    } else if (verb == "rotate") {
      x = e;  // "rotate the house": a quarter turn, as "rotate it left"
      md = {{"modify_type", fixed("RIGIDMOTION")}, {"categorical_angle", fixed("LEFT")}};
    } else if (verb == "flip") {
      x = e;
      md = {{"modify_type", fixed("RIGIDMOTION")}, {"mirror", fixed("True")}};
    } else {
      return std::nullopt;
    }
    if (x <= a) return std::nullopt;
    // "turn your head left" turns the agent; only things in the world are modified
    if (verb == "turn" && (in(a, x, {"your", "my"}) || at(x - 1, x, "head") || at(x - 1, x, "body"))) return std::nullopt;
    auto ref = reference(a, x, "MODIFY");
    if (!ref) return std::nullopt;
    return json{{"action_type", "MODIFY"}, {"reference_object", *ref}, {"modify_dict", md}};
  }

  std::optional<json> action(int b, int e, json& removal) {
    if (auto m = modify(b, e)) return m;
    // "keep bouncing", "wiggle forever": a dance that does not end by itself
    static const Words kDancing = {"jumping", "hopping", "flying", "spinning", "dancing", "bouncing", "wiggling",
                                   "wobbling", "nodding", "waving", "shaking"};
    const bool forever = e - b >= 2 && t_[e - 1] == "forever";
    if ((at(b, e, "keep") && in(b + 1, e, kDancing)) || forever) {
      const int vb = at(b, e, "keep") && in(b + 1, e, kDancing) ? b + 1 : b;
      auto v = verb_of(vb, e);
      if (vb == b + 1 || (v && v->type == "DANCE")) {
        auto d = action_body("DANCE", vb, vb + 1, forever ? e - 1 : e, removal);
        if (d && (*d)["action_type"] == "DANCE" && !d->contains("stop_condition")) {
          (*d)["stop_condition"] = {{"condition_type", "NEVER"}};
          return d;
        }
      }
    }
    auto v = verb_of(b, e, true);
    if (!v) return fronted(b, e, removal);
    int a = b + v->length;
    std::string type = v->type;
    // a verb of moving that only WordNet knows goes somewhere said with a preposition or
    // "here"/"there" ("wander over to X"); "greet X", "hush X" name no place
    static const Words kMotionWords = {"to", "towards", "toward", "into", "over", "across", "through", "around",
                                       "behind", "under", "past", "up", "down", "near", "between", "in", "inside",
                                       "outside", "away", "back", "forward", "left", "right", "here", "there", "home",
                                       "in", "beside", "next", "closer", "along", "onto"};
    if (v->lexicon && type == "MOVE" && a < e && !in(a, e, kMotionWords)) return std::nullopt;
    // a clause with its own finite verb is a statement ("search teams ... are out")
    for (int k = a; v->lexicon && k < e; ++k)
      if (in(k, e, {"is", "are", "was", "were", "am", "'s", "'re"})) return std::nullopt;
    if (type == "DIG" && t_[b] == "clear" && a < e && !in(a, e, {"under", "below"})) {
      // "clear the cathedral" destroys it; "clear out a pit", "clear behind X" digs
      const int k = split_location(a, e);
      bool hole = false;
      for (int x = a; x < k; ++x) hole = hole || kHoles.count(t_[x]) > 0 || kUnits.count(t_[x]) > 0;
      const bool described = in(a, e, {"the", "that", "this", "these", "those", "a", "an", "all", "every", "each", "some",
                                       "few", "it", "everything"}) || is_count_word(t_[a]) || kColours.count(t_[a]) ||
                             kSizes.count(t_[a]) || kIntensifiers.count(t_[a]);
      if (k > a && !hole && described) type = "DESTROY";
    }
    json copies;
    if (type == "BUILD" && a < e) {
      // "make (a | some | 73) cop(y|ies) of X", "create 66 of those": a copy of something there
      int k = a;
      bool counted = false;
      if (is_count_word(t_[k]) || in(k, e, kVagueCounts)) {
        counted = !(t_[k] == "one" || t_[k] == "a");
        while (k + 1 < e && is_count_word(t_[k + 1])) ++k;
        ++k;
      } else if (seq(k, e, {"a", "few"})) {
        counted = true;
        k += 2;
      } else if (in(k, e, {"a", "another"})) {
        const bool another = t_[k] == "another";
        ++k;
        if (another && at(k, e, "one") && at(k + 1, e, "of")) ++k;  // "another one of X"
      }
      int of = -1;
      if (in(k, e, {"copy", "copies", "replica", "replicas", "duplicate", "duplicates"}) && at(k + 1, e, "of")) of = k + 1;
      else if (k > a && t_[k - 1] == "another" && at(k, e, "of")) of = k;
      else if (k > a + 1 && seq(k - 2, e, {"another", "one", "of"})) of = k;
      else if (counted && at(k, e, "of") && k + 1 < e) of = k;
      if (of >= 0 && of + 1 < e) {
        if (counted) copies = sp(a, k - 1);
        a = of + 1;
        type = "COPY";
      }
    }
    auto r = action_body(type, b, a, e, removal);
    if (r && !copies.is_null() && r->contains("reference_object") && (*r)["reference_object"].contains("filters")) {
      json& f = (*r)["reference_object"]["filters"];
      if (f.contains("selector") && f["selector"].contains("return_quantity")) return std::nullopt;
      f["selector"]["return_quantity"] = {{"random", copies}};
      f["selector"]["same"] = "DISALLOWED";
      // "make 5 copies of the tower behind that": droidlet's templates read the trailing "that"
      // as the thing copied and the direction as the agent's own
      const json no_location = json::object();
      const json& loc = r->contains("location") ? (*r)["location"] : no_location;
      if (loc.contains("relative_direction") && !loc.contains("steps") &&
          loc.value("reference_object", json::object()) == json{{"filters", {{"contains_coreference", "yes"}}}} &&
          at(e - 1, e, "that")) {
        (*r)["location"]["reference_object"] = special("AGENT");
        f["contains_coreference"] = "yes";
      }
    }
    return r;
  }

  // "under the yellow mall build me a tower": a location before the verb.
  std::optional<json> fronted(int b, int e, json& removal) {
    if (!cue_at(b, e) && !in(b, e, {"with", "of", "from", "using"}) && !seq(b, e, {"out", "of"})) return std::nullopt;
    for (int k = b + 2; k < e; ++k) {
      int kv = strip_prefix(k, e);  // "on top of 76 donkeys can you please put ..."
      auto v = verb_of(kv, e);
      if (!v || (v->type != "BUILD" && v->type != "DIG")) continue;
      auto act = action(kv, e, removal);
      if (!act) return std::nullopt;
      if (seq(b, e, {"with"}) || seq(b, e, {"of"}) || seq(b, e, {"out", "of"}) || seq(b, e, {"from"}) || seq(b, e, {"using"})) {
        int s = b + (t_[b] == "out" ? 2 : 1);
        if (!act->contains("schematic") || s >= k) return std::nullopt;
        (*act)["schematic"]["filters"]["triples"].push_back(triple("has_block_type", s, k - 1));
        return act;
      }
      if (act->contains("location")) return std::nullopt;
      auto loc = location(b, k, (*act)["action_type"].get<std::string>());
      if (!loc) return std::nullopt;
      // "behind these build ...": droidlet's templates read a fronted plural demonstrative as all of them
      if (in(k - 1, k, {"these", "those"}) && loc->contains("reference_object") &&
          (*loc)["reference_object"].value("filters", json::object()) == json{{"contains_coreference", "yes"}})
        (*loc)["reference_object"]["filters"]["selector"]["return_quantity"] = "ALL";
      (*act)["location"] = *loc;
      return act;
    }
    return std::nullopt;
  }

  // The arguments of an action verb: `type` is the verb's family, b the verb, [a, e) what follows
  // it. Each family has its own reader; the trailing modifiers several of them share ("until",
  // "down to", "3 times") are taken off first.
  std::optional<json> action_body(const std::string& type, int b, int a, int e, json& removal) {
    if (type == "STOP_ANY") return stop_any_body(b, a, e);
    if (type == "RESUME" && t_[b] == "go" && a < e) return action_body("MOVE", b, b + 1, e, removal);
    if (type == "STOP" || type == "RESUME" || type == "UNDO") return control_body(type, b, a, e);
    if (type == "DROP") return drop_body(a, e);
    if (type == "TURN") return turn(a, e);
    if (type == "LOOK" || type == "POINT") return look_point(type, a, e);
    const Tail tail = take_tail(type, a, e, removal);
    e = tail.e;
    const json& stop = tail.stop;
    if (type == "MOVE") return move_body(b, a, e, stop);
    if (type == "GETDOWN") return getdown_body(a, e, stop);
    if (type == "FOLLOW") return follow_body(a, e, stop);
    if (type == "AROUND") return around_body(a, e, stop);
    if (type == "SHOWDANCE") return showdance_body(a, e, stop);
    if (type == "DANCE") return dance_body(b, a, e, stop);
    if (type == "BUILD" || type == "COPY" || type == "DIG") return build_body(type, b, a, e, tail, stop);
    if (type == "SPAWN") return spawn(a, e);
    if (type == "DESTROY" || type == "FREEBUILD" || type == "SCOUT" || type == "GET") return object_body(type, b, a, e, stop);
    if (type == "FILL") return fill_body(a, e, stop);
    return std::nullopt;
  }

  // `out` with the stop condition the sentence ended in, when it ended in one.
  static json with_stop(json out, const json& stop) {
    if (!stop.is_null()) out["stop_condition"] = stop;
    return out;
  }

  std::optional<json> stop_any_body(int b, int a, int e) {
    // "do n't dig anything", "stay building": everything after the verb names the task
    json out = {{"action_type", "STOP"}};
    if (a >= e && t_[b] == "do") return std::nullopt;  // a bare "don't" answers, it commands nothing
    if (a >= e || seq(a, e, {"do", "that"}) || exactly(a, e, {"do", "it"})) return out;
    // what follows names a task: an action verb, its -ing form, or "do"/"tag" ("do n't worry" is chat)
    const std::string& w0 = t_[a];
    const bool ing = w0.size() > 4 && w0.compare(w0.size() - 3, 3, "ing") == 0;
    if (!ing && !verb_of(a, e) && !in(a, e, {"do", "tag", "label", "name", "any", "anything", "the"})) return std::nullopt;
    for (int i = a; i < e; ++i)
      if (!std::isalpha(static_cast<unsigned char>(t_[i][0])) || kChatWords.count(t_[i])) return std::nullopt;
    if (e - a > 4) return std::nullopt;
    out["target_action_type"] = sp(a, e - 1);
    return out;
  }

  // STOP, RESUME, UNDO: the action alone, or with the task it names ("stop digging").
  // What names no task but only the last thing done ("that last step", "your work", "the last
  // two changes"): a determiner, "last", a count and a word for a piece of work. ("what you
  // built" names the task: droidlet's target_action_type.)
  bool generic_task(int a, int e) const {
    static const Words kWork = {"thing", "things", "step", "steps", "action", "actions", "change", "changes", "move",
                                "moves", "work", "job", "command", "edit", "edits"};
    if (a >= e) return false;
    int k = a;
    if (in(k, e, {"the", "that", "this", "your", "my", "those", "these"})) ++k;
    if (in(k, e, {"last", "latest", "previous", "recent"})) ++k;
    if (k < e && is_count_word(t_[k])) ++k;
    return k + 1 == e && kWork.count(t_[k]) && k > a;
  }

  std::optional<json> control_body(const std::string& type, int b, int a, int e) {
    if (type == "UNDO") {
      // "undo the last action" is plain undo; droidlet's templates name a tagging to undo by
      // the whole chat ("please undo the tagging")
      if (exactly(a, e, {"last", "action"}) || exactly(a, e, {"the", "last", "action"}) ||
          exactly(a, e, {"your", "last", "action"}))
        return json{{"action_type", "UNDO"}};
      for (int i = a; i < e; ++i)
        if (in(i, e, {"tag", "tagged", "tagging", "tags"}))
          return json{{"action_type", "UNDO"}, {"target_action_type", sp(clause_b_, e - 1)}};
      if (t_[b] == "forget") return std::nullopt;  // "forget about it" is not an undo
    }
    if (exactly(a, e, {"doing", "that"}) || exactly(a, e, {"doing", "what", "you", "are", "doing"}) ||
        exactly(a, e, {"what", "you", "are", "doing"}) || exactly(a, e, {"doing", "what", "you", "were", "doing"}) ||
        exactly(a, e, {"what", "you", "were", "doing"}) || exactly(a, e, {"on"}) || exactly(a, e, {"task"}) ||
        exactly(a, e, {"the", "task"}) || exactly(a, e, {"your", "task"}))
      return json{{"action_type", type}};
    json out = {{"action_type", type}};
    if (generic_task(a, e)) return out;
    int s = a;
    if (at(s, e, "that") || at(s, e, "it") || at(s, e, "everything") || at(s, e, "what")) {
      if (s + 1 == e) return out;
      if (seq(s, e, {"what", "you", "did"}) || seq(s, e, {"what", "you", "just", "did"})) return out;
    }
    if (s < e) {
      const std::string& w0 = t_[s];
      bool ing = w0.size() > 4 && w0.compare(w0.size() - 3, 3, "ing") == 0;
      if (!ing && w0 != "the" && type != "UNDO") return std::nullopt;
      for (int i = s; i < e; ++i)
        if (!std::isalpha(static_cast<unsigned char>(t_[i][0])) && t_[i] != "'s") return std::nullopt;
      if (e - s > 4) return std::nullopt;
      out["target_action_type"] = sp(s, e - 1);
    }
    return out;
  }

  std::optional<json> drop_body(int a, int e) {
    // "drop it", "put down the ball", "release that": let go of what is held.
    int s = a;
    if (at(s, e, "it") || at(s, e, "that") || at(s, e, "this")) ++s;
    else if (at(s, e, "the") || at(s, e, "your")) s = e;
    if (s == e) return json{{"action_type", "DROP"}};
    return std::nullopt;
  }

  // What take_tail takes off the end of an action's words.
  struct Tail {
    json stop;              ///< the stop condition ("until ..."), null when none
    json times;             ///< BUILD / COPY / DIG: how many of the schematic, null when one
    int e = 0;              ///< end of the words left for the action's own reader
    int e_with_times = 0;   ///< that end before the count of schematics was taken (a spawn reads it)
  };

  // The trailing modifiers: "until I tell you to stop", "until ...", "down to sand", and "N times"
  // (a repeat into `removal` for moves and dances, a count of schematics for builds and digs).
  Tail take_tail(const std::string& type, int a, int e, json& removal) const {
    Tail tail;
    json& stop = tail.stop;
    if (e - a >= 6 && seq(e - 6, e, {"until", "i", "tell", "you", "to", "stop"})) {
      // "spin until I say stop": no end of its own
      e -= 6;
      stop = {{"condition_type", "NEVER"}};
    }
    if (stop.is_null()) e = take_until(a, e, stop);
    bool digging = type == "DIG";
    for (int x = a; x < e && type == "BUILD"; ++x) digging = digging || kHoles.count(t_[x]) > 0;
    if ((digging || type == "MOVE") && stop.is_null()) e = take_dig_target(a, e, stop);  // "walk left down to sand"
    if (type == "MOVE" || type == "DANCE" || type == "FOLLOW" || type == "AROUND" || type == "SHOWDANCE")
      e = take_times(a, e, removal);
    tail.e_with_times = e;
    if (type == "DIG" || type == "BUILD" || type == "COPY") {
      // "dig a hole 5 times", "build a cube 3 times": that many of the schematic
      json r;
      int x = take_times(a, e, r);
      if (x < e && x > a) {
        tail.times = r["condition"]["input_right"]["value"];
        e = x;
      }
    }
    tail.e = e;
    return tail;
  }

  std::optional<json> move_body(int b, int a, int e, const json& stop) {
    json out = {{"action_type", "MOVE"}};
    // "come back over here" drops "back"; "go back 2 meters" keeps it as a direction.
    if (at(a, e, "back") && a + 1 < e) {
      static const std::set<std::string> kWordNumbers = {"a", "one", "two", "three", "four", "five", "six",
                                                         "seven", "eight", "nine", "ten", "few", "couple"};
      const std::string& next = t_[a + 1];
      bool distance = std::isdigit(static_cast<unsigned char>(next[0])) || kWordNumbers.count(next) > 0;
      if (!distance) ++a;
    }
    if (a >= e && t_[b] == "go") return std::nullopt;
    if (a >= e && t_[b] == "keep") return json{{"action_type", "RESUME"}, {"target_action_type", sp(b + 1, b + 1)}};
    if (a + 1 == e && (t_[a] == "somewhere" || t_[a] == "anywhere")) return out;  // the agent picks
    if (a < e) {
      auto loc = location(a, e, "MOVE");
      if (!loc) return std::nullopt;
      out["location"] = *loc;
    }
    return with_stop(std::move(out), stop);
  }

  std::optional<json> getdown_body(int a, int e, const json& stop) {
    auto ref = reference(a, e, "MOVE");
    if (!ref) return std::nullopt;
    json out = {{"action_type", "MOVE"}, {"location", {{"reference_object", *ref}, {"relative_direction", "DOWN"}}}};
    return with_stop(std::move(out), stop);
  }

  std::optional<json> follow_body(int a, int e, const json& stop) {
    if (e - a == 2 && t_[e - 1] == "around") --e;  // "follow the dog around"
    look_mobs_ = true;
    auto ref = reference(a, e, "MOVE");
    look_mobs_ = false;
    if (!ref) return std::nullopt;
    // "follow that goat": droidlet's templates mark the pointed-at mob itself as where the speaker looks
    if (ref->contains("filters") && (*ref)["filters"].value("selector", json::object()) ==
                                        json{{"location", {{"reference_object", special("SPEAKER_LOOK")}}}}) {
      (*ref)["filters"].erase("selector");
      (*ref)["special_reference"] = fixed("SPEAKER_LOOK");
    }
    json out = {{"action_type", "MOVE"}, {"location", {{"reference_object", *ref}}}, {"stop_condition", {{"condition_type", "NEVER"}}}};
    return with_stop(std::move(out), stop);
  }

  std::optional<json> around_body(int a, int e, const json& stop) {
    if (a == e) return json{{"action_type", "MOVE"}};  // "walk around": wander
    int x = e;
    std::string rot = "ANTICLOCKWISE";
    if (in(x - 1, e, {"clockwise"})) { rot = "CLOCKWISE"; --x; }
    else if (in(x - 1, e, {"anticlockwise", "counterclockwise"})) --x;
    auto ref = reference(a, x, "DANCE");
    if (!ref) return std::nullopt;
    json out = {{"action_type", "DANCE"}, {"dance_pattern", "MOVE_AROUND"},
                {"location", {{"reference_object", *ref}, {"relative_direction", rot}}}};
    return with_stop(std::move(out), stop);
  }

  std::optional<json> showdance_body(int a, int e, const json& stop) {
    if (!at(a, e, "dance")) return std::nullopt;
    json unused;
    auto d = action_body("DANCE", a, a + 1, e, unused);
    if (!d) return std::nullopt;
    return with_stop(*d, stop);
  }

  std::optional<json> dance_body(int b, int a, int e, const json& stop) {
    json out = {{"action_type", "DANCE"}, {"dance_type", {{"filters", {{"triples", json::array({triple("has_name", b, b)})}}}}}};
    if (a < e) {
      int x = e;
      const char* rot = nullptr;
      if (in(x - 1, e, {"clockwise"})) { rot = "CLOCKWISE"; --x; }
      else if (in(x - 1, e, {"anticlockwise", "counterclockwise"})) { rot = "ANTICLOCKWISE"; --x; }
      if (x > a) {
        auto loc = location(a, x, "DANCE");
        if (!loc) return std::nullopt;
        if (rot) (*loc)["relative_direction"] = rot;
        else if (loc->value("relative_direction", "") == "AROUND") (*loc)["relative_direction"] = "ANTICLOCKWISE";
        out["location"] = *loc;
      } else if (rot) {  // "spin clockwise": around itself
        out["location"] = {{"reference_object", special("AGENT")}, {"relative_direction", rot}};
      }
    }
    return with_stop(std::move(out), stop);
  }

  // BUILD, COPY, DIG: what is made (a schematic, a copied object, or the agent's choice) and where.
  std::optional<json> build_body(const std::string& type, int b, int a, int e, const Tail& tail, const json& stop) {
    const json& dig_times = tail.times;
    if (type == "BUILD" && a < e && names_mobs(a, e)) return spawn(a, tail.e_with_times);
    if (type == "BUILD" && at(a, e, "another") && a + 1 < e && in(a + 1, e, {"one", "copy"})) {
      // "build another one of that" handled as copy below
    }
    // "something (you know | for me | together)": the agent picks the shape; a material may follow
    int chosen_end = -1;
    bool together = false;
    if (type == "BUILD" && in(a, e, {"something", "anything"})) chosen_end = agent_choice(a, e, together);
    int k = split_location(a, e);
    if (type == "COPY" && restrictive_.count(k)) k = e;  // the copied object's own location
    json out = {{"action_type", type == "DIG" ? "DIG" : "BUILD"}};
    if (type == "COPY") {
      if (!copy_source(a, k, e, dig_times, out)) return std::nullopt;
    } else if (type == "BUILD" && ((chosen_end >= 0 && chosen_end == k) ||
                                   (k > a && in(a, k, {"stuff"}) && a + 1 == k))) {
      // "build something (you know)": the agent chooses what; with the speaker's help it
      // is a joint build
      if (helped_ || together) out["action_type"] = "FREEBUILD";
    } else if (k > a) {
      if (!schematic_arg(type, b, a, k, e, dig_times, out)) return std::nullopt;
    } else if (type == "DIG" || (type == "BUILD" && k < e)) {
      // bare "dig", "build behind the house": nothing said of what
      if (type == "BUILD" && helped_) out["action_type"] = "FREEBUILD";
    } else {
      return std::nullopt;
    }
    if (k < e && !build_location(type, k, e, out)) return std::nullopt;
    return with_stop(std::move(out), stop);
  }

  // "create 3 pigs", "create a parrot on the ground 5 times": a mob is spawned, not built
  bool names_mobs(int a, int e) {
    int x = e;
    if (x - a >= 3 && t_[x - 1] == "times") {
      x -= 2;
      while (x > a && is_count_word(t_[x - 1])) --x;
    }
    if (x - a > 3 && seq(x - 3, x, {"on", "the", "ground"})) x -= 3;
    int head = split_location(a, x);
    return head == x && x > a && is_mob_end(x);
  }

  // "something you know / for me / with me / together / please": where the agent's choice ends
  // (-1 when a material follows, then `a` moves to it) and whether the build is a joint one.
  int agent_choice(int& a, int e, bool& together) {
    int chosen_end = -1;
    int j = a + 1;
    for (bool more = true; more;) {
      more = true;
      if (seq(j, e, {"you", "know"}) || seq(j, e, {"you", "like"}) || seq(j, e, {"you", "want"}) ||
          seq(j, e, {"for", "me"}))
        j += 2;
      else if (seq(j, e, {"with", "me"})) { j += 2; together = true; }
      else if (at(j, e, "together")) { ++j; together = true; }
      else if (at(j, e, "please")) ++j;
      else more = false;
    }
    if (j + 1 < e && attribute_start(j, e)) a = j;  // "something of stone": only the material is said
    else chosen_end = j;
    return chosen_end;
  }

  // COPY's object into out["reference_object"]; k may move past "where I am looking".
  bool copy_source(int a, int& k, int e, const json& dig_times, json& out) {
    if (k > a) {
      auto ref = reference(a, k, "COPY");
      if (!ref) return false;
      if (!dig_times.is_null()) {  // "copy that 3 times": three of it
        if (!ref->contains("filters") || (*ref)["filters"].contains("selector")) return false;
        (*ref)["filters"]["selector"] = {{"return_quantity", {{"random", dig_times}}}, {"same", "DISALLOWED"}};
      }
      out["reference_object"] = *ref;
    } else if (k == a && k < e && seq(k, e, {"where", "i", "am", "looking"})) {
      // "copy what I look at to here"
      int w = a + 4;
      out["reference_object"] = {{"filters", {{"selector", {{"location", {{"reference_object", special("SPEAKER_LOOK")}}}}}}}};
      k = w;
    } else {
      return false;
    }
    return true;
  }

  // The schematic of [a, k) into out["schematic"] (a tunnel or cave digs), with its count and
  // the direction its copies repeat in.
  bool schematic_arg(const std::string& type, int b, int a, int k, int e, const json& dig_times, json& out) {
    // "5 cubes in a row", "5 cubes next to each other": copies side by side
    int ke = k;
    std::string repeat;
    if (ke - a > 3 && seq(ke - 3, ke, {"in", "a", "row"})) { repeat = "RIGHT"; ke -= 3; }
    else if (ke - a > 4 && seq(ke - 4, ke, {"next", "to", "each", "other"})) { repeat = "RIGHT"; ke -= 4; }
    bool holey = false;  // "build a tunnel 3 wide" digs
    for (int x = a; x < ke && type == "BUILD"; ++x) holey = holey || kHoles.count(t_[x]) > 0;
    if (holey) out["action_type"] = "DIG";
    auto sch = noun_phrase(a, ke, (type == "DIG" || holey) ? Kind::kDig : Kind::kSchematic);
    if (holey && type == "BUILD" && sch && sch->dump().find("has_block_type") != std::string::npos) {
      holey = false;  // "a sponge cave" is built of sponge, not dug
      out["action_type"] = "BUILD";
      sch = noun_phrase(a, ke, Kind::kSchematic);
    }
    if (!sch) return false;
    if (!dig_times.is_null()) {
      if (sch->contains("selector")) return false;
      (*sch)["selector"] = {{"return_quantity", {{"random", dig_times}}}, {"same", "ALLOWED"}};
    }
    out["schematic"] = {{"filters", *sch}};
    const bool counted = sch->contains("selector");
    // the verb says where counted copies go: "stack"/"put up" upwards, "place"/"put" a row
    // of plain shapes (droidlet's templates)
    if (repeat.empty() && counted && type == "BUILD") {
      if (t_[b] == "stack" || seq(b, e, {"put", "up"})) repeat = "UP";
      else if ((t_[b] == "place" || t_[b] == "put") && bare_shape(*sch)) repeat = "RIGHT";
    }
    if (!repeat.empty()) out["schematic"]["repeat"] = {{"repeat_dir", repeat}};
    return true;
  }

  // Where [k, e) puts a build, copy or dig into out["location"].
  bool build_location(const std::string& type, int k, int e, json& out) {
    auto loc = location(k, e, type == "COPY" ? "COPY" : type);
    if (!loc) return false;
    // "build cubes around the tree": many copies surround it
    if (out.contains("schematic") && out["action_type"] == "BUILD" && loc->value("relative_direction", "") == "AROUND" &&
        !out["schematic"].contains("repeat") && plural_schematic(out["schematic"]["filters"])) {
      loc->erase("relative_direction");
      json& sf = out["schematic"]["filters"];
      if (!sf.contains("selector")) sf["selector"]["return_quantity"] = "ALL";
      out["schematic"]["repeat"] = {{"repeat_dir", "AROUND"}};
    }
    out["location"] = *loc;
    return true;
  }

  // GET's receiver: "get me the ball", "bring the ball to me", "bring the mug to Ann"; a and x
  // move off the words that named it. Null when none is named.
  json take_receiver(int& a, int& x, int e) {
    json receiver;
    if (at(a, e, "me") && a + 1 < e) { receiver = {{"reference_object", special("SPEAKER")}}; ++a; }
    else if (x - 2 > a && t_[x - 2] == "to" && t_[x - 1] == "me") { receiver = {{"reference_object", special("SPEAKER")}}; x -= 2; }
    else if (x - 2 > a && t_[x - 2] == "for" && t_[x - 1] == "me") { x -= 2; }
    else {
      // "bring the mug to Ann": the last "to" names who receives it
      for (int k = x - 2; k > a; --k)
        if (t_[k] == "to" && !cue_at(k, x)->direction && !in(k - 1, x, {"next", "close", "up", "down"})) {
          auto who = reference(k + 1, x, "GET");
          if (who && k + 1 < x) {
            receiver = {{"reference_object", *who}};
            x = k;
          }
          break;
        }
    }
    return receiver;
  }

  // DESTROY's whole-sentence readings: "destroy", "destroy everything", "destroy what you built".
  std::optional<json> destroy_special(int a, int x) {
    if (a == x) return json{{"action_type", "DESTROY"}};
    if (a + 1 == x && in(a, x, {"anything", "something"})) return json{{"action_type", "DESTROY"}};
    if (at(a, x, "everything")) {
      // "destroy everything (around) (until I tell you to stop)": all there is
      int y = a + 1;
      if (at(y, x, "around")) ++y;
      if (seq(y, x, {"until", "i", "tell", "you", "to", "stop"}) || seq(y, x, {"until", "i", "ask", "you", "to", "stop"})) y += 6;
      if (y == x) return json{{"action_type", "DESTROY"}, {"reference_object", {{"filters", {{"selector", {{"return_quantity", "ALL"}}}}}}}};
    }
    if (seq(a, x, {"what", "you", "built"}) || seq(a, x, {"what", "you", "made"}) ||
        seq(a, x, {"what", "you", "constructed"}) || seq(a, x, {"what", "you", "just", "built"}))
      return json{{"action_type", "DESTROY"}, {"reference_object", {{"filters", {{"contains_coreference", "yes"}}}}}};
    return std::nullopt;
  }

  // DESTROY, FREEBUILD, SCOUT, GET: an action on one reference object (GET may name a receiver).
  std::optional<json> object_body(const std::string& type, int b, int a, int e, const json& stop) {
    int x = e;
    json receiver;
    if (type == "GET") receiver = take_receiver(a, x, e);
    if (type == "FREEBUILD" && at(a, e, "building")) ++a;
    if (type == "SCOUT" && t_[b] == "find") {
      // "find (me) the spider": a mob is found by going to it; anything else is searched for
      const int s = at(a, e, "me") && a + 1 < e ? a + 1 : a;
      int n = s;
      if (in(n, e, {"the", "a", "an"})) ++n;
      if (n < e && is_mob_end(e) && (n + 1 == e || (n + 2 == e && kMobPairs.count({t_[n], t_[n + 1]}) > 0))) {
        auto mob = reference(s, e, "MOVE");
        if (!mob) return std::nullopt;
        return json{{"action_type", "MOVE"}, {"location", {{"reference_object", *mob}}}};
      }
    }
    if (type == "DESTROY")
      if (auto whole = destroy_special(a, x)) return whole;
    auto ref = reference(a, x, type);
    if (!ref) return std::nullopt;
    if (type == "DESTROY") ref = looked_at(*ref);
    json out = {{"action_type", type}, {"reference_object", *ref}};
    if (!receiver.is_null()) out["receiver"] = receiver;
    return with_stop(std::move(out), stop);
  }

  // FILL: the hole to fill (a reference, or none) and what with ("fill that with sand").
  std::optional<json> fill_body(int a, int e, const json& stop) {
    int x = e;
    int with = -1;
    for (int k = a; k < e; ++k)
      if (t_[k] == "with" || t_[k] == "using") { with = k; break; }
    json schematic;
    if (with >= 0) {
      if (with + 1 >= e) return std::nullopt;
      int s = with + 1;
      if (at(s, e, "some")) ++s;
      if (s >= e) return std::nullopt;
      schematic = {{"filters", {{"triples", json::array({triple("has_block_type", s, e - 1)})}}}};
      x = with;
    }
    if (x - a >= 2 && t_[x - 1] == "up") --x;  // "cover the hole up"
    if (x == a && schematic.is_null()) return json{{"action_type", "FILL"}};  // bare "fill"
    if (x == a) return json{{"action_type", "FILL"}, {"schematic", schematic}};  // "fill with sand"
    auto ref = reference(a, x, "FILL");
    if (!ref) return std::nullopt;
    ref = looked_at(*ref);
    json out = {{"action_type", "FILL"}, {"reference_object", *ref}};
    if (!schematic.is_null()) out["schematic"] = schematic;
    return with_stop(std::move(out), stop);
  }

  // "remove where I am looking": whatever is at the spot the speaker looks at
  static json looked_at(const json& ref) {
    if (ref.value("special_reference", json()) != fixed("SPEAKER_LOOK")) return ref;
    return {{"filters", {{"selector", {{"location", {{"reference_object", special("SPEAKER_LOOK")}}}}}}}};
  }

  std::optional<json> spawn(int a, int e) {
    if (e - a > 3 && seq(e - 3, e, {"on", "the", "ground"})) e -= 3;
    json count;
    if (e - a >= 3 && t_[e - 1] == "times") {
      int k = e - 2;
      while (k > a && is_count_word(t_[k - 1])) --k;
      if (is_count_word(t_[k]) && k > a) {
        count = sp(k, e - 2);
        e = k;
      }
    }
    auto f = noun_phrase(a, e, Kind::kMob);
    if (!f) return std::nullopt;
    if (!count.is_null()) {
      if ((*f).contains("selector")) return std::nullopt;
      (*f)["selector"] = {{"return_quantity", {{"random", count}}}, {"same", "DISALLOWED"}};
    }
    return json{{"action_type", "SPAWN"}, {"reference_object", {{"filters", *f}}}};
  }

  std::optional<json> turn(int a, int e) {
    int s = a;
    if (at(s, e, "to") && s + 1 < e && (t_[s + 1] == "the" || t_[s + 1] == "your")) s += 2;
    int sign = 0;
    if (at(s, e, "left")) sign = 1;
    else if (at(s, e, "right")) sign = -1;
    else if (at(s, e, "around")) {
      if (s + 1 == e) return json{{"action_type", "DANCE"}, {"dance_type", {{"body_turn", {{"relative_yaw", fixed("180")}}}}}};
      return std::nullopt;
    } else {
      return std::nullopt;
    }
    ++s;
    std::string angle = "90";
    if (s < e) {
      static const std::set<std::string> kAngles = {"45", "90", "135", "180", "360"};
      if (!kAngles.count(t_[s])) return std::nullopt;
      angle = t_[s];
      ++s;
      if (at(s, e, "degrees") || at(s, e, "degree")) ++s;
      if (s != e) return std::nullopt;
    }
    std::string yaw = sign > 0 ? angle : "-" + angle;
    return json{{"action_type", "DANCE"}, {"dance_type", {{"body_turn", {{"relative_yaw", fixed(yaw)}}}}}};
  }

  std::optional<json> look_point(const std::string& type, int a, int e) {
    if (type == "LOOK" && a < e && a + 1 == e) {
      static const std::unordered_map<std::string, std::pair<const char*, const char*>> kDir = {
          {"left", {"relative_yaw", "90"}}, {"right", {"relative_yaw", "-90"}},
          {"up", {"relative_pitch", "90"}}, {"down", {"relative_pitch", "-90"}}};
      auto it = kDir.find(t_[a]);
      if (it != kDir.end())
        return json{{"action_type", "DANCE"},
                    {"dance_type", {{"look_turn", {{it->second.first, fixed(it->second.second)}}}}}};
    }
    if (at(a, e, "at") || at(a, e, "to") || at(a, e, "towards")) {
      auto loc = location(a, e, "DANCE");
      if (!loc) return std::nullopt;
      const char* key = type == "POINT" ? "point" : "look_turn";
      return json{{"action_type", "DANCE"}, {"dance_type", {{key, {{"location", *loc}}}}}};
    }
    return std::nullopt;
  }

  // ---- locations and references ------------------------------------------------------------
  // Index where a location phrase starts in [a, e) (e when none); never at a itself unless the
  // whole range is a location.
  int split_location(int a, int e) const {
    if (a >= e) return e;
    // "dig in front of X", "dig 5 steps behind X", "dig a bit left of X": no schematic at all
    {
      int s = a;
      if (seq(s, e, {"a", "little", "bit"})) s += 3;
      else if (seq(s, e, {"a", "little"}) || seq(s, e, {"a", "bit"})) s += 2;
      else if ((is_count_word(t_[s]) || t_[s] == "few") && s + 1 < e) {
        int k = s;
        while (k + 1 < e && is_count_word(t_[k + 1])) ++k;
        if (k + 1 < e && kUnits.count(t_[k + 1])) s = k + 2;
      }
      const Cue* c = s < e ? cue_at(s, e) : nullptr;
      const bool weak = s == a && c && c->words.size() == 1 && in(s, e, {"up", "down", "in", "on", "by", "left", "right"});
      const bool compound = in(s, e, {"under", "below"}) && in(s + 1, e, {"ground", "grass", "water"});  // "under ground"
      if (c && c->direction && !weak && !compound && !seq(s, e, {"in", "a", "row"})) return a;
      // "dig at location 5 6 7"
      if (s == a && in(a, e, {"at", "to"}) && a + 1 < e && (is_coordinate_word(t_[a + 1]) || coordinates(a + 1, e))) return a;
    }
    for (int k = a; k < e; ++k) {
      if (seq(k, e, {"where", "i"})) return k;
      if (in(k, e, {"here", "there"}) && (k + 1 == e)) return k;
      // "5 steps behind X" (a distance needs a direction here: "build 5 squares" is a count)
      if (k > a && (is_count_word(t_[k]) || t_[k] == "few") && k + 2 < e && kUnits.count(t_[k + 1]) &&
          cue_at(k + 2, e)) {
        int s = k;  // "eighty two steps": the distance starts at its first number word
        while (s - 1 > a && is_count_word(t_[s - 1]) && !is_int(t_[s - 1]) && !is_int(t_[k])) --s;
        return s;
      }
      if (seq(k, e, {"where", "you"})) return k;
      if (k > a && (seq(k, e, {"a", "little"}) || seq(k, e, {"a", "bit"})) && k + 2 < e && cue_at(k + 2, e)) return k;
      // "6 by 25": "by" between numbers is a dimension, not "near"
      if (t_[k] == "by" && k > a && is_int(t_[k - 1]) && k + 1 < e && is_int(t_[k + 1])) continue;
      if (k > a && cue_at(k, e)) {
        // "made of", "in a row" are schematic words, not locations
        if (seq(k, e, {"in", "a", "row"})) continue;
        if (seq(k, e, {"next", "to", "each", "other"})) { k += 3; continue; }
        return k;
      }
    }
    return e;
  }
  const Cue* cue_at(int k, int e) const {
    for (const auto& c : cues())
      if (seq(k, e, c.words)) return &c;
    return nullptr;
  }

  std::optional<json> location(int a, int e, const std::string& action) {
    if (a >= e) return std::nullopt;
    if (in(a, e, {"over"}) && a + 1 < e && in(a + 1, e, {"here", "there"}) && a + 2 == e) ++a;
    if (a + 1 == e && (t_[a] == "here" || t_[a] == "there")) {
      return json{{"contains_coreference", "yes"}};
    }
    if (seq(a, e, {"to", "here"}) && a + 2 == e && action == "COPY") return json{{"reference_object", special("AGENT")}};
    if (seq(a, e, {"to", "here"}) && a + 2 == e) return json{{"contains_coreference", "yes"}};
    // N steps DIRECTION [of X]
    json loc = json::object();
    int s = a;
    if (seq(s, e, {"a", "little", "bit"})) s += 3;
    else if (seq(s, e, {"a", "little"}) || seq(s, e, {"a", "bit"})) s += 2;
    else if (at(s, e, "slightly")) s += 1;
    if (s >= e) return std::nullopt;
    if (is_count_word(t_[s]) || at(s, e, "few") || at(s, e, "several")) {
      int k = s;
      while (k + 1 < e && is_count_word(t_[k + 1])) ++k;
      if (k + 1 < e && kUnits.count(t_[k + 1])) {
        loc["steps"] = sp(s, k);
        loc["has_measure"] = sp(k + 1, k + 1);
        s = k + 2;
        if (t_[k + 1] == "steps" || t_[k + 1] == "step") loc.erase("has_measure");
      }
    }
    const Cue* c = cue_at(s, e);
    if (!c) {
      if (loc.contains("steps")) {
        if (s == e) return loc;  // "move 17 steps"
        return std::nullopt;
      }
      auto ref = reference(s, e, action);
      if (!ref) return std::nullopt;
      return json{{"reference_object", *ref}};
    }
    int r = s + static_cast<int>(c->words.size());
    std::string dir = c->direction ? c->direction : "";
    // "left 3 meters"
    if (!dir.empty() && r < e && (is_count_word(t_[r]) || t_[r] == "few") && r + 1 < e && kUnits.count(t_[r + 1]) &&
        !loc.contains("steps")) {
      loc["steps"] = sp(r, r);
      if (t_[r + 1] != "steps" && t_[r + 1] != "step") loc["has_measure"] = sp(r + 1, r + 1);
      r += 2;
    }
    // "go left 3": a number that ends the phrase after a direction is a distance, not a thing
    // called "3".
    static const Words kAxes = {"LEFT", "RIGHT", "FRONT", "BACK", "UP", "DOWN"};
    if (kAxes.count(dir) && r + 1 == e && is_count_word(t_[r]) && !loc.contains("steps")) {
      loc["steps"] = sp(r, r);
      ++r;
    }
    if (!dir.empty()) loc["relative_direction"] = dir;
    if (!dir.empty() && r + 1 == e && t_[r] == "the") ++r;  // "move over the": the landmark was left out
    bool my = c->words.size() >= 2 && c->words[c->words.size() - 2] == "my";
    bool your = c->words.size() >= 2 && c->words[c->words.size() - 2] == "your";
    if (r >= e) {
      if (dir.empty()) return std::nullopt;
      if (c->words.size() == 1 && (c->words[0] == "on" || c->words[0] == "in" || c->words[0] == "by")) return std::nullopt;
      loc["reference_object"] = special(my ? "SPEAKER" : "AGENT");
      (void)your;
      return loc;
    }
    if (at(r, e, "of") || at(r, e, "from")) ++r;
    if (dir == "BETWEEN") {
      for (int k = r + 1; k < e; ++k) {
        if (t_[k] == "and") {
          auto r1 = reference(r, k, action);
          auto r2 = reference(k + 1, e, action);
          if (!r1 || !r2) return std::nullopt;
          loc["reference_object_1"] = *r1;
          loc["reference_object_2"] = *r2;
          return loc;
        }
      }
    }
    if (r + 1 == e && (t_[r] == "here" || t_[r] == "there")) {
      loc["contains_coreference"] = "yes";
      return loc;
    }
    auto ref = reference(r, e, action);
    if (!ref) return std::nullopt;
    loc["reference_object"] = *ref;
    return loc;
  }

  static bool is_coordinate_word(const std::string& w) {
    static const Words k = {"location", "position", "coordinates", "loc", "location:", "position:", "coordinates:",
                            "loc:", "coordinate", "coordinate:"};
    return k.count(w) > 0;
  }
  bool coordinates(int a, int e) const {
    std::vector<int> nums;
    for (int k = a; k < e; ++k) {
      if (is_int(t_[k])) nums.push_back(k);
      else if (t_[k] != "," && t_[k] != "(" && t_[k] != ")" && t_[k] != "[" && t_[k] != "]") return false;
    }
    return nums.size() == 3;
  }

  std::optional<json> reference(int a, int e, const std::string& action) {
    if (a >= e) return std::nullopt;
    if (a + 1 == e && (t_[a] == "me" || t_[a] == "us")) return special("SPEAKER");
    if (a + 1 == e && (t_[a] == "you" || t_[a] == "yourself")) return special("AGENT");
    if (seq(a, e, {"where", "i", "am", "looking"}) || seq(a, e, {"where", "i", "'m", "looking"}) ||
        seq(a, e, {"where", "i", "am", "pointing"}) || seq(a, e, {"where", "i", "'m", "pointing"}))
      if (a + 4 == e) return special("SPEAKER_LOOK");
    if (a + 3 == e && (seq(a, e, {"where", "you", "are"}))) return special("AGENT");
    if (a + 4 == e && (seq(a, e, {"where", "you", "are", "standing"}))) return special("AGENT");
    if (a + 4 == e && (seq(a, e, {"where", "i", "am", "standing"}))) return special("SPEAKER");
    if (a + 3 == e && (seq(a, e, {"where", "i", "am"}) || seq(a, e, {"where", "i", "'m"}))) return special("SPEAKER");
    if (is_coordinate_word(t_[a]) && a + 1 < e) {
      ++a;
      if (at(a, e, ":")) ++a;
    }
    if (at(a, e, "the") && at(a + 1, e, "where")) ++a;
    if (at(a, e, "the") && coordinates(a + 1, e)) ++a;  // "over the 20 -27 88"
    if (at(a, e, "where") && e - a >= 3 && t_[e - 1] == "is" && !kChatWords.count(t_[a + 1])) {
      auto f = ref_filters(a + 1, e - 1);  // "where the chicken is"
      if (!f) return std::nullopt;
      return json{{"filters", *f}};
    }
    if (coordinates(a, e)) {
      int s = a, x = e - 1;
      while (!is_int(t_[s])) ++s;
      while (!is_int(t_[x])) --x;
      return json{{"special_reference", {{"coordinates_span", sp(s, x)}}}};
    }
    auto f = ref_filters(a, e, action);
    if (!f) return std::nullopt;
    return json{{"filters", *f}};
  }

  // Filters of a reference phrase, with a trailing location as selector location.
  std::optional<json> ref_filters(int a, int e, const std::string& action = "") {
    // "the thing closest to me", "the chair nearest the door": the first by distance from a source
    for (int i = a + 1; i + 1 < e; ++i) {
      if (!in(i, e, {"closest", "nearest"})) continue;
      const int src = at(i + 1, e, "to") ? i + 2 : i + 1;
      if (src >= e) break;
      auto f = noun_phrase(a, i, Kind::kRef, action);
      auto from = reference(src, e, "");
      if (!f || f->contains("selector") || !from) return std::nullopt;
      json source = {{"reference_object", *from}};
      (*f)["selector"]["return_quantity"] = {
          {"argval", {{"ordinal", fixed("FIRST")}, {"polarity", "MIN"},
                      {"quantity", {{"attribute", {{"linear_extent", {{"source", source}}}}}}}}}};
      return f;
    }
    int k = e;
    for (int i = a + 1; i < e; ++i) {
      if (in(i, e, {"at", "to"}) && i + 1 < e && (is_coordinate_word(t_[i + 1]) || coordinates(i + 1, e))) { k = i; break; }
      if ((is_count_word(t_[i]) || t_[i] == "few") && i + 2 < e && kUnits.count(t_[i + 1]) && cue_at(i + 2, e)) {
        k = i;  // "the cave 5 steps behind X", "4 caves twenty two steps left of X"
        while (k - 1 > a && is_count_word(t_[k - 1]) && !is_int(t_[k - 1]) && !is_int(t_[i])) --k;
        break;
      }
      if (cue_at(i, e) && !seq(i, e, {"in", "a", "row"})) {
        const Cue* c = cue_at(i, e);
        if (c->direction == nullptr && !(t_[i] == "to" || t_[i] == "at")) continue;
        if (!c->direction) continue;
        k = i;
        break;
      }
      if (seq(i, e, {"over", "there"}) || (t_[i] == "there" && i + 1 == e)) { k = i; break; }
      if (seq(i, e, {"where", "i"}) || seq(i, e, {"where", "you"})) { k = i; break; }  // "the hole where I am"
      if ((seq(i, e, {"a", "little"}) || seq(i, e, {"a", "bit"})) && i + 2 < e && cue_at(i + 2, e) && cue_at(i + 2, e)->direction) {
        k = i;
        break;
      }
      if (seq(i, e, {"at", "coordinates"}) || seq(i, e, {"at", "location"}) || seq(i, e, {"at", "loc"}) ||
          (in(i, e, {"at", "to"}) && coordinates(i + 1, e))) { k = i; break; }
      if (seq(i, e, {"over", "here"}) || (t_[i] == "here" && i + 1 == e)) { k = i; break; }
    }
    auto f = noun_phrase(a, k, action == "SPAWN" ? Kind::kMob : Kind::kRef, action);
    if (!f) return std::nullopt;
    if (k < e) {
      auto loc = location(k, e, action);
      if (!loc) return std::nullopt;
      (*f)["selector"]["location"] = *loc;
    }
    return f;
  }

  enum class Kind { kRef, kSchematic, kDig, kMob };
  // droidlet's data: counted schematics may repeat ("build 3 cubes"), counted reference objects
  // and spawned mobs are distinct ones ("spawn 3 pigs" is three pigs, DISALLOWED).
  static const char* counted_same(Kind k) { return k == Kind::kSchematic || k == Kind::kDig ? "ALLOWED" : "DISALLOWED"; }

  // A noun phrase → FILTERS (triples, selector, contains_coreference).
  std::optional<json> noun_phrase(int a, int e, Kind kind, const std::string& action = "") {
    if (a >= e) return std::nullopt;
    json f = json::object();
    json triples = json::array();
    int i = a;
    bool coref = false;
    // "the all the cows", "the each glass", "the five blazes": a stray article before a quantity
    if (at(i, e, "the") && i + 2 < e && (in(i + 1, e, {"all", "every", "each"}) || is_count_word(t_[i + 1]) ||
                                          in(i + 1, e, kVagueCounts)))
      ++i;
    // quantity
    auto set_all = [&] { f["selector"]["return_quantity"] = "ALL"; };
    auto set_count = [&](int s, int x) {
      f["selector"]["return_quantity"] = {{"random", sp(s, x)}};
      f["selector"]["same"] = counted_same(kind);
    };
    if (at(i, e, "everything") && i + 1 == e && kind == Kind::kRef) {  // "tag everything as teal"
      set_all();
      return f;
    }
    if (seq(i, e, {"all", "of", "the"}) || seq(i, e, {"each", "of", "the"}) || seq(i, e, {"every", "one", "of", "the"})) {
      set_all();
      i += t_[i] == "every" ? 4 : 3;
    } else if (seq(i, e, {"all", "the"})) {
      set_all();
      i += 2;
    } else if (in(i, e, {"all", "every", "each"})) {
      set_all();
      ++i;
      if (seq(i, e, {"of", "those"}) || seq(i, e, {"of", "these"}) || seq(i, e, {"of", "them"})) { coref = true; i += 2; }
    } else if (seq(i, e, {"a", "few"}) || seq(i, e, {"a", "couple", "of"})) {
      int n = t_[i + 1] == "few" ? 2 : 3;
      set_count(i, i + 1);
      i += n;
    } else if (in(i, e, kVagueCounts) && i + 1 < e) {
      set_count(i, i);
      ++i;
    } else if (is_count_word(t_[i]) && !(t_[i] == "one" && i + 1 == e) && i + 1 < e &&
               !(i + 2 < e && (t_[i + 1] == "x" || t_[i + 1] == "by"))) {
      int s = i;
      // "four 14 caves": a count is words or digits, the switch starts a size
      while (i + 1 < e && is_count_word(t_[i + 1]) && is_int(t_[i + 1]) == is_int(t_[s]) &&
             !(kind == Kind::kDig && is_int(t_[s])) &&  // "dig 14 8 holes": 14 holes 8 long
             !(i + 2 < e && (t_[i + 2] == "x" || t_[i + 2] == "by")))
        ++i;
      set_count(s, i);
      ++i;
    } else if (in(i, e, {"the", "a", "an", "my", "your", "any"})) {
      ++i;
    }
    if (i + 2 == e && is_count_word(t_[i]) && in(i + 1, e, {"of"}) ) return std::nullopt;
    if (i + 3 == e && (is_count_word(t_[i]) || in(i, e, kVagueCounts)) && t_[i + 1] == "of" && in(i + 2, e, kDemonstratives)) {
      // "88 of those"
      f["selector"]["return_quantity"] = {{"random", sp(i, i)}};
      f["selector"]["same"] = "DISALLOWED";
      f["contains_coreference"] = "yes";
      return f;
    }
    if (seq(i, e, {"of", "that"}) || seq(i, e, {"of", "those"}) || seq(i, e, {"of", "these"}) || seq(i, e, {"of", "this"})) {
      coref = true;  // "each of that"
      i += 2;
    }
    int pointed = -1;  // "that" / "this": the speaker points at one thing
    if (in(i, e, kDemonstratives)) {
      coref = true;
      if (t_[i] == "that" || t_[i] == "this") pointed = i;
      ++i;
      if (i + 1 == e && is_count_word(t_[i])) {  // "these 76"
        f["selector"]["return_quantity"] = {{"random", sp(i, i)}};
        f["selector"]["same"] = counted_same(kind);
        ++i;
      }
      if (seq(i, e, {"a", "few"}) && i + 2 < e) {  // "those a few tunnels"
        set_count(i, i + 1);
        i += 2;
      } else if (i < e && (is_count_word(t_[i]) || kVagueCounts.count(t_[i])) && i + 1 <= e &&
          (i + 1 < e || kVagueCounts.count(t_[i]))) {  // "these 40 structures", "these few"
        int s = i;
        while (i + 1 < e && is_count_word(t_[i + 1])) ++i;
        set_count(s, i);
        ++i;
      }
    } else if (in(i, e, {"the", "a", "an"})) {
      ++i;
    }
    while (at(i, e, "the") && i + 1 < e) ++i;  // "the the purple sail"
    // dimensions "3 x 3 (x 3)", "5 by 5"
    std::vector<int> dims;
    int j = i;
    while (j < e && is_int(t_[j])) {
      dims.push_back(j);
      if (j + 2 < e && (t_[j + 1] == "x" || t_[j + 1] == "by") && is_int(t_[j + 2])) j += 2;
      else { ++j; break; }
    }
    if (dims.size() >= 2 || (dims.size() == 1 && kind == Kind::kDig)) {  // "dig a 12": its length
      // droidlet: a hole's numbers are its length, width and depth; anything else built has
      // one has_size covering "5 x 3" (the interpreter splits it)
      static const char* kDigDims[] = {"has_length", "has_width", "has_depth"};
      if (kind == Kind::kDig) {
        for (std::size_t d = 0; d < dims.size() && d < 3; ++d) triples.push_back(triple(kDigDims[d], dims[d], dims[d]));
      } else {
        triples.push_back(triple("has_size", dims.front(), dims.back()));
      }
      i = j;
    }
    // modifiers and head
    std::vector<std::pair<int, int>> unknown_runs;
    int run_start = -1;
    auto close_run = [&](int x) {
      if (run_start >= 0) unknown_runs.emplace_back(run_start, x - 1);
      run_start = -1;
    };
    int material_from = -1;
    for (; i < e; ++i) {
      const std::string& w = t_[i];
      if (!std::isalpha(static_cast<unsigned char>(w[0])) && w != "'s" && !is_int(w)) return std::nullopt;
      if (kChatWords.count(w)) return std::nullopt;
      if ((kind == Kind::kDig || kind == Kind::kSchematic) && is_count_word(w) && i + 2 < e && kUnits.count(t_[i + 1])) {
        // "five squares wide and eight squares long"
        static const std::unordered_map<std::string, std::string> kDimWords = {
            {"deep", "has_depth"}, {"wide", "has_width"}, {"long", "has_length"}, {"tall", "has_height"}, {"high", "has_height"}};
        auto d = kDimWords.find(t_[i + 2]);
        if (d != kDimWords.end()) {
          close_run(i);
          triples.push_back(triple(d->second, i, i));
          i += 2;
          if (i + 1 < e && t_[i + 1] == "and") ++i;
          continue;
        }
      }
      const bool schematic = kind == Kind::kSchematic || kind == Kind::kDig;
      if (!schematic && (w == "made" || w == "out") && i + 1 < e && t_[i + 1] == "of" && i + 2 < e) {
        close_run(i);
        material_from = i + 2;
        break;
      }
      if (schematic && attribute_start(i, e) && i + 1 < e) {
        // "with radius 4", "of size 3 by 5", "using stone", "out of dark oak wood"
        const int s = i + ((w == "made" || w == "out") ? 2 : 1);
        if (s >= e) return std::nullopt;
        close_run(i);
        if (kind == Kind::kDig && (w == "with" || w == "of") && in(s, e, {"size", "dimension", "dimensions"})) {
          // "a tunnel of size (a) 6 by 21": a hole's numbers are its length, width and depth
          int v = s + 1;
          if (at(v, e, "a")) ++v;
          std::vector<int> nums;
          while (v < e && is_int(t_[v]) && nums.size() < 3) {
            nums.push_back(v);
            if (v + 2 < e && (t_[v + 1] == "by" || t_[v + 1] == "x") && is_int(t_[v + 2])) v += 2;
            else break;
          }
          if (!nums.empty()) {
            static const char* kDigDims[] = {"has_length", "has_width", "has_depth"};
            for (std::size_t d = 0; d < nums.size(); ++d) triples.push_back(triple(kDigDims[d], nums[d], nums[d]));
            i = nums.back();
            continue;
          }
        }
        auto at_attr = kSchematicAttrs.find(t_[s]);
        if ((w == "with" || w == "of") && at_attr != kSchematicAttrs.end() && s + 1 < e) {
          int v = s + 1, x = v;
          if (is_int(t_[v])) {
            // numbers, "by"/"x" between them; a number followed by a unit is a distance, not ours
            while (x + 2 < e && (t_[x + 1] == "by" || t_[x + 1] == "x") && is_int(t_[x + 2])) x += 2;
            while (x + 1 < e && is_int(t_[x + 1]) && !(x + 2 < e && kUnits.count(t_[x + 2]))) ++x;
          } else {
            while (x + 1 < e && !attribute_start(x + 1, e)) ++x;
          }
          triples.push_back(triple(at_attr->second, v, x));
          i = x;
          continue;
        }
        int x = s;
        while (x + 1 < e && !attribute_start(x + 1, e)) ++x;
        triples.push_back(triple("has_block_type", s, x));
        i = x;
        continue;
      }
      if ((kind == Kind::kSchematic) && w == "of" && i + 1 < e && run_start < 0 && unknown_runs.empty() && triples.empty()) {
        return std::nullopt;
      }
      if (i + 1 < e && kCompoundNames.count({w, dsl::lemmatize(t_[i + 1])})) {  // one name, two words
        if (run_start < 0) run_start = i;
        ++i;
        continue;
      }
      if (kIntensifiers.count(w) && i + 1 < e && (kSizes.count(t_[i + 1]) || kColours.count(t_[i + 1]))) {
        close_run(i);
        int s = i;
        while (i + 1 < e && kIntensifiers.count(t_[i + 1])) ++i;
        ++i;
        triples.push_back(triple(kColours.count(t_[i]) ? "has_colour" : "has_size", s, i));
        continue;
      }
      if (kSizes.count(w) && i + 1 < e) {
        close_run(i);
        const int x = (t_[i + 1] == "sized" && i + 2 < e) ? i + 1 : i;  // "medium sized"
        triples.push_back(triple("has_size", i, x));
        i = x;
        continue;
      }
      if (w == "red" && i + 2 < e && in(i + 1, e, {"sand", "sandstone", "mushroom"})) {  // blocks named by a colour
        close_run(i);
        triples.push_back(triple("has_block_type", i, i + 1));
        ++i;
        continue;
      }
      if (kColours.count(w) && i + 1 < e) {
        close_run(i);
        triples.push_back(triple("has_colour", i, i));
        continue;
      }
      const bool starter = kBlockStarters.count(w) && i + 2 < e && (kBlockWords.count(t_[i + 1]) || kMaterials.count(t_[i + 1]));
      if ((kMaterials.count(w) || starter) && i + 1 < e && kind != Kind::kMob && run_start < 0) {
        // "lapis lazuli block ridges", "dark oak wood plank fortress": the block type runs on
        // while its words do, leaving the last word as the name
        close_run(i);
        int x = i;
        while (x + 2 < e && kBlockWords.count(t_[x + 1])) ++x;
        triples.push_back(triple("has_block_type", i, x));
        i = x;
        continue;
      }
      if (run_start < 0) run_start = i;
    }
    close_run(i);
    if (material_from >= 0) triples.push_back(triple("has_block_type", material_from, e - 1));
    // last run is the head name unless generic; earlier runs are tags
    for (std::size_t r = 0; r < unknown_runs.size(); ++r) {
      auto [s, x] = unknown_runs[r];
      bool last = r + 1 == unknown_runs.size();
      if (last) {
        // a block is a shape one can build; "thing", "structure" only describe
        const bool shape = kind == Kind::kSchematic && (t_[x] == "block" || t_[x] == "blocks");
        if (kGeneric.count(t_[x]) && !shape) {
          if (x > s) triples.push_back(triple("has_tag", s, x - 1));
          continue;
        }
        // "fill that hole": the pointing says which (the scenarios' form); "these 5 holes" are named
        if (action == "FILL" && coref && t_[x] == "hole" && s == x && !f.contains("selector")) continue;
        triples.push_back(triple("has_name", s, x));
      } else {
        triples.push_back(triple("has_tag", s, x));
      }
    }
    if (!triples.empty()) f["triples"] = triples;
    // "tag that goat as calm", "follow that goat": droidlet's templates resolve a pointed-at
    // mob by where the speaker looks, not by coreference with the conversation
    if (look_mobs_ && coref && pointed >= 0 && kind == Kind::kRef && !f.contains("selector") && triples.size() == 1 &&
        triples[0]["pred_text"] == "has_name" && triples[0]["obj_text"][1][0] == pointed + 1 &&
        is_mob_end(triples[0]["obj_text"][1][1].get<int>() + 1)) {
      f["selector"]["location"] = {{"reference_object", special("SPEAKER_LOOK")}};
      coref = false;
    }
    if (coref) f["contains_coreference"] = "yes";
    if (f.empty()) {
      // "the thing": a reference with no constraint, but only when a generic noun was said
      if (kind == Kind::kRef && !unknown_runs.empty() && kGeneric.count(t_[unknown_runs.back().second])) return f;
      return std::nullopt;
    }
    if (kind == Kind::kMob && !f.contains("triples")) return std::nullopt;
    if ((kind == Kind::kSchematic || kind == Kind::kDig) && !f.contains("triples")) return std::nullopt;
    return f;
  }
};

class GrammarParser final : public SemanticParser {
 protected:
  json on_parse(const ParseRequest& request) override {
    return detail::grammar_parse_dialogue(detail::chat_tokens(request.text), request.history, &lexicon_);
  }

 private:
  detail::Lexicon lexicon_;
};

// "the red one" after "destroy the cube": the answer narrows the earlier description (its
// triples join, its location is added, the earlier count, output and memory type stay).
json narrow(json merged, const json& answer, bool same_ones) {
  // a new description replaces the pointing ("this cube" / "the red ones", "the cube behind
  // the cow"); "the one(s) behind the cow" only says which of the pointed-at ones
  if (answer.contains("triples") || !same_ones) merged.erase("contains_coreference");
  if (answer.contains("triples")) {
    json tr = merged.value("triples", json::array());
    for (const auto& t : answer["triples"])
      if (std::find(tr.begin(), tr.end(), t) == tr.end()) tr.push_back(t);
    merged["triples"] = tr;
  }
  if (answer.contains("selector"))
    for (auto it = answer["selector"].begin(); it != answer["selector"].end(); ++it)
      if (it.key() == "location" || !merged.value("selector", json::object()).contains("return_quantity"))
        merged["selector"][it.key()] = it.value();
  if (answer.contains("contains_coreference") && !merged.contains("triples")) merged["contains_coreference"] = "yes";
  return merged;
}

// Moves every span of `v` to sentence `index` (the turn it came from).
void shift_sentence(json& v, int index) {
  if (v.is_array() && v.size() == 2 && v[0].is_number_integer() && v[1].is_array()) {
    v[0] = index;
    return;
  }
  if (v.is_object() || v.is_array())
    for (auto& x : v) shift_sentence(x, index);
}

}  // namespace

namespace detail {
namespace {
// "u-boat", "semi-truck", "location:": droidlet's generator writes these as one word and its
// spans count them as one, where spaCy's rules (dsl::tokenize) would split them.
bool whole_word(std::string_view w) {
  if (w.empty() || w[0] < 'a' || w[0] > 'z') return false;
  auto alnum = [](char c) { return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9'); };
  if (w.size() > 1 && w.back() == ':') {
    w.remove_suffix(1);
    return std::all_of(w.begin(), w.end(), [](char c) { return c >= 'a' && c <= 'z'; });
  }
  bool hyphen = false;
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (w[i] == '-') {
      if (i + 1 >= w.size() || !alnum(w[i + 1]) || !alnum(w[i - 1])) return false;
      hyphen = true;
    } else if (!alnum(w[i])) {
      return false;
    }
  }
  return hyphen;
}
}  // namespace

std::vector<std::string> chat_tokens(std::string_view text) {
  std::string low(text);
  for (char& c : low)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  low = dsl::insert_spaces(low);
  std::vector<std::string> out;
  std::size_t i = 0;
  while (i < low.size()) {
    while (i < low.size() && std::isspace(static_cast<unsigned char>(low[i]))) ++i;
    std::size_t j = i;
    while (j < low.size() && !std::isspace(static_cast<unsigned char>(low[j]))) ++j;
    if (j > i) {
      std::string_view chunk(low.data() + i, j - i);
      if (whole_word(chunk)) {
        out.emplace_back(chunk);
      } else {
        for (auto& t : dsl::tokenize(chunk)) out.push_back(std::move(t));
      }
    }
    i = j;
  }
  return out;
}

std::string chat_span_text(const std::vector<std::string>& tokens, long i, long j) {
  if (tokens.empty()) return "";
  const long n = static_cast<long>(tokens.size());
  i = std::clamp(i, 0L, n - 1);
  j = std::clamp(j, i, n - 1);
  std::string out;
  for (long k = i; k <= j; ++k) {
    if (k > i) out.push_back(' ');
    out += dsl::lemmatize(tokens[static_cast<std::size_t>(k)]);
  }
  return out;
}

namespace {
// ---- the front end -----------------------------------------------------------------------------
// People wrap a command in more words than any template: an address ("robot, ..."), politeness
// and indirect requests ("could you", "I'd love it if you ..."), a reason or hedge after it
// (", it's in the way", "when you get a chance"), a relative clause ("the lamp that's next to
// the bed"), a partitive ("two of the pillars"), "go V". The front end rewrites the tokens into
// the plain command (deleting words, or replacing one word by another form of it) and keeps, for
// every token left, the index of the chat token it stands for, so spans map back to the chat.
struct Reduced {
  std::vector<std::string> t;
  std::vector<int> at;  // at[k]: the chat token t[k] stands for
  bool inflected = false;  // the verb after the frame may be inflected ("if you built ...")
  std::vector<int> restrictive;  // chat tokens where a relative clause's location began
};

Reduced identity(const std::vector<std::string>& tokens) {
  Reduced r{tokens, {}, false, {}};
  for (std::size_t i = 0; i < tokens.size(); ++i) r.at.push_back(static_cast<int>(i));
  return r;
}
void erase(Reduced& r, std::size_t i, std::size_t n) {
  n = std::min(n, r.t.size() - std::min(i, r.t.size()));
  r.t.erase(r.t.begin() + static_cast<long>(i), r.t.begin() + static_cast<long>(i + n));
  r.at.erase(r.at.begin() + static_cast<long>(i), r.at.begin() + static_cast<long>(i + n));
}
bool starts(const Reduced& r, std::size_t i, const std::vector<std::string>& ws) {
  if (i + ws.size() > r.t.size()) return false;
  for (std::size_t k = 0; k < ws.size(); ++k)
    if (r.t[i + k] != ws[k]) return false;
  return true;
}
bool ends(const Reduced& r, const std::vector<std::string>& ws) {
  return r.t.size() >= ws.size() && starts(r, r.t.size() - ws.size(), ws);
}
Reduced slice(const Reduced& r, std::size_t b, std::size_t e) {
  Reduced out;
  out.t.assign(r.t.begin() + static_cast<long>(b), r.t.begin() + static_cast<long>(e));
  out.at.assign(r.at.begin() + static_cast<long>(b), r.at.begin() + static_cast<long>(e));
  return out;
}
const std::set<std::string>& cue_starts() {
  static const std::set<std::string> k = [] {
    std::set<std::string> s;
    for (const auto& c : cues()) s.insert(c.words[0]);
    return s;
  }();
  return k;
}
// What addresses the agent rather than describing anything.
const Words kAgentNames = {"robot", "bot", "droid", "assistant", "buddy", "agent", "dude", "pal", "mate"};
const Words kInterjections = {"hey", "hi", "hello", "ok", "okay", "alright", "so", "well", "um", "uh", "oh", "yo",
                              "listen", "please", "kindly", "just", "now", "maybe", "perhaps", "possibly"};

// Rewrites that hold in any sentence: a relative clause that only restates the object ("the
// cube that is behind the tree" is "the cube behind the tree"), a partitive ("two of the
// pillars" is "two pillars").
Reduced rewrite_inner(const std::vector<std::string>& tokens, Lexicon* lexicon) {
  Reduced r = identity(tokens);
  static const Words kNotNouns = {"is", "are", "was", "were", "think", "know", "say", "said", "sure", "so", "like",
                                  "believe", "hope", "guess", "and", "or", "but", "of", "than"};
  for (std::size_t i = 1; i + 2 < r.t.size(); ++i) {
    const std::string& w = r.t[i];
    if ((w == "that" || w == "which" || w == "who") && (r.t[i + 1] == "is" || r.t[i + 1] == "are" || r.t[i + 1] == "'s") &&
        std::isalpha(static_cast<unsigned char>(r.t[i - 1][0])) && !kNotNouns.count(r.t[i - 1]) &&
        (cue_starts().count(r.t[i + 2]) || r.t[i + 2] == "nearest" || r.t[i + 2] == "closest")) {
      r.restrictive.push_back(r.at[i + 2]);
      erase(r, i, 2);
    }
  }
  // a partitive; after a verb of making, "make 5 of the towers" is droidlet's copy and stays
  static const Words kQuantifiers = {"some", "few", "several", "many", "each", "both", "couple"};
  const Parser probe(r.t, lexicon);
  for (std::size_t i = 0; i + 3 < r.t.size(); ++i) {
    // ("another one of the X" is a copy; "copy two of the houses" picks which are copied; "one
    // of the three cubes" is read whole by the counted reference)
    if ((is_count_word(r.t[i]) || kQuantifiers.count(r.t[i])) && !(r.t[i] == "one" && i > 0 && r.t[i - 1] == "another") &&
        r.t[i] != "a" && r.t[i + 1] == "of" && r.t[i + 2] == "the" && !(r.t[i] == "one" && is_count_word(r.t[i + 3]))) {
      bool making = false;
      for (std::size_t j = 0; j < i && !making; ++j) {
        const std::string type = probe.verb_type_at(static_cast<int>(j));
        making = type == "BUILD" || type == "SPAWN" || type == "FREEBUILD";
      }
      if (!making) {
        erase(r, i + 1, 2);
        break;
      }
    }
  }
  // "go V X", "go and V X", "come V X": the verb is the command ("go get" is in the tables)
  for (std::size_t i = 0; i + 2 < r.t.size(); ++i) {
    if (r.t[i] != "go" && r.t[i] != "come") continue;
    if (i > 0 && !(r.t[i - 1] == "please" || r.t[i - 1] == "," || r.t[i - 1] == "and" || r.t[i - 1] == "then" ||
                   r.t[i - 1] == "to" || r.t[i - 1] == "you" || r.t[i - 1] == "just" || r.t[i - 1] == "now"))
      continue;
    const std::size_t v = r.t[i + 1] == "and" ? i + 2 : i + 1;
    if (v >= r.t.size() || cue_starts().count(r.t[v]) || r.t[v] == "go" || r.t[v] == "come") continue;
    const Parser p(r.t, lexicon);
    const std::string type = p.verb_type_at(static_cast<int>(v));
    if (!type.empty() && type != "MOVE" && type != "RESUME" && type != "STOP" && type != "STOP_ANY")
      erase(r, i, v - i);
    break;
  }
  // "wander over to X": "over" before "to" is no direction
  for (std::size_t i = 1; i + 1 < r.t.size(); ++i)
    if (r.t[i] == "over" && (r.t[i + 1] == "to" || r.t[i + 1] == "towards" || r.t[i + 1] == "toward")) erase(r, i, 1);
  // a particle after the object belongs to the verb ("tear the hut down", "pick the ball up"):
  // moved next to it when the verb alone is none of the tables' or WordNet's and the verb with
  // it is, or when WordNet has the collocation ("put the kettle down" stays: "put" alone builds,
  // and WordNet files "put down" under no action)
  if (r.t.size() >= 4 && lexicon) {
    static const Words kParticles = {"down", "over", "up", "out", "off", "away"};
    static const Words kObjectStarts = {"the", "that", "this", "a", "an", "my", "your", "it", "those", "these"};
    const std::size_t n = r.t.size();
    if (kParticles.count(r.t[n - 1]) && kObjectStarts.count(r.t[1])) {
      Reduced moved = r;
      moved.t.erase(moved.t.end() - 1);
      moved.at.erase(moved.at.end() - 1);
      moved.t.insert(moved.t.begin() + 1, r.t[n - 1]);
      moved.at.insert(moved.at.begin() + 1, r.at[n - 1]);
      const Parser before(r.t, lexicon), after(moved.t, lexicon);
      const std::string was = before.verb_type_at(0), now = after.verb_type_at(0);
      if (!now.empty() && now != was && (lexicon->verb_action(r.t[0] + "_" + r.t[n - 1]) || was.empty()))
        r = moved;
    }
  }
  // a reason after "because" never says what to do ("remove the tree because it blocks the
  // view"); the command is what comes before it
  for (std::size_t k = 2; k < r.t.size(); ++k)
    if (r.t[k] == "because") {
      std::size_t from = r.t[k - 1] == "," ? k - 1 : k;
      erase(r, from, r.t.size() - from);
      break;
    }
  // "come here right now": "right now" is when, not a direction, unless a verb of turning or
  // moving stands right before it ("turn right now")
  if (r.t.size() > 3 && r.t[r.t.size() - 2] == "right" && r.t.back() == "now") {
    const Parser p(r.t, lexicon);
    if (p.verb_type_at(static_cast<int>(r.t.size()) - 3).empty()) erase(r, r.t.size() - 2, 2);
  }
  return r;
}

// The readings of a chat the direct parse gave up on, most faithful first.
std::vector<Reduced> front_end(const Reduced& in, Lexicon* lexicon) {
  Reduced r = in;
  // contractions as the words they stand for ("you're" → "you are", "what's" → "what is")
  // ("that's" stays: "that 's the whole point" is talk, and the statement rules read "is" only)
  static const Words kIsHosts = {"what", "where"};
  for (std::size_t i = 1; i < r.t.size(); ++i) {
    std::string& w = r.t[i];
    if (w == "'re") w = "are";
    else if (w == "'m") w = "am";
    else if (w == "'d") w = "would";
    else if (w == "'ll") w = "will";
    else if (w == "'s" && kIsHosts.count(r.t[i - 1])) {
      // "where's the remote" asks about a thing; "where's aunt edna" about someone the agent
      // does not keep in memory: the last word must be a common noun
      // "what's that" asks about the pointed-at thing; "what's new" is talk
      // ("what's the name of this": "the X of" asks for an attribute; "what's the matter" is talk)
      if (r.t[i - 1] == "where" ? (lexicon && lexicon->is_noun(r.t.back()))
                                : (i + 1 < r.t.size() && kDemonstratives.count(r.t[i + 1])) ||
                                      (i + 3 < r.t.size() && r.t[i + 1] == "the" && r.t[i + 3] == "of"))
        w = "is";
    }
  }

  // the frames of a request, and the address, before the command
  struct Frame {
    std::vector<std::string> words;
    bool inflected;  // the verb after it is not in its base form ("if you built", "mind coming")
  };
  static const std::vector<Frame> kFrames = {
      {{"i", "would", "really", "like", "you", "to"}, false}, {{"i", "would", "like", "you", "to"}, false},
      {{"i", "would", "love", "you", "to"}, false},           {{"i", "would", "want", "you", "to"}, false},
      {{"i", "would", "love", "it", "if", "you", "could"}, false}, {{"i", "would", "love", "it", "if", "you", "would"}, false},
      {{"i", "would", "really", "love", "it", "if", "you", "could"}, false}, {{"i", "would", "love", "it", "if", "you"}, true},
      {{"i", "would", "really", "love", "it", "if", "you"}, true}, {{"i", "would", "like", "it", "if", "you", "could"}, false},
      {{"i", "would", "like", "it", "if", "you"}, true},      {{"i", "would", "appreciate", "it", "if", "you", "could"}, false},
      {{"i", "would", "appreciate", "it", "if", "you"}, true}, {{"it", "would", "be", "great", "if", "you", "could"}, false},
      {{"it", "would", "be", "nice", "if", "you", "could"}, false}, {{"i", "want", "you", "to"}, false},
      {{"i", "really", "want", "you", "to"}, false},           {{"i", "need", "you", "to"}, false},
      {{"i", "really", "need", "you", "to"}, false},           {{"i", "would", "like", "for", "you", "to"}, false},
      {{"do", "me", "a", "favor", "and"}, false},             {{"do", "me", "a", "favour", "and"}, false},
      {{"be", "a", "dear", "and"}, false},                     {{"why", "do", "n't", "you"}, false},
      {{"how", "about", "you"}, true},                         {{"would", "you", "mind"}, true},
      {{"do", "you", "mind"}, true},                           {{"could", "you"}, false},
      {{"can", "you"}, false},                                 {{"would", "you"}, false},
      {{"will", "you"}, false},                                {{"you", "can"}, false},
      {{"you", "could"}, false},                               {{"you", "may"}, false},
      {{"you", "should"}, false},                              {{"go", "ahead", "and"}, false},
      {{"try", "to"}, false},
      {{"hey", "there"}, false},                               {{"if", "you", "could"}, false},
      {{"be", "so", "kind", "as", "to"}, false},               {{"be", "kind", "enough", "to"}, false},
      {{"be", "able", "to"}, false},                           {{"be", "willing", "to"}, false},
      {{"mind"}, true},                                        {{"we", "should"}, false},
      {{"we", "need", "to"}, false},                           {{"i", "was", "hoping", "you", "could"}, false}};
  for (bool changed = true; changed && !r.t.empty();) {
    changed = false;
    while (!r.t.empty() && (r.t[0] == "," || r.t[0] == "!" || r.t[0] == ".")) { erase(r, 0, 1); changed = true; }
    if (r.t.size() > 1 && (kInterjections.count(r.t[0]) || kAgentNames.count(r.t[0]))) { erase(r, 0, 1); changed = true; continue; }
    for (const auto& f : kFrames)
      if (r.t.size() > f.words.size() && starts(r, 0, f.words)) {
        erase(r, 0, f.words.size());
        r.inflected = f.inflected;
        changed = true;
        break;
      }
    // "it would be nice / lovely / helpful if you went ...": any one word of judgement
    if (!changed && r.t.size() > 6 && starts(r, 0, {"it", "would", "be"}) && r.t[4] == "if" && r.t[5] == "you" &&
        std::isalpha(static_cast<unsigned char>(r.t[3][0]))) {
      const bool modal = r.t[6] == "could" || r.t[6] == "would";
      if (r.t.size() > (modal ? 7u : 6u)) {
        erase(r, 0, modal ? 7 : 6);
        r.inflected = !modal;
        changed = true;
      }
    }
    // "when you get a chance, ...", "if you can, ...": a leading condition up to its comma
    if (!changed && !r.t.empty() && (r.t[0] == "when" || r.t[0] == "if" || r.t[0] == "once"))
      for (std::size_t k = 1; k + 1 < r.t.size() && k < 10; ++k)
        if (r.t[k] == ",") { erase(r, 0, k + 1); changed = true; break; }
  }
  if (r.t.empty()) return {};
  if (r.inflected && lexicon) r.t[0] = lexicon->verb_base(r.t[0]);
  // "make your way to X" is going there
  if (starts(r, 0, {"make", "your", "way"}) && r.t.size() > 3) { erase(r, 0, 2); r.t[0] = "go"; }
  // "go V X", "go and V X", "come V X": the verb is the command
  if (r.t.size() > 2 && (r.t[0] == "go" || r.t[0] == "come")) {
    const std::size_t v = r.t[1] == "and" ? 2 : 1;
    if (v < r.t.size() && !cue_starts().count(r.t[v]) && std::isalpha(static_cast<unsigned char>(r.t[v][0]))) {
      Parser probe(r.t, lexicon);
      if (r.t[v] != "go" && r.t[v] != "come" && !probe.verb_type_at(static_cast<int>(v)).empty()) erase(r, 0, v);
    }
  }
  // hedges, thanks and conditions after the command
  static const std::vector<std::vector<std::string>> kTails = {
      {"please"}, {"thanks"}, {"thank", "you"}, {"for", "me"}, {"right", "now"}, {"now"}, {"roughly"}, {"approximately"},
      {"a", "little"}, {"a", "bit"}, {"no", "further"}, {"for", "now"}, {"quickly"}, {"slowly"}, {"carefully"},
      {"if", "possible"}, {"if", "you", "can"}, {"if", "you", "could"}, {"if", "you", "do", "n't", "mind"},
      {"if", "you", "would"}, {"if", "you", "please"}, {"when", "you", "can"}, {"when", "you", "get", "a", "chance"},
      {"when", "you", "have", "a", "moment"}, {"when", "you", "have", "time"}, {"when", "you", "are", "ready"},
      {"as", "soon", "as", "you", "can"}, {"ok"}, {"okay"}, {"around"}};
  for (bool changed = true; changed && r.t.size() > 1;) {
    changed = false;
    while (r.t.size() > 1 && (r.t.back() == "," || r.t.back() == "." || r.t.back() == "!" || r.t.back() == "?")) {
      erase(r, r.t.size() - 1, 1);
      changed = true;
    }
    if (r.t.size() > 2 && kAgentNames.count(r.t.back()) && r.t[r.t.size() - 2] == ",") {
      erase(r, r.t.size() - 2, 2);
      changed = true;
    } else if (r.t.size() >= 2 && kAgentNames.count(r.t.back()) &&
               !Words{"the", "a", "that", "this", "my", "your", "to", "at", "of"}.count(r.t[r.t.size() - 2])) {
      erase(r, r.t.size() - 1, 1);  // "thanks robot", "bad robot": the address, not a thing
      changed = true;
    }
    for (const auto& tail : kTails)
      if (r.t.size() > tail.size() && ends(r, tail)) {
        erase(r, r.t.size() - tail.size(), tail.size());
        changed = true;
        break;
      }
  }
  std::vector<Reduced> out = {r};
  // "I'd like a small house over there": wanting a structure is asking for it to be built
  for (const auto& want : std::vector<std::vector<std::string>>{
           {"i", "would", "like"}, {"i", "would", "love"}, {"i", "would", "want"}, {"i", "want"}, {"we", "want"}}) {
    const std::size_t n = want.size();
    if (!starts(r, 0, want) || r.t.size() < n + 2 || !(r.t[n] == "a" || r.t[n] == "an" || is_count_word(r.t[n]))) continue;
    bool structure = false;
    for (std::size_t k = n + 1; k < r.t.size() && !structure; ++k)
      structure = kShapes.count(r.t[k]) || (lexicon && std::isalpha(static_cast<unsigned char>(r.t[k][0])) &&
                                            lexicon->noun_is(r.t[k], NounClass::kStructure) &&
                                            !lexicon->noun_is(r.t[k], NounClass::kRoom));  // "a room" is lodging
    if (!structure) break;
    Reduced b = r;
    erase(b, 0, n - 1);
    b.t[0] = "build";
    out.push_back(b);
    break;
  }
  // a reason after the command ("..., it's in the way", "... because I said so"), or a remark
  // before it ("that's enough, stop")
  for (std::size_t k = 1; k + 1 < r.t.size(); ++k) {
    if (r.t[k] == ",") {
      out.push_back(slice(r, 0, k));
      out.push_back(slice(r, k + 1, r.t.size()));
      break;
    }
    if (k >= 2 && (r.t[k] == "because" || r.t[k] == "since" || r.t[k] == "cause")) {
      out.push_back(slice(r, 0, k));
      break;
    }
  }
  return out;
}

// Spans of sentence 0 read on rewritten tokens → spans of the chat's tokens.
nlohmann::json remap_spans(nlohmann::json v, const std::vector<int>& at) {
  if (v.is_array() && v.size() == 2 && v[0].is_number_integer() && v[0].get<int>() == 0 && v[1].is_array() &&
      v[1].size() == 2 && v[1][0].is_number_integer() && v[1][1].is_number_integer()) {
    const int s = v[1][0].get<int>(), e = v[1][1].get<int>();
    if (s >= 0 && e >= s && e < static_cast<int>(at.size())) v[1] = json::array({at[s], at[e]});
    return v;
  }
  if (v.is_object() || v.is_array())
    for (auto& x : v) x = remap_spans(std::move(x), at);
  return v;
}

// ---- Perception questions (issue 19) -------------------------------------------------------
// Questions about what the agent perceives, in droidlet's DSL: "who is that" is the name question
// about the referent in view (as "what is that": contains_coreference, output NAME; the
// interpreter resolves "that" to what the speaker or the agent looks at); "is anyone waving" /
// "who is pointing" ask memory for people its pose writer tagged with the gesture (has_tag, the
// gesture's span), counted for yes / no or named for "who". Kept in this one function so the rest
// of the grammar is untouched; direct_parse calls it first.
std::optional<json> perception_question(const std::vector<std::string>& t) {
  const std::size_t n = t.size();
  if (n < 2) return std::nullopt;
  static const std::set<std::string> kThat = {"that", "this", "he", "she"};
  static const std::set<std::string> kPerson = {"person", "guy", "man", "woman", "lady", "human", "one"};
  // "who is that", "who is this", "who's that person"
  const bool who_is = n >= 2 && ((t[0] == "who" && t[1] == "is") || t[0] == "who's");
  const std::size_t after = t[0] == "who's" ? 1 : 2;
  if (who_is && (n == after + 1 || (n == after + 2 && kPerson.count(t[after + 1]))) && kThat.count(t[after]))
    return json{{"dialogue_type", "GET_MEMORY"},
                {"filters", {{"contains_coreference", "yes"}, {"memory_type", "REFERENCE_OBJECT"}, {"output", {{"attribute", "NAME"}}}}}};
  // "is anyone waving", "is anybody pointing", "is someone waving", "are people waving"; "who is waving"
  static const std::set<std::string> kGestures = {"waving", "pointing"};
  static const std::set<std::string> kAnyone = {"anyone", "anybody", "someone", "somebody", "people"};
  if (n == 3 && kGestures.count(t[2]) && ((t[0] == "is" && kAnyone.count(t[1])) || (t[0] == "are" && t[1] == "people") ||
                                          (t[0] == "who" && t[1] == "is"))) {
    json filters = {{"memory_type", "REFERENCE_OBJECT"},
                    {"triples", json::array({triple("has_tag", 2, 2)})}};
    filters["output"] = t[0] == "who" ? json{{"attribute", "NAME"}} : json("COUNT");
    return json{{"dialogue_type", "GET_MEMORY"}, {"filters", filters}};
  }
  return std::nullopt;
}
// ---- end of perception questions -----------------------------------------------------------

nlohmann::json direct_parse(const std::vector<std::string>& tokens, Lexicon* lexicon, const std::set<int>& restrictive = {}) {
  const std::size_t n = tokens.size();
  if (auto q = perception_question(tokens)) return *q;  // issue 19's block above
  auto span = [](std::size_t i) { return json::array({0, json::array({i, i})}); };
  // "where are you" / "where am i": the location of the agent / the speaker.
  if ((n == 3 || (n == 4 && tokens[3] == "now")) && tokens[0] == "where" &&
      ((tokens[1] == "are" && tokens[2] == "you") || (tokens[1] == "am" && tokens[2] == "i"))) {
    const char* who = tokens[2] == "you" ? "SELF" : "SPEAKER";
    return {{"dialogue_type", "GET_MEMORY"},
            {"filters", {{"output", {{"attribute", "LOCATION"}}},
                         {"memory_type", "REFERENCE_OBJECT"},
                         {"triples", json::array({{{"pred_text", "has_tag"}, {"obj_text", {{"fixed_value", who}}}}})}}}};
  }
  // "... for N seconds / minutes": a time limit on a move or a dance.
  static const std::set<std::string> kUnits = {"second", "seconds", "sec", "secs", "minute", "minutes", "min", "mins"};
  static const std::set<std::string> kCounts = {"one", "two", "three", "four", "five", "six", "seven", "eight", "nine",
                                                "ten", "fifteen", "twenty", "thirty", "a"};
  auto numeric = [&](const std::string& t) {
    return !t.empty() && (std::all_of(t.begin(), t.end(), [](unsigned char c) { return std::isdigit(c) || c == '.'; }) ||
                          kCounts.count(t));
  };
  if (n >= 4 && tokens[n - 3] == "for" && numeric(tokens[n - 2]) && kUnits.count(tokens[n - 1])) {
    std::vector<std::string> head(tokens.begin(), tokens.end() - 3);
    json lf = Parser(head, lexicon, restrictive).run();
    if (lf.value("dialogue_type", "") == "HUMAN_GIVE_COMMAND" && lf["action_sequence"].size() == 1) {
      json& act = lf["action_sequence"][0];
      const std::string type = act.value("action_type", "");
      if (type == "MOVE" || type == "DANCE") {
        act["stop_condition"] = {
            {"condition_type", "TIME"},
            {"condition", {{"comparator", {{"comparison_type", "GREATER_THAN"},
                                           {"input_left", {{"value_extractor", "NULL"}}},
                                           {"input_right", {{"value_extractor", span(n - 2)}}},
                                           {"comparison_measure", span(n - 1)}}}}}};
        return lf;
      }
    }
  }
  return Parser(tokens, lexicon, restrictive).run();
}

// The positions of `r` where a relative clause's location begins (see Reduced::restrictive).
std::set<int> restrictive_positions(const Reduced& r, const std::vector<int>& chat_positions) {
  std::set<int> out;
  for (std::size_t k = 0; k < r.at.size(); ++k)
    if (std::find(chat_positions.begin(), chat_positions.end(), r.at[k]) != chat_positions.end())
      out.insert(static_cast<int>(k));
  return out;
}
}  // namespace

nlohmann::json grammar_parse(const std::vector<std::string>& tokens, Lexicon* lexicon) {
  const Reduced inner = rewrite_inner(tokens, lexicon);
  json lf = direct_parse(inner.t, lexicon, restrictive_positions(inner, inner.restrictive));
  if (lf != noop()) return remap_spans(std::move(lf), inner.at);
  for (const Reduced& r : front_end(inner, lexicon)) {
    json x = direct_parse(r.t, lexicon, restrictive_positions(r, inner.restrictive));
    if (x != noop()) return remap_spans(std::move(x), r.at);
  }
  return remap_spans(std::move(lf), inner.at);
}

namespace {
// The family a follow-up is read against: anything built or copied is BUILD.
std::string command_family(const json& act) {
  const std::string type = act.value("action_type", "");
  if (type == "FREEBUILD") return "BUILD";
  return type;
}
bool has_name_triple(const json& filters) {
  for (const auto& t : filters.value("triples", json::array()))
    if (t.value("pred_text", "") == "has_name") return true;
  return false;
}
void add_block_type(json& act, const json& triple) {
  json& triples = act["schematic"]["filters"]["triples"];
  if (!triples.is_array()) triples = json::array();
  triples.push_back(triple);
}
// "build using gold ore" after "place 3 domes in a row", "fill with sand" after "fill the
// holes": a command of the same family that names nothing new restates the last one with more
// said. The merged command (the last one, replaced) or nothing.
std::optional<json> restated(json act, const json& own) {
  const std::string family = command_family(act);
  if (command_family(own) != family) return std::nullopt;
  if (family == "BUILD" || family == "FILL") {
    if (own.contains("reference_object")) return std::nullopt;
    if (own.contains("schematic")) {
      const json& sf = own["schematic"].value("filters", json::object());
      if (has_name_triple(sf) || sf.contains("selector")) return std::nullopt;
      for (const auto& t : sf.value("triples", json::array())) add_block_type(act, t);
    }
    if (own.contains("location")) act["location"] = own["location"];
    return act;
  }
  if (family == "DANCE" && !act.contains("location") && own.contains("location") && act.contains("dance_type") &&
      own.contains("dance_type"))
    return own;  // "jump" then "jump clockwise"
  return std::nullopt;
}
}  // namespace

nlohmann::json grammar_parse_dialogue(const std::vector<std::string>& tokens, const std::vector<std::string>& history,
                                      Lexicon* lexicon) {
  json own = grammar_parse(tokens, lexicon);
  if (history.empty()) return own;
  const std::string own_type = own.value("dialogue_type", "");
  const bool ones = tokens.size() > 1 && (tokens[1] == "one" || tokens[1] == "ones");
  // A fragment answering the last turn: "come there" / "behind the spider".
  json before = grammar_parse(chat_tokens(history.back()), lexicon);
  shift_sentence(before, 1);
  const std::string dt = before.value("dialogue_type", "");
  if (dt == "HUMAN_GIVE_COMMAND" && before["action_sequence"].size() == 1 && !before.contains("remove_condition")) {
    json& act = before["action_sequence"][0];
    const std::string type = act["action_type"];
    if (own_type == "HUMAN_GIVE_COMMAND") {
      if (own["action_sequence"].size() == 1 && !own.contains("remove_condition"))
        if (auto merged = restated(act, own["action_sequence"][0])) {
          act = *merged;
          act["replace"] = true;
          return before;
        }
      return own;
    }
    if (own_type != "NOOP") return own;
    Parser p(tokens, lexicon);
    const std::string family = command_family(act);
    if (family == "BUILD" || family == "FILL" || family == "DIG" || family == "MOVE") {
      if (auto add = p.as_addition(family)) {
        if (add->contains("block_type")) {
          add_block_type(act, (*add)["block_type"]);
        } else if (family == "FILL") {
          // "cover the holes" then "under the llama": the holes are the ones there
          act["reference_object"]["filters"]["selector"]["location"] = (*add)["location"];
        } else {
          act["location"] = (*add)["location"];
        }
        if (add->contains("stop_condition")) act["stop_condition"] = (*add)["stop_condition"];
        act["replace"] = true;
        return before;
      }
    }
    if (type == "MOVE" || type == "BUILD" || type == "DIG" || type == "FREEBUILD" || type == "DANCE") {
      if (auto loc = p.as_location(type)) {
        act["location"] = *loc;
        act["replace"] = true;
        return before;
      }
    }
    if (act.contains("reference_object")) {
      if (auto f = p.as_reference()) {
        json merged = narrow(act["reference_object"].value("filters", json::object()), *f, ones);
        act["reference_object"] = {{"filters", merged}};
        act["replace"] = true;
        return before;
      }
    }
  } else if (own_type == "NOOP" && (dt == "GET_MEMORY" || dt == "PUT_MEMORY")) {
    Parser p(tokens, lexicon);
    if (auto f = p.as_reference()) {
      before["filters"] = narrow(before["filters"], *f, ones);
      before["replace"] = true;
      return before;
    }
  }
  return own;
}
}  // namespace detail

std::unique_ptr<SemanticParser> make_grammar_parser() { return std::make_unique<GrammarParser>(); }

}  // namespace droidlet::nlu
