// The robot's knowledge m(x) of every cell (paper Sec. III-B, Eq. (1); SPEC §2 "Tracking model").
#pragma once

#include <vector>

#include "eisp/model/grid.h"
#include "eisp/model/observation.h"
#include "eisp/model/refinement.h"

namespace eisp {

class TrackingModel {
 public:
  TrackingModel(const Grid& grid, const Refinement& refinement);

  // Throws InputError naming the cell ("observation[r,c]") when a symbol contradicts the
  // knowledge: it neither refines m(x) nor is refined by it (a coarser, consistent symbol is
  // accepted and changes nothing). Cells, ranges and levels are checked where the Observation is
  // made (observation_from_names).
  void check(const Observation& observation) const;
  // Applies a checked observation: a cell seen as s_u gets it when u < level(m(x)). Knowledge
  // never coarsens.
  void apply(const Observation& observation);

  SymbolId knowledge(CellId x) const { return knowledge_[x]; }
  bool observed(CellId x) const { return knowledge_[x] != refinement_->root(); }
  int level(CellId x) const { return refinement_->level(knowledge_[x]); }
  int unobserved_count() const { return unobserved_; }
  const std::vector<SymbolId>& knowledge() const { return knowledge_; }

 private:
  const Grid* grid_;
  const Refinement* refinement_;
  std::vector<SymbolId> knowledge_;  // root for unobserved and blocked cells
  int unobserved_ = 0;               // free cells still at the root
};

}  // namespace eisp
