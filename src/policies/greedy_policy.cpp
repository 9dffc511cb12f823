#include "eisp/policies/greedy_policy.h"

#include <cmath>
#include <stdexcept>

namespace eisp {

GreedyPolicy::GreedyPolicy(const Scenario& scenario)
    : scenario_(&scenario), split_(EnergySplit::compute(scenario)), reward_model_(scenario, split_.N) {}

nlohmann::json GreedyPolicy::options() const {
  const PlannerOptions& o = scenario_->planner;
  nlohmann::json j = {{"lambda", o.lambda}, {"exploration_reward", o.exploration_reward}, {"seed", o.seed_value()}};
  if (o.service_energy)
    j["service_energy"] = *o.service_energy;
  else
    j["geometric_p"] = o.geometric_p;
  return j;
}

std::vector<CellId> least_energy_walk(const Grid& grid, CellId from, CellId to, const std::vector<int>& to_target) {
  std::vector<CellId> walk{from};
  CellId nb[4];
  for (CellId x = from; x != to;) {
    const int n = grid.neighbors(x, nb);
    CellId next = kNoCell;
    for (int k = 0; k < n && next == kNoCell; ++k)
      if (to_target[nb[k]] >= 0 && to_target[nb[k]] + grid.cost(nb[k]) == to_target[x]) next = nb[k];
    if (next == kNoCell) throw std::logic_error("least_energy_walk: no least-energy neighbour");
    walk.push_back(next);
    x = next;
  }
  return walk;
}

Decision GreedyPolicy::decide(const World& world) {
  const Grid& grid = world.grid();
  const CellId here = world.cell();
  std::vector<double> R = reward_model_.compute(world.knowledge(), world.visited());
  const std::vector<int> from_here = grid.least_energy_from(here);
  const auto& to_goal = world.energy_to_goal();
  const int budget = world.move_energy_left();
  // The best cell worth going to, lowest index on ties; the goal when none is worth anything.
  CellId best = scenario_->goal;
  double best_value = 0;
  for (CellId c = 0; c < grid.size(); ++c) {
    if (c == here || grid.blocked(c) || R[c] <= 0 || from_here[c] < 0 || to_goal[c] < 0) continue;
    if (from_here[c] + to_goal[c] > budget) continue;
    const double value = std::pow(scenario_->planner.lambda, from_here[c]) * R[c];
    if (value > best_value) {
      best_value = value;
      best = c;
    }
  }
  Decision d;
  d.intended = least_energy_walk(grid, here, best, grid.least_energy_to(best));
  if (best != scenario_->goal) {
    const auto rest = least_energy_walk(grid, best, scenario_->goal, to_goal);
    d.intended.insert(d.intended.end(), rest.begin() + 1, rest.end());
  }
  d.next = d.intended[1];
  d.rewards = std::move(R);
  return d;
}

}  // namespace eisp
