// General-purpose cutting planes from COIN-OR Cgl (the cut library under
// CBC) as a CutSeparator of the project's branch-and-cut: Gomory mixed-
// integer cuts (CglGomory), mixed-integer rounding (CglMixedIntegerRounding2),
// two-step MIR (CglTwomir), zero-half (CglZeroHalf), knapsack covers
// (CglKnapsackCover) and cliques (CglClique) for the binary columns; MIR is
// off by default (see CglSeparatorOptions).
//
// How the LP reaches Cgl: the node's LP as loaded in the backend (rows with
// the cuts in the LP, the root's column bounds) is copied into an
// OsiClpSolverInterface with the integer columns marked. With the Clp
// backend its optimal basis is copied in (ClpModel::copyinStatus) and Clp
// re-solves from it, which takes no pivots when the two agree, so the
// tableau-based generators (Gomory, two-step MIR's tableau rows) see the
// backend's own vertex. The Ipopt backend has no basis: only the row-based
// generators run (MIR, zero-half, knapsack cover, clique), on the LP point
// Ipopt returned; Gomory and Twomir are skipped.
//
// Validity: these cuts are derived from the rows and the column bounds of
// the LP handed to Cgl. At the root those bounds are the problem's (tightened
// only by reduced-cost fixing, which keeps every solution at least as good as
// the incumbent), so the cuts are valid for every solution the search still
// looks for; the separator's scope is kRootOnly and the branch-and-cut calls
// it at the root only (cuts from a branched node's LP would be local).
// Rows of the lazy (connectivity) family that are not yet in the LP do not
// matter: a cut valid for a relaxation is valid for the problem.
//
// Numerics: a cut is returned only when its violation at the LP point,
// divided by the Euclidean norm of its coefficients (its efficacy), exceeds
// `min_efficacy`, and when max |a_j| / min |a_j| <= max_dynamism; the most
// efficacious `max_cuts_per_round` are returned.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "solvers/cut_separator.h"

namespace coverwalk {

struct CglSeparatorOptions {
  bool gomory = true;                  // needs a basis (Clp)
  // CglMixedIntegerRounding2: off by default: on a tubes graph it took
  // 23.6 s over 21 root rounds for no cut at all (and none on the ship
  // stern or the rural postman instances either).
  bool mixed_integer_rounding = false;
  bool two_step_mir = true;            // CglTwomir; needs a basis (Clp)
  bool zero_half = true;               // CglZeroHalf
  bool knapsack_cover = true;          // binary columns only
  bool clique = true;                  // binary columns only
  int32_t max_cuts_per_round = 50;     // >= 1
  double min_efficacy = 1e-4;          // violation / ||a||, > 0
  double max_dynamism = 1e7;           // max |a| / min |a|, >= 1
  // Calls (root cut rounds) after which the separator stops. >= 0.
  int32_t max_rounds = 25;
  // Threads for the generators of one round (each on its own copy of the
  // LP); the cuts are merged in generator order, so they do not depend on
  // it. 0 = the hardware's count. >= 0.
  int32_t threads = 1;

  bool IsValid(std::string* error) const;
};

// Gomory, MIR, Twomir, zero-half, knapsack cover, clique.
inline constexpr int kCglGenerators = 6;
const char* CglGeneratorName(int generator);  // "gomory", "mir", ...

struct CglSeparatorStats {
  int64_t rounds = 0;
  int64_t basis_resolves = 0;   // LPs re-solved from the backend's basis
  int64_t resolve_pivots = 0;   // pivots they took (0 when bases agree)
  int64_t cuts_generated = 0;   // by Cgl, before the filters
  int64_t cuts_rejected = 0;    // by the efficacy and dynamism filters
  double setup_seconds = 0.0;   // copying the LP in and re-solving it
  // Per generator (index order of CglGeneratorName): wall seconds in
  // generateCuts and cuts generated.
  std::array<double, kCglGenerators> generator_seconds{};
  std::array<int64_t, kCglGenerators> generator_cuts{};
};

class CglSeparator final : public CutSeparator {
 public:
  // Throws InputError for invalid options.
  explicit CglSeparator(const CglSeparatorOptions& options = {});
  ~CglSeparator() override;

  const CglSeparatorStats& cgl_stats() const { return stats_; }

 protected:
  void DoSeparate(const SeparationContext& context,
                  std::vector<LpRow>* cuts) override;

 private:
  CglSeparatorOptions options_;
  CglSeparatorStats stats_;
};

}  // namespace coverwalk
