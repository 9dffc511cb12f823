// The coverage objective J of a plan (SPEC §3.4, paper Eq. (2)-(3) with lambda^d):
// J = sum over free cells c of max(0, max over visited v with |c - v|_1 <= D of lambda^|c-v| R(c)).
#pragma once

#include <span>
#include <vector>

#include "eisp/model/grid.h"

namespace eisp {

// A cell c seen from a visited cell v at distance d = |c - v|_1, with weight
// w(c, v) = lambda^d R(c) > 0.
struct CoverageTerm {
  CellId cell;
  int distance;
  double weight;
};

class Coverage {
 public:
  // Only cells with R(c) > 0 can add to J, so only they get terms.
  Coverage(const Grid& grid, std::span<const double> rewards, int D, double lambda);
  Coverage() = default;  // no cells
  // The same as constructing anew, keeping the memory (a planner rebuilds it every step).
  void assign(const Grid& grid, std::span<const double> rewards, int D, double lambda);

  // Terms of the free cells seen from v (v itself included), weight > 0.
  std::span<const CoverageTerm> seen_from(CellId v) const {
    return {terms_.data() + first_[v], terms_.data() + first_[v + 1]};
  }
  // J of the set of cells `visited` (a path's cells; repeats allowed).
  double objective(std::span<const CellId> visited) const;
  // Every cell at its best weight from anywhere: an upper bound on J that needs no search.
  double trivial_bound() const;
  int cells() const { return static_cast<int>(first_.size()) - 1; }

 private:
  std::vector<int> first_{0};
  std::vector<CoverageTerm> terms_;
};

}  // namespace eisp
