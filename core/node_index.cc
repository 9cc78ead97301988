#include "core/node_index.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "core/check.h"
#include "core/float_bounds.h"

namespace coverwalk {

// A node of the binary median-split tree the wide tree is collapsed from:
// its points are order_[begin, end).
struct NodeIndex::BinaryNode {
  Aabb box;
  int32_t begin, end;
  int32_t left = -1, right = -1;  // left < 0 marks a leaf
  bool leaf() const { return left < 0; }
};

NodeIndex::NodeIndex(std::vector<Vec3> points, int leaf_size)
    : points_(std::move(points)) {
  CW_CHECK(leaf_size >= 1, "leaf_size must be >= 1");
  if (points_.empty()) return;
  for (const Vec3& p : points_) {
    CW_CHECK(p.allFinite(), "NodeIndex: point coordinates must be finite");
  }
  order_.resize(points_.size());
  std::iota(order_.begin(), order_.end(), 0);
  std::vector<BinaryNode> nodes;
  nodes.reserve(2 * points_.size() / static_cast<size_t>(leaf_size) + 2);
  BuildBinary(0, static_cast<int32_t>(points_.size()), leaf_size, &nodes);

  const Aabb& root_box = nodes[0].box;
  origin_ = root_box.Center();
  // Every single-precision centre, point and half extent is within the
  // root box's half size of the origin, up to rounding.
  max_abs_coordinate_ =
      (0.5 * root_box.Size()).maxCoeff() * (1.0 + 1e-6) + 1e-30;
  // Visit hands out origin + float centre in double: one rounding of a sum
  // of magnitude at most |origin| + max_abs_coordinate.
  visit_pad_ = 4.0 * std::numeric_limits<double>::epsilon() *
               (origin_.cwiseAbs().maxCoeff() + max_abs_coordinate_);

  if (nodes[0].leaf()) {
    // A single leaf: the root tree node holds it as its only child.
    const int32_t root_leaf = 0;
    AddTreeNode(nodes, &root_leaf, 1);
  } else {
    Collapse(nodes, 0);
  }
  order_ = {};  // build scratch: the leaves hold the ids now
}

int32_t NodeIndex::BuildBinary(int32_t begin, int32_t end, int leaf_size,
                               std::vector<BinaryNode>* nodes) {
  BinaryNode node;
  for (int32_t i = begin; i < end; ++i) node.box.Extend(points_[order_[i]]);
  node.begin = begin;
  node.end = end;
  const int32_t id = static_cast<int32_t>(nodes->size());
  nodes->push_back(node);
  if (end - begin <= leaf_size) return id;
  int axis = 0;
  node.box.Size().maxCoeff(&axis);
  const int32_t mid = begin + (end - begin) / 2;
  std::nth_element(order_.begin() + begin, order_.begin() + mid,
                   order_.begin() + end, [&](int32_t a, int32_t b) {
                     const double pa = points_[a][axis], pb = points_[b][axis];
                     return pa < pb || (pa == pb && a < b);
                   });
  // Depth is bounded by the median split: log2(n) + 1, within the stacks.
  const int32_t left = BuildBinary(begin, mid, leaf_size, nodes);
  const int32_t right = BuildBinary(mid, end, leaf_size, nodes);
  (*nodes)[id].left = left;
  (*nodes)[id].right = right;
  return id;
}

// Makes the tree node for binary node `id` (not a leaf): its children are
// the binary descendants reached by opening the largest inner child until
// there are kWidth of them or all are leaves.
int32_t NodeIndex::Collapse(const std::vector<BinaryNode>& nodes, int32_t id) {
  int32_t open[kWidth] = {nodes[id].left, nodes[id].right};
  int count = 2;
  while (count < kWidth) {
    int best = -1;
    for (int j = 0; j < count; ++j) {
      const BinaryNode& n = nodes[open[j]];
      if (n.leaf()) continue;
      if (best < 0 || n.end - n.begin >
                          nodes[open[best]].end - nodes[open[best]].begin) {
        best = j;
      }
    }
    if (best < 0) break;
    const BinaryNode& n = nodes[open[best]];
    open[best] = n.left;
    open[count++] = n.right;
  }
  // Keep the children in point order (deterministic, cache friendly).
  std::sort(open, open + count, [&](int32_t a, int32_t b) {
    return nodes[a].begin < nodes[b].begin;
  });
  return AddTreeNode(nodes, open, count);
}

// Appends the tree node whose children are the binary nodes `open`
// (leaves become leaves, inner nodes are collapsed in turn).
int32_t NodeIndex::AddTreeNode(const std::vector<BinaryNode>& nodes,
                               const int32_t* open, int count) {
  const int32_t self = static_cast<int32_t>(tree_.size());
  tree_.emplace_back();  // value-initialised: empty slots are zero
  tree_[self].count = count;
  for (int j = 0; j < count; ++j) {
    const BinaryNode& n = nodes[open[j]];
    const int32_t child = n.leaf() ? ~AddLeaf(n) : Collapse(nodes, open[j]);
    SetChild(&tree_[self], j, n, child);  // tree_ may have grown: re-index
  }
  return self;
}

int32_t NodeIndex::AddLeaf(const BinaryNode& node) {
  // Ascending ids within a leaf: callers that sort what they find meet
  // sorted runs.
  std::sort(order_.begin() + node.begin, order_.begin() + node.end);
  const int32_t first_block = static_cast<int32_t>(blocks_.size());
  const int32_t count = node.end - node.begin;
  const int32_t num_blocks = (count + kBlock - 1) / kBlock;  // >= 1
  for (int32_t i = 0; i < num_blocks * kBlock; ++i) {
    const int32_t id = order_[node.begin + std::min(i, count - 1)];
    if (i % kBlock == 0) blocks_.emplace_back();
    Block& block = blocks_.back();
    const Vec3 relative = points_[id] - origin_;
    block.x[i % kBlock] = static_cast<float>(relative.x());
    block.y[i % kBlock] = static_cast<float>(relative.y());
    block.z[i % kBlock] = static_cast<float>(relative.z());
    block.id[i % kBlock] = id;
    ordered_.push_back(points_[id]);
  }
  leaves_.push_back({first_block, count, num_blocks});
  return static_cast<int32_t>(leaves_.size()) - 1;
}

// Bounds of binary node `node` in slot `slot`, in single precision relative
// to the origin and rounded outwards: the float box centre +- half extent
// holds every point exactly.
void NodeIndex::SetChild(Children* children, int slot, const BinaryNode& node,
                         int32_t child) const {
  const Vec3 center = node.box.Center() - origin_;
  float c[3], k[3];
  for (int axis = 0; axis < 3; ++axis) {
    c[axis] = static_cast<float>(center[axis]);
    // Distances from the float centre to the box faces, in double (the
    // float centre, the origin and the faces are exact doubles; the
    // subtractions round, hence the relative pad).
    const double lo = node.box.min[axis] - origin_[axis];
    const double hi = node.box.max[axis] - origin_[axis];
    const double cf = static_cast<double>(c[axis]);
    k[axis] =
        FloatAtLeast(std::max(hi - cf, cf - lo) * (1.0 + 1e-12) + 1e-30);
  }
  children->cx[slot] = c[0];
  children->cy[slot] = c[1];
  children->cz[slot] = c[2];
  children->kx[slot] = k[0];
  children->ky[slot] = k[1];
  children->kz[slot] = k[2];
  children->child[slot] = child;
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
