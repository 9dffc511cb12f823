#include "eisp/world/sensor.h"

#include <algorithm>
#include <cstdlib>

namespace eisp {

Observation SimulatedSensor::observe(CellId robot) {
  const int depth = refinement_->depth();
  const Cell at = grid_->cell(robot);
  Observation out;
  for (int r = std::max(0, at.row - depth); r <= std::min(grid_->rows() - 1, at.row + depth); ++r) {
    const int span = depth - std::abs(r - at.row);
    for (int c = std::max(0, at.col - span); c <= std::min(grid_->cols() - 1, at.col + span); ++c) {
      const CellId x = grid_->id(r, c);
      if (grid_->blocked(x)) continue;
      const int u = std::abs(r - at.row) + std::abs(c - at.col);
      out.cells.push_back({x, environment_->symbol(x, u)});
    }
  }
  return out;
}

}  // namespace eisp
