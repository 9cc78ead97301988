// CoverageGraph: construction, validation and the "cwg" file format.
//
// File format "cwg", version 1. Every number is little-endian; floats are
// IEEE-754 binary64; there is no padding. Counts are explicit so that a
// reader never has to infer a size, and a trailing checksum detects
// truncation and corruption.
//
//   offset   bytes          field
//   0        8              magic "CWGRAPH\0" (43 57 47 52 41 50 48 00)
//   8        4              uint32 version = 1
//   12       8              uint64 file size in bytes, checksum included
//   20       8              uint64 N, number of graph nodes
//   28       32 N           nodes: x, y, z [m], pitch [rad] (float64 each)
//            8              uint64 A, number of arcs
//            24 A           arcs: tail int32, head int32, cost float64 [m],
//                           yaw float64 [rad]
//            8              uint64 F, number of observation offsets (A + 1)
//            8 F            observation_offsets, int64 each
//            8              uint64 I, number of observation ids
//            4 I            observation_ids, int32 each
//            4              int32 depot
//            4              int32 num_targets
//            8              uint64 U, number of unobservable nodes
//            U records      int32 node, x, y, z float64 [m],
//                           uint32 L, L bytes of reason (no terminator)
//            8              uint64 M, number of metadata entries
//            M records      uint32 K, K bytes of key, uint32 V, V bytes of
//                           value
//   size-8   8              uint64 FNV-1a (64-bit) over bytes [0, size - 8)
//
// Readers check, in this order: the magic, the version (a newer one is
// refused, naming both versions), the stored size against the real size
// (truncation or trailing bytes), the checksum, every count against the
// bytes that remain (before allocating anything for it), that nothing
// follows the last section, num_targets against the target ids listed
// (kMaxUnlistedTargets), and finally CoverageGraph::Validate. A change
// of any single byte is always detected: each FNV-1a step is a bijection of
// the running hash for a fixed input byte, and differs for different bytes.
//
// A later version may append sections before the checksum or redefine the
// layout; it must bump the version, and this reader refuses it.
#include "core/coverage_graph.h"

#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <string_view>
#include <type_traits>
#include <unordered_map>

#include "core/check.h"
#include "core/errors.h"
#include "core/memory_budget.h"

namespace coverwalk {

double CoverageGraph::MemoryBytes() const {
  return static_cast<double>(nodes.size() * sizeof(Configuration) +
                             arcs.size() * sizeof(GraphArc) +
                             observation_offsets.size() * sizeof(int64_t) +
                             observation_ids.size() * sizeof(int32_t));
}

void CheckCoverageGraphMemory(const std::string& context, double nodes,
                              double arcs, double targets,
                              double observations) {
  CheckMemoryEstimate(context,
                      {{"nodes", nodes, kMemoryPerGraphNode},
                       {"arcs", arcs, kMemoryPerGraphArc},
                       {"targets", targets, kMemoryPerTarget},
                       {"observations", observations, kMemoryPerObservation}});
}

namespace {

static_assert(std::numeric_limits<double>::is_iec559,
              "the cwg format stores IEEE-754 binary64");

constexpr char kMagic[8] = {'C', 'W', 'G', 'R', 'A', 'P', 'H', '\0'};
constexpr uint32_t kVersion = 1;
constexpr std::size_t kHeaderBytes = 8 + 4 + 8;
constexpr std::size_t kChecksumBytes = 8;
constexpr std::size_t kNodeBytes = 8 + 8 + 8 + 8;  // x y z pitch
constexpr std::size_t kArcBytes = 4 + 4 + 8 + 8;
constexpr std::size_t kUnobservableFixedBytes = 4 + 8 + 8 + 8 + 4;
constexpr std::size_t kMetadataFixedBytes = 4 + 4;
constexpr bool kNativeLittleEndian = std::endian::native == std::endian::little;

constexpr uint64_t kFnvOffsetBasis = 14695981039346656037ull;
constexpr uint64_t kFnvPrime = 1099511628211ull;

uint64_t Fnv1a(uint64_t hash, const unsigned char* data, std::size_t size) {
  for (std::size_t i = 0; i < size; ++i) {
    hash ^= data[i];
    hash *= kFnvPrime;
  }
  return hash;
}

// Shortest text that reads back to the same double.
std::string Num(double x) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), x);
  return std::string(buffer, result.ptr);
}
template <typename T>
std::string Num(T x) requires std::is_integral_v<T> {
  return std::to_string(x);
}

