// The robot's knowledge m(x) of every cell (paper Sec. III-B, Eq. (1); SPEC §2 "Tracking model").
#pragma once

#include <vector>

#include "eisp/model/environment.h"
#include "eisp/model/grid.h"
#include "eisp/model/refinement.h"

namespace eisp {

class TrackingModel {
 public:
  TrackingModel(const Grid& grid, const Refinement& refinement);

  // Observes every free cell within distance D of `robot`: a cell at distance u gets s_u when
  // u < level(m(x)). Knowledge never coarsens.
  void observe(CellId robot, const Environment& environment);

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
