#include "eisp/world/world.h"

#include "eisp/input_error.h"

namespace eisp {

World::World(const Scenario& scenario, std::optional<EnergySplit> split)
    : scenario_(&scenario),
      split_(split),
      to_goal_(scenario.grid.least_energy_to(scenario.goal)),
      knowledge_(scenario.grid, scenario.refinement),
      cell_(scenario.start),
      visited_(scenario.grid.size(), 0),
      serviced_(scenario.grid.size(), 0) {
  if (to_goal_[scenario.start] < 0 || move_energy_left() < to_goal_[scenario.start])
    throw InputError(
        "energy", "the goal cannot be reached from the start with motion energy " + std::to_string(move_energy_left()));
}

void World::refuse(const std::string& what) const {
  const Cell c = grid().cell(cell_);
  throw RuleViolation("world: refused at t = " + std::to_string(t_) + ", cell [" + std::to_string(c.row) + "," +
                      std::to_string(c.col) + "]: " + what);
}

std::optional<int> World::motion_energy_left() const {
  if (!split_) return std::nullopt;
  return split_->E_eps - summary_.motion_energy_used;
}

std::optional<int> World::service_energy_left() const {
  if (!split_) return std::nullopt;
  return split_->E_kappa - summary_.service_energy_used;
}

int World::move_energy_left() const {
  return split_ ? *motion_energy_left() : energy_left();
}

void World::arrive(const Observation& observation) {
  if (arrived_) refuse("a second arrival without a move");
  knowledge_.check(observation);
  knowledge_.apply(observation);
  ++t_;
  arrived_ = true;
  serviced_now_ = false;
  visited_[cell_] = 1;
}

int World::target_here() const {
  const SymbolId m = knowledge_.knowledge(cell_);
  if (scenario_->refinement.level(m) != 0) return -1;
  return scenario_->target_index(m);
}

bool World::can_service() const {
  const int ti = target_here();
  if (!arrived_ || ti < 0 || serviced_[cell_]) return false;
  const int e = scenario_->targets[static_cast<std::size_t>(ti)].service_energy;
  if (split_) return e <= *service_energy_left();
  return energy_left() - e >= to_goal_[cell_];
}

Service World::service() {
  if (!can_service()) {
    const int ti = target_here();
    refuse(ti < 0             ? "no target here to service"
           : !arrived_        ? "a service away from an arrival"
           : serviced_[cell_] ? "this target was serviced already"
                              : "the service energy is not affordable (the goal must stay reachable)");
  }
  const Target& target = scenario_->targets[static_cast<std::size_t>(target_here())];
  serviced_[cell_] = 1;
  serviced_now_ = true;
  summary_.service_reward += target.reward;
  summary_.service_energy_used += target.service_energy;
  ++summary_.targets_serviced;
  return Service{target.symbol, target.reward};
}

bool World::can_move(CellId next) const {
  if (!arrived_ || at_goal() || next < 0 || next >= grid().size()) return false;
  if (grid().blocked(next) || grid().manhattan(cell_, next) != 1) return false;
  return to_goal_[next] >= 0 && move_energy_left() - grid().cost(next) >= to_goal_[next];
}

void World::move(CellId next) {
  if (!can_move(next)) {
    const bool bad_cell = next < 0 || next >= grid().size();
    refuse(!arrived_                            ? "a move before the arrival was observed"
           : at_goal()                          ? "a move from the goal (the mission has ended)"
           : bad_cell                           ? "a move outside the grid"
           : grid().blocked(next)               ? "a move into a blocked cell"
           : grid().manhattan(cell_, next) != 1 ? "a move that is not one N/E/S/W step"
                                                : "a move after which the goal is out of reach");
  }
  summary_.motion_energy_used += grid().cost(next);
  ++summary_.moves;
  cell_ = next;
  arrived_ = false;
}

}  // namespace eisp