std::string Vec(const Vec3& v) {
  return "(" + Num(v.x()) + ", " + Num(v.y()) + ", " + Num(v.z()) + ")";
}

[[noreturn]] void Invalid(const std::string& context,
                          const std::string& message) {
  throw InputError(context.empty() ? message : context + ": " + message);
}

// --- little-endian encoding, independent of the host's byte order ---------

template <typename T>
void EncodeLE(T value, unsigned char* out) {
  using U = std::make_unsigned_t<T>;
  const U u = static_cast<U>(value);
  for (std::size_t i = 0; i < sizeof(T); ++i) {
    out[i] = static_cast<unsigned char>(u >> (8 * i));
  }
}
void EncodeLE(double value, unsigned char* out) {
  EncodeLE(std::bit_cast<uint64_t>(value), out);
}

template <typename T>
T DecodeLE(const unsigned char* in) {
  using U = std::make_unsigned_t<T>;
  U u = 0;
  for (std::size_t i = 0; i < sizeof(T); ++i) {
    u = static_cast<U>(u | (static_cast<U>(in[i]) << (8 * i)));
  }
  return static_cast<T>(u);
}
template <>
double DecodeLE<double>(const unsigned char* in) {
  return std::bit_cast<double>(DecodeLE<uint64_t>(in));
}

// --- writing ----------------------------------------------------------------

// Buffers output in large blocks, hashes every byte that passes and counts
// them; arrays that already have the file's byte order go out in one call.
class ChecksummedWriter {
 public:
  ChecksummedWriter(std::ofstream* out, const std::string* context)
      : out_(out), context_(context) {
    buffer_.reserve(kBufferBytes);
  }

  void Bytes(const void* data, std::size_t size) {
    const auto* bytes = static_cast<const unsigned char*>(data);
    hash_ = Fnv1a(hash_, bytes, size);
    written_ += size;
    if (buffer_.size() + size > kBufferBytes) Flush();
    if (size >= kBufferBytes) {
      WriteRaw(bytes, size);
    } else {
      buffer_.insert(buffer_.end(), bytes, bytes + size);
    }
  }

  template <typename T>
  void Value(T value) {
    unsigned char bytes[sizeof(T)];
    EncodeLE(value, bytes);
    Bytes(bytes, sizeof(T));
  }

  template <typename T>
  void Array(const std::vector<T>& values) {
    if constexpr (kNativeLittleEndian) {
      Bytes(values.data(), values.size() * sizeof(T));
    } else {
      for (const T& v : values) Value(v);
    }
  }

  void String(const std::string& s) {
    Value(static_cast<uint32_t>(s.size()));
    Bytes(s.data(), s.size());
  }

  // Writes the checksum of everything so far (not itself hashed).
  void FinishWithChecksum() {
    unsigned char bytes[kChecksumBytes];
    EncodeLE(hash_, bytes);
    Flush();
    WriteRaw(bytes, sizeof(bytes));
    written_ += sizeof(bytes);
  }

  uint64_t written() const { return written_; }

 private:
  static constexpr std::size_t kBufferBytes = std::size_t{1} << 20;

  void Flush() {
    if (buffer_.empty()) return;
    WriteRaw(buffer_.data(), buffer_.size());
    buffer_.clear();
  }

  void WriteRaw(const unsigned char* data, std::size_t size) {
    out_->write(reinterpret_cast<const char*>(data),
                static_cast<std::streamsize>(size));
    if (!*out_) {
      Invalid(*context_, std::string("write of ") + Num(size) +
                             " bytes failed: " + std::strerror(errno));
    }
  }

  std::ofstream* out_;
  const std::string* context_;
  std::vector<unsigned char> buffer_;
  uint64_t hash_ = kFnvOffsetBasis;
  uint64_t written_ = 0;
};

