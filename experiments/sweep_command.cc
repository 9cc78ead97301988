#include "experiments/sweep_command.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include "core/errors.h"
#include "core/interrupt.h"
#include "core/parallel_for.h"
#include "experiments/config_reader.h"
#include "experiments/experiment_config.h"
#include "experiments/json_files.h"
#include "experiments/plan_summary.h"
#include "experiments/result_files.h"

namespace coverwalk {
namespace {

namespace fs = std::filesystem;

constexpr const char* kSweepFormat = "coverwalk-sweep";
// Lines of a failed cell's log kept in its error.txt.
constexpr size_t kErrorTailLines = 20;

std::string YamlText(const YAML::Node& node) {
  if (node.IsScalar()) return node.Scalar();
  YAML::Emitter emitter;
  emitter.SetSeqFormat(YAML::Flow);
  emitter.SetMapFormat(YAML::Flow);
  emitter << node;
  return emitter.c_str();
}

bool IsUnsignedInteger(const std::string& s) {
  return !s.empty() && s.size() <= 19 &&
         std::all_of(s.begin(), s.end(),
                     [](char c) { return c >= '0' && c <= '9'; });
}

std::string JoinList(const std::vector<std::string>& items) {
  std::string out = "[";
  for (size_t i = 0; i < items.size(); ++i) {
    if (i > 0) out += ", ";
    out += items[i];
  }
  return out + "]";
}

std::string CellOverrides(const SweepCell& cell) {
  std::string out;
  for (const auto& [key, value] : cell.assignment) {
    if (!out.empty()) out += " ";
    out += key + "=" + value;
  }
  return out.empty() ? "(no overrides)" : out;
}

std::string CellDir(const std::string& out, const SweepCell& cell) {
  return (fs::path(out) / "cells" / cell.id).string();
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The last `n` non-empty lines of `text`.
std::vector<std::string> LastLines(const std::string& text, size_t n) {
  std::deque<std::string> lines;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    lines.push_back(line);
    if (lines.size() > n) lines.pop_front();
  }
  return {lines.begin(), lines.end()};
}

std::string Now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

// ---------------------------------------------------------------- sweep.json

nlohmann::ordered_json SweepJson(const SweepSpec& spec,
                                 const std::vector<SweepCell>& cells) {
  nlohmann::ordered_json j;
  j["format"] = kSweepFormat;
  j["version"] = int64_t{1};
  j["sweep_file"] = fs::absolute(spec.path).lexically_normal().string();
  j["config"] = spec.config;
  j["config_path"] = spec.config_path;
  j["plan_args"] = spec.plan_args;
  nlohmann::ordered_json parameters = nlohmann::ordered_json::array();
  for (const SweepParameter& p : spec.parameters) {
    parameters.push_back({{"key", p.key}, {"values", p.values}});
  }
  j["parameters"] = std::move(parameters);
  nlohmann::ordered_json cell_list = nlohmann::ordered_json::array();
  for (const SweepCell& c : cells) {
    std::vector<std::string> overrides;
    for (const auto& [key, value] : c.assignment) {
      overrides.push_back(key + "=" + value);
    }
    cell_list.push_back({{"id", c.id}, {"overrides", overrides}});
  }
  j["cells"] = std::move(cell_list);
  return j;
}

// The strings of the array object[key] ("?" for an element that is not a
// string); none when it is absent or not an array.
std::vector<std::string> StringArray(const nlohmann::ordered_json& object,
                                     const char* key) {
  std::vector<std::string> out;
  const auto v = object.find(key);
  if (v == object.end() || !v->is_array()) return out;
  for (const nlohmann::ordered_json& e : *v) {
    out.push_back(e.is_string() ? e.get<std::string>() : "?");
  }
  return out;
}

// object[key] when it is a string, else "?".
std::string StringOr(const nlohmann::ordered_json& object, const char* key) {
  const auto v = object.find(key);
  return v != object.end() && v->is_string() ? v->get<std::string>() : "?";
}

// The first difference between the recorded sweep and `spec`; empty when
// they describe the same cells.
std::string SweepChange(const nlohmann::ordered_json& recorded,
                        const SweepSpec& spec) {
  const std::string old_config = StringOr(recorded, "config");
  if (old_config != spec.config) {
    return "config was '" + old_config + "', now '" + spec.config + "'";
  }
  const std::vector<std::string> old_args = StringArray(recorded, "plan_args");
  if (old_args != spec.plan_args) {
    return "plan_args were " + JoinList(old_args) + ", now " +
           JoinList(spec.plan_args);
  }
  std::vector<std::string> old_keys;
  std::map<std::string, std::vector<std::string>> old_values;
  if (const auto ps = recorded.find("parameters");
      ps != recorded.end() && ps->is_array()) {
    for (const nlohmann::ordered_json& p : *ps) {
      const std::string k = StringOr(p, "key");
      old_keys.push_back(k);
      old_values[k] = StringArray(p, "values");
    }
  }
  std::vector<std::string> new_keys;
  for (const SweepParameter& p : spec.parameters) new_keys.push_back(p.key);
  if (old_keys != new_keys) {
    return "parameters were " + JoinList(old_keys) + ", now " +
           JoinList(new_keys);
  }
  for (const SweepParameter& p : spec.parameters) {
    if (old_values[p.key] != p.values) {
      return "parameter " + p.key + " had values " +
             JoinList(old_values[p.key]) + ", now " + JoinList(p.values);
    }
  }
  return "";
}

// Checks that DIR/sweep.json (which exists) describes `spec`; `remedy` ends
// the message when it does not.
void CheckSweepRecord(const std::string& dir, const SweepSpec& spec,
                      const std::string& remedy) {
  const std::string path = (fs::path(dir) / "sweep.json").string();
  const nlohmann::ordered_json recorded = ReadJsonFile(path);
  // find() on a document that is not an object finds nothing.
  const auto format = recorded.find("format");
  if (format == recorded.end() || *format != kSweepFormat) {
    throw InputError(path + ": not a sweep record (\"format\" is not \"" +
                     std::string(kSweepFormat) + "\")");
  }
  const std::string change = SweepChange(recorded, spec);
  if (!change.empty()) {
    throw InputError(spec.path + ": the sweep differs from the one " + dir +
                     " was started with (" + path + "): " + change + "; " +
                     remedy);
  }
}

// Writes DIR/sweep.json, or checks that the one there describes `spec`.
void RecordOrCheckSweep(const std::string& out, const SweepSpec& spec,
                        const std::vector<SweepCell>& cells) {
  const std::string path = (fs::path(out) / "sweep.json").string();
  if (fs::exists(path)) {
    CheckSweepRecord(out, spec,
                     "use a new --out folder or restore the sweep file");
    return;
  }
  EnsureDirectory(out);
  WriteJsonAtomically(path, SweepJson(spec, cells));
}

// ------------------------------------------------------------------ running

// RunCell's answer for a cell that a stop request interrupted (exit 5).
constexpr const char* kCellInterrupted = "interrupted";

struct CellOutcome {
  enum class Status { kOk, kFailed, kMissing, kInterrupted };
  Status status = Status::kMissing;
  std::string error;  // one line, for results.csv
  std::optional<PlanSummary> summary;
};

const char* StatusName(CellOutcome::Status s) {
  switch (s) {
    case CellOutcome::Status::kOk:
      return "ok";
    case CellOutcome::Status::kFailed:
      return "failed";
    case CellOutcome::Status::kMissing:
      return "missing";
    case CellOutcome::Status::kInterrupted:
      return "interrupted";
  }
  return "?";
}

// What the cell's files say.
CellOutcome InspectCell(const std::string& dir) {
  CellOutcome o;
  const std::string summary = (fs::path(dir) / "summary.json").string();
  const std::string error = (fs::path(dir) / "error.txt").string();
  if (fs::exists(summary)) {
    try {
      o.summary = ReadPlanSummary(summary);
      o.status = o.summary->status == "interrupted"
                     ? CellOutcome::Status::kInterrupted
                     : CellOutcome::Status::kOk;
    } catch (const InputError& e) {
      o.status = CellOutcome::Status::kFailed;
      o.error = e.what();
    }
    return o;
  }
  if (fs::exists(error)) {
    o.status = CellOutcome::Status::kFailed;
    const std::vector<std::string> lines = LastLines(ReadText(error), 1000);
    // error.txt: first line the exit status, then "last lines of log.txt:",
    // then the lines; the one-line error is the status and the last line.
    o.error = lines.empty() ? "failed" : lines.front();
    if (lines.size() > 2) o.error += ": " + lines.back();
  }
  return o;
}

// ------------------------------------------------------ cell processes
//
// Each cell's plan is a child in a process group of its own (so that plan
// and whatever it starts, e.g. the plot script's Python, are signalled
// together) with a parent-death signal (PR_SET_PDEATHSIG, SIGKILL), so that
// it dies with the sweep however the sweep ends, SIGKILL included. While the
// cells run, SIGINT, SIGTERM and SIGHUP (when not ignored) are forwarded to
// the running cells' groups, and then the sweep dies of the signal as it
// would have without the handler.

constexpr int kForwardedSignals[] = {SIGINT, SIGTERM, SIGHUP};

// The process groups of the running cells, one slot per worker (0: none),
// for the signal handler: lock-free atomics behind an atomic pointer.
std::atomic<std::atomic<pid_t>*> g_cell_groups{nullptr};
std::atomic<size_t> g_cell_group_count{0};

void ForwardSignalToCells(int sig) {
  std::atomic<pid_t>* groups = g_cell_groups.load();
  const size_t count = groups == nullptr ? 0 : g_cell_group_count.load();
  for (size_t i = 0; i < count; ++i) {
    const pid_t group = groups[i].load();
    if (group > 0) kill(-group, sig);
  }
  // The first SIGINT or SIGTERM: the cells stop at their next safe point
  // and write what they found (exit 5), the sweep starts no more cells and
  // writes its reports. Otherwise (a second one, SIGHUP): blocked while the
  // handler runs, delivered with the default action on return.
  if ((sig == SIGINT || sig == SIGTERM) && !StopRequested()) {
    RequestStop(sig);
    return;
  }
  signal(sig, SIG_DFL);
  raise(sig);
}

// Owns the slots and the handlers for the duration of a sweep's run.
class CellGroups {
 public:
  explicit CellGroups(size_t workers)
      : slots_(std::make_unique<std::atomic<pid_t>[]>(workers)) {
    for (size_t i = 0; i < workers; ++i) slots_[i].store(0);
    std::atomic<pid_t>* expected = nullptr;
    // One sweep per process forwards signals (a second one in the same
    // process, which only tests could start, keeps its slots to itself).
    if (!g_cell_groups.compare_exchange_strong(expected, slots_.get())) {
      return;
    }
    g_cell_group_count.store(workers);
    registered_ = true;
    for (const int sig : kForwardedSignals) {
      struct sigaction old = {};
      if (sigaction(sig, nullptr, &old) != 0) continue;
      // Ignored (nohup) or handled by someone else: left as it is.
      if ((old.sa_flags & SA_SIGINFO) != 0 || old.sa_handler != SIG_DFL) {
        continue;
      }
      struct sigaction forward = {};
      forward.sa_handler = ForwardSignalToCells;
      sigemptyset(&forward.sa_mask);
      forward.sa_flags = SA_RESTART;
      if (sigaction(sig, &forward, nullptr) == 0) {
        installed_.push_back({sig, old});
      }
    }
  }
  ~CellGroups() {
    for (const auto& [sig, old] : installed_) sigaction(sig, &old, nullptr);
    if (registered_) {
      g_cell_group_count.store(0);
      g_cell_groups.store(nullptr);
    }
  }
  CellGroups(const CellGroups&) = delete;
  CellGroups& operator=(const CellGroups&) = delete;

