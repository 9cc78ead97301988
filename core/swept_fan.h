// The volume a zero-thickness sonar fan sweeps along one arc, as a
// conservative single-precision filter over a NodeIndex: four tree children
// or four leaf points per test, a few vector instructions each.
//
// Fan frame (f, l, n) at the arc start p_u, the move dp = p_v - p_u, not
// parallel to the fan plane (dn = n.dp != 0). A point s crosses the plane at
// t* = n.(s - p_u) / dn, and there its offset d = s - p(t*) lies in the plane
// with fan coordinates
//   a = f.d = F.(s - p_u),  F = f - (df / dn) n,
//   b = l.d = L.(s - p_u),  L = l - (dl / dn) n,
// so |d|^2 = a^2 + b^2: the swept volume is the prism of the fan's annular
// wedge W = {(a, b) : min_range <= |(a, b)| <= max_range, |b| <= tan(h) a}
// (h the half field of view) sheared along the move, between the planes
// g = G.(s - p_u) = 0 and g = |dn| (G = sign(dn) n). All three coordinates
// are linear in s, so over a box c +- k each lies within V.(c - p_u) +-
// |V|.k, and a box can hold a point of the volume only if those ranges meet
// [0, |dn|], the wedge's bounding box, both wedge sides and the max-range
// disc.
//
// Single precision with margins: every comparison is widened by a bound on
// the rounding of the float data (NodeIndex's centres, half extents and
// points relative to its origin) and of the float arithmetic, so that a node
// the exact double-precision test accepts always passes. The filter only
// prunes; the caller tests the survivors exactly.
#pragma once

#include <cstdint>
#include <vector>

#include "core/geometry.h"
#include "core/node_index.h"

namespace coverwalk {

class SweptFanFilter {
 public:
  // `forward`, `lateral`, `normal`: the fan frame; `cos_half_fov`,
  // `sin_half_fov`: of half the field of view; requires normal.dp != 0.
  // Keeps a reference to `index`.
  SweptFanFilter(const Vec3& forward, const Vec3& lateral, const Vec3& normal,
                 const Vec3& start, const Vec3& move, double min_range,
                 double max_range, double cos_half_fov, double sin_half_fov,
                 const NodeIndex& index);

  // A leaf point that passed: its id and exact position (in the index).
  struct Candidate {
    int32_t id;
    const Vec3* position;
  };
  // Walks the index and appends every point that may lie in the swept
  // volume to `out` (tree order; their exact positions are prefetched).
  // Returns the number of leaf points tested.
  int64_t Collect(std::vector<Candidate>* out) const;

 private:
  // One linear coordinate V.(s - p_u) in single precision: V, |V| and
  // V.(p_u - origin), each repeated in four lanes; `margin` bounds its
  // rounding error.
  struct alignas(16) Form {
    float v[3][4];
    float abs_v[3][4];
    float offset[4];
    float margin[4];
  };
  // `start_rel` = p_u - origin; `bound` = max |coordinate| of the index's
  // float data; `extra` = other magnitudes the comparisons meet.
  static Form MakeForm(const Vec3& v, const Vec3& start_rel, double bound,
                       double extra);
  // Bit j set: child j may hold a point of the swept volume / point j of
  // the block may lie in it (conservative; the walk's inner tests).
  unsigned ChildMask(const NodeIndex::Children& children) const;
  unsigned PointMask(const NodeIndex::Block& block) const;

  const NodeIndex& index_;
  Form g_, a_, b_;  // crossing depth, along and across the fan
  // Thresholds, each in four lanes: g_lo ... b_hi are for points (with the
  // margins folded in), the others for boxes.
  struct alignas(16) Limits {
    float span[4];                       // |dn|
    float a_min[4], a_max[4], b_max[4];  // the wedge's bounding box
    float range_sq_max[4];               // (max_range + margins)^2, rounded up
    float range_sq_min[4];  // (min_range - margins)^2, rounded down
    float g_lo[4], g_hi[4], a_lo[4], a_hi[4], b_lo[4], b_hi[4];
    float sin_h[4], cos_h[4];  // of half the field of view
    float w_slack[4];          // rounding of a point's wedge-side values
  } limits_;
};

}  // namespace coverwalk
