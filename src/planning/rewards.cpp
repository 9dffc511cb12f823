#include "eisp/planning/rewards.h"

namespace eisp {

RewardModel::RewardModel(const Scenario& scenario, double N) : scenario_(&scenario), N_(N) {
  const Refinement& ref = scenario.refinement;
  expected_.assign(ref.size(), 0.0);
  may_hold_.assign(ref.size(), 0);
  for (const auto& t : scenario.targets) reward_sum_ += t.reward;
  for (SymbolId m = 0; m < ref.size(); ++m) {
    for (const auto& t : scenario.targets) {
      const double p = ref.probability(m, t.node);
      if (p > 0) {
        expected_[m] += p * t.reward;
        may_hold_[m] = 1;
      }
    }
  }
}

double RewardModel::unobserved_reward(int unobserved, double N) const {
  const auto targets = scenario_->targets.size();
  if (unobserved == 0 || targets == 0) return 0.0;
  return N * reward_sum_ / (static_cast<double>(unobserved) * static_cast<double>(targets));
}

std::vector<double> RewardModel::compute(const TrackingModel& knowledge, const std::vector<std::uint8_t>& visited,
                                         double N) const {
  const Grid& grid = scenario_->grid;
  const double r_eps = scenario_->planner.exploration_reward;
  const double r_unobserved = unobserved_reward(knowledge.unobserved_count(), N);
  std::vector<double> R(grid.size(), 0.0);
  for (CellId x = 0; x < grid.size(); ++x) {
    if (grid.blocked(x)) continue;
    const SymbolId m = knowledge.knowledge(x);
    if (!knowledge.observed(x))
      R[x] = r_unobserved;
    else if (visited[x])
      R[x] = -1.0;
    else if (may_hold_[m])
      R[x] = expected_[m];
    else
      R[x] = r_eps;
  }
  return R;
}

}  // namespace eisp
