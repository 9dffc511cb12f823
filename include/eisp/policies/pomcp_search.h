// The search of the pomcp policy (SPEC §7; Silver and Veness, "Monte-Carlo Planning in Large
// POMDPs", NeurIPS 2010): UCB1 over a tree of action histories with grouped observations, root
// sampling of whole worlds from the exact factored belief, and rollouts by a default policy that
// keeps the goal reachable. The reward is the service reward.
#pragma once

#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

#include "eisp/policies/belief.h"
#include "eisp/policies/full_information.h"
#include "eisp/world/world.h"

namespace eisp {

struct PomcpOptions {
  int simulations = 1600;
  double exploration_c = 4;
  double time_per_step_s = 1;
  std::uint64_t seed = 1;
  double lambda = 0.5;  // the default policy's discount of a cell's expected reward by its distance
};

// A robot's state inside one simulation: its cell, energy, knowledge and services, in a world
// drawn at the root (chains[x * (D + 1) + d]; empty for the real world, which is not observed).
struct SimState {
  CellId cell = kNoCell;
  int energy = 0;
  std::vector<SymbolId> knowledge;
  std::vector<std::uint8_t> serviced;
  const std::vector<SymbolId>* chains = nullptr;
};

// An action: service the target here, or move to a neighbour.
inline constexpr CellId kServiceAction = -2;

class PomcpSearch {
 public:
  // The scenario and the distances must outlive the search.
  PomcpSearch(const Scenario& scenario, const GoalAvoidingDistances& distances, PomcpOptions options);

  // A new tree from the world's state at an arrival; `may_service`: servicing here is an action
  // (the world allows it). Runs the simulations, or fewer when time_per_step_s runs out.
  void search(const World& world, bool may_service);
  // The root's best action (highest mean return of those tried; ties to more visits, then to the
  // first in service, N, E, S, W order), or the default policy's when none was tried.
  CellId best_action(const World& world) const;
  // The best move after the root's service (the service child's best), or the default policy's.
  CellId best_move_after_service(const World& world) const;

  int simulations_run() const { return simulations_run_; }
  bool at_limit() const { return at_limit_; }
  struct ActionStats {
    CellId action = kNoCell;
    int visits = 0;
    double mean = 0;
  };
  std::vector<ActionStats> root_actions() const;

  // The default policy (rollouts, and the fallback): service whenever the goal stays reachable;
  // else a step on a least-energy walk to the cell with the highest lambda^d * expected service
  // reward (of the target types still affordable there) from which the goal stays reachable, or
  // to the goal when none is worth anything. `allow_service` false: a move only.
  CellId default_action(const SimState& state, bool allow_service = true) const;

 private:
  struct Edge {
    CellId action = kNoCell;
    int visits = 0;
    double total = 0;
    std::vector<std::pair<int, int>> children;  // (observation group, node)
  };
  struct Node {
    int visits = 0;
    bool expanded = false;
    std::vector<Edge> edges;
  };

  double simulate(int node, SimState& state);
  double rollout(SimState& state) const;
  // Applies an action; returns its reward and sets `group` to the observation group that follows.
  double apply(CellId action, SimState& state, int& group) const;
  void observe(SimState& state) const;
  std::vector<CellId> legal_actions(const SimState& state) const;
  bool may_service(const SimState& state) const;
  int child(int node, std::size_t edge, int group);
  CellId best_of(int node) const;
  SimState world_state(const World& world) const;

  const Scenario* scenario_;
  const GoalAvoidingDistances* distances_;
  PomcpOptions options_;
  BeliefSampler belief_;
  std::vector<int> to_goal_;
  std::vector<std::vector<std::pair<CellId, int>>> in_range_;  // per cell: free cells within D, distance
  std::vector<int> target_of_;                                 // per symbol: target index, or -1
  std::vector<std::vector<double>> target_probability_;        // per symbol: P(target type | symbol)
  std::vector<Node> nodes_;
  bool root_may_service_ = false;
  int simulations_run_ = 0;
  bool at_limit_ = false;
};

}  // namespace eisp
