// Full information from a mid-mission state (SPEC §3.6 from the robot's cell, its energy left and
// the targets not yet serviced): the most service reward of a walk to the goal, found exactly by
// branch and bound over service orders. Used by hindsight optimisation on sampled worlds, where
// more targets are within reach than Held-Karp's 2^k tables hold.
#pragma once

#include <chrono>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "eisp/model/environment.h"
#include "eisp/model/scenario.h"

namespace eisp {

inline constexpr int kUnreachable = std::numeric_limits<int>::max() / 4;

// Least motion energy between cells on walks that never enter the goal before their end (the
// mission ends on arrival there, SPEC §3.2), with entering costs. Rows are computed when first
// asked for; one object belongs to one thread.
class GoalAvoidingDistances {
 public:
  // The grid must outlive the object.
  GoalAvoidingDistances(const Grid& grid, CellId goal);
  // kUnreachable when no such walk exists.
  int operator()(CellId from, CellId to) const { return row(from)[static_cast<std::size_t>(to)]; }
  const std::vector<int>& row(CellId from) const;
  // The cells of a least-energy such walk, `from` first and `to` last (N, E, S, W first on ties).
  std::vector<CellId> walk(CellId from, CellId to) const;
  const Grid& grid() const { return *grid_; }
  CellId goal() const { return goal_; }

 private:
  const Grid* grid_;
  CellId goal_;
  mutable std::vector<std::vector<int>> rows_;
};

// A target that may still be serviced.
struct FiTarget {
  CellId cell = kNoCell;
  double reward = 0;
  int service_energy = 0;
};

struct FiPlan {
  bool feasible = false;       // the goal can be reached at all from the state
  double reward = 0;           // the most service reward (0 when infeasible)
  int energy_used = 0;         // motion and service energy of the plan
  std::vector<int> order;      // indices into the targets, in the order of servicing
  bool proven_optimal = true;  // false: stopped at the deadline with the best plan found
  std::int64_t nodes = 0;      // search nodes explored
};

using Deadline = std::chrono::steady_clock::time_point;
inline constexpr Deadline kNoDeadline = Deadline::max();
// The time `seconds` from now.
inline Deadline deadline_after(double seconds) {
  return std::chrono::steady_clock::now() +
         std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(seconds));
}

// The F.I. optimum from an arrival at `from` with `energy` left: an order of some of `targets`
// (each at most once; a target on `from` may be serviced now, at distance 0) with the
// least-energy legs between them and on to the goal, motion plus service energy <= energy,
// maximising the reward. Exact: any walk servicing a set in some order costs at least the sum of
// its legs' least energies, and that sum is achievable. Among plans of equal reward the first
// found in a fixed search order is returned (deterministic). Throws std::invalid_argument beyond
// 512 targets within reach.
FiPlan solve_full_information_from(const GoalAvoidingDistances& distances, CellId from, int energy,
                                   std::span<const FiTarget> targets, Deadline deadline = kNoDeadline);

// The targets of a world not yet serviced: free cells whose ground truth (`ground[x]`, a level-0
// symbol) is a target symbol, row-major, skipping cells marked in `serviced` (empty: none).
std::vector<FiTarget> remaining_targets(const Scenario& scenario, std::span<const SymbolId> ground,
                                        std::span<const std::uint8_t> serviced = {});
// Every cell's ground truth (-1 for blocked cells).
std::vector<SymbolId> ground_truths(const Environment& environment);

// The cells of the plan's walk, `from` first and the goal last.
std::vector<CellId> plan_walk(const GoalAvoidingDistances& distances, CellId from, std::span<const FiTarget> targets,
                              const FiPlan& plan);

}  // namespace eisp
