// The per-step cell rewards R(x) of the paper's "Reward Design" (SPEC §3.3).
#pragma once

#include <cstdint>
#include <vector>

#include "eisp/model/scenario.h"
#include "eisp/model/tracking_model.h"

namespace eisp {

class RewardModel {
 public:
  // N: the estimated number of serviceable targets of the energy split.
  RewardModel(const Scenario& scenario, double N);

  // R(x) for every cell (0 for blocked cells). visited[x] != 0 for cells of the robot's path so
  // far, the current cell included.
  std::vector<double> compute(const TrackingModel& knowledge, const std::vector<std::uint8_t>& visited) const {
    return compute(knowledge, visited, N_);
  }
  // The same with another N (eisp-adaptive recomputes it from the energy left, SPEC §7).
  std::vector<double> compute(const TrackingModel& knowledge, const std::vector<std::uint8_t>& visited, double N) const;

  // sum_l P(l | m) r(l) over the targets l below m.
  double expected_target_reward(SymbolId m) const { return expected_[m]; }
  // Whether some target is a descendant of m (L_m non-empty).
  bool may_hold_target(SymbolId m) const { return may_hold_[m] != 0; }
  // The reward of an unobserved cell when `unobserved` free cells are unobserved.
  double unobserved_reward(int unobserved) const { return unobserved_reward(unobserved, N_); }
  double unobserved_reward(int unobserved, double N) const;

 private:
  const Scenario* scenario_;
  double N_;
  double reward_sum_ = 0;
  std::vector<double> expected_;
  std::vector<std::uint8_t> may_hold_;
};

}  // namespace eisp
