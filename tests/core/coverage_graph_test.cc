#include "core/coverage_graph.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "core/errors.h"

namespace coverwalk {
namespace {

namespace fs = std::filesystem;

// --- helpers -----------------------------------------------------------------

struct RandomGraphSize {
  int max_nodes = 60;
  int max_arcs = 300;
  int max_targets = 200;
};

// A valid graph with every field exercised: arcs from AddArc and arcs with
// given costs, signed zeros and subnormals, empty and non-empty sets,
// reasons with NUL and non-ASCII bytes, metadata.
CoverageGraph RandomGraph(uint64_t seed, RandomGraphSize size = {}) {
  std::mt19937_64 rng(seed);
  auto unit = [&] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * unit(); };
  auto integer = [&](int lo, int hi) {  // [lo, hi]
    return lo + static_cast<int>(rng() % static_cast<uint64_t>(hi - lo + 1));
  };

  CoverageGraph g;
  g.num_targets = integer(0, size.max_targets);
  const int num_nodes = integer(1, size.max_nodes);
  for (int i = 0; i < num_nodes; ++i) {
    Configuration q;
    q.position = Vec3(uniform(-30, 30), uniform(-30, 30), uniform(-30, 30));
    q.pitch = uniform(-kPi / 2, kPi / 2);
    g.AddNode(q);
  }
  g.nodes[0].pitch = -0.0;
  g.nodes[0].position.x() = std::numeric_limits<double>::denorm_min();
  g.depot = integer(0, num_nodes - 1);

  const int num_arcs = integer(0, size.max_arcs);
  const double density = unit() * 0.2;
  for (int a = 0; a < num_arcs; ++a) {
    const int32_t tail = integer(0, num_nodes - 1);
    const int32_t head = integer(0, num_nodes - 1);
    double yaw = uniform(-kPi, kPi);
    if (a % 17 == 3) yaw = -0.0;
    std::vector<int32_t> observed;
    for (int32_t k = 0; k < g.num_targets; ++k) {
      if (unit() < density) observed.push_back(k);
    }
    if (a % 5 == 0) {
      // Given cost, as a benchmark instance would have.
      g.arcs.push_back(
          GraphArc{tail, head, a % 10 == 0 ? 0.0 : uniform(0, 1e3), yaw});
      g.observation_ids.insert(g.observation_ids.end(), observed.begin(),
                               observed.end());
      g.observation_offsets.push_back(
          static_cast<int64_t>(g.observation_ids.size()));
    } else {
      g.AddArc(tail, head, yaw, observed);
    }
  }