  std::atomic<pid_t>& slot(size_t worker) { return slots_[worker]; }

 private:
  std::unique_ptr<std::atomic<pid_t>[]> slots_;
  bool registered_ = false;
  std::vector<std::pair<int, struct sigaction>> installed_;
};

// Reports errno on `error_fd` and ends the child.
[[noreturn]] void ExecFailed(int error_fd) {
  const int e = errno;
  (void)!write(error_fd, &e, sizeof e);
  _exit(127);
}

// The child's side of RunCellProcess, between fork() and exec:
// async-signal-safe calls only (another thread may have held malloc's lock
// at the fork). Reports a failure as its errno on `error_fd`.
[[noreturn]] void ExecCell(const char* binary, char* const* argv,
                           const char* log, pid_t sweep, int error_fd) {
  setpgid(0, 0);
  // Fires when the thread that forked ends; that thread waits for this child
  // (RunCell), so it ends after it, or with the whole sweep.
  if (prctl(PR_SET_PDEATHSIG, SIGKILL) != 0) ExecFailed(error_fd);
  // The sweep died before the prctl: nobody would kill this child.
  if (getppid() != sweep) _exit(128 + SIGKILL);
  const int in = open("/dev/null", O_RDONLY);
  if (in < 0 || dup2(in, STDIN_FILENO) < 0) ExecFailed(error_fd);
  const int out = open(log, O_WRONLY | O_APPEND | O_CREAT, 0644);
  if (out < 0 || dup2(out, STDOUT_FILENO) < 0 || dup2(out, STDERR_FILENO) < 0) {
    ExecFailed(error_fd);
  }
  if (in > STDERR_FILENO) close(in);
  if (out > STDERR_FILENO) close(out);
  execv(binary, argv);
  ExecFailed(error_fd);
}

// Runs `argv_text` (argv[0] the binary) as a cell's child with stdin
// /dev/null and stdout and stderr appended to `log`; `group` holds its
// process group while it runs. Returns its wait status; throws when it
// cannot be started.
int RunCellProcess(const std::vector<std::string>& argv_text,
                   const std::string& log, std::atomic<pid_t>& group) {
  std::vector<std::string> text = argv_text;
  std::vector<char*> argv;
  for (std::string& a : text) argv.push_back(a.data());
  argv.push_back(nullptr);
  // The child writes its errno here if it cannot exec; close-on-exec, so a
  // read of 0 bytes means the exec happened.
  int error_pipe[2];
  if (pipe2(error_pipe, O_CLOEXEC) != 0) {
    throw std::runtime_error(std::string("pipe2: ") + std::strerror(errno));
  }
  const pid_t sweep = getpid();
  const pid_t pid = fork();
  if (pid < 0) {
    const int e = errno;
    close(error_pipe[0]);
    close(error_pipe[1]);
    throw std::runtime_error(std::string("fork: ") + std::strerror(e));
  }
  if (pid == 0) {
    ExecCell(argv[0], argv.data(), log.c_str(), sweep, error_pipe[1]);
  }
  close(error_pipe[1]);
  // Also from here, so that the group exists before a signal is forwarded
  // to it (fails harmlessly once the child has exec'd).
  setpgid(pid, pid);
  group.store(pid);
  int exec_errno = 0;
  ssize_t n = 0;
  do {
    n = read(error_pipe[0], &exec_errno, sizeof exec_errno);
  } while (n < 0 && errno == EINTR);
  close(error_pipe[0]);
  // Wait without reaping, so that the group id cannot be reused while the
  // slot still names it; then clear the slot and reap.
  siginfo_t info{};
  while (waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOWAIT) < 0) {
    if (errno != EINTR) {
      group.store(0);
      throw std::runtime_error(std::string("waitid: ") + std::strerror(errno));
    }
  }
  group.store(0);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
    }
  }
  if (n == static_cast<ssize_t>(sizeof exec_errno)) {
    throw std::runtime_error("cannot start " + argv_text[0] + ": " +
                             std::strerror(exec_errno));
  }
  return status;
}

