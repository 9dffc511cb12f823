// A one-step baseline (SPEC §7 "greedy"): the EISP rewards with the paper's split, and a move
// along a least-energy path towards the free cell with the highest lambda^d R(c) (d its least
// energy from the robot) from which the goal stays reachable; services as Alg. 1.
#pragma once

#include "eisp/planning/rewards.h"
#include "eisp/policies/policy.h"

namespace eisp {

class GreedyPolicy final : public Policy {
 public:
  explicit GreedyPolicy(const Scenario& scenario);

  std::string_view name() const override { return "greedy"; }
  nlohmann::json options() const override;
  std::optional<EnergySplit> split() const override { return split_; }
  bool service(const World&) override { return true; }
  Decision decide(const World& world) override;

 private:
  const Scenario* scenario_;
  EnergySplit split_;
  RewardModel reward_model_;
};

// The cells of a least-energy path from `from` to `to` (both included), choosing at each cell
// the first neighbour in N, E, S, W order that lies on one. `to_target` is
// Grid::least_energy_to(to).
std::vector<CellId> least_energy_walk(const Grid& grid, CellId from, CellId to, const std::vector<int>& to_target);

}  // namespace eisp
