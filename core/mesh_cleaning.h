// Repairs of what real meshes carry: duplicate vertices, degenerate and
// duplicate triangles, unused vertices.
#pragma once

#include <cstdint>
#include <string>

#include "core/triangle_mesh.h"

namespace coverwalk {

struct MeshCleaningOptions {
  // Vertices closer than this are welded into one [m, after unit scaling].
  // 0 welds only exactly equal coordinates (what STL files need).
  double weld_tolerance = 0.0;
  // A triangle whose area is below this is degenerate and dropped [m^2].
  // Triangles with a repeated vertex index (after welding) always are.
  double min_triangle_area = 1e-12;

  bool IsValid(std::string* error) const;
};

struct MeshCleaningReport {
  int64_t input_vertices = 0;
  int64_t input_triangles = 0;
  int64_t welded_vertices = 0;       // vertices merged into another one
  int64_t degenerate_triangles = 0;  // dropped: repeated index or tiny area
  int64_t duplicate_triangles = 0;   // dropped: same three vertices as a kept
                                     // triangle, in either orientation
  int64_t unused_vertices = 0;       // dropped: referenced by no triangle
  int64_t output_vertices = 0;
  int64_t output_triangles = 0;

  bool changed() const {
    return welded_vertices + degenerate_triangles + duplicate_triangles +
               unused_vertices > 0;
  }
  std::string OneLine() const;
};

// Welds, drops degenerate and duplicate triangles (keeping the first of each
// duplicate group, in input order), then drops unused vertices. Kept
// triangles keep their input order and winding. Deterministic.
TriangleMesh CleanMesh(const TriangleMesh& mesh,
                       const MeshCleaningOptions& options,
                       MeshCleaningReport* report);

}  // namespace coverwalk
