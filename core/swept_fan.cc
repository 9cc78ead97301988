#include "core/swept_fan.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#if defined(__SSE__)
#include <xmmintrin.h>
#endif

namespace coverwalk {
namespace {

static_assert(NodeIndex::kWidth == 4 && NodeIndex::kBlock == 4,
              "the filter tests four children or points per vector");

// Four floats and four lane masks (GCC / Clang vector extensions: lowered
// to SSE on x86-64, to NEON or scalar code elsewhere).
using F4 = float __attribute__((vector_size(16)));
using M4 = int32_t __attribute__((vector_size(16)));

F4 Load(const float* p) {
  F4 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

F4 Max(F4 a, F4 b) { return a > b ? a : b; }

unsigned Bits(M4 m) {
#if defined(__SSE__)
  return static_cast<unsigned>(_mm_movemask_ps(reinterpret_cast<__m128>(m)));
#else
  return (m[0] & 1u) | (m[1] & 2u) | (m[2] & 4u) | (m[3] & 8u);
#endif
}

// A float >= x (<= x): x moved outwards by 2^-20 of itself before the
// conversion, which rounds by at most 2^-24 of it (no libm call).
float Up(double x) { return static_cast<float>(x + std::abs(x) * 0x1.0p-20); }
float Down(double x) {
  return static_cast<float>(x - std::abs(x) * 0x1.0p-20);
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
    form.v[axis] = static_cast<float>(v[axis]);
    form.abs_v[axis] = std::abs(form.v[axis]);
  }
  form.offset = static_cast<float>(v.dot(start_rel));
  const double l1 = v.cwiseAbs().sum();
  form.margin = Up(
      kMarginUlps * (l1 * (bound + start_rel.cwiseAbs().maxCoeff()) + extra));
  return form;
}

SweptFanFilter::SweptFanFilter(const Vec3& forward, const Vec3& lateral,
                               const Vec3& normal, const Vec3& start,
                               const Vec3& move, double min_range,
                               double max_range, double cos_half_fov,
                               double sin_half_fov, const NodeIndex& index) {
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
  w1_ = MakeForm(-sin_half_fov * a + cos_half_fov * b, start_rel, bound, extra);
  w2_ = MakeForm(-sin_half_fov * a - cos_half_fov * b, start_rel, bound, extra);
  span_ = Up(std::abs(dn));
  a_min_ = Down(min_range * cos_half_fov);
  a_max_ = Up(max_range);
  b_max_ = Up(max_range * sin_half_fov);
  const double reach = max_range + a_.margin + b_.margin;
  range_sq_max_ = Up(reach * reach * (1.0 + 1e-5));
  const double close = std::max(0.0, min_range - a_.margin - b_.margin);
  range_sq_min_ = Down(close * close * (1.0 - 1e-5));
}

unsigned SweptFanFilter::ChildMask(const NodeIndex::Children& c) const {
  const F4 cx = Load(c.cx), cy = Load(c.cy), cz = Load(c.cz);
  const F4 kx = Load(c.kx), ky = Load(c.ky), kz = Load(c.kz);
  auto value = [&](const Form& f) {
    return f.v[0] * cx + f.v[1] * cy + f.v[2] * cz - f.offset;
  };
  auto radius = [&](const Form& f) {
    return f.abs_v[0] * kx + f.abs_v[1] * ky + f.abs_v[2] * kz + f.margin;
  };
  const F4 g = value(g_), gr = radius(g_);
  M4 ok = (g + gr >= 0.0f) & (g - gr <= span_);
  const F4 a = value(a_), ar = radius(a_);
  ok &= (a + ar >= a_min_) & (a - ar <= a_max_);
  const F4 b = value(b_), br = radius(b_);
  ok &= (b - br <= b_max_) & (b + br >= -b_max_);
  ok &= value(w1_) - radius(w1_) <= 0.0f;
  ok &= value(w2_) - radius(w2_) <= 0.0f;
  // The box's (a, b) rectangle must come within max range of the apex.
  const F4 zero = {0.0f, 0.0f, 0.0f, 0.0f};
  const F4 qa = Max(a - ar, zero);
  const F4 qb = Max(Max(b - br, -b - br), zero);
  ok &= qa * qa + qb * qb <= range_sq_max_;
  return Bits(ok);
}

unsigned SweptFanFilter::BlockMask(const float* x, const float* y,
                                   const float* z) const {
  const F4 px = Load(x), py = Load(y), pz = Load(z);
  auto value = [&](const Form& f) {
    return f.v[0] * px + f.v[1] * py + f.v[2] * pz - f.offset;
  };
  const F4 g = value(g_);
  M4 ok = (g >= -g_.margin) & (g <= span_ + g_.margin);
  const F4 a = value(a_);
  ok &= (a >= a_min_ - a_.margin) & (a <= a_max_ + a_.margin);
  const F4 b = value(b_);
  ok &= (b <= b_max_ + b_.margin) & (b >= -b_max_ - b_.margin);
  ok &= value(w1_) <= w1_.margin;
  ok &= value(w2_) <= w2_.margin;
  const F4 range_sq = a * a + b * b;
  ok &= (range_sq <= range_sq_max_) & (range_sq >= range_sq_min_);
  return Bits(ok);
}

}  // namespace coverwalk
