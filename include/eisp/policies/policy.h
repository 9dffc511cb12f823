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
// its step, for `eisp plan`, benchmarks and embedding.
class PlanningPolicy : public Policy {
 public:
  virtual std::vector<double> rewards(const World& world) const = 0;
  // The planning request from the robot's current state with `rewards` (which must outlive it).
  virtual PlanRequest request(const World& world, const std::vector<double>& rewards) const = 0;
  virtual const ProductDag& dag() const = 0;
  // Solves `request` with the policy's planner backend.
  virtual PlanResult solve(const PlanRequest& request) = 0;
  // Takes note of the plan whose first move the mission takes (its rest warm-starts the next step).
  virtual void committed(const PlanResult& plan) = 0;
};

// Policies by name (SPEC §7): "eisp" (default), "eisp-adaptive", "greedy", ...
std::vector<std::string> policy_names();
// Throws InputError("policy") for an unknown name. The scenario must outlive the policy.
std::unique_ptr<Policy> make_policy(std::string_view name, const Scenario& scenario);
// The policy the scenario's options name (planner.policy).
std::unique_ptr<Policy> make_policy(const Scenario& scenario);

}  // namespace eisp
