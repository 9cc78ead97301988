#include "solvers/coverage_instance.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "core/errors.h"

namespace coverwalk {
namespace {

namespace fs = std::filesystem;

CoverageGraph Parse(const std::string &text) {
  std::istringstream in(text);
  return ParseCoverageInstance(in, "test.inst");
}

// The InputError message of parsing `text`, or "" if it parses.
std::string ParseError(const std::string &text) {
  try {
    Parse(text);
  } catch (const InputError &e) {
    return e.what();
  }
  return "";
}

std::string Write(const CoverageGraph &graph) {
  std::ostringstream out;
  WriteCoverageInstance(graph, out);
  return out.str();
}

uint64_t Bits(double value) { return std::bit_cast<uint64_t>(value); }

// A valid graph holding only what the format holds: positions (with -0,
// subnormals and wide magnitudes), given costs (zero, -0, subnormal, up to
// kMaxArcCost),
// yaw and pitch 0, empty and non-empty sets, self-loops and parallel arcs.
CoverageGraph RandomInstanceGraph(uint64_t seed) {
  std::mt19937_64 rng(seed);
  auto integer = [&](int lo, int hi) { // [lo, hi]
    return std::uniform_int_distribution<int>(lo, hi)(rng);
  };
  // An arc cost in [0, kMaxArcCost]: zero, -0, subnormal, the maximum and
  // wide magnitudes below it.
  auto cost = [&]() -> double {
    switch (integer(0, 9)) {
    case 0:
      return 0.0;
    case 1:
      return -0.0;
    case 2:
      return std::numeric_limits<double>::denorm_min() * integer(1, 1000);
    case 3:
      return kMaxArcCost / integer(1, 1000);
    default:
      return std::ldexp(std::uniform_real_distribution<double>(0.0, 1.0)(rng),
                        integer(-60, 39));
    }
  };
  auto real = [&]() -> double {
    switch (integer(0, 9)) {
    case 0:
      return 0.0;
    case 1:
      return -0.0;
    case 2:
      return std::numeric_limits<double>::denorm_min() * integer(1, 1000);
    case 3:
      return std::numeric_limits<double>::max() / integer(1, 1000);
    case 4:
      return std::bit_cast<double>((rng() & ~(uint64_t{0x7ff} << 52)) |
                                   (uint64_t{0x3ff} << 52));
    default: {
      const double mantissa =
          std::uniform_real_distribution<double>(-1.0, 1.0)(rng);
      return std::ldexp(mantissa, integer(-60, 60));
    }
    }
  };
  CoverageGraph graph;
  const int num_nodes = integer(1, 40);
  graph.num_targets = integer(0, 50);
  for (int i = 0; i < num_nodes; ++i) {
    Configuration q;
    q.position = Vec3(real(), real(), real());
    graph.nodes.push_back(q);
  }
  graph.depot = integer(0, num_nodes - 1);
  const int num_arcs = integer(0, 150);
  for (int a = 0; a < num_arcs; ++a) {
    GraphArc arc;
    arc.tail = integer(0, num_nodes - 1);
    arc.head = integer(0, num_nodes - 1);
    arc.cost = cost();
    graph.arcs.push_back(arc);
    for (int t = 0; t < graph.num_targets; ++t) {
      if (integer(0, 4) == 0)
        graph.observation_ids.push_back(t);
    }
    graph.observation_offsets.push_back(
        static_cast<int64_t>(graph.observation_ids.size()));
  }
  graph.SetMetadata("coords", "given");
  return graph;
}

void ExpectIdentical(const CoverageGraph &expected,
                     const CoverageGraph &actual) {
  ASSERT_EQ(actual.num_nodes(), expected.num_nodes());
  for (int32_t i = 0; i < expected.num_nodes(); ++i) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(Bits(actual.nodes[i].position[k]),
                Bits(expected.nodes[i].position[k]))
          << "node " << i << " coordinate " << k;
    }
    EXPECT_EQ(Bits(actual.nodes[i].pitch), Bits(expected.nodes[i].pitch));
  }
  ASSERT_EQ(actual.num_arcs(), expected.num_arcs());
  for (int32_t a = 0; a < expected.num_arcs(); ++a) {
    EXPECT_EQ(actual.arcs[a].tail, expected.arcs[a].tail) << "arc " << a;
    EXPECT_EQ(actual.arcs[a].head, expected.arcs[a].head) << "arc " << a;
    EXPECT_EQ(Bits(actual.arcs[a].cost), Bits(expected.arcs[a].cost))
        << "arc " << a << " cost " << expected.arcs[a].cost;
    EXPECT_EQ(Bits(actual.arcs[a].yaw), Bits(expected.arcs[a].yaw));
  }
  EXPECT_EQ(actual.observation_offsets, expected.observation_offsets);
  EXPECT_EQ(actual.observation_ids, expected.observation_ids);
  EXPECT_EQ(actual.depot, expected.depot);
  EXPECT_EQ(actual.num_targets, expected.num_targets);
  EXPECT_TRUE(actual.unobservable.empty());
  ASSERT_EQ(actual.metadata.size(), expected.metadata.size());
  for (std::size_t i = 0; i < expected.metadata.size(); ++i) {
    EXPECT_EQ(actual.metadata[i].key, expected.metadata[i].key);
    EXPECT_EQ(actual.metadata[i].value, expected.metadata[i].value);
  }
}

