#include "experiments/view_command.h"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "core/coverage_graph.h"
#include "core/errors.h"
#include "experiments/experiment_config.h"
#include "experiments/json_files.h"
#include "experiments/result_files.h"

namespace coverwalk {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(line);
  }
  return lines;
}

std::vector<std::string> Split(const std::string& line, char sep) {
  std::vector<std::string> fields;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, sep)) fields.push_back(field);
  if (!line.empty() && line.back() == sep) fields.emplace_back();
  return fields;
}

[[noreturn]] void Malformed(const std::string& path, size_t line,
                            const std::string& what) {
  throw InputError(path + ": line " + std::to_string(line) + ": " + what);
}

double Number(const std::string& path, size_t line, const std::string& s) {
  try {
    size_t used = 0;
    const double v = std::stod(s, &used);
    if (used == s.size() && std::isfinite(v)) return v;
  } catch (const std::exception&) {
  }
  Malformed(path, line, "'" + s + "' is not a finite number");
}

int64_t Integer(const std::string& path, size_t line, const std::string& s) {
  try {
    size_t used = 0;
    const long long v = std::stoll(s, &used);
    if (used == s.size()) return v;
  } catch (const std::exception&) {
  }
  Malformed(path, line, "'" + s + "' is not an integer");
}

// mesh.obj as SceneObj writes it: v lines, then groups inspected / obstacle
// of f lines (1-based corners).
void ReadSceneObj(const std::string& path, TriangleMesh* mesh,
                  std::vector<uint8_t>* inspected) {
  const std::vector<std::string> lines = Lines(ReadFileToString(path));
  uint8_t group = 1;
  for (size_t i = 0; i < lines.size(); ++i) {
    std::istringstream in(lines[i]);
    std::string tag;
    if (!(in >> tag) || tag[0] == '#') continue;
    if (tag == "v") {
      double x, y, z;
      if (!(in >> x >> y >> z)) Malformed(path, i + 1, "expected 'v x y z'");
      mesh->vertices.emplace_back(x, y, z);
    } else if (tag == "g") {
      std::string name;
      in >> name;
      if (name != "inspected" && name != "obstacle") {
        Malformed(path, i + 1,
                  "group '" + name + "' (expected inspected or obstacle)");
      }
      group = name == "inspected" ? 1 : 0;
    } else if (tag == "f") {
      Triangle t;
      for (int32_t& c : t) {
        int64_t v = 0;
        if (!(in >> v) || v < 1 ||
            v > static_cast<int64_t>(mesh->vertices.size())) {
          Malformed(path, i + 1, "face corner out of range");
        }
        c = static_cast<int32_t>(v - 1);
      }
      mesh->triangles.push_back(t);
      inspected->push_back(group);
    }
  }
}

// structure_nodes.csv: node,x,y,z,nx,ny,nz,observed.
std::vector<Vec3> ReadStructureNodes(const std::string& path) {
  const std::vector<std::string> lines = Lines(ReadFileToString(path));
  if (lines.empty() || lines[0].rfind("node,x,y,z", 0) != 0) {
    throw InputError(path + ": expected the header 'node,x,y,z,...'");
  }
  std::vector<Vec3> nodes;
  for (size_t i = 1; i < lines.size(); ++i) {
    if (lines[i].empty()) continue;
    const std::vector<std::string> f = Split(lines[i], ',');
    if (f.size() < 4) Malformed(path, i + 1, "expected node,x,y,z,...");
    if (Integer(path, i + 1, f[0]) != static_cast<int64_t>(nodes.size())) {
      Malformed(path, i + 1, "node " + f[0] + " out of order");
    }
    nodes.emplace_back(Number(path, i + 1, f[1]), Number(path, i + 1, f[2]),
                       Number(path, i + 1, f[3]));
  }
  return nodes;
}

