#include "core/node_index.h"

#include <algorithm>
#include <numeric>

#include "core/check.h"

namespace coverwalk {

NodeIndex::NodeIndex(std::vector<Vec3> points, int leaf_size)
    : points_(std::move(points)) {
  CW_CHECK(leaf_size >= 1, "leaf_size must be >= 1");
  order_.resize(points_.size());
  std::iota(order_.begin(), order_.end(), 0);
  if (!points_.empty()) {
    tree_.reserve(2 * points_.size() / static_cast<size_t>(leaf_size) + 2);
    Build(0, static_cast<int32_t>(points_.size()), leaf_size);
  }
  ordered_.reserve(points_.size());
  for (int32_t id : order_) ordered_.push_back(points_[id]);
}

int32_t NodeIndex::Build(int32_t begin, int32_t end, int leaf_size) {
  Aabb box;
  for (int32_t i = begin; i < end; ++i) box.Extend(points_[order_[i]]);
  const Vec3 center = box.Center();
  double radius_sq = 0.0;
  for (int32_t i = begin; i < end; ++i) {
    radius_sq = std::max(radius_sq, (points_[order_[i]] - center).squaredNorm());
  }
  const int32_t id = static_cast<int32_t>(tree_.size());
  // Round the bounds up a little: they must hold their points exactly.
  const Vec3 half_extent = (0.5 * box.Size()).array() * (1.0 + 1e-12) + 1e-12;
  tree_.push_back({center, half_extent,
                   std::sqrt(radius_sq) * (1.0 + 1e-12) + 1e-12, begin, end,
                   -1, -1});
  if (end - begin <= leaf_size) return id;
  int axis = 0;
  box.Size().maxCoeff(&axis);
  const int32_t mid = begin + (end - begin) / 2;
  std::nth_element(order_.begin() + begin, order_.begin() + mid,
                   order_.begin() + end, [&](int32_t a, int32_t b) {
                     const double pa = points_[a][axis], pb = points_[b][axis];
                     return pa < pb || (pa == pb && a < b);
                   });
  // Depth is bounded by the median split: log2(n) + 1 < the query stack.
  const int32_t left = Build(begin, mid, leaf_size);
  const int32_t right = Build(mid, end, leaf_size);
  tree_[id].left = left;
  tree_[id].right = right;
  return id;
}

void NodeIndex::RadiusSearch(const Vec3& center, double radius,
                             std::vector<int32_t>* ids) const {
  ids->clear();
  if (!(radius >= 0.0)) return;
  const double radius_sq = radius * radius;
  Visit(
      [&](const Vec3& c, double r, const Vec3& /*half_extent*/) {
        return (c - center).norm() <= radius + r;
      },
      [&](int32_t i, const Vec3& p) {
        if ((p - center).squaredNorm() <= radius_sq) ids->push_back(i);
      });
  std::sort(ids->begin(), ids->end());
}

void NodeIndex::SegmentSearch(const Vec3& a, const Vec3& b, double radius,
                              std::vector<int32_t>* ids) const {
  ids->clear();
  if (!(radius >= 0.0)) return;
  Visit(
      [&](const Vec3& c, double r, const Vec3& /*half_extent*/) {
        return PointSegmentDistance(c, a, b) <= radius + r;
      },
      [&](int32_t i, const Vec3& p) {
        if (PointSegmentDistance(p, a, b) <= radius) ids->push_back(i);
      });
  std::sort(ids->begin(), ids->end());
}

}  // namespace coverwalk
