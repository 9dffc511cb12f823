// The heat-map colours of rewards: a sequential map for R >= 0 and a distinct blue-grey for the
// negative rewards of visited cells (-1), shared by the pictures and the replay page.
#pragma once

#include <vector>

namespace eisp::render {

struct Rgb {
  double r = 0, g = 0, b = 0;  // 0..1
};

struct ColourStop {
  double at = 0;  // position in 0..1 along the positive part of the scale
  Rgb colour;
};

class RewardColourScale {
 public:
  // Positive rewards map linearly from 0 to vmax; negative ones from 0 down to vmin (< 0).
  RewardColourScale(double vmin, double vmax);
  // Covers every reward of every step, so that all steps of a mission share one scale.
  static RewardColourScale for_rewards(const std::vector<double>& rewards);

  double vmin() const { return vmin_; }
  double vmax() const { return vmax_; }
  Rgb colour(double reward) const;

  static const std::vector<ColourStop>& positive_stops();
  static Rgb negative_near_zero();
  static Rgb negative_at_min();

 private:
  double vmin_;
  double vmax_;
};

// Black or white, whichever reads better on `background`.
Rgb text_colour_on(Rgb background);

}  // namespace eisp::render