// walk_arcs.csv: mode,step,arc,tail,head,kind.
void ReadWalkArcs(const std::string& path, std::vector<ViewerWalk>* walks) {
  const std::vector<std::string> lines = Lines(ReadFileToString(path));
  if (lines.empty() || lines[0] != "mode,step,arc,tail,head,kind") {
    throw InputError(path +
                     ": expected the header 'mode,step,arc,tail,head,kind'");
  }
  for (size_t i = 1; i < lines.size(); ++i) {
    if (lines[i].empty()) continue;
    const std::vector<std::string> f = Split(lines[i], ',');
    if (f.size() != 6) Malformed(path, i + 1, "expected 6 fields");
    ViewerWalk* w = nullptr;
    for (ViewerWalk& candidate : *walks) {
      if (candidate.mode == f[0]) w = &candidate;
    }
    if (w == nullptr) {
      walks->push_back(ViewerWalk{});
      w = &walks->back();
      w->mode = f[0];
    }
    if (Integer(path, i + 1, f[1]) !=
        static_cast<int64_t>(w->arcs.size()) + 1) {
      Malformed(path, i + 1,
                "step " + f[1] + " of the " + f[0] + " walk out of order");
    }
    w->arcs.push_back(static_cast<int32_t>(Integer(path, i + 1, f[2])));
    w->connecting.push_back(f[5] == "connecting" ? 1 : 0);
  }
}

double NumberOr(const Json& j, const char* key, double fallback) {
  return j.contains(key) && j[key].is_number() ? j[key].get<double>()
                                               : fallback;
}

std::string Fixed(double v, int digits) {
  if (!std::isfinite(v)) return "–";
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(digits);
  out << v;
  return out.str();
}

// The corner's key figures from a plan summary.
std::vector<std::pair<std::string, std::string>> KeyFigures(const Json& s) {
  std::vector<std::pair<std::string, std::string>> f;
  const double nan = std::nan("");
  if (s.contains("status") && s["status"] != "complete") {
    f.emplace_back("run", s["status"].get<std::string>());
  }
  if (s.contains("structure")) {
    const Json& st = s["structure"];
    f.emplace_back(
        "structure nodes",
        Fixed(NumberOr(st, "nodes", nan), 0) +
            (NumberOr(st, "buried", 0) > 0
                 ? " (" + Fixed(NumberOr(st, "buried", 0), 0) + " buried)"
                 : ""));
    f.emplace_back("inspected triangles",
                   Fixed(NumberOr(st, "triangles", nan), 0));
  }
  if (s.contains("roadmap")) {
    const Json& r = s["roadmap"];
    f.emplace_back("roadmap",
                   Fixed(NumberOr(r, "graph_nodes", nan), 0) + " nodes, " +
                       Fixed(NumberOr(r, "graph_edges", nan), 0) + " edges");
    f.emplace_back("coverage",
                   Fixed(100.0 * NumberOr(r, "coverage", nan), 2) + "%");
  }
  for (const char* mode : {"approx", "exact"}) {
    if (!s.contains(mode)) continue;
    const Json& m = s[mode];
    std::string text = Fixed(NumberOr(m, "cost", nan), 2) + " m, " +
                       m.value("status", std::string("?"));
    if (std::string(mode) == "exact") {
      text += ", gap " + Fixed(100.0 * NumberOr(m, "gap", nan), 2) + "%";
    }
    f.emplace_back(std::string(mode) + " walk", text);
    if (m.contains("verification") && m["verification"].is_object()) {
      const Json& v = m["verification"];
      f.emplace_back(std::string(mode) + " verified",
                     std::string(v.value("verified", false) ? "yes" : "NO") +
                         " (" + Fixed(NumberOr(v, "covered", nan), 0) + "/" +
                         Fixed(NumberOr(v, "observable", nan), 0) +
                         " observable)");
    }
  }
  if (s.contains("comparison")) {
    const double saving = NumberOr(s["comparison"], "saving", nan);
    if (std::isfinite(saving)) {
      f.emplace_back("exact vs approx", Fixed(-100.0 * saving, 2) + "%");
    }
  }
  if (s.contains("seconds")) {
    f.emplace_back("run time",
                   Fixed(NumberOr(s["seconds"], "total", nan), 1) + " s");
  }
  return f;
}

