// Buried structure nodes: nodes of a composite mesh (a union of overlapping
// parts that were never merged, as CAD exports often are) that lie inside
// the solid of the scene, where no sonar can ever see them. The roadmap
// builder leaves them out of its targets and never runs the missing-view
// search for them (issue 11 item 6: on an open propeller mesh that search
// spent ~35 s of a 36 s roadmap on 629 nodes at the blade roots).
//
// The sonar observes a node p from a viewer v (the vehicle's centre) only
// along a free sight line from v to p, which the ray caster ends
// t(|v - p|) = RayCaster::EndTolerance short of p. Let tol =
// EndTolerance(max_range), the largest such t, and D the `rays` directions
// of a Fibonacci sphere. Node p is buried when both hold:
//   1. enclosed: for p's normal n, every d in D and the directions toward
//      points in the mesh's openings (the centroid of each connected set of
//      boundary edges and points between it and the edges' midpoints), the
//      ray from p + tol d hits a triangle (either side) before it leaves the
//      scene's bounding box. Nodes inside straight open pipes, ducts,
//      cavities with an opening, or a hub whose shaft stub is cut open, fail
//      this test: the ray caster sees through openings, so the planner may
//      observe them.
//   2. inside the solid: within 1.5 tol of p lies nothing but p's own
//      surface, a disc through p (no other triangle, no boundary or
//      non-manifold edge at p, every triangle at p facing along n), and the
//      generalised winding number of all the scene's triangles
//      (core/winding_number.h) at p + tol n and at p - tol n is above
//      min_winding (or both below -min_winding, for parts stored inside
//      out). Every sight line to p ends (RayCaster::EndTolerance) in that
//      ball, on one side of the disc; the winding number jumps only across
//      triangles, and the free space of a closed scene, where the viewers
//      are, has a winding number of 0 (plan refuses a start whose is above
//      0.5), so a sight line from a viewer crosses a triangle. A node on an
//      outer surface has about 0 on its outer side; a node on a face inside
//      another closed part about 1 and 2. Nodes within 1.5 tol of another
//      part's surface (where two parts cross or nearly coincide) stay
//      targets. Test 1 guards the scenes whose free space is not at 0:
//      inside open pipes the winding number is fractional and can pass 0.5
//      on both sides of nodes the planner observes.
// Test 1 samples directions, so a sight line through a gap between them
// could still exist: as a last guard the roadmap still records every arc's
// observations of buried nodes, and a buried node an arc sees counts as
// observed, never as buried (RoadmapResult::buried_observed counts them,
// expected 0). Deterministic (fixed directions, exact sums) and independent
// of the thread count.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/inspection_problem.h"

namespace coverwalk {

struct BuriedNodeOptions {
  // Classify buried nodes and leave them out of the roadmap's targets
  // (config key structure.exclude_buried). false = every node is a target,
  // as before.
  bool exclude = true;
  int rays = 64;             // sampled directions D, >= 4
  double min_winding = 0.5;  // on both sides of the node, in (0, 1]

  bool IsValid(std::string* error) const;
};

struct BuriedNodes {
  std::vector<uint8_t> buried;  // 1 per buried structure node
  // Per node: the smaller winding number at p +- tol n (sign-adjusted for
  // inside-out parts) for nodes that passed test 1 and the ball condition
  // of test 2; NaN for the others. Test 1 runs only for nodes whose sight
  // line along the normal reaches the back of a triangle and whose fast
  // winding number (core/winding_number.h) at +-n is above
  // min_winding - 0.25, the others being settled as not buried.
  std::vector<double> winding;
  int32_t enclosed = 0;     // nodes that passed test 1
  int32_t count = 0;        // buried nodes
  int32_t sight_lines = 0;  // tried per enclosed node (rays + 1 + holes)
  double seconds = 0.0;

  // "buried inside the structure's solid (winding number >= 1.02 on both
  // sides; none of 65 sight lines escapes)": the unobservable reason of
  // node k (buried[k] must be 1).
  std::string Reason(int32_t k) const;
  // "buried: 248 of 1646 structure nodes inside the scene's solid (412
  // enclosed, 0.81 s)".
  std::string OneLine() const;
};

// Classifies every structure node of `problem` on `threads` threads
// (0 = all cores). With options.exclude false, returns all zeros without
// casting a ray. Throws InputError for invalid options.
BuriedNodes ClassifyBuriedNodes(const InspectionProblem& problem,
                                const BuriedNodeOptions& options, int threads);

}  // namespace coverwalk
