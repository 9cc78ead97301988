// `.cwg` coverage graphs (core/coverage_graph.h) as `verify --graph` and
// `solve graph.cwg` read them: LoadCoverageGraph on the file, then what
// solve does with the graph before any LP (SolvePreparation).
//
// The format ends in a size field and a checksum, so almost every mutation
// is refused at the envelope. Each input is therefore loaded twice: as
// given (the envelope checks), and with the header's size field and the
// trailing FNV-1a checksum recomputed (the section reader and Validate see
// the mutated body). A graph that loads must save and load back to the same
// bytes (the format's "same graph, same bytes").
#include <fstream>
#include <iterator>
#include <string>

#include "core/coverage_graph.h"
#include "core/errors.h"
#include "tests/fuzz/fuzz_support.h"

namespace {

constexpr size_t kHeaderBytes = 8 + 4 + 8;  // magic, version, size
constexpr size_t kChecksumBytes = 8;

// `bytes` with the size field and the checksum made consistent (for inputs
// long enough to hold both).
std::string WithEnvelopeFixed(std::string bytes) {
  if (bytes.size() < kHeaderBytes + kChecksumBytes) return bytes;
  const uint64_t size = bytes.size();
  for (int i = 0; i < 8; ++i) {
    bytes[12 + i] = static_cast<char>((size >> (8 * i)) & 0xff);
  }
  uint64_t hash = 14695981039346656037ull;  // FNV-1a 64, as the writer
  const size_t body = bytes.size() - kChecksumBytes;
  for (size_t i = 0; i < body; ++i) {
    hash ^= static_cast<unsigned char>(bytes[i]);
    hash *= 1099511628211ull;
  }
  for (int i = 0; i < 8; ++i) {
    bytes[body + i] = static_cast<char>((hash >> (8 * i)) & 0xff);
  }
  return bytes;
}

std::string FileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)),
                     std::istreambuf_iterator<char>());
}

void LoadAndRoundTrip(const coverwalk::fuzz::InputFile& file,
                      const coverwalk::fuzz::InputFile& saved,
                      const std::string& bytes) {
  using namespace coverwalk;
  file.Write(bytes);
  CoverageGraph graph;
  try {
    graph = LoadCoverageGraph(file.path());
  } catch (const InputError&) {
    return;
  }
  // Accepted, so valid: saving must work (an InputError from here on is a
  // finding) and give back the very bytes that were loaded.
  SaveCoverageGraph(graph, saved.path());
  if (FileBytes(saved.path()) != bytes) {
    fuzz::Fail("coverage graph load -> save did not reproduce the file");
  }
  fuzz::SolvePreparation(graph);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const coverwalk::fuzz::InputFile file("graph.cwg");
  static const coverwalk::fuzz::InputFile saved("saved.cwg");
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  LoadAndRoundTrip(file, saved, bytes);
  const std::string fixed = WithEnvelopeFixed(bytes);
  if (fixed != bytes) LoadAndRoundTrip(file, saved, fixed);
  return 0;
}
