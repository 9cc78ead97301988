// Inputs that would need more memory than the process may use are refused
// before anything large is allocated, with the count and the estimate, run
// under `ulimit -v` as a user with a limit would: a coverage instance that
// declares a billion nodes, a graph file that declares a billion targets,
// and a spacing that would put ~10^8 structure nodes on the sphere.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/coverage_graph.h"
#include "tests/experiments/cli_support.h"
#include "tests/test_support.h"

namespace {

using coverwalk::test::Contains;
using coverwalk::test::Coverwalk;
using coverwalk::test::Describe;
using coverwalk::test::RunResult;
using coverwalk::test::ShellQuote;
using coverwalk::test::SourcePath;
using coverwalk::test::TempDir;

// AddressSanitizer reserves terabytes of shadow address space when a
// process starts, which `ulimit -v` forbids (the process aborts before
// main), so the sanitize preset skips these; the normal suite runs them.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kUnderAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kUnderAddressSanitizer = true;
#else
constexpr bool kUnderAddressSanitizer = false;
#endif
#else
constexpr bool kUnderAddressSanitizer = false;
#endif

class ResourceBounds : public ::testing::Test {
 protected:
  void SetUp() override {
    if (kUnderAddressSanitizer) {
      GTEST_SKIP() << "ulimit -v cannot hold AddressSanitizer's shadow memory";
    }
  }
};

// `coverwalk <args>` with 4 GiB of address space.
RunResult UnderUlimit(const std::string& args) {
  return Coverwalk(args, "ulimit -v 4194304 &&");
}

TEST_F(ResourceBounds, InstanceDeclaringABillionNodesIsRefusedByItsEstimate) {
  TempDir tmp;
  const std::string path = tmp.Write(
      "huge.txt",
      "coverwalk-instance 1\nnodes 1000000000\ndepot 0\ntargets 1\narcs 0\n");
  const RunResult run = UnderUlimit("solve " + ShellQuote(path) + " --out " +
                                    ShellQuote(tmp.File("out")));
  EXPECT_EQ(run.exit_code, 2) << Describe(run);
  EXPECT_TRUE(Contains(run.err, "huge.txt")) << run.err;
  EXPECT_TRUE(Contains(run.err, "1000000000 nodes (~119.2 GiB)")) << run.err;
  EXPECT_TRUE(Contains(run.err, "the address-space limit (ulimit -v)"))
      << run.err;
}

TEST_F(ResourceBounds, SpacingThatWouldPlaceTooManyNodesIsRefused) {
  TempDir tmp;
  // The 5 m sphere at 2 mm: about 9 * 10^7 nodes.
  const RunResult run = UnderUlimit(
      "plan " + SourcePath("configs/sphere.yaml") + " --out " +
      ShellQuote(tmp.File("out")) + " --set structure.spacing=0.002 --quiet");
  EXPECT_EQ(run.exit_code, 2) << Describe(run);
  EXPECT_TRUE(Contains(run.err, "spacing = 0.002 m")) << run.err;
  EXPECT_TRUE(Contains(run.err, "structure nodes (~")) << run.err;
  EXPECT_TRUE(Contains(run.err, "ulimit -v")) << run.err;
  // Refused before the output folder exists.
  EXPECT_FALSE(std::filesystem::exists(tmp.File("out")));
}

TEST_F(ResourceBounds, InstanceDeclaringABillionTargetsIsRefused) {
  TempDir tmp;
  const std::string path = tmp.Write(
      "targets.txt",
      "coverwalk-instance 1\nnodes 2\ndepot 0\ntargets 1000000000\narcs 0\n");
  const RunResult run = UnderUlimit("solve " + ShellQuote(path) + " --out " +
                                    ShellQuote(tmp.File("out")));
  EXPECT_EQ(run.exit_code, 2) << Describe(run);
  EXPECT_TRUE(Contains(run.err, "1000000000 targets (~59.6 GiB)")) << run.err;
}

TEST_F(ResourceBounds, GraphFileDeclaringABillionTargetsIsRefused) {
  // A valid .cwg of two nodes and one arc whose num_targets is 10^9 (its
  // arrays are small: the targets' arrays would come later, in the solver).
  TempDir tmp;
  coverwalk::CoverageGraph graph;
  graph.nodes.resize(2);
  graph.nodes[1].position = coverwalk::Vec3(1, 0, 0);
  graph.num_targets = 1000000000;
  graph.depot = 0;
  graph.AddArc(0, 1, 0.0, {});
  graph.AddArc(1, 0, 0.0, {});
  const std::string path = tmp.File("targets.cwg");
  coverwalk::SaveCoverageGraph(graph, path);
  const RunResult run = UnderUlimit("solve " + ShellQuote(path) + " --out " +
                                    ShellQuote(tmp.File("out")));
  EXPECT_EQ(run.exit_code, 2) << Describe(run);
  EXPECT_TRUE(Contains(run.err, "targets.cwg")) << run.err;
  EXPECT_TRUE(Contains(run.err, "1000000000 targets (~59.6 GiB)")) << run.err;
}

}  // namespace
