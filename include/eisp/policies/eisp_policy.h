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
  std::optional<std::pair<int, int>> product_size() const override {
    return std::pair{dag_.node_count(), dag_.edge_count()};
  }
  bool service(const World& world) override;
  Decision decide(const World& world) override;

  std::vector<double> rewards(const World& world) const override;
  PlanRequest request(const World& world, const std::vector<double>& rewards) const override;
  const ProductDag& dag() const override { return dag_; }
  PlanResult solve(const PlanRequest& request) override { return planner_->solve(request); }
  void committed(const PlanResult& plan) override;

 private:
  const Scenario* scenario_;
  EnergySplit split_;
  ProductDag dag_;
  RewardModel reward_model_;
  std::unique_ptr<Planner> owned_planner_;
  Planner* planner_;
  std::vector<ProductNode> rest_of_plan_;  // the previous plan from its second node on
};

// The request fields every planning policy fills the same way: grid, rewards, D, lambda, limits,
// and the warm start when the rest of the previous plan starts at `source`.
PlanRequest planning_request(const Scenario& scenario, const ProductDag& dag, ProductNode source,
                             const std::vector<double>& rewards, const std::vector<ProductNode>& rest_of_plan);
// The policy's decision from a solved plan: its first move, the rewards and the plan.
Decision plan_decision(std::vector<double> rewards, PlanResult plan);

}  // namespace eisp