uint64_t FileSize(const CoverageGraph& graph, const std::string& context) {
  auto string_bytes = [&](const std::string& s, const std::string& what) {
    if (s.size() > std::numeric_limits<uint32_t>::max()) {
      Invalid(context, what + " is " + Num(s.size()) +
                           " bytes; the cwg format stores at most 4294967295");
    }
    return static_cast<uint64_t>(s.size());
  };
  uint64_t size = kHeaderBytes;
  size += 8 + kNodeBytes * graph.nodes.size();
  size += 8 + kArcBytes * graph.arcs.size();
  size += 8 + 8 * graph.observation_offsets.size();
  size += 8 + 4 * graph.observation_ids.size();
  size += 4 + 4;
  size += 8;
  for (std::size_t i = 0; i < graph.unobservable.size(); ++i) {
    size += kUnobservableFixedBytes +
            string_bytes(graph.unobservable[i].reason,
                         "unobservable[" + Num(i) + "].reason");
  }
  size += 8;
  for (std::size_t i = 0; i < graph.metadata.size(); ++i) {
    const GraphMetadataEntry& entry = graph.metadata[i];
    size += kMetadataFixedBytes +
            string_bytes(entry.key, "metadata[" + Num(i) + "].key") +
            string_bytes(entry.value, "metadata[" + Num(i) + "].value");
  }
  return size + kChecksumBytes;
}

void WriteGraph(const CoverageGraph& graph, uint64_t file_size,
                ChecksummedWriter* w) {
  w->Bytes(kMagic, sizeof(kMagic));
  w->Value(kVersion);
  w->Value(file_size);

  w->Value(static_cast<uint64_t>(graph.nodes.size()));
  for (const Configuration& q : graph.nodes) {
    unsigned char bytes[kNodeBytes];
    EncodeLE(q.position.x(), bytes);
    EncodeLE(q.position.y(), bytes + 8);
    EncodeLE(q.position.z(), bytes + 16);
    EncodeLE(q.pitch, bytes + 24);
    w->Bytes(bytes, sizeof(bytes));
  }

  w->Value(static_cast<uint64_t>(graph.arcs.size()));
  for (const GraphArc& arc : graph.arcs) {
    unsigned char bytes[kArcBytes];
    EncodeLE(arc.tail, bytes);
    EncodeLE(arc.head, bytes + 4);
    EncodeLE(arc.cost, bytes + 8);
    EncodeLE(arc.yaw, bytes + 16);
    w->Bytes(bytes, sizeof(bytes));
  }

  w->Value(static_cast<uint64_t>(graph.observation_offsets.size()));
  w->Array(graph.observation_offsets);
  w->Value(static_cast<uint64_t>(graph.observation_ids.size()));
  w->Array(graph.observation_ids);

  w->Value(graph.depot);
  w->Value(graph.num_targets);

  w->Value(static_cast<uint64_t>(graph.unobservable.size()));
  for (const UnobservableNode& u : graph.unobservable) {
    w->Value(u.node);
    w->Value(u.position.x());
    w->Value(u.position.y());
    w->Value(u.position.z());
    w->String(u.reason);
  }

  w->Value(static_cast<uint64_t>(graph.metadata.size()));
  for (const GraphMetadataEntry& entry : graph.metadata) {
    w->String(entry.key);
    w->String(entry.value);
  }

  w->FinishWithChecksum();
}

// --- reading ----------------------------------------------------------------

// Reads the sections between the header and the checksum. Every count is
// checked against the bytes that remain before anything is allocated for it.
class SectionReader {
 public:
  SectionReader(const unsigned char* data, std::size_t begin, std::size_t end,
                const std::string* context)
      : data_(data), pos_(begin), end_(end), context_(context) {}

  std::size_t position() const { return pos_; }
  std::size_t remaining() const { return end_ - pos_; }

  template <typename T>
  T Value(const char* what) {
    Need(sizeof(T), what);
    const T value = DecodeLE<T>(data_ + pos_);
    pos_ += sizeof(T);
    return value;
  }

  // A uint64 count of records of at least `min_record_bytes` each.
  std::size_t Count(const char* section, std::size_t min_record_bytes) {
    const std::size_t at = pos_;
    const uint64_t count = Value<uint64_t>(section);
    if (count > remaining() / min_record_bytes) {
      Invalid(*context_, std::string("truncated or corrupt: section '") +
                             section + "' declares " + Num(count) +
                             " records of at least " + Num(min_record_bytes) +
                             " bytes (count at byte offset " + Num(at) +
                             "), but only " + Num(remaining()) +
                             " bytes remain before the checksum");
    }
    return static_cast<std::size_t>(count);
  }

  template <typename T>
  void Array(const char* section, std::vector<T>* values) {
    const std::size_t count = Count(section, sizeof(T));
    values->resize(count);
    if (count == 0) return;
    if constexpr (kNativeLittleEndian) {
      std::memcpy(values->data(), data_ + pos_, count * sizeof(T));
      pos_ += count * sizeof(T);
    } else {
      for (T& v : *values) v = Value<T>(section);
    }
  }

