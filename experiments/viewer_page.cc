#include "experiments/viewer_page.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <unordered_map>

#include "core/errors.h"
#include "experiments/result_exports.h"
#include "experiments/result_files.h"

namespace coverwalk {

// experiments/viewer/viewer.html and viewer.js, embedded at build time
// (experiments/viewer/embed_viewer.cmake).
extern const char* const kViewerHtmlTemplate;
extern const char* const kViewerScript;

namespace {

std::string ReadText(const std::string& path, const char* what) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw InputError(path + ": " + what +
                     " not found; the viewer inlines three.js from Debian's "
                     "libjs-three (apt-get install libjs-three), or from "
                     "$COVERWALK_THREE_JS_DIR");
  }
  return ReadFileToString(path);
}

// Replaces the one occurrence of `marker` in `text` (a programmer error when
// it is missing: the template is ours).
void ReplaceMarker(std::string* text, const std::string& marker,
                   const std::string& value) {
  const size_t at = text->find(marker);
  if (at == std::string::npos) {
    throw std::logic_error("viewer template: no marker " + marker);
  }
  text->replace(at, marker.size(), value);
}

template <typename T>
std::string Base64Of(const std::vector<T>& v) {
  return Base64(v.data(), v.size() * sizeof(T));
}

void AppendPoint(std::vector<float>* out, const Vec3& p) {
  out->push_back(static_cast<float>(p.x()));
  out->push_back(static_cast<float>(p.y()));
  out->push_back(static_cast<float>(p.z()));
}

// 1234567 -> "1,234,567".
std::string Count(int64_t n) {
  const std::string digits = std::to_string(n);
  std::string out;
  for (size_t i = 0; i < digits.size(); ++i) {
    if (i > 0 && (digits.size() - i) % 3 == 0 && digits[i - 1] != '-') {
      out += ',';
    }
    out += digits[i];
  }
  return out;
}

}  // namespace

