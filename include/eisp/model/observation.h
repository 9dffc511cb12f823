// What the robot sees at one arrival (SPEC §2 "Tracking model", SPEC §8 "External observations"):
// symbols of cells within D, each at the level of its Manhattan distance from the robot. The
// simulated sensor (world/sensor.h) and a caller's perception both produce an Observation; the
// tracking model checks and applies it the same way.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "eisp/model/grid.h"
#include "eisp/model/refinement.h"

namespace eisp {

struct SeenCell {
  CellId cell = kNoCell;
  SymbolId symbol = -1;  // a node of level |cell - robot|_1
};

struct Observation {
  std::vector<SeenCell> cells;
};

// A caller's observation by names: (cell, symbol name) pairs, the level of each symbol being the
// cell's distance from `robot`. Throws InputError naming the cell ("observation[r,c]") for a cell
// outside the grid, blocked, out of range, given twice, or a name that is not a symbol of that
// level.
Observation observation_from_names(const Grid& grid, const Refinement& refinement, CellId robot,
                                   const std::vector<std::pair<Cell, std::string>>& seen);

}  // namespace eisp
