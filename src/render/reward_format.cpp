// Short reward labels (see reward_format.h).
#include "eisp/render/reward_format.h"

#include <cmath>
#include <cstdio>

namespace eisp::render {

std::string format_reward(double value) {
  if (std::isnan(value)) return "";
  char buf[32];
  // Two decimals below 10 keep labels like 0.88 and 1.31 distinct; above 10 one is enough.
  std::snprintf(buf, sizeof buf, std::fabs(value) < 10 ? "%.2f" : "%.1f", value);
  std::string s = buf;
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  if (s == "-0") s = "0";
  return s;
}

}  // namespace eisp::render
