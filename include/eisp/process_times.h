// CPU time of this process, of another one, and of the machine (Linux: the process clock and
// /proc). The planners' child processes, the benchmarks and the timing tests read them here.
#pragma once

#include <sys/types.h>

#include <optional>

namespace eisp {

// The clock tick /proc counts CPU time in, in milliseconds (10 on most Linux systems).
double clock_tick_ms();

// This process's CPU time so far, all threads, in seconds.
double process_cpu_seconds();

// What /proc/<pid>/stat says of a process: its state ('R' running, 'S' sleeping, 'Z' ended and
// not yet reaped, ...) and its CPU time so far (user + system, whole clock ticks, in seconds).
// None when there is no such process (or no /proc).
struct ProcessStat {
  char state = '?';
  double cpu_seconds = 0;
};
std::optional<ProcessStat> process_stat(pid_t pid);

// The machine's CPU time so far, from the first line of /proc/stat, summed over its CPUs, in
// milliseconds: what its CPUs ran (user, nice, system, irq, softirq) and what the VM's host ran
// for others while they were waiting to run (steal). `known` is false where there is none.
struct HostTimes {
  double ran_ms = 0, stolen_ms = 0;
  bool known = false;
};
HostTimes host_times();
// The share of the CPU time wanted since `before` that the host stole; none when either reading
// is unknown or no time was wanted. Speed measured while it is high is the host's, not the code's.
std::optional<double> stolen_since(const HostTimes& before);

}  // namespace eisp