  std::string String(const char* what) {
    const std::size_t at = pos_;
    const uint32_t length = Value<uint32_t>(what);
    if (length > remaining()) {
      Invalid(*context_, std::string("truncated or corrupt: ") + what +
                             " declares " + Num(length) +
                             " bytes (length at byte offset " + Num(at) +
                             "), but only " + Num(remaining()) +
                             " bytes remain before the checksum");
    }
    std::string s(reinterpret_cast<const char*>(data_ + pos_), length);
    pos_ += length;
    return s;
  }

  const unsigned char* Take(std::size_t size, const char* what) {
    Need(size, what);
    const unsigned char* p = data_ + pos_;
    pos_ += size;
    return p;
  }

 private:
  void Need(std::size_t size, const char* what) {
    if (size > remaining()) {
      Invalid(*context_, std::string("truncated or corrupt: ") + what +
                             " needs " + Num(size) + " bytes at byte offset " +
                             Num(pos_) + ", but only " + Num(remaining()) +
                             " bytes remain before the checksum");
    }
  }

  const unsigned char* data_;
  std::size_t pos_;
  std::size_t end_;
  const std::string* context_;
};

struct FileBytes {
  std::unique_ptr<unsigned char[]> data;
  std::size_t size = 0;
};

FileBytes ReadWholeFile(const std::string& path, const std::string& context) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (status.type() == fs::file_type::not_found) {
    Invalid(context, "no such file");
  }
  if (ec) Invalid(context, "cannot access: " + ec.message());
  if (!fs::is_regular_file(status)) {
    Invalid(context,
            "is not a regular file; expected a .cwg file written by "
            "SaveCoverageGraph");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in)
    Invalid(context, std::string("cannot open: ") + std::strerror(errno));
  in.seekg(0, std::ios::end);
  const std::streamoff end = in.tellg();
  in.seekg(0, std::ios::beg);
  if (!in || end < 0) {
    Invalid(context, std::string("cannot determine the file size: ") +
                         std::strerror(errno));
  }
  FileBytes file;
  file.size = static_cast<std::size_t>(end);
  file.data = std::make_unique_for_overwrite<unsigned char[]>(
      std::max<std::size_t>(file.size, 1));
  in.read(reinterpret_cast<char*>(file.data.get()),
          static_cast<std::streamsize>(file.size));
  if (!in || static_cast<std::size_t>(in.gcount()) != file.size) {
    Invalid(context, "read of " + Num(file.size) + " bytes failed after " +
                         Num(static_cast<int64_t>(in.gcount())) +
                         " bytes: " + std::strerror(errno));
  }
  return file;
}

void CheckEnvelope(const FileBytes& file, const std::string& context) {
  const unsigned char* d = file.data.get();
  const std::size_t magic_seen = std::min(file.size, sizeof(kMagic));
  if (std::memcmp(d, kMagic, magic_seen) != 0 || file.size == 0) {
    Invalid(context,
            std::string("not a coverwalk graph file: ") +
                (file.size == 0 ? "the file is empty"
                                : "it does not start with the magic bytes "
                                  "\"CWGRAPH\\0\""));
  }
  if (file.size < kHeaderBytes) {
    Invalid(context, "truncated: " + Num(file.size) +
                         " bytes, shorter than the " + Num(kHeaderBytes) +
                         "-byte header");
  }
  const uint32_t version = DecodeLE<uint32_t>(d + 8);
  if (version > kVersion) {
    Invalid(context, "cwg version " + Num(version) +
                         " is newer than this build reads (" + Num(kVersion) +
                         "); rebuild coverwalk from a newer source");
  }
  if (version == 0) {
    Invalid(context, "cwg version 0 is not a valid version; expected 1");
  }
  const uint64_t stored_size = DecodeLE<uint64_t>(d + 12);
  if (stored_size != file.size) {
    Invalid(context,
            "the header says the file has " + Num(stored_size) +
                " bytes but it has " + Num(file.size) +
                (file.size < stored_size ? " (truncated)"
                                         : " (trailing bytes or corrupt)"));
  }
  if (file.size < kHeaderBytes + kChecksumBytes) {
    Invalid(context, "truncated: " + Num(file.size) +
                         " bytes cannot hold the header and the checksum");
  }
  const std::size_t body = file.size - kChecksumBytes;
  const uint64_t stored = DecodeLE<uint64_t>(d + body);
  const uint64_t computed = Fnv1a(kFnvOffsetBasis, d, body);
  if (stored != computed) {
    Invalid(context, "checksum mismatch (stored " + Num(stored) +
                         ", computed " + Num(computed) +
                         "): the file is corrupt");
  }
}

}  // namespace

