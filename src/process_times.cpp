// See process_times.h.
#include "eisp/process_times.h"

#include <unistd.h>

#include <ctime>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>

namespace eisp {

double clock_tick_ms() {
  return 1000.0 / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

double process_cpu_seconds() {
  timespec ts{};
  ::clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

std::optional<ProcessStat> process_stat(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  const std::string stat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // "pid (command) state ...": the command may hold spaces and parentheses, so the fields are
  // counted from its last ')'. utime and stime are the 14th and 15th fields.
  const auto close = stat.rfind(')');
  if (close == std::string::npos) return std::nullopt;
  std::istringstream fields(stat.substr(close + 1));
  ProcessStat out;
  std::string skip;
  if (!(fields >> out.state)) return std::nullopt;
  for (int field = 4; field < 14; ++field) fields >> skip;
  double user = 0, system = 0;
  if (!(fields >> user >> system)) return std::nullopt;
  out.cpu_seconds = (user + system) * clock_tick_ms() / 1000;
  return out;
}

HostTimes host_times() {
  std::ifstream in("/proc/stat");
  std::string name;
  double field[8];  // user nice system idle iowait irq softirq steal
  HostTimes t;
  if (!(in >> name) || name != "cpu") return t;
  for (double& f : field)
    if (!(in >> f)) return t;
  t.ran_ms = (field[0] + field[1] + field[2] + field[5] + field[6]) * clock_tick_ms();
  t.stolen_ms = field[7] * clock_tick_ms();
  t.known = true;
  return t;
}

std::optional<double> stolen_since(const HostTimes& before) {
  const HostTimes now = host_times();
  const double wanted = (now.ran_ms - before.ran_ms) + (now.stolen_ms - before.stolen_ms);
  if (!before.known || !now.known || !(wanted > 0)) return std::nullopt;
  return (now.stolen_ms - before.stolen_ms) / wanted;
}

}  // namespace eisp