// Runs one cell's plan; returns its exit status text ("" when it
// succeeded) and writes error.txt when it did not.
std::string RunCell(const std::string& binary, const SweepSpec& spec,
                    const SweepCell& cell, const std::string& dir, int threads,
                    std::atomic<pid_t>& group) {
  EnsureDirectory(dir);
  const std::string log = (fs::path(dir) / "log.txt").string();
  const std::string error_file = (fs::path(dir) / "error.txt").string();
  std::error_code ec;
  fs::remove(error_file, ec);

  std::vector<std::string> argv_text = {binary};
  for (std::string& a : PlanArguments(spec, cell, dir, threads)) {
    argv_text.push_back(std::move(a));
  }
  {
    std::ofstream header(log, std::ios::app);
    header << "# coverwalk sweep: attempt " << Now() << ":";
    for (const std::string& a : argv_text) header << " " << a;
    header << "\n";
    if (!header) throw InputError(log + ": cannot write the cell's log");
  }
  const int status = RunCellProcess(argv_text, log, group);
  std::string what;
  if (WIFEXITED(status)) {
    if (WEXITSTATUS(status) == kExitInterrupted) {
      return kCellInterrupted;  // its summary says so; no error.txt
    }
    if (WEXITSTATUS(status) != 0) {
      what = "exit code " + std::to_string(WEXITSTATUS(status));
    } else if (!fs::exists(fs::path(dir) / "summary.json")) {
      what = "exit code 0 but no summary.json";
    }
  } else if (WIFSIGNALED(status) &&
             (WTERMSIG(status) == SIGINT || WTERMSIG(status) == SIGTERM) &&
             StopRequested()) {
    // The sweep's stop reached the cell before its plan could handle it
    // (while it started): interrupted, like a cell that exited 5.
    return kCellInterrupted;
  } else if (WIFSIGNALED(status)) {
    what = "killed by signal " + std::to_string(WTERMSIG(status));
  } else {
    what = "ended with status " + std::to_string(status);
  }
  if (!what.empty()) {
    std::string text = what + "\nlast lines of log.txt:\n";
    for (const std::string& line : LastLines(ReadText(log), kErrorTailLines)) {
      text += line + "\n";
    }
    WriteFileAtomically(error_file, text);
  }
  return what;
}