// A valid instance; malformed cases below change one line of it.
constexpr char kSmall[] = R"(coverwalk-instance 1
nodes 3
depot 0
targets 4
arcs 3
0 1 2.5 2 0 3
1 2 1 0
2 0 0.125 1 2
)";

// --- round trip --------------------------------------------------------------

TEST(CoverageInstance, RoundTripOfARandomGraphIsExact) {
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const CoverageGraph graph = RandomInstanceGraph(seed);
    graph.Validate("random graph");
    const std::string text = Write(graph);
    const CoverageGraph read = Parse(text);
    ExpectIdentical(graph, read);
    EXPECT_EQ(Write(read), text);
  }
}

TEST(CoverageInstance, RoundTripThroughAFileIsExactAndLeavesNoTemporary) {
  const fs::path dir = fs::temp_directory_path() /
                       ("coverage_instance_test." + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string path = (dir / "graph.inst").string();
  for (uint64_t seed = 100; seed < 105; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const CoverageGraph graph = RandomInstanceGraph(seed);
    WriteCoverageInstance(graph, path); // the second seed overwrites
    ExpectIdentical(graph, ReadCoverageInstance(path));
  }
  int files = 0;
  for ([[maybe_unused]] const auto &entry : fs::directory_iterator(dir)) {
    ++files;
  }
  EXPECT_EQ(files, 1);
  fs::remove_all(dir);
}

TEST(CoverageInstance, WriterDropsYawPitchUnobservableAndMetadata) {
  CoverageGraph graph;
  graph.num_targets = 2;
  graph.AddNode({Vec3(0, 0, 0), 0.5});
  graph.AddNode({Vec3(3, 4, 0), -0.5});
  const std::vector<int32_t> observed = {1};
  graph.AddArc(0, 1, 0.9, observed);
  graph.unobservable.push_back({0, Vec3(1, 1, 1), "always occluded"});
  graph.SetMetadata("seed", "7");
  const CoverageGraph read = Parse(Write(graph));
  ASSERT_EQ(read.num_arcs(), 1);
  EXPECT_EQ(read.arcs[0].cost, 5.0);
  EXPECT_EQ(read.arcs[0].yaw, 0.0);
  EXPECT_EQ(read.nodes[0].pitch, 0.0);
  EXPECT_EQ(read.nodes[1].position, Vec3(3, 4, 0));
  EXPECT_TRUE(read.unobservable.empty());
  ASSERT_EQ(read.metadata.size(), 1u);
  EXPECT_EQ(*read.FindMetadata("coords"), "given");
}

TEST(CoverageInstance, WritingAnInvalidGraphThrows) {
  CoverageGraph graph; // no nodes: depot 0 is out of range
  std::ostringstream out;
  EXPECT_THROW(WriteCoverageInstance(graph, out), InputError);
}

// --- reading -----------------------------------------------------------------

TEST(CoverageInstance, HandWrittenInstanceParsesToTheGivenArcsAndSets) {
  const CoverageGraph graph = Parse(kSmall);
  EXPECT_EQ(graph.num_nodes(), 3);
  EXPECT_EQ(graph.depot, 0);
  EXPECT_EQ(graph.num_targets, 4);
  ASSERT_EQ(graph.num_arcs(), 3);
  EXPECT_EQ(graph.arcs[0].tail, 0);
  EXPECT_EQ(graph.arcs[0].head, 1);
  EXPECT_EQ(graph.arcs[0].cost, 2.5);
  EXPECT_EQ(graph.arcs[1].tail, 1);
  EXPECT_EQ(graph.arcs[1].head, 2);
  EXPECT_EQ(graph.arcs[1].cost, 1.0);
  EXPECT_EQ(graph.arcs[2].tail, 2);
  EXPECT_EQ(graph.arcs[2].head, 0);
  EXPECT_EQ(graph.arcs[2].cost, 0.125);
  for (const GraphArc &arc : graph.arcs)
    EXPECT_EQ(arc.yaw, 0.0);
  EXPECT_EQ(graph.observation_offsets, (std::vector<int64_t>{0, 2, 2, 3}));
  EXPECT_EQ(graph.observation_ids, (std::vector<int32_t>{0, 3, 2}));
  EXPECT_EQ(graph.CountObservedTargets(), 3);
}

TEST(CoverageInstance, CostsAreTakenFromTheFileNotFromCoords) {
  const CoverageGraph graph = Parse(R"(coverwalk-instance 1
nodes 2
depot 1
targets 0
arcs 1
0 1 7 0
coords
0 0 0
3 4 0
)");
  EXPECT_EQ(graph.arcs[0].cost, 7.0);
  EXPECT_EQ(graph.depot, 1);
  EXPECT_EQ(graph.nodes[1].position, Vec3(3, 4, 0));
  ASSERT_NE(graph.FindMetadata("coords"), nullptr);
  EXPECT_EQ(*graph.FindMetadata("coords"), "given");
}

TEST(CoverageInstance, CommentsAndBlankLinesAreIgnored) {
  const CoverageGraph graph = Parse(R"(# an instance from elsewhere

   coverwalk-instance 1   # magic
nodes	3#tab-separated, comment without a space
  # header keys in another order
targets 4
depot 0

arcs 3 # three arcs
0 1 2.5 2 0 3   # first
# between arcs

1 2 1 0
2 0 0.125 1 2
# trailing comment
)");
  const CoverageGraph plain = Parse(kSmall);
  ExpectIdentical(plain, graph);
}

TEST(CoverageInstance, CrLfLineEndingsAreAccepted) {
  std::string text = kSmall;
  std::string crlf;
  for (const char c : text) {
    if (c == '\n')
      crlf += '\r';
    crlf += c;
  }
  ExpectIdentical(Parse(kSmall), Parse(crlf));
}

TEST(CoverageInstance, CoordsAbsentIsRecordedInMetadata) {
  const CoverageGraph graph = Parse(kSmall);
  ASSERT_NE(graph.FindMetadata("coords"), nullptr);
  EXPECT_EQ(*graph.FindMetadata("coords"), "absent");
  ASSERT_EQ(graph.num_nodes(), 3);
  for (const Configuration &q : graph.nodes) {
    EXPECT_EQ(q.position, Vec3::Zero());
    EXPECT_EQ(q.pitch, 0.0);
  }
}

TEST(CoverageInstance, GraphReadWithoutCoordsIsWrittenWithoutCoords) {
  const CoverageGraph graph = Parse(kSmall);
  const std::string text = Write(graph);
  EXPECT_EQ(text.find("coords"), std::string::npos);
  const CoverageGraph again = Parse(text);
  ASSERT_NE(again.FindMetadata("coords"), nullptr);
  EXPECT_EQ(*again.FindMetadata("coords"), "absent");
  EXPECT_EQ(again.arcs.size(), graph.arcs.size());
}

TEST(CoverageInstance, UnsortedTargetIdsAreSortedAndDeduplicated) {
  const CoverageGraph graph = Parse(R"(coverwalk-instance 1
nodes 2
depot 0
targets 10
arcs 2
0 1 1 6 9 3 3 0 9 5
1 0 1 3 4 4 4
)");
  EXPECT_EQ(graph.observation_offsets, (std::vector<int64_t>{0, 4, 5}));
  EXPECT_EQ(graph.observation_ids, (std::vector<int32_t>{0, 3, 5, 9, 4}));
}

TEST(CoverageInstance, ZeroCostArcsAreAllowed) {
  const CoverageGraph graph = Parse(R"(coverwalk-instance 1
nodes 2
depot 0
targets 1
arcs 3
0 1 0 1 0
1 0 0.0 0
1 1 -0 0
)");
  ASSERT_EQ(graph.num_arcs(), 3);
  for (const GraphArc &arc : graph.arcs)
    EXPECT_EQ(arc.cost, 0.0);
}

// An instance of one node and one self-loop per cost text; the header takes
// lines 1-5, so arc i (0-based) is on line 6 + i.
std::string SelfLoops(const std::vector<std::string> &costs) {
  std::string text =
      "coverwalk-instance 1\nnodes 1\ndepot 0\ntargets 0\narcs " +
      std::to_string(costs.size()) + "\n";
  for (const std::string &c : costs)
    text += "0 0 " + c + " 0\n";
  return text;
}

TEST(CoverageInstance, CostAtTheMaximumIsAccepted) {
  EXPECT_EQ(Parse(SelfLoops({"1e12"})).arcs[0].cost, kMaxArcCost);
  EXPECT_EQ(Parse(SelfLoops({"1000000000000"})).arcs[0].cost, kMaxArcCost);
}

TEST(CoverageInstance, CostsSummingExactlyToTheMaximumAreAccepted) {
  const CoverageGraph graph =
      Parse(SelfLoops(std::vector<std::string>(1000, "1e12")));
  double total = 0.0;
  for (const GraphArc &arc : graph.arcs)
    total += arc.cost;
  EXPECT_EQ(total, kMaxTotalArcCost);
}

TEST(CoverageInstance, ACostJustAboveTheMaximumNamesItsLineAndValue) {
  const std::string message = ParseError(SelfLoops({"1", "1000000000000.001"}));
  EXPECT_EQ(message, "test.inst, line 7: cost 1000000000000.001 is above the "
                     "maximum arc cost 1e+12, expected a cost in [0, 1e+12]");
}

TEST(CoverageInstance, SumAboveTheMaximumIsRefusedAtTheLineThatCrossesIt) {
  std::vector<std::string> costs(1000, "1e12");
  costs.push_back("0");
  costs.push_back("0.5");  // line 6 + 1001
  costs.push_back("1");
  EXPECT_EQ(ParseError(SelfLoops(costs)),
            "test.inst, line 1007: cost 0.5 brings the sum of the arc costs "
            "to 1000000000000000.5, above the maximum 1e+15, expected all arc "
            "costs to sum to at most 1e+15");
}

TEST(CoverageInstance, DepotWithoutArcsIsNotAParseError) {
  const CoverageGraph graph = Parse(R"(coverwalk-instance 1
nodes 3
depot 2
targets 1
arcs 1
0 1 1 1 0
)");
  EXPECT_EQ(graph.depot, 2);
}

// Found while writing the fuzz harness (tests/fuzz/; replayed from
// tests/data/regressions/coverage_instance_fuzzer/): the count alone used to
// size the node array, 64 GiB for a 63-byte file declaring 2^31 - 1 nodes
// (which the memory check, memory_budget.h, now refuses first). 20 million
// nodes fit in memory (~2.5 GiB) and are still refused: nothing backs them.
TEST(CoverageInstance,
     WithoutCoordsTheNodeCountIsBoundedBeforeAnythingIsAllocated) {
  const std::string huge = R"(coverwalk-instance 1
nodes 20000000
depot 0
targets 0
arcs 0
)";
  EXPECT_EQ(ParseError(huge),
            "test.inst, line 2: nodes 20000000: without a coords section "
            "an instance declares at most max(2M + 1, 1048576) = 1048576 "
            "nodes for its M = 0 arcs (more could only be isolated nodes); "
            "give a coords section (one 'x y z' line per node) for more");
  const auto without_coords = [](int64_t nodes, int64_t arcs) {
    std::string text = "coverwalk-instance 1\nnodes " + std::to_string(nodes) +
                       "\ndepot 0\ntargets 0\narcs " + std::to_string(arcs) +
                       "\n";
    for (int64_t a = 0; a < arcs; ++a)
      text += "0 0 1 0\n";
    return text;
  };
  // The bound is max(2M + 1, 2^20): reached exactly, it parses.
  EXPECT_EQ(Parse(without_coords(1 << 20, 0)).num_nodes(), 1 << 20);
  EXPECT_NE(ParseError(without_coords((1 << 20) + 1, 0)), "");
  EXPECT_EQ(Parse(without_coords((1 << 20) + 7, 3 + (1 << 19))).num_nodes(),
            (1 << 20) + 7);
  // With coords every node has its line, so any count the lines back is read.
  EXPECT_EQ(Parse(R"(coverwalk-instance 1
nodes 2
depot 0
targets 0
arcs 0
coords
0 0 0
1 1 1
)")
                .num_nodes(),
            2);
}

