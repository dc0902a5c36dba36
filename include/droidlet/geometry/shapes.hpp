#pragma once
/// @file Schematics and the shapes library of the voxel agent: each shape is a function of
/// typed parameters giving blocks at cell offsets; size words ("very large") map to size
/// ranges with a seeded pick. Every shape's bounding box starts at offset (0, 0, 0), so a
/// schematic placed at a cell grows from that cell along +x, +y, +z.

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "droidlet/core/result.hpp"

namespace droidlet::geometry {

/// One block of a schematic, relative to its origin.
struct ShapeBlock {
  Eigen::Vector3i offset = Eigen::Vector3i::Zero();  ///< cell relative to the origin
  std::string block;                                 ///< canonical block name
};

/// The plane a flat shape lies in: kXY stands upright facing z, kYZ upright facing x, kXZ lies
/// flat on the ground.
enum class Orientation { kXY, kYZ, kXZ };

/// Parses "xy", "yz", "xz" (also "vertical" = xy, "horizontal"/"flat" = xz).
Result<Orientation> parse_orientation(const std::string& text);

/// A solid cube of side `size`.
std::vector<ShapeBlock> cube(int size, const std::string& block);
/// A solid box `width` (x) by `height` (y) by `length` (z); "rectangle" in droidlet's DSL.
std::vector<ShapeBlock> cuboid(int width, int height, int length, const std::string& block);
/// A solid ball: cells within `radius` of the centre cell.
std::vector<ShapeBlock> sphere(int radius, const std::string& block);
/// A cube of side `size` whose walls are `thickness` thick; empty inside.
std::vector<ShapeBlock> hollow_cube(int size, int thickness, const std::string& block);
/// A ball of `radius` whose shell is `thickness` thick; empty inside.
std::vector<ShapeBlock> hollow_sphere(int radius, int thickness, const std::string& block);
/// A filled square of side `size` in a plane.
std::vector<ShapeBlock> square(int size, Orientation orientation, const std::string& block);
/// A ring of `radius` and `thickness` in a plane.
std::vector<ShapeBlock> circle(int radius, int thickness, Orientation orientation, const std::string& block);
/// A filled disc of `radius` in a plane.
std::vector<ShapeBlock> disk(int radius, Orientation orientation, const std::string& block);
/// A filled isosceles triangle with a base of `size` cells, `thickness` thick, in a plane.
std::vector<ShapeBlock> triangle(int size, int thickness, Orientation orientation, const std::string& block);
/// An upright wall `length` long (along x for kXY, along z for kYZ), `height` high, `thickness`
/// thick.
std::vector<ShapeBlock> wall(int height, int length, int thickness, Orientation orientation, const std::string& block);
/// A column `height` high on a `base` by `base` footprint.
std::vector<ShapeBlock> tower(int height, int base, const std::string& block);
/// A solid stepped pyramid on a `base` by `base` square, one cell narrower per layer.
std::vector<ShapeBlock> pyramid(int base, const std::string& block);
/// Two pillars `size` high with `distance` free cells between them and a lintel on top; the
/// opening is along x for kXY, along z for kYZ.
std::vector<ShapeBlock> arch(int size, int distance, Orientation orientation, const std::string& block);
/// The upper half of a hollow sphere of `radius` (shell `thickness`), open at the bottom.
std::vector<ShapeBlock> dome(int radius, int thickness, const std::string& block);
/// A solid ellipsoid with semi-axes `rx`, `ry`, `rz` cells.
std::vector<ShapeBlock> ellipsoid(int rx, int ry, int rz, const std::string& block);

/// A set of blocks relative to an origin cell: what BUILD places and what a tagged object can
/// be built again from.
class Schematic {
 public:
  /// An empty schematic at the origin.
  Schematic() = default;
  /// Blocks at offsets from `origin`.
  explicit Schematic(std::vector<ShapeBlock> blocks, const Eigen::Vector3i& origin = Eigen::Vector3i::Zero());
  /// A schematic of world cells (a copied object): offsets from the cells' lowest corner,
  /// which becomes the origin.
  static Schematic from_cells(const std::vector<std::pair<Eigen::Vector3i, std::string>>& cells);

  /// The blocks, relative to origin().
  const std::vector<ShapeBlock>& blocks() const noexcept { return blocks_; }
  /// The origin cell.
  const Eigen::Vector3i& origin() const noexcept { return origin_; }
  /// Number of blocks.
  std::size_t size() const noexcept { return blocks_.size(); }
  /// True when there are no blocks.
  bool empty() const noexcept { return blocks_.empty(); }
  /// Lowest corner of the blocks in world cells (origin when empty).
  Eigen::Vector3i bbox_min() const;
  /// Highest corner of the blocks in world cells (origin when empty).
  Eigen::Vector3i bbox_max() const;
  /// Extent along x, y, z in cells (zeros when empty).
  Eigen::Vector3i dims() const;
  /// The same blocks moved by `delta`.
  Schematic translated(const Eigen::Vector3i& delta) const;
  /// The same blocks with their origin at `origin`.
  Schematic placed_at(const Eigen::Vector3i& origin) const;
  /// Every block replaced by `block` (build "in red").
  Schematic with_block(const std::string& block) const;
  /// The blocks in world cells, sorted bottom layer first (the order to build in).
  std::vector<std::pair<Eigen::Vector3i, std::string>> world_blocks() const;
  /// {"origin": [x,y,z], "blocks": [{"offset": [..], "block": ".."}]}
  nlohmann::json to_json() const;
  /// Inverse of to_json(); throws ConfigError naming the path of a bad value.
  static Schematic from_json(const nlohmann::json& j, const std::string& path = "schematic");

 private:
  std::vector<ShapeBlock> blocks_;
  Eigen::Vector3i origin_ = Eigen::Vector3i::Zero();
};

/// Parameters for make_shape(); absent ones take defaults derived from `size` (default 3).
struct ShapeParams {
  std::optional<int> size;       ///< side / main dimension
  std::optional<int> radius;     ///< round shapes
  std::optional<int> height;     ///< y extent
  std::optional<int> width;      ///< x extent
  std::optional<int> length;     ///< z extent (or along the wall)
  std::optional<int> depth;      ///< synonym of length for cuboids, of thickness for walls
  std::optional<int> thickness;  ///< shell / wall thickness (default 1)
  std::optional<int> distance;   ///< arch opening
  std::string orientation;       ///< "xy" (default), "yz", "xz"
  std::string block = "stone";   ///< any block name
};

/// The shape names make_shape() knows (canonical spellings).
const std::vector<std::string>& shape_names();
/// Builds a named shape ("cube", "rectangle", "hollow sphere", ...; case, spaces and
/// underscores are ignored). Fails with kNotFound for an unknown shape, kInvalidArgument for
/// a bad parameter or block name.
Result<Schematic> make_shape(const std::string& name, const ShapeParams& params);

/// An inclusive range of sizes in cells.
struct SizeRange {
  int min = 1;  ///< smallest
  int max = 1;  ///< largest
};

/// The size range of a phrase of size words: tiny, small, medium, large, big, huge, gigantic
/// (also giant, enormous), each optionally after modifiers very / really / extremely / super,
/// which push a small word smaller and a large one larger. Fails (kNotFound) on other words.
Result<SizeRange> size_range(const std::string& phrase);
/// A size in `range` drawn with `seed` (same seed, same size).
int pick_size(const SizeRange& range, std::uint64_t seed);
/// size_range() then pick_size().
Result<int> size_from_words(const std::string& phrase, std::uint64_t seed);

}  // namespace droidlet::geometry
