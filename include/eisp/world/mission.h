// The online loop of EISP (paper Alg. 1, SPEC §3.5): observe, service, re-plan, take one step,
// until the goal. Produces the mission trace of SPEC §5.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "eisp/model/environment.h"
#include "eisp/model/scenario.h"
#include "eisp/model/tracking_model.h"
#include "eisp/planning/energy_split.h"
#include "eisp/planning/planner.h"
#include "eisp/planning/product_dag.h"
#include "eisp/planning/rewards.h"

namespace eisp {

struct Service {
  std::string symbol;
  double reward = 0;
};

// One arrival (t = 0 is the start).
struct StepRecord {
  int t = 0;
  CellId cell = kNoCell;
  int motion_energy_left = 0;   // after this step's move
  int service_energy_left = 0;  // after this step's servicing
  std::optional<Service> serviced;
  std::vector<SymbolId> knowledge;             // m(x) per cell after observing
  std::optional<std::vector<double>> rewards;  // R(x); none at the goal
  std::optional<PlanResult> plan;              // none at the goal
};

struct MissionSummary {
  bool reached_goal = false;
  double service_reward = 0;
  int targets_serviced = 0;
  int moves = 0;
  int motion_energy_used = 0;
  int service_energy_used = 0;
  double planning_ms = 0;  // sum of the steps' solve times
};

struct MissionTrace {
  EnergySplit allocation;
  int product_nodes = 0;
  int product_edges = 0;
  Environment environment;
  std::vector<StepRecord> steps;
  MissionSummary result;
};

struct MissionOptions {
  // Called after each step is recorded (for live logs); may be empty.
  std::function<void(const StepRecord&)> on_step;
  // Keep knowledge and rewards of every step (the trace needs them; evaluations may not).
  bool keep_maps = true;
};

// The state of a mission between arrivals: knowledge, visited cells, energies, servicing.
// run_mission drives it; benchmarks and tools use it to build one step's planning request.
class Mission {
 public:
  // Realises the environment from the scenario unless one is given; splits the energy and
  // builds the product DAG. The scenario (and environment) must outlive the Mission.
  explicit Mission(const Scenario& scenario, const Environment* environment = nullptr);
  Mission(const Mission&) = delete;  // holds a pointer to its own environment
  Mission& operator=(const Mission&) = delete;

  // Arrival at the current cell (Alg. 1 lines 5-11): observe, update knowledge, service.
  // Returns the service made, if any.
  std::optional<Service> arrive();
  bool at_goal() const { return dag_.is_goal(node_); }
  // R(x) for the current knowledge and path (Sec. "Reward Design").
  std::vector<double> rewards() const;
  // The planning request for the current node with `rewards` (which must outlive the request).
  // Its warm start is the rest of the previous step's plan, still a valid plan from here.
  PlanRequest request(const std::vector<double>& rewards) const;
  // Takes the plan's first move (Alg. 1 lines 13-15).
  void advance(const PlanResult& plan);

  const Scenario& scenario() const { return *scenario_; }
  const Environment& environment() const { return *environment_; }
  const EnergySplit& allocation() const { return split_; }
  const ProductDag& dag() const { return dag_; }
  const TrackingModel& knowledge() const { return knowledge_; }
  CellId cell() const { return dag_.cell(node_); }
  ProductNode node() const { return node_; }
  int motion_energy_left() const { return dag_.energy(node_); }
  int service_energy_left() const { return service_left_; }
  const MissionSummary& summary() const { return summary_; }

 private:
  const Scenario* scenario_;
  Environment owned_environment_;
  const Environment* environment_;
  EnergySplit split_;
  ProductDag dag_;
  TrackingModel knowledge_;
  RewardModel reward_model_;
  ProductNode node_ = 0;
  int service_left_ = 0;
  std::vector<std::uint8_t> visited_;
  std::vector<std::uint8_t> serviced_;
  std::vector<ProductNode> rest_of_plan_;  // the previous plan from the current node on
  MissionSummary summary_;
};

// Runs the whole mission with `planner`. The environment is realised from the scenario unless
// one is given. Throws InputError for scenarios that cannot be run.
MissionTrace run_mission(const Scenario& scenario, Planner& planner, const MissionOptions& options = {},
                         const Environment* environment = nullptr);

}  // namespace eisp
