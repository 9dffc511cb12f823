// EISP without the offline split (SPEC §7 "eisp-adaptive"): one energy pool; each step plans the
// coverage problem of SPEC §3.3-3.4 from the robot's cell and its whole energy left, on a product
// DAG of every (x, e) from which the goal is reachable, with N = (energy left - least energy to
// the goal) / min_l e(l). The plan's moves leave `reserve_services` x min_l e(l) of the spare
// energy unspent, so that a target found late can still be serviced. Service rules: "always"
// (whenever the pool affords it, the default) or "value" (when r(l) >= J*(e) - J*(e - e(l)),
// both optima solved exactly); docs/policies.md measures both.
#pragma once

#include <memory>

#include "eisp/planning/product_dag.h"
#include "eisp/planning/rewards.h"
#include "eisp/policies/policy.h"

namespace eisp {

class EispAdaptivePolicy final : public PlanningPolicy {
 public:
  explicit EispAdaptivePolicy(const Scenario& scenario);

  std::string_view name() const override { return "eisp-adaptive"; }
  nlohmann::json options() const override;
  bool service(const World& world) override;
  Decision decide(const World& world) override;

  std::vector<double> rewards(const World& world) const override;
  ProductNode source(const World& world) const override;

 private:
  // R(x) and the optimum from the robot's cell with `energy` left.
  struct Solved {
    int t = -1;
    int energy = -1;
    std::vector<double> rewards;
    PlanResult plan;
  };
  Solved solve_at(const World& world, int energy);
  // The energy the plan's moves may use: all that is left but the reserve for services.
  int planning_energy(const World& world, int energy) const;

  RewardModel reward_model_;
  bool value_rule_;
  int reserve_;
  std::vector<Solved> solved_;  // this step's optima, reused by decide()
};

}  // namespace eisp
