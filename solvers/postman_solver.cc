#include "solvers/postman_solver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <future>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "core/check.h"
#include "core/errors.h"
#include "core/parallel_for.h"
#include "solvers/postman_mip.h"
#include "solvers/postman_model.h"

namespace coverwalk {

namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}


void ThrowIfInvalid(const PostmanSolverOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError(error);
}

// Presolve, reduced graph and the stop for infeasible instances.
struct Prepared {
  PostmanPresolveResult presolve;
  CoverageGraph reduced;
  std::vector<int32_t> original_arc;
  double seconds = 0.0;
};

Prepared Prepare(const CoverageGraph& graph,
                 const PostmanSolverOptions& options) {
  const auto start = Clock::now();
  Prepared p;
  PostmanPresolveOptions presolve_options;
  presolve_options.restrict_to_depot_component = true;
  presolve_options.merge_identical_rows = options.presolve_rows;
  presolve_options.drop_dominated_rows = options.presolve_rows;
  p.presolve = PresolvePostman(graph, presolve_options);
  if (p.presolve.status == PostmanPresolveStatus::kReduced) {
    p.reduced = ReducedPostmanGraph(graph, p.presolve, &p.original_arc);
  }
  p.seconds = SecondsSince(start);
  return p;
}

std::vector<int32_t> UseOfWalk(const CoverageGraph& graph, const Walk& walk) {
  std::vector<int32_t> use(static_cast<size_t>(graph.num_arcs()), 0);
  for (const int32_t a : walk.arcs) ++use[static_cast<size_t>(a)];
  return use;
}

bool LeavesDepot(const CoverageGraph& graph, const Walk& walk) {
  return !walk.arcs.empty() &&
         graph.arcs[static_cast<size_t>(walk.arcs.front())].tail ==
             graph.depot;
}

// Fills the common fields of a solution from the presolve.
PostmanSolution StartSolution(PostmanMode mode, const CoverageGraph& graph,
                              const PostmanSolverOptions& options,
                              Prepared* prepared) {
  PostmanSolution s;
  s.mode = mode;
  s.lp = options.lp;
  s.observable_targets = graph.CountObservedTargets();
  s.presolve = prepared->presolve;
  s.presolve_seconds = prepared->seconds;
  if (prepared->presolve.status == PostmanPresolveStatus::kInfeasible) {
    s.status = PostmanStatus::kInfeasible;
    s.message = prepared->presolve.message;
    s.bound = std::numeric_limits<double>::infinity();
  }
  return s;
}

void FinishWalk(const CoverageGraph& graph, PostmanSolution* s) {
  s->cost = s->walk.cost;
  s->total_steps = static_cast<int64_t>(s->walk.arcs.size());
  s->covered_targets = CountCoveredTargets(graph, s->walk);
  s->gap = s->cost > 0.0 ? std::max(0.0, s->cost - s->bound) / s->cost
                         : (s->cost - s->bound <= 1e-9 ? 0.0 : 1.0);
}

// IP (1): rounding into a covering circulation as primal heuristic.
class ApproximateCallbacks : public BranchAndCutCallbacks {
 public:
  ApproximateCallbacks(const CoverageGraph& reduced, const PostmanMip& mip,
                       const PostmanHeuristicOptions& options)
      : reduced_(reduced), mip_(mip), options_(options) {}

  bool Heuristic(std::span<const double> x,
                 std::vector<double>* solution) override {
    const PostmanCirculationResult r = RoundToCoveringCirculation(
        reduced_, x.subspan(0, static_cast<size_t>(mip_.num_arcs)), options_);
    if (r.status != PostmanHeuristicStatus::kFound) return false;
    *solution = SolutionOfArcUse(mip_, r.use);
    return true;
  }

 private:
  const CoverageGraph& reduced_;
  const PostmanMip& mip_;
  const PostmanHeuristicOptions& options_;
};

