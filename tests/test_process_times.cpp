// CPU times of this process, of another one and of the machine (process_times.h): the process
// clock and /proc/<pid>/stat agree, a process's state is read past a command name with spaces and
// parentheses, an ended child is a zombie until reaped and then gone, and the machine's counters
// grow with the CPU time this process spends.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <string>
#include <thread>

#include "eisp/process_times.h"

namespace eisp {
namespace {

// Spends `seconds` of this process's CPU time (by its own clock), within 10 s of wall time.
void spin_for(double seconds) {
  const double until = process_cpu_seconds() + seconds;
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  volatile double sink = 0;
  while (process_cpu_seconds() < until && std::chrono::steady_clock::now() < give_up) sink = sink + 1;
  ASSERT_GE(process_cpu_seconds(), until) << "not given the CPU for " << seconds << " s in 10 s";
}

// Whether process `pid` is seen in `state` within 10 s.
bool reaches(pid_t pid, char state) {
  for (int i = 0; i < 1000; ++i) {
    const auto stat = process_stat(pid);
    if (stat && stat->state == state) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

TEST(ProcessTimes, TheProcessClockAndProcStatAgree) {
  const auto before = process_stat(::getpid());
  ASSERT_TRUE(before.has_value());
  EXPECT_EQ(before->state, 'R');  // (this thread is reading it)
  const double clock_before = process_cpu_seconds();
  spin_for(0.2);
  const auto after = process_stat(::getpid());
  ASSERT_TRUE(after.has_value());
  const double tick = clock_tick_ms() / 1000;
  const double by_clock = process_cpu_seconds() - clock_before, by_stat = after->cpu_seconds - before->cpu_seconds;
  EXPECT_GE(by_clock, 0.2);
  // /proc counts whole ticks: two of rounding at most (one at each end), and its sampling drifts
  // from the clock by a few more on a loaded VM.
  EXPECT_NEAR(by_stat, by_clock, 5 * tick);
}

TEST(ProcessTimes, AStateIsReadPastACommandNameWithSpacesAndParentheses) {
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::prctl(PR_SET_NAME, "a) R (b c");  // a naive reader takes "R" or "(b" for the state
    for (;;) ::pause();
  }
  // The name is set, then the child sleeps in pause().
  std::string comm;
  for (int i = 0; i < 1000 && comm != "a) R (b c"; ++i) {
    std::ifstream in("/proc/" + std::to_string(pid) + "/comm");
    std::getline(in, comm);
    if (comm != "a) R (b c") std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_EQ(comm, "a) R (b c");
  EXPECT_TRUE(reaches(pid, 'S'));
  const auto stat = process_stat(pid);
  ASSERT_TRUE(stat.has_value());
  EXPECT_GE(stat->cpu_seconds, 0.0);
  EXPECT_LT(stat->cpu_seconds, 1.0);
  ::kill(pid, SIGKILL);
  // Ended and not yet reaped: a zombie; reaped: no such process.
  EXPECT_TRUE(reaches(pid, 'Z'));
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFSIGNALED(status));
  EXPECT_FALSE(process_stat(pid).has_value());
}

TEST(ProcessTimes, TheMachinesCountersGrowWithThisProcesssCpuTime) {
  const HostTimes before = host_times();
  ASSERT_TRUE(before.known);
  EXPECT_GT(before.ran_ms, 0.0);
  EXPECT_GE(before.stolen_ms, 0.0);
  spin_for(0.2);
  const HostTimes after = host_times();
  ASSERT_TRUE(after.known);
  // What this process ran is in what the machine ran (whole ticks of each CPU: one per CPU of
  // rounding at most).
  const double tick_ms = clock_tick_ms();
  const auto cpus = static_cast<double>(std::thread::hardware_concurrency());
  EXPECT_GE(after.ran_ms - before.ran_ms, 200 - cpus * tick_ms);
  EXPECT_GE(after.stolen_ms, before.stolen_ms);
  const auto share = stolen_since(before);
  ASSERT_TRUE(share.has_value());
  EXPECT_GE(*share, 0.0);
  EXPECT_LE(*share, 1.0);
  EXPECT_FALSE(stolen_since(HostTimes{}).has_value());  // an unknown reading gives none
}

}  // namespace
}  // namespace eisp
