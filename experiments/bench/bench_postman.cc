// Whole-solve benchmark of the postman solvers (BENCHMARKS.md): for each
// coverage graph or instance given, in one run,
//   - IP (1) to proven optimality by our branch-and-cut (Clp and Ipopt),
//   - IP (1) by CBC's standard driver on the same IP (1) model (the
//     reference; it presolves on its own),
//   - the exact model by our branch-and-cut (Clp and Ipopt),
//   - with --cbc-exact, CBC on the compact single-commodity-flow exact model
//     (solvers/cbc_reference.h), a reference optimum when it finishes,
// every solve limited to --time-limit seconds (CBC's too, so that a run
// never hangs). One row per solve:
//   status      the search's status (ours: branch_and_cut.h; CBC:
//               optimal | infeasible | time_limit | other)
//   cost        IP (1): the best objective found; exact: the walk's cost
//   root_lp     the root LP bound before any cut
//   root_cuts   the root bound after the root cut loop (ours; CBC: after
//               its cut generators, on its preprocessed model)
//   bound       the final proven lower bound
//   seconds     wall clock of the search (ours: branch-and-cut only; CBC:
//               the driver call)
//   nodes       branch-and-bound nodes processed
// and per graph the ratio of our IP (1) time (Clp, with presolve) to CBC's.
// A value that does not exist prints as "-".
//
//   bench_postman [--time-limit S] [--skip-ipopt] [--cbc-exact] [--skip-exact]
//                 graph.cwg|instance.txt ...
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "core/errors.h"
#include "experiments/solve_command.h"
#include "solvers/cbc_reference.h"
#include "solvers/postman_solver.h"

namespace {

using coverwalk::CbcReferenceResult;
using coverwalk::CbcReferenceStatus;
using coverwalk::LpBackendKind;
using coverwalk::PostmanSolution;
using coverwalk::PostmanSolverOptions;

// A number in a 12-wide column, or "-" for NaN and infinities.
std::string Cell(double v) {
  if (!std::isfinite(v)) return "-";
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.4f", v);
  return buffer;
}

void Header() {
  std::printf("%-16s %-22s %-11s %12s %12s %12s %12s %9s %8s\n", "graph",
              "solve", "status", "cost", "root_lp", "root_cuts", "bound",
              "seconds", "nodes");
}

void Row(const std::string& graph, const std::string& what, std::string status,
         double cost, double root_lp, double root_cuts, double bound,
         double seconds, long long nodes) {
  // One token per column ("time limit" -> "time_limit").
  for (char& c : status) {
    if (c == ' ') c = '_';
  }
  std::printf("%-16s %-22s %-11s %12s %12s %12s %12s %9.3f %8lld\n",
              graph.c_str(), what.c_str(), status.c_str(), Cell(cost).c_str(),
              Cell(root_lp).c_str(), Cell(root_cuts).c_str(),
              Cell(bound).c_str(), seconds, nodes);
}

void CbcRow(const std::string& graph, const std::string& what,
            const CbcReferenceResult& cbc) {
  const double cost = cbc.status == CbcReferenceStatus::kOptimal
                          ? cbc.objective
                          : cbc.best_objective;
  const double bound = cbc.status == CbcReferenceStatus::kOptimal
                           ? cbc.objective
                           : cbc.best_bound;
  Row(graph, what, coverwalk::CbcReferenceStatusName(cbc.status), cost,
      cbc.root_lp_bound, cbc.root_bound, bound, cbc.seconds, cbc.nodes);
}

}  // namespace

int main(int argc, char** argv) {
  double time_limit = 60.0;
  bool ipopt = true;
  bool cbc_exact = false;
  bool exact_ours = true;
  std::vector<std::string> inputs;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--time-limit" && i + 1 < argc) {
      time_limit = std::atof(argv[++i]);
    } else if (arg == "--skip-ipopt") {
      ipopt = false;
    } else if (arg == "--cbc-exact") {
      cbc_exact = true;
    } else if (arg == "--skip-exact") {
      exact_ours = false;
    } else if (!arg.empty() && arg[0] == '-') {
      inputs.clear();  // --help or an unknown option: the usage line
      break;
    } else {
      inputs.push_back(arg);
    }
  }
  if (inputs.empty() || !(time_limit > 0.0)) {
    std::fprintf(stderr,
                 "usage: bench_postman [--time-limit S > 0] [--skip-ipopt] "
                 "[--cbc-exact] [--skip-exact] graph.cwg|instance.txt ...\n");
    return 2;
  }
  coverwalk::CbcReferenceOptions cbc_options;
  cbc_options.time_limit_seconds = time_limit;
  Header();
  for (const std::string& input : inputs) {
    coverwalk::CoverageGraph graph;
    try {
      graph = coverwalk::LoadGraphOrInstance(input);
    } catch (const coverwalk::InputError& e) {
      std::fprintf(stderr, "error: %s\n", e.what());
      return 2;
    }
    std::string name = input.substr(input.find_last_of('/') + 1);
    name = name.substr(0, name.find('.'));
    std::vector<LpBackendKind> backends = {LpBackendKind::kClp};
    if (ipopt) backends.push_back(LpBackendKind::kIpopt);
    double ours_clp_ip1 = 0.0;
    double ours_clp_ip1_objective = 0.0;
    for (const LpBackendKind kind : backends) {
      PostmanSolverOptions options;
      options.lp = kind;
      options.search.time_limit_seconds = time_limit;
      const std::string tag = coverwalk::LpBackendKindName(kind);
      const PostmanSolution approx =
          coverwalk::SolveApproximatePostman(graph, options);
      const coverwalk::BranchAndCutResult& a = approx.search;
      Row(name, "IP(1) ours " + tag,
          coverwalk::BranchAndCutStatusName(a.status), approx.ip1_objective,
          a.root_lp_bound, a.root_bound, a.bound, a.seconds, a.nodes);
      if (kind == LpBackendKind::kClp) {
        ours_clp_ip1 = approx.seconds;
        ours_clp_ip1_objective = approx.ip1_objective;
      }
      if (!exact_ours) continue;
      const PostmanSolution exact =
          coverwalk::SolveExactPostman(graph, options, &approx);
      const coverwalk::BranchAndCutResult& e = exact.search;
      Row(name, "exact ours " + tag,
          coverwalk::BranchAndCutStatusName(e.status), exact.cost,
          e.root_lp_bound, e.root_bound, exact.bound, e.seconds, e.nodes);
    }
    const CbcReferenceResult cbc =
        coverwalk::SolvePostmanIpWithCbc(graph, cbc_options);
    CbcRow(name, "IP(1) CBC", cbc);
    if (cbc_exact) {
      CbcRow(name, "exact CBC compact",
             coverwalk::SolveConnectedPostmanWithCbc(graph, cbc_options));
    }
    const double cbc_cost = cbc.status == CbcReferenceStatus::kOptimal
                                ? cbc.objective
                                : cbc.best_objective;
    std::printf(
        "%-16s IP(1) ours (clp, with presolve) / CBC: time %.3f, objective "
        "%s\n",
        name.c_str(), ours_clp_ip1 / cbc.seconds,
        Cell(std::isfinite(cbc_cost) ? ours_clp_ip1_objective / cbc_cost
                                     : std::nan(""))
            .c_str());
    std::fflush(stdout);
  }
  return 0;
}
