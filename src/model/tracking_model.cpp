#include "eisp/model/tracking_model.h"

#include "eisp/input_error.h"

namespace eisp {

TrackingModel::TrackingModel(const Grid& grid, const Refinement& refinement)
    : grid_(&grid),
      refinement_(&refinement),
      knowledge_(grid.size(), refinement.root()),
      unobserved_(grid.free_count()) {}

void TrackingModel::check(const Observation& observation) const {
  for (const SeenCell& seen : observation.cells) {
    const SymbolId m = knowledge_[seen.cell];
    if (refinement_->refines(seen.symbol, m) || refinement_->refines(m, seen.symbol)) continue;
    const Cell c = grid_->cell(seen.cell);
    throw InputError("observation[" + std::to_string(c.row) + "," + std::to_string(c.col) + "]",
                     "\"" + refinement_->name(seen.symbol) + "\" (level " +
                         std::to_string(refinement_->level(seen.symbol)) + ") contradicts the cell's knowledge \"" +
                         refinement_->name(m) + "\" (level " + std::to_string(refinement_->level(m)) +
                         "): it is not a refinement of it");
  }
}

void TrackingModel::apply(const Observation& observation) {
  for (const SeenCell& seen : observation.cells) {
    SymbolId& m = knowledge_[seen.cell];
    if (refinement_->level(seen.symbol) >= refinement_->level(m)) continue;
    if (m == refinement_->root()) --unobserved_;
    m = seen.symbol;
  }
}

}  // namespace eisp
