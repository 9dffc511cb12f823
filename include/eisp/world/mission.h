// A mission: the world (SPEC §7), a policy and the source of observations, stepped arrival by
// arrival (paper Alg. 1 for the eisp policy); run_mission drives one to the goal and records the
// mission trace of SPEC §5/§7.
#pragma once

#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "eisp/model/environment.h"
#include "eisp/model/scenario.h"
#include "eisp/policies/policy.h"
#include "eisp/world/sensor.h"
#include "eisp/world/world.h"

namespace eisp {

// One arrival (t = 0 is the start). Energies are the robot's at this cell, after arriving and
// servicing here (SPEC §5); motion and service are absent under one energy pool.
struct StepRecord {
  int t = 0;
  CellId cell = kNoCell;
  std::optional<int> motion_energy_left;
  std::optional<int> service_energy_left;
  int energy_left = 0;
  std::optional<Service> serviced;
  std::vector<SymbolId> knowledge;             // m(x) per cell after observing
  std::optional<std::vector<double>> rewards;  // R(x) the policy used; none at the goal
  std::optional<PlanResult> plan;              // the coverage plan, for policies that solve one
  std::vector<CellId> intended;                // the policy's cells to the goal, if it has them
  double decide_ms = 0;                        // the policy's time at this arrival
  bool at_limit = false;                       // the policy's time limit cut its decision short
};

struct MissionTrace {
  std::string policy;  // its name
  nlohmann::json policy_options;
  EnergySplit allocation;                      // E and E_goal always; the rest under the split only
  bool pooled = false;                         // one energy pool: no E_kappa, E_eps, N
  std::optional<std::pair<int, int>> product;  // (nodes, edges) of the policy's product DAG
  std::optional<Environment> environment;      // none when observations came from the caller
  std::vector<StepRecord> steps;
  MissionSummary result;
  // The product's sizes (0 without one), as the trace's "product" object.
  int product_nodes() const { return product ? product->first : 0; }
  int product_edges() const { return product ? product->second : 0; }
};

class Mission;

struct MissionOptions {
  // Called once the mission is set up (policy made, energy split), before the first arrival.
  std::function<void(const Mission&)> on_start;
  // Called after each step is recorded (for live logs); may be empty.
  std::function<void(const StepRecord&)> on_step;
  // Keep knowledge and rewards of every step (the trace needs them; evaluations may not).
  bool keep_maps = true;
};

// Observations come from the caller (Mission::arrive(Observation)), not from an environment.
struct ExternalObservations {};

class Mission {
 public:
  // Simulated sensing from the environment (realised from the scenario unless given) and the
  // policy (the scenario's planner.policy unless given). The scenario and environment must
  // outlive the mission.
  explicit Mission(const Scenario& scenario, const Environment* environment = nullptr,
                   std::unique_ptr<Policy> policy = nullptr);
  // Observations from the caller (SPEC §8).
  Mission(const Scenario& scenario, ExternalObservations, std::unique_ptr<Policy> policy = nullptr);
  Mission(const Mission&) = delete;
  Mission& operator=(const Mission&) = delete;

  // An arrival (Alg. 1 lines 5-11): observe (from the simulated sensor, or the caller's
  // observation), update the knowledge, and service the target here if the policy wants to and
  // the world allows it. Returns the service made, if any. A bad observation throws InputError
  // and changes nothing.
  std::optional<Service> arrive();
  std::optional<Service> arrive(const Observation& observation);
  bool at_goal() const { return world_.at_goal(); }

  // The policy's decision of this step (its move, plan and rewards), timed into decide_ms().
  Decision decide();
  // Moves to `next` (the world checks the rules).
  void move(CellId next);

  // For policies that plan (eisp, eisp-adaptive; std::logic_error otherwise): R(x) now, the
  // planning request with `rewards` (which must outlive it), and taking a plan's first move.
  std::vector<double> rewards() const;
  PlanRequest request(const std::vector<double>& rewards) const;
  PlanResult plan();
  void advance(const PlanResult& plan);
  const ProductDag& dag() const { return planning().dag(); }
  ProductNode node() const;

  const Scenario& scenario() const { return *scenario_; }
  // The hidden environment (simulated sensing only).
  const Environment& environment() const;
  bool external() const { return !sensor_; }
  const World& world() const { return world_; }
  Policy& policy() { return *policy_; }
  const Policy& policy() const { return *policy_; }
  const TrackingModel& knowledge() const { return world_.knowledge(); }
  CellId cell() const { return world_.cell(); }
  int energy_left() const { return world_.energy_left(); }
  std::optional<int> motion_energy_left() const { return world_.motion_energy_left(); }
  std::optional<int> service_energy_left() const { return world_.service_energy_left(); }
  const EnergySplit& allocation() const { return allocation_; }
  const MissionSummary& summary() const { return world_.summary(); }
  // The policy's time since the last move (its service decision and its move decision).
  double decide_ms() const { return decide_ms_; }

 private:
  const PlanningPolicy& planning() const;
  PlanningPolicy& planning();

  const Scenario* scenario_;
  std::optional<Environment> owned_environment_;
  const Environment* environment_ = nullptr;
  std::unique_ptr<Policy> policy_;
  World world_;
  EnergySplit allocation_;
  std::optional<SimulatedSensor> sensor_;
  double decide_ms_ = 0;
};

// One arrival of a simulated mission: arrive (observe, service), record the robot's state, and
// unless at the goal let the policy decide and take its move.
StepRecord take_step(Mission& mission, bool keep_maps = true);

// Runs the whole mission with simulated sensing and records its trace. The environment is
// realised from the scenario unless given; the policy is the scenario's unless given.
// Throws InputError for scenarios that cannot be run.
MissionTrace run_mission(const Scenario& scenario, const MissionOptions& options = {},
                         const Environment* environment = nullptr, std::unique_ptr<Policy> policy = nullptr);
// The eisp policy with `planner` (tests and benchmarks pick a backend object this way).
MissionTrace run_mission(const Scenario& scenario, Planner& planner, const MissionOptions& options = {},
                         const Environment* environment = nullptr);

}  // namespace eisp
