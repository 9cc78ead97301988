// What the libFuzzer harnesses of tests/fuzz share.
//
// A harness (`<reader>_fuzzer.cc`) defines LLVMFuzzerTestOneInput and feeds
// the bytes to the reader the command line uses, through the same entry
// point. Input the project rejects with coverwalk::InputError (what
// coverwalk_main.cc reports as bad input, exit code 2) is the expected
// outcome and ends the run normally; anything else is a finding: another
// exception (the CLI's "unexpected failure", exit 1), a crash, a sanitizer
// report, a CW_CHECK abort, a hang, a huge allocation, or a harness oracle
// (fuzz::Fail) saying that what was read does not read back the same.
//
// With COVERWALK_FUZZ=ON the harnesses link libFuzzer's main; otherwise
// replay_main.cc's main runs them on files (the replay tests).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "core/coverage_graph.h"

namespace coverwalk::fuzz {

// A file the harness writes each input to, for readers that take a path.
// One per process and name: /dev/shm/coverwalk_fuzz_<pid>_<name> (the
// system temp folder where there is no /dev/shm; libFuzzer
// runs one input at a time in a process; -fork and -jobs workers are
// processes of their own). Removed on destruction.
class InputFile {
 public:
  explicit InputFile(const std::string& name);
  ~InputFile();
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;

  const std::string& path() const { return path_; }
  // Replaces the file's contents with the `size` bytes at `data`; aborts
  // when the file cannot be written (not a finding of the reader).
  void Write(const uint8_t* data, size_t size) const;
  void Write(const std::string& bytes) const;

 private:
  std::string path_;
};

// A harness oracle failed: prints "fuzz harness: <what>" and aborts, which
// libFuzzer records as a crash.
[[noreturn]] void Fail(const std::string& what);

// What `coverwalk solve` does with a graph it has read before any LP: the
// observed-target count of its summary, the presolve with solve's default
// options and the reduced graph. Sizes that the file declares without
// backing them (target counts, node counts) show here as huge allocations.
void SolvePreparation(const CoverageGraph& graph);

}  // namespace coverwalk::fuzz