// ------------------------------------------------------------------ reports

std::string ResultsCsv(const SweepSpec& spec,
                       const std::vector<SweepCell>& cells,
                       const std::vector<CellOutcome>& outcomes) {
  std::ostringstream out;
  out << "id";
  for (const SweepParameter& p : spec.parameters) out << "," << CsvField(p.key);
  out << ",status,error,name,graph_nodes,graph_edges,seconds_to_95,"
         "seconds_to_100,approx_cost,exact_cost,exact_gap,exact_status,"
         "total_seconds\n";
  for (size_t i = 0; i < cells.size(); ++i) {
    const CellOutcome& o = outcomes[i];
    out << cells[i].id;
    for (const auto& kv : cells[i].assignment)
      out << "," << CsvField(kv.second);
    out << "," << StatusName(o.status) << "," << CsvField(o.error);
    if (o.summary) {
      const PlanSummary& s = *o.summary;
      out << "," << CsvField(s.name) << "," << CsvNumber(s.graph_nodes) << ","
          << CsvNumber(s.graph_edges) << "," << CsvNumber(s.seconds_to_95)
          << "," << CsvNumber(s.seconds_to_100) << ","
          << CsvNumber(s.approx_cost) << "," << CsvNumber(s.exact_cost) << ","
          << CsvNumber(s.exact_gap) << "," << CsvField(s.exact.status) << ","
          << CsvNumber(s.total_seconds);
    } else {
      out << ",,,,,,,,,,";
    }
    out << "\n";
  }
  return out.str();
}

struct Stat {
  std::optional<double> median, min, max;
};

Stat Stats(const std::vector<double>& values) {
  Stat s;
  if (values.empty()) return s;
  s.median = Median(values);
  s.min = *std::min_element(values.begin(), values.end());
  s.max = *std::max_element(values.begin(), values.end());
  return s;
}

struct Combination {
  std::vector<std::string> values;  // of the non-seed parameters
  size_t cells = 0;
  size_t ok = 0;
  std::vector<double> approx_cost, exact_cost, total_seconds;
};

