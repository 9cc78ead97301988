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
  // A triangle whose area is at most this is degenerate and dropped [m^2].
  // The default drops only zero-area (collinear) triangles: thin slivers
  // often fill cracks of real meshes, and dropping them would open the
  // surface. Triangles with a repeated vertex index (after welding) are
  // always degenerate.
  double min_triangle_area = 0.0;
  // A triangle and its reverse (same three vertices, opposite winding)
  // enclose nothing: they are a zero-thickness fin or a folded flap, and
  // keeping one of them leaves boundary and non-manifold edges where the
  // surface was closed without both. When true, such opposite pairs are both
  // dropped (counted in cancelled_triangles); what is left of the group is
  // treated as duplicates (the first one kept). When false, the first of the
  // group is kept whatever its members' windings. The propeller mesh in
  // shared/meshes/ is closed only with this on.
  bool cancel_opposite_pairs = false;

  bool IsValid(std::string* error) const;
};

struct MeshCleaningReport {
  int64_t input_vertices = 0;
  int64_t input_triangles = 0;
  int64_t welded_vertices = 0;       // vertices merged into another one
  int64_t degenerate_triangles = 0;  // dropped: repeated index or tiny area
  int64_t duplicate_triangles = 0;   // dropped: same three vertices as a kept
                                     // triangle, in either orientation
  int64_t cancelled_triangles = 0;   // dropped: both members of opposite
                                     // pairs (cancel_opposite_pairs only)
  int64_t unused_vertices = 0;       // dropped: referenced by no triangle
  int64_t output_vertices = 0;
  int64_t output_triangles = 0;

  bool changed() const {
    return welded_vertices > 0 || degenerate_triangles > 0 ||
           duplicate_triangles > 0 || cancelled_triangles > 0 ||
           unused_vertices > 0;
  }
  std::string OneLine() const;
};

// Welds, drops degenerate and duplicate triangles (keeping the first of each
// duplicate group, in input order), then drops unused vertices. Kept
// triangles keep their input order and winding. Deterministic.
//
// Welding (see WeldVertices) runs first, so "repeated index", "area" and
// "same three vertices" are judged on the welded mesh. Degenerate triangles
// are dropped before duplicates are looked for: a copy of a degenerate
// triangle counts as degenerate, not as a duplicate. The output vertices are
// the welded representatives still used, in input order. Counts add up:
// output_vertices = input_vertices - welded_vertices - unused_vertices and
// output_triangles = input_triangles - degenerate - duplicate - cancelled.
// `report` may be null. Preconditions (checked, abort): valid options,
// indices in range, finite coordinates.
TriangleMesh CleanMesh(const TriangleMesh& mesh,
                       const MeshCleaningOptions& options,
                       MeshCleaningReport* report);

// The first step of CleanMesh alone. Every vertex is mapped to a
// representative and every triangle is re-indexed; no triangle is dropped, so
// the result may hold degenerate and duplicate triangles (this is the mesh a
// file "really" describes, e.g. an STL triangle soup with shared corners).
// The result's vertices are the representatives, in input order.
//   weld_tolerance == 0: vertices with exactly equal coordinates are one
//     (+0.0 and -0.0 are equal).
//   weld_tolerance > 0: greedy clustering in input order on a uniform grid
//     (cell >= tolerance, so only the 27 cells around a vertex can hold a
//     match): a vertex joins the nearest earlier representative within
//     `weld_tolerance` (Euclidean, inclusive; ties go to the earlier one),
//     else it becomes a representative itself. Representatives keep their
//     own position (no averaging), so no vertex moves by more than the
//     tolerance; chains longer than the tolerance are not collapsed.
// `welded_vertices` (may be null) receives the number of vertices merged
// into another one.
TriangleMesh WeldVertices(const TriangleMesh& mesh, double weld_tolerance,
                          int64_t* welded_vertices);

}  // namespace coverwalk