// Exact model: lazy connectivity cuts; rounding into covering walks and,
// now and then, the exact model on the LP's support (restricted search).
class ExactCallbacks : public BranchAndCutCallbacks {
 public:
  ExactCallbacks(const CoverageGraph& reduced, const PostmanMip& mip,
                 const PostmanSolverOptions& options)
      : reduced_(reduced),
        mip_(mip),
        options_(options),
        separator_(reduced, mip, options.connectivity),
        start_(Clock::now()) {
    restricted_ = options;
    restricted_.search.node_limit = options.restricted_search.node_limit;
    restricted_.search.known_lower_bound =
        -std::numeric_limits<double>::infinity();
    restricted_.use_approximate_incumbent = true;
    // With Ipopt every LP costs 50-1000x what Clp's warm-started dual
    // simplex does (BENCHMARKS.md): the runs would eat the search's time.
    max_runs_ = options.lp == LpBackendKind::kClp
                    ? options.restricted_search.max_runs
                    : 0;
  }

  // The best walk known before the search (reduced arc ids).
  void SetBestWalk(const Walk& walk) { best_ = walk; }

  bool CheckIntegral(std::span<const double> x, std::vector<double>* solution,
                     std::vector<LpRow>* cuts) override {
    return separator_.SeparateIntegral(x, solution, cuts);
  }
  // Fractional points: the branch-and-cut runs it as a CutSeparator.
  ConnectivitySeparator* separator() { return &separator_; }
  // A restricted run started at one heuristic call is used
  // calls_between_runs calls later, when the next one may start (or by
  // TakeLastRun after the search): with threads >= 2 it runs in the
  // background meanwhile, with one thread at once. Either way the search
  // sees its walk at the same point, so the thread count changes the time
  // it takes and not the answers (limits by wall time aside).
  bool Heuristic(std::span<const double> x,
                 std::vector<double>* solution) override {
    const std::span<const double> arc_x =
        x.subspan(0, static_cast<size_t>(mip_.num_arcs));
    std::optional<Walk> found;
    // Runs may start every calls_between_runs calls: the previous one is
    // collected first.
    if (calls_ - launch_call_ >=
        options_.restricted_search.calls_between_runs) {
      found = CollectRun();
    }
    const PostmanHeuristicResult r =
        RoundToCoveringWalk(reduced_, arc_x, options_.heuristic);
    if (r.status == PostmanHeuristicStatus::kFound &&
        LeavesDepot(reduced_, r.walk) &&
        (!found || r.walk.cost < found->cost)) {
      found = r.walk;
    }
    const RestrictedSearchOptions& rs = options_.restricted_search;
    const int64_t call = calls_++;
    if (runs_ < max_runs_ && call % rs.calls_between_runs == 0) {
      std::vector<uint8_t> keep(arc_x.size(), 0);
      for (size_t a = 0; a < arc_x.size(); ++a) {
        keep[a] = arc_x[a] > rs.support_tolerance ? 1 : 0;
      }
      for (const int32_t a : best_.arcs) keep[static_cast<size_t>(a)] = 1;
      if (found) {
        for (const int32_t a : found->arcs) keep[static_cast<size_t>(a)] = 1;
      }
      // No run may outlast the search's own time limit, nor the runs
      // together their share of it.
      const double remaining = std::min(
          options_.search.time_limit_seconds - SecondsSince(start_),
          rs.max_time_fraction * options_.search.time_limit_seconds -
              restricted_seconds_);
      if (keep != last_keep_ && remaining > 0.0) {  // a new neighbourhood
        ++runs_;
        last_keep_ = keep;
        restricted_.search.time_limit_seconds = std::min(
            options_.restricted_search.time_limit_seconds, remaining);
        launch_call_ = call;
        StartRun(std::move(keep));
      }
    }
    if (!found) return false;
    if (best_.arcs.empty() || found->cost < best_.cost) best_ = *found;
    *solution = SolutionOfArcUse(mip_, UseOfWalk(reduced_, *found));
    return true;
  }
  // After the search: the walk of the run still waiting to be used (waits
  // for a background run), when it is better than every walk seen.
  std::optional<Walk> TakeLastRun() {
    std::optional<Walk> w = CollectRun();
    if (w && !best_.arcs.empty() && w->cost >= best_.cost) w.reset();
    return w;
  }
  double restricted_seconds() const { return restricted_seconds_; }
  int64_t restricted_runs() const { return runs_; }
  const ConnectivitySeparatorStats& stats() const {
    return separator_.connectivity_stats();
  }