std::string HtmlEscape(const std::string& s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

bool ViewerOptions::IsValid(std::string* error) const {
  std::ostringstream out;
  if (max_triangles <= 0) {
    out << "max_triangles must be > 0, got " << max_triangles;
  } else if (max_nodes <= 0) {
    out << "max_nodes must be > 0, got " << max_nodes;
  } else if (max_roadmap_edges <= 0) {
    out << "max_roadmap_edges must be > 0, got " << max_roadmap_edges;
  }
  if (error != nullptr) *error = out.str();
  return out.str().empty();
}

std::string Base64(const void* data, size_t size) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* bytes = static_cast<const unsigned char*>(data);
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < size; i += 3) {
    const uint32_t v = (uint32_t{bytes[i]} << 16) |
                       (uint32_t{bytes[i + 1]} << 8) | bytes[i + 2];
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += kAlphabet[v & 63];
  }
  if (i + 1 == size) {
    const uint32_t v = uint32_t{bytes[i]} << 16;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += "==";
  } else if (i + 2 == size) {
    const uint32_t v =
        (uint32_t{bytes[i]} << 16) | (uint32_t{bytes[i + 1]} << 8);
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

ThreeJs FindThreeJs() {
  const char* env = std::getenv("COVERWALK_THREE_JS_DIR");
  const std::string dir =
      env != nullptr && *env != '\0' ? env : "/usr/share/javascript/three";
  const std::string header =
      "/* three.js r111 (Debian package libjs-three), https://threejs.org/\n"
      " * The MIT License. Copyright (c) 2010-2019 three.js authors.\n"
      " * Permission is hereby granted, free of charge, to any person "
      "obtaining "
      "a copy of this software and associated documentation files (the "
      "\"Software\"), to deal in the Software without restriction, including "
      "without limitation the rights to use, copy, modify, merge, publish, "
      "distribute, sublicense, and/or sell copies of the Software, and to "
      "permit persons to whom the Software is furnished to do so, subject to "
      "the following conditions: The above copyright notice and this "
      "permission notice shall be included in all copies or substantial "
      "portions of the Software.\n"
      " * THE SOFTWARE IS PROVIDED \"AS IS\", WITHOUT WARRANTY OF ANY KIND, "
      "EXPRESS OR IMPLIED, INCLUDING BUT NOT LIMITED TO THE WARRANTIES OF "
      "MERCHANTABILITY, FITNESS FOR A PARTICULAR PURPOSE AND NONINFRINGEMENT. "
      "IN NO EVENT SHALL THE AUTHORS OR COPYRIGHT HOLDERS BE LIABLE FOR ANY "
      "CLAIM, DAMAGES OR OTHER LIABILITY, WHETHER IN AN ACTION OF CONTRACT, "
      "TORT OR OTHERWISE, ARISING FROM, OUT OF OR IN CONNECTION WITH THE "
      "SOFTWARE OR THE USE OR OTHER DEALINGS IN THE SOFTWARE.\n */\n";
  ThreeJs js;
  js.three = header + ReadText(dir + "/three.min.js", "three.min.js");
  js.orbit_controls =
      "/* OrbitControls, from three.js r111's examples (same licence). */\n" +
      ReadText(dir + "/examples/js/controls/OrbitControls.js",
               "OrbitControls.js");
  for (const std::string* s : {&js.three, &js.orbit_controls}) {
    if (s->find("</script") != std::string::npos) {
      throw InputError(dir +
                       ": three.js text holds '</script', which would "
                       "end its inline script");
    }
  }
  return js;
}

DecimatedMesh DecimateMesh(const TriangleMesh& mesh,
                           const std::vector<uint8_t>& inspected,
                           int64_t max_triangles) {
  DecimatedMesh out;
  if (mesh.num_triangles() <= max_triangles) {
    out.mesh = mesh;
    out.inspected = inspected;
    return out;
  }
  const Aabb box = mesh.Bounds();
  const Vec3 extent = (box.max - box.min).cwiseMax(Vec3::Constant(1e-9));
  double cell = extent.maxCoeff() / 1024.0;
  while (true) {
    // Cell of each vertex; one cluster per occupied cell, at the mean of its
    // vertices.
    std::unordered_map<uint64_t, int32_t> cluster_of_cell;
    std::vector<int32_t> cluster(mesh.vertices.size(), -1);
    std::vector<Vec3> sum;
    std::vector<int32_t> members;
    for (size_t v = 0; v < mesh.vertices.size(); ++v) {
      const Vec3 q = (mesh.vertices[v] - box.min) / cell;
      const uint64_t key =
          (static_cast<uint64_t>(std::max(0.0, std::floor(q.x()))) << 42) |
          (static_cast<uint64_t>(std::max(0.0, std::floor(q.y()))) << 21) |
          static_cast<uint64_t>(std::max(0.0, std::floor(q.z())));
      auto [it, added] =
          cluster_of_cell.emplace(key, static_cast<int32_t>(sum.size()));
      if (added) {
        sum.push_back(Vec3::Zero());
        members.push_back(0);
      }
      cluster[v] = it->second;
      sum[static_cast<size_t>(it->second)] += mesh.vertices[v];
      ++members[static_cast<size_t>(it->second)];
    }
    std::set<std::array<int32_t, 4>> seen;  // sorted corners + flag
    TriangleMesh reduced;
    std::vector<uint8_t> flags;
    for (int32_t t = 0; t < mesh.num_triangles(); ++t) {
      const Triangle& tri = mesh.triangles[static_cast<size_t>(t)];
      const Triangle c = {cluster[static_cast<size_t>(tri[0])],
                          cluster[static_cast<size_t>(tri[1])],
                          cluster[static_cast<size_t>(tri[2])]};
      if (c[0] == c[1] || c[1] == c[2] || c[0] == c[2]) continue;
      std::array<int32_t, 4> key = {c[0], c[1], c[2],
                                    inspected[static_cast<size_t>(t)]};
      std::sort(key.begin(), key.begin() + 3);
      if (!seen.insert(key).second) continue;
      reduced.triangles.push_back(c);
      flags.push_back(inspected[static_cast<size_t>(t)]);
    }
    if (static_cast<int64_t>(reduced.triangles.size()) <= max_triangles) {
      reduced.vertices.resize(sum.size());
      for (size_t k = 0; k < sum.size(); ++k) {
        reduced.vertices[k] = sum[k] / members[k];
      }
      out.mesh = std::move(reduced);
      out.inspected = std::move(flags);
      out.cell_size = cell;
      return out;
    }
    cell *= 2.0;
  }
}

ViewerPage BuildViewerPage(const ViewerInput& input,
                           const ViewerOptions& options, const ThreeJs& three) {
  std::string error;
  if (!options.IsValid(&error)) throw InputError("viewer: " + error);
  if (input.inspected.size() != input.mesh.triangles.size()) {
    throw InputError("viewer: " + std::to_string(input.inspected.size()) +
                     " inspected flags for " +
                     std::to_string(input.mesh.triangles.size()) +
                     " triangles");
  }
  const CoverageGraph& graph = input.graph;
  const int64_t num_nodes = static_cast<int64_t>(input.nodes.size());
  if (num_nodes != graph.num_targets) {
    throw InputError("viewer: " + std::to_string(num_nodes) +
                     " structure nodes, but the graph has " +
                     std::to_string(graph.num_targets) + " targets");
  }
  using Json = nlohmann::ordered_json;
  ViewerPage page;
  Json data;
  data["title"] = HtmlEscape(input.title);  // the page sets it as HTML

  // Mesh.
  const DecimatedMesh mesh =
      DecimateMesh(input.mesh, input.inspected, options.max_triangles);
  {
    std::vector<float> vertices;
    for (const Vec3& v : mesh.mesh.vertices) AppendPoint(&vertices, v);
    std::vector<uint32_t> inspected, obstacle;
    for (size_t t = 0; t < mesh.mesh.triangles.size(); ++t) {
      std::vector<uint32_t>& into = mesh.inspected[t] ? inspected : obstacle;
      for (const int32_t v : mesh.mesh.triangles[t]) {
        into.push_back(static_cast<uint32_t>(v));
      }
    }
    data["mesh"] = {{"vertices", Base64Of(vertices)},
                    {"inspected", Base64Of(inspected)},
                    {"obstacle", Base64Of(obstacle)}};
    page.triangles = static_cast<int64_t>(mesh.mesh.triangles.size());
    if (mesh.cell_size > 0.0) {
      std::ostringstream note;
      note.precision(3);
      note << "mesh decimated for display: " << Count(page.triangles) << " of "
           << Count(input.mesh.num_triangles())
           << " triangles (vertex clustering, " << mesh.cell_size
           << " m cells)";
      page.notes.push_back(note.str());
    }
  }

  // Structure nodes: every stride-th.
  const int64_t stride = std::max<int64_t>(
      1, (num_nodes + options.max_nodes - 1) / options.max_nodes);
  auto shown = [&](int32_t node) -> int64_t {
    return node % stride == 0 ? node / stride : -1;
  };
  {
    std::vector<float> positions;
    for (int64_t i = 0; i < num_nodes; i += stride) {
      AppendPoint(&positions, input.nodes[static_cast<size_t>(i)]);
    }
    page.nodes = static_cast<int64_t>(positions.size() / 3);
    std::vector<uint8_t> unobservable(static_cast<size_t>(page.nodes), 0);
    for (const UnobservableNode& u : graph.unobservable) {
      const int64_t s = shown(u.node);
      if (s >= 0) unobservable[static_cast<size_t>(s)] = 1;
    }
    data["nodes"] = {{"positions", Base64Of(positions)},
                     {"unobservable", Base64Of(unobservable)}};
    if (stride > 1) {
      page.notes.push_back("structure nodes decimated for display: " +
                           Count(page.nodes) + " of " + Count(num_nodes) +
                           " (one in every " + std::to_string(stride) + ")");
    }
  }

  // Roadmap: one segment per unordered pair of nodes joined by an arc.
  {
    std::vector<float> positions;
    for (const Configuration& q : graph.nodes)
      AppendPoint(&positions, q.position);
    const std::vector<std::pair<int32_t, int32_t>> edges = RoadmapEdges(graph);
    const int64_t total = static_cast<int64_t>(edges.size());
    const int64_t edge_stride = std::max<int64_t>(
        1, (total + options.max_roadmap_edges - 1) / options.max_roadmap_edges);
    std::vector<uint32_t> index;
    int64_t k = 0;
    for (const auto& [u, v] : edges) {
      if (k++ % edge_stride != 0) continue;
      index.push_back(static_cast<uint32_t>(u));
      index.push_back(static_cast<uint32_t>(v));
    }
    page.roadmap_edges = static_cast<int64_t>(index.size() / 2);
    data["roadmap"] = {{"positions", Base64Of(positions)},
                       {"edges", Base64Of(index)}};
    if (edge_stride > 1) {
      page.notes.push_back(
          "roadmap decimated for display: " + Count(page.roadmap_edges) +
          " of " + Count(total) + " edges (every " +
          std::to_string(edge_stride) + "th)");
    }
  }

  // Walks.
  int64_t max_observations = 0;
  Json walks = Json::array();
  for (const ViewerWalk& w : input.walks) {
    std::vector<float> positions, pitch, yaw;
    std::vector<uint8_t> connecting(w.arcs.size(), 0);
    std::vector<int32_t> first_seen(static_cast<size_t>(page.nodes), -1);
    std::vector<uint32_t> offsets = {0}, ids;
    const Configuration& depot = graph.nodes[static_cast<size_t>(graph.depot)];
    AppendPoint(&positions, depot.position);
    pitch.push_back(static_cast<float>(depot.pitch));
    for (size_t k = 0; k < w.arcs.size(); ++k) {
      const int32_t a = w.arcs[k];
      if (a < 0 || a >= graph.num_arcs()) {
        throw InputError("viewer: the " + w.mode + " walk's step " +
                         std::to_string(k + 1) + " is arc " +
                         std::to_string(a) + ", out of range [0, " +
                         std::to_string(graph.num_arcs()) + ")");
      }
      const GraphArc& arc = graph.arcs[static_cast<size_t>(a)];
      const Configuration& head = graph.nodes[static_cast<size_t>(arc.head)];
      AppendPoint(&positions, head.position);
      pitch.push_back(static_cast<float>(head.pitch));
      yaw.push_back(static_cast<float>(arc.yaw));
      if (k < w.connecting.size()) connecting[k] = w.connecting[k];
      for (const int32_t node : graph.Observations(a)) {
        const int64_t s = shown(node);
        if (s < 0) continue;
        ids.push_back(static_cast<uint32_t>(s));
        if (first_seen[static_cast<size_t>(s)] < 0) {
          first_seen[static_cast<size_t>(s)] = static_cast<int32_t>(k);
        }
      }
      offsets.push_back(static_cast<uint32_t>(ids.size()));
      max_observations =
          std::max<int64_t>(max_observations, offsets[k + 1] - offsets[k]);
    }
    Json j;
    j["mode"] = w.mode;
    j["status"] = w.status;
    j["cost"] = w.cost;
    j["bound"] = w.bound;
    j["gap"] = w.gap;
    j["positions"] = Base64Of(positions);
    j["pitch"] = Base64Of(pitch);
    j["yaw"] = Base64Of(yaw);
    j["connecting"] = Base64Of(connecting);
    j["first_seen"] = Base64Of(first_seen);
    j["observation_offsets"] = Base64Of(offsets);
    j["observation_ids"] = Base64Of(ids);
    walks.push_back(std::move(j));
  }
  data["walks"] = std::move(walks);
  data["max_observations"] = max_observations;
  const Configuration& depot =
      graph.nodes.empty() ? Configuration{}
                          : graph.nodes[static_cast<size_t>(graph.depot)];
  data["depot"] = {depot.position.x(), depot.position.y(), depot.position.z()};
  data["sonar"] = {{"field_of_view_deg", input.sonar.field_of_view_deg},
                   {"min_range", input.sonar.min_range},
                   {"max_range", input.sonar.max_range}};
  Json figures = Json::array();
  for (const auto& [label, value] : input.figures) {
    figures.push_back({HtmlEscape(label), HtmlEscape(value)});
  }
  data["figures"] = std::move(figures);
  Json notes = Json::array();
  for (const std::string& n : page.notes) notes.push_back(HtmlEscape(n));
  data["notes"] = std::move(notes);

  // "</" inside the JSON would end its <script> element.
  std::string json = data.dump(
      -1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
  std::string safe;
  safe.reserve(json.size());
  for (size_t i = 0; i < json.size(); ++i) {
    if (json[i] == '<' && i + 1 < json.size() && json[i + 1] == '/') {
      safe += "<\\/";
      ++i;
    } else {
      safe += json[i];
    }
  }

  // The markers from the last to the first: each search then meets the
  // template's own marker before any inlined text.
  page.html = kViewerHtmlTemplate;
  ReplaceMarker(&page.html, "@COVERWALK_VIEWER_JS@", kViewerScript);
  ReplaceMarker(&page.html, "@COVERWALK_DATA@", safe);
  ReplaceMarker(&page.html, "@COVERWALK_ORBIT_CONTROLS@", three.orbit_controls);
  ReplaceMarker(&page.html, "@COVERWALK_THREE_JS@", three.three);
  ReplaceMarker(&page.html, "@COVERWALK_TITLE@",
                HtmlEscape("coverwalk viewer: " + input.title));
  return page;
}

}  // namespace coverwalk