// The sweep's index page; writes each finished cell's viewer first.
int RunSweepView(const ViewArgs& args, const ThreeJs& three,
                 std::ostream& out) {
  const std::string sweep_path = args.dir + "/sweep.json";
  const Json sweep = ReadJsonFile(sweep_path);
  if (!sweep.contains("cells") || !sweep["cells"].is_array()) {
    throw InputError(sweep_path + ": no \"cells\" array");
  }
  std::ostringstream rows;
  int written = 0, cells = 0;
  for (const Json& cell : sweep["cells"]) {
    ++cells;
    const std::string id = cell.value("id", std::string());
    const std::string dir = args.dir + "/cells/" + id;
    std::string params;
    if (cell.contains("overrides")) {
      for (const Json& o : cell["overrides"]) {
        params += "<div>" + HtmlEscape(o.get<std::string>()) + "</div>";
      }
    }
    std::string status = "missing", cost_a = "–", cost_e = "–", gap = "–",
                viewer = "–", figures;
    std::error_code ec;
    if (fs::exists(dir + "/summary.json", ec)) {
      const Json s = ReadJsonFile(dir + "/summary.json");
      status = s.value("status", std::string("complete"));
      const double nan = std::nan("");
      if (s.contains("approx")) {
        cost_a = Fixed(NumberOr(s["approx"], "cost", nan), 2);
      }
      if (s.contains("exact")) {
        cost_e = Fixed(NumberOr(s["exact"], "cost", nan), 2);
        gap = Fixed(100.0 * NumberOr(s["exact"], "gap", nan), 2) + "%";
      }
      const ViewerPage page = BuildViewerPage(
          ReadPlanViewerInput(dir, dir + "/summary.json"), args.options, three);
      WriteFileAtomically(dir + "/" + kViewerFile, page.html);
      ++written;
      viewer = "<a href=\"cells/" + HtmlEscape(id) + "/" + kViewerFile +
               "\">viewer</a>";
      for (const char* f : {"walk", "coverage", "roadmap", "structure"}) {
        const std::string png = std::string("figures/") + f + ".png";
        if (fs::exists(dir + "/" + png, ec)) {
          const std::string href = "cells/" + HtmlEscape(id) + "/" + png;
          figures += "<a href=\"" + href + "\"><img src=\"" + href +
                     "\" alt=\"" + f + "\"></a>";
        }
      }
    } else if (fs::exists(dir + "/error.txt", ec)) {
      status = "failed";
    }
    rows << "<tr><td>" << HtmlEscape(id) << "</td><td>" << params << "</td><td>"
         << HtmlEscape(status) << "</td><td>" << cost_a << "</td><td>" << cost_e
         << "</td><td>" << gap << "</td><td>" << viewer << "</td><td>"
         << figures << "</td></tr>\n";
  }
  const std::string title =
      "coverwalk sweep: " + fs::path(args.dir).filename().string();
  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
       << "<title>" << HtmlEscape(title) << "</title><style>"
       << "body{font:14px system-ui,sans-serif;margin:20px}"
       << "table{border-collapse:collapse}"
       << "td,th{border:1px solid #ccc;padding:4px 8px;vertical-align:top}"
       << "img{height:90px;margin-right:4px}</style></head><body>\n<h1>"
       << HtmlEscape(title) << "</h1>\n<p>" << cells << " cells, " << written
       << " with a viewer. Sweep file: "
       << HtmlEscape(sweep.value("sweep_file", std::string())) << "</p>\n"
       << "<table><tr><th>cell</th><th>parameters</th><th>status</th>"
       << "<th>approx [m]</th><th>exact [m]</th><th>gap</th><th>viewer</th>"
       << "<th>figures</th></tr>\n"
       << rows.str() << "</table></body></html>\n";
  const std::string path =
      args.out.empty() ? args.dir + "/" + kSweepIndexFile : args.out;
  WriteFileAtomically(path, html.str());
  out << "view: " << written << " cell viewers of " << cells << " cells; index "
      << path << "\n";
  return kExitOk;
}

}  // namespace

