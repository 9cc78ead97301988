// One interface for the cutting-plane separators of the branch-and-cut
// (branch_and_cut.h): connectivity, parity (parity_separator.h) and the
// general-purpose cuts of COIN-OR Cgl (cgl_separator.h).
//
// A separator looks at the LP point of a node and appends linear rows
// (LpRow: lo <= a x <= hi) that the point violates and that every feasible
// solution of the problem (or, for `scope() == kRootOnly` separators, every
// solution within the root's bounds) satisfies. The search validates the
// rows, drops those violated by no more than its tolerance, keeps the rest
// in its global cut pool and re-solves.
//
// Public non-virtual Separate() times and counts around the protected
// virtual DoSeparate() that does the work (as HiGHS's
// HighsSeparator::run / separateLpSolution).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "solvers/lp_backend.h"
#include "solvers/lp_model.h"

namespace coverwalk {

// What a separator may look at.
struct SeparationContext {
  std::span<const double> x;  // the LP point (every column)
  // The LP as loaded in the backend (base rows, cuts in the LP, the node's
  // column bounds); never null.
  const LpModel* lp = nullptr;
  // The LP's solve result (duals, reduced costs); never null.
  const LpResult* lp_result = nullptr;
  // The backend holding the LP's optimal basis (Clp) or its last point
  // (Ipopt); never null. Separators must leave its state as they found it.
  const LpBackend* backend = nullptr;
  // Columns with integer[j] != 0 are integer.
  std::span<const uint8_t> integer;
  int32_t depth = 0;  // 0 at the root
  int32_t round = 0;  // cut round at this node, 0 first
};

// Where a separator's cuts are valid.
enum class CutScope {
  kGlobal,    // for every solution of the problem: run at every node
  kRootOnly,  // derived from the LP and bounds of the root (Gomory, MIR):
              // run at the root only, where they are global
};

struct CutSeparatorStats {
  int64_t calls = 0;
  int64_t cuts = 0;  // rows returned (before the search's violation check)
  double seconds = 0.0;
};

class CutSeparator {
 public:
  virtual ~CutSeparator();
  CutSeparator(const CutSeparator&) = delete;
  CutSeparator& operator=(const CutSeparator&) = delete;

  // Appends violated rows to `cuts`; returns how many it appended.
  int32_t Separate(const SeparationContext& context, std::vector<LpRow>* cuts);

  const std::string& name() const { return name_; }
  CutScope scope() const { return scope_; }
  const CutSeparatorStats& stats() const { return stats_; }

 protected:
  CutSeparator(std::string name, CutScope scope);
  virtual void DoSeparate(const SeparationContext& context,
                          std::vector<LpRow>* cuts) = 0;

 private:
  std::string name_;
  CutScope scope_;
  CutSeparatorStats stats_;
};

}  // namespace coverwalk
