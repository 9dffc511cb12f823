// The coverage objective J of a plan (SPEC §3.4, paper Eq. (2)-(3) with lambda^d):
// J = sum over free cells c of max(0, max over visited v with |c - v|_1 <= D of lambda^|c-v| R(c)).
#pragma once

#include <cstddef>
#include <cstdint>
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
  int D() const { return D_; }  // the sensing range it was built with

 private:
  int D_ = 0;
  std::vector<int> first_{0};
  std::vector<CoverageTerm> terms_;
};

// J of a multiset of cells (Coverage::objective, from the same terms) kept up to date as cells
// are added and taken out: for every cell the visits at each distance 0..D that see it, and its
// nearest (its weight lambda^d R falls with d). A change costs the terms of the cells changed,
// not a pass over the grid (route_anneal.h). The running sum has its own rounding: within about
// 1e-15 x J per change of Coverage::objective of the same cells.
class CoverageCount {
 public:
  // `coverage` must outlive the count.
  explicit CoverageCount(const Coverage& coverage, std::span<const CellId> cells = {});
  double objective() const { return J_; }
  void add(CellId v);
  // v must be in the multiset.
  void remove(CellId v);
  // The cells `out` taken out and `in` added.
  void replace(std::span<const CellId> out, std::span<const CellId> in);

 private:
  std::size_t index(CellId c, int d) const {
    return static_cast<std::size_t>(c) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(d);
  }
  double nearest_weight(CellId c) const { return nearest_[c] < width_ ? weight_[index(c, nearest_[c])] : 0.0; }

  const Coverage& coverage_;
  int width_;                         // D + 1
  std::vector<std::uint32_t> count_;  // visits of cell c at distance d: count_[index(c, d)]
  std::vector<double> weight_;        // their weight (set at the first visit)
  std::vector<int> nearest_;          // the least d with a visit, width_ if none
  double J_ = 0;
};

}  // namespace eisp