// --- CoverageGraph
// ------------------------------------------------------------

int32_t CoverageGraph::AddNode(const Configuration& q) {
  CW_CHECK(nodes.size() <
               static_cast<std::size_t>(std::numeric_limits<int32_t>::max()),
           "CoverageGraph::AddNode: too many nodes for int32 indices");
  nodes.push_back(q);
  return static_cast<int32_t>(nodes.size() - 1);
}

int32_t CoverageGraph::AddArc(int32_t tail, int32_t head, double yaw,
                              std::span<const int32_t> observed) {
  CW_CHECK(tail >= 0 && tail < num_nodes(),
           "CoverageGraph::AddArc: tail is not a graph node");
  CW_CHECK(head >= 0 && head < num_nodes(),
           "CoverageGraph::AddArc: head is not a graph node");
  CW_CHECK(std::isfinite(yaw), "CoverageGraph::AddArc: yaw is not finite");
  CW_CHECK(arcs.size() <
               static_cast<std::size_t>(std::numeric_limits<int32_t>::max()),
           "CoverageGraph::AddArc: too many arcs for int32 indices");
  CW_CHECK(observation_offsets.size() == arcs.size() + 1 &&
               observation_offsets.back() ==
                   static_cast<int64_t>(observation_ids.size()),
           "CoverageGraph::AddArc: observation_offsets out of step with arcs "
           "and observation_ids");
  for (std::size_t i = 0; i < observed.size(); ++i) {
    CW_CHECK(observed[i] >= 0 && observed[i] < num_targets,
             "CoverageGraph::AddArc: observed id outside [0, num_targets)");
    CW_CHECK(i == 0 || observed[i - 1] < observed[i],
             "CoverageGraph::AddArc: observed ids not strictly ascending");
  }
  const Vec3 move = nodes[head].position - nodes[tail].position;
  arcs.push_back(GraphArc{tail, head, move.norm(), yaw});
  observation_ids.insert(observation_ids.end(), observed.begin(),
                         observed.end());
  observation_offsets.push_back(static_cast<int64_t>(observation_ids.size()));
  return static_cast<int32_t>(arcs.size() - 1);
}

std::span<const int32_t> CoverageGraph::Observations(int32_t arc) const {
  CW_CHECK(arc >= 0 && arc < num_arcs(),
           "CoverageGraph::Observations: arc index out of range");
  CW_CHECK(observation_offsets.size() == arcs.size() + 1,
           "CoverageGraph::Observations: observation_offsets size is not "
           "num_arcs + 1");
  const int64_t begin = observation_offsets[arc];
  const int64_t end = observation_offsets[arc + 1];
  CW_CHECK(0 <= begin && begin <= end &&
               end <= static_cast<int64_t>(observation_ids.size()),
           "CoverageGraph::Observations: offsets out of range");
  return std::span<const int32_t>(observation_ids.data() + begin,
                                  static_cast<std::size_t>(end - begin));
}

int32_t CoverageGraph::CountObservedTargets() const {
  CW_CHECK(num_targets >= 0,
           "CoverageGraph::CountObservedTargets: negative num_targets");
  std::vector<unsigned char> seen(static_cast<std::size_t>(num_targets), 0);
  int32_t count = 0;
  for (const int32_t id : observation_ids) {
    CW_CHECK(id >= 0 && id < num_targets,
             "CoverageGraph::CountObservedTargets: id outside "
             "[0, num_targets)");
    if (seen[id] == 0) {
      seen[id] = 1;
      ++count;
    }
  }
  return count;
}

CoverageGraph ArcSubgraph(const CoverageGraph& graph,
                          const std::vector<uint8_t>& keep,
                          std::vector<int32_t>* arc_of) {
  CW_CHECK(keep.size() == graph.arcs.size(),
           "ArcSubgraph: one keep flag per arc");
  CoverageGraph sub;
  sub.nodes = graph.nodes;
  sub.depot = graph.depot;
  sub.num_targets = graph.num_targets;
  sub.unobservable = graph.unobservable;
  sub.metadata = graph.metadata;
  if (arc_of != nullptr) arc_of->clear();
  for (int32_t a = 0; a < graph.num_arcs(); ++a) {
    if (!keep[static_cast<std::size_t>(a)]) continue;
    sub.arcs.push_back(graph.arcs[static_cast<std::size_t>(a)]);
    const std::span<const int32_t> seen = graph.Observations(a);
    sub.observation_ids.insert(sub.observation_ids.end(), seen.begin(),
                               seen.end());
    sub.observation_offsets.push_back(
        static_cast<int64_t>(sub.observation_ids.size()));
    if (arc_of != nullptr) arc_of->push_back(a);
  }
  return sub;
}

