// The nodes of the branch-and-cut's search tree (branch_and_cut.h) and its
// open list: HiGHS's HighsNodeQueue, SCIP's node priority queue, in small.
//
// A node is the root's LP with some column bounds tightened by branching:
// its `changes`, one entry per column, sorted by column. `bound` is a lower
// bound on every solution of the node (its parent's LP bound until its own
// LP is solved). The queue owns every node it created, open or not, for the
// whole search, so that pointers to nodes stay valid.
//
// Open list order (best bound first): the open node with the lowest bound;
// among equal bounds the one with the lowest id (the one created first).
// Ids count from 0 in creation order. The order is total, so the sequence of
// nodes taken from the list is determined by the bounds and ids alone.
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "solvers/lp_backend.h"

namespace coverwalk {

// A column bound set by branching: the column's root bounds intersected
// with [lo, hi] at the node and below it.
struct BoundChange {
  int32_t col = -1;
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
};

struct BranchAndBoundNode {
  int64_t id = 0;     // creation order, 0 for the root
  int32_t depth = 0;  // 0 for the root
  // Lower bound inherited from the parent; the node's own once processed.
  double bound = -std::numeric_limits<double>::infinity();
  std::vector<BoundChange> changes;  // sorted by col, one entry per col
  // Pseudocost bookkeeping (branching.h): the branching that created the
  // node; branched_col = -1 for the root.
  int32_t branched_col = -1;
  bool branched_up = false;
  double branched_fraction = 0.0;  // distance moved, f or 1 - f, in (0, 1)
  // The parent's final LP basis (Clp), restored when the node is taken
  // from the open list (a dive child starts from the parent's anyway);
  // null when there is none to restore.
  std::shared_ptr<const LpWarmStart> warm;
};

// Intersects `change` into `changes` (sorted by col, one entry per col): a
// new column is inserted in order, a present one gets the tighter of both
// bounds on each side. The result may be empty (lo > hi) on a column; the
// caller prunes such a node when it applies the bounds.
void AddBoundChange(const BoundChange& change,
                    std::vector<BoundChange>* changes);

class NodeQueue {
 public:
  NodeQueue() = default;
  NodeQueue(const NodeQueue&) = delete;
  NodeQueue& operator=(const NodeQueue&) = delete;

  // A new node with the next id and default fields, owned by the queue and
  // not open. The pointer stays valid for the queue's life.
  BranchAndBoundNode* NewNode();
  // Opens `node` (one of this queue's, not open).
  void Push(BranchAndBoundNode* node);
  // Takes the best open node (lowest bound, then lowest id) off the list.
  // The list must not be empty.
  BranchAndBoundNode* PopBest();

  bool empty() const { return open_.empty(); }
  int64_t size() const { return static_cast<int64_t>(open_.size()); }
  // The lowest bound of an open node; +infinity when none is open.
  double BestBound() const;
  // Open nodes with bound < cutoff: those an incumbent of cutoff value
  // (branch_and_cut.cc's Cutoff) would not prune.
  int64_t CountBelow(double cutoff) const;
  // Nodes created so far (open or not).
  int64_t created() const { return static_cast<int64_t>(store_.size()); }

 private:
  // A binary heap (std::push_heap / pop_heap) with the best node in front.
  std::vector<BranchAndBoundNode*> open_;
  std::vector<std::unique_ptr<BranchAndBoundNode>> store_;
};

}  // namespace coverwalk
