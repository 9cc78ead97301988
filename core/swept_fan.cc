#include "core/swept_fan.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#if defined(__SSE__)
#include <xmmintrin.h>
#endif

#include "core/float_bounds.h"

namespace coverwalk {
namespace {

static_assert(NodeIndex::kWidth == 4 && NodeIndex::kBlock == 4,
              "the filter tests four children or points per vector");

// Four floats and four lane masks (GCC / Clang vector extensions: lowered
// to SSE on x86-64, to NEON or scalar code elsewhere).
using F4 = float __attribute__((vector_size(16)));
using M4 = int32_t __attribute__((vector_size(16)));

inline F4 Load(const float* p) {
  F4 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

inline F4 Max(F4 a, F4 b) { return a > b ? a : b; }

inline unsigned Bits(M4 m) {
#if defined(__SSE__)
  return static_cast<unsigned>(_mm_movemask_ps(reinterpret_cast<__m128>(m)));
#else
  return (m[0] & 1u) | (m[1] & 2u) | (m[2] & 4u) | (m[3] & 8u);
#endif
}

void Splat(float value, float lanes[4]) {
  for (int i = 0; i < 4; ++i) lanes[i] = value;
}

// Bound on the relative rounding of one form's value and radius, several
// times the worst case of the ~16 float roundings a test meets.
constexpr double kMarginUlps = 64.0 * 0x1.0p-24;

}  // namespace

SweptFanFilter::Form SweptFanFilter::MakeForm(const Vec3& v,
                                              const Vec3& start_rel,
                                              double bound, double extra) {
  Form form;
  for (int axis = 0; axis < 3; ++axis) {
    const float component = static_cast<float>(v[axis]);
    Splat(component, form.v[axis]);
    Splat(std::abs(component), form.abs_v[axis]);
  }
  Splat(static_cast<float>(v.dot(start_rel)), form.offset);
  const double l1 = v.cwiseAbs().sum();
  Splat(FloatAtLeast(kMarginUlps *
                     (l1 * (bound + start_rel.cwiseAbs().maxCoeff()) + extra)),
        form.margin);
  return form;
}

SweptFanFilter::SweptFanFilter(const Vec3& forward, const Vec3& lateral,
                               const Vec3& normal, const Vec3& start,
                               const Vec3& move, double min_range,
                               double max_range, double cos_half_fov,
                               double sin_half_fov, const NodeIndex& index)
    : index_(index) {
  const double dn = normal.dot(move);
  const double df = forward.dot(move);
  const double dl = lateral.dot(move);
  const Vec3 start_rel = start - index.origin();
  const double bound = index.max_abs_coordinate();
  const double extra = max_range + move.norm();
  const Vec3 g = (dn > 0.0 ? 1.0 : -1.0) * normal;
  const Vec3 a = forward - (df / dn) * normal;
  const Vec3 b = lateral - (dl / dn) * normal;
  g_ = MakeForm(g, start_rel, bound, extra);
  a_ = MakeForm(a, start_rel, bound, extra);
  b_ = MakeForm(b, start_rel, bound, extra);

  const float span = FloatAtLeast(std::abs(dn));
  const float a_min = FloatAtMost(min_range * cos_half_fov);
  const float a_max = FloatAtLeast(max_range);
  const float b_max = FloatAtLeast(max_range * sin_half_fov);
  const double ma = a_.margin[0], mb = b_.margin[0], mg = g_.margin[0];
  const double reach = max_range + ma + mb;
  const double close = std::max(0.0, min_range - ma - mb);
  Splat(span, limits_.span);
  Splat(a_min, limits_.a_min);
  Splat(a_max, limits_.a_max);
  Splat(b_max, limits_.b_max);
  Splat(FloatAtLeast(reach * reach * (1.0 + 1e-5)), limits_.range_sq_max);
  Splat(FloatAtMost(close * close * (1.0 - 1e-5)), limits_.range_sq_min);
  Splat(FloatAtMost(-mg), limits_.g_lo);
  Splat(FloatAtLeast(span + mg), limits_.g_hi);
  Splat(FloatAtMost(a_min - ma), limits_.a_lo);
  Splat(FloatAtLeast(a_max + ma), limits_.a_hi);
  Splat(FloatAtMost(-b_max - mb), limits_.b_lo);
  Splat(FloatAtLeast(b_max + mb), limits_.b_hi);
  Splat(static_cast<float>(sin_half_fov), limits_.sin_h);
  Splat(static_cast<float>(cos_half_fov), limits_.cos_h);
  // A point's wedge-side values -sin(h) a +- cos(h) b are off by at most
  // sin(h) ma + cos(h) mb plus their own rounding, well within ma + mb.
  Splat(FloatAtLeast(ma + mb), limits_.w_slack);
}

namespace {

// A form's value and its radius over a box (half extents x, y, z; margin
// included), four lanes at a time.
template <class Form>
F4 Value(const Form& f, F4 x, F4 y, F4 z) {
  return Load(f.v[0]) * x + Load(f.v[1]) * y + Load(f.v[2]) * z -
         Load(f.offset);
}
template <class Form>
F4 Radius(const Form& f, F4 x, F4 y, F4 z) {
  return Load(f.abs_v[0]) * x + Load(f.abs_v[1]) * y + Load(f.abs_v[2]) * z +
         Load(f.margin);
}

}  // namespace

inline unsigned SweptFanFilter::ChildMask(const NodeIndex::Children& c) const {
  const Limits& lim = limits_;
  const F4 cx = Load(c.cx), cy = Load(c.cy), cz = Load(c.cz);
  const F4 kx = Load(c.kx), ky = Load(c.ky), kz = Load(c.kz);
  const F4 g = Value(g_, cx, cy, cz), gr = Radius(g_, kx, ky, kz);
  M4 ok = (g + gr >= 0.0f) & (g - gr <= Load(lim.span));
  const F4 a = Value(a_, cx, cy, cz), ar = Radius(a_, kx, ky, kz);
  ok &= (a + ar >= Load(lim.a_min)) & (a - ar <= Load(lim.a_max));
  const F4 b = Value(b_, cx, cy, cz), br = Radius(b_, kx, ky, kz);
  const F4 b_max = Load(lim.b_max);
  ok &= (b - br <= b_max) & (b + br >= -b_max);
  // Wedge sides -sin(h) a +- cos(h) b <= 0 somewhere on the box's (a, b)
  // rectangle (ar, br include the margins).
  const F4 sin_h = Load(lim.sin_h), cos_h = Load(lim.cos_h);
  const F4 a_far = -sin_h * (a + ar);
  ok &= (a_far + cos_h * (b - br) <= 0.0f) & (a_far - cos_h * (b + br) <= 0.0f);
  // The box's (a, b) rectangle must come within max range of the apex.
  const F4 zero = {0.0f, 0.0f, 0.0f, 0.0f};
  const F4 qa = Max(a - ar, zero);
  const F4 qb = Max(Max(b - br, -b - br), zero);
  ok &= qa * qa + qb * qb <= Load(lim.range_sq_max);
  return Bits(ok);
}

inline unsigned SweptFanFilter::PointMask(const NodeIndex::Block& block) const {
  const Limits& lim = limits_;
  const F4 px = Load(block.x), py = Load(block.y), pz = Load(block.z);
  const F4 g = Value(g_, px, py, pz);
  M4 ok = (g >= Load(lim.g_lo)) & (g <= Load(lim.g_hi));
  const F4 a = Value(a_, px, py, pz);
  ok &= (a >= Load(lim.a_lo)) & (a <= Load(lim.a_hi));
  const F4 b = Value(b_, px, py, pz);
  ok &= (b >= Load(lim.b_lo)) & (b <= Load(lim.b_hi));
  const F4 a_side = -Load(lim.sin_h) * a, b_side = Load(lim.cos_h) * b;
  const F4 w_slack = Load(lim.w_slack);
  ok &= (a_side + b_side <= w_slack) & (a_side - b_side <= w_slack);
  const F4 range_sq = a * a + b * b;
  ok &= (range_sq <= Load(lim.range_sq_max)) &
        (range_sq >= Load(lim.range_sq_min));
  return Bits(ok);
}

int64_t SweptFanFilter::Collect(std::vector<Candidate>* out) const {
  int64_t tested = 0;
  index_.VisitWide(
      [&](const NodeIndex::Children& children) { return ChildMask(children); },
      [&](const NodeIndex::LeafPoints& leaf) {
        // Branch-free compaction: every lane is written, the kept ones
        // advance the end.
        size_t n = out->size();
        out->resize(n +
                    static_cast<size_t>(leaf.num_blocks) * NodeIndex::kBlock);
        Candidate* slots = out->data();
        for (int32_t b = 0; b < leaf.num_blocks; ++b) {
          const NodeIndex::Block& block = leaf.blocks[b];
          unsigned mask = PointMask(block);
          const int32_t rest = leaf.count - b * NodeIndex::kBlock;
          if (rest < NodeIndex::kBlock) mask &= (1u << rest) - 1u;
          const Vec3* positions = leaf.points + b * NodeIndex::kBlock;
          if (mask != 0) {
            __builtin_prefetch(positions);
            __builtin_prefetch(reinterpret_cast<const char*>(positions) + 64);
          }
          for (int j = 0; j < NodeIndex::kBlock; ++j) {
            slots[n] = {block.id[j], positions + j};
            n += (mask >> j) & 1u;
          }
        }
        out->resize(n);
        tested += leaf.count;
      });
  return tested;
}

}  // namespace coverwalk
