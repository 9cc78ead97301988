// A plain-text coverage-instance format, so that instances built elsewhere
// (e.g. rural postman benchmarks) can be solved without a mesh.
//
// Format "coverwalk-instance", version 1:
//
//   coverwalk-instance 1
//   nodes <N>            # graph nodes 0..N-1
//   depot <d>
//   targets <K>          # structure nodes 0..K-1 that must be covered
//   arcs <M>
//   <tail> <head> <cost> <n> <target ids...>      # M lines
//   coords               # optional section: N lines "x y z" (else NEAREST in
//                        # Alg. 5 uses shortest-path distance)
//
// `#` starts a comment anywhere on a line; blank lines are ignored; tokens
// are separated by whitespace. Each header entry and each arc is one line.
// The first non-blank line must be exactly "coverwalk-instance 1". The keys
// nodes, depot and targets may come in any order, each exactly once, and all
// before "arcs <M>", which is followed by exactly M arc lines; after them
// only the optional coords section (the word "coords" alone on a line, then
// exactly N lines of three numbers, line i giving node i) may follow.
//
// Values: N in [1, INT32_MAX] (an empty graph is an error), and without a
// coords section also N <= max(2M + 1, 2^20) (below); d in [0, N); K and
// M in [0, INT32_MAX], and K <= max(L, 2^20) for the L target ids the arcs
// list (after de-duplication; kMaxUnlistedTargets in core/coverage_graph.h
// says why); tail and head in [0, N); cost a decimal number in
// [0, kMaxArcCost = 1e12] (zero costs are allowed; NaN, inf and negative
// costs are not) with all arc costs summing to at most
// kMaxTotalArcCost = 1e15 (core/coverage_graph.h says why: walk costs stay
// finite and, for integer costs, exact; the error names the line where the
// sum first exceeds it); n >= 0 followed by exactly n target ids,
// each in [0, K); coordinates finite. Integers are plain decimal ("+5",
// "3.0" and "1e3" are not integers). A depot without arcs is not a parse
// error: the solver reports it.
//
// Node count without coords: the nodes are then bare indices, and their
// memory (32 bytes each) is paid for by nothing in the file ("nodes
// 2147483647" in a 63-byte file would ask for 64 GiB). So N is bounded by
// what the arcs can touch, 2M + 1 (the depot and both ends of every arc;
// further nodes could only be isolated ones, which no walk visits), or by
// 2^20 when that is larger. With coords every node has its line.
//
// Reading:
//   - costs are taken from the file as they are, never recomputed from the
//     coordinates (external instances have their own costs);
//   - an arc's target ids may be given in any order and with repetitions:
//     they are sorted ascending and de-duplicated;
//   - instance arcs have yaw 0 and nodes have pitch 0; there are no
//     unobservable nodes;
//   - without a coords section every node is at (0, 0, 0) and the metadata
//     entry "coords" = "absent" is set, so that later code knows NEAREST must
//     use shortest-path distances; with it, "coords" = "given";
//   - the graph is then checked with CoverageGraph::Validate.
//   Malformed input throws InputError "<source>, line <L>: <what was found and
//   what was expected>", e.g. "a.txt, line 9: target 12 out of range [0, 10)".
//
// Writing: the graph is validated first (InputError if invalid), then the
// header, the arcs (costs and coordinates printed with 17 significant
// digits, so every finite double, -0 and subnormals included, reads back
// bit-exact) and a coords section from graph.nodes positions, unless the
// graph's metadata says "coords" = "absent" (it was read without coords and
// its positions are placeholders). The format does not hold yaw, pitch,
// unobservable nodes or other metadata: they are not written, so a round
// trip keeps nodes' positions, arcs' tails, heads and costs, the observation
// sets, depot and num_targets, and the "coords" entry.
#pragma once

#include <istream>
#include <ostream>
#include <string>

#include "core/coverage_graph.h"

namespace coverwalk {

// Reads the instance file at `path` (see the format above). Throws
// InputError naming the file for an unreadable or malformed file.
CoverageGraph ReadCoverageInstance(const std::string &path);

// Parses an instance from `in`; `source_name` names it in error messages.
CoverageGraph ParseCoverageInstance(std::istream &in,
                                    const std::string &source_name);

// Writes `graph` in the format above. Throws InputError if the graph fails
// Validate or the stream reports a write error.
void WriteCoverageInstance(const CoverageGraph &graph, std::ostream &out);

// Writes `path + ".tmp.<pid>"` and renames it over `path`, so readers see
// the old file or the new one, never a part (not fsync'ed; two writers to the
// same path from one process at once are not supported). Throws InputError
// naming the file on failure; the temporary file is removed.
void WriteCoverageInstance(const CoverageGraph &graph, const std::string &path);

} // namespace coverwalk