 private:
  const CoverageGraph& reduced_;
  const PostmanMip& mip_;
  const PostmanSolverOptions& options_;
  ConnectivitySeparator separator_;
  Clock::time_point start_;          // of the search
  PostmanSolverOptions restricted_;  // the restricted runs' options
  Walk best_;
  int32_t max_runs_ = 0;
  int32_t runs_ = 0;
  double restricted_seconds_ = 0.0;  // spent in restricted runs
  int64_t calls_ = 0;
  std::vector<uint8_t> last_keep_;

  struct RestrictedRun {
    std::optional<Walk> walk;  // reduced arc ids, leaving the depot
    double seconds = 0.0;
  };
  static RestrictedRun Run(const CoverageGraph& graph,
                           const std::vector<uint8_t>& keep,
                           const PostmanSolverOptions& options) {
    const auto run_start = Clock::now();
    RestrictedRun run;
    run.walk = SolveRestricted(graph, keep, options);
    if (run.walk && !LeavesDepot(graph, *run.walk)) run.walk.reset();
    run.seconds = SecondsSince(run_start);
    return run;
  }
  void StartRun(std::vector<uint8_t> keep) {
    CW_CHECK(!pending_.valid(), "restricted search: a run is still pending");
    if (ResolveThreadCount(options_.restricted_search.threads) >= 2) {
      // The run's own separators stay on one thread: the search has the
      // other core.
      PostmanSolverOptions run_options = restricted_;
      run_options.SetThreads(1);
      pending_ = std::async(std::launch::async,
                            [graph = &reduced_, keep = std::move(keep),
                             run_options = std::move(run_options)] {
                              return Run(*graph, keep, run_options);
                            });
    } else {
      std::promise<RestrictedRun> done;
      done.set_value(Run(reduced_, keep, restricted_));
      pending_ = done.get_future();
    }
  }
  std::optional<Walk> CollectRun() {
    if (!pending_.valid()) return std::nullopt;
    RestrictedRun run = pending_.get();
    restricted_seconds_ += run.seconds;
    return std::move(run.walk);
  }
  // The run started at heuristic call launch_call_ (valid() until
  // collected).
  std::future<RestrictedRun> pending_;
  int64_t launch_call_ = 0;
};

// The separators of both models besides connectivity. Cgl runs first in a
// round: it derives its cuts from the LP whose vertex x is, so its copy of
// the basis re-solves without pivots; rows the others add this round would
// move that vertex.
struct ModelSeparators {
  std::unique_ptr<ParitySeparator> parity;
  std::unique_ptr<CglSeparator> cgl;

  // `ip1`: for IP (1), where the families run only with ip1_cuts.
  ModelSeparators(const CoverageGraph& reduced, const PostmanMip& mip,
                  const PostmanSolverOptions& options, bool ip1) {
    const bool allowed = !ip1 || options.ip1_cuts;
    if (allowed && options.parity_cuts) {
      parity = std::make_unique<ParitySeparator>(reduced, mip.coverage_rows,
                                                 options.parity);
    }
    if (allowed && options.cgl_cuts) {
      cgl = std::make_unique<CglSeparator>(options.cgl);
    }
  }
  // In running order: Cgl, then `connectivity` (may be null), then parity.
  std::vector<CutSeparator*> list(CutSeparator* connectivity = nullptr) const {
    std::vector<CutSeparator*> out;
    if (cgl) out.push_back(cgl.get());
    if (connectivity != nullptr) out.push_back(connectivity);
    if (parity) out.push_back(parity.get());
    return out;
  }
};

// `problem` is copied: the callbacks keep referring to the PostmanMip.
BranchAndCutResult RunSearch(MixedIntegerProblem problem,
                             BranchAndCutCallbacks* callbacks,
                             const std::vector<CutSeparator*>& separators,
                             const PostmanSolverOptions& options,
                             const BranchAndCutOptions& search,
                             const std::vector<double>* incumbent) {
  std::unique_ptr<LpBackend> backend =
      MakeLpBackend(options.lp, options.lp_options);
  BranchAndCut bc(std::move(problem), backend.get(), callbacks, search);
  for (CutSeparator* separator : separators) bc.AddSeparator(separator);
  if (incumbent != nullptr) bc.SetIncumbent(*incumbent);
  return bc.Solve();
}