  const int num_unobservable = g.num_targets == 0 ? 0 : integer(0, 5);
  for (int i = 0; i < num_unobservable; ++i) {
    UnobservableNode u;
    u.node = integer(0, g.num_targets - 1);
    u.position = Vec3(uniform(-10, 10), uniform(-10, 10), -0.0);
    const int length = integer(0, 40);
    for (int c = 0; c < length; ++c) {
      u.reason.push_back(static_cast<char>(integer(0, 255)));
    }
    g.unobservable.push_back(u);
  }
  g.SetMetadata("seed", std::to_string(seed));
  g.SetMetadata("config", "configs/sphere.yaml");
  g.SetMetadata("empty value", "");
  g.SetMetadata("multi\nline", std::string("a\0b", 3));
  return g;
}

uint64_t Bits(double x) { return std::bit_cast<uint64_t>(x); }

// Exact equality of every field: doubles compared bit for bit.
void ExpectIdentical(const CoverageGraph& a, const CoverageGraph& b) {
  ASSERT_EQ(a.nodes.size(), b.nodes.size());
  for (std::size_t i = 0; i < a.nodes.size(); ++i) {
    for (int c = 0; c < 3; ++c) {
      EXPECT_EQ(Bits(a.nodes[i].position[c]), Bits(b.nodes[i].position[c]))
          << "node " << i << " coordinate " << c;
    }
    EXPECT_EQ(Bits(a.nodes[i].pitch), Bits(b.nodes[i].pitch)) << "node " << i;
  }
  ASSERT_EQ(a.arcs.size(), b.arcs.size());
  for (std::size_t i = 0; i < a.arcs.size(); ++i) {
    EXPECT_EQ(a.arcs[i].tail, b.arcs[i].tail) << "arc " << i;
    EXPECT_EQ(a.arcs[i].head, b.arcs[i].head) << "arc " << i;
    EXPECT_EQ(Bits(a.arcs[i].cost), Bits(b.arcs[i].cost)) << "arc " << i;
    EXPECT_EQ(Bits(a.arcs[i].yaw), Bits(b.arcs[i].yaw)) << "arc " << i;
  }
  EXPECT_EQ(a.observation_offsets, b.observation_offsets);
  EXPECT_EQ(a.observation_ids, b.observation_ids);
  EXPECT_EQ(a.depot, b.depot);
  EXPECT_EQ(a.num_targets, b.num_targets);
  ASSERT_EQ(a.unobservable.size(), b.unobservable.size());
  for (std::size_t i = 0; i < a.unobservable.size(); ++i) {
    EXPECT_EQ(a.unobservable[i].node, b.unobservable[i].node);
    for (int c = 0; c < 3; ++c) {
      EXPECT_EQ(Bits(a.unobservable[i].position[c]),
                Bits(b.unobservable[i].position[c]));
    }
    EXPECT_EQ(a.unobservable[i].reason, b.unobservable[i].reason);
  }
  ASSERT_EQ(a.metadata.size(), b.metadata.size());
  for (std::size_t i = 0; i < a.metadata.size(); ++i) {
    EXPECT_EQ(a.metadata[i].key, b.metadata[i].key);
    EXPECT_EQ(a.metadata[i].value, b.metadata[i].value);
  }
}

// Four nodes, six targets, four arcs:
//   arc 0: 0 -> 1 sees {0, 2}   ids [0, 2)
//   arc 1: 1 -> 0 sees {2, 3}   ids [2, 4)
//   arc 2: 1 -> 2 sees {}       ids [4, 4)
//   arc 3: 2 -> 3 sees {1, 5}   ids [4, 6)
// Target 4 is seen by no arc.
CoverageGraph SmallGraph() {
  CoverageGraph g;
  g.num_targets = 6;
  g.AddNode({Vec3(0, 0, 0), 0.0});
  g.AddNode({Vec3(3, 4, 0), 0.1});
  g.AddNode({Vec3(3, 4, 12), -0.2});
  g.AddNode({Vec3(0, 0, 5), 0.3});
  g.AddArc(0, 1, 0.9, std::vector<int32_t>{0, 2});
  g.AddArc(1, 0, -2.2, std::vector<int32_t>{2, 3});
  g.AddArc(1, 2, 0.9, std::vector<int32_t>{});
  g.AddArc(2, 3, 1.0, std::vector<int32_t>{1, 5});
  return g;
}

// The message Validate("ctx") throws, or "" when the graph is valid.
std::string ValidateError(const CoverageGraph& g) {
  try {
    g.Validate("ctx");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string LoadError(const std::string& path) {
  try {
    LoadCoverageGraph(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "<no InputError>";
}

std::string SaveError(const CoverageGraph& g, const std::string& path) {
  try {
    SaveCoverageGraph(g, path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "<no InputError>";
}

std::string ReadBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Writes a new file (removing the old one first: rewriting a truncated file
// in place makes ext4 flush it on close, which is slow in a loop).
void WriteBytes(const fs::path& path, const std::string& bytes) {
  fs::remove(path);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  ASSERT_TRUE(out.good()) << path;
}

uint64_t Fnv1a(const std::string& bytes, std::size_t size) {
  uint64_t h = 14695981039346656037ull;
  for (std::size_t i = 0; i < size; ++i) {
    h ^= static_cast<unsigned char>(bytes[i]);
    h *= 1099511628211ull;
  }
  return h;
}

template <typename T>
T GetLE(const std::string& bytes, std::size_t offset) {
  uint64_t u = 0;
  for (std::size_t i = 0; i < sizeof(T); ++i) {
    u |= static_cast<uint64_t>(static_cast<unsigned char>(bytes[offset + i]))
         << (8 * i);
  }
  if constexpr (std::is_same_v<T, double>) {
    return std::bit_cast<double>(u);
  } else {
    return static_cast<T>(u);
  }
}

template <typename T>
void PutLE(std::string* bytes, std::size_t offset, T value) {
  uint64_t u;
  if constexpr (std::is_same_v<T, double>) {
    u = std::bit_cast<uint64_t>(value);
  } else {
    u = static_cast<uint64_t>(static_cast<std::make_unsigned_t<T>>(value));
  }
  for (std::size_t i = 0; i < sizeof(T); ++i) {
    (*bytes)[offset + i] = static_cast<char>((u >> (8 * i)) & 0xff);
  }
}

// Recomputes the trailing checksum, so that a deliberately edited file gets
// past the checksum and reaches the checks behind it.
void Reseal(std::string* bytes) {
  const std::size_t body = bytes->size() - 8;
  PutLE<uint64_t>(bytes, body, Fnv1a(*bytes, body));
}

// Byte offsets of the sections of a saved graph (the documented layout).
struct Layout {
  std::size_t nodes_count = 20;
  std::size_t arcs_count, offsets_count, ids_count, depot, num_targets,
      unobservable_count;
};
Layout LayoutOf(const CoverageGraph& g) {
  Layout l;
  l.arcs_count = l.nodes_count + 8 + 32 * g.nodes.size();
  l.offsets_count = l.arcs_count + 8 + 24 * g.arcs.size();
  l.ids_count = l.offsets_count + 8 + 8 * g.observation_offsets.size();
  l.depot = l.ids_count + 8 + 4 * g.observation_ids.size();
  l.num_targets = l.depot + 4;
  l.unobservable_count = l.num_targets + 4;
  return l;
}

// A fresh directory per test under the system temporary directory.
class CoverageGraphFile : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("coverwalk_coverage_graph_test_" + std::to_string(::getpid()) +
            "_" + info->name());
    fs::remove_all(dir_);
    ASSERT_TRUE(fs::create_directories(dir_)) << dir_;
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string Path(const std::string& name) const {
    return (dir_ / name).string();
  }
  std::vector<std::string> DirectoryEntries() const {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir_)) {
      names.push_back(entry.path().filename().string());
    }
    std::sort(names.begin(), names.end());
    return names;
  }

  fs::path dir_;
};

// --- construction
// --------------------------------------------------------------

TEST(CoverageGraph, AddArcCostIsTheEuclideanLength) {
  CoverageGraph g;
  g.num_targets = 3;
  g.AddNode({Vec3(1, 2, 3), 0.0});
  g.AddNode({Vec3(4, 6, 15), 0.5});  // displacement (3, 4, 12): length 13
  g.AddNode({Vec3(1, 2, 3), -0.5});  // same position as node 0
  EXPECT_EQ(g.AddArc(0, 1, 0.25, std::vector<int32_t>{0, 2}), 0);
  EXPECT_EQ(g.AddArc(1, 0, -2.5, std::vector<int32_t>{1}), 1);
  EXPECT_EQ(g.AddArc(0, 2, 1.5, std::vector<int32_t>{}), 2);
  EXPECT_EQ(g.arcs[0].cost, 13.0);
  EXPECT_EQ(g.arcs[1].cost, 13.0);
  EXPECT_EQ(g.arcs[2].cost, 0.0);
  EXPECT_EQ(g.arcs[0].yaw, 0.25);
  EXPECT_EQ(g.arcs[1].yaw, -2.5);
  EXPECT_EQ(g.arcs[1].tail, 1);
  EXPECT_EQ(g.arcs[1].head, 0);

  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-50.0, 50.0);
  for (int i = 0; i < 100; ++i) {
    const Vec3 a(u(rng), u(rng), u(rng));
    const Vec3 b(u(rng), u(rng), u(rng));
    const int32_t ia = g.AddNode({a, 0.0});
    const int32_t ib = g.AddNode({b, 0.0});
    const int32_t arc = g.AddArc(ia, ib, 0.0, {});
    const double expected = std::sqrt((b.x() - a.x()) * (b.x() - a.x()) +
                                      (b.y() - a.y()) * (b.y() - a.y()) +
                                      (b.z() - a.z()) * (b.z() - a.z()));
    EXPECT_NEAR(g.arcs[arc].cost, expected, 1e-14 * expected);
  }
  EXPECT_EQ(ValidateError(g), "");
}

TEST(CoverageGraph, ObservationsReturnsEachArcsOwnSet) {
  const CoverageGraph g = SmallGraph();
  auto ids = [&](int32_t a) {
    const auto s = g.Observations(a);
    return std::vector<int32_t>(s.begin(), s.end());
  };
  EXPECT_EQ(ids(0), (std::vector<int32_t>{0, 2}));
  EXPECT_EQ(ids(1), (std::vector<int32_t>{2, 3}));
  EXPECT_EQ(ids(2), (std::vector<int32_t>{}));
  EXPECT_EQ(ids(3), (std::vector<int32_t>{1, 5}));
  EXPECT_EQ(g.observation_offsets, (std::vector<int64_t>{0, 2, 4, 4, 6}));
  EXPECT_EQ(g.num_nodes(), 4);
  EXPECT_EQ(g.num_arcs(), 4);
}

TEST(CoverageGraph, CountObservedTargetsCountsEachSeenTargetOnce) {
  CoverageGraph g = SmallGraph();
  // Seen: 0, 1, 2, 3, 5 (2 twice); target 4 never.
  EXPECT_EQ(g.CountObservedTargets(), 5);
  g.unobservable.push_back({4, Vec3(1, 1, 1), "always occluded"});
  EXPECT_EQ(g.CountObservedTargets(), 5);
  g.AddArc(3, 0, 0.0, std::vector<int32_t>{0, 1, 2, 3, 4, 5});
  EXPECT_EQ(g.CountObservedTargets(), 6);

  CoverageGraph none;
  none.num_targets = 10;
  none.AddNode({});
  none.AddNode({Vec3(1, 0, 0), 0.0});
  none.AddArc(0, 1, 0.0, {});
  EXPECT_EQ(none.CountObservedTargets(), 0);
}

TEST(CoverageGraph, SetMetadataReplacesAndFindMetadataLooksUp) {
  CoverageGraph g;
  g.SetMetadata("seed", "1");
  g.SetMetadata("config", "a.yaml");
  g.SetMetadata("seed", "2");
  ASSERT_EQ(g.metadata.size(), 2u);
  EXPECT_EQ(g.metadata[0].key, "seed");
  ASSERT_NE(g.FindMetadata("seed"), nullptr);
  EXPECT_EQ(*g.FindMetadata("seed"), "2");
  EXPECT_EQ(g.FindMetadata("missing"), nullptr);
}

TEST(CoverageGraphDeathTest, AddArcAbortsOnUnsortedOrOutOfRangeIds) {
  CoverageGraph g;
  g.num_targets = 4;
  g.AddNode({});
  g.AddNode({Vec3(1, 0, 0), 0.0});
  EXPECT_DEATH(g.AddArc(0, 1, 0.0, std::vector<int32_t>{2, 1}),
               "strictly ascending");
  EXPECT_DEATH(g.AddArc(0, 1, 0.0, std::vector<int32_t>{1, 1}),
               "strictly ascending");
  EXPECT_DEATH(g.AddArc(0, 1, 0.0, std::vector<int32_t>{0, 4}), "num_targets");
  EXPECT_DEATH(g.AddArc(0, 1, 0.0, std::vector<int32_t>{-1}), "num_targets");
  EXPECT_DEATH(g.AddArc(0, 2, 0.0, {}), "head is not a graph node");
  EXPECT_DEATH(g.AddArc(-1, 1, 0.0, {}), "tail is not a graph node");
}

// --- validation
// -----------------------------------------------------------------

TEST(CoverageGraph, ValidateAcceptsGraphsBuiltThroughTheApi) {
  EXPECT_EQ(ValidateError(SmallGraph()), "");
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    EXPECT_EQ(ValidateError(RandomGraph(seed)), "") << "seed " << seed;
  }
  CoverageGraph minimal;
  minimal.AddNode({});
  EXPECT_EQ(ValidateError(minimal), "");
}

TEST(CoverageGraph, ValidateRejectsUnsortedObservations) {
  CoverageGraph g = SmallGraph();
  std::swap(g.observation_ids[2], g.observation_ids[3]);  // arc 1: {3, 2}
  EXPECT_EQ(ValidateError(g),
            "ctx: arc 1: observed ids are not strictly ascending: "
            "observation_ids[3] = 2 follows observation_ids[2] = 3");
}

TEST(CoverageGraph, ValidateRejectsDuplicateObservations) {
  CoverageGraph g = SmallGraph();
  g.observation_ids[5] = 1;  // arc 3: {1, 1}
  const std::string message = ValidateError(g);
  EXPECT_EQ(message.rfind("ctx: arc 3: ", 0), 0u) << message;
  EXPECT_NE(message.find("observation_ids[5] = 1"), std::string::npos)
      << message;
}

TEST(CoverageGraph, ValidateRejectsObservedIdOutOfRange) {
  CoverageGraph g = SmallGraph();
  g.observation_ids[5] = 6;  // == num_targets
  EXPECT_EQ(ValidateError(g),
            "ctx: arc 3: observed id 6 (observation_ids[5]) is out of range "
            "[0, num_targets = 6)");
  g = SmallGraph();
  g.observation_ids[0] = -1;
  EXPECT_EQ(ValidateError(g),
            "ctx: arc 0: observed id -1 (observation_ids[0]) is out of range "
            "[0, num_targets = 6)");
}

TEST(CoverageGraph, ValidateRejectsArcEndpointOutOfRange) {
  CoverageGraph g = SmallGraph();
  g.arcs[2].head = 4;
  EXPECT_EQ(ValidateError(g),
            "ctx: arc 2: head 4 is out of range [0, num_nodes = 4)");
  g = SmallGraph();
  g.arcs[1].tail = -1;
  EXPECT_EQ(ValidateError(g),
            "ctx: arc 1: tail -1 is out of range [0, num_nodes = 4)");
}

TEST(CoverageGraph, ValidateRejectsNegativeOrNonFiniteCost) {
  CoverageGraph g = SmallGraph();
  g.arcs[3].cost = -0.5;
  EXPECT_EQ(ValidateError(g),
            "ctx: arc 3: cost -0.5 m; expected a finite cost >= 0");
  g.arcs[3].cost = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(ValidateError(g).rfind("ctx: arc 3: cost nan", 0), 0u)
      << ValidateError(g);
  g.arcs[3].cost = std::numeric_limits<double>::infinity();
  EXPECT_EQ(ValidateError(g),
            "ctx: arc 3: cost inf m; expected a finite cost >= 0");
  g.arcs[3].cost = 0.0;  // a zero-length arc is allowed
  EXPECT_EQ(ValidateError(g), "");
}

TEST(CoverageGraph, ValidateRejectsAnArcCostAboveTheMaximum) {
  CoverageGraph g = SmallGraph();
  g.arcs[2].cost = kMaxArcCost;  // at the maximum: accepted
  EXPECT_EQ(ValidateError(g), "");
  g.arcs[2].cost = std::nextafter(kMaxArcCost, 2 * kMaxArcCost);
  EXPECT_EQ(ValidateError(g),
            "ctx: arc 2: cost 1000000000000.0001 m is above the maximum arc "
            "cost 1e+12 m; expected a cost in [0, 1e+12]");
  g.arcs[1].cost = 1e308;  // two arcs of 1e308: the first one is named
  g.arcs[2].cost = 1e308;
  EXPECT_EQ(ValidateError(g),
            "ctx: arc 1: cost 1e+308 m is above the maximum arc cost 1e+12 "
            "m; expected a cost in [0, 1e+12]");
}

TEST(CoverageGraph, ValidateRejectsArcCostsSummingAboveTheMaximum) {
  // 1000 arcs at kMaxArcCost sum exactly to kMaxTotalArcCost; one more
  // metre on top is refused at the arc that crosses the limit.
  CoverageGraph g;
  g.AddNode({Vec3(0, 0, 0), 0.0});
  for (int a = 0; a < 1000; ++a) {
    g.arcs.push_back(GraphArc{0, 0, kMaxArcCost, 0.0});
    g.observation_offsets.push_back(0);
  }
  EXPECT_EQ(ValidateError(g), "");
  g.arcs.push_back(GraphArc{0, 0, 1.0, 0.0});
  g.observation_offsets.push_back(0);
  EXPECT_EQ(ValidateError(g),
            "ctx: arc 1000: cost 1 m brings the sum of arc costs to "
            "1000000000000001 m, above the maximum 1e+15 m; expected all arc "
            "costs to sum to at most 1e+15");
}

TEST(CoverageGraph, ValidateRejectsNonFiniteNodesAndYaw) {
  CoverageGraph g = SmallGraph();
  g.nodes[2].position.y() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(ValidateError(g).rfind("ctx: node 2: position (3, inf, 12)", 0), 0u)
      << ValidateError(g);
  g = SmallGraph();
  g.nodes[1].pitch = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(ValidateError(g).rfind("ctx: node 1: pitch nan", 0), 0u)
      << ValidateError(g);
  g = SmallGraph();
  g.arcs[0].yaw = -std::numeric_limits<double>::infinity();
  EXPECT_EQ(ValidateError(g).rfind("ctx: arc 0: yaw -inf", 0), 0u)
      << ValidateError(g);
}

TEST(CoverageGraph, ValidateRejectsDepotOutOfRange) {
  CoverageGraph g = SmallGraph();
  g.depot = 4;
  EXPECT_EQ(ValidateError(g),
            "ctx: depot 4 is out of range [0, num_nodes = 4)");
  g.depot = -1;
  EXPECT_EQ(ValidateError(g),
            "ctx: depot -1 is out of range [0, num_nodes = 4)");
  EXPECT_EQ(ValidateError(CoverageGraph{}),
            "ctx: depot 0 is out of range [0, num_nodes = 0)");
}

TEST(CoverageGraph, ValidateRejectsOffsetsSizeMismatch) {
  CoverageGraph g = SmallGraph();
  g.observation_offsets.push_back(6);
  EXPECT_EQ(ValidateError(g),
            "ctx: observation_offsets has 6 entries for 4 arcs; expected "
            "num_arcs + 1 = 5");
  g.observation_offsets.clear();
  EXPECT_EQ(ValidateError(g),
            "ctx: observation_offsets has 0 entries for 4 arcs; expected "
            "num_arcs + 1 = 5");
}

TEST(CoverageGraph, ValidateRejectsBrokenOffsets) {
  CoverageGraph g = SmallGraph();
  g.observation_offsets[0] = 1;
  EXPECT_EQ(ValidateError(g), "ctx: observation_offsets[0] = 1; expected 0");

  g = SmallGraph();
  g.observation_offsets[2] = 1;  // {0, 2, 1, 4, 6}
  EXPECT_EQ(ValidateError(g),
            "ctx: arc 1: observation_offsets[2] = 1 is less than "
            "observation_offsets[1] = 2; expected non-decreasing offsets");

  g = SmallGraph();
  g.observation_ids.push_back(5);  // one id that no arc owns
  EXPECT_EQ(ValidateError(g),
            "ctx: observation_offsets[4] = 6 but there are 7 "
            "observation_ids; expected them equal");

  g = SmallGraph();
  g.observation_ids.pop_back();
  EXPECT_EQ(ValidateError(g),
            "ctx: arc 3: observation_offsets[4] = 6 is beyond the 5 "
            "observation_ids");
}

TEST(CoverageGraph, ValidateRejectsBadTargetsUnobservableAndMetadata) {
  CoverageGraph g = SmallGraph();
  g.unobservable.push_back({6, Vec3(0, 0, 0), "x"});
  EXPECT_EQ(ValidateError(g),
            "ctx: unobservable[0]: node 6 is out of range [0, num_targets = "
            "6)");

  g = SmallGraph();
  g.SetMetadata("seed", "1");
  g.metadata.push_back({"seed", "2"});
  EXPECT_EQ(ValidateError(g),
            "ctx: metadata[1]: key 'seed' repeats metadata[0]; expected "
            "unique keys");
  g.metadata = {{"", "x"}};
  EXPECT_EQ(ValidateError(g), "ctx: metadata[0]: empty key; expected a name");

  CoverageGraph negative;
  negative.AddNode({});
  negative.num_targets = -3;
  EXPECT_EQ(ValidateError(negative),
            "ctx: num_targets = -3 is negative; expected >= 0");
}

TEST(CoverageGraph, ValidateNamesTheFirstBrokenInvariant) {
  CoverageGraph g = SmallGraph();
  g.arcs[3].cost = -1.0;
  g.arcs[1].head = 9;
  g.depot = 99;
  EXPECT_EQ(ValidateError(g),
            "ctx: arc 1: head 9 is out of range [0, num_nodes = 4)");
}

TEST(CoverageGraph, ValidateWithEmptyContextHasNoPrefix) {
  CoverageGraph g = SmallGraph();
  g.depot = 7;
  try {
    g.Validate("");
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "depot 7 is out of range [0, num_nodes = 4)");
  }
}

// --- files
// ------------------------------------------------------------------------

TEST_F(CoverageGraphFile, RoundTripPreservesEveryField) {
  for (uint64_t seed = 1; seed <= 8; ++seed) {
    const CoverageGraph g = RandomGraph(seed);
    const std::string path = Path("graph_" + std::to_string(seed) + ".cwg");
    SaveCoverageGraph(g, path);
    const CoverageGraph loaded = LoadCoverageGraph(path);
    SCOPED_TRACE("seed " + std::to_string(seed));
    ExpectIdentical(g, loaded);
    ASSERT_NE(loaded.FindMetadata("seed"), nullptr);
    EXPECT_EQ(*loaded.FindMetadata("seed"), std::to_string(seed));
  }
}

TEST_F(CoverageGraphFile, RoundTripOfTheSmallestValidGraph) {
  CoverageGraph g;
  g.AddNode({Vec3(1, 2, 3), 0.5});
  SaveCoverageGraph(g, Path("one.cwg"));
  ExpectIdentical(g, LoadCoverageGraph(Path("one.cwg")));
  // Header, five empty sections, depot, num_targets, checksum.
  EXPECT_EQ(fs::file_size(Path("one.cwg")),
            20u + (8 + 32) + 8 + (8 + 8) + 8 + 4 + 4 + 8 + 8 + 8);
}

TEST_F(CoverageGraphFile, RoundTripOfALargeGraph) {
  // Big enough that arrays bypass the writer's 1 MiB buffer.
  CoverageGraph g;
  g.num_targets = 100000;
  std::mt19937_64 rng(5);
  for (int i = 0; i < 5000; ++i) {
    g.AddNode({Vec3(static_cast<double>(rng() % 1000), i, 0.5 * i), 0.01 * i});
  }
  std::vector<int32_t> observed;
  for (int a = 0; a < 200000; ++a) {
    observed.clear();
    int32_t id = static_cast<int32_t>(rng() % 100);
    while (id < g.num_targets && observed.size() < 20) {
      observed.push_back(id);
      id += 1 + static_cast<int32_t>(rng() % 5000);
    }
    g.AddArc(static_cast<int32_t>(rng() % 5000),
             static_cast<int32_t>(rng() % 5000), 0.1, observed);
  }
  SaveCoverageGraph(g, Path("large.cwg"));
  ExpectIdentical(g, LoadCoverageGraph(Path("large.cwg")));
}

TEST_F(CoverageGraphFile, SavingTheSameGraphTwiceGivesIdenticalBytes) {
  for (uint64_t seed : {3u, 4u}) {
    const CoverageGraph g = RandomGraph(seed);
    const CoverageGraph copy = g;
    SaveCoverageGraph(g, Path("a.cwg"));
    SaveCoverageGraph(g, Path("b.cwg"));
    SaveCoverageGraph(copy, Path("c.cwg"));
    const std::string a = ReadBytes(Path("a.cwg"));
    EXPECT_FALSE(a.empty());
    EXPECT_EQ(a, ReadBytes(Path("b.cwg"))) << "seed " << seed;
    EXPECT_EQ(a, ReadBytes(Path("c.cwg"))) << "seed " << seed;
    // Load and save again: still the same bytes.
    SaveCoverageGraph(LoadCoverageGraph(Path("a.cwg")), Path("d.cwg"));
    EXPECT_EQ(a, ReadBytes(Path("d.cwg"))) << "seed " << seed;
  }
}

TEST_F(CoverageGraphFile, FileLayoutIsTheDocumentedOne) {
  // The test's own FNV-1a against the published test vectors.
  ASSERT_EQ(Fnv1a("", 0), 0xcbf29ce484222325ull);
  ASSERT_EQ(Fnv1a("a", 1), 0xaf63dc4c8601ec8cull);

  CoverageGraph g;
  g.num_targets = 3;
  g.AddNode({Vec3(1.5, -2, 3), 0.25});
  g.AddNode({Vec3(1.5, 2, 3), -0.5});
  g.AddArc(0, 1, 0.75, std::vector<int32_t>{0, 1});
  g.depot = 1;
  g.unobservable.push_back({2, Vec3(7, 8, 9), "occluded"});
  g.SetMetadata("seed", "7");
  SaveCoverageGraph(g, Path("layout.cwg"));
  const std::string b = ReadBytes(Path("layout.cwg"));

  ASSERT_EQ(b.size(), 249u);
  EXPECT_EQ(b.substr(0, 8), std::string("CWGRAPH\0", 8));
  EXPECT_EQ(GetLE<uint32_t>(b, 8), 1u);
  EXPECT_EQ(GetLE<uint64_t>(b, 12), 249u);
  EXPECT_EQ(GetLE<uint64_t>(b, 20), 2u);  // nodes
  EXPECT_EQ(GetLE<double>(b, 28), 1.5);   // node 0: x y z pitch
  EXPECT_EQ(GetLE<double>(b, 36), -2.0);
  EXPECT_EQ(GetLE<double>(b, 44), 3.0);
  EXPECT_EQ(GetLE<double>(b, 52), 0.25);
  EXPECT_EQ(GetLE<double>(b, 84), -0.5);   // node 1 pitch
  EXPECT_EQ(GetLE<uint64_t>(b, 92), 1u);   // arcs
  EXPECT_EQ(GetLE<int32_t>(b, 100), 0);    // tail
  EXPECT_EQ(GetLE<int32_t>(b, 104), 1);    // head
  EXPECT_EQ(GetLE<double>(b, 108), 4.0);   // cost
  EXPECT_EQ(GetLE<double>(b, 116), 0.75);  // yaw
  EXPECT_EQ(GetLE<uint64_t>(b, 124), 2u);  // offsets
  EXPECT_EQ(GetLE<int64_t>(b, 132), 0);
  EXPECT_EQ(GetLE<int64_t>(b, 140), 2);
  EXPECT_EQ(GetLE<uint64_t>(b, 148), 2u);  // ids
  EXPECT_EQ(GetLE<int32_t>(b, 156), 0);
  EXPECT_EQ(GetLE<int32_t>(b, 160), 1);
  EXPECT_EQ(GetLE<int32_t>(b, 164), 1);    // depot
  EXPECT_EQ(GetLE<int32_t>(b, 168), 3);    // num_targets
  EXPECT_EQ(GetLE<uint64_t>(b, 172), 1u);  // unobservable
  EXPECT_EQ(GetLE<int32_t>(b, 180), 2);
  EXPECT_EQ(GetLE<double>(b, 184), 7.0);
  EXPECT_EQ(GetLE<double>(b, 192), 8.0);
  EXPECT_EQ(GetLE<double>(b, 200), 9.0);
  EXPECT_EQ(GetLE<uint32_t>(b, 208), 8u);
  EXPECT_EQ(b.substr(212, 8), "occluded");
  EXPECT_EQ(GetLE<uint64_t>(b, 220), 1u);  // metadata
  EXPECT_EQ(GetLE<uint32_t>(b, 228), 4u);
  EXPECT_EQ(b.substr(232, 4), "seed");
  EXPECT_EQ(GetLE<uint32_t>(b, 236), 1u);
  EXPECT_EQ(b.substr(240, 1), "7");
  EXPECT_EQ(GetLE<uint64_t>(b, 241), Fnv1a(b, 241));

  const Layout l = LayoutOf(g);
  EXPECT_EQ(l.arcs_count, 92u);
  EXPECT_EQ(l.ids_count, 148u);
  EXPECT_EQ(l.depot, 164u);
}

TEST_F(CoverageGraphFile, TruncatedFileIsAnInputErrorNamingThePath) {
  const CoverageGraph g = RandomGraph(21, {5, 12, 20});
  const std::string full_path = Path("full.cwg");
  SaveCoverageGraph(g, full_path);
  const std::string bytes = ReadBytes(full_path);
  ASSERT_GT(bytes.size(), 300u);
  const std::string path = Path("cut.cwg");
  for (std::size_t cut = 0; cut < bytes.size(); ++cut) {
    WriteBytes(path, bytes.substr(0, cut));
    const std::string message = LoadError(path);
    ASSERT_NE(message.find(path), std::string::npos)
        << "cut at " << cut << ": " << message;
    if (cut > 0) {
      EXPECT_NE(message.find("truncated"), std::string::npos)
          << "cut at " << cut << ": " << message;
    }
  }
}

TEST_F(CoverageGraphFile, CorruptedByteIsDetected) {
  const CoverageGraph g = RandomGraph(22, {5, 12, 20});
  SaveCoverageGraph(g, Path("good.cwg"));
  const std::string bytes = ReadBytes(Path("good.cwg"));
  const std::string path = Path("bad.cwg");
  for (std::size_t offset = 0; offset < bytes.size(); ++offset) {
    for (unsigned char mask : {0x01, 0x80, 0xff}) {
      std::string bad = bytes;
      bad[offset] = static_cast<char>(bad[offset] ^ mask);
      WriteBytes(path, bad);
      const std::string message = LoadError(path);
      ASSERT_NE(message.find(path), std::string::npos)
          << "offset " << offset << " mask " << int{mask} << ": " << message;
      if (offset >= 20) {  // past the header: only the checksum can tell
        EXPECT_NE(message.find("checksum mismatch"), std::string::npos)
            << "offset " << offset << ": " << message;
      }
    }
  }
}

TEST_F(CoverageGraphFile, WrongMagicIsRejected) {
  const std::string path = Path("not_a_graph.cwg");
  WriteBytes(path, "ply\nformat ascii 1.0\nelement vertex 3\nend_header\n");
  std::string message = LoadError(path);
  EXPECT_NE(message.find(path), std::string::npos) << message;
  EXPECT_NE(message.find("not a coverwalk graph file"), std::string::npos)
      << message;

  WriteBytes(path, "");
  message = LoadError(path);
  EXPECT_NE(message.find("not a coverwalk graph file"), std::string::npos)
      << message;

  SaveCoverageGraph(SmallGraph(), path);
  std::string bytes = ReadBytes(path);
  bytes[7] = 'X';  // "CWGRAPHX"
  WriteBytes(path, bytes);
  message = LoadError(path);
  EXPECT_NE(message.find("not a coverwalk graph file"), std::string::npos)
      << message;
}

TEST_F(CoverageGraphFile, NewerVersionIsRejected) {
  const std::string path = Path("future.cwg");
  SaveCoverageGraph(SmallGraph(), path);
  std::string bytes = ReadBytes(path);
  PutLE<uint32_t>(&bytes, 8, 2);
  Reseal(&bytes);
  WriteBytes(path, bytes);
  std::string message = LoadError(path);
  EXPECT_NE(message.find(path), std::string::npos) << message;
  EXPECT_NE(message.find("version 2 is newer than this build reads (1)"),
            std::string::npos)
      << message;

  PutLE<uint32_t>(&bytes, 8, 0);
  Reseal(&bytes);
  WriteBytes(path, bytes);
  message = LoadError(path);
  EXPECT_NE(message.find("version 0 is not a valid version"), std::string::npos)
      << message;
}

TEST_F(CoverageGraphFile, MissingFileNamesThePath) {
  const std::string path = Path("does_not_exist.cwg");
  const std::string message = LoadError(path);
  EXPECT_NE(message.find(path), std::string::npos) << message;
  EXPECT_NE(message.find("no such file"), std::string::npos) << message;
}

TEST_F(CoverageGraphFile, DirectoryIsNotAGraphFile) {
  const std::string path = Path("a_directory.cwg");
  fs::create_directory(path);
  const std::string message = LoadError(path);
  EXPECT_NE(message.find(path), std::string::npos) << message;
  EXPECT_NE(message.find("not a regular file"), std::string::npos) << message;
}

TEST_F(CoverageGraphFile, TrailingBytesAreRejected) {
  const std::string path = Path("long.cwg");
  SaveCoverageGraph(SmallGraph(), path);
  WriteBytes(path, ReadBytes(path) + std::string(1, '\0'));
  const std::string message = LoadError(path);
  EXPECT_NE(message.find(path), std::string::npos) << message;
  EXPECT_NE(message.find("trailing bytes"), std::string::npos) << message;
}

// Files whose checksum is right but whose counts claim more than the file
// holds: rejected by the size checks, never by an allocation failure.
TEST_F(CoverageGraphFile,
       CountsThatDoNotFitTheFileAreRejectedBeforeAllocating) {
  const CoverageGraph g = SmallGraph();
  const std::string path = Path("huge.cwg");
  SaveCoverageGraph(g, path);
  const std::string good = ReadBytes(path);
  const Layout l = LayoutOf(g);
  const std::size_t reason_length = l.unobservable_count + 8 + 4 + 24;

  struct Case {
    std::size_t offset;
    uint64_t count;
    const char* section;
  };
  const std::vector<Case> cases = {
      {l.nodes_count, uint64_t{1} << 62, "nodes"},
      {l.nodes_count, std::numeric_limits<uint64_t>::max(), "nodes"},
      {l.arcs_count, uint64_t{1} << 59, "arcs"},
      {l.offsets_count, uint64_t{1} << 61, "observation offsets"},
      {l.ids_count, std::numeric_limits<uint64_t>::max() / 4 + 1,
       "observation ids"},
      {l.unobservable_count, uint64_t{1} << 40, "unobservable nodes"},
  };
  for (const Case& c : cases) {
    std::string bytes = good;
    PutLE<uint64_t>(&bytes, c.offset, c.count);
    Reseal(&bytes);
    WriteBytes(path, bytes);
    const std::string message = LoadError(path);
    EXPECT_NE(message.find(path), std::string::npos) << message;
    EXPECT_NE(message.find(std::string("truncated or corrupt: section '") +
                           c.section + "'"),
              std::string::npos)
        << message;
  }

  // A string length beyond the file.
  CoverageGraph with_reason = g;
  with_reason.unobservable.push_back({4, Vec3(1, 2, 3), "occluded"});
  SaveCoverageGraph(with_reason, path);
  std::string bytes = ReadBytes(path);
  ASSERT_EQ(GetLE<uint32_t>(bytes, reason_length), 8u);
  PutLE<uint32_t>(&bytes, reason_length, 0xffffffffu);
  Reseal(&bytes);
  WriteBytes(path, bytes);
  const std::string message = LoadError(path);
  EXPECT_NE(message.find("unobservable node reason declares 4294967295 bytes"),
            std::string::npos)
      << message;
}

TEST_F(CoverageGraphFile, LoadValidatesTheGraphItReads) {
  const CoverageGraph g = SmallGraph();
  const std::string path = Path("invalid.cwg");
  SaveCoverageGraph(g, path);
  const Layout l = LayoutOf(g);
  std::string bytes = ReadBytes(path);
  PutLE<int32_t>(&bytes, l.depot, 9);
  Reseal(&bytes);
  WriteBytes(path, bytes);
  EXPECT_EQ(LoadError(path), "coverage graph file '" + path +
                                 "': depot 9 is out of range [0, num_nodes "
                                 "= 4)");

  bytes = ReadBytes(path);
  PutLE<int32_t>(&bytes, l.depot, 0);
  PutLE<int32_t>(&bytes, l.num_targets, 5);  // arc 3 sees target 5
  Reseal(&bytes);
  WriteBytes(path, bytes);
  EXPECT_NE(LoadError(path).find("arc 3: observed id 5 (observation_ids[5]) "
                                 "is out of range [0, num_targets = 5)"),
            std::string::npos)
      << LoadError(path);
}

// Found by reviewing what `solve` does after the fuzz harness's load
// (tests/fuzz/; replayed from tests/data/regressions/coverage_graph_fuzzer/):
// num_targets alone sized the solver's per-target arrays. 20 million targets
// would fit in memory (memory_budget.h lets them through) but nothing backs
// them.
TEST_F(CoverageGraphFile, LoadBoundsNumTargetsByTheTargetIdsTheFileLists) {
  const CoverageGraph g = SmallGraph();  // 6 observation ids, 6 targets
  const std::string path = Path("targets.cwg");
  SaveCoverageGraph(g, path);
  const Layout l = LayoutOf(g);
  std::string bytes = ReadBytes(path);
  PutLE<int32_t>(&bytes, l.num_targets, 20000000);
  Reseal(&bytes);
  WriteBytes(path, bytes);
  EXPECT_EQ(LoadError(path),
            "coverage graph file '" + path +
                "': num_targets = 20000000 exceeds max(L, 1048576) = "
                "1048576 for the L = 6 target ids the file lists (observation "
                "ids and unobservable nodes; core/coverage_graph.h, "
                "kMaxUnlistedTargets)");
  PutLE<int32_t>(&bytes, l.num_targets, 1 << 20);  // the bound itself loads
  Reseal(&bytes);
  WriteBytes(path, bytes);
  EXPECT_EQ(LoadCoverageGraph(path).num_targets, 1 << 20);
}

TEST_F(CoverageGraphFile,
       LoadRejectsNonFiniteNegativeAndHugeCostsNamingTheArc) {
  const CoverageGraph g = SmallGraph();
  const std::string path = Path("costs.cwg");
  SaveCoverageGraph(g, path);
  const std::string saved = ReadBytes(path);
  const std::size_t arcs = LayoutOf(g).arcs_count + 8;  // first arc record
  const auto cost_at = [&](int arc) { return arcs + 24 * arc + 8; };
  struct Case {
    std::vector<std::pair<int, double>> costs;  // arc, patched cost
    std::string expected;  // after "coverage graph file '<path>': "
  };
  const std::vector<Case> cases = {
      {{{1, std::numeric_limits<double>::quiet_NaN()}},
       "arc 1: cost nan m; expected a finite cost >= 0"},
      {{{2, std::numeric_limits<double>::infinity()}},
       "arc 2: cost inf m; expected a finite cost >= 0"},
      {{{3, -1.0}}, "arc 3: cost -1 m; expected a finite cost >= 0"},
      {{{0, 1e308}, {3, 1e308}},
       "arc 0: cost 1e+308 m is above the maximum arc cost 1e+12 m; "
       "expected a cost in [0, 1e+12]"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.expected);
    std::string bytes = saved;
    for (const auto& [arc, cost] : c.costs) {
      PutLE<double>(&bytes, cost_at(arc), cost);
    }
    Reseal(&bytes);
    WriteBytes(path, bytes);
    EXPECT_EQ(LoadError(path),
              "coverage graph file '" + path + "': " + c.expected);
  }
  std::string bytes = saved;
  PutLE<double>(&bytes, cost_at(3), kMaxArcCost);  // at the maximum
  Reseal(&bytes);
  WriteBytes(path, bytes);
  EXPECT_EQ(LoadCoverageGraph(path).arcs[3].cost, kMaxArcCost);
}

TEST_F(CoverageGraphFile, SaveIsAtomic) {
  const std::string path = Path("graph.cwg");
  const CoverageGraph big = RandomGraph(31);
  const CoverageGraph small = SmallGraph();
  SaveCoverageGraph(big, path);
  const std::string big_bytes = ReadBytes(path);
  EXPECT_EQ(DirectoryEntries(), std::vector<std::string>{"graph.cwg"});

  // A reader that opened the old file keeps reading the old file whole.
  std::ifstream old_reader(path, std::ios::binary);
  ASSERT_TRUE(old_reader.good());

  SaveCoverageGraph(small, path);
  EXPECT_EQ(DirectoryEntries(), std::vector<std::string>{"graph.cwg"});
  SaveCoverageGraph(small, Path("reference.cwg"));
  const std::string small_bytes = ReadBytes(Path("reference.cwg"));
  ASSERT_LT(small_bytes.size(), big_bytes.size());
  EXPECT_EQ(ReadBytes(path), small_bytes);  // replaced whole, not overwritten
  ExpectIdentical(small, LoadCoverageGraph(path));

  const std::string old_contents(std::istreambuf_iterator<char>(old_reader),
                                 {});
  EXPECT_EQ(old_contents, big_bytes);
}

TEST_F(CoverageGraphFile, FailedSaveNamesThePathAndLeavesNoTemporaryFile) {
  // Into a directory that does not exist.
  const std::string missing = Path("no_such_dir/graph.cwg");
  std::string message = SaveError(SmallGraph(), missing);
  EXPECT_NE(message.find(missing), std::string::npos) << message;
  EXPECT_NE(message.find("cannot create"), std::string::npos) << message;

  // Over a directory: the temporary file is written, the rename fails.
  const std::string over_dir = Path("occupied.cwg");
  fs::create_directory(over_dir);
  WriteBytes(fs::path(over_dir) / "keep", "x");
  message = SaveError(SmallGraph(), over_dir);
  EXPECT_NE(message.find(over_dir), std::string::npos) << message;
  EXPECT_NE(message.find("cannot rename"), std::string::npos) << message;
  EXPECT_EQ(DirectoryEntries(), std::vector<std::string>{"occupied.cwg"});
  EXPECT_EQ(ReadBytes(fs::path(over_dir) / "keep"), "x");

  // An invalid graph is refused before anything is written.
  CoverageGraph invalid = SmallGraph();
  invalid.arcs[0].cost = -1.0;
  const std::string path = Path("invalid.cwg");
  message = SaveError(invalid, path);
  EXPECT_EQ(
      message.rfind("cannot save coverage graph '" + path + "': arc 0", 0), 0u)
      << message;
  EXPECT_FALSE(fs::exists(path));
  EXPECT_EQ(DirectoryEntries(), std::vector<std::string>{"occupied.cwg"});
}

}  // namespace
}  // namespace coverwalk
