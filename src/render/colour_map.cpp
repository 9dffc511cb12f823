// Reward heat-map colours (see colour_map.h). The positive part is ColorBrewer's YlOrRd, so low
// rewards are pale and high rewards dark red; negatives are blue-grey and never confused with it.
#include "eisp/render/colour_map.h"

#include <algorithm>
#include <cmath>

namespace eisp::render {
namespace {

Rgb rgb255(int r, int g, int b) {
  return {r / 255.0, g / 255.0, b / 255.0};
}

Rgb mix(Rgb a, Rgb b, double t) {
  return {a.r + (b.r - a.r) * t, a.g + (b.g - a.g) * t, a.b + (b.b - a.b) * t};
}

}  // namespace

RewardColourScale::RewardColourScale(double vmin, double vmax)
    : vmin_(std::min(vmin, -1.0)), vmax_(vmax > 0 ? vmax : 1.0) {}

RewardColourScale RewardColourScale::for_rewards(const std::vector<double>& rewards) {
  double lo = -1, hi = 0;
  for (double v : rewards) {
    if (std::isnan(v)) continue;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  return RewardColourScale(lo, hi);
}

const std::vector<ColourStop>& RewardColourScale::positive_stops() {
  static const std::vector<ColourStop> stops = {
      {0.0, rgb255(255, 255, 204)},  {0.125, rgb255(255, 237, 160)}, {0.25, rgb255(254, 217, 118)},
      {0.375, rgb255(254, 178, 76)}, {0.5, rgb255(253, 141, 60)},    {0.625, rgb255(252, 78, 42)},
      {0.75, rgb255(227, 26, 28)},   {0.875, rgb255(189, 0, 38)},    {1.0, rgb255(128, 0, 38)}};
  return stops;
}

Rgb RewardColourScale::negative_near_zero() {
  return rgb255(176, 196, 222);
}
Rgb RewardColourScale::negative_at_min() {
  return rgb255(70, 100, 150);
}

Rgb RewardColourScale::colour(double reward) const {
  if (reward < 0) {
    const double t = std::clamp(reward / vmin_, 0.0, 1.0);
    return mix(negative_near_zero(), negative_at_min(), t);
  }
  const double t = std::clamp(reward / vmax_, 0.0, 1.0);
  const auto& stops = positive_stops();
  for (std::size_t k = 1; k < stops.size(); ++k) {
    if (t <= stops[k].at) {
      const double u = (t - stops[k - 1].at) / (stops[k].at - stops[k - 1].at);
      return mix(stops[k - 1].colour, stops[k].colour, u);
    }
  }
  return stops.back().colour;
}

Rgb text_colour_on(Rgb background) {
  // Relative luminance (Rec. 709 weights) decides between dark and light text.
  const double y = 0.2126 * background.r + 0.7152 * background.g + 0.0722 * background.b;
  return y > 0.5 ? Rgb{0.1, 0.1, 0.1} : Rgb{1, 1, 1};
}

}  // namespace eisp::render
