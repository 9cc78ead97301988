// The walk CSV: the file a vehicle would fly, written by `solve` and `plan`
// (walk.csv, walk_approx.csv, walk_exact.csv) and read back by `verify`.
//
//   step,arc,x,y,z,yaw_deg,pitch_deg,length_m
//   0,-1,...        row 0: q0 (the depot node), arc -1, the yaw of the first
//                   arc (0 for an empty walk), cumulative length 0;
//   k,a_k,...       row k >= 1: the head of the k-th arc a_k, the arc's yaw,
//                   the head's pitch and the cumulative cost of arcs 1..k.
//
// Positions in metres, angles in degrees, every number with 12 significant
// digits. The vehicle flies row k-1 -> row k facing row k's yaw.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "core/coverage_graph.h"
#include "core/geometry.h"
#include "solvers/walk.h"

namespace coverwalk {

// One row of a walk CSV, in the units of the code (radians).
struct WalkWaypoint {
  int64_t step = 0;     // the step column as written (row k should say k)
  int32_t arc = -1;     // -1 for row 0 (q0), otherwise the arc id
  Configuration pose;   // position [m], pitch [rad]
  double yaw = 0.0;     // rad
  double length = 0.0;  // m, cumulative
};

// The rows of `walk` on `graph` as WalkCsv writes them (before rounding).
std::vector<WalkWaypoint> WalkWaypoints(const CoverageGraph& graph,
                                        const Walk& walk);

// The CSV text of WalkWaypoints(graph, walk), header line first.
std::string WalkCsv(const CoverageGraph& graph, const Walk& walk);

// The walk the rows name: the arc ids of rows 1.., in file order, and
// walk.cost = the last row's length_m (0 with row 0 alone).
Walk WalkOfWaypoints(const std::vector<WalkWaypoint>& rows);

// Reads a walk CSV. The header must be exactly the line above; then row 0
// with arc -1, then one row per walk arc with its id (>= 0). Every row has 8
// fields: step and arc integers, the others finite numbers. Blank lines are
// ignored; a trailing '\r' is stripped. Only the form is checked here: the
// step numbering and whether the rows agree with a graph are for
// VerifyWaypoints (walk_verifier.h) to judge, so a missing row is a problem
// it reports, not a CSV error.
//
// InputError "<source>, line <L>: <what was found and what was expected>"
// for a malformed file; "<path>: cannot open ..." for a missing one.
std::vector<WalkWaypoint> ReadWalkCsv(const std::string& path);
std::vector<WalkWaypoint> ParseWalkCsv(std::istream& in,
                                       const std::string& source_name);

}  // namespace coverwalk
