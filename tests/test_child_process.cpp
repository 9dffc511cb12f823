// The child process the MILP backend solves in (child_process.h): its messages arrive whole and in
// order, a child still working at its deadline is killed there, a child's exception and a child's
// death become errors of the caller, the child holds none of the caller's descriptors, and of
// stdout it writes its own output, not the caller's buffered output.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "eisp/planning/planners/child_process.h"
#include "eisp/process_times.h"

namespace eisp {
namespace {

using Clock = std::chrono::steady_clock;

Clock::time_point in_seconds(double s) {
  return Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

// Seconds since `start`.
double since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// True once process `pid` has ended (gone, or a zombie not yet reaped), looked at for up to 10 s.
bool ended(pid_t pid) {
  for (int i = 0; i < 1000; ++i) {
    if (::kill(pid, 0) != 0 && errno == ESRCH) return true;
    const auto stat = process_stat(pid);
    if (stat && stat->state == 'Z') return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

TEST(ChildProcess, ItsMessagesArriveWholeAndInOrder) {
  // The last one is larger than a pipe's buffer (64 KiB), so it arrives in many reads.
  std::vector<std::int32_t> large(100'000);
  for (std::size_t i = 0; i < large.size(); ++i) large[i] = static_cast<std::int32_t>(i * 7 - 3);
  const ChildResult r = run_in_child(
      [&](const ChildPipe& pipe) {
        pipe.send(MessageWriter().put(42).put(-1.5).bytes());
        pipe.send(MessageWriter().bytes());  // an empty message is one too
        pipe.send(MessageWriter().put(std::int64_t{1} << 40).put_all(std::span<const std::int32_t>(large)).bytes());
      },
      in_seconds(60));
  EXPECT_TRUE(r.finished);
  ASSERT_EQ(r.messages.size(), 3u);
  MessageReader first(r.messages[0]);
  EXPECT_EQ(first.get<int>(), 42);
  EXPECT_EQ(first.get<double>(), -1.5);
  EXPECT_THROW(first.get<char>(), std::runtime_error);  // nothing more in it
  EXPECT_TRUE(r.messages[1].empty());
  MessageReader third(r.messages[2]);
  EXPECT_EQ(third.get<std::int64_t>(), std::int64_t{1} << 40);
  EXPECT_EQ(third.get_all<std::int32_t>(), large);
}

TEST(ChildProcess, WorkInTheChildLeavesTheCallersMemoryAsItWas) {
  int value = 1;
  const ChildResult r = run_in_child(
      [&](const ChildPipe& pipe) {
        value = 2;
        pipe.send(MessageWriter().put(value).bytes());
      },
      in_seconds(60));
  ASSERT_EQ(r.messages.size(), 1u);
  EXPECT_EQ(MessageReader(r.messages[0]).get<int>(), 2);
  EXPECT_EQ(value, 1);
}

TEST(ChildProcess, AChildStillWorkingAtItsDeadlineIsKilledThereWithWhatItSentSoFar) {
  const auto start = Clock::now();
  const ChildResult r = run_in_child(
      [](const ChildPipe& pipe) {
        pipe.send(MessageWriter().put(::getpid()).bytes());
        std::this_thread::sleep_for(std::chrono::seconds(120));
        pipe.send(MessageWriter().put(0).bytes());
      },
      in_seconds(0.3));
  const double waited = since(start);
  EXPECT_FALSE(r.finished);
  ASSERT_EQ(r.messages.size(), 1u);
  // Returned at its deadline, not after the child's sleep (a property, with a margin of 100x).
  EXPECT_GE(waited, 0.3);
  EXPECT_LT(waited, 30.0);
  const auto pid = MessageReader(r.messages[0]).get<pid_t>();
  ASSERT_TRUE(ended(pid));
  // The next call reaps it: then there is no such process.
  run_in_child([](const ChildPipe&) {}, in_seconds(60));
  EXPECT_NE(::kill(pid, 0), 0);
  EXPECT_EQ(errno, ESRCH);
}

// Spins for `seconds` of wall time.
void spin(double seconds) {
  const auto end = in_seconds(seconds);
  volatile std::uint64_t x = 0;
  while (Clock::now() < end) x = x + 1;
}

TEST(ChildProcess, ItsCpuTimeIsReportedWhetherItFinishedOrWasKilled) {
  // A one-thread child uses no more CPU than the wall time around the call (whole clock ticks:
  // one more at most for user and for system time), and some of it (a host may steal the rest).
  constexpr double kTicks = 0.02;
  auto start = Clock::now();
  const ChildResult done = run_in_child([](const ChildPipe&) { spin(0.2); }, in_seconds(60));
  const double done_wall = since(start);
  ASSERT_TRUE(done.finished);
  EXPECT_LE(done.cpu_seconds, done_wall + kTicks);
  EXPECT_GE(done.cpu_seconds, 0.02);
  // Killed at its deadline: the child spins on until the caller wakes to kill it, which on a busy
  // machine can be a while after the deadline, so the bound is the wall time, not the deadline.
  start = Clock::now();
  const ChildResult killed = run_in_child([](const ChildPipe&) { spin(60); }, in_seconds(0.5));
  const double killed_wall = since(start);
  ASSERT_FALSE(killed.finished);
  EXPECT_LE(killed.cpu_seconds, killed_wall + kTicks);
  EXPECT_LT(killed_wall, 30.0);  // it was killed, not left to spin its 60 s
  EXPECT_GE(killed.cpu_seconds, 0.05);
}

TEST(ChildProcess, AChildsExceptionIsThrownToTheCallerWithItsMessage) {
  try {
    run_in_child([](const ChildPipe&) { throw std::invalid_argument("cell (3, 4): no model"); }, in_seconds(60));
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "cell (3, 4): no model");
  }
}

TEST(ChildProcess, AChildThatDiesBeforeItsDeadlineIsAnErrorNamingTheSignal) {
  try {
    run_in_child([](const ChildPipe&) { ::raise(SIGKILL); }, in_seconds(60));
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("signal 9"), std::string::npos) << e.what();
  }
}

TEST(ChildProcess, TheChildHoldsNoneOfTheCallersDescriptorsButItsPipeAndTheStandardOnes) {
  std::FILE* file = std::tmpfile();
  ASSERT_NE(file, nullptr);
  const int fd = ::fileno(file);
  const ChildResult r = run_in_child(
      [&](const ChildPipe& pipe) {
        const bool open = ::fcntl(fd, F_GETFD) != -1;
        const bool standard = ::fcntl(2, F_GETFD) != -1;
        pipe.send(MessageWriter().put(open).put(standard).bytes());
      },
      in_seconds(60));
  std::fclose(file);
  ASSERT_EQ(r.messages.size(), 1u);
  MessageReader m(r.messages[0]);
  EXPECT_FALSE(m.get<bool>()) << "the caller's file is open in the child";
  EXPECT_TRUE(m.get<bool>()) << "stderr is closed in the child";
}

TEST(ChildProcess, ItWritesWhatItPrintedButNeverWhatTheCallerHadBuffered) {
  std::fflush(stdout);
  char path[] = "/tmp/eisp_child_stdout_XXXXXX";
  const int file = ::mkstemp(path);
  ASSERT_GE(file, 0);
  const int saved = ::dup(1);
  ::dup2(file, 1);
  std::fputs("caller,", stdout);  // no newline: still in stdout's buffer (line or fully buffered)
  run_in_child([](const ChildPipe&) { std::fputs("child,", stdout); }, in_seconds(60));
  std::fflush(stdout);
  ::dup2(saved, 1);
  ::close(saved);
  ::close(file);
  std::ifstream in(path);
  const std::string written((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::remove(path);
  EXPECT_EQ(written, "child,caller,");
}

TEST(ChildProcess, AMessageShorterThanWhatIsReadIsAnError) {
  MessageWriter w;
  w.put(std::uint64_t{5}).put(std::int32_t{1});  // says 5 values, holds 1
  MessageReader m(w.bytes());
  EXPECT_THROW(m.get_all<std::int32_t>(), std::runtime_error);
}

}  // namespace
}  // namespace eisp
