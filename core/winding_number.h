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
#include <vector>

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

// An approximation of WindingNumber for many queries on one mesh, after
// Barill, Dickson, Schmidt, Levin and Jacobson, "Fast winding numbers for
// soups and clouds" (SIGGRAPH 2018), first order: a bounding-sphere tree over
// the triangles; a cluster seen from farther than `accuracy` x its radius
// contributes its dipole A . (c - q) / (4 pi |c - q|^3) (A the sum of its
// triangles' area vectors, c their area-weighted centroid), nearer clusters
// are opened and their triangles summed exactly. The error is not bounded:
// use it to discard queries whose value is far from a threshold, and
// WindingNumber to decide the rest. Deterministic; thread-safe queries.
class FastWindingNumber {
 public:
  explicit FastWindingNumber(const TriangleMesh& mesh, double accuracy = 3.0);
  double operator()(const Vec3& q) const;
  // The triangles of every leaf whose bounding sphere comes within `radius`
  // of q (a superset of those within radius; ascending leaf order).
  std::vector<int32_t> TrianglesNear(const Vec3& q, double radius) const;

 private:
  struct Cluster {
    Vec3 centre = Vec3::Zero();  // area-weighted centroid
    Vec3 area = Vec3::Zero();    // sum of the triangles' area vectors
    double radius = 0.0;         // every corner within it of `centre`
    int32_t first = 0;           // leaves: triangles order_[first, last)
    int32_t last = 0;
    int32_t left = -1;  // children (-1 for a leaf)
    int32_t right = -1;
  };
  int32_t Build(int32_t first, int32_t last, std::vector<Vec3>& centroids);

  const TriangleMesh& mesh_;
  double accuracy_;
  std::vector<int32_t> order_;
  std::vector<Cluster> clusters_;
};

// WindingNumber(mesh, points[i]) for every point, on `threads` threads
// (0 = all cores); the same values whatever the thread count.
std::vector<double> WindingNumbers(const TriangleMesh& mesh,
                                   std::span<const Vec3> points, int threads);

}  // namespace coverwalk
