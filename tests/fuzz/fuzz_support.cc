#include "tests/fuzz/fuzz_support.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <vector>

#include "solvers/postman_mip.h"
#include "solvers/postman_presolve.h"

namespace coverwalk::fuzz {

namespace {

// /dev/shm when there is one: on ext4, rewriting a file truncated to zero
// starts its writeback at close (auto_da_alloc), which made every input
// wait for the disk (a few ms per run) in /tmp.
std::filesystem::path Folder() {
  std::error_code ec;
  if (std::filesystem::is_directory("/dev/shm", ec)) return "/dev/shm";
  return std::filesystem::temp_directory_path();
}

}  // namespace

InputFile::InputFile(const std::string& name)
    : path_((Folder() /
             ("coverwalk_fuzz_" + std::to_string(::getpid()) + "_" + name))
                .string()) {}

InputFile::~InputFile() {
  std::error_code ignored;
  std::filesystem::remove(path_, ignored);
}

void InputFile::Write(const uint8_t* data, size_t size) const {
  std::ofstream out(path_, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data),
            static_cast<std::streamsize>(size));
  out.close();
  if (!out) Fail("cannot write the input file " + path_);
}

void InputFile::Write(const std::string& bytes) const {
  Write(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
}

void Fail(const std::string& what) {
  std::fprintf(stderr, "fuzz harness: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

void SolvePreparation(const CoverageGraph& graph) {
  (void)graph.CountObservedTargets();
  const PostmanPresolveResult presolve = PresolvePostman(graph);
  (void)presolve.FullReport();
  if (presolve.status == PostmanPresolveStatus::kReduced) {
    std::vector<int32_t> original_arc;
    (void)ReducedPostmanGraph(graph, presolve, &original_arc);
  }
}

}  // namespace coverwalk::fuzz
