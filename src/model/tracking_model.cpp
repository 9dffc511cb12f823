#include "eisp/model/tracking_model.h"

#include <algorithm>

namespace eisp {

TrackingModel::TrackingModel(const Grid& grid, const Refinement& refinement)
    : grid_(&grid),
      refinement_(&refinement),
      knowledge_(grid.size(), refinement.root()),
      unobserved_(grid.free_count()) {}

void TrackingModel::observe(CellId robot, const Environment& environment) {
  const int depth = refinement_->depth();
  const Cell at = grid_->cell(robot);
  for (int r = std::max(0, at.row - depth); r <= std::min(grid_->rows() - 1, at.row + depth); ++r) {
    const int span = depth - std::abs(r - at.row);
    for (int c = std::max(0, at.col - span); c <= std::min(grid_->cols() - 1, at.col + span); ++c) {
      const CellId x = grid_->id(r, c);
      if (grid_->blocked(x)) continue;
      const int u = std::abs(r - at.row) + std::abs(c - at.col);
      if (u < refinement_->level(knowledge_[x])) {
        if (knowledge_[x] == refinement_->root()) --unobserved_;
        knowledge_[x] = environment.symbol(x, u);
      }
    }
  }
}

}  // namespace eisp
