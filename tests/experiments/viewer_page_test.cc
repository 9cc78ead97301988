#include "experiments/viewer_page.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "core/errors.h"
#include "core/procedural_structures.h"
#include "experiments/view_command.h"

namespace coverwalk {
namespace {

std::vector<uint8_t> Unbase64(const std::string& s) {
  auto value = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    return c == '+' ? 62 : 63;
  };
  std::vector<uint8_t> out;
  uint32_t bits = 0;
  int n = 0;
  for (const char c : s) {
    if (c == '=') break;
    bits = (bits << 6) | static_cast<uint32_t>(value(c));
    n += 6;
    if (n >= 8) {
      n -= 8;
      out.push_back(static_cast<uint8_t>((bits >> n) & 0xff));
    }
  }
  return out;
}

template <typename T>
std::vector<T> Decode(const std::string& s) {
  const std::vector<uint8_t> bytes = Unbase64(s);
  std::vector<T> v(bytes.size() / sizeof(T));
  // Not memcpy: an empty vector's data() may be null (UBSan).
  std::copy_n(bytes.data(), v.size() * sizeof(T),
              reinterpret_cast<uint8_t*>(v.data()));
  return v;
}

TEST(Base64, MatchesTheRfc4648TestVectors) {
  const std::vector<std::pair<std::string, std::string>> vectors = {
      {"", ""},
      {"f", "Zg=="},
      {"fo", "Zm8="},
      {"foo", "Zm9v"},
      {"foob", "Zm9vYg=="},
      {"fooba", "Zm9vYmE="},
      {"foobar", "Zm9vYmFy"}};
  for (const auto& [text, encoded] : vectors) {
    EXPECT_EQ(Base64(text.data(), text.size()), encoded) << text;
  }
}

TEST(DecimateMesh, ASmallMeshComesBackAsItIs) {
  const TriangleMesh box = MakeBox(Aabb(Vec3::Zero(), Vec3::Ones()));
  const std::vector<uint8_t> flags(12, 1);
  const DecimatedMesh d = DecimateMesh(box, flags, 12);
  EXPECT_EQ(d.cell_size, 0.0);
  EXPECT_EQ(d.mesh.triangles, box.triangles);
  EXPECT_EQ(d.inspected, flags);
}

TEST(DecimateMesh, AFineSphereKeepsItsShapeWithinTheLimit) {
  UvSphereOptions o;
  o.radius = 2.0;
  o.segments = 200;
  o.rings = 150;  // 200 * 150 * 2 = 60,000 triangles
  const TriangleMesh sphere = MakeUvSphere(o);
  std::vector<uint8_t> flags(sphere.triangles.size(), 1);
  for (size_t t = 0; t < flags.size() / 2; ++t) flags[t] = 0;  // two kinds
  for (const int64_t limit : {20000, 2000, 300}) {
    const DecimatedMesh d = DecimateMesh(sphere, flags, limit);
    EXPECT_LE(static_cast<int64_t>(d.mesh.triangles.size()), limit);
    EXPECT_GT(static_cast<int64_t>(d.mesh.triangles.size()), limit / 8)
        << "the coarsest grid that fits, not a much coarser one";
    EXPECT_GT(d.cell_size, 0.0);
    // Cluster vertices are means of sphere vertices in one cell: inside the
    // sphere, at most a cell diagonal below its surface.
    for (const Vec3& v : d.mesh.vertices) {
      EXPECT_LE(v.norm(), 2.0 + 1e-9);
      EXPECT_GE(v.norm(), 2.0 - std::sqrt(3.0) * d.cell_size);
    }
    int kinds[2] = {0, 0};
    for (const uint8_t f : d.inspected) ++kinds[f];
    EXPECT_GT(kinds[0], 0);
    EXPECT_GT(kinds[1], 0);
    for (const Triangle& t : d.mesh.triangles) {
      EXPECT_TRUE(t[0] != t[1] && t[1] != t[2] && t[0] != t[2]);
    }
  }
}

// Two structure nodes on one triangle; a graph of three nodes, a walk
// 0 -> 1 -> 2 -> 0 whose arcs observe {0}, {1}, {} .
ViewerInput TinyInput() {
  ViewerInput in;
  in.title = "tiny <b>&</b>";
  in.mesh.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  in.mesh.triangles = {{0, 1, 2}};
  in.inspected = {1};
  in.nodes = {Vec3(0, 0, 0), Vec3(1, 0, 0)};
  CoverageGraph& g = in.graph;
  g.num_targets = 2;
  g.AddNode({Vec3(0, 0, 5), -1.0});
  g.AddNode({Vec3(3, 0, 5), -0.5});
  g.AddNode({Vec3(3, 3, 5), 0.0});
  const int32_t a0 = g.AddArc(0, 1, 0.0, std::vector<int32_t>{0});
  const int32_t a1 = g.AddArc(1, 2, 1.5, std::vector<int32_t>{1});
  const int32_t a2 = g.AddArc(2, 0, -2.0, std::vector<int32_t>{});
  in.walks.push_back(
      ViewerWalk{"exact", "optimal", 12.0, 12.0, 0.0, {a0, a1, a2}, {0, 1, 0}});
  in.figures = {{"cost", "12 m"}};
  return in;
}

ThreeJs FakeThree() { return ThreeJs{"/* three */", "/* orbit */"}; }

nlohmann::json PageData(const std::string& html) {
  const std::string open = "id=\"coverwalk-data\">";
  const size_t begin = html.find(open) + open.size();
  const size_t end = html.find("</script>", begin);
  std::string json = html.substr(begin, end - begin);
  for (size_t at; (at = json.find("<\\/")) != std::string::npos;) {
    json.replace(at, 3, "</");
  }
  return nlohmann::json::parse(json);
}

TEST(ViewerPage, EmbedsThePlansArraysAndEscapesTheTitle) {
  const ViewerPage page = BuildViewerPage(TinyInput(), {}, FakeThree());
  EXPECT_NE(page.html.find("<title>coverwalk viewer: tiny &lt;b&gt;&amp;"
                           "&lt;/b&gt;</title>"),
            std::string::npos);
  EXPECT_NE(page.html.find("/* three */"), std::string::npos);
  EXPECT_NE(page.html.find("/* orbit */"), std::string::npos);
  EXPECT_NE(page.html.find("window.coverwalkViewer"), std::string::npos);
  EXPECT_EQ(page.html.find("@COVERWALK_"), std::string::npos);
  const nlohmann::json data = PageData(page.html);
  EXPECT_EQ(data["title"], "tiny &lt;b&gt;&amp;&lt;/b&gt;");
  EXPECT_EQ(Decode<float>(data["nodes"]["positions"]),
            (std::vector<float>{0, 0, 0, 1, 0, 0}));
  EXPECT_EQ(Decode<uint32_t>(data["mesh"]["inspected"]),
            (std::vector<uint32_t>{0, 1, 2}));
  EXPECT_TRUE(Decode<uint32_t>(data["mesh"]["obstacle"]).empty());
  EXPECT_EQ(Decode<uint32_t>(data["roadmap"]["edges"]).size(), 6u);
  const nlohmann::json& w = data["walks"][0];
  EXPECT_EQ(Decode<float>(w["positions"]),
            (std::vector<float>{0, 0, 5, 3, 0, 5, 3, 3, 5, 0, 0, 5}));
  EXPECT_EQ(Decode<float>(w["pitch"]),
            (std::vector<float>{-1.0f, -0.5f, 0.0f, -1.0f}));
  EXPECT_EQ(Decode<float>(w["yaw"]), (std::vector<float>{0.0f, 1.5f, -2.0f}));
  EXPECT_EQ(Decode<uint8_t>(w["connecting"]), (std::vector<uint8_t>{0, 1, 0}));
  EXPECT_EQ(Decode<int32_t>(w["first_seen"]), (std::vector<int32_t>{0, 1}));
  EXPECT_EQ(Decode<uint32_t>(w["observation_offsets"]),
            (std::vector<uint32_t>{0, 1, 2, 2}));
  EXPECT_EQ(Decode<uint32_t>(w["observation_ids"]),
            (std::vector<uint32_t>{0, 1}));
  EXPECT_EQ(data["max_observations"], 1);
  EXPECT_TRUE(page.notes.empty());
}

TEST(ViewerPage, AScriptEndInTheDataCannotEndItsScriptElement) {
  ViewerInput in = TinyInput();
  in.figures = {{"note", "</script><script>alert(1)</script>"}};
  in.title = "</script>";
  const ViewerPage page = BuildViewerPage(in, {}, FakeThree());
  const std::string open = "id=\"coverwalk-data\">";
  const size_t begin = page.html.find(open);
  const size_t end = page.html.find("</script>", begin);
  const std::string data = page.html.substr(begin, end - begin);
  EXPECT_EQ(data.find("</"), std::string::npos) << data;
  EXPECT_EQ(PageData(page.html)["figures"][0][1],
            "&lt;/script&gt;&lt;script&gt;alert(1)&lt;/script&gt;");
}

TEST(ViewerPage, DecimationKeepsTheShownNodesOfTheWalkAndSaysSo) {
  ViewerOptions options;
  options.max_nodes = 1;  // every 2nd node: node 0 only
  const ViewerPage page = BuildViewerPage(TinyInput(), options, FakeThree());
  EXPECT_EQ(page.nodes, 1);
  ASSERT_EQ(page.notes.size(), 1u);
  EXPECT_EQ(page.notes[0],
            "structure nodes decimated for display: 1 of 2 (one in every 2)");
  const nlohmann::json data = PageData(page.html);
  const nlohmann::json& w = data["walks"][0];
  EXPECT_EQ(Decode<uint32_t>(w["observation_ids"]), (std::vector<uint32_t>{0}));
  EXPECT_EQ(Decode<uint32_t>(w["observation_offsets"]),
            (std::vector<uint32_t>{0, 1, 1, 1}));
  EXPECT_EQ(data["notes"][0], page.notes[0]);
}

TEST(ViewerPage, InconsistentInputIsAnInputError) {
  ViewerInput arcs = TinyInput();
  arcs.walks[0].arcs[1] = 7;
  try {
    BuildViewerPage(arcs, {}, FakeThree());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "viewer: the exact walk's step 2 is arc 7, out of range [0, "
                 "3)");
  }
  ViewerInput flags = TinyInput();
  flags.inspected.push_back(0);
  EXPECT_THROW(BuildViewerPage(flags, {}, FakeThree()), InputError);
  ViewerInput nodes = TinyInput();
  nodes.nodes.pop_back();
  EXPECT_THROW(BuildViewerPage(nodes, {}, FakeThree()), InputError);
  ViewerOptions bad;
  bad.max_triangles = 0;
  EXPECT_THROW(BuildViewerPage(TinyInput(), bad, FakeThree()), InputError);
}