void CoverageGraph::Validate(const std::string& context) const {
  constexpr auto kMaxIndex =
      static_cast<std::size_t>(std::numeric_limits<int32_t>::max());
  if (nodes.size() > kMaxIndex) {
    Invalid(context, Num(nodes.size()) + " nodes exceed the limit of " +
                         Num(kMaxIndex) + " (int32 indices)");
  }
  if (arcs.size() > kMaxIndex) {
    Invalid(context, Num(arcs.size()) + " arcs exceed the limit of " +
                         Num(kMaxIndex) + " (int32 indices)");
  }
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    if (!nodes[i].position.allFinite()) {
      Invalid(context, "node " + Num(i) + ": position " +
                           Vec(nodes[i].position) +
                           " m is not finite; expected finite coordinates");
    }
    if (!std::isfinite(nodes[i].pitch)) {
      Invalid(context, "node " + Num(i) + ": pitch " + Num(nodes[i].pitch) +
                           " rad is not finite; expected a finite pitch");
    }
  }
  const int32_t n = num_nodes();
  double total_cost = 0.0;  // of arcs 0..a, each checked <= kMaxArcCost
  for (std::size_t a = 0; a < arcs.size(); ++a) {
    const GraphArc& arc = arcs[a];
    if (arc.tail < 0 || arc.tail >= n) {
      Invalid(context, "arc " + Num(a) + ": tail " + Num(arc.tail) +
                           " is out of range [0, num_nodes = " + Num(n) + ")");
    }
    if (arc.head < 0 || arc.head >= n) {
      Invalid(context, "arc " + Num(a) + ": head " + Num(arc.head) +
                           " is out of range [0, num_nodes = " + Num(n) + ")");
    }
    if (!(std::isfinite(arc.cost) && arc.cost >= 0.0)) {
      Invalid(context, "arc " + Num(a) + ": cost " + Num(arc.cost) +
                           " m; expected a finite cost >= 0");
    }
    if (arc.cost > kMaxArcCost) {
      Invalid(context, "arc " + Num(a) + ": cost " + Num(arc.cost) +
                           " m is above the maximum arc cost " +
                           Num(kMaxArcCost) + " m; expected a cost in [0, " +
                           Num(kMaxArcCost) + "]");
    }
    total_cost += arc.cost;
    if (total_cost > kMaxTotalArcCost) {
      Invalid(context, "arc " + Num(a) + ": cost " + Num(arc.cost) +
                           " m brings the sum of arc costs to " +
                           Num(total_cost) + " m, above the maximum " +
                           Num(kMaxTotalArcCost) +
                           " m; expected all arc costs to sum to at most " +
                           Num(kMaxTotalArcCost));
    }
    if (!std::isfinite(arc.yaw)) {
      Invalid(context, "arc " + Num(a) + ": yaw " + Num(arc.yaw) +
                           " rad is not finite; expected a finite yaw");
    }
  }
  if (num_targets < 0) {
    Invalid(context, "num_targets = " + Num(num_targets) +
                         " is negative; expected >= 0");
  }
  if (observation_offsets.size() != arcs.size() + 1) {
    Invalid(context,
            "observation_offsets has " + Num(observation_offsets.size()) +
                " entries for " + Num(arcs.size()) +
                " arcs; expected num_arcs + 1 = " + Num(arcs.size() + 1));
  }
  if (observation_offsets[0] != 0) {
    Invalid(context, "observation_offsets[0] = " + Num(observation_offsets[0]) +
                         "; expected 0");
  }
  const auto num_ids = static_cast<int64_t>(observation_ids.size());
  for (std::size_t a = 0; a < arcs.size(); ++a) {
    const int64_t begin = observation_offsets[a];
    const int64_t end = observation_offsets[a + 1];
    if (end < begin) {
      Invalid(context,
              "arc " + Num(a) + ": observation_offsets[" + Num(a + 1) + "] = " +
                  Num(end) + " is less than observation_offsets[" + Num(a) +
                  "] = " + Num(begin) + "; expected non-decreasing offsets");
    }
    if (end > num_ids) {
      Invalid(context, "arc " + Num(a) + ": observation_offsets[" + Num(a + 1) +
                           "] = " + Num(end) + " is beyond the " +
                           Num(num_ids) + " observation_ids");
    }
    for (int64_t k = begin; k < end; ++k) {
      const int32_t id = observation_ids[k];
      if (id < 0 || id >= num_targets) {
        Invalid(context, "arc " + Num(a) + ": observed id " + Num(id) +
                             " (observation_ids[" + Num(k) +
                             "]) is out of range [0, num_targets = " +
                             Num(num_targets) + ")");
      }
      if (k > begin && observation_ids[k - 1] >= id) {
        Invalid(context, "arc " + Num(a) +
                             ": observed ids are not strictly "
                             "ascending: observation_ids[" +
                             Num(k) + "] = " + Num(id) +
                             " follows observation_ids[" + Num(k - 1) +
                             "] = " + Num(observation_ids[k - 1]));
      }
    }
  }
  if (observation_offsets.back() != num_ids) {
    Invalid(context, "observation_offsets[" + Num(arcs.size()) +
                         "] = " + Num(observation_offsets.back()) +
                         " but there are " + Num(num_ids) +
                         " observation_ids; expected them equal");
  }
  if (depot < 0 || depot >= n) {
    Invalid(context, "depot " + Num(depot) +
                         " is out of range [0, num_nodes = " + Num(n) + ")");
  }
  for (std::size_t i = 0; i < unobservable.size(); ++i) {
    const UnobservableNode& u = unobservable[i];
    if (u.node < 0 || u.node >= num_targets) {
      Invalid(context, "unobservable[" + Num(i) + "]: node " + Num(u.node) +
                           " is out of range [0, num_targets = " +
                           Num(num_targets) + ")");
    }
    if (!u.position.allFinite()) {
      Invalid(context, "unobservable[" + Num(i) + "]: position " +
                           Vec(u.position) + " m is not finite");
    }
  }
  std::unordered_map<std::string_view, std::size_t> first_with_key;
  for (std::size_t i = 0; i < metadata.size(); ++i) {
    if (metadata[i].key.empty()) {
      Invalid(context, "metadata[" + Num(i) + "]: empty key; expected a name");
    }
    const auto [it, inserted] = first_with_key.emplace(metadata[i].key, i);
    if (!inserted) {
      Invalid(context, "metadata[" + Num(i) + "]: key '" + metadata[i].key +
                           "' repeats metadata[" + Num(it->second) +
                           "]; expected unique keys");
    }
  }
}