void WriteSummaries(const std::string& dir, const SweepSpec& spec,
                    const std::vector<SweepCell>& cells,
                    const std::vector<CellOutcome>& outcomes) {
  std::vector<size_t> kept;  // parameter indices other than seed
  for (size_t k = 0; k < spec.parameters.size(); ++k) {
    if (spec.parameters[k].key != "seed") kept.push_back(k);
  }
  std::vector<Combination> combos;
  std::map<std::vector<std::string>, size_t> index;
  for (size_t i = 0; i < cells.size(); ++i) {
    std::vector<std::string> values;
    for (size_t k : kept) values.push_back(cells[i].assignment[k].second);
    auto [it, inserted] = index.emplace(values, combos.size());
    if (inserted) {
      combos.emplace_back();
      combos.back().values = values;
    }
    Combination& c = combos[it->second];
    ++c.cells;
    const CellOutcome& o = outcomes[i];
    if (o.status != CellOutcome::Status::kOk) continue;
    ++c.ok;
    const PlanSummary& s = *o.summary;
    if (s.approx_cost) c.approx_cost.push_back(*s.approx_cost);
    if (s.exact_cost) c.exact_cost.push_back(*s.exact_cost);
    if (s.total_seconds) c.total_seconds.push_back(*s.total_seconds);
  }

  const char* figures[] = {"approx_cost", "exact_cost", "total_seconds"};
  std::ostringstream csv;
  std::ostringstream md;
  for (size_t k : kept) csv << CsvField(spec.parameters[k].key) << ",";
  csv << "cells,ok";
  for (const char* f : figures) {
    csv << "," << f << "_median," << f << "_min," << f << "_max";
  }
  csv << "\n";
  md << "# Sweep " << spec.path << "\n\nconfig: " << spec.config
     << "; median [min, max] over the seeds of the cells that finished\n\n|";
  for (size_t k : kept) md << " " << spec.parameters[k].key << " |";
  md << " cells | ok | approx cost [m] | exact cost [m] | total time [s] |\n|";
  for (size_t n = 0; n < kept.size() + 5; ++n) md << "---|";
  md << "\n";
  auto md_stat = [](const Stat& s, const char* format) {
    if (!s.median) return std::string("-");
    char buf[128];
    std::snprintf(buf, sizeof buf, format, *s.median, *s.min, *s.max);
    return std::string(buf);
  };
  for (const Combination& c : combos) {
    for (const std::string& v : c.values) csv << CsvField(v) << ",";
    csv << c.cells << "," << c.ok;
    const Stat stats[] = {Stats(c.approx_cost), Stats(c.exact_cost),
                          Stats(c.total_seconds)};
    for (const Stat& s : stats) {
      csv << "," << CsvNumber(s.median) << "," << CsvNumber(s.min) << ","
          << CsvNumber(s.max);
    }
    csv << "\n";
    md << "|";
    for (const std::string& v : c.values) md << " " << v << " |";
    md << " " << c.cells << " | " << c.ok << " | "
       << md_stat(stats[0], "%.1f [%.1f, %.1f]") << " | "
       << md_stat(stats[1], "%.1f [%.1f, %.1f]") << " | "
       << md_stat(stats[2], "%.3g [%.3g, %.3g]") << " |\n";
  }
  WriteFileAtomically((fs::path(dir) / "summary.csv").string(), csv.str());
  WriteFileAtomically((fs::path(dir) / "summary.md").string(), md.str());
}

// Gathers every cell's files and writes the three reports. Returns the
// outcomes.
std::vector<CellOutcome> WriteReports(const std::string& out,
                                      const SweepSpec& spec,
                                      const std::vector<SweepCell>& cells) {
  std::vector<CellOutcome> outcomes;
  outcomes.reserve(cells.size());
  for (const SweepCell& c : cells)
    outcomes.push_back(InspectCell(CellDir(out, c)));
  WriteFileAtomically((fs::path(out) / "results.csv").string(),
                      ResultsCsv(spec, cells, outcomes));
  WriteSummaries(out, spec, cells, outcomes);
  return outcomes;
}

bool CellDone(const std::string& dir) {
  const fs::path summary = fs::path(dir) / "summary.json";
  if (!fs::exists(summary)) return false;
  try {
    return ReadPlanSummary(summary.string()).status != "interrupted";
  } catch (const InputError&) {
    return true;  // done, and reported failed by InspectCell
  }
}

// --merge DIR...: copies into OUT/cells/ every cell that is not done there
// from the first of `from` where it is done, else, when OUT has no error.txt
// for it, from the first where it failed (so that its error reaches
// results.csv). Each folder must be a sweep folder of the same sweep; OUT
// itself among them is skipped. A cell is copied under a temporary name and
// renamed, so OUT never holds half a cell that looks done.
void GatherCells(const std::vector<std::string>& from, const std::string& out,
                 const SweepSpec& spec, const std::vector<SweepCell>& cells,
                 std::ostream* log) {
  std::vector<std::string> sources;
  for (const std::string& dir : from) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) {
      throw InputError("--merge: " + dir +
                       ": no such folder (expected the --out folder of a "
                       "shard: coverwalk sweep SWEEP --out DIR --shard i/N)");
    }
    if (fs::equivalent(dir, out)) continue;
    if (!fs::exists(fs::path(dir) / "sweep.json")) {
      throw InputError("--merge: " + dir +
                       ": not a sweep folder (no sweep.json; expected the "
                       "--out folder of a shard of " +
                       spec.path + ")");
    }
    CheckSweepRecord(
        dir, spec,
        "merge only folders of the same sweep (--merge " + dir + ")");
    sources.push_back(dir);
  }
  std::vector<size_t> copied(sources.size(), 0);
  for (const SweepCell& c : cells) {
    const std::string target = CellDir(out, c);
    if (CellDone(target)) continue;
    std::optional<size_t> done_in, failed_in;
    for (size_t k = 0; k < sources.size() && !done_in; ++k) {
      const std::string dir = CellDir(sources[k], c);
      if (CellDone(dir)) {
        done_in = k;
      } else if (!failed_in && fs::exists(fs::path(dir) / "error.txt")) {
        failed_in = k;
      }
    }
    std::optional<size_t> source = done_in;
    if (!source && failed_in && !fs::exists(fs::path(target) / "error.txt")) {
      source = failed_in;
    }
    if (!source) continue;
    const fs::path temporary =
        fs::path(out) / "cells" / ("." + c.id + ".merging");
    fs::remove_all(temporary);
    fs::create_directories(temporary.parent_path());
    fs::copy(CellDir(sources[*source], c), temporary,
             fs::copy_options::recursive);
    fs::remove_all(target);
    fs::rename(temporary, target);
    ++copied[*source];
  }
  if (log != nullptr) {
    for (size_t k = 0; k < sources.size(); ++k) {
      *log << "sweep: merge: " << copied[k]
           << (copied[k] == 1 ? " cell" : " cells") << " from " << sources[k]
           << std::endl;
    }
  }
}

