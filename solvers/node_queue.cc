#include "solvers/node_queue.h"

#include <algorithm>
#include <utility>

#include "core/check.h"

namespace coverwalk {

namespace {

// std::push_heap keeps the element that is not "less" than any other in
// front: the node with the lowest bound, then the lowest id.
bool WorseNode(const BranchAndBoundNode* a, const BranchAndBoundNode* b) {
  if (a->bound != b->bound) return a->bound > b->bound;
  return a->id > b->id;
}

}  // namespace

void AddBoundChange(const BoundChange& change,
                    std::vector<BoundChange>* changes) {
  auto it = std::lower_bound(
      changes->begin(), changes->end(), change.col,
      [](const BoundChange& c, int32_t j) { return c.col < j; });
  if (it != changes->end() && it->col == change.col) {
    it->lo = std::max(it->lo, change.lo);
    it->hi = std::min(it->hi, change.hi);
  } else {
    changes->insert(it, change);
  }
}

BranchAndBoundNode* NodeQueue::NewNode() {
  auto node = std::make_unique<BranchAndBoundNode>();
  node->id = static_cast<int64_t>(store_.size());
  store_.push_back(std::move(node));
  return store_.back().get();
}

void NodeQueue::Push(BranchAndBoundNode* node) {
  CW_DCHECK(node != nullptr && node->id >= 0 && node->id < created() &&
            store_[static_cast<size_t>(node->id)].get() == node);
  open_.push_back(node);
  std::push_heap(open_.begin(), open_.end(), WorseNode);
}

BranchAndBoundNode* NodeQueue::PopBest() {
  CW_CHECK(!open_.empty(), "NodeQueue::PopBest on an empty open list");
  std::pop_heap(open_.begin(), open_.end(), WorseNode);
  BranchAndBoundNode* best = open_.back();
  open_.pop_back();
  return best;
}

double NodeQueue::BestBound() const {
  return open_.empty() ? std::numeric_limits<double>::infinity()
                       : open_.front()->bound;
}

int64_t NodeQueue::CountBelow(double cutoff) const {
  return std::count_if(open_.begin(), open_.end(),
                       [cutoff](const BranchAndBoundNode* node) {
                         return node->bound < cutoff;
                       });
}

}  // namespace coverwalk
