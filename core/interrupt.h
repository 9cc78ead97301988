// Stop requests: SIGINT / SIGTERM during a long command stop its searches at
// the next safe point instead of killing the process.
//
// The request is one process-wide flag. InterruptHandler (RAII, installed by
// the `plan`, `solve` and `sweep` verbs) sets it on the first SIGINT or
// SIGTERM and prints one line on stderr; a second signal restores the
// default action and re-raises it, so the process dies at once (files are
// written atomically, so none is left half-written). The searches poll
// StopRequested() where they poll their time limits: the roadmap builder
// between batches, the branch-and-cut between nodes and cut rounds (its
// status becomes kInterrupted), each keeping what it has found.
#pragma once

namespace coverwalk {

// True once a stop was requested (async-signal-safe to set, cheap to poll).
bool StopRequested();
// The signal that requested the stop, or 0 (RequestStop from code: -1).
int StopSignal();
// Requests a stop from code (tests, language bindings); sig as StopSignal.
void RequestStop(int sig = -1);
// Forgets the request (tests; a verb's handler does it when it ends).
void ClearStopRequest();
// "SIGINT", "SIGTERM", or "a stop request".
const char* StopSignalName(int sig);

class InterruptHandler {
 public:
  // Installs the handlers for SIGINT and SIGTERM unless they are ignored
  // (nohup) or handled by someone else; clears an earlier request.
  InterruptHandler();
  // Restores the previous handlers and clears the request.
  ~InterruptHandler();
  InterruptHandler(const InterruptHandler&) = delete;
  InterruptHandler& operator=(const InterruptHandler&) = delete;
};

}  // namespace coverwalk
