// The bound tables of the bnb planner (issue 3), built once per step: the terms seen from each
// cell, the split into high-reward and DP cells, the move gains and the DP bound to the goal.
#pragma once

#include "eisp/planners/bnb_planner.h"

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

// Fills every table of `t` but the search's own (count, nearest, current are reset).
void build(const PlanRequest& request, BnbPlanner::Tables& t);

}  // namespace eisp::bnb_bound