ViewerInput ReadPlanViewerInput(const std::string& dir,
                                const std::string& summary) {
  ViewerInput in;
  const Json s = ReadJsonFile(summary);
  if (s.value("format", std::string()) != "coverwalk-plan-summary") {
    throw InputError(summary + ": not a coverwalk plan summary");
  }
  in.title = s.value("name", fs::path(dir).filename().string());
  ReadSceneObj(dir + "/mesh.obj", &in.mesh, &in.inspected);
  in.nodes = ReadStructureNodes(dir + "/structure_nodes.csv");
  in.graph = LoadCoverageGraph(dir + "/graph.cwg");
  if (fs::exists(dir + "/walk_arcs.csv")) {
    ReadWalkArcs(dir + "/walk_arcs.csv", &in.walks);
  }
  const double nan = std::nan("");
  for (ViewerWalk& w : in.walks) {
    if (!s.contains(w.mode)) continue;
    const Json& m = s[w.mode];
    w.status = m.value("status", std::string());
    w.cost = NumberOr(m, "cost", nan);
    w.bound = NumberOr(m, "bound", nan);
    w.gap = NumberOr(m, "gap", nan);
  }
  // approx first, so that the page's default (the last) is the exact walk.
  std::stable_sort(in.walks.begin(), in.walks.end(),
                   [](const ViewerWalk& a, const ViewerWalk& b) {
                     return a.mode == "approx" && b.mode != "approx";
                   });
  in.sonar = LoadExperimentConfig(dir + "/config.yaml").sonar;
  in.figures = KeyFigures(s);
  return in;
}

int RunView(const ViewArgs& args, std::ostream& out) {
  std::string error;
  if (!args.options.IsValid(&error)) throw InputError("view: " + error);
  std::error_code ec;
  if (!fs::is_directory(args.dir, ec)) {
    throw InputError(args.dir +
                     ": not a folder (expected a plan or sweep "
                     "folder)");
  }
  const bool sweep = fs::exists(args.dir + "/sweep.json", ec);
  if (!sweep && !fs::exists(args.dir + "/summary.json", ec)) {
    throw InputError(args.dir +
                     ": neither a finished plan folder (no summary.json) nor "
                     "a sweep folder (no sweep.json)");
  }
  const ThreeJs three = FindThreeJs();
  if (sweep) return RunSweepView(args, three, out);
  const ViewerPage page =
      BuildViewerPage(ReadPlanViewerInput(args.dir, args.dir + "/summary.json"),
                      args.options, three);
  const std::string path =
      args.out.empty() ? args.dir + "/" + kViewerFile : args.out;
  WriteFileAtomically(path, page.html);
  out << "view: " << path << " (" << page.html.size() / 1024 << " KiB; "
      << page.triangles << " triangles, " << page.nodes << " nodes, "
      << page.roadmap_edges << " roadmap edges)\n";
  for (const std::string& note : page.notes) out << "  " << note << "\n";
  return kExitOk;
}

void RegisterViewCommand(CLI::App& app, CommandAction* action) {
  auto args = std::make_shared<ViewArgs>();
  CLI::App* sub = app.add_subcommand(
      "view",
      "Write the interactive 3D viewer of a plan folder (DIR/viewer.html) or "
      "the index of a sweep folder (DIR/index.html): self-contained HTML");
  sub->add_option("dir", args->dir, "Plan folder or sweep folder")->required();
  sub->add_option("-o,--out", args->out,
                  "Output file (default DIR/viewer.html, or DIR/index.html "
                  "for a sweep)");
  sub->add_option("--max-triangles", args->options.max_triangles,
                  "Mesh triangles drawn at most (larger meshes are decimated)")
      ->capture_default_str();
  sub->add_option("--max-nodes", args->options.max_nodes,
                  "Structure nodes drawn at most")
      ->capture_default_str();
  sub->add_option("--max-roadmap-edges", args->options.max_roadmap_edges,
                  "Roadmap edges drawn at most")
      ->capture_default_str();
  sub->callback([args, action] {
    *action = [args] { return RunView(*args, std::cout); };
  });
}

}  // namespace coverwalk
