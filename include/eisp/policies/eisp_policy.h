// EISP as the paper has it (paper Alg. 1-3, SPEC §3): the offline energy split, the product DAG
// on E_eps, the per-step rewards, a maximum-J plan by a planner backend, and the Alg. 1 service
// rule (service whenever E_kappa affords it).
#pragma once

#include <memory>

#include "eisp/planning/product_dag.h"
#include "eisp/planning/rewards.h"
#include "eisp/policies/policy.h"

namespace eisp {

class EispPolicy final : public PlanningPolicy {
 public:
  // Splits the energy (Alg. 2) and builds the product DAG (Alg. 3). Throws InputError. Plans
  // with `planner` when given (it must outlive the policy), else with the scenario's backend.
  explicit EispPolicy(const Scenario& scenario, Planner* planner = nullptr);

  std::string_view name() const override { return "eisp"; }
  nlohmann::json options() const override;
  std::optional<EnergySplit> split() const override { return split_; }
  bool service(const World& world) override;
  Decision decide(const World& world) override;

  std::vector<double> rewards(const World& world) const override;
  ProductNode source(const World& world) const override;

 private:
  EispPolicy(const Scenario& scenario, const EnergySplit& split, Planner* planner);

  EnergySplit split_;
  RewardModel reward_model_;
  std::string planner_name_;
};

}  // namespace eisp
