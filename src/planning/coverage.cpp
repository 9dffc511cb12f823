#include "eisp/planning/coverage.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace eisp {

Coverage::Coverage(const Grid& grid, std::span<const double> rewards, int D, double lambda) {
  assign(grid, rewards, D, lambda);
}

void Coverage::assign(const Grid& grid, std::span<const double> rewards, int D, double lambda) {
  std::vector<double> discount(D + 1);
  for (int d = 0; d <= D; ++d) discount[d] = std::pow(lambda, d);
  D_ = D;
  first_.assign(1, 0);
  terms_.clear();
  first_.reserve(grid.size() + 1);
  for (CellId v = 0; v < grid.size(); ++v) {
    if (grid.free(v)) {
      const Cell at = grid.cell(v);
      for (int r = std::max(0, at.row - D); r <= std::min(grid.rows() - 1, at.row + D); ++r) {
        const int span = D - std::abs(r - at.row);
        for (int c = std::max(0, at.col - span); c <= std::min(grid.cols() - 1, at.col + span); ++c) {
          const CellId x = grid.id(r, c);
          if (grid.blocked(x) || !(rewards[x] > 0)) continue;
          const int d = std::abs(r - at.row) + std::abs(c - at.col);
          terms_.push_back({x, d, discount[d] * rewards[x]});
        }
      }
    }
    first_.push_back(static_cast<int>(terms_.size()));
  }
}

double Coverage::objective(std::span<const CellId> visited) const {
  std::vector<double> best(cells(), 0.0);
  for (CellId v : visited)
    for (const auto& t : seen_from(v)) best[t.cell] = std::max(best[t.cell], t.weight);
  double J = 0;
  for (double b : best) J += b;
  return J;
}

double Coverage::trivial_bound() const {
  std::vector<double> best(cells(), 0.0);
  for (CellId v = 0; v < cells(); ++v)
    for (const auto& t : seen_from(v)) best[t.cell] = std::max(best[t.cell], t.weight);
  double sum = 0;
  for (double b : best) sum += b;
  return sum;
}

CoverageCount::CoverageCount(const Coverage& coverage, std::span<const CellId> cells)
    : coverage_(coverage),
      width_(coverage.D() + 1),
      count_(static_cast<std::size_t>(coverage.cells()) * static_cast<std::size_t>(width_), 0),
      weight_(count_.size(), 0.0),
      nearest_(static_cast<std::size_t>(coverage.cells()), width_) {
  for (const CellId v : cells) add(v);
}

void CoverageCount::add(CellId v) {
  for (const CoverageTerm& t : coverage_.seen_from(v)) {
    const std::size_t k = index(t.cell, t.distance);
    weight_[k] = t.weight;
    if (count_[k]++ == 0 && t.distance < nearest_[t.cell]) {
      J_ += t.weight - nearest_weight(t.cell);
      nearest_[t.cell] = t.distance;
    }
  }
}

void CoverageCount::remove(CellId v) {
  for (const CoverageTerm& t : coverage_.seen_from(v)) {
    if (--count_[index(t.cell, t.distance)] > 0 || t.distance != nearest_[t.cell]) continue;
    int d = t.distance + 1;
    while (d < width_ && count_[index(t.cell, d)] == 0) ++d;
    nearest_[t.cell] = d;
    J_ += nearest_weight(t.cell) - t.weight;
  }
}

void CoverageCount::replace(std::span<const CellId> out, std::span<const CellId> in) {
  // (the cells added first: a cell in both is never unseen in between)
  for (const CellId v : in) add(v);
  for (const CellId v : out) remove(v);
}

}  // namespace eisp
