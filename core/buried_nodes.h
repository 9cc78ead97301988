// Buried structure nodes: nodes of a composite mesh (a union of overlapping
// parts that were never merged, as CAD exports often are) that lie inside
// the solid of another part, where no sonar can ever see them. The roadmap
// builder leaves them out of its targets and never runs the missing-view
// search for them (issue 11 item 6: on an open propeller mesh that search
// spent ~35 s of a 36 s roadmap on 629 nodes at the blade roots).
//
// The sonar observes a node p from a viewer only along a sight line free of
// triangles, which the ray caster ends t = RayCaster::EndTolerance(length)
// short of p, at most tol = EndTolerance(max_range). Node p is buried when
// some closed component C of the scene's mesh other than p's own holds p
// strictly inside, farther than 1.5 tol from every triangle of C:
//   - a component is a set of triangles connected through shared vertices
//     (a part welded as its file allows); it is closed when every edge of it
//     is shared by exactly two of its triangles;
//   - p is inside C when C's generalised winding number at p
//     (core/winding_number.h, Jacobson et al. 2013) is within 1e-3 of a
//     non-zero integer: a closed, consistently oriented surface gives 0
//     outside and +-1 inside, nothing else.
// A closed surface separates its inside from the rest of space, so every
// sight line from a viewer outside C to p crosses a triangle of C, farther
// than the end tolerance from p: none is free. That holds whatever else the
// scene holds (open parts, holes, parts inside parts); a viewer inside C
// would be a vehicle inside a closed solid, which the roadmap never reaches
// from a start outside (plan refuses a start inside the structure). So the
// roadmap never observes a buried node; as a last guard it still records
// every arc's observations of buried nodes, and a buried node an arc sees
// counts as observed, never as buried (RoadmapResult::buried_observed,
// expected 0). Not buried, though invisible: nodes inside open parts (the
// ray caster sees through their holes, so the planner may observe them, and
// does: a hub whose shaft stub is cut open), nodes within 1.5 tol of the
// surface that holds them, nodes of self-intersecting single components.
//
// Cost: a sight line along each node's normal first (a node whose line
// escapes or reaches the front of a triangle is outside every outward-
// oriented closed part it could be in), then, for the rest, the exact
// winding number of, and distance to, each closed component whose bounding
// box holds the node.
// Deterministic and independent of the thread count.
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

  bool IsValid(std::string* error) const;
};

struct BuriedNodes {
  std::vector<uint8_t> buried;  // 1 per buried structure node
  // Per buried node, the closed component holding it (index into
  // `components`); -1 for the others.
  std::vector<int32_t> holder;
  struct Component {
    int32_t part = -1;  // scene part of its triangles
    int32_t triangles = 0;
    bool closed = false;
  };
  std::vector<Component> components;    // ascending by lowest triangle index
  std::vector<std::string> part_names;  // the scene's, for Reason
  int32_t closed_components = 0;
  int32_t candidates = 0;  // nodes whose winding numbers were computed
  int32_t count = 0;       // buried nodes
  double seconds = 0.0;

  // "buried inside the closed solid of part 'hub' (component 3, 448
  // triangles)": the unobservable reason of node k (buried[k] must be 1).
  std::string Reason(int32_t k) const;
  // "buried: 248 of 1646 structure nodes inside closed parts of the scene
  // (5 closed components of 7; 412 candidates, 0.81 s)".
  std::string OneLine() const;
};

// Classifies every structure node of `problem` on `threads` threads
// (0 = all cores). With options.exclude false, returns all zeros without
// casting a ray.
BuriedNodes ClassifyBuriedNodes(const InspectionProblem& problem,
                                const BuriedNodeOptions& options, int threads);

}  // namespace coverwalk
