// A static 4-wide bounding-volume tree of boxes over the node positions.
//
// Built by median splits along the longest box axis down to leaves of at
// most `leaf_size` points, then collapsed so that every tree node holds up to
// four children. A tree node stores its children's axis-aligned boxes side
// by side (centres and half extents), in single precision relative to
// origin() and rounded outwards so that they hold their points exactly. Leaf
// points are stored leaf by leaf, twice: in double precision (the exact
// positions) and as single-precision coordinates relative to origin() with
// their ids, kBlock to a cache line, so that a caller can test a block of
// points, or the four children of a tree node, with a few vector
// instructions (VisitWide). Visit offers the same walk with a scalar test in
// double precision, so one index serves balls, capsules and the sonar's swept
// fan alike.
#pragma once

#include <cstdint>
#include <vector>

#include "core/geometry.h"

namespace coverwalk {

// Thread-safe after construction.
class NodeIndex {
 public:
  static constexpr int kWidth = 4;  // children per tree node
  static constexpr int kBlock = 4;  // leaf points are padded to blocks of 4
  // Measured best for the sonar's swept-fan walk (BENCHMARKS.md): 16 and 32
  // within a few per cent, 8 and 48 slower.
  static constexpr int kDefaultLeafSize = 24;

  explicit NodeIndex(std::vector<Vec3> points,
                     int leaf_size = kDefaultLeafSize);

  // The bounds of one tree node's children, relative to origin(): boxes
  // centre +- half extent. Slots at or past `count` are empty (zero bounds;
  // never visited). Two cache lines.
  struct alignas(64) Children {
    float cx[kWidth], cy[kWidth], cz[kWidth];  // box centres
    float kx[kWidth], ky[kWidth], kz[kWidth];  // box half extents, >= 0
    int32_t child[kWidth];  // >= 0: a tree node; < 0: leaf ~child
    int32_t count;          // children in use, 1..kWidth
  };
  // kBlock leaf points in one cache line: single-precision coordinates
  // relative to origin() and the point ids.
  struct alignas(64) Block {
    float x[kBlock], y[kBlock], z[kBlock];
    int32_t id[kBlock];
  };
  // The points of one leaf: `count` points in whole blocks (the last one
  // padded with copies of the last point); points[i] is the exact position
  // of the i-th (block i / kBlock, lane i % kBlock).
  struct LeafPoints {
    const Block* blocks;
    const Vec3* points;
    int32_t count;
    int32_t num_blocks;
  };

  // Calls on_point(id, position) for every point of every leaf whose bounds
  // pass may_intersect(center, radius, half_extent): the points of a tree
  // node lie both in the sphere (center, radius) and in the box
  // center +- half_extent (per axis; the sphere is the box's). may_intersect
  // must be conservative (never false for bounds holding a wanted point);
  // the caller tests the points themselves. Order: tree order, not by id.
  template <class MayIntersect, class OnPoint>
  void Visit(MayIntersect&& may_intersect, OnPoint&& on_point) const;

  // The same walk with a caller's test of four children at once:
  // child_mask(children) returns a bit mask (bit j: child j may hold a
  // wanted point; conservative), and on_leaf(leaf) is called for every leaf
  // reached. Bits at or past children.count are ignored. The children and
  // leaf blocks chosen are prefetched before any is visited.
  template <class ChildMask, class OnLeaf>
  void VisitWide(ChildMask&& child_mask, OnLeaf&& on_leaf) const;

  // Ids of the points within `radius` of `center` (closed ball), ascending.
  void RadiusSearch(const Vec3& center, double radius,
                    std::vector<int32_t>* ids) const;
  // Ids of the points within `radius` of the segment [a, b], ascending.
  void SegmentSearch(const Vec3& a, const Vec3& b, double radius,
                     std::vector<int32_t>* ids) const;

  int32_t size() const { return static_cast<int32_t>(points_.size()); }
  const std::vector<Vec3>& points() const { return points_; }
  // The single-precision data are relative to this point.
  const Vec3& origin() const { return origin_; }
  // A bound on |coordinate| of every single-precision centre and point and
  // on every half extent (for callers' rounding-error margins).
  double max_abs_coordinate() const { return max_abs_coordinate_; }