// Found by reviewing what `solve` does after the fuzz harness's parse
// (tests/fuzz/; replayed from
// tests/data/regressions/coverage_instance_fuzzer/): the count alone sized the
// solver's per-target arrays, tens of GiB.
TEST(CoverageInstance, TheTargetCountIsBoundedByTheTargetIdsTheArcsList) {
  const std::string huge = R"(coverwalk-instance 1
nodes 2
depot 0
targets 20000000
arcs 2
0 1 1 2 0 7
1 0 1 1 7
)";
  EXPECT_EQ(ParseError(huge),
            "test.inst, line 4: targets 20000000: an instance declares at "
            "most max(L, 1048576) = 1048576 targets for the L = 3 target ids "
            "its arcs list (more could only be targets that no arc "
            "observes)");
  std::string at_the_bound = huge;
  at_the_bound.replace(at_the_bound.find("20000000"), 8, "1048576");
  EXPECT_EQ(Parse(at_the_bound).num_targets, 1 << 20);
}

TEST(CoverageInstance, MissingFileIsAnErrorNamingIt) {
  try {
    ReadCoverageInstance("/nonexistent/dir/x.inst");
    FAIL() << "no error";
  } catch (const InputError &e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/x.inst"),
              std::string::npos)
        << e.what();
  }
}