TEST(FindThreeJs, AMissingFileNamesItAndThePackage) {
  ::setenv("COVERWALK_THREE_JS_DIR", "/nonexistent/three", 1);
  try {
    FindThreeJs();
    ::unsetenv("COVERWALK_THREE_JS_DIR");
    FAIL() << "no error";
  } catch (const InputError& e) {
    ::unsetenv("COVERWALK_THREE_JS_DIR");
    EXPECT_NE(std::string(e.what()).find("/nonexistent/three/three.min.js"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("libjs-three"), std::string::npos);
  }
}

TEST(FindThreeJs, DebiansCopyIsInlinedAfterItsLicence) {
  if (!std::filesystem::exists("/usr/share/javascript/three/three.min.js")) {
    GTEST_SKIP() << "libjs-three is not installed";
  }
  const ThreeJs js = FindThreeJs();
  EXPECT_EQ(js.three.rfind("/* three.js r111", 0), 0u);
  EXPECT_NE(js.three.find("The MIT License"), std::string::npos);
  EXPECT_NE(js.three.find("REVISION=\"111\""), std::string::npos);
  EXPECT_NE(js.orbit_controls.find("OrbitControls"), std::string::npos);
}

TEST(ViewCommand, AFolderThatIsNoResultIsRefused) {
  ViewArgs args;
  args.dir = "/nonexistent/folder";
  std::ostringstream out;
  EXPECT_THROW(RunView(args, out), InputError);
  std::string empty =
      (std::filesystem::temp_directory_path() / "coverwalk_view_XXXXXX")
          .string();
  ASSERT_NE(::mkdtemp(empty.data()), nullptr);
  args.dir = empty;
  try {
    RunView(args, out);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("neither a finished plan folder"),
              std::string::npos)
        << e.what();
  }
  std::filesystem::remove(empty);
}

}  // namespace
}  // namespace coverwalk
