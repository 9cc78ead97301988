// Line of sight through an Embree 3 BVH over every triangle of the scene.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>

#include "core/triangle_mesh.h"

namespace coverwalk {

// Thread-safe after construction: queries may run from many threads.
//
// One Embree device and one static scene holding a single triangle geometry
// (RTC_SCENE_FLAG_ROBUST, so that sight lines through shared edges and
// vertices do not slip through; high build quality; committed once).
// Embree works in float: the mesh and every ray origin are shifted by the
// centre of the mesh's bounds before rounding, so precision depends on the
// structure's size, not on where it sits in the world frame. Both sides of a
// triangle block. An empty mesh blocks nothing. Embree errors at construction
// or query time throw std::runtime_error naming the call and the error;
// triangle indices out of range or non-finite vertices throw InputError.
class RayCaster {
 public:
  explicit RayCaster(const TriangleMesh& mesh);
  ~RayCaster();
  RayCaster(const RayCaster&) = delete;
  RayCaster& operator=(const RayCaster&) = delete;

  // How far short of the target a sight line stops, so that the triangle the
  // target lies on (and its neighbours at the target) do not block it [m]:
  //   EndTolerance(d) = max(1e-3, 1e-4 d)   (d in metres).
  // A node on a triangle, on a shared edge or at a shared vertex is not
  // self-occluded unless the sight line grazes an adjacent triangle at less
  // than about a quarter of a degree; a blocker 1 cm in front of the target
  // blocks every sight line shorter than 100 m. The reasoning is in
  // ray_caster.cc.
  static double EndTolerance(double distance);

  // True when the segment from `from` to `to`, shortened at the `to` end by
  // EndTolerance(|to - from|), hits any triangle (either side). The ray
  // starts at `from` itself (tnear = 0). A segment no longer than its
  // tolerance (in particular from == to) is not occluded. Non-finite input
  // counts as occluded, so that no observation is ever claimed from it.
  bool Occluded(const Vec3& from, const Vec3& to) const;

  // occluded[i] = Occluded(from[i], to[i]), through Embree's packet API
  // (rtcOccluded16 with valid masks; the same rays and, as measured, the same
  // answers as Occluded; rtcOccluded1M was not, see
  // third_party_notes/embree.md). All spans have the same size (checked;
  // aborts otherwise).
  void OccludedBatch(std::span<const Vec3> from, std::span<const Vec3> to,
                     std::span<uint8_t> occluded) const;

  // The first triangle the sight line from `from` to `to` hits (the same
  // segment as Occluded, either side), with its distance from `from` [m];
  // nullopt when it hits none (or for non-finite input, unlike Occluded).
  struct Hit {
    double distance = 0.0;
    int32_t triangle = -1;
  };
  std::optional<Hit> FirstHit(const Vec3& from, const Vec3& to) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace coverwalk