// --- malformed input
// -----------------------------------------------------------

struct MalformedCase {
  const char *name;
  std::string text;
  int line;            // expected "line <line>" in the message
  const char *excerpt; // further text the message must contain
};

void PrintTo(const MalformedCase &c, std::ostream *os) { *os << c.name; }

class MalformedInstance : public testing::TestWithParam<MalformedCase> {};

TEST_P(MalformedInstance, ErrorNamesSourceLineAndExpectation) {
  const MalformedCase &c = GetParam();
  const std::string message = ParseError(c.text);
  ASSERT_FALSE(message.empty()) << "parsed without error";
  EXPECT_NE(message.find("test.inst"), std::string::npos) << message;
  // "line 8:" or, at the end of the input, "line 8 (end of file):".
  const std::string line = "line " + std::to_string(c.line);
  EXPECT_TRUE(message.find(line + ":") != std::string::npos ||
              message.find(line + " (end of file):") != std::string::npos)
      << "expected '" << line << "' in: " << message;
  EXPECT_NE(message.find(c.excerpt), std::string::npos) << message;
}

// Lines of kSmall: 1 magic, 2 nodes, 3 depot, 4 targets, 5 arcs, 6-8 arcs.
std::string Header(const std::string &nodes = "nodes 3",
                   const std::string &depot = "depot 0",
                   const std::string &targets = "targets 4",
                   const std::string &arcs = "arcs 3") {
  return "coverwalk-instance 1\n" + nodes + "\n" + depot + "\n" + targets +
         "\n" + arcs + "\n";
}
const std::string kArcs = "0 1 2.5 2 0 3\n1 2 1 0\n2 0 0.125 1 2\n";