PostmanStatus StatusOfSearch(const BranchAndCutResult& r) {
  if (!r.has_solution) {
    return r.status == BranchAndCutStatus::kInfeasible
               ? PostmanStatus::kInfeasible
               : PostmanStatus::kNoWalk;
  }
  return r.status == BranchAndCutStatus::kOptimal ||
                 r.status == BranchAndCutStatus::kGapReached
             ? PostmanStatus::kOptimal
             : PostmanStatus::kFeasible;
}

}  // namespace

const char* PostmanModeName(PostmanMode mode) {
  switch (mode) {
    case PostmanMode::kApproximate:
      return "approx";
    case PostmanMode::kExact:
      return "exact";
  }
  return "unknown";
}

const char* PostmanStatusName(PostmanStatus status) {
  switch (status) {
    case PostmanStatus::kOptimal:
      return "optimal";
    case PostmanStatus::kFeasible:
      return "feasible";
    case PostmanStatus::kInfeasible:
      return "infeasible";
    case PostmanStatus::kNoWalk:
      return "no walk";
  }
  return "unknown";
}

void PostmanSolverOptions::SetThreads(int32_t threads) {
  cgl.threads = threads;
  connectivity.threads = threads;
  restricted_search.threads = threads;
  search.strong_branching_threads = threads;
}

bool PostmanSolverOptions::IsValid(std::string* error) const {
  if (!lp_options.IsValid(error)) return false;
  if (!search.IsValid(error)) return false;
  if (!connectivity.IsValid(error)) return false;
  if (!heuristic.IsValid(error)) return false;
  if (!restricted_search.IsValid(error)) return false;
  if (!parity.IsValid(error)) return false;
  if (!cgl.IsValid(error)) return false;
  if (ip1_stage_node_limit < 1) {
    if (error != nullptr) {
      *error = "PostmanSolverOptions: ip1_stage_node_limit = " +
               std::to_string(ip1_stage_node_limit) + " must be >= 1";
    }
    return false;
  }
  if (!(ip1_stage_fraction > 0.0 && ip1_stage_fraction <= 1.0)) {
    if (error != nullptr) {
      std::ostringstream out;
      out << "PostmanSolverOptions: ip1_stage_fraction = " << ip1_stage_fraction
          << " must be in (0, 1]";
      *error = out.str();
    }
    return false;
  }
  return true;
}

std::string PostmanSolution::BriefReport() const {
  std::ostringstream out;
  out.precision(6);
  out << PostmanModeName(mode) << " (" << LpBackendKindName(lp)
      << "): " << PostmanStatusName(status);
  if (has_walk()) {
    out << ", cost " << cost << " m, bound " << bound;
    out << ", gap " << FormatGapPercent(gap);
    out << ", " << total_steps << " steps";
    if (mode == PostmanMode::kApproximate) {
      out << " (" << subtour_steps << " in " << subtours << " subtours)";
    }
    out << ", covers " << covered_targets << "/" << observable_targets;
  }
  out.precision(4);
  out << ", " << seconds << " s";
  return out.str();
}

std::string PostmanSolution::FullReport() const {
  std::ostringstream out;
  out << BriefReport() << "\n";
  if (!message.empty()) out << "  " << message << "\n";
  out << "  presolve: " << presolve.BriefReport() << "\n";
  if (mode == PostmanMode::kApproximate && has_walk()) {
    out.precision(8);
    out << "  IP (1) objective " << ip1_objective << " m; subtours cost "
        << subtour_cost << " m, connecting arcs " << connecting_cost
        << " m\n";
  }
  if (mode == PostmanMode::kExact) {
    out << "  separation: " << separation.max_flow_runs << " max-flows, "
        << separation.row_flow_runs << " row flows ("
        << separation.row_flow_cuts << " cuts), " << separation.usage_cuts
        << " usage cuts, " << separation.group_cuts << " group-cutset cuts\n";
  }
  std::string search_report = search.FullReport();
  out << search_report;
  return out.str();
}

