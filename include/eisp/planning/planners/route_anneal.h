// Simulated annealing over a plan's route: an incumbent search for the steps a search cannot
// prove in its time (docs/design.md 32). It changes the plan as a string of moves (N, E, S, W):
// a move taken out and put in elsewhere (the cells between shift by one), two moves swapped, a
// pair of opposite moves put in or taken out (a detour of two moves more or less), or both of
// the last at once. A string is a plan when its walk from the source is a path of the product
// DAG that first reaches a goal node at its end, so every plan it returns is a valid one. A
// change is valued by the cells it changes (CoverageCount), its walk checked from its first
// changed move (docs/design.md 33).
#pragma once

#include <chrono>
#include <cstdint>
#include <span>
#include <vector>

#include "eisp/planning/coverage.h"
#include "eisp/planning/planner.h"

namespace eisp {

struct AnnealResult {
  std::vector<ProductNode> path;  // the best plan seen (the start plan when none was better)
  double objective = 0;           // its J
  std::int64_t evaluations = 0;   // plans whose J was computed
};

// From `plan` (product nodes from request.source to a goal node), until `until`: each changed
// string is kept when its J is at least the current one's, or else with probability
// exp((J - J_current) / T), T falling geometrically with the time from 1e-3 to 1e-5 x the start
// plan's J. The draws come from `seed`; as T follows the clock, the plan found also depends on
// the machine's speed (like any plan cut short by a time limit). `coverage` is the request's (J
// of a set of cells).
AnnealResult anneal_route(const PlanRequest& request, const Coverage& coverage, std::span<const ProductNode> plan,
                          std::chrono::steady_clock::time_point until, std::uint64_t seed);

}  // namespace eisp