// "i/N" -> (i, N).
std::pair<size_t, size_t> ParseShard(const std::string& text) {
  const size_t slash = text.find('/');
  const std::string i = text.substr(0, slash);
  const std::string n =
      slash == std::string::npos ? std::string() : text.substr(slash + 1);
  if (!IsUnsignedInteger(i) || !IsUnsignedInteger(n) || std::stoull(n) == 0 ||
      std::stoull(i) >= std::stoull(n)) {
    throw InputError("--shard: '" + text +
                     "' is not a shard (accepted: i/N with 0 <= i < N, e.g. "
                     "0/4)");
  }
  return {std::stoull(i), std::stoull(n)};
}

}  // namespace

SweepSpec ReadSweepSpec(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw InputError(path +
                     ": cannot open the sweep file (it is missing or "
                     "not readable)");
  } catch (const YAML::Exception& e) {
    throw InputError(path + ": invalid YAML: " + e.what());
  }
  if (!root.IsMap()) {
    throw InputError(path +
                     ": a sweep file is a mapping with keys config, "
                     "parameters and (optionally) plan_args");
  }
  SweepSpec spec;
  spec.path = path;
  // Node conversions (e.g. a key that is a list) throw YAML exceptions.
  try {
    std::set<std::string> seen;
    for (const auto& kv : root) {
      const std::string key = kv.first.as<std::string>();
      if (!seen.insert(key).second) {
        throw InputError(path + ": " + key + ": the key appears twice");
      }
      const YAML::Node& value = kv.second;
      if (key == "config") {
        if (!value.IsScalar() || value.Scalar().empty()) {
          throw InputError(path +
                           ": config: expected the path of an "
                           "experiment config");
        }
        spec.config = value.Scalar();
      } else if (key == "parameters") {
        if (value.IsNull()) continue;
        if (!value.IsMap()) {
          throw InputError(path +
                           ": parameters: expected a mapping of key "
                           "paths to lists of values, e.g. planner.k: "
                           "[5, 10]");
        }
        std::set<std::string> keys;
        for (const auto& p : value) {
          SweepParameter param;
          param.key = p.first.as<std::string>();
          const std::string where = path + ": parameters." + param.key;
          if (!keys.insert(param.key).second) {
            throw InputError(where + ": the key appears twice");
          }
          if (param.key.empty() ||
              param.key.find_first_of("= \t") != std::string::npos) {
            throw InputError(where + ": not a config key path");
          }
          const YAML::Node& list = p.second;
          if (!list.IsSequence() || list.size() == 0) {
            throw InputError(where +
                             ": expected a non-empty list of values, e.g. [1, "
                             "2]");
          }
          for (const auto& v : list) {
            if (v.IsNull()) throw InputError(where + ": a value is empty");
            param.values.push_back(YamlText(v));
          }
          std::set<std::string> distinct(param.values.begin(),
                                         param.values.end());
          if (distinct.size() != param.values.size()) {
            throw InputError(where + ": a value appears twice");
          }
          if (param.key == "seed") {
            for (const std::string& v : param.values) {
              if (!IsUnsignedInteger(v)) {
                throw InputError(where + ": '" + v +
                                 "' is not a seed (accepted: non-negative "
                                 "integers)");
              }
            }
          }
          spec.parameters.push_back(std::move(param));
        }
      } else if (key == "plan_args") {
        if (value.IsNull()) continue;
        if (!value.IsSequence()) {
          throw InputError(path +
                           ": plan_args: expected a list of plan "
                           "options, e.g. [--no-figures]");
        }
        for (const auto& a : value) {
          if (!a.IsScalar()) {
            throw InputError(path + ": plan_args: expected strings");
          }
          const std::string arg = a.Scalar();
          const std::string name = arg.substr(0, arg.find('='));
          if (name == "--out" || name == "-o" || name == "--set" ||
              name == "--seed") {
            throw InputError(path + ": plan_args: " + name +
                             " is set by the sweep for every cell (use "
                             "parameters for config keys and seeds)");
          }
          spec.plan_args.push_back(arg);
        }
      } else {
        throw InputError(
            path + ": " + key + ": unknown key" +
            DidYouMean(key, {"config", "parameters", "plan_args"}) +
            " (accepted: config, parameters, plan_args)");
      }
    }
  } catch (const YAML::Exception& e) {
    throw InputError(path + ": " + e.what());
  }
  if (spec.config.empty()) {
    throw InputError(path +
                     ": config: missing required key (the experiment "
                     "config to sweep, relative to the sweep file)");
  }
  const fs::path config(spec.config);
  spec.config_path =
      (config.is_absolute() ? config : fs::path(path).parent_path() / config)
          .lexically_normal()
          .string();
  if (!fs::exists(spec.config_path)) {
    throw InputError(path + ": config: " + spec.config_path +
                     " does not exist");
  }
  return spec;
}

