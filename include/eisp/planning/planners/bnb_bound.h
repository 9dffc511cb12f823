// The bound tables of the bnb planner, built once per step: the terms seen from each
// cell, the split into high-reward and DP cells, the move gains and the DP bound to the goal.
#pragma once

#include <chrono>
#include <functional>
#include <span>

#include "eisp/planning/planners/bnb_planner.h"

namespace eisp::bnb_bound {

// A DP state's slot: the direction (N, E, S, W) of the move into the current cell, 4 for none.
inline constexpr int kSlots = 5;
inline constexpr int kNoSlot = 4;

// Direction of the move y -> z between grid neighbours (N/S tested first: with one column,
// +-1 is a vertical move).
inline int move_direction(CellId y, CellId z, int cols) {
  const CellId dz = z - y;
  if (dz == -cols) return 0;
  if (dz == cols) return 2;
  return dz == 1 ? 1 : 3;
}

using Clock = std::chrono::steady_clock;

// Fills every table of `t` but the search's own (count, nearest, current are reset), with the
// Lagrange multipliers at their start (1 on the levels the root has reached, 0 elsewhere). The
// DP runs on t.threads threads when the DAG is large. Returns false, the tables unusable, when
// `deadline` passed before they were done.
bool build(const PlanRequest& request, BnbPlanner::Tables& t, Clock::time_point deadline = Clock::time_point::max());

// Rebuilds the tables that depend on the multipliers nu (after they changed); false (the DP's
// table unusable) when `deadline` passed first.
bool rebuild(const PlanRequest& request, BnbPlanner::Tables& t, Clock::time_point deadline = Clock::time_point::max());

// The bound on what the DP's (ordinary) cells can add to the root's coverage:
// the unreached levels' Lagrange shares + the DP's best sum of credits to a goal node.
double root_bound(const PlanRequest& request, const BnbPlanner::Tables& t);

// Lowers root_bound by subgradient steps on the multipliers, towards `target` (a value it cannot
// go below: the best plan's gain over the root's coverage), at most `iterations` DP solves and
// none started unless it (and, at the end, restoring the best multipliers) is expected to end
// before `deadline` (from the time the DP took so far). Each solve's best plan (a valid plan of the DAG) goes to
// `on_plan`, which returns the target then known (e.g. raised by that plan). Leaves the tables
// at the best multipliers found and returns their root_bound. `start`, when it holds a value per
// level (the last step's multipliers), is where the descent begins on the levels not fixed.
double tighten(const PlanRequest& request, BnbPlanner::Tables& t, double target, int iterations,
               std::chrono::steady_clock::time_point deadline,
               const std::function<double(std::span<const ProductNode>)>& on_plan, std::span<const double> start = {});

}  // namespace eisp::bnb_bound
