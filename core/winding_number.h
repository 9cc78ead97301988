// The generalised winding number of a triangle soup (Jacobson, Kavan and
// Sorkine-Hornung, "Robust inside-outside segmentation using generalized
// winding numbers", SIGGRAPH 2013): the sum of the triangles' signed solid
// angles seen from a point, over 4 pi. About 1 inside a closed,
// outward-oriented part and 0 outside it, with a jump of 1 across every
// surface; for open or non-manifold parts it degrades smoothly (fractional
// values inside an open pipe or near a hole). Parts add up: inside two
// overlapping closed parts it is about 2.
#pragma once

#include <span>

#include "core/geometry.h"
#include "core/triangle_mesh.h"

namespace coverwalk {

// Each triangle's signed solid angle by Van Oosterom and Strackee's formula,
// summed in double over every triangle: O(triangles). Exact up to rounding
// away from the surface; on a triangle's plane its own term is 0.
double WindingNumber(const TriangleMesh& mesh, const Vec3& p);
// The same over the triangles listed (indices into mesh.triangles) only.
double WindingNumber(const TriangleMesh& mesh,
                     std::span<const int32_t> triangles, const Vec3& p);

}  // namespace coverwalk
