// The tables and geometry exports of a `plan` output folder (see
// plan_command.h): CSV files for the figure script and `table`, ASCII PLY and
// OBJ files for MeshLab and ParaView. Each function returns the whole file
// text (deterministic: the same input gives the same bytes); writing it is
// the caller's job (WriteFileAtomically).
//
// Numbers are printed with 12 significant digits (as WalkCsv does); angles
// in degrees, lengths in metres. PLY files are "format ascii 1.0" with float
// vertex properties and int vertex indices, so both tools read them.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/coverage_graph.h"
#include "core/roadmap_builder.h"
#include "core/scene.h"
#include "core/structure.h"
#include "solvers/walk.h"

namespace coverwalk {

// coverage.csv: `seconds,samples,graph_nodes,covered,fraction`, one row per
// trace point; covered = round(fraction * num_targets).
std::string CoverageTraceCsv(const std::vector<CoverageTracePoint>& trace,
                             int32_t num_targets);

// structure_nodes.csv: `node,x,y,z,nx,ny,nz,observed`, observed = 0 for the
// nodes listed in `unobservable`, 1 otherwise.
std::string StructureNodesCsv(
    const Structure& structure,
    const std::vector<UnobservableNode>& unobservable);

// roadmap_nodes.csv: `node,x,y,z,pitch_deg`.
std::string RoadmapNodesCsv(const CoverageGraph& graph);

// roadmap_edges.csv: `arc,tail,head,cost`, one row per arc (both directions
// of an edge are two rows).
std::string RoadmapEdgesCsv(const CoverageGraph& graph);

// One walk of walk_arcs.csv.
struct LabelledWalk {
  std::string mode;  // "approx" | "exact"
  Walk walk;
  // Per walk arc: 1 on a connecting path of Algorithm 5, 0 in a subtour
  // (PostmanSolution::connecting). Empty = all subtour.
  std::vector<uint8_t> connecting;
};

// walk_arcs.csv: `mode,step,arc,tail,head,kind`, kind = subtour|connecting;
// step k (from 1) is the k-th arc of the walk, as in WalkCsv.
std::string WalkArcsCsv(const CoverageGraph& graph,
                        const std::vector<LabelledWalk>& walks);

// structure.ply: one vertex per structure node with its normal (x y z nx ny
// nz), no faces.
std::string StructurePly(const Structure& structure);

// mesh.obj: every scene vertex, then the triangles of inspected parts in
// group `inspected` and of obstacle parts in group `obstacle` (a group with
// no triangle is left out).
std::string SceneObj(const Scene& scene);

// The roadmap's edges: each unordered pair of distinct nodes joined by at
// least one arc, as (u, v) with u < v, ascending (roadmap.ply, the viewer).
std::vector<std::pair<int32_t, int32_t>> RoadmapEdges(
    const CoverageGraph& graph);

// roadmap.ply: one vertex per graph node (x y z), one edge per RoadmapEdges
// pair (vertex1 < vertex2).
std::string RoadmapPly(const CoverageGraph& graph);

// walk_*.ply: the walk as a polyline: the depot, then the head of each arc
// (arcs + 1 vertices), and an edge between consecutive vertices.
std::string WalkPly(const CoverageGraph& graph, const Walk& walk);

}  // namespace coverwalk
