// How a reward is printed in pictures and on the replay page: short, and exact for integers.
#pragma once

#include <string>

namespace eisp::render {

// "8", "-1", "4.8", "0.88"; at most two decimals, trailing zeros dropped.
std::string format_reward(double value);

}  // namespace eisp::render
