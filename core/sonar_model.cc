#include "core/sonar_model.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/check.h"
#include "core/errors.h"
#include "core/swept_fan.h"

namespace coverwalk {
namespace {

// Relative size below which n.(p_v - p_u) counts as zero: the move is
// parallel to the fan plane.
constexpr double kParallelTolerance = 1e-12;

bool Finite(double x) { return std::isfinite(x); }

// One pose found: the node, the time on the arc, and the node's position
// (in the index, which outlives the call).
struct Crossing {
  int32_t node;
  double t;
  const Vec3* position;
};

// Sorts keys node << 32 | i (node < num_nodes, i ascending as generated):
// insertion sort for a few, else a stable radix sort on the node bits in
// 6-bit digits (the low half needs no pass: equal nodes keep the order of
// i). Small digits keep the per-pass histogram cheap for the usual tens to
// hundreds of keys.
void SortKeys(int32_t num_nodes, std::vector<uint64_t>* keys) {
  const size_t n = keys->size();
  uint64_t* k = keys->data();
  if (n <= 32) {
    for (size_t i = 1; i < n; ++i) {
      const uint64_t key = k[i];
      size_t j = i;
      for (; j > 0 && k[j - 1] > key; --j) k[j] = k[j - 1];
      k[j] = key;
    }
    return;
  }
  constexpr int kDigit = 6;
  constexpr uint64_t kMask = (1u << kDigit) - 1u;
  thread_local std::vector<uint64_t> scratch;
  scratch.resize(n);
  uint64_t* from = k;
  uint64_t* to = scratch.data();
  const uint64_t largest = static_cast<uint64_t>(std::max(num_nodes - 1, 0));
  for (int shift = 32; shift < 64 && (largest >> (shift - 32)) != 0;
       shift += kDigit) {
    size_t count[kMask + 2] = {};
    for (size_t i = 0; i < n; ++i) ++count[((from[i] >> shift) & kMask) + 1];
    for (uint64_t d = 0; d <= kMask; ++d) count[d + 1] += count[d];
    for (size_t i = 0; i < n; ++i) {
      to[count[(from[i] >> shift) & kMask]++] = from[i];
    }
    std::swap(from, to);
  }
  if (from != k) std::copy(from, from + n, k);
}

}  // namespace

bool SonarOptions::IsValid(std::string* error) const {
  std::ostringstream out;
  if (!Finite(field_of_view_deg) || field_of_view_deg <= 0.0 ||
      field_of_view_deg >= 180.0) {
    out << "field_of_view_deg must be in (0, 180), got " << field_of_view_deg;
  } else if (!Finite(min_range) || min_range < 0.0) {
    out << "min_range must be >= 0 m, got " << min_range;
  } else if (!Finite(max_range) || max_range <= min_range) {
    out << "max_range must be > min_range (" << min_range << " m), got "
        << max_range;
  } else if (!Finite(beam_thickness) || beam_thickness < 0.0) {
    out << "beam_thickness must be >= 0 m, got " << beam_thickness;
  } else if (thickness_samples < 1) {
    out << "thickness_samples must be >= 1, got " << thickness_samples;
  } else if (!Finite(max_incidence_deg) || max_incidence_deg <= 0.0 ||
             max_incidence_deg > 90.0) {
    out << "max_incidence_deg must be in (0, 90], got " << max_incidence_deg;
  }
  if (error != nullptr) *error = out.str();
  return out.str().empty();
}

SonarFrame SonarFrame::FromYawPitch(double yaw, double pitch) {
  const double cy = std::cos(yaw), sy = std::sin(yaw);
  const double cp = std::cos(pitch), sp = std::sin(pitch);
  SonarFrame frame;
  frame.forward = Vec3(cp * cy, cp * sy, sp);
  frame.lateral = Vec3(-sy, cy, 0.0);
  frame.normal = frame.forward.cross(frame.lateral);
  return frame;
}

ObserveStats& ObserveStats::operator+=(const ObserveStats& other) {
  arcs += other.arcs;
  candidates += other.candidates;
  in_fan += other.in_fan;
  rays += other.rays;
  observed += other.observed;
  return *this;
}

SonarModel::SonarModel(const SonarOptions& options, const Structure& structure,
                       const NodeIndex& index, const RayCaster& rays)
    : options_(options), structure_(structure), index_(index), rays_(rays) {
  std::string error;
  if (!options_.IsValid(&error)) throw InputError("sonar: " + error);
  CW_CHECK(index_.size() == structure_.size(),
           "NodeIndex must be built over the structure's nodes");
  const double half_fov = 0.5 * DegToRad(options_.field_of_view_deg);
  cos_half_fov_ = std::cos(half_fov);
  sin_half_fov_ = std::sin(half_fov);
  tan_half_fov_ = std::tan(half_fov);
  cos_max_incidence_ = std::cos(DegToRad(options_.max_incidence_deg));
}

// Range, field of view and incidence of the node at `s` from sensor
// position p; the slab condition is the caller's. The node record is read
// only for the incidence limit (its normal).
inline bool SonarModel::InFanAt(const SonarFrame& frame, const Vec3& p,
                                const Vec3& s, int32_t node) const {
  const Vec3 d = s - p;
  const double range_sq = d.squaredNorm();
  if (range_sq <= 0.0 || range_sq < options_.min_range * options_.min_range ||
      range_sq > options_.max_range * options_.max_range) {
    return false;
  }
  // |atan2(l.d, f.d)| <= fov / 2 with fov < 180 deg is f.d > 0 and
  // |l.d| <= tan(fov / 2) f.d.
  const double along = frame.forward.dot(d);
  const double across = frame.lateral.dot(d);
  if (!(along > 0.0) || std::abs(across) > tan_half_fov_ * along) return false;
  if (options_.limit_incidence &&
      -d.dot(structure_.nodes[node].normal) <
          cos_max_incidence_ * std::sqrt(range_sq)) {
    return false;
  }
  return true;
}

bool SonarModel::InFan(const SonarPose& pose, int32_t node) const {
  CW_CHECK(node >= 0 && node < structure_.size(), "node id out of range");
  const SonarFrame frame = SonarFrame::FromYawPitch(pose.yaw, pose.pitch);
  const Vec3 d = structure_.nodes[node].position - pose.position;
  // A zero-thickness fan is a plane: allow round-off only.
  const double slab = std::max(0.5 * options_.beam_thickness,
                               1e-9 * std::max(1.0, d.norm()));
  if (std::abs(frame.normal.dot(d)) > slab) return false;
  return InFanAt(frame, pose.position, structure_.nodes[node].position, node);
}

bool SonarModel::Sees(const SonarPose& pose, int32_t node) const {
  return InFan(pose, node) &&
         !rays_.Occluded(pose.position, structure_.nodes[node].position);
}

std::vector<int32_t> SonarModel::ObserveArc(const Configuration& from,
                                            const Configuration& to,
                                            ObserveStats* stats) const {
  return ObserveArc(from, to, ArcYaw(from.position, to.position, 0.0), stats);
}

void SonarModel::SweptFanPoses(const Configuration& from,
                               const Configuration& to, double yaw,
                               std::vector<int32_t>* nodes,
                               std::vector<Vec3>* positions,
                               ObserveStats* stats,
                               std::vector<Vec3>* targets) const {
  nodes->clear();
  positions->clear();
  if (targets != nullptr) targets->clear();
  const SonarFrame frame = SonarFrame::FromYawPitch(yaw, to.pitch);
  const Vec3& pu = from.position;
  const Vec3 dp = to.position - pu;
  const double denom = frame.normal.dot(dp);
  const double half_thickness = 0.5 * options_.beam_thickness;
  const bool parallel = std::abs(denom) <= kParallelTolerance * dp.norm();
  if (parallel && half_thickness == 0.0) return;

  // With a beam thickness the walk uses this scalar, double-precision test
  // of each tree child (a plane fan takes the vectorised SweptFanFilter,
  // below). The swept fan is V = {p_u + t dp + a f + b l : t in [0, 1],
  // (a, b) in W}, W the fan's annular wedge, thickened by h/2 along n. In
  // the fan frame (f, l, n) at p_u a point has coordinates (alpha, beta,
  // gamma); the plane at time t is gamma = t dn, and there the point sits
  // at e(t) = (alpha - t df, beta - t dl) from the apex.
  //
  // A tree node's points lie in its sphere (c, rho) and in its box
  // c +- k (half extents k), so along a unit axis u their coordinate
  // u.(s - p_u) is within
  //   r(u) = min(rho, |u_x| k_x + |u_y| k_y + |u_z| k_z)
  // of u.(c - p_u) (the box term is much the tighter for thin, flat patches
  // of hull). With r_n, r_f, r_l, r_w1, r_w2 for u = n, f, l and the
  // wedge-side normals w1,2 = -sin(h) f +- cos(h) l (h the half fov), a node
  // can meet V only if
  //   - its gamma range [gamma - r_n, gamma + r_n] meets [0, dn] (+- h/2);
  //   - over the times T = [t0, t1] that gamma range allows (a point at
  //     gamma_s is in the slab at t with |gamma_s - t dn| <= h/2), some point
  //     of e(T), moved by at most the node's in-plane radius
  //     r_p = min(rho, sqrt(r_f^2 + r_l^2)), is in W. Each condition below is
  //     linear (or convex) in t, so it is checked at t0 and t1 or on the
  //     2-D segment e(t0) e(t1) of the node's centre:
  //       * alpha >= 0 (W lies in front of the apex, fov < 180 deg):
  //         max(a0, a1) + r_f >= 0;
  //       * both wedge sides w.e <= 0: min(w.e(t0), w.e(t1)) <= r_w;
  //       * |e| <= max_range: dist(apex, segment) <= max_range + r_p.
  // These are necessary conditions only: the nodes themselves are tested
  // exactly below.
  const double dn = denom;
  const double df = frame.forward.dot(dp);
  const double dl = frame.lateral.dot(dp);
  const double r_max = options_.max_range;
  const double sin_h = sin_half_fov_;
  const double cos_h = cos_half_fov_;
  const double gamma_lo = std::min(0.0, dn) - half_thickness;
  const double gamma_hi = std::max(0.0, dn) + half_thickness;
  const Vec3 abs_n = frame.normal.cwiseAbs();
  const Vec3 abs_f = frame.forward.cwiseAbs();
  const Vec3 abs_l = frame.lateral.cwiseAbs();
  const Vec3 abs_w1 =
      (-sin_h * frame.forward + cos_h * frame.lateral).cwiseAbs();
  const Vec3 abs_w2 =
      (-sin_h * frame.forward - cos_h * frame.lateral).cwiseAbs();
  auto may_intersect = [&](const Vec3& c, double rho, const Vec3& k) {
    const Vec3 d = c - pu;
    const double gamma = frame.normal.dot(d);
    const double r_n = std::min(rho, abs_n.dot(k));
    if (gamma + r_n < gamma_lo || gamma - r_n > gamma_hi) return false;
    double t0 = 0.0, t1 = 1.0;
    if (!parallel) {
      const double a = (gamma - r_n - half_thickness) / dn;
      const double b = (gamma + r_n + half_thickness) / dn;
      t0 = std::max(0.0, std::min(a, b));
      t1 = std::min(1.0, std::max(a, b));
      if (t0 > t1) return false;
    }
    const double alpha = frame.forward.dot(d), beta = frame.lateral.dot(d);
    const double a0 = alpha - t0 * df, b0 = beta - t0 * dl;
    const double a1 = alpha - t1 * df, b1 = beta - t1 * dl;
    const double r_f = std::min(rho, abs_f.dot(k));
    if (std::max(a0, a1) + r_f < 0.0) return false;
    // Wedge sides: -a sin h + b cos h <= 0 and -a sin h - b cos h <= 0.
    if (std::min(-a0 * sin_h + b0 * cos_h, -a1 * sin_h + b1 * cos_h) >
        std::min(rho, abs_w1.dot(k))) {
      return false;
    }
    if (std::min(-a0 * sin_h - b0 * cos_h, -a1 * sin_h - b1 * cos_h) >
        std::min(rho, abs_w2.dot(k))) {
      return false;
    }
    // Distance from the apex to the segment e(t0) e(t1) against max range.
    const double ea = a1 - a0, eb = b1 - b0;
    const double len_sq = ea * ea + eb * eb;
    double u = len_sq > 0.0 ? -(a0 * ea + b0 * eb) / len_sq : 0.0;
    u = std::clamp(u, 0.0, 1.0);
    const double qa = a0 + u * ea, qb = b0 + u * eb;
    const double r_l = std::min(rho, abs_l.dot(k));
    // sqrt rather than std::hypot: no overflow at these magnitudes, and
    // hypot is a slow libm call.
    const double reach =
        r_max + std::min(rho, std::sqrt(r_f * r_f + r_l * r_l));
    return qa * qa + qb * qb <= reach * reach;
  };

  int64_t candidates = 0;
  // Poses found, in the order tested: node, time and the node's position.
  thread_local std::vector<Crossing> crossings;
  crossings.clear();
  // The exact test of one candidate node at `position`.
  auto test_node = [&](int32_t node, const Vec3& position) {
    const double c = frame.normal.dot(position - pu);
    if (half_thickness == 0.0) {
      const double t_star = c / denom;
      if (t_star < 0.0 || t_star > 1.0) return;
      if (InFanAt(frame, pu + t_star * dp, position, node)) {
        crossings.push_back({node, t_star, &position});
      }
      return;
    }
    // Slab: |c - t denom| <= h / 2 for t in [t0, t1] within [0, 1]. Poses
    // tested: t* clipped to the interval, then `thickness_samples` evenly
    // spaced times in it.
    double t0 = 0.0, t1 = 1.0, t_star = 0.5;
    if (parallel) {
      if (std::abs(c) > half_thickness) return;
    } else {
      const double a = (c - half_thickness) / denom;
      const double b = (c + half_thickness) / denom;
      t0 = std::max(0.0, std::min(a, b));
      t1 = std::min(1.0, std::max(a, b));
      if (t0 > t1) return;
      t_star = std::clamp(c / denom, t0, t1);
    }
    auto try_time = [&](double t) {
      if (!InFanAt(frame, pu + t * dp, position, node)) return;
      crossings.push_back({node, t, &position});
    };
    try_time(t_star);
    const int k = options_.thickness_samples;
    for (int i = 0; i < k; ++i) {
      try_time(k == 1 ? 0.5 * (t0 + t1)
                      : t0 + (t1 - t0) * static_cast<double>(i) /
                                 static_cast<double>(k - 1));
    }
  };
  if (half_thickness == 0.0) {
    // A plane fan: the vectorised filter of the sheared prism prunes tree
    // children and leaf points four at a time, then the survivors are
    // tested exactly.
    const SweptFanFilter filter(frame.forward, frame.lateral, frame.normal, pu,
                                dp, options_.min_range, options_.max_range,
                                cos_half_fov_, sin_half_fov_, index_);
    // Survivors are tested after the walk: their exact positions (not read
    // by the filter) are prefetched meanwhile.
    thread_local std::vector<SweptFanFilter::Candidate> survivors;
    survivors.clear();
    candidates += filter.Collect(&survivors);
    for (const SweptFanFilter::Candidate& c : survivors) {
      test_node(c.id, *c.position);
    }
  } else {
    index_.Visit(may_intersect, [&](int32_t node, const Vec3& position) {
      ++candidates;
      test_node(node, position);
    });
  }

  // Tree order -> node order (then the order tested), through 64-bit keys.
  thread_local std::vector<uint64_t> keys;
  keys.resize(crossings.size());
  for (size_t i = 0; i < crossings.size(); ++i) {
    keys[i] = static_cast<uint64_t>(crossings[i].node) << 32 | i;
  }
  SortKeys(structure_.size(), &keys);
  int64_t in_fan = 0;
  for (size_t k = 0; k < keys.size(); ++k) {
    const Crossing& crossing = crossings[keys[k] & 0xffffffffu];
    if (nodes->empty() || nodes->back() != crossing.node) ++in_fan;
    nodes->push_back(crossing.node);
    positions->push_back(pu + crossing.t * dp);
    if (targets != nullptr) targets->push_back(*crossing.position);
  }
  if (stats != nullptr) {
    stats->candidates += candidates;
    stats->in_fan += in_fan;
  }
}

std::vector<int32_t> SonarModel::ObserveArc(const Configuration& from,
                                            const Configuration& to,
                                            double yaw,
                                            ObserveStats* stats) const {
  thread_local std::vector<int32_t> pose_node;
  thread_local std::vector<Vec3> pose_position;
  thread_local std::vector<Vec3> pose_target;
  thread_local std::vector<uint8_t> occluded;
  ObserveStats local;
  local.arcs = 1;
  SweptFanPoses(from, to, yaw, &pose_node, &pose_position, &local,
                &pose_target);
  occluded.assign(pose_node.size(), 0);
  rays_.OccludedBatch(pose_position, pose_target, occluded);
  local.rays = static_cast<int64_t>(pose_node.size());

  std::vector<int32_t> observed;
  observed.reserve(static_cast<size_t>(local.in_fan));  // one allocation
  for (size_t i = 0; i < pose_node.size(); ++i) {
    if (occluded[i]) continue;
    // Poses of one node are consecutive: record it once.
    if (observed.empty() || observed.back() != pose_node[i]) {
      observed.push_back(pose_node[i]);
    }
  }
  local.observed = static_cast<int64_t>(observed.size());
  if (stats != nullptr) *stats += local;
  return observed;
}

}  // namespace coverwalk
