// A scenario: the grid, the refinement, the targets, the budget, the hidden environment's
// specification and the planner options (SPEC §5 "Scenario file").
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "eisp/model/grid.h"
#include "eisp/model/refinement.h"
#include "eisp/planning/planner_options.h"

namespace eisp {

struct Target {
  std::string symbol;
  SymbolId node = -1;      // its level-0 node in the refinement
  double reward = 0;       // r(l) > 0
  int service_energy = 0;  // e(l) > 0
};

// What a scenario says of one cell's hidden content.
struct CellSpec {
  Cell cell;
  std::optional<std::string> symbol;              // ground truth only: chain drawn conditioned on it
  std::optional<std::vector<std::string>> chain;  // the whole chain, level D down to level 0
};

struct Scenario {
  Grid grid;
  CellId start = kNoCell;
  CellId goal = kNoCell;
  int energy = 0;
  Refinement refinement;
  std::vector<Target> targets;
  std::uint64_t environment_seed = 1;
  std::vector<CellSpec> cells;
  PlannerOptions planner;

  // Index of the target whose level-0 node is `ground`, or -1.
  int target_index(SymbolId ground) const;
  double min_service_energy() const;
};

}  // namespace eisp
