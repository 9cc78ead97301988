// The output folder of one `plan` run and the files the run owns there, so
// that a run into a folder holding an earlier run's files removes exactly
// those (a later --mode approx run must not leave the earlier walk_exact.csv
// behind for the figures to draw), never a file coverwalk did not write,
// and so that the next run can clean up after a run that was killed.
//
// Bookkeeping (paths relative to DIR, '/'-separated):
//   DIR/.coverwalk-run  while a run is under way: the line "coverwalk-run 1",
//                       then one file per line, each listed before it is
//                       written (so a killed run's files, half-written
//                       temporaries included, are all listed);
//   DIR/summary.json    written last, atomically; its "files" array lists
//                       every file of the finished run, itself included.
//                       The marker is removed after it.
//
// The files of a folder that are an earlier run's:
//   - those listed in its summary.json's "files" (a coverwalk plan
//     summary; one without "files", written before the list existed, stands
//     for the plan contract's file names) and in its .coverwalk-run;
//   - when either exists: summary.json, summary.draft.json, the marker, and
//     the figures plot_results.py draws into a plan folder
//     (PlanFigureFiles(): `coverwalk plot DIR` may have drawn them after the
//     run), and viewer.html (`coverwalk view DIR` may have written it);
//   - the temporaries of those files that a killed writer leaves
//     (<file>.tmp, <file>.tmp.<pid>).
// A sweep cell's own files, log.txt and error.txt (recognised by the lines
// the sweep starts them with, experiments/sweep_command.h), belong to the
// sweep: they are neither refused nor removed. Empty sub-folders are
// ignored; figures/ is removed when the clean-up leaves it empty. Entries
// of a summary's or marker's list that are absolute or climb out of DIR
// ("..") are ignored: a list never makes coverwalk remove anything outside
// DIR.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace coverwalk {

class ResultFolder {
 public:
  static constexpr const char* kMarker = ".coverwalk-run";
  static constexpr const char* kSummary = "summary.json";
  // The summary as it stands before the figures: plot_results.py reads it
  // (--summary) while summary.json does not exist yet.
  static constexpr const char* kSummaryDraft = "summary.draft.json";

  // Makes `dir` ready for a new run and starts its marker: creates `dir`
  // when it does not exist; when it holds an earlier run's files (see
  // above), removes them (summary.json first, so that the folder stops
  // looking finished at once; the marker written before lists them, so a
  // run killed while cleaning up is cleaned up by the next). Throws
  // InputError, before removing anything, when `dir` is not a folder or
  // holds a file that is not an earlier run's, naming the folder and the
  // file.
  static ResultFolder Prepare(const std::string& dir);

  const std::string& dir() const { return dir_; }
  // The files of an earlier run that Prepare removed, sorted.
  const std::vector<std::string>& removed() const { return removed_; }
  // dir + "/" + relative.
  std::string Path(std::string_view relative) const;

  // Lists `relative` in the marker (rewritten atomically): call before the
  // file is written. Listing a file twice lists it once.
  void Record(std::string_view relative);
  // Record, then WriteFileAtomically.
  void Write(std::string_view relative, std::string_view content);
  // Removes a recorded file (a draft that is not part of the result).
  void Remove(std::string_view relative);

  // The recorded files that exist now, in the order they were recorded: the
  // "files" of the summary, with kSummary (not recorded) appended.
  std::vector<std::string> SummaryFiles() const;

  // Writes summary.json atomically (its "files": SummaryFiles()), then
  // removes the marker. The last write of the run.
  void Finish(std::string_view summary_json);

 private:
  explicit ResultFolder(std::string dir) : dir_(std::move(dir)) {}
  void WriteMarker() const;

  std::string dir_;
  std::vector<std::string> files_;  // recorded, in order
  std::vector<std::string> removed_;
};

}  // namespace coverwalk