void CoverageGraph::SetMetadata(const std::string& key,
                                const std::string& value) {
  for (GraphMetadataEntry& entry : metadata) {
    if (entry.key == key) {
      entry.value = value;
      return;
    }
  }
  metadata.push_back(GraphMetadataEntry{key, value});
}

const std::string* CoverageGraph::FindMetadata(const std::string& key) const {
  for (const GraphMetadataEntry& entry : metadata) {
    if (entry.key == key) return &entry.value;
  }
  return nullptr;
}

// --- files
// --------------------------------------------------------------------

void SaveCoverageGraph(const CoverageGraph& graph, const std::string& path) {
  namespace fs = std::filesystem;
  const std::string context = "cannot save coverage graph '" + path + "'";
  graph.Validate(context);
  const uint64_t file_size = FileSize(graph, context);

  const std::string tmp_path =
      path + ".tmp." + std::to_string(static_cast<long long>(::getpid()));
  const std::string tmp_context =
      context + " (writing temporary file '" + tmp_path + "')";
  try {
    std::ofstream out;
    // Unbuffered: ChecksummedWriter does the buffering.
    out.rdbuf()->pubsetbuf(nullptr, 0);
    out.open(tmp_path, std::ios::binary | std::ios::trunc);
    if (!out) {
      Invalid(tmp_context,
              std::string("cannot create: ") + std::strerror(errno));
    }
    ChecksummedWriter writer(&out, &tmp_context);
    WriteGraph(graph, file_size, &writer);
    CW_CHECK(writer.written() == file_size,
             "SaveCoverageGraph: bytes written differ from the computed size");
    out.close();
    if (!out) {
      Invalid(tmp_context,
              std::string("close failed: ") + std::strerror(errno));
    }
    std::error_code ec;
    fs::rename(tmp_path, path, ec);
    if (ec) {
      Invalid(context,
              "cannot rename '" + tmp_path + "' to it: " + ec.message());
    }
  } catch (...) {
    std::error_code ignored;
    fs::remove(tmp_path, ignored);
    throw;
  }
}

