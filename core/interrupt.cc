#include "core/interrupt.h"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstring>

namespace coverwalk {

namespace {

std::atomic<int> g_stop_signal{0};
static_assert(std::atomic<int>::is_always_lock_free);

constexpr int kSignals[] = {SIGINT, SIGTERM};
struct sigaction g_previous[2];
bool g_installed[2] = {false, false};

void OnSignal(int sig) {
  int expected = 0;
  if (g_stop_signal.compare_exchange_strong(expected, sig)) {
    const char* line =
        sig == SIGINT
            ? "coverwalk: SIGINT: stopping at the next safe point and "
              "writing what was found (send it again to stop at once)\n"
            : "coverwalk: SIGTERM: stopping at the next safe point and "
              "writing what was found (send it again to stop at once)\n";
    // write(2) is async-signal-safe; a short write is of no consequence.
    [[maybe_unused]] const ssize_t n = write(STDERR_FILENO, line, strlen(line));
    return;
  }
  // The second signal: the default action, now.
  signal(sig, SIG_DFL);
  raise(sig);
}

}  // namespace

bool StopRequested() {
  return g_stop_signal.load(std::memory_order_relaxed) != 0;
}

int StopSignal() { return g_stop_signal.load(); }

void RequestStop(int sig) {
  int expected = 0;
  g_stop_signal.compare_exchange_strong(expected, sig == 0 ? -1 : sig);
}

void ClearStopRequest() { g_stop_signal.store(0); }

const char* StopSignalName(int sig) {
  if (sig == SIGINT) return "SIGINT";
  if (sig == SIGTERM) return "SIGTERM";
  return "a stop request";
}

InterruptHandler::InterruptHandler() {
  ClearStopRequest();
  for (int i = 0; i < 2; ++i) {
    struct sigaction old = {};
    if (sigaction(kSignals[i], nullptr, &old) != 0) continue;
    if ((old.sa_flags & SA_SIGINFO) != 0 || old.sa_handler != SIG_DFL) {
      continue;  // ignored (nohup) or someone else's
    }
    struct sigaction handler = {};
    handler.sa_handler = OnSignal;
    sigemptyset(&handler.sa_mask);
    handler.sa_flags = SA_RESTART;
    if (sigaction(kSignals[i], &handler, nullptr) == 0) {
      g_previous[i] = old;
      g_installed[i] = true;
    }
  }
}

InterruptHandler::~InterruptHandler() {
  for (int i = 0; i < 2; ++i) {
    if (g_installed[i]) sigaction(kSignals[i], &g_previous[i], nullptr);
    g_installed[i] = false;
  }
  ClearStopRequest();
}

}  // namespace coverwalk
