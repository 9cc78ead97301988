// Writes a random coverage instance (solvers/instance_generators.h) in the
// plain-text coverage-instance format (solvers/coverage_instance.h), for the
// benchmarks:
//
//   generate_instance --kind geometric|rpp --seed N --out file.txt
//                     [--nodes N] [--targets K] [--neighbours k] ...
//
// Options left out keep the generator's defaults; --nodes sets the node
// count of a geometric instance, and both ends of the drawn range of an RPP
// instance (--min-nodes / --max-nodes set one end). Prints one line: the
// file, nodes, arcs, targets and the mean number of arcs per target.
// Exit codes: 0 written, 2 bad arguments or options (the message says
// which), 1 anything else.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <iostream>
#include <map>
#include <optional>
#include <string>

#include "core/coverage_graph.h"
#include "core/errors.h"
#include "solvers/coverage_instance.h"
#include "solvers/instance_generators.h"

namespace {

constexpr int kExitBadInput = 2;

}  // namespace

int main(int argc, char** argv) {
  using namespace coverwalk;
  CLI::App app(
      "Writes a random coverage instance (geometric roadmap-like or "
      "undirected rural postman) to a coverwalk-instance file",
      "generate_instance");
  std::string kind;
  uint64_t seed = 1;
  std::string out;
  std::optional<int32_t> nodes, min_nodes, max_nodes, targets, neighbours,
      max_integer_cost;
  std::optional<double> radius, probability, size, size_z, min_required,
      max_required;
  std::string costs;
  app.add_option("--kind", kind, "geometric | rpp")
      ->required()
      ->check(CLI::IsMember({"geometric", "rpp"}));
  app.add_option("--seed", seed, "random seed (same seed, same instance)")
      ->required();
  app.add_option("--out", out, "instance file to write")->required();
  app.add_option("--nodes", nodes,
                 "graph nodes (rpp: both ends of the drawn range)");
  app.add_option("--min-nodes", min_nodes, "rpp: fewest nodes drawn");
  app.add_option("--max-nodes", max_nodes, "rpp: most nodes drawn");
  app.add_option("--neighbours", neighbours,
                 "nearest neighbours joined to each node");
  app.add_option("--size", size,
                 "box side in x and y (m; rpp: the square's side)");
  app.add_option("--targets", targets, "geometric: number of targets");
  app.add_option("--size-z", size_z, "geometric: box height (m)");
  app.add_option("--radius", radius, "geometric: sensing radius (m)");
  app.add_option("--observe-probability", probability,
                 "geometric: probability that an arc within the radius "
                 "observes a target");
  app.add_option("--min-required", min_required,
                 "rpp: lowest fraction of required edges");
  app.add_option("--max-required", max_required,
                 "rpp: highest fraction of required edges");
  app.add_option("--costs", costs, "rpp: rounded | euclidean | integer")
      ->check(CLI::IsMember({"rounded", "euclidean", "integer"}));
  app.add_option("--max-integer-cost", max_integer_cost,
                 "rpp with --costs integer: costs uniform in [1, this]");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : kExitBadInput;
  }

  try {
    CoverageGraph graph;
    std::string error;
    if (kind == "geometric") {
      GeometricInstanceOptions options;
      if (nodes) options.num_nodes = *nodes;
      if (neighbours) options.neighbours = *neighbours;
      if (size) options.size_x = options.size_y = *size;
      if (size_z) options.size_z = *size_z;
      if (targets) options.num_targets = *targets;
      if (radius) options.sensing_radius = *radius;
      if (probability) options.observe_probability = *probability;
      if (!options.IsValid(&error)) throw InputError(error);
      graph = RandomGeometricCoverageInstance(seed, options).graph;
    } else {
      RppInstanceOptions options;
      if (nodes) options.min_nodes = options.max_nodes = *nodes;
      if (min_nodes) options.min_nodes = *min_nodes;
      if (max_nodes) options.max_nodes = *max_nodes;
      if (neighbours) options.neighbours = *neighbours;
      if (size) options.size = *size;
      if (min_required) options.min_required_fraction = *min_required;
      if (max_required) options.max_required_fraction = *max_required;
      const std::map<std::string, RppCostKind> kinds = {
          {"rounded", RppCostKind::kRoundedEuclidean},
          {"euclidean", RppCostKind::kEuclidean},
          {"integer", RppCostKind::kUniformInteger}};
      if (!costs.empty()) options.costs = kinds.at(costs);
      if (max_integer_cost) options.max_integer_cost = *max_integer_cost;
      if (!options.IsValid(&error)) throw InputError(error);
      graph = RandomUndirectedRppInstance(seed, options).graph;
    }
    WriteCoverageInstance(graph, out);
    const double mean_row =
        graph.num_targets == 0
            ? 0.0
            : static_cast<double>(graph.observation_ids.size()) /
                  graph.num_targets;
    std::printf(
        "%s: %s seed %llu, %d nodes, %d arcs, %d targets, %.2f arcs "
        "per target\n",
        out.c_str(), kind.c_str(), static_cast<unsigned long long>(seed),
        graph.num_nodes(), graph.num_arcs(), graph.num_targets, mean_row);
    return 0;
  } catch (const InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}
