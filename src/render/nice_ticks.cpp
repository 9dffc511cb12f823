// Round-number axis ticks (see nice_ticks.h).
#include "eisp/render/nice_ticks.h"

#include <cmath>

namespace eisp::render {

std::vector<double> nice_ticks(double lo, double hi, int count) {
  std::vector<double> ticks;
  if (!(hi > lo) || count < 1) return {lo};
  const double raw = (hi - lo) / count;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  double step = power;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * power;
    if (step >= raw) break;
  }
  const double eps = step * 1e-9;
  for (double v = std::ceil((lo - eps) / step) * step; v <= hi + eps; v += step)
    ticks.push_back(std::fabs(v) < eps ? 0.0 : v);
  return ticks;
}

std::vector<double> decade_ticks(double lo, double hi) {
  std::vector<double> ticks;
  for (int e = static_cast<int>(std::floor(std::log10(lo) + 1e-9));
       e <= static_cast<int>(std::ceil(std::log10(hi) - 1e-9)); ++e)
    ticks.push_back(std::pow(10.0, e));
  return ticks;
}

}  // namespace eisp::render