CoverageGraph LoadCoverageGraph(const std::string& path) {
  const std::string context = "coverage graph file '" + path + "'";
  const FileBytes file = ReadWholeFile(path, context);
  CheckEnvelope(file, context);

  SectionReader r(file.data.get(), kHeaderBytes, file.size - kChecksumBytes,
                  &context);
  CoverageGraph graph;

  // The array sizes are bounded by the file's bytes (SectionReader::Count);
  // num_targets is a plain number whose arrays come later: all are checked
  // against the memory before anything is allocated.
  {
    SectionReader peek = r;
    const double nodes = static_cast<double>(peek.Count("nodes", kNodeBytes));
    peek.Take(static_cast<size_t>(nodes) * kNodeBytes, "node");
    const double arcs = static_cast<double>(peek.Count("arcs", kArcBytes));
    peek.Take(static_cast<size_t>(arcs) * kArcBytes, "arc");
    const double offsets =
        static_cast<double>(peek.Count("observation offsets", sizeof(int64_t)));
    peek.Take(static_cast<size_t>(offsets) * sizeof(int64_t),
              "observation offsets");
    const double ids =
        static_cast<double>(peek.Count("observation ids", sizeof(int32_t)));
    peek.Take(static_cast<size_t>(ids) * sizeof(int32_t), "observation ids");
    peek.Value<int32_t>("depot");
    const double targets =
        static_cast<double>(peek.Value<int32_t>("num_targets"));
    CheckCoverageGraphMemory(context, nodes, arcs, targets, ids);
  }
  graph.nodes.resize(r.Count("nodes", kNodeBytes));
  for (Configuration& q : graph.nodes) {
    const unsigned char* b = r.Take(kNodeBytes, "node");
    q.position = Vec3(DecodeLE<double>(b), DecodeLE<double>(b + 8),
                      DecodeLE<double>(b + 16));
    q.pitch = DecodeLE<double>(b + 24);
  }

  graph.arcs.resize(r.Count("arcs", kArcBytes));
  for (GraphArc& arc : graph.arcs) {
    const unsigned char* b = r.Take(kArcBytes, "arc");
    arc.tail = DecodeLE<int32_t>(b);
    arc.head = DecodeLE<int32_t>(b + 4);
    arc.cost = DecodeLE<double>(b + 8);
    arc.yaw = DecodeLE<double>(b + 16);
  }

  r.Array("observation offsets", &graph.observation_offsets);
  r.Array("observation ids", &graph.observation_ids);
  graph.depot = r.Value<int32_t>("depot");
  graph.num_targets = r.Value<int32_t>("num_targets");

  graph.unobservable.resize(
      r.Count("unobservable nodes", kUnobservableFixedBytes));
  for (UnobservableNode& u : graph.unobservable) {
    u.node = r.Value<int32_t>("unobservable node");
    const double x = r.Value<double>("unobservable node position");
    const double y = r.Value<double>("unobservable node position");
    const double z = r.Value<double>("unobservable node position");
    u.position = Vec3(x, y, z);
    u.reason = r.String("unobservable node reason");
  }

  graph.metadata.resize(r.Count("metadata", kMetadataFixedBytes));
  for (GraphMetadataEntry& entry : graph.metadata) {
    entry.key = r.String("metadata key");
    entry.value = r.String("metadata value");
  }

  if (r.remaining() != 0) {
    Invalid(context, Num(r.remaining()) +
                         " unexpected bytes after the last section (byte "
                         "offset " +
                         Num(r.position()) + ")");
  }
  const int64_t listed = static_cast<int64_t>(graph.observation_ids.size() +
                                              graph.unobservable.size());
  const int64_t max_targets = std::max(listed, kMaxUnlistedTargets);
  if (graph.num_targets > max_targets) {
    Invalid(context, "num_targets = " + Num(graph.num_targets) +
                         " exceeds max(L, " + Num(kMaxUnlistedTargets) +
                         ") = " + Num(max_targets) +
                         " for the L = " + Num(listed) +
                         " target ids the file lists (observation ids and "
                         "unobservable nodes; core/coverage_graph.h, "
                         "kMaxUnlistedTargets)");
  }
  graph.Validate(context);
  return graph;
}

}  // namespace coverwalk
