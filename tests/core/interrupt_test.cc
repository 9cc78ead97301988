// Stop requests (core/interrupt.h): the first SIGINT / SIGTERM only sets the
// flag, a second one ends the process, handlers are restored afterwards, and
// a signal someone ignores (nohup) stays ignored.
#include "core/interrupt.h"

#include <gtest/gtest.h>
#include <signal.h>

namespace coverwalk {
namespace {

TEST(Interrupt, FirstSignalRequestsAStopAndTheProcessGoesOn) {
  for (const int sig : {SIGINT, SIGTERM}) {
    InterruptHandler handler;
    EXPECT_FALSE(StopRequested());
    raise(sig);
    EXPECT_TRUE(StopRequested());
    EXPECT_EQ(StopSignal(), sig);
  }
  EXPECT_STREQ(StopSignalName(SIGINT), "SIGINT");
  EXPECT_STREQ(StopSignalName(SIGTERM), "SIGTERM");
}

TEST(Interrupt, SecondSignalEndsTheProcessAtOnce) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        InterruptHandler handler;
        raise(SIGINT);
        raise(SIGINT);
        _exit(0);  // not reached
      },
      ::testing::KilledBySignal(SIGINT), "SIGINT: stopping");
}

TEST(Interrupt, HandlerEndRestoresTheDefaultAndClearsTheRequest) {
  {
    InterruptHandler handler;
    raise(SIGTERM);
    EXPECT_TRUE(StopRequested());
  }
  EXPECT_FALSE(StopRequested());
  struct sigaction now = {};
  ASSERT_EQ(sigaction(SIGTERM, nullptr, &now), 0);
  EXPECT_EQ(now.sa_handler, SIG_DFL);
}

TEST(Interrupt, IgnoredSignalStaysIgnored) {
  struct sigaction ignore = {}, old = {};
  ignore.sa_handler = SIG_IGN;
  sigemptyset(&ignore.sa_mask);
  ASSERT_EQ(sigaction(SIGTERM, &ignore, &old), 0);
  {
    InterruptHandler handler;
    raise(SIGTERM);
    EXPECT_FALSE(StopRequested());
  }
  struct sigaction now = {};
  ASSERT_EQ(sigaction(SIGTERM, nullptr, &now), 0);
  EXPECT_EQ(now.sa_handler, SIG_IGN);
  sigaction(SIGTERM, &old, nullptr);
}

TEST(Interrupt, RequestStopFromCodeIsSeenAndCleared) {
  RequestStop();
  EXPECT_TRUE(StopRequested());
  EXPECT_EQ(StopSignal(), -1);
  EXPECT_STREQ(StopSignalName(StopSignal()), "a stop request");
  ClearStopRequest();
  EXPECT_FALSE(StopRequested());
}

}  // namespace
}  // namespace coverwalk