std::vector<SweepCell> SweepCells(const SweepSpec& spec) {
  size_t count = 1;
  for (const SweepParameter& p : spec.parameters) count *= p.values.size();
  const size_t width =
      std::max<size_t>(3, std::to_string(count == 0 ? 0 : count - 1).size());
  std::vector<SweepCell> cells(count);
  for (size_t i = 0; i < count; ++i) {
    SweepCell& c = cells[i];
    c.index = i;
    const std::string digits = std::to_string(i);
    c.id = std::string(width - digits.size(), '0') + digits;
    // Mixed radix, last key fastest.
    size_t rest = i;
    c.assignment.resize(spec.parameters.size());
    for (size_t k = spec.parameters.size(); k-- > 0;) {
      const SweepParameter& p = spec.parameters[k];
      c.assignment[k] = {p.key, p.values[rest % p.values.size()]};
      rest /= p.values.size();
    }
  }
  return cells;
}

void ValidateSweepCells(const SweepSpec& spec,
                        const std::vector<SweepCell>& cells) {
  for (const SweepCell& c : cells) {
    std::vector<std::string> overrides;
    for (const auto& [key, value] : c.assignment) {
      overrides.push_back(key + "=" + value);
    }
    try {
      (void)LoadExperimentInput(spec.config_path, overrides);
    } catch (const InputError& e) {
      throw InputError(spec.path + ": cell " + c.id + " (" + CellOverrides(c) +
                       "): " + e.what());
    }
  }
}

std::vector<std::string> PlanArguments(const SweepSpec& spec,
                                       const SweepCell& cell,
                                       const std::string& cell_dir,
                                       int threads) {
  std::vector<std::string> args = {"plan", spec.config_path, "--out", cell_dir};
  for (const auto& [key, value] : cell.assignment) {
    if (key == "seed") {
      args.push_back("--seed");
      args.push_back(value);
    } else {
      args.push_back("--set");
      args.push_back(key + "=" + value);
    }
  }
  args.insert(args.end(), spec.plan_args.begin(), spec.plan_args.end());
  const bool threads_given =
      std::any_of(spec.plan_args.begin(), spec.plan_args.end(),
                  [](const std::string& a) {
                    return a.substr(0, a.find('=')) == "--threads";
                  });
  if (threads > 0 && !threads_given) {
    args.push_back("--threads");
    args.push_back(std::to_string(threads));
  }
  return args;
}

namespace {

// Writes results.csv and the summaries, then the line that counts the
// cells by status. Returns kExitOk when every cell is ok, else
// kExitSweepIncomplete.
int WriteReportsAndCount(const std::string& dir, const SweepSpec& spec,
                         const std::vector<SweepCell>& cells,
                         std::ostream& out) {
  const std::vector<CellOutcome> outcomes = WriteReports(dir, spec, cells);
  size_t counts[4] = {0, 0, 0, 0};
  for (const CellOutcome& o : outcomes) ++counts[static_cast<int>(o.status)];
  out << "sweep: " << cells.size() << " cells: " << counts[0] << " ok, "
      << counts[1] << " failed, " << counts[2] << " missing";
  if (counts[3] > 0) out << ", " << counts[3] << " interrupted";
  out << "; " << (fs::path(dir) / "results.csv").string() << "\n";
  return counts[0] == cells.size() ? kExitOk : kExitSweepIncomplete;
}

}  // namespace

