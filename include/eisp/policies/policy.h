// The policy interface (SPEC §7): at each arrival a policy decides whether to service the target
// found here and which neighbour to move to. It reads the world; the world applies (and checks)
// what it decides.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "eisp/planning/energy_split.h"
#include "eisp/planning/planner.h"
#include "eisp/planning/product_dag.h"
#include "eisp/world/world.h"

namespace eisp {

// A policy's decision of one step, with what it saw on the way (for the trace).
struct Decision {
  CellId next = kNoCell;                       // the neighbour to move to
  std::optional<std::vector<double>> rewards;  // R(x) the decision used, if the policy has them
  std::optional<PlanResult> plan;              // the coverage plan it solved, if any
  std::vector<CellId> intended;                // cells to the goal it intends (current first), if any
  bool at_limit = false;                       // its time limit cut the work short (may vary with load)
};

class Policy {
 public:
  virtual ~Policy() = default;
  virtual std::string_view name() const = 0;
  // The options the policy runs with, for the trace's "policy" object.
  virtual nlohmann::json options() const = 0;
  // The energy accounting it plays under: the split of SPEC §3.1, or one pool (nullopt).
  virtual std::optional<EnergySplit> split() const { return std::nullopt; }
  // The (nodes, edges) of its product DAG, if it has one.
  virtual std::optional<std::pair<int, int>> product_size() const { return std::nullopt; }
  // At an arrival where the world allows a service (World::can_service()).
  virtual bool service(const World& world) = 0;
  // The next move (never asked at the goal).
  virtual Decision decide(const World& world) = 0;
};

// A policy that plans on a product DAG with the EISP rewards (eisp, eisp-adaptive): the pieces of
// its step, for `eisp plan`, benchmarks and embedding. It owns the DAG, the planner backend and
// the rest of its last plan (the next step's warm start).
class PlanningPolicy : public Policy {
 public:
  virtual std::vector<double> rewards(const World& world) const = 0;
  // The product node the robot's state plans from.
  virtual ProductNode source(const World& world) const = 0;
  // The planning request from the robot's current state with `rewards` (which must outlive it).
  PlanRequest request(const World& world, const std::vector<double>& rewards) const {
    return request_from(source(world), rewards);
  }
  const ProductDag& dag() const { return dag_; }
  std::optional<std::pair<int, int>> product_size() const override {
    return std::pair{dag_.node_count(), dag_.edge_count()};
  }
  // Solves `request` with the policy's planner backend.
  PlanResult solve(const PlanRequest& request) { return planner_->solve(request); }
  // Takes note of the plan whose first move the mission takes (its rest warm-starts the next step).
  void committed(const PlanResult& plan) { rest_of_plan_.assign(plan.path.begin() + 1, plan.path.end()); }

 protected:
  // Plans with `planner` when given (it must outlive the policy), else with the scenario's backend.
  PlanningPolicy(const Scenario& scenario, ProductDag dag, Planner* planner);
  // The request from `source` with the scenario's options and the warm start when it applies.
  PlanRequest request_from(ProductNode source, const std::vector<double>& rewards) const;
  // The decision of a solved plan (its first move), after committing to it.
  Decision decide_by(std::vector<double> rewards, PlanResult plan);

  const Scenario* scenario_;
  ProductDag dag_;

 private:
  std::unique_ptr<Planner> owned_planner_;
  Planner* planner_;
  std::vector<ProductNode> rest_of_plan_;  // the previous plan from its second node on
};

// Policies by name (SPEC §7): "eisp" (default), "eisp-adaptive", "greedy", ...
std::vector<std::string> policy_names();
// Throws InputError(path) for an unknown name or one given twice (a list of policies to compare).
void check_policy_list(const std::vector<std::string>& names, const std::string& path);
// Throws InputError("policy") for an unknown name. The scenario must outlive the policy.
std::unique_ptr<Policy> make_policy(std::string_view name, const Scenario& scenario);
// The policy the scenario's options name (planner.policy).
std::unique_ptr<Policy> make_policy(const Scenario& scenario);

}  // namespace eisp
