// A static bounding-volume tree (boxes and spheres) over the node positions.
//
// Built by median splits along the longest box axis down to leaves of at
// most `leaf_size` points; every tree node keeps the axis-aligned box of its
// points (centre and half extents) and the smallest sphere around that
// centre that holds them. Queries walk the tree with a caller-supplied
// conservative test on those bounds, so one index serves balls, capsules and
// the sonar's swept fan alike. Both bounds are padded slightly outwards so
// that they hold their points despite rounding.
#pragma once

#include <cstdint>
#include <vector>

#include "core/geometry.h"

namespace coverwalk {

// Thread-safe after construction.
class NodeIndex {
 public:
  explicit NodeIndex(std::vector<Vec3> points, int leaf_size = 16);

  // Calls on_point(id, position) for every point of every leaf whose bounds
  // pass may_intersect(center, radius, half_extent): the points of a tree
  // node lie both in the sphere (center, radius) and in the box
  // center +- half_extent (per axis). may_intersect must be conservative
  // (never false for bounds holding a wanted point); the caller tests the
  // points themselves. Order: tree order, not by id.
  template <class MayIntersect, class OnPoint>
  void Visit(MayIntersect&& may_intersect, OnPoint&& on_point) const;

  // Ids of the points within `radius` of `center` (closed ball), ascending.
  void RadiusSearch(const Vec3& center, double radius,
                    std::vector<int32_t>* ids) const;
  // Ids of the points within `radius` of the segment [a, b], ascending.
  void SegmentSearch(const Vec3& a, const Vec3& b, double radius,
                     std::vector<int32_t>* ids) const;

  int32_t size() const { return static_cast<int32_t>(points_.size()); }
  const std::vector<Vec3>& points() const { return points_; }

 private:
  struct TreeNode {
    Vec3 center;       // centre of the box (and of the sphere)
    Vec3 half_extent;  // box half sizes, >= 0
    double radius;
    int32_t begin, end;  // range of order_ (leaves) or of the whole subtree
    int32_t left;        // child indices; left < 0 marks a leaf
    int32_t right;
  };
  int32_t Build(int32_t begin, int32_t end, int leaf_size);

  std::vector<Vec3> points_;
  std::vector<int32_t> order_;  // point ids, leaf by leaf
  std::vector<Vec3> ordered_;   // points_[order_[i]]: leaves read contiguously
  std::vector<TreeNode> tree_;  // tree_[0] is the root when not empty
};

template <class MayIntersect, class OnPoint>
void NodeIndex::Visit(MayIntersect&& may_intersect, OnPoint&& on_point) const {
  if (tree_.empty()) return;
  int32_t stack[128];
  int depth = 0;
  stack[depth++] = 0;
  while (depth > 0) {
    const TreeNode& node = tree_[stack[--depth]];
    if (!may_intersect(node.center, node.radius, node.half_extent)) {
      continue;
    }
    if (node.left < 0) {
      for (int32_t i = node.begin; i < node.end; ++i) {
        on_point(order_[i], ordered_[i]);
      }
    } else {
      stack[depth++] = node.right;
      stack[depth++] = node.left;
    }
  }
}

}  // namespace coverwalk
