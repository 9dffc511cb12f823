// Axis ticks at round numbers (1, 2 or 5 times a power of ten) for colour bars and plots.
#pragma once

#include <vector>

namespace eisp::render {

// About `count` round values covering [lo, hi], all inside it.
std::vector<double> nice_ticks(double lo, double hi, int count);
// Powers of ten from the one at or below lo to the one at or above hi (lo, hi > 0).
std::vector<double> decade_ticks(double lo, double hi);

}  // namespace eisp::render
