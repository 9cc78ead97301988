// The branch-and-cut's node storage and open list (solvers/node_queue.h):
// ids in creation order, best-bound order with the lowest id breaking ties,
// the count of open nodes below a cutoff, and the merge of bound changes.
#include "solvers/node_queue.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <vector>

namespace coverwalk {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

BranchAndBoundNode* OpenNode(NodeQueue* queue, double bound) {
  BranchAndBoundNode* node = queue->NewNode();
  node->bound = bound;
  queue->Push(node);
  return node;
}

TEST(NodeQueue, NewNodesAreNumberedFromZeroInCreationOrder) {
  NodeQueue queue;
  EXPECT_EQ(queue.NewNode()->id, 0);
  EXPECT_EQ(queue.NewNode()->id, 1);
  EXPECT_EQ(queue.NewNode()->id, 2);
  EXPECT_EQ(queue.created(), 3);
  EXPECT_TRUE(queue.empty());  // created nodes are not open
}

TEST(NodeQueue, PopsTheLowestBoundFirst) {
  NodeQueue queue;
  OpenNode(&queue, 5.0);
  OpenNode(&queue, -2.0);
  OpenNode(&queue, 3.5);
  OpenNode(&queue, kInf);
  OpenNode(&queue, -kInf);
  std::vector<double> popped;
  while (!queue.empty()) popped.push_back(queue.PopBest()->bound);
  EXPECT_EQ(popped, (std::vector<double>{-kInf, -2.0, 3.5, 5.0, kInf}));
}

TEST(NodeQueue, EqualBoundsPopInIdOrderWhateverThePushOrder) {
  NodeQueue queue;
  std::vector<BranchAndBoundNode*> nodes;
  for (int k = 0; k < 6; ++k) {
    nodes.push_back(queue.NewNode());
    nodes.back()->bound = 1.0;
  }
  for (const int k : {4, 1, 5, 0, 3, 2}) queue.Push(nodes[k]);
  std::vector<int64_t> ids;
  while (!queue.empty()) ids.push_back(queue.PopBest()->id);
  EXPECT_EQ(ids, (std::vector<int64_t>{0, 1, 2, 3, 4, 5}));
}

TEST(NodeQueue, BoundThenIdOrderHoldsWhenPushesAndPopsInterleave) {
  NodeQueue queue;
  OpenNode(&queue, 2.0);  // id 0
  OpenNode(&queue, 1.0);  // id 1
  EXPECT_EQ(queue.PopBest()->id, 1);
  OpenNode(&queue, 2.0);  // id 2
  OpenNode(&queue, 0.5);  // id 3
  EXPECT_EQ(queue.PopBest()->id, 3);
  EXPECT_EQ(queue.PopBest()->id, 0);  // bound 2, lower id than 2
  EXPECT_EQ(queue.PopBest()->id, 2);
  EXPECT_TRUE(queue.empty());
}

TEST(NodeQueue, BestBoundIsTheLowestOpenBoundOrInfinityWhenEmpty) {
  NodeQueue queue;
  EXPECT_EQ(queue.BestBound(), kInf);
  OpenNode(&queue, 4.0);
  OpenNode(&queue, 3.0);
  EXPECT_EQ(queue.BestBound(), 3.0);
  queue.PopBest();
  EXPECT_EQ(queue.BestBound(), 4.0);
  queue.PopBest();
  EXPECT_EQ(queue.BestBound(), kInf);
}

TEST(NodeQueue, CountBelowCountsOpenNodesStrictlyUnderTheCutoff) {
  NodeQueue queue;
  for (const double b : {1.0, 2.0, 3.0, 3.0, 7.0}) OpenNode(&queue, b);
  EXPECT_EQ(queue.size(), 5);
  EXPECT_EQ(queue.CountBelow(kInf), 5);
  EXPECT_EQ(queue.CountBelow(3.0), 2);  // a node at the cutoff is pruned
  EXPECT_EQ(queue.CountBelow(1.0), 0);
  queue.PopBest();
  EXPECT_EQ(queue.CountBelow(3.0), 1);
}

TEST(NodeQueue, PoppedNodeCanBeReopened) {
  NodeQueue queue;
  BranchAndBoundNode* a = OpenNode(&queue, 1.0);
  OpenNode(&queue, 2.0);
  ASSERT_EQ(queue.PopBest(), a);
  a->bound = 1.5;  // e.g. a node stopped by the time limit, bound raised
  queue.Push(a);
  EXPECT_EQ(queue.PopBest(), a);
  EXPECT_EQ(queue.PopBest()->bound, 2.0);
}

TEST(AddBoundChange, NewColumnsAreInsertedInColumnOrder) {
  std::vector<BoundChange> changes;
  AddBoundChange({5, 1.0, kInf}, &changes);
  AddBoundChange({2, -kInf, 0.0}, &changes);
  AddBoundChange({9, 0.0, 3.0}, &changes);
  ASSERT_EQ(changes.size(), 3u);
  EXPECT_EQ(changes[0].col, 2);
  EXPECT_EQ(changes[1].col, 5);
  EXPECT_EQ(changes[2].col, 9);
  EXPECT_EQ(changes[0].hi, 0.0);
  EXPECT_EQ(changes[1].lo, 1.0);
}

TEST(AddBoundChange, PresentColumnKeepsTheTighterBoundOnEachSide) {
  std::vector<BoundChange> changes = {{3, 0.0, 5.0}};
  AddBoundChange({3, 2.0, kInf}, &changes);
  AddBoundChange({3, -kInf, 4.0}, &changes);
  AddBoundChange({3, 1.0, 6.0}, &changes);  // looser on both sides
  ASSERT_EQ(changes.size(), 1u);
  EXPECT_EQ(changes[0].lo, 2.0);
  EXPECT_EQ(changes[0].hi, 4.0);
}

TEST(AddBoundChange, ContradictingChangesLeaveAnEmptyInterval) {
  std::vector<BoundChange> changes;
  AddBoundChange({0, 1.0, kInf}, &changes);
  AddBoundChange({0, -kInf, 0.0}, &changes);
  ASSERT_EQ(changes.size(), 1u);
  EXPECT_GT(changes[0].lo, changes[0].hi);
}

}  // namespace
}  // namespace coverwalk