INSTANTIATE_TEST_SUITE_P(
    CoverageInstance, MalformedInstance,
    testing::Values(
        MalformedCase{"EmptyInput", "# nothing\n\n", 2,
                      "expected 'coverwalk-instance 1'"},
        MalformedCase{"WrongMagic", "\ncoverwalk-graph 1\n" + kArcs, 2,
                      "expected 'coverwalk-instance 1'"},
        MalformedCase{"WrongVersion", "coverwalk-instance 2\nnodes 3\n", 1,
                      "unsupported version '2'"},
        MalformedCase{"MagicWithoutVersion", "coverwalk-instance\n", 1,
                      "expected 'coverwalk-instance 1'"},
        MalformedCase{"NodesZero", Header("nodes 0") + kArcs, 2,
                      "at least one node"},
        MalformedCase{"NegativeCount",
                      Header("nodes 3", "depot 0", "targets -4") + kArcs, 4,
                      "target count -4 out of range"},
        MalformedCase{"NonIntegerCount", Header("nodes 3.0") + kArcs, 2,
                      "expected an integer node count, found '3.0'"},
        MalformedCase{"CountWithoutValue", Header("nodes") + kArcs, 2,
                      "expected 'nodes <value>'"},
        MalformedCase{"CountTooLarge", Header("nodes 2147483648") + kArcs, 2,
                      "out of range [0, 2147483647]"},
        MalformedCase{"DuplicatedKey",
                      "coverwalk-instance 1\nnodes 3\ndepot 0\nnodes 3\n", 4,
                      "duplicated header key 'nodes'"},
        MalformedCase{"MissingKey",
                      "coverwalk-instance 1\nnodes 3\ndepot 0\narcs 3\n" +
                          kArcs,
                      4, "missing header key 'targets'"},
        MalformedCase{"MissingArcsKey",
                      "coverwalk-instance 1\nnodes 3\ndepot 0\ntargets 4\n", 4,
                      "missing header key 'arcs <M>'"},
        MalformedCase{"UnknownKey", "coverwalk-instance 1\nnodes 3\nedges 3\n",
                      3, "expected a header key"},
        MalformedCase{"DepotOutOfRange", Header("nodes 3", "depot 3") + kArcs,
                      3, "depot 3 out of range [0, 3)"},
        MalformedCase{"DepotBeforeNodesOutOfRange",
                      "coverwalk-instance 1\ndepot 5\nnodes 3\ntargets 4\n"
                      "arcs 3\n" +
                          kArcs,
                      2, "depot 5 out of range [0, 3)"},
        MalformedCase{"ArcLineTooShort",
                      Header() + "0 1 2.5\n1 2 1 0\n2 0 0.125 1 2\n", 6,
                      "expected '<tail> <head> <cost> <n> <target ids...>'"},
        MalformedCase{"ArcLineTooFewIds",
                      Header() + "0 1 2.5 3 0 3\n1 2 1 0\n2 0 0.125 1 2\n", 6,
                      "declares n = 3 target ids but has 2"},
        MalformedCase{"ArcLineTooManyIds",
                      Header() + "0 1 2.5 2 0 3\n1 2 1 0 1\n2 0 0.125 1 2\n", 7,
                      "declares n = 0 target ids but has 1"},
        MalformedCase{"TargetOutOfRange",
                      Header() + "0 1 2.5 2 0 3\n1 2 1 1 4\n2 0 0.125 1 2\n", 7,
                      "target 4 out of range [0, 4)"},
        MalformedCase{"NegativeTarget",
                      Header() + "0 1 2.5 2 0 -1\n1 2 1 0\n2 0 0.125 1 2\n", 6,
                      "target -1 out of range [0, 4)"},
        MalformedCase{"HeadOutOfRange",
                      Header() + "0 1 2.5 2 0 3\n1 3 1 0\n2 0 0.125 1 2\n", 7,
                      "head 3 out of range [0, 3)"},
        MalformedCase{"TailNotAnInteger",
                      Header() + "0 1 2.5 2 0 3\n1 2 1 0\nx 0 0.125 1 2\n", 8,
                      "expected an integer tail, found 'x'"},
        MalformedCase{"NegativeCost",
                      Header() + "0 1 -2.5 2 0 3\n1 2 1 0\n2 0 0.125 1 2\n", 6,
                      "negative costs are not allowed"},
        MalformedCase{"InfiniteCost",
                      Header() + "0 1 inf 2 0 3\n1 2 1 0\n2 0 0.125 1 2\n", 6,
                      "cost 'inf' is not finite"},
        MalformedCase{"NanCost",
                      Header() + "0 1 nan 2 0 3\n1 2 1 0\n2 0 0.125 1 2\n", 6,
                      "cost 'nan' is not finite"},
        MalformedCase{"OverflowingCost",
                      Header() + "0 1 1e400 2 0 3\n1 2 1 0\n2 0 0.125 1 2\n", 6,
                      "outside the range of a double"},
        MalformedCase{"UnderflowingCost",
                      Header() + "0 1 1e-400 2 0 3\n1 2 1 0\n2 0 0.125 1 2\n",
                      6, "outside the range of a double"},
        MalformedCase{"NegativeDepot", Header("nodes 3", "depot -1") + kArcs, 3,
                      "depot -1 out of range [0, 3)"},
        MalformedCase{"NonIntegerDepot", Header("nodes 3", "depot one") + kArcs,
                      3, "expected an integer depot, found 'one'"},
        MalformedCase{"MinusOneCost",
                      Header() + "0 1 2.5 2 0 3\n1 2 -1 0\n2 0 0.125 1 2\n", 7,
                      "cost -1: negative costs are not allowed"},
        MalformedCase{"TwoCostsOf1e308",
                      Header() + "0 1 2.5 2 0 3\n1 2 1e308 0\n2 0 1e308 1 2\n",
                      7, "cost 1e308 is above the maximum arc cost 1e+12"},
        MalformedCase{"NegativeInfiniteCost",
                      Header() + "0 1 2.5 2 0 3\n1 2 1 0\n2 0 -inf 1 2\n", 8,
                      "cost '-inf' is not finite"},
        MalformedCase{"CostNotANumber",
                      Header() + "0 1 2.5m 2 0 3\n1 2 1 0\n2 0 0.125 1 2\n", 6,
                      "expected a number for cost, found '2.5m'"},
        MalformedCase{"FewerArcLinesThanDeclared",
                      Header() + "0 1 2.5 2 0 3\n1 2 1 0\n\n", 8,
                      "expected 3 arc lines, found 2"},
        MalformedCase{"CoordsBeforeAllArcs",
                      Header() + "0 1 2.5 2 0 3\ncoords\n0 0 0\n", 7,
                      "expected 3 arc lines, found 1 before 'coords'"},
        MalformedCase{"TrailingGarbage", Header() + kArcs + "3 0 1 0\n", 9,
                      "expected 'coords' or end of file"},
        MalformedCase{"CoordsWithExtraToken", Header() + kArcs + "coords 3\n",
                      9, "expected 'coords' alone on its line"},
        MalformedCase{"TooFewCoords",
                      Header() + kArcs + "coords\n0 0 0\n1 1 1\n", 11,
                      "coords section ends after 2 of the expected 3 lines"},
        MalformedCase{"TooManyCoords",
                      Header() + kArcs + "coords\n0 0 0\n1 1 1\n2 2 2\n3 3 3\n",
                      13, "expected end of file"},
        MalformedCase{"CoordsLineWithTwoNumbers",
                      Header() + kArcs + "coords\n0 0 0\n1 1\n2 2 2\n", 11,
                      "expected 'x y z'"},
        MalformedCase{"NonFiniteCoord",
                      Header() + kArcs + "coords\n0 0 0\n1 nan 1\n2 2 2\n", 11,
                      "y 'nan' is not finite"}),
    [](const testing::TestParamInfo<MalformedCase> &info) {
      return std::string(info.param.name);
    });

} // namespace
} // namespace coverwalk