PostmanSolution SolveApproximatePostman(const CoverageGraph& graph,
                                        const PostmanSolverOptions& options) {
  const auto start = Clock::now();
  ValidatePostmanGraph(graph, "SolveApproximatePostman");
  ThrowIfInvalid(options);
  Prepared prepared = Prepare(graph, options);
  PostmanSolution s =
      StartSolution(PostmanMode::kApproximate, graph, options, &prepared);
  if (s.status == PostmanStatus::kInfeasible) {
    s.seconds = SecondsSince(start);
    return s;
  }
  const PostmanMip layout = BuildApproximatePostmanMip(
      prepared.reduced, prepared.presolve.rows, prepared.original_arc);
  ApproximateCallbacks callbacks(prepared.reduced, layout, options.heuristic);
  ModelSeparators separators(prepared.reduced, layout, options, /*ip1=*/true);
  BranchAndCutOptions search = options.search;
  search.time_limit_seconds = std::max(
      1e-3, options.search.time_limit_seconds - SecondsSince(start));
  s.search = RunSearch(layout.problem, &callbacks, separators.list(), options,
                       search, nullptr);
  if (separators.cgl) s.cgl = separators.cgl->cgl_stats();
  s.status = StatusOfSearch(s.search);
  s.bound = s.search.bound;
  if (!s.search.has_solution) {
    s.message = s.search.message;
    s.seconds = SecondsSince(start);
    return s;
  }
  s.ip1_objective = s.search.objective;
  const std::vector<int32_t> use = ArcUseOfSolution(layout, s.search.solution);
  const std::vector<std::vector<int32_t>> subtours =
      SplitSubtours(prepared.reduced, use);
  const ConnectSubtoursResult joined =
      ConnectSubtours(prepared.reduced, subtours);
  // Every arc of the reduced graph lies in q0's strongly connected
  // component, so Algorithm 5 always reaches every subtour.
  CW_CHECK(joined.status == ConnectSubtoursStatus::kConnected,
           joined.message.c_str());
  s.walk = MapWalkArcs(joined.walk, prepared.original_arc);
  s.subtours = static_cast<int32_t>(subtours.size());
  s.subtour_steps = joined.subtour_steps;
  s.subtour_cost = joined.subtour_cost;
  s.connecting_cost = joined.connecting_cost;
  s.connecting = joined.connecting;
  FinishWalk(graph, &s);
  s.message = s.search.message;
  s.seconds = SecondsSince(start);
  return s;
}

