#include "eisp/policies/hindsight_policy.h"

#include <algorithm>
#include <cmath>

#include "eisp/policies/greedy_policy.h"

namespace eisp {

HindsightPolicy::HindsightPolicy(const Scenario& scenario, Sampler sampler)
    : scenario_(&scenario),
      sampler_(std::move(sampler)),
      belief_(scenario.refinement),
      distances_(scenario.grid, scenario.goal),
      samples_(static_cast<int>(scenario.planner.samples)),
      time_per_step_s_(scenario.planner.time_per_step_s),
      seed_(scenario.planner.seed_value()) {}

nlohmann::json HindsightPolicy::options() const {
  return {{"samples", samples_}, {"time_per_step_s", time_per_step_s_}, {"seed", seed_}};
}

std::vector<SymbolId> HindsightPolicy::draw(const World& world, int k) const {
  if (sampler_) return sampler_(world, k);
  Rng rng = sample_rng(seed_, world.t(), static_cast<std::uint64_t>(k));
  std::vector<SymbolId> chains;
  belief_.draw_flat(world.grid(), world.knowledge().knowledge(), rng, chains);
  const auto stride = static_cast<std::size_t>(scenario_->refinement.depth() + 1);
  std::vector<SymbolId> ground(static_cast<std::size_t>(world.grid().size()), -1);
  for (std::size_t x = 0; x < ground.size(); ++x) ground[x] = chains[x * stride];
  return ground;
}

HindsightPolicy::Evaluation HindsightPolicy::evaluate(const World& world, bool may_service) const {
  const Deadline deadline = deadline_after(time_per_step_s_);
  const Grid& grid = world.grid();
  const CellId here = world.cell();
  const int energy = world.energy_left();
  const auto& to_goal = world.energy_to_goal();
  const Target* target = may_service ? &scenario_->targets[static_cast<std::size_t>(world.target_here())] : nullptr;

  Evaluation ev;
  CellId nb[4];
  const int count = grid.neighbors(here, nb);
  if (target)
    for (int i = 0; i < count; ++i)
      if (energy - target->service_energy - grid.cost(nb[i]) >= to_goal[nb[i]]) ev.actions.push_back({true, nb[i]});
  for (int i = 0; i < count; ++i)
    if (world.can_move(nb[i])) ev.actions.push_back({false, nb[i]});

  std::vector<double> sum(ev.actions.size(), 0.0), value(ev.actions.size(), 0.0);
  for (int k = 0; k < samples_ && !ev.at_limit; ++k) {
    const std::vector<SymbolId> ground = draw(world, k);
    const std::vector<FiTarget> keep = remaining_targets(*scenario_, ground, world.serviced());
    std::vector<FiTarget> spent;
    for (const FiTarget& t : keep)
      if (t.cell != here) spent.push_back(t);
    for (std::size_t a = 0; a < ev.actions.size() && !ev.at_limit; ++a) {
      const Action& act = ev.actions[a];
      const int left = energy - (act.service ? target->service_energy : 0) - grid.cost(act.next);
      const FiPlan plan = solve_full_information_from(distances_, act.next, left, act.service ? spent : keep, deadline);
      ev.at_limit = !plan.proven_optimal;
      value[a] = (act.service ? target->reward : 0.0) + plan.reward;
    }
    if (ev.at_limit) break;  // an unfinished sample is left out
    for (std::size_t a = 0; a < sum.size(); ++a) sum[a] += value[a];
    ++ev.samples;
    if (k + 1 < samples_ && std::chrono::steady_clock::now() >= deadline) ev.at_limit = true;
  }
  ev.value.resize(sum.size());
  for (std::size_t a = 0; a < sum.size(); ++a) ev.value[a] = ev.samples > 0 ? sum[a] / ev.samples : 0.0;
  return ev;
}

HindsightPolicy::Action HindsightPolicy::best(const World& world, const Evaluation& ev) const {
  const auto& to_goal = world.energy_to_goal();
  if (ev.samples == 0) {
    // No sample finished in time: service if allowed and head for the goal by a least-energy walk.
    const auto walk = least_energy_walk(world.grid(), world.cell(), scenario_->goal, to_goal);
    return {!ev.actions.empty() && ev.actions.front().service, walk[1]};
  }
  // The highest mean value; ties to servicing, then to the move nearer the goal, then N, E, S, W.
  std::size_t pick = 0;
  for (std::size_t a = 1; a < ev.actions.size(); ++a) {
    const double gain = ev.value[a] - ev.value[pick];
    if (gain > 1e-9) {
      pick = a;
    } else if (gain >= -1e-9) {
      const Action &x = ev.actions[a], &y = ev.actions[pick];
      if (x.service == y.service && to_goal[x.next] < to_goal[y.next]) pick = a;
    }
  }
  return ev.actions[pick];
}

bool HindsightPolicy::service(const World& world) {
  if (world.at_goal()) return true;  // the mission ends here: the reward is all that is left
  last_ = evaluate(world, true);
  decided_ = best(world, last_);
  decided_t_ = world.t();
  return decided_.service;
}

Decision HindsightPolicy::decide(const World& world) {
  if (decided_t_ != world.t() || decided_.service != world.serviced_here()) {
    last_ = evaluate(world, false);
    decided_ = best(world, last_);
  }
  decided_t_ = -1;
  Decision d;
  d.next = decided_.next;
  d.at_limit = last_.at_limit;
  return d;
}

}  // namespace eisp
