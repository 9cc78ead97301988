#include "experiments/result_exports.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <utility>

#include "core/geometry.h"

namespace coverwalk {
namespace {

constexpr double kDegPerRad = 180.0 / kPi;

std::ostringstream NumberStream() {
  std::ostringstream out;
  out.precision(12);
  return out;
}

void PlyHeader(std::ostringstream& out, const std::string& comment,
               size_t vertices, const char* vertex_properties, size_t edges) {
  out << "ply\nformat ascii 1.0\ncomment coverwalk " << comment << "\n"
      << "element vertex " << vertices << "\n"
      << vertex_properties;
  if (edges > 0) {
    out << "element edge " << edges << "\n"
        << "property int vertex1\nproperty int vertex2\n";
  }
  out << "end_header\n";
}

constexpr const char* kXyz =
    "property float x\nproperty float y\nproperty float z\n";

}  // namespace

std::string CoverageTraceCsv(const std::vector<CoverageTracePoint>& trace,
                             int32_t num_targets) {
  std::ostringstream out = NumberStream();
  out << "seconds,samples,graph_nodes,covered,fraction\n";
  for (const CoverageTracePoint& p : trace) {
    out << p.seconds << "," << p.samples << "," << p.nodes << ","
        << std::llround(p.coverage * num_targets) << "," << p.coverage << "\n";
  }
  return out.str();
}

std::string StructureNodesCsv(
    const Structure& structure,
    const std::vector<UnobservableNode>& unobservable) {
  std::vector<uint8_t> observed(structure.nodes.size(), 1);
  for (const UnobservableNode& u : unobservable) {
    if (u.node >= 0 && u.node < structure.size()) {
      observed[static_cast<size_t>(u.node)] = 0;
    }
  }
  std::ostringstream out = NumberStream();
  out << "node,x,y,z,nx,ny,nz,observed\n";
  for (size_t i = 0; i < structure.nodes.size(); ++i) {
    const StructureNode& n = structure.nodes[i];
    out << i << "," << n.position.x() << "," << n.position.y() << ","
        << n.position.z() << "," << n.normal.x() << "," << n.normal.y() << ","
        << n.normal.z() << "," << int{observed[i]} << "\n";
  }
  return out.str();
}

std::string RoadmapNodesCsv(const CoverageGraph& graph) {
  std::ostringstream out = NumberStream();
  out << "node,x,y,z,pitch_deg\n";
  for (size_t i = 0; i < graph.nodes.size(); ++i) {
    const Configuration& q = graph.nodes[i];
    out << i << "," << q.position.x() << "," << q.position.y() << ","
        << q.position.z() << "," << q.pitch * kDegPerRad << "\n";
  }
  return out.str();
}

std::string RoadmapEdgesCsv(const CoverageGraph& graph) {
  std::ostringstream out = NumberStream();
  out << "arc,tail,head,cost\n";
  for (size_t a = 0; a < graph.arcs.size(); ++a) {
    const GraphArc& arc = graph.arcs[a];
    out << a << "," << arc.tail << "," << arc.head << "," << arc.cost << "\n";
  }
  return out.str();
}

std::string WalkArcsCsv(const CoverageGraph& graph,
                        const std::vector<LabelledWalk>& walks) {
  std::ostringstream out;
  out << "mode,step,arc,tail,head,kind\n";
  for (const LabelledWalk& w : walks) {
    for (size_t k = 0; k < w.walk.arcs.size(); ++k) {
      const int32_t a = w.walk.arcs[k];
      const GraphArc& arc = graph.arcs[static_cast<size_t>(a)];
      const bool connecting = k < w.connecting.size() && w.connecting[k] != 0;
      out << w.mode << "," << k + 1 << "," << a << "," << arc.tail << ","
          << arc.head << "," << (connecting ? "connecting" : "subtour") << "\n";
    }
  }
  return out.str();
}

std::string StructurePly(const Structure& structure) {
  std::ostringstream out = NumberStream();
  PlyHeader(out, "structure nodes with normals", structure.nodes.size(),
            "property float x\nproperty float y\nproperty float z\n"
            "property float nx\nproperty float ny\nproperty float nz\n",
            0);
  for (const StructureNode& n : structure.nodes) {
    out << n.position.x() << " " << n.position.y() << " " << n.position.z()
        << " " << n.normal.x() << " " << n.normal.y() << " " << n.normal.z()
        << "\n";
  }
  return out.str();
}

std::string SceneObj(const Scene& scene) {
  const TriangleMesh& mesh = scene.mesh();
  std::ostringstream out = NumberStream();
  out << "# coverwalk scene: " << mesh.num_vertices() << " vertices, "
      << mesh.num_triangles() << " triangles\n";
  for (const Vec3& v : mesh.vertices) {
    out << "v " << v.x() << " " << v.y() << " " << v.z() << "\n";
  }
  for (const PartRole role : {PartRole::kInspect, PartRole::kObstacle}) {
    bool opened = false;
    for (int32_t t = 0; t < mesh.num_triangles(); ++t) {
      const int32_t part = scene.triangle_part()[static_cast<size_t>(t)];
      if (scene.parts()[static_cast<size_t>(part)].role != role) continue;
      if (!opened) {
        out << "g " << (role == PartRole::kInspect ? "inspected" : "obstacle")
            << "\n";
        opened = true;
      }
      const Triangle& tri = mesh.triangles[static_cast<size_t>(t)];
      out << "f " << tri[0] + 1 << " " << tri[1] + 1 << " " << tri[2] + 1
          << "\n";
    }
  }
  return out.str();
}

std::vector<std::pair<int32_t, int32_t>> RoadmapEdges(
    const CoverageGraph& graph) {
  std::set<std::pair<int32_t, int32_t>> edges;
  for (const GraphArc& arc : graph.arcs) {
    if (arc.tail == arc.head) continue;
    edges.emplace(std::min(arc.tail, arc.head), std::max(arc.tail, arc.head));
  }
  return {edges.begin(), edges.end()};
}

std::string RoadmapPly(const CoverageGraph& graph) {
  const std::vector<std::pair<int32_t, int32_t>> edges = RoadmapEdges(graph);
  std::ostringstream out = NumberStream();
  PlyHeader(out, "roadmap", graph.nodes.size(), kXyz, edges.size());
  for (const Configuration& q : graph.nodes) {
    out << q.position.x() << " " << q.position.y() << " " << q.position.z()
        << "\n";
  }
  for (const auto& [u, v] : edges) out << u << " " << v << "\n";
  return out.str();
}

std::string WalkPly(const CoverageGraph& graph, const Walk& walk) {
  std::ostringstream out = NumberStream();
  PlyHeader(out, "walk", walk.arcs.size() + 1, kXyz, walk.arcs.size());
  auto vertex = [&](int32_t node) {
    const Vec3& p = graph.nodes[static_cast<size_t>(node)].position;
    out << p.x() << " " << p.y() << " " << p.z() << "\n";
  };
  vertex(graph.depot);
  for (const int32_t a : walk.arcs) {
    vertex(graph.arcs[static_cast<size_t>(a)].head);
  }
  for (size_t k = 0; k < walk.arcs.size(); ++k) {
    out << k << " " << k + 1 << "\n";
  }
  return out.str();
}

}  // namespace coverwalk
