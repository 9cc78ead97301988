// Line of sight through an Embree 3 BVH over every triangle of the scene.
#pragma once

#include <cstdint>
#include <memory>
#include <span>

#include "core/triangle_mesh.h"

namespace coverwalk {

// Thread-safe after construction: queries may run from many threads.
class RayCaster {
 public:
  explicit RayCaster(const TriangleMesh& mesh);
  ~RayCaster();
  RayCaster(const RayCaster&) = delete;
  RayCaster& operator=(const RayCaster&) = delete;

  // How far short of the target a sight line stops, so that the triangle the
  // target lies on (and its neighbours at the target) do not block it [m].
  static double EndTolerance(double distance);

  // True when the segment from `from` to `to`, shortened at the `to` end by
  // EndTolerance(|to - from|), hits any triangle (either side).
  bool Occluded(const Vec3& from, const Vec3& to) const;

  // occluded[i] = Occluded(from[i], to[i]), through Embree's stream API.
  // All spans have the same size.
  void OccludedBatch(std::span<const Vec3> from, std::span<const Vec3> to,
                     std::span<uint8_t> occluded) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace coverwalk
