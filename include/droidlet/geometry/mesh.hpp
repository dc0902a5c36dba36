#pragma once
/// @file Static triangle meshes (Habitat-like scenes): the data every consumer shares — the
/// renderer, the collision world and the occupancy rasteriser — and loading OBJ / glTF files.

#include <Eigen/Core>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace droidlet::geometry {

/// A triangle soup with a colour and a part index per triangle.
struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices;      ///< world coordinates, metres, y up
  std::vector<Eigen::Vector3i> triangles;     ///< vertex indices
  std::vector<Eigen::Vector3f> colours;       ///< per triangle, RGB in [0, 1]
  std::vector<std::int32_t> parts;            ///< per triangle, index into part_names
  std::vector<std::string> part_names;        ///< names of the file's meshes ("wall", "table")

  /// Number of triangles.
  std::size_t size() const noexcept { return triangles.size(); }
  /// Axis-aligned bounds (min, max); both zero for an empty mesh.
  std::pair<Eigen::Vector3f, Eigen::Vector3f> bounds() const;
  /// Throws droidlet::ParseError when an index is out of range or per-triangle arrays differ
  /// in length.
  void validate() const;
};

/// Loads an OBJ or glTF (.gltf/.glb) file (through Assimp), with material diffuse colours.
/// Throws droidlet::NotFoundError for a missing file and droidlet::ParseError for one Assimp
/// cannot read or that has no triangles.
TriangleMesh load_mesh(const std::filesystem::path& path);

}  // namespace droidlet::geometry