PostmanSolution SolveExactPostman(const CoverageGraph& graph,
                                  const PostmanSolverOptions& options,
                                  const PostmanSolution* approximate) {
  const auto start = Clock::now();
  ValidatePostmanGraph(graph, "SolveExactPostman");
  ThrowIfInvalid(options);
  PostmanSolution approx_storage;
  if (approximate == nullptr && options.use_approximate_incumbent) {
    // The IP (1) stage: a capped share of the time (its walk and bound are
    // what the exact search needs from it; the exact model's own bound soon
    // passes IP (1)'s).
    PostmanSolverOptions stage = options;
    stage.search.time_limit_seconds =
        options.ip1_stage_fraction * options.search.time_limit_seconds;
    stage.search.node_limit =
        std::min(options.search.node_limit, options.ip1_stage_node_limit);
    approx_storage = SolveApproximatePostman(graph, stage);
    approximate = &approx_storage;
  }
  const double ip1_stage_seconds = SecondsSince(start);
  Prepared prepared = Prepare(graph, options);
  PostmanSolution s =
      StartSolution(PostmanMode::kExact, graph, options, &prepared);
  if (s.status == PostmanStatus::kInfeasible) {
    s.seconds = SecondsSince(start);
    return s;
  }
  const PostmanMip layout = BuildExactPostmanMip(
      prepared.reduced, prepared.presolve.rows, prepared.original_arc);

  BranchAndCutOptions search = options.search;
  std::vector<double> incumbent;
  Walk incumbent_walk;
  bool have_incumbent = false;
  if (approximate != nullptr &&
      approximate->status != PostmanStatus::kInfeasible &&
      std::isfinite(approximate->bound)) {
    // IP (1)'s bound is proven even when its search stopped early.
    search.known_lower_bound =
        std::max(search.known_lower_bound, approximate->bound);
  }
  if (approximate != nullptr && approximate->has_walk()) {
    // The approximate walk in reduced arc ids, shortened by ImproveWalk.
    std::vector<int32_t> reduced_of(static_cast<size_t>(graph.num_arcs()), -1);
    for (size_t r = 0; r < prepared.original_arc.size(); ++r) {
      reduced_of[static_cast<size_t>(prepared.original_arc[r])] =
          static_cast<int32_t>(r);
    }
    Walk walk;
    bool mapped = true;
    for (const int32_t a : approximate->walk.arcs) {
      const int32_t r = reduced_of[static_cast<size_t>(a)];
      if (r < 0) {
        mapped = false;
        break;
      }
      walk.arcs.push_back(r);
    }
    if (mapped) {
      walk.cost = WalkCost(prepared.reduced, walk.arcs);
      walk = ImproveWalk(prepared.reduced, walk,
                         options.heuristic.improvement);
      if (LeavesDepot(prepared.reduced, walk)) {
        incumbent = SolutionOfArcUse(layout, UseOfWalk(prepared.reduced, walk));
        incumbent_walk = walk;
        have_incumbent = true;
      }
    }
  }
  // What is left of the time limit after the IP (1) stage and the set-up.
  search.time_limit_seconds = std::max(
      1e-3, options.search.time_limit_seconds - SecondsSince(start));
  PostmanSolverOptions exact_options = options;
  exact_options.search.time_limit_seconds = search.time_limit_seconds;
  ExactCallbacks callbacks(prepared.reduced, layout, exact_options);
  if (have_incumbent) callbacks.SetBestWalk(incumbent_walk);
  ModelSeparators separators(prepared.reduced, layout, options, /*ip1=*/false);
  const std::vector<CutSeparator*> list =
      separators.list(callbacks.separator());
  const auto search_start = Clock::now();
  s.search = RunSearch(layout.problem, &callbacks, list, options, search,
                       have_incumbent ? &incumbent : nullptr);
  if (std::optional<Walk> late = callbacks.TakeLastRun();
      late && s.search.status != BranchAndCutStatus::kInfeasible &&
      (!s.search.has_solution || late->cost < s.search.objective - 1e-9)) {
    // The last restricted run's walk came after the search's last heuristic
    // call.
    s.search.solution =
        SolutionOfArcUse(layout, UseOfWalk(prepared.reduced, *late));
    s.search.objective = late->cost;
    s.search.has_solution = true;
    s.search.gap = std::max(0.0, late->cost - s.search.bound) /
                   std::max(1e-12, std::abs(late->cost));
  }
  s.search_seconds = SecondsSince(search_start);
  s.restricted_runs = callbacks.restricted_runs();
  s.restricted_seconds = callbacks.restricted_seconds();
  if (separators.cgl) s.cgl = separators.cgl->cgl_stats();
  s.ip1_stage_seconds = approximate == &approx_storage ? ip1_stage_seconds : 0.0;
  s.separation = callbacks.stats();
  s.status = StatusOfSearch(s.search);
  s.bound = s.search.bound;
  s.message = s.search.message;
  if (s.search.has_solution) {
    const std::vector<int32_t> use =
        ArcUseOfSolution(layout, s.search.solution);
    const Walk walk = ExtractWalk(prepared.reduced, use);
    s.walk = MapWalkArcs(walk, prepared.original_arc);
    s.subtours = 1;
    s.subtour_steps = static_cast<int64_t>(s.walk.arcs.size());
    s.subtour_cost = s.walk.cost;
    s.connecting.assign(s.walk.arcs.size(), 0);
    FinishWalk(graph, &s);
  }
  s.seconds = SecondsSince(start);
  return s;
}

}  // namespace coverwalk
