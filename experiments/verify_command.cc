#include "experiments/verify_command.h"

#include <CLI/CLI.hpp>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>
#include <string_view>
#include <utility>

#include "core/coverage_graph.h"
#include "core/errors.h"
#include "core/inspection_problem.h"
#include "experiments/experiment_config.h"
#include "experiments/scene_builder.h"
#include "experiments/walk_verifier.h"

namespace coverwalk {
namespace {

constexpr std::string_view kWalkCsvHeader =
    "step,arc,x,y,z,yaw_deg,pitch_deg,length_m";
constexpr size_t kWalkCsvFields = 8;
constexpr const char* kFieldNames[kWalkCsvFields] = {
    "step", "arc", "x", "y", "z", "yaw_deg", "pitch_deg", "length_m"};

std::vector<std::string_view> SplitCommas(std::string_view line) {
  std::vector<std::string_view> fields;
  size_t begin = 0;
  while (true) {
    const size_t comma = line.find(',', begin);
    if (comma == std::string_view::npos) {
      fields.push_back(line.substr(begin));
      return fields;
    }
    fields.push_back(line.substr(begin, comma - begin));
    begin = comma + 1;
  }
}

// A plain decimal integer (optional '-', digits, nothing else).
bool ParseInteger(std::string_view text, int64_t* value) {
  if (text.empty()) return false;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, *value);
  return ec == std::errc() && ptr == end;
}

// A finite decimal number.
bool ParseFinite(std::string_view text, double* value) {
  if (text.empty()) return false;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, *value);
  return ec == std::errc() && ptr == end && std::isfinite(*value);
}

}  // namespace

Walk ParseWalkCsv(std::istream& in, const std::string& source_name) {
  auto error = [&](int64_t line, const std::string& what) {
    return InputError(source_name + ", line " + std::to_string(line) + ": " +
                      what);
  };
  Walk walk;
  bool have_header = false;
  int64_t rows = 0;  // data rows read so far
  int64_t line_number = 0;
  std::string line;
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    if (!have_header) {
      if (line != kWalkCsvHeader) {
        throw error(line_number, "found '" + line + "', expected the header '" +
                                     std::string(kWalkCsvHeader) + "'");
      }
      have_header = true;
      continue;
    }
    const std::vector<std::string_view> fields = SplitCommas(line);
    if (fields.size() != kWalkCsvFields) {
      throw error(line_number, std::to_string(fields.size()) +
                                   " fields, expected " +
                                   std::to_string(kWalkCsvFields) + " (" +
                                   std::string(kWalkCsvHeader) + ")");
    }
    int64_t step = 0;
    int64_t arc = 0;
    if (!ParseInteger(fields[0], &step) || step < 0) {
      throw error(line_number, "step '" + std::string(fields[0]) +
                                   "' is not an integer >= 0");
    }
    if (!ParseInteger(fields[1], &arc) ||
        arc > std::numeric_limits<int32_t>::max() ||
        arc < std::numeric_limits<int32_t>::min()) {
      throw error(line_number, "arc '" + std::string(fields[1]) +
                                   "' is not a 32-bit integer");
    }
    double numbers[kWalkCsvFields] = {};
    for (size_t f = 2; f < kWalkCsvFields; ++f) {
      if (!ParseFinite(fields[f], &numbers[f])) {
        throw error(line_number, std::string(kFieldNames[f]) + " '" +
                                     std::string(fields[f]) +
                                     "' is not a finite number");
      }
    }
    if (rows == 0) {
      if (arc != -1) {
        throw error(line_number, "the first row (the depot) has arc " +
                                     std::to_string(arc) + ", expected -1");
      }
    } else {
      if (arc < 0) {
        throw error(line_number, "arc " + std::to_string(arc) +
                                     " is negative (only the first row, the "
                                     "depot, has arc -1)");
      }
      walk.arcs.push_back(static_cast<int32_t>(arc));
    }
    walk.cost = numbers[7];
    ++rows;
  }
  if (in.bad()) throw error(line_number, "read error");
  if (!have_header) {
    throw error(line_number + 1, "the file is empty, expected the header '" +
                                     std::string(kWalkCsvHeader) + "'");
  }
  if (rows == 0) {
    throw error(line_number + 1,
                "no rows after the header, expected at least the depot row "
                "(arc -1)");
  }
  return walk;
}

Walk ReadWalkCsv(const std::string& path) {
  std::ifstream file(path);
  if (!file) {
    throw InputError(path +
                     ": cannot open the walk file (it is missing or not "
                     "readable)");
  }
  return ParseWalkCsv(file, path);
}

int RunVerify(const VerifyArgs& args, std::ostream& out) {
  WalkVerifyOptions options;
  if (args.threads < 0) {
    throw InputError("--threads: " + std::to_string(args.threads) +
                     " is out of range (accepted: threads >= 0, 0 = all "
                     "cores)");
  }
  options.threads = args.threads;

  // Cheap inputs first, so that a bad path fails before the scene is built.
  const Walk walk = ReadWalkCsv(args.walk);
  const CoverageGraph graph = LoadCoverageGraph(args.graph);

  // The problem exactly as build-graph builds it.
  const ExperimentConfig config =
      LoadExperimentConfig(args.config, args.overrides);
  BuiltScene built = BuildScene(config);
  const std::unique_ptr<InspectionProblem> problem =
      MakeInspectionProblem(config, std::move(built));

  const WalkVerifyResult result = VerifyWalk(*problem, graph, walk, options);
  out << (args.quiet ? result.BriefReport() + "\n" : result.FullReport());
  out.flush();
  return result.verified() ? kExitOk : kExitVerificationFailed;
}

void RegisterVerifyCommand(CLI::App& app, CommandAction* action) {
  auto args = std::make_shared<VerifyArgs>();
  CLI::App* sub = app.add_subcommand(
      "verify",
      "Re-simulate a walk written by solve against its config's sonar and "
      "motion models (exit 0: verified, 3: failed a check)");
  sub->add_option("config", args->config,
                  "Experiment config (.yaml) the graph was built from")
      ->required();
  sub->add_option("-g,--graph", args->graph,
                  "Coverage graph (.cwg) written by build-graph")
      ->required();
  sub->add_option("-w,--walk", args->walk,
                  "Walk CSV written by solve (walk_exact.csv, "
                  "walk_approx.csv)")
      ->required();
  sub->add_option("--set", args->overrides,
                  "Override a config key as given to build-graph, e.g. --set "
                  "structure.spacing=0.5 (repeatable)");
  sub->add_option("--threads", args->threads,
                  "Threads for the re-simulation (0 = all cores); the result "
                  "does not depend on it");
  sub->add_flag("-q,--quiet", args->quiet,
                "Print the one-line report instead of the full one");
  sub->callback([args, action] {
    *action = [args] { return RunVerify(*args, std::cout); };
  });
}

}  // namespace coverwalk
