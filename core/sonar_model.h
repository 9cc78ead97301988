// The profiling sonar and what it observes along an arc.
//
// Fan frame at pose (p, yaw psi, pitch theta):
//   forward f = (cos th cos ps, cos th sin ps, sin th)
//   lateral l = (-sin ps, cos ps, 0)
//   normal  n = f x l
// A point s, with d = s - p, lies in the fan when
//   |n.d| <= beam_thickness / 2           (the fan plane when thickness is 0),
//   min_range <= |d| <= max_range,
//   |atan2(l.d, f.d)| <= field_of_view / 2,
// and, when the incidence limit is on, the angle between -d and the node's
// surface normal is at most max_incidence.
//
// Along an arc u -> v (translation at fixed yaw and pitch_v) the fan plane
// moves with the vehicle and crosses s at
//   t* = n.(s - p_u) / n.(p_v - p_u).
// s is observed when t* is in [0, 1], s is in range and field of view at
// p(t*) = p_u + t* (p_v - p_u), and the sight line from p(t*) to s hits no
// triangle (RayCaster::Occluded). Motion parallel to the fan plane sweeps no
// volume and, with zero thickness, observes nothing.
//
// With a beam thickness h > 0, s is inside the slab for t in an interval
// [t0, t1] (clipped to [0, 1]; all of [0, 1] for parallel motion when s is in
// the slab). The model tests the poses at t*, clipped to the interval, and at
// `thickness_samples` evenly spaced times in it: s is observed when one of
// them passes range, field of view, incidence and line of sight. Coverage
// claimed is coverage achieved at a tested pose.
//
// Only the translation is counted; the sweep of the pitch change at u is not
// (an under-statement of what the vehicle sees).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/node_index.h"
#include "core/ray_caster.h"
#include "core/structure.h"
#include "core/vehicle_model.h"

namespace coverwalk {

struct SonarOptions {
  double field_of_view_deg = 30.0;  // full fan angle [deg], in (0, 180)
  double min_range = 1.0;           // m, >= 0
  double max_range = 10.0;          // m, > min_range
  double beam_thickness = 0.0;      // m, full slab thickness; 0 = a plane
  int thickness_samples = 8;        // poses tested per slab interval (> 0)
  bool limit_incidence = false;     // reject grazing views of a node
  double max_incidence_deg = 75.0;  // deg from the node's normal, in (0, 90]

  bool IsValid(std::string* error) const;
};

struct SonarFrame {
  Vec3 forward, lateral, normal;
  static SonarFrame FromYawPitch(double yaw, double pitch);
};

// Counters of one or many ObserveArc calls (added up by the caller).
struct ObserveStats {
  int64_t arcs = 0;
  int64_t candidates = 0;   // nodes tested exactly: those in the index's
                            // leaves that may meet the swept fan
  int64_t in_fan = 0;       // passed crossing, range, fov and incidence
  int64_t rays = 0;         // sight lines cast
  int64_t observed = 0;

  ObserveStats& operator+=(const ObserveStats& other);
};

// Thread-safe: ObserveArc may run from many threads at once.
class SonarModel {
 public:
  // Keeps references: `structure`, `index` and `rays` must outlive the model.
  // `index` must be built over `structure`'s node positions.
  SonarModel(const SonarOptions& options, const Structure& structure,
             const NodeIndex& index, const RayCaster& rays);

  // Sorted ids of the structure nodes observed while translating from
  // `from` to `to.position` with yaw `yaw` and pitch `to.pitch`.
  std::vector<int32_t> ObserveArc(const Configuration& from,
                                  const Configuration& to, double yaw,
                                  ObserveStats* stats = nullptr) const;
  // The same with the arc's own yaw (ArcYaw with vertical_yaw = 0).
  std::vector<int32_t> ObserveArc(const Configuration& from,
                                  const Configuration& to,
                                  ObserveStats* stats = nullptr) const;

  // The first stage of ObserveArc, before any sight line: the candidate
  // nodes of the arc whose fan crossing passes range, field of view and
  // incidence, each with the sensor position(s) to test its line of sight
  // from (several per node with a beam thickness). `nodes` ascending, with
  // the poses of one node consecutive (in the order tested); `positions`
  // parallel to it, and, when given, `targets`: the node positions (the
  // other end of each sight line). ObserveArc = SweptFanPoses +
  // RayCaster::OccludedBatch.
  void SweptFanPoses(const Configuration& from, const Configuration& to,
                     double yaw, std::vector<int32_t>* nodes,
                     std::vector<Vec3>* positions,
                     ObserveStats* stats = nullptr,
                     std::vector<Vec3>* targets = nullptr) const;

  // Range, field of view, slab and incidence of node `node` from one static
  // pose; no line of sight.
  bool InFan(const SonarPose& pose, int32_t node) const;
  // InFan plus line of sight.
  bool Sees(const SonarPose& pose, int32_t node) const;

  const SonarOptions& options() const { return options_; }
  const Structure& structure() const { return structure_; }

 private:
  bool InFanAt(const SonarFrame& frame, const Vec3& p, const Vec3& s,
               int32_t node) const;

  SonarOptions options_;
  double cos_half_fov_ = 0.0;
  double sin_half_fov_ = 0.0;
  double tan_half_fov_ = 0.0;
  double cos_max_incidence_ = 0.0;
  const Structure& structure_;
  const NodeIndex& index_;
  const RayCaster& rays_;
};

}  // namespace coverwalk
