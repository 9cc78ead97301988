// Facts about the sanitizer suppressions in tests/sanitizers/: each entry
// says why its report is not ours, and a test here shows the report coming
// from the dependency with no coverwalk code involved.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "tests/test_support.h"

namespace coverwalk {
namespace {

namespace fs = std::filesystem;

const fs::path kSanitizersDir =
    fs::path(COVERWALK_SOURCE_DIR) / "tests" / "sanitizers";

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

struct CommandResult {
  int status = -1;  // as from waitpid
  std::string output;  // stdout and stderr
};

// Runs `command` through the shell with stderr joined to stdout (used only
// by the AddressSanitizer build's tests).
[[maybe_unused]] CommandResult RunCommand(const std::string& command) {
  CommandResult run;
  std::FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return run;
  char buffer[4096];
  size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) {
    run.output.append(buffer, n);
  }
  run.status = pclose(pipe);
  return run;
}

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(SanitizerSuppressions, EveryEntryFollowsACommentNamingATestHere) {
  const std::string tests = ReadFile(kSanitizersDir / "sanitizer_suppressions_test.cc");
  int entries = 0;
  for (const auto& file : fs::directory_iterator(kSanitizersDir)) {
    if (file.path().extension() != ".supp") continue;
    std::istringstream lines(ReadFile(file.path()));
    std::string line;
    std::string comment;  // the comment block just above the current line
    int number = 0;
    while (std::getline(lines, line)) {
      ++number;
      if (line.rfind("#", 0) == 0) {
        comment += line + "\n";
        continue;
      }
      if (line.empty()) {
        comment.clear();
        continue;
      }
      ++entries;
      const std::string where =
          file.path().filename().string() + ":" + std::to_string(number);
      EXPECT_FALSE(Contains(line, "coverwalk")) << where << ": " << line;
      const size_t at = comment.find("Test: ");
      ASSERT_NE(at, std::string::npos)
          << where << ": no comment naming its test above " << line;
      // "Test: Suite.Name." -> TEST(Suite, Name) in this file.
      std::string name = comment.substr(at + 6);
      name = name.substr(0, name.find_first_of(" \n"));
      if (!name.empty() && name.back() == '.') name.pop_back();
      const size_t dot = name.find('.');
      ASSERT_NE(dot, std::string::npos) << where << ": " << name;
      EXPECT_TRUE(Contains(tests, "TEST(" + name.substr(0, dot) + ", " +
                                      name.substr(dot + 1) + ")"))
          << where << ": names " << name << ", which is not a test here";
    }
  }
  EXPECT_GT(entries, 0);
}

// lsan.supp, leak:libassimp.so.
TEST(AssimpStlImporter, LeaksTheMeshAndNodeOfATruncatedAsciiSolid) {
#if !defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "needs the sanitize preset's AddressSanitizer build";
#else
  test::TempDir dir("coverwalk_assimp_leak");
  // mesh_loader_test's truncated_ascii.stl: a facet with one vertex.
  const std::string mesh = dir.Write(
      "truncated_ascii.stl",
      "solid t\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n");
  const std::string probe =
      std::string(ASSIMP_STL_LEAK_PROBE) + " '" + mesh + "'";

  // No suppressions, full stacks through assimp (built without frame
  // pointers): the leaked blocks are assimp's, allocated under
  // Importer::ReadFile.
  const CommandResult bare = RunCommand(
      "ASAN_OPTIONS=detect_leaks=1:fast_unwind_on_malloc=0:abort_on_error=0 "
      "LSAN_OPTIONS= " + probe);
  EXPECT_TRUE(Contains(bare.output, "STL: Invalid number of vertices"))
      << bare.output;
  EXPECT_TRUE(Contains(bare.output, "ERROR: LeakSanitizer: detected memory leaks"))
      << bare.output;
  EXPECT_TRUE(Contains(bare.output, "Direct leak of 1320 byte(s)"))  // aiMesh
      << bare.output;
  EXPECT_TRUE(Contains(bare.output, "Direct leak of 1144 byte(s)"))  // aiNode
      << bare.output;
  EXPECT_TRUE(Contains(bare.output, "in Assimp::BaseImporter::ReadFile"))
      << bare.output;
  EXPECT_TRUE(Contains(bare.output, "libassimp.so")) << bare.output;
  EXPECT_NE(bare.status, 0) << bare.output;

  // With the suite's options and lsan.supp: nothing is reported, and the
  // entry is what matched.
  const CommandResult suppressed = RunCommand(
      "ASAN_OPTIONS=detect_leaks=1:abort_on_error=0 LSAN_OPTIONS=suppressions='" +
      (kSanitizersDir / "lsan.supp").string() + "' " + probe);
  EXPECT_EQ(suppressed.status, 0) << suppressed.output;
  EXPECT_FALSE(Contains(suppressed.output, "detected memory leaks"))
      << suppressed.output;
  EXPECT_TRUE(Contains(suppressed.output, "Suppressions used:"))
      << suppressed.output;
  EXPECT_TRUE(Contains(suppressed.output, " libassimp.so")) << suppressed.output;
#endif
}

// tsan.supp, race:libembree3.so.
TEST(EmbreeSceneCommit, RacesOnItsOwnBlocksBetweenTbbWorkersAndTheCaller) {
#if !defined(__SANITIZE_THREAD__)
  GTEST_SKIP() << "needs the tsan preset's ThreadSanitizer build";
#else
  const std::string probe = EMBREE_COMMIT_RACE_PROBE;
  // No suppressions: a race on a block between a thread that TBB started
  // (allocation) and the main thread (free), with Embree frames on both
  // sides and none of coverwalk's.
  const CommandResult bare =
      RunCommand("TSAN_OPTIONS=halt_on_error=1 " + probe);
  EXPECT_TRUE(Contains(bare.output, "WARNING: ThreadSanitizer: data race"))
      << bare.output;
  EXPECT_TRUE(Contains(bare.output, "by main thread")) << bare.output;
  EXPECT_TRUE(Contains(bare.output, "libtbb.so")) << bare.output;
  EXPECT_TRUE(Contains(bare.output, "SUMMARY: ThreadSanitizer: data race"))
      << bare.output;
  EXPECT_TRUE(Contains(bare.output, "libembree3.so")) << bare.output;
  EXPECT_FALSE(Contains(bare.output, "coverwalk::")) << bare.output;
  EXPECT_NE(bare.status, 0) << bare.output;

  // With tsan.supp: no report, the probe succeeds, and the entry is what
  // matched.
  const CommandResult suppressed = RunCommand(
      "TSAN_OPTIONS='halt_on_error=1:print_suppressions=1:suppressions=" +
      (kSanitizersDir / "tsan.supp").string() + "' " + probe);
  EXPECT_EQ(suppressed.status, 0) << suppressed.output;
  EXPECT_TRUE(Contains(suppressed.output, "embree: committed"))
      << suppressed.output;
  EXPECT_FALSE(Contains(suppressed.output, "WARNING: ThreadSanitizer"))
      << suppressed.output;
  EXPECT_TRUE(Contains(suppressed.output, "race:libembree3.so"))
      << suppressed.output;
#endif
}

}  // namespace
}  // namespace coverwalk
