// Mesh files through assimp: STL (ASCII and binary), OBJ, PLY, OFF, COLLADA
// and whatever else assimp reads. Loading scales, transforms, crops and
// cleans, and reports what it did.
//
// The steps, in order:
//   1. Read with assimp (polygons triangulated; points and lines skipped and
//      reported in `warnings`). Each sub-mesh (aiMesh) is placed by the
//      transforms of the scene nodes that reference it, so a COLLADA node's
//      <translate> or <matrix> is honoured, and so is COLLADA's <unit>
//      (assimp folds it into the root node). COLLADA's <up_axis> is NOT
//      applied: coordinates stay as in the file (z up for Z_UP files, which is
//      this project's convention); rotate a Y_UP file with `transform`.
//      COLLADA sub-meshes are named by their geometry's `name` attribute.
//      assimp holds coordinates in single precision.
//   2. p -> transform * (scale * p) on every vertex.
//   3. Crop: drop triangles with a vertex outside `crop_box`.
//   4. CleanMesh with `cleaning` (weld, degenerate, duplicate, unused).
//   5. Topology of the cleaned mesh; open or non-manifold -> a warning.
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
  TriangleMesh mesh;                       // cleaned, metres
  std::vector<std::string> submesh_names;  // every sub-mesh in the file
  int64_t cropped_triangles = 0;           // removed by crop_box
  MeshCleaningReport cleaning;
  MeshTopologyReport topology;  // of the cleaned mesh
  // Of the welded mesh before degenerate and duplicate triangles are dropped
  // (after the crop): the file's topology as read, the facts SOURCES.md-style
  // checks state.
  MeshTopologyReport welded_topology;
  std::vector<std::string> warnings;  // e.g. "open mesh: 149 boundary edges"

  // Several lines: file, sub-meshes, crop, cleaning, topology, warnings.
  std::string Report() const;
};

// Throws InputError naming the file for a missing, unreadable, empty or
// corrupt file, invalid options (with the IsValid message), an unknown
// sub-mesh name (listing the names present), a file or selection without
// triangles, a crop that keeps no triangle, or nothing left after cleaning.
LoadedMesh LoadMesh(const std::string& path, const MeshLoadOptions& options);

}  // namespace coverwalk
