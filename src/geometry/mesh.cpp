// Mesh loading through Assimp (kept out of public headers).
#include "droidlet/geometry/mesh.hpp"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <fmt/format.h>

#include <functional>

#include "droidlet/core/error.hpp"

namespace droidlet::geometry {

std::pair<Eigen::Vector3f, Eigen::Vector3f> TriangleMesh::bounds() const {
  if (vertices.empty()) return {Eigen::Vector3f::Zero(), Eigen::Vector3f::Zero()};
  Eigen::Vector3f lo = vertices[0], hi = vertices[0];
  for (const auto& v : vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  return {lo, hi};
}

void TriangleMesh::validate() const {
  if (colours.size() != triangles.size() || parts.size() != triangles.size())
    throw ParseError(fmt::format("mesh: {} triangles but {} colours and {} part indices",
                                 triangles.size(), colours.size(), parts.size()));
  const int n = static_cast<int>(vertices.size());
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    for (int k = 0; k < 3; ++k)
      if (triangles[i][k] < 0 || triangles[i][k] >= n)
        throw ParseError(fmt::format("mesh: triangle {} uses vertex {} of {}", i, triangles[i][k], n));
    if (parts[i] < 0 || parts[i] >= static_cast<int>(part_names.size()))
      throw ParseError(fmt::format("mesh: triangle {} has part {} of {}", i, parts[i], part_names.size()));
  }
}

TriangleMesh load_mesh(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) throw NotFoundError("scene mesh not found: " + path.string());
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(
      path.string(), aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_PreTransformVertices);
  if (!scene || !scene->mRootNode)
    throw ParseError(fmt::format("cannot read scene mesh {}: {}", path.string(), importer.GetErrorString()));
  TriangleMesh out;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    Eigen::Vector3f colour(0.7f, 0.7f, 0.7f);
    if (mesh->mMaterialIndex < scene->mNumMaterials) {
      aiColor4D c;
      if (scene->mMaterials[mesh->mMaterialIndex]->Get(AI_MATKEY_COLOR_DIFFUSE, c) == AI_SUCCESS)
        colour = {c.r, c.g, c.b};
      else if (scene->mMaterials[mesh->mMaterialIndex]->Get(AI_MATKEY_BASE_COLOR, c) == AI_SUCCESS)
        colour = {c.r, c.g, c.b};
    }
    const int base = static_cast<int>(out.vertices.size());
    for (unsigned v = 0; v < mesh->mNumVertices; ++v)
      out.vertices.emplace_back(mesh->mVertices[v].x, mesh->mVertices[v].y, mesh->mVertices[v].z);
    std::string name = mesh->mName.length ? mesh->mName.C_Str() : fmt::format("mesh{}", m);
    const auto part = static_cast<std::int32_t>(out.part_names.size());
    out.part_names.push_back(name);
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) continue;
      out.triangles.emplace_back(base + static_cast<int>(face.mIndices[0]), base + static_cast<int>(face.mIndices[1]),
                                 base + static_cast<int>(face.mIndices[2]));
      out.colours.push_back(colour);
      out.parts.push_back(part);
    }
  }
  if (out.triangles.empty()) throw ParseError("scene mesh has no triangles: " + path.string());
  out.validate();
  return out;
}

}  // namespace droidlet::geometry