 private:
  struct BinaryNode;
  int32_t BuildBinary(int32_t begin, int32_t end, int leaf_size,
                      std::vector<BinaryNode>* nodes);
  int32_t Collapse(const std::vector<BinaryNode>& nodes, int32_t id);
  int32_t AddTreeNode(const std::vector<BinaryNode>& nodes,
                      const int32_t* open, int count);
  int32_t AddLeaf(const BinaryNode& node);
  void SetChild(Children* children, int slot, const BinaryNode& node,
                int32_t child) const;

  struct Leaf {
    int32_t first_block;
    int32_t count;
    int32_t num_blocks;
  };

  std::vector<Vec3> points_;
  std::vector<int32_t> order_;  // point ids during the build (then empty)
  Vec3 origin_ = Vec3::Zero();
  double max_abs_coordinate_ = 0.0;
  double visit_pad_ = 0.0;  // added to bounds handed out in double by Visit
  std::vector<Children> tree_;  // tree_[0] is the root when not empty
  std::vector<Leaf> leaves_;
  // Leaf points, leaf by leaf, each leaf padded to whole blocks; ordered_
  // holds the exact positions, kBlock per block.
  std::vector<Block> blocks_;
  std::vector<Vec3> ordered_;
};

template <class ChildMask, class OnLeaf>
void NodeIndex::VisitWide(ChildMask&& child_mask, OnLeaf&& on_leaf) const {
  if (tree_.empty()) return;
  int32_t stack[256];
  int depth = 0;
  stack[depth++] = 0;
  while (depth > 0) {
    const Children& node = tree_[stack[--depth]];
    const unsigned mask = static_cast<unsigned>(child_mask(node)) &
                          ((1u << node.count) - 1u);
    // Prefetch every chosen child, then visit: the misses overlap.
    unsigned leaf_mask = 0;
    for (unsigned m = mask; m != 0; m &= m - 1) {
      const int j = __builtin_ctz(m);
      const int32_t child = node.child[j];
      if (child >= 0) {
        const char* p = reinterpret_cast<const char*>(&tree_[child]);
        __builtin_prefetch(p);
        __builtin_prefetch(p + 64);
        stack[depth++] = child;
      } else {
        const Leaf& leaf = leaves_[~child];
        const Block* b = blocks_.data() + leaf.first_block;
        for (int32_t i = 0; i < leaf.num_blocks; ++i) {
          __builtin_prefetch(b + i);
        }
        leaf_mask |= 1u << j;
      }
    }
    for (; leaf_mask != 0; leaf_mask &= leaf_mask - 1) {
      const Leaf& leaf = leaves_[~node.child[__builtin_ctz(leaf_mask)]];
      on_leaf(LeafPoints{blocks_.data() + leaf.first_block,
                         ordered_.data() + leaf.first_block * kBlock,
                         leaf.count, leaf.num_blocks});
    }
  }
}

template <class MayIntersect, class OnPoint>
void NodeIndex::Visit(MayIntersect&& may_intersect, OnPoint&& on_point) const {
  VisitWide(
      [&](const Children& node) {
        unsigned mask = 0;
        for (int j = 0; j < node.count; ++j) {
          const Vec3 center =
              origin_ + Vec3(node.cx[j], node.cy[j], node.cz[j]);
          const Vec3 half_extent =
              Vec3(node.kx[j], node.ky[j], node.kz[j]).array() + visit_pad_;
          if (may_intersect(center, half_extent.norm() * (1.0 + 1e-12),
                            half_extent)) {
            mask |= 1u << j;
          }
        }
        return mask;
      },
      [&](const LeafPoints& leaf) {
        for (int32_t i = 0; i < leaf.count; ++i) {
          on_point(leaf.blocks[i / kBlock].id[i % kBlock], leaf.points[i]);
        }
      });
}

}  // namespace coverwalk
