// A static KD-tree (nanoflann) over the structure node positions.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "core/geometry.h"

namespace coverwalk {

// Thread-safe after construction.
class NodeIndex {
 public:
  explicit NodeIndex(std::vector<Vec3> points);
  ~NodeIndex();
  NodeIndex(const NodeIndex&) = delete;
  NodeIndex& operator=(const NodeIndex&) = delete;

  // Ids of the points within `radius` of `center` (closed ball), ascending.
  void RadiusSearch(const Vec3& center, double radius,
                    std::vector<int32_t>* ids) const;
  // Ids of the points within `radius` of the segment [a, b], ascending.
  void SegmentSearch(const Vec3& a, const Vec3& b, double radius,
                     std::vector<int32_t>* ids) const;

  int32_t size() const { return static_cast<int32_t>(points_.size()); }
  const std::vector<Vec3>& points() const { return points_; }

 private:
  struct Impl;
  std::vector<Vec3> points_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace coverwalk
