#include "eisp/model/observation.h"

#include "eisp/input_error.h"

namespace eisp {

Observation observation_from_names(const Grid& grid, const Refinement& refinement, CellId robot,
                                   const std::vector<std::pair<Cell, std::string>>& seen) {
  Observation out;
  std::vector<std::uint8_t> given(static_cast<std::size_t>(grid.size()), 0);
  for (const auto& [cell, name] : seen) {
    const std::string path = "observation[" + std::to_string(cell.row) + "," + std::to_string(cell.col) + "]";
    if (!grid.inside(cell.row, cell.col)) throw InputError(path, "the cell is outside the grid");
    const CellId x = grid.id(cell);
    if (grid.blocked(x)) throw InputError(path, "the cell is blocked: it carries no symbol");
    const int u = grid.manhattan(x, robot);
    if (u > refinement.depth())
      throw InputError(path, "the cell is at distance " + std::to_string(u) +
                                 " from the robot, beyond the range D = " + std::to_string(refinement.depth()));
    if (given[x]) throw InputError(path, "the cell is given twice");
    given[x] = 1;
    const auto symbol = refinement.find(u, name);
    if (!symbol)
      throw InputError(path, "\"" + name + "\" is not a symbol of level " + std::to_string(u) +
                                 " (the cell's distance from the robot)");
    out.cells.push_back({x, *symbol});
  }
  return out;
}

}  // namespace eisp
