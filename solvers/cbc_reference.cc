#include "solvers/cbc_reference.h"

#include <CbcModel.hpp>
#include <CbcSolver.hpp>
#include <CoinTypes.hpp>
#include <OsiClpSolverInterface.hpp>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/errors.h"

namespace coverwalk {
namespace {

constexpr double kIntegralityTolerance = 1e-6;
constexpr double kFeasibilityTolerance = 1e-6;

// CbcMain1's callback: no user action at any stage.
int NoCallback(CbcModel* /*model*/, int /*where_from*/) { return 0; }

double ToOsi(double v, double infinity) {
  if (v == kLpInfinity) return infinity;
  if (v == -kLpInfinity) return -infinity;
  return v;
}

// Checks `x` against the model's bounds and rows; returns "" or the first
// violation.
std::string FirstViolation(const LpModel& lp, const std::vector<double>& x) {
  std::ostringstream out;
  for (int32_t j = 0; j < lp.num_cols(); ++j) {
    const double v = x[static_cast<size_t>(j)];
    if (v < lp.col_lo(j) - kFeasibilityTolerance ||
        v > lp.col_hi(j) + kFeasibilityTolerance) {
      out << "column " << j << " = " << v << " outside [" << lp.col_lo(j)
          << ", " << lp.col_hi(j) << "]";
      return out.str();
    }
  }
  const std::vector<double> activity = lp.RowActivity(x);
  for (int32_t r = 0; r < lp.num_rows(); ++r) {
    const double v = activity[static_cast<size_t>(r)];
    if (v < lp.row_lo(r) - kFeasibilityTolerance ||
        v > lp.row_hi(r) + kFeasibilityTolerance) {
      out << "row " << r << " activity " << v << " outside [" << lp.row_lo(r)
          << ", " << lp.row_hi(r) << "]";
      return out.str();
    }
  }
  return "";
}

}  // namespace

const char* CbcReferenceStatusName(CbcReferenceStatus status) {
  switch (status) {
    case CbcReferenceStatus::kOptimal:
      return "optimal";
    case CbcReferenceStatus::kInfeasible:
      return "infeasible";
    case CbcReferenceStatus::kTimeLimit:
      return "time_limit";
    case CbcReferenceStatus::kOther:
      return "other";
  }
  return "unknown";
}

bool CbcReferenceOptions::IsValid(std::string* error) const {
  if (!(time_limit_seconds > 0.0)) {
    if (error != nullptr) {
      std::ostringstream out;
      out << "CbcReferenceOptions: time_limit_seconds = " << time_limit_seconds
          << " must be > 0 (infinity = no limit)";
      *error = out.str();
    }
    return false;
  }
  return true;
}

CbcReferenceResult SolveMilpWithCbc(const LpModel& lp,
                                    const std::vector<uint8_t>& integer,
                                    const CbcReferenceOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError(error);
  if (integer.size() != static_cast<size_t>(lp.num_cols())) {
    std::ostringstream out;
    out << "SolveMilpWithCbc: " << integer.size() << " integrality flags for "
        << lp.num_cols() << " columns";
    throw InputError(out.str());
  }

  OsiClpSolverInterface solver;
  solver.messageHandler()->setLogLevel(0);
  const double inf = solver.getInfinity();
  const LpSparseMatrix csc = lp.ColumnMajor();
  std::vector<CoinBigIndex> start(csc.start.begin(), csc.start.end());
  std::vector<int> index(csc.index.begin(), csc.index.end());
  std::vector<double> col_lo(lp.col_lo()), col_hi(lp.col_hi());
  std::vector<double> row_lo(lp.row_lo()), row_hi(lp.row_hi());
  for (double& v : col_lo) v = ToOsi(v, inf);
  for (double& v : col_hi) v = ToOsi(v, inf);
  for (double& v : row_lo) v = ToOsi(v, inf);
  for (double& v : row_hi) v = ToOsi(v, inf);
  solver.loadProblem(lp.num_cols(), lp.num_rows(), start.data(), index.data(),
                     csc.value.data(), col_lo.data(), col_hi.data(),
                     lp.costs().data(), row_lo.data(), row_hi.data());
  if (solver.getNumCols() != lp.num_cols() ||
      solver.getNumRows() != lp.num_rows()) {
    std::ostringstream out;
    out << "CBC reference: after loadProblem the solver has "
        << solver.getNumRows() << " rows and " << solver.getNumCols()
        << " columns, expected " << lp.num_rows() << " and " << lp.num_cols();
    throw std::runtime_error(out.str());
  }
  for (int32_t j = 0; j < lp.num_cols(); ++j) {
    if (integer[static_cast<size_t>(j)] != 0) solver.setInteger(j);
  }

  CbcModel model(solver);
  model.setLogLevel(0);
  CbcSolverUsefulData data;
  CbcMain0(model, data);
  data.noPrinting_ = true;
  std::vector<std::string> args = {"coverwalk_cbc_reference", "-log", "0"};
  if (std::isfinite(options.time_limit_seconds)) {
    std::ostringstream seconds;
    seconds.precision(17);
    seconds << options.time_limit_seconds;
    args.insert(args.end(), {"-timeMode", "elapsed", "-sec", seconds.str()});
  }
  args.insert(args.end(), {"-solve", "-quit"});
  std::vector<const char*> argv;
  for (const std::string& arg : args) argv.push_back(arg.c_str());
  const auto started = std::chrono::steady_clock::now();
  const int rc = CbcMain1(static_cast<int>(argv.size()), argv.data(), model,
                          NoCallback, data);
  CbcReferenceResult result;
  result.seconds = std::chrono::duration<double>(
                       std::chrono::steady_clock::now() - started)
                       .count();
  if (rc != 0) {
    throw std::runtime_error("CBC reference: CbcMain1 returned " +
                             std::to_string(rc));
  }

  result.nodes = model.getNodeCount();
  // Values of 1e50 and more are CBC's "not set".
  const auto reported = [](double v) {
    return std::isfinite(v) && std::fabs(v) < 1e50
               ? v
               : std::numeric_limits<double>::quiet_NaN();
  };
  result.root_lp_bound = reported(model.getContinuousObjective());
  result.root_bound = reported(model.rootObjectiveAfterCuts());
  if (model.bestSolution() != nullptr) {
    result.best_objective = model.getObjValue();
  }
  const double bound = model.getBestPossibleObjValue();
  if (std::isfinite(bound) && std::fabs(bound) < 1e50) {
    result.best_bound = bound;
  }
  // CBC 2.10's preprocessing, when the time limit strikes inside it, gives
  // up and the driver reports "pre-processing says infeasible" (status 0,
  // secondary 1: the same as a proof). An infeasibility reported after the
  // limit has passed is therefore no proof.
  const bool out_of_time = std::isfinite(options.time_limit_seconds) &&
                           result.seconds >= options.time_limit_seconds;
  if (model.isProvenInfeasible() && !out_of_time) {
    result.status = CbcReferenceStatus::kInfeasible;
    result.message = "CBC proved the model infeasible";
    return result;
  }
  if (!model.isProvenOptimal() &&
      (model.isSecondsLimitReached() || out_of_time)) {
    std::ostringstream out;
    out << "CBC stopped at the time limit of " << options.time_limit_seconds
        << " s (best objective " << result.best_objective << ", bound "
        << result.best_bound << ")";
    result.status = CbcReferenceStatus::kTimeLimit;
    result.message = out.str();
    return result;
  }
  if (!model.isProvenOptimal()) {
    std::ostringstream out;
    out << "CBC stopped without proving optimality (status " << model.status()
        << ", secondary " << model.secondaryStatus() << ")";
    result.message = out.str();
    return result;
  }
  const double* best = model.bestSolution();
  if (best == nullptr || model.getNumCols() != lp.num_cols()) {
    throw std::runtime_error(
        "CBC reference: optimal status but no solution of the model's size");
  }
  result.solution.assign(best, best + lp.num_cols());
  for (int32_t j = 0; j < lp.num_cols(); ++j) {
    if (integer[static_cast<size_t>(j)] == 0) continue;
    double& v = result.solution[static_cast<size_t>(j)];
    const double rounded = std::round(v);
    if (std::fabs(v - rounded) > kIntegralityTolerance) {
      std::ostringstream out;
      out << "CBC reference: integer column " << j << " = " << v
          << " in the optimal solution";
      throw std::runtime_error(out.str());
    }
    v = rounded;
  }
  const std::string violation = FirstViolation(lp, result.solution);
  if (!violation.empty()) {
    throw std::runtime_error("CBC reference: the rounded solution violates " +
                             violation);
  }
  result.status = CbcReferenceStatus::kOptimal;
  result.cbc_objective = model.getObjValue();
  result.objective = lp.Objective(result.solution);
  result.message = "optimal";
  return result;
}

ConnectedPostmanModel BuildConnectedPostmanModel(const CoverageGraph& graph) {
  ConnectedPostmanModel model;
  model.ip = BuildPostmanModel(graph);
  LpModel& lp = model.ip.lp;
  const int32_t n = graph.num_nodes();
  const int32_t depot = graph.depot;
  const double big_m = static_cast<double>(n);

  // Conservation rows f(in(i)) - f(out(i)) - u_i = 0 for i != depot.
  std::vector<int32_t> conservation_row(static_cast<size_t>(n), -1);
  for (int32_t i = 0; i < n; ++i) {
    if (i != depot) {
      conservation_row[static_cast<size_t>(i)] =
          lp.AddRow(0.0, 0.0, std::span<const LpTerm>());
    }
  }
  model.flow_columns.reserve(static_cast<size_t>(graph.num_arcs()));
  for (int32_t a = 0; a < graph.num_arcs(); ++a) {
    const GraphArc& arc = graph.arcs[static_cast<size_t>(a)];
    std::vector<LpTerm> entries;
    if (arc.tail != arc.head) {
      const int32_t out_row = conservation_row[static_cast<size_t>(arc.tail)];
      const int32_t in_row = conservation_row[static_cast<size_t>(arc.head)];
      if (out_row >= 0) entries.push_back({out_row, -1.0});
      if (in_row >= 0) entries.push_back({in_row, 1.0});
    }
    const int32_t f = lp.AddColumn(0.0, 0.0, kLpInfinity, entries);
    model.flow_columns.push_back(f);
    lp.AddRow(-kLpInfinity, 0.0, {{a, -big_m}, {f, 1.0}});  // f_a <= n x_a
  }
  model.usage_columns.assign(static_cast<size_t>(n), -1);
  std::vector<std::vector<LpTerm>> in_x(static_cast<size_t>(n));
  for (int32_t a = 0; a < graph.num_arcs(); ++a) {
    in_x[static_cast<size_t>(graph.arcs[static_cast<size_t>(a)].head)]
        .push_back({a, 1.0});
  }
  for (int32_t i = 0; i < n; ++i) {
    if (i == depot) continue;
    const int32_t row = conservation_row[static_cast<size_t>(i)];
    const int32_t u = lp.AddColumn(0.0, 0.0, 1.0, {{row, -1.0}});
    model.usage_columns[static_cast<size_t>(i)] = u;
    // u_i - x(in(i)) <= 0.
    std::vector<LpTerm> terms = in_x[static_cast<size_t>(i)];
    for (LpTerm& t : terms) t.value = -1.0;
    terms.push_back({u, 1.0});
    lp.AddRow(-kLpInfinity, 0.0, terms);
  }
  model.cover_columns.assign(static_cast<size_t>(graph.num_arcs()), -1);
  std::vector<std::vector<LpTerm>> covering(
      static_cast<size_t>(graph.num_targets));
  for (int32_t a = 0; a < graph.num_arcs(); ++a) {
    if (graph.Observations(a).empty()) continue;
    const int32_t y = lp.AddColumn(0.0, 0.0, 1.0);
    model.cover_columns[static_cast<size_t>(a)] = y;
    lp.AddRow(-kLpInfinity, 0.0, {{a, -1.0}, {y, 1.0}});  // y_a <= x_a
    const int32_t tail = graph.arcs[static_cast<size_t>(a)].tail;
    if (tail != depot) {  // y_a <= u_tail
      lp.AddRow(
          -kLpInfinity, 0.0,
          {{model.usage_columns[static_cast<size_t>(tail)], -1.0}, {y, 1.0}});
    }
    for (const int32_t k : graph.Observations(a)) {
      covering[static_cast<size_t>(k)].push_back({y, 1.0});
    }
  }
  for (const std::vector<LpTerm>& terms : covering) {
    if (!terms.empty()) lp.AddRow(1.0, kLpInfinity, terms);
  }
  model.ip.integer.assign(static_cast<size_t>(lp.num_cols()), 0);
  for (int32_t a = 0; a < graph.num_arcs(); ++a) {
    model.ip.integer[static_cast<size_t>(a)] = 1;
  }
  for (const int32_t u : model.usage_columns) {
    if (u >= 0) model.ip.integer[static_cast<size_t>(u)] = 1;
  }
  for (const int32_t y : model.cover_columns) {
    if (y >= 0) model.ip.integer[static_cast<size_t>(y)] = 1;
  }
  return model;
}

std::vector<int32_t> ArcUse(const CoverageGraph& graph,
                            const CbcReferenceResult& result) {
  std::vector<int32_t> use;
  if (result.status != CbcReferenceStatus::kOptimal) return use;
  if (result.solution.size() < static_cast<size_t>(graph.num_arcs())) {
    throw InputError("ArcUse: the solution has fewer columns than arcs");
  }
  use.reserve(static_cast<size_t>(graph.num_arcs()));
  for (int32_t a = 0; a < graph.num_arcs(); ++a) {
    use.push_back(static_cast<int32_t>(
        std::lround(result.solution[static_cast<size_t>(a)])));
  }
  return use;
}

CbcReferenceResult SolvePostmanIpWithCbc(const CoverageGraph& graph,
                                         const CbcReferenceOptions& options) {
  const PostmanModel model = BuildPostmanModel(graph);
  return SolveMilpWithCbc(model.lp, model.integer, options);
}

CbcReferenceResult SolveConnectedPostmanWithCbc(
    const CoverageGraph& graph, const CbcReferenceOptions& options) {
  const ConnectedPostmanModel model = BuildConnectedPostmanModel(graph);
  return SolveMilpWithCbc(model.ip.lp, model.ip.integer, options);
}

}  // namespace coverwalk
