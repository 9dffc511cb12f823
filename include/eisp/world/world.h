// The world of a mission (SPEC §7): the scenario, the robot's knowledge, its cell and the energy
// accounting, and the rules every policy plays by. A policy only decides; the world refuses a
// request that breaks a rule (RuleViolation), it never corrects one.
#pragma once

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "eisp/model/observation.h"
#include "eisp/model/scenario.h"
#include "eisp/model/tracking_model.h"
#include "eisp/planning/energy_split.h"

namespace eisp {

// A policy asked for something the rules forbid: a programming error of the policy.
class RuleViolation : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

struct Service {
  std::string symbol;
  double reward = 0;
};

struct MissionSummary {
  bool reached_goal = false;
  double service_reward = 0;
  int targets_serviced = 0;
  int moves = 0;
  int motion_energy_used = 0;
  int service_energy_used = 0;
  double planning_ms = 0;  // sum of the steps' solve times (policies that plan)
  double decide_ms = 0;    // sum of the steps' decision times
};

class World {
 public:
  // `split`: the energy accounting of SPEC §3.1 (motion energy E_eps and service energy E_kappa
  // kept apart), or one pool of E when absent. The scenario must outlive the world.
  World(const Scenario& scenario, std::optional<EnergySplit> split);

  // An arrival at the current cell (the start, or the cell the last move entered): checks the
  // observation against the knowledge (InputError naming the cell, knowledge unchanged) and
  // applies it. Once per arrival.
  void arrive(const Observation& observation);
  // Index of the target found on the current cell (its knowledge is a level-0 target symbol),
  // or -1.
  int target_here() const;
  // Whether the rules allow servicing now: at an arrival, a target here not yet serviced, and its
  // service energy affordable (from E_kappa left under the split; from the pool so that the goal
  // stays reachable otherwise).
  bool can_service() const;
  Service service();
  // Whether the rules allow moving into `next`: a free N/E/S/W neighbour, after an arrival, not
  // at the goal, and the goal still reachable from `next` with the motion energy left.
  bool can_move(CellId next) const;
  void move(CellId next);

  const Scenario& scenario() const { return *scenario_; }
  const Grid& grid() const { return scenario_->grid; }
  const std::optional<EnergySplit>& split() const { return split_; }
  bool pooled() const { return !split_.has_value(); }
  CellId cell() const { return cell_; }
  int t() const { return t_; }  // arrivals so far, counting from 0 at the start
  bool arrived() const { return arrived_; }
  bool at_goal() const { return cell_ == scenario_->goal; }
  // SPEC §5: the robot at this cell, after arriving and servicing here.
  int energy_left() const { return scenario_->energy - summary_.motion_energy_used - summary_.service_energy_used; }
  std::optional<int> motion_energy_left() const;
  std::optional<int> service_energy_left() const;
  // Least motion energy from every cell to the goal (-1 where unreachable).
  const std::vector<int>& energy_to_goal() const { return to_goal_; }
  // The energy that moves may still use: motion energy left (split) or the pool.
  int move_energy_left() const;
  const TrackingModel& knowledge() const { return knowledge_; }
  const std::vector<std::uint8_t>& visited() const { return visited_; }
  const std::vector<std::uint8_t>& serviced() const { return serviced_; }
  bool serviced_here() const { return serviced_now_; }
  const MissionSummary& summary() const { return summary_; }

 private:
  void refuse(const std::string& what) const;

  const Scenario* scenario_;
  std::optional<EnergySplit> split_;
  std::vector<int> to_goal_;
  TrackingModel knowledge_;
  CellId cell_;
  int t_ = -1;
  bool arrived_ = false;
  bool serviced_now_ = false;
  std::vector<std::uint8_t> visited_;
  std::vector<std::uint8_t> serviced_;
  MissionSummary summary_;
};

}  // namespace eisp