int RunSweep(const SweepArgs& args, std::ostream& out, std::ostream& err) {
  if (args.jobs < 1) {
    throw InputError("--jobs: " + std::to_string(args.jobs) +
                     " is out of range (accepted: 1 or more)");
  }
  if (!args.merge && !args.merge_from.empty()) {
    throw InputError("shard folders to gather are given with --merge DIR...");
  }
  if (args.merge && !args.shard.empty()) {
    throw InputError("--merge gathers every cell: it takes no --shard");
  }
  if (args.merge && args.list) {
    throw InputError("--merge and --list exclude each other");
  }
  const SweepSpec spec = ReadSweepSpec(args.sweep_file);
  const std::vector<SweepCell> cells = SweepCells(spec);
  std::vector<const SweepCell*> selected;
  std::optional<std::pair<size_t, size_t>> shard;
  if (!args.shard.empty()) shard = ParseShard(args.shard);
  for (const SweepCell& c : cells) {
    if (!shard || c.index % shard->second == shard->first) {
      selected.push_back(&c);
    }
  }

  if (args.list) {
    // As a run does (every cell, not only the shard's): --list is how a
    // sweep is checked before it is submitted.
    ValidateSweepCells(spec, cells);
    for (const SweepCell* c : selected) {
      out << c->id << " " << CellOverrides(*c) << "\n";
    }
    return kExitOk;
  }
  if (args.out.empty()) throw InputError("--out: the sweep folder is required");

  if (args.merge) {
    RecordOrCheckSweep(args.out, spec, cells);
    GatherCells(args.merge_from, args.out, spec, cells,
                args.quiet ? nullptr : &err);
    return WriteReportsAndCount(args.out, spec, cells, out);
  }

  // Everything is checked before anything runs.
  ValidateSweepCells(spec, cells);
  RecordOrCheckSweep(args.out, spec, cells);
  const std::string binary = args.binary.empty()
                                 ? fs::read_symlink("/proc/self/exe").string()
                                 : args.binary;

  std::vector<const SweepCell*> todo;
  for (const SweepCell* c : selected) {
    if (!CellDone(CellDir(args.out, *c))) todo.push_back(c);
  }
  if (!args.quiet) {
    err << "sweep: " << cells.size() << " cells";
    if (shard) {
      err << ", shard " << shard->first << "/" << shard->second << ": "
          << selected.size();
    }
    err << "; " << (selected.size() - todo.size()) << " done, " << todo.size()
        << " to run with " << args.jobs << (args.jobs == 1 ? " job" : " jobs")
        << std::endl;
  }

  std::atomic<size_t> next{0};
  std::atomic<size_t> finished{0};
  std::atomic<size_t> failed{0};
  std::atomic<size_t> interrupted{0};
  std::mutex mutex;  // err, first_exception
  std::exception_ptr first_exception;
  // Cells in parallel share the cores (plan's results do not depend on its
  // thread count, only its times).
  const int cell_threads =
      args.jobs > 1 ? std::max(1, AvailableCores() / args.jobs) : 0;
  const size_t threads =
      std::min<size_t>(static_cast<size_t>(args.jobs), todo.size());
  CellGroups groups(threads);
  auto worker = [&](size_t t) {
    while (!StopRequested()) {
      const size_t k = next++;
      if (k >= todo.size()) return;
      const SweepCell& c = *todo[k];
      const auto start = std::chrono::steady_clock::now();
      std::string what;
      try {
        what = RunCell(binary, spec, c, CellDir(args.out, c), cell_threads,
                       groups.slot(t));
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!first_exception) first_exception = std::current_exception();
        next = todo.size();  // the environment is broken: start no more
        return;
      }
      const double seconds = std::chrono::duration<double>(
                                 std::chrono::steady_clock::now() - start)
                                 .count();
      if (what == kCellInterrupted) {
        ++interrupted;
      } else if (!what.empty()) {
        ++failed;
      }
      const size_t n = ++finished;
      if (!args.quiet) {
        std::lock_guard<std::mutex> lock(mutex);
        char time[32];
        std::snprintf(time, sizeof time, "%.2f s", seconds);
        err << "[" << n << "/" << todo.size() << "] cell " << c.id << " ("
            << CellOverrides(c) << "): "
            << (what.empty()               ? std::string("ok")
                : what == kCellInterrupted ? what
                                           : "FAILED, " + what + ", see " +
                                                 CellDir(args.out, c) +
                                                 "/error.txt")
            << ", " << time << std::endl;
      }
    }
  };
  std::vector<std::thread> pool;
  for (size_t t = 0; t < threads; ++t) pool.emplace_back(worker, t);
  for (std::thread& t : pool) t.join();
  if (first_exception) std::rethrow_exception(first_exception);

  if (shard) {
    out << "sweep: shard " << shard->first << "/" << shard->second << ": "
        << todo.size() - failed << " cells run, " << failed << " failed, "
        << selected.size() - todo.size()
        << " already done; when every shard has finished, write the "
           "reports with: coverwalk sweep "
        << args.sweep_file << " --out " << args.out << " --merge\n";
  } else {
    (void)WriteReportsAndCount(args.out, spec, cells, out);
  }
  if (StopRequested()) {
    out << "sweep: interrupted by " << StopSignalName(StopSignal()) << ": "
        << finished - interrupted << " of " << todo.size()
        << " cells finished; run the same command again to run the rest\n";
    return kExitInterrupted;
  }
  return failed > 0 ? kExitSweepIncomplete : kExitOk;
}

void RegisterSweepCommand(CLI::App& app, CommandAction* action) {
  auto args = std::make_shared<SweepArgs>();
  CLI::App* sub = app.add_subcommand(
      "sweep",
      "Run `plan` over the Cartesian product of a sweep file's parameters: "
      "resumable, shardable, with results.csv and summary tables");
  sub->add_option("sweep", args->sweep_file,
                  "Sweep file (.yaml): config, parameters, plan_args")
      ->required();
  sub->add_option("-o,--out", args->out,
                  "Sweep folder: DIR/cells/<id>/ per cell, results.csv, "
                  "summary.md, summary.csv, sweep.json");
  sub->add_option("-j,--jobs", args->jobs, "Cells run at once (default 1)");
  sub->add_flag("--list", args->list,
                "Check every cell's overrides, print the cells and exit");
  sub->add_option("--shard", args->shard,
                  "Run only the cells with index % N == i (i/N, 0-based: "
                  "0 <= i < N)");
  CLI::Option* merge =
      sub->add_option("--merge", args->merge_from,
                      "Run nothing: gather the cells of --out and of each "
                      "shard folder DIR into --out and write the reports "
                      "(exit 4 while cells are missing or failed)")
          ->expected(0, CLI::detail::expected_max_vector_size)
          ->type_name("[DIR]");
  sub->add_flag("-q,--quiet", args->quiet, "No progress lines on stderr");
  sub->callback([args, action, merge] {
    // A bare --merge gives one empty value.
    args->merge = merge->count() > 0;
    std::erase(args->merge_from, std::string());
    *action = [args] { return RunSweep(*args, std::cout, std::cerr); };
  });
}

}  // namespace coverwalk
