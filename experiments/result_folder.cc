#include "experiments/result_folder.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <system_error>
#include <utility>

#include "core/errors.h"
#include "experiments/json_files.h"
#include "experiments/plot_command.h"
#include "experiments/result_files.h"
#include "experiments/view_command.h"

namespace coverwalk {
namespace {

namespace fs = std::filesystem;

constexpr const char* kMarkerHeader = "coverwalk-run 1";

// What `plan` wrote before summary.json listed its files (plan_command.h).
constexpr const char* kLegacyPlanFiles[] = {
    "graph.cwg",           "walk.csv",          "walk_approx.csv",
    "walk_exact.csv",      "walk_arcs.csv",     "coverage.csv",
    "structure_nodes.csv", "roadmap_nodes.csv", "roadmap_edges.csv",
    "structure.ply",       "mesh.obj",          "roadmap.ply",
    "walk_approx.ply",     "walk_exact.ply"};

// The first `count` lines of a file, each with its newline ("" when it
// cannot be read).
std::string FirstLines(const fs::path& path, int count) {
  std::ifstream in(path, std::ios::binary);
  std::string lines;
  std::string line;
  for (int i = 0; i < count && std::getline(in, line); ++i) {
    lines += line + "\n";
  }
  return lines;
}

// A relative path inside the folder: not empty, not absolute, no "..".
bool IsInside(const std::string& relative) {
  if (relative.empty()) return false;
  const fs::path p(relative);
  if (p.is_absolute() || p.has_root_name()) return false;
  for (const fs::path& part : p) {
    if (part == "..") return false;
  }
  return true;
}

// The files of `dir` (relative, generic form), sub-folders walked, not
// followed through symlinks; folders themselves are not listed.
std::vector<std::string> ListFiles(const fs::path& dir) {
  std::vector<std::string> files;
  std::error_code ec;
  fs::recursive_directory_iterator it(dir, ec);
  if (ec) {
    throw InputError("--out " + dir.string() +
                     ": cannot list the folder: " + ec.message());
  }
  for (const fs::recursive_directory_iterator end; it != end;
       it.increment(ec)) {
    if (ec) {
      throw InputError("--out " + dir.string() +
                       ": cannot list the folder: " + ec.message());
    }
    if (it->symlink_status().type() == fs::file_type::directory) continue;
    files.push_back(it->path().lexically_relative(dir).generic_string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// The files a plan summary lists; false when `path` is not a plan summary.
bool SummaryFileList(const fs::path& path, std::set<std::string>* files) {
  nlohmann::ordered_json root;
  try {
    root = ReadJsonFile(path.string());
  } catch (const InputError&) {
    return false;
  }
  // find() on a document that is not an object finds nothing.
  const auto format = root.find("format");
  if (format == root.end() || *format != "coverwalk-plan-summary") {
    return false;
  }
  const auto list = root.find("files");
  if (list == root.end()) {
    files->insert(std::begin(kLegacyPlanFiles), std::end(kLegacyPlanFiles));
    return true;
  }
  if (!list->is_array()) return false;
  for (const nlohmann::ordered_json& f : *list) {
    if (f.is_string() && IsInside(f.get<std::string>())) {
      files->insert(f.get<std::string>());
    }
  }
  return true;
}

// The files a marker lists; false when `path` is not a marker.
bool MarkerFileList(const fs::path& path, std::set<std::string>* files) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  if (!std::getline(in, line) || line != kMarkerHeader) return false;
  while (std::getline(in, line)) {
    if (IsInside(line)) files->insert(line);
  }
  return true;
}

// A leftover temporary of `owned`: "<owned>.tmp" or "<owned>.tmp.<digits>".
bool IsTemporaryOf(const std::string& file,
                   const std::set<std::string>& owned) {
  const size_t at = file.rfind(".tmp");
  if (at == std::string::npos) return false;
  const std::string rest = file.substr(at + 4);
  if (!rest.empty()) {
    if (rest[0] != '.' || rest.size() == 1) return false;
    for (size_t i = 1; i < rest.size(); ++i) {
      if (!std::isdigit(static_cast<unsigned char>(rest[i]))) return false;
    }
  }
  return owned.count(file.substr(0, at)) > 0;
}

// log.txt and error.txt as `coverwalk sweep` writes them in a cell folder.
bool IsSweepCellFile(const fs::path& dir, const std::string& file) {
  if (file == "log.txt") {
    return FirstLines(dir / file, 1).rfind("# coverwalk sweep: attempt", 0) ==
           0;
  }
  if (file == "error.txt") {
    const std::string lines = FirstLines(dir / file, 2);
    return lines.find("\nlast lines of log.txt:\n") != std::string::npos;
  }
  return false;
}

}  // namespace

ResultFolder ResultFolder::Prepare(const std::string& dir) {
  EnsureDirectory(dir);
  ResultFolder folder(dir);
  const fs::path root(dir);
  const std::vector<std::string> entries = ListFiles(root);

  std::set<std::string> owned;
  bool earlier_run = false;
  if (fs::exists(root / kSummary) && SummaryFileList(root / kSummary, &owned)) {
    earlier_run = true;
  }
  if (fs::exists(root / kMarker) && MarkerFileList(root / kMarker, &owned)) {
    earlier_run = true;
  }
  // A marker's own temporaries are coverwalk's even when it never got to
  // rename one into place.
  owned.insert(kMarker);
  if (earlier_run) {
    owned.insert({kSummary, kSummaryDraft});
    for (const std::string& f : PlanFigureFiles()) owned.insert(f);
    owned.insert(kViewerFile);  // `coverwalk view DIR` may have written it
  }

  std::vector<std::string> to_remove;
  std::vector<std::string> foreign;
  for (const std::string& file : entries) {
    if (owned.count(file) > 0 || IsTemporaryOf(file, owned)) {
      if (file != kMarker) to_remove.push_back(file);
    } else if (!IsSweepCellFile(root, file)) {
      foreign.push_back(file);
    }
  }
  if (!foreign.empty()) {
    std::string others;
    if (foreign.size() > 1) {
      others = " (and " + std::to_string(foreign.size() - 1) + " other file" +
               (foreign.size() > 2 ? "s" : "") + ")";
    }
    throw InputError(
        "--out " + dir + ": the folder holds " + foreign.front() + others +
        ", which no coverwalk plan run recorded writing there; coverwalk "
        "writes only into a new or empty folder or over an earlier run's "
        "files (listed in its summary.json or " +
        kMarker + "): choose another folder, or move the file away");
  }

  // The marker first, listing what is about to go: a run killed while
  // cleaning up leaves a folder the next run can clean.
  folder.files_ = to_remove;
  folder.WriteMarker();
  folder.files_.clear();
  std::stable_partition(to_remove.begin(), to_remove.end(),
                        [](const std::string& f) { return f == kSummary; });
  for (const std::string& file : to_remove) {
    std::error_code ec;
    fs::remove(root / file, ec);
    if (ec) {
      throw InputError("--out " + dir + ": cannot remove " + file +
                       " of an earlier run: " + ec.message());
    }
  }
  std::error_code ec;
  if (fs::is_directory(root / "figures", ec) &&
      fs::is_empty(root / "figures", ec)) {
    fs::remove(root / "figures", ec);
  }
  std::sort(to_remove.begin(), to_remove.end());
  folder.removed_ = std::move(to_remove);
  folder.WriteMarker();
  return folder;
}

std::string ResultFolder::Path(std::string_view relative) const {
  return dir_ + "/" + std::string(relative);
}

void ResultFolder::WriteMarker() const {
  std::string text = std::string(kMarkerHeader) + "\n";
  for (const std::string& f : files_) text += f + "\n";
  WriteFileAtomically(Path(kMarker), text);
}

void ResultFolder::Record(std::string_view relative) {
  const std::string file(relative);
  if (std::find(files_.begin(), files_.end(), file) != files_.end()) return;
  files_.push_back(file);
  WriteMarker();
}

void ResultFolder::Write(std::string_view relative, std::string_view content) {
  Record(relative);
  WriteFileAtomically(Path(relative), content);
}

void ResultFolder::Remove(std::string_view relative) {
  std::error_code ec;
  fs::remove(Path(relative), ec);
}

std::vector<std::string> ResultFolder::SummaryFiles() const {
  std::vector<std::string> files;
  for (const std::string& f : files_) {
    std::error_code ec;
    if (fs::exists(Path(f), ec)) files.push_back(f);
  }
  files.push_back(kSummary);
  return files;
}

void ResultFolder::Finish(std::string_view summary_json) {
  WriteFileAtomically(Path(kSummary), summary_json);
  std::error_code ec;
  fs::remove(Path(kMarker), ec);
}

}  // namespace coverwalk
