// Mesh files through assimp: STL (ASCII and binary), OBJ, PLY, OFF, COLLADA
// and whatever else assimp reads. Loading scales, transforms, crops and
// cleans, and reports what it did.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/mesh_cleaning.h"
#include "core/mesh_topology.h"
#include "core/triangle_mesh.h"

namespace coverwalk {

struct MeshLoadOptions {
  // File units to metres (e.g. 0.001 for a file in millimetres). > 0.
  double scale = 1.0;
  // Rigid transform applied after scaling: p -> transform * (scale * p).
  Eigen::Isometry3d transform = Eigen::Isometry3d::Identity();
  // When set, only triangles whose three vertices lie in this box (after
  // scale and transform, metres) are kept.
  std::optional<Aabb> crop_box;
  // Names of the assimp sub-meshes to keep; empty keeps them all. A name that
  // matches no sub-mesh is an error that lists the names present.
  std::vector<std::string> submeshes;
  MeshCleaningOptions cleaning;

  bool IsValid(std::string* error) const;
};

struct LoadedMesh {
  std::string path;
  TriangleMesh mesh;                      // cleaned, metres
  std::vector<std::string> submesh_names; // every sub-mesh in the file
  int64_t cropped_triangles = 0;          // removed by crop_box
  MeshCleaningReport cleaning;
  MeshTopologyReport topology;            // of the cleaned mesh
  std::vector<std::string> warnings;      // e.g. "open mesh: 149 boundary edges"
};

// Throws InputError naming the file for a missing, unreadable, empty or
// corrupt file, invalid options or a crop that keeps no triangle.
LoadedMesh LoadMesh(const std::string& path, const MeshLoadOptions& options);

}  // namespace coverwalk
