// The plan viewer page (`coverwalk view`, `plan`'s viewer.html): one
// self-contained HTML file that draws a plan in the browser with three.js,
// with no network and no server.
//
// The page is experiments/viewer/viewer.html with, inlined: three.js r111 and
// its OrbitControls from Debian's libjs-three (with the licence header, read
// at run time: FindThreeJs), the plan's data as JSON (typed arrays as base64
// of their little-endian bytes) and experiments/viewer/viewer.js (both
// embedded in the binary at build time). The data:
//   mesh      scene vertices and the inspected / obstacle triangles;
//   nodes     structure node positions and their unobservable flags;
//   roadmap   graph node positions and one segment per roadmap edge;
//   walks     per walk: positions of the depot and of each arc's head,
//             pitch per waypoint, yaw and connecting flag per arc, the step
//             that first observes each node shown (-1: never), and per arc
//             the nodes shown that it observes (CSR);
//   sonar, depot, figures (the summary's key figures), notes (what was
//   decimated).
// Large inputs are decimated to the options' limits, and each decimation is
// a note shown on the page: the mesh by vertex clustering on a uniform grid
// (DecimateMesh), structure nodes by a fixed stride (every s-th node; walks'
// observations keep the nodes shown), roadmap edges by a stride.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/coverage_graph.h"
#include "core/geometry.h"
#include "core/sonar_model.h"
#include "core/triangle_mesh.h"

namespace coverwalk {

struct ViewerWalk {
  std::string mode;                 // "approx" | "exact"
  std::string status;               // PostmanStatusName
  double cost = 0.0;                // m
  double bound = 0.0;               // m
  double gap = 0.0;                 // relative; NaN when unknown
  std::vector<int32_t> arcs;        // arcs of `graph`, closed at the depot
  std::vector<uint8_t> connecting;  // per arc: 1 on a connecting leg
};

struct ViewerInput {
  std::string title;  // page title and heading
  TriangleMesh mesh;
  std::vector<uint8_t> inspected;  // per mesh triangle: 1 inspected, 0 obstacle
  std::vector<Vec3> nodes;         // structure nodes (graph.num_targets)
  CoverageGraph graph;             // its unobservable list marks nodes
  std::vector<ViewerWalk> walks;
  SonarOptions sonar;
  // Key figures for the corner: (label, value as shown).
  std::vector<std::pair<std::string, std::string>> figures;
};

struct ViewerOptions {
  int64_t max_triangles = 500000;      // > 0
  int64_t max_nodes = 300000;          // > 0
  int64_t max_roadmap_edges = 200000;  // > 0
  bool IsValid(std::string* error) const;
};

// three.js and OrbitControls as inlined (licence header first).
struct ThreeJs {
  std::string three;
  std::string orbit_controls;
};
// From $COVERWALK_THREE_JS_DIR when set, else Debian's
// /usr/share/javascript/three (package libjs-three): three.min.js and
// examples/js/controls/OrbitControls.js. InputError naming the file and the
// package when one is missing.
ThreeJs FindThreeJs();

// A triangle mesh reduced by vertex clustering: vertices snapped to the
// centres of cells of a uniform grid (the coarsest of a halving sequence of
// cell sizes, starting at 1/1024 of the longest side, that keeps at most
// `max_triangles`), triangles whose corners share a cell dropped, and
// duplicates kept once. Without decimation (input small enough) the mesh and
// flags come back as they are and cell_size is 0.
struct DecimatedMesh {
  TriangleMesh mesh;
  std::vector<uint8_t> inspected;
  double cell_size = 0.0;  // m
};
DecimatedMesh DecimateMesh(const TriangleMesh& mesh,
                           const std::vector<uint8_t>& inspected,
                           int64_t max_triangles);

struct ViewerPage {
  std::string html;
  std::vector<std::string> notes;  // decimations, as on the page
  int64_t triangles = 0;           // shown
  int64_t nodes = 0;               // shown
  int64_t roadmap_edges = 0;       // shown
};

// InputError for invalid options or inconsistent input (sizes that do not
// match, walk arcs out of range).
ViewerPage BuildViewerPage(const ViewerInput& input,
                           const ViewerOptions& options, const ThreeJs& three);

// `s` with & < > " as HTML character references (text and attribute values).
std::string HtmlEscape(const std::string& s);

// RFC 4648 base64 of `size` bytes.
std::string Base64(const void* data, size_t size);

}  // namespace coverwalk
