// Whole-solve benchmark of the postman solvers (BENCHMARKS.md): for each
// coverage graph or instance given, in one run,
//   - IP (1) to proven optimality by our branch-and-cut (Clp and Ipopt),
//   - IP (1) by CBC's standard driver on the same IP (1) model (the
//     reference; it presolves on its own),
//   - the exact model by our branch-and-cut (Clp and Ipopt),
// and prints times, objectives and the ratio of our IP (1) time to CBC's.
//
//   bench_postman [--time-limit S] [--skip-ipopt] graph.cwg ...
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "experiments/solve_command.h"
#include "solvers/cbc_reference.h"
#include "solvers/postman_solver.h"

namespace {

using coverwalk::LpBackendKind;
using coverwalk::PostmanSolution;
using coverwalk::PostmanSolverOptions;

double Now() {
  return std::chrono::duration<double>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

void Row(const char* graph, const char* what, const char* status, double cost,
         double bound, double seconds, long long nodes) {
  std::printf("%-16s %-22s %-11s %12.4f %12.4f %9.3f %8lld\n", graph, what,
              status, cost, bound, seconds, nodes);
}

}  // namespace

int main(int argc, char** argv) {
  double time_limit = 60.0;
  bool ipopt = true;
  std::vector<std::string> inputs;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--time-limit" && i + 1 < argc) {
      time_limit = std::atof(argv[++i]);
    } else if (arg == "--skip-ipopt") {
      ipopt = false;
    } else {
      inputs.push_back(arg);
    }
  }
  if (inputs.empty()) {
    std::fprintf(stderr,
                 "usage: bench_postman [--time-limit S] [--skip-ipopt] "
                 "graph.cwg|instance.txt ...\n");
    return 2;
  }
  std::printf("%-16s %-22s %-11s %12s %12s %9s %8s\n", "graph", "solve",
              "status", "cost", "bound", "seconds", "nodes");
  for (const std::string& input : inputs) {
    const coverwalk::CoverageGraph graph =
        coverwalk::LoadGraphOrInstance(input);
    std::string name = input.substr(input.find_last_of('/') + 1);
    name = name.substr(0, name.find('.'));
    std::vector<LpBackendKind> backends = {LpBackendKind::kClp};
    if (ipopt) backends.push_back(LpBackendKind::kIpopt);
    double ours_clp_ip1 = 0.0;
    for (const LpBackendKind kind : backends) {
      PostmanSolverOptions options;
      options.lp = kind;
      options.search.time_limit_seconds = time_limit;
      const std::string tag = coverwalk::LpBackendKindName(kind);
      const PostmanSolution approx =
          coverwalk::SolveApproximatePostman(graph, options);
      Row(name.c_str(), ("IP(1) ours " + tag).c_str(),
          coverwalk::BranchAndCutStatusName(approx.search.status),
          approx.ip1_objective, approx.search.bound, approx.search.seconds,
          approx.search.nodes);
      if (kind == LpBackendKind::kClp) ours_clp_ip1 = approx.seconds;
      const PostmanSolution exact =
          coverwalk::SolveExactPostman(graph, options, &approx);
      Row(name.c_str(), ("exact ours " + tag).c_str(),
          coverwalk::BranchAndCutStatusName(exact.search.status), exact.cost,
          exact.bound, exact.search.seconds, exact.search.nodes);
    }
    const double start = Now();
    const coverwalk::CbcReferenceResult cbc =
        coverwalk::SolvePostmanIpWithCbc(graph);
    const double cbc_seconds = Now() - start;
    Row(name.c_str(), "IP(1) CBC",
        coverwalk::CbcReferenceStatusName(cbc.status), cbc.objective,
        cbc.objective, cbc_seconds, -1);
    std::printf("%-16s IP(1) time ours (clp, with presolve) / CBC = %.3f\n",
                name.c_str(), ours_clp_ip1 / cbc_seconds);
    std::fflush(stdout);
  }
  return 0;
}
