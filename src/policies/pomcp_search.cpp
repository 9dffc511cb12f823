// POMCP's tree and simulator. Observations are grouped by the level-0 symbol found on arrival
// (which target type, or none): it alone decides the actions that follow (whether servicing is
// one) and their reward; the finer sightings of the other cells stay in each simulation's own
// knowledge, where the rollouts use them, and in the real knowledge the next root is built from.
#include "eisp/policies/pomcp_search.h"

#include <chrono>
#include <cmath>
#include <stdexcept>

namespace eisp {

PomcpSearch::PomcpSearch(const Scenario& scenario, const GoalAvoidingDistances& distances, PomcpOptions options)
    : scenario_(&scenario),
      distances_(&distances),
      options_(options),
      belief_(scenario.refinement),
      to_goal_(scenario.grid.least_energy_to(scenario.goal)) {
  const Grid& g = scenario.grid;
  const Refinement& r = scenario.refinement;
  in_range_.resize(static_cast<std::size_t>(g.size()));
  for (CellId x = 0; x < g.size(); ++x)
    for (CellId y = 0; y < g.size(); ++y)
      if (g.free(y) && g.manhattan(x, y) <= r.depth())
        in_range_[static_cast<std::size_t>(x)].push_back({y, g.manhattan(x, y)});
  for (SymbolId m = 0; m < r.size(); ++m) {
    target_of_.push_back(r.level(m) == 0 ? scenario.target_index(m) : -1);
    std::vector<double> p;
    for (const Target& t : scenario.targets) p.push_back(r.probability(m, t.node));
    target_probability_.push_back(std::move(p));
  }
}

SimState PomcpSearch::world_state(const World& world) const {
  return {world.cell(), world.energy_left(), world.knowledge().knowledge(), world.serviced(), nullptr};
}

bool PomcpSearch::may_service(const SimState& s) const {
  const int ti = target_of_[static_cast<std::size_t>(s.knowledge[static_cast<std::size_t>(s.cell)])];
  if (ti < 0 || s.serviced[static_cast<std::size_t>(s.cell)]) return false;
  return s.energy - scenario_->targets[static_cast<std::size_t>(ti)].service_energy >=
         to_goal_[static_cast<std::size_t>(s.cell)];
}

std::vector<CellId> PomcpSearch::legal_actions(const SimState& s) const {
  std::vector<CellId> actions;
  if (may_service(s)) actions.push_back(kServiceAction);
  CellId nb[4];
  const int count = scenario_->grid.neighbors(s.cell, nb);
  for (int i = 0; i < count; ++i)
    if (s.energy - scenario_->grid.cost(nb[i]) >= to_goal_[static_cast<std::size_t>(nb[i])]) actions.push_back(nb[i]);
  return actions;
}

void PomcpSearch::observe(SimState& s) const {
  const Refinement& r = scenario_->refinement;
  const auto stride = static_cast<std::size_t>(r.depth() + 1);
  for (const auto& [x, u] : in_range_[static_cast<std::size_t>(s.cell)]) {
    SymbolId& m = s.knowledge[static_cast<std::size_t>(x)];
    if (u < r.level(m)) m = (*s.chains)[static_cast<std::size_t>(x) * stride + static_cast<std::size_t>(u)];
  }
}

double PomcpSearch::apply(CellId action, SimState& s, int& group) const {
  if (action == kServiceAction) {
    const Target& t =
        scenario_->targets[static_cast<std::size_t>(target_of_[static_cast<std::size_t>(s.knowledge[s.cell])])];
    s.energy -= t.service_energy;
    s.serviced[static_cast<std::size_t>(s.cell)] = 1;
    group = 0;
    return t.reward;
  }
  s.energy -= scenario_->grid.cost(action);
  s.cell = action;
  observe(s);
  group = 1 + target_of_[static_cast<std::size_t>(s.knowledge[static_cast<std::size_t>(s.cell)])];
  return 0;
}

CellId PomcpSearch::default_action(const SimState& s, bool allow_service) const {
  if (allow_service && may_service(s)) return kServiceAction;
  const Grid& g = scenario_->grid;
  const auto& from_here = distances_->row(s.cell);
  CellId best = scenario_->goal;
  double best_value = 0;
  for (CellId c = 0; c < g.size(); ++c) {
    const int d = from_here[static_cast<std::size_t>(c)];
    if (c == s.cell || g.blocked(c) || s.serviced[static_cast<std::size_t>(c)] || d >= kUnreachable) continue;
    const int spare = s.energy - d - to_goal_[static_cast<std::size_t>(c)];
    if (spare < 0) continue;
    const auto& p = target_probability_[static_cast<std::size_t>(s.knowledge[static_cast<std::size_t>(c)])];
    double value = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (scenario_->targets[i].service_energy <= spare) value += p[i] * scenario_->targets[i].reward;
    value *= std::pow(options_.lambda, d);
    if (value > best_value) {
      best_value = value;
      best = c;
    }
  }
  CellId nb[4];
  const int count = g.neighbors(s.cell, nb);
  const int d = from_here[static_cast<std::size_t>(best)];
  for (int i = 0; i < count; ++i)
    if (g.cost(nb[i]) + (*distances_)(nb[i], best) == d) return nb[i];
  throw std::logic_error("pomcp: no least-energy step towards the chosen cell");
}

double PomcpSearch::rollout(SimState& s) const {
  double total = 0;
  int group = 0;
  while (s.cell != scenario_->goal) total += apply(default_action(s), s, group);
  return total;
}

int PomcpSearch::child(int node, std::size_t edge, int group) {
  for (const auto& [g, n] : nodes_[static_cast<std::size_t>(node)].edges[edge].children)
    if (g == group) return n;
  nodes_.emplace_back();
  const int n = static_cast<int>(nodes_.size()) - 1;
  nodes_[static_cast<std::size_t>(node)].edges[edge].children.push_back({group, n});
  return n;
}

double PomcpSearch::simulate(int node, SimState& s) {
  if (s.cell == scenario_->goal) return 0;
  if (!nodes_[static_cast<std::size_t>(node)].expanded) {
    Node& fresh = nodes_[static_cast<std::size_t>(node)];
    fresh.expanded = true;
    for (const CellId a : legal_actions(s)) fresh.edges.push_back({a, 0, 0.0, {}});
    ++fresh.visits;
    return rollout(s);
  }
  // UCB1 (untried actions first, in order).
  const Node& here = nodes_[static_cast<std::size_t>(node)];
  std::size_t pick = 0;
  double best = -1;
  for (std::size_t e = 0; e < here.edges.size(); ++e) {
    const Edge& edge = here.edges[e];
    if (edge.visits == 0) {
      pick = e;
      break;
    }
    const double ucb = edge.total / edge.visits +
                       options_.exploration_c * std::sqrt(std::log(static_cast<double>(here.visits)) / edge.visits);
    if (ucb > best) {
      best = ucb;
      pick = e;
    }
  }
  int group = 0;
  const double reward = apply(here.edges[pick].action, s, group);
  const int next = child(node, pick, group);
  const double value = reward + simulate(next, s);
  Node& after = nodes_[static_cast<std::size_t>(node)];  // `here` may have moved with nodes_
  ++after.visits;
  ++after.edges[pick].visits;
  after.edges[pick].total += value;
  return value;
}

void PomcpSearch::search(const World& world, bool may_service) {
  const Deadline deadline = deadline_after(options_.time_per_step_s);
  nodes_.assign(1, Node{});
  simulations_run_ = 0;
  at_limit_ = false;
  root_may_service_ = may_service;
  const SimState root = world_state(world);
  Node& top = nodes_[0];
  top.expanded = true;
  for (const CellId a : legal_actions(root))
    if (a != kServiceAction || may_service) top.edges.push_back({a, 0, 0.0, {}});
  std::vector<SymbolId> chains;
  for (int i = 0; i < options_.simulations; ++i) {
    if (std::chrono::steady_clock::now() >= deadline) {
      at_limit_ = true;
      break;
    }
    Rng rng = sample_rng(options_.seed, world.t(), static_cast<std::uint64_t>(i));
    belief_.draw_flat(world.grid(), root.knowledge, rng, chains);  // root sampling
    SimState s = root;
    s.chains = &chains;
    simulate(0, s);
    ++simulations_run_;
  }
}

CellId PomcpSearch::best_of(int node) const {
  const Node& n = nodes_[static_cast<std::size_t>(node)];
  const Edge* best = nullptr;
  for (const Edge& e : n.edges) {
    if (e.visits == 0) continue;
    if (!best) {
      best = &e;
      continue;
    }
    const double gain = e.total / e.visits - best->total / best->visits;
    if (gain > 1e-9 || (gain >= -1e-9 && e.visits > best->visits)) best = &e;
  }
  return best ? best->action : kNoCell;
}

CellId PomcpSearch::best_action(const World& world) const {
  const CellId a = best_of(0);
  if (a != kNoCell) return a;
  return default_action(world_state(world), root_may_service_);
}

CellId PomcpSearch::best_move_after_service(const World& world) const {
  for (const Edge& e : nodes_[0].edges)
    if (e.action == kServiceAction)
      for (const auto& [group, node] : e.children) {
        const CellId a = best_of(node);
        if (a != kNoCell) return a;
      }
  return default_action(world_state(world), false);
}

std::vector<PomcpSearch::ActionStats> PomcpSearch::root_actions() const {
  std::vector<ActionStats> out;
  for (const Edge& e : nodes_[0].edges) out.push_back({e.action, e.visits, e.visits ? e.total / e.visits : 0.0});
  return out;
}

}  // namespace eisp
