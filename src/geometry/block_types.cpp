// Block names: a fixed table of materials and colours, ids computed arithmetically so that
// lookups in the world's dense storage never touch strings.
#include "droidlet/geometry/block_types.hpp"

#include <algorithm>
#include <cctype>
#include <unordered_map>

#include "droidlet/core/error.hpp"

namespace droidlet::geometry {
namespace {

struct MaterialInfo {
  const char* name;
  const char* natural_colour;  // "" when it has none
  bool colourable;
};

// Order fixes the ids; append only.
const MaterialInfo kMaterials[] = {
    {"air", "", false},         {"dirt", "brown", false},    {"grass", "green", false},
    {"stone", "gray", false},   {"cobblestone", "gray", false}, {"sand", "yellow", false},
    {"gravel", "gray", false},  {"wood", "brown", false},    {"planks", "brown", false},
    {"glass", "", true},        {"wool", "white", true},     {"concrete", "gray", true},
    {"brick", "red", false},    {"gold", "yellow", false},   {"iron", "light gray", false},
    {"diamond", "light blue", false}, {"bedrock", "black", false}, {"terracotta", "orange", true},
    {"leaves", "green", false}, {"obsidian", "black", false}, {"snow", "white", false},
};
constexpr int kMaterialCount = sizeof(kMaterials) / sizeof(kMaterials[0]);

const char* const kColours[] = {"white", "orange", "magenta", "light blue", "yellow", "lime",
                                "pink",  "gray",   "light gray", "cyan",     "purple", "blue",
                                "brown", "green",  "red",        "black"};
constexpr int kColourCount = 16;
static_assert(kColourCount + 1 == kColourSlots);

struct Tables {
  std::vector<std::string> materials, colours, colourable;
  std::vector<std::string> names;  // by id; "" for unused ids
  std::unordered_map<std::string, int> material_index, colour_index;
  Tables() {
    names.resize(static_cast<std::size_t>(kMaterialCount) * kColourSlots);
    for (int m = 0; m < kMaterialCount; ++m) {
      materials.emplace_back(kMaterials[m].name);
      material_index[kMaterials[m].name] = m;
      if (kMaterials[m].colourable) colourable.emplace_back(kMaterials[m].name);
      names[static_cast<std::size_t>(m) * kColourSlots] = kMaterials[m].name;
      if (!kMaterials[m].colourable) continue;
      for (int c = 0; c < kColourCount; ++c)
        names[static_cast<std::size_t>(m) * kColourSlots + c + 1] =
            std::string(kColours[c]) + " " + kMaterials[m].name;
    }
    for (int c = 0; c < kColourCount; ++c) {
      colours.emplace_back(kColours[c]);
      colour_index[kColours[c]] = c + 1;
    }
  }
};

const Tables& tables() {
  static const Tables t;
  return t;
}

std::string join(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : ", ") + s;
  return out;
}

}  // namespace

const std::vector<std::string>& materials() { return tables().materials; }
const std::vector<std::string>& colours() { return tables().colours; }
const std::vector<std::string>& colourable_materials() { return tables().colourable; }

std::string normalise_block_name(const std::string& name) {
  std::string out;
  bool space = false;
  for (char ch : name) {
    if (std::isspace(static_cast<unsigned char>(ch)) || ch == '_') {
      space = !out.empty();
      continue;
    }
    if (space) out += ' ';
    space = false;
    out += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  }
  // British spelling of gray, as people type it.
  for (std::size_t p = 0; (p = out.find("grey", p)) != std::string::npos; p += 4) out.replace(p, 4, "gray");
  return out;
}

Result<BlockType> parse_block(const std::string& raw) {
  const Tables& t = tables();
  const std::string name = normalise_block_name(raw);
  if (name.empty()) return fail(ErrorCode::kInvalidArgument, "empty block name");
  // The material is the last word; everything before it must be a colour.
  const auto sp = name.rfind(' ');
  const std::string material = sp == std::string::npos ? name : name.substr(sp + 1);
  const std::string colour = sp == std::string::npos ? "" : name.substr(0, sp);
  auto m = t.material_index.find(material);
  if (m == t.material_index.end())
    return fail(ErrorCode::kNotFound, "unknown block '" + raw + "': '" + material +
                                          "' is not a material (materials: " + join(t.materials) + ")");
  BlockType b{material, colour, static_cast<BlockId>(m->second * kColourSlots)};
  if (!colour.empty()) {
    auto c = t.colour_index.find(colour);
    if (c == t.colour_index.end())
      return fail(ErrorCode::kNotFound, "unknown block '" + raw + "': '" + colour +
                                            "' is not a colour (colours: " + join(t.colours) + ")");
    if (!kMaterials[m->second].colourable)
      return fail(ErrorCode::kInvalidArgument, "unknown block '" + raw + "': " + material +
                                                   " has no colours (coloured materials: " +
                                                   join(t.colourable) + ")");
    b.id = static_cast<BlockId>(b.id + c->second);
  }
  return b;
}

bool is_block(const std::string& name) { return parse_block(name).ok(); }

std::string canonical_block(const std::string& name) {
  auto b = parse_block(name);
  if (!b) throw ConfigError("", b.error().message);
  return b->name();
}

BlockId block_id(const std::string& name) {
  auto b = parse_block(name);
  if (!b) throw ConfigError("", b.error().message);
  return b->id;
}

const std::string& block_name(BlockId id) {
  const auto& names = tables().names;
  if (id >= names.size() || names[id].empty())
    throw LogicError("block id " + std::to_string(id) + " names no block");
  return names[id];
}

const std::string& material_of(BlockId id) {
  block_name(id);  // validates
  return tables().materials[id / kColourSlots];
}

std::string colour_of(BlockId id) {
  block_name(id);
  const int c = id % kColourSlots;
  if (c > 0) return kColours[c - 1];
  return kMaterials[id / kColourSlots].natural_colour;
}

std::string colour_of(const std::string& name) {
  auto b = parse_block(name);
  return b ? colour_of(b->id) : std::string();
}

bool is_colour(const std::string& colour) {
  return tables().colour_index.count(normalise_block_name(colour)) > 0;
}

std::vector<std::string> blocks_of_colour(const std::string& raw) {
  const Tables& t = tables();
  const std::string colour = normalise_block_name(raw);
  std::vector<std::string> out;
  if (!t.colour_index.count(colour)) return out;
  out.push_back(colour + " wool");
  for (const auto& m : t.colourable)
    if (m != "wool") out.push_back(colour + " " + m);
  for (int m = 1; m < kMaterialCount; ++m)
    if (colour == kMaterials[m].natural_colour) out.emplace_back(kMaterials[m].name);
  return out;
}

bool is_unbreakable(BlockId id) { return id / kColourSlots == tables().material_index.at("bedrock"); }

std::size_t block_id_count() { return tables().names.size(); }

}  // namespace droidlet::geometry
