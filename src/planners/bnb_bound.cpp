// The bound tables of the bnb planner (issue 3): see bnb_bound.h.
#include "eisp/planners/bnb_bound.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

namespace eisp::bnb_bound {

namespace {

constexpr double kNegInf = -std::numeric_limits<double>::infinity();
constexpr int kRowStep[4] = {-1, 0, 1, 0};
constexpr int kColStep[4] = {0, 1, 0, -1};

void build_terms(const PlanRequest& request, BnbPlanner::Tables& t) {
  const Grid& grid = *request.grid;
  const int D = request.D;
  t.D = D;
  t.cols = grid.cols();
  t.term_first.assign(1, 0);
  t.term_cell.clear();
  t.term_dist.clear();
  t.term_weight.clear();
  t.weight.assign(static_cast<std::size_t>(grid.size()) * (D + 1), 0.0);
  for (CellId c = 0; c < grid.size(); ++c) {
    const double R = request.rewards[c];
    if (grid.blocked(c) || !(R > 0)) continue;
    for (int d = 0; d <= D; ++d) t.weight[static_cast<std::size_t>(c) * (D + 1) + d] = std::pow(request.lambda, d) * R;
  }
  for (CellId v = 0; v < grid.size(); ++v) {
    if (grid.free(v)) {
      const Cell at = grid.cell(v);
      for (int r = std::max(0, at.row - D); r <= std::min(grid.rows() - 1, at.row + D); ++r) {
        const int span = D - std::abs(r - at.row);
        for (int col = std::max(0, at.col - span); col <= std::min(grid.cols() - 1, at.col + span); ++col) {
          const CellId c = grid.id(r, col);
          if (grid.blocked(c) || !(request.rewards[c] > 0)) continue;
          t.term_cell.push_back(c);
          const int d = std::abs(r - at.row) + std::abs(col - at.col);
          t.term_dist.push_back(static_cast<std::int8_t>(d));
          t.term_weight.push_back(t.weight[static_cast<std::size_t>(c) * (D + 1) + d]);
        }
      }
    }
    t.term_first.push_back(static_cast<std::int32_t>(t.term_cell.size()));
  }
  t.count.assign(t.weight.size(), 0);
  t.nearest.assign(static_cast<std::size_t>(grid.size()), static_cast<std::int8_t>(D + 1));
  t.current.assign(static_cast<std::size_t>(grid.size()), 0.0);
}

// Splits the cells with R > 0: the high-reward ones (well above the most common reward, which is
// the unobserved cells' one) are bounded by their capacity, the others by the DP. Any split is
// admissible: each cell's increase of J is bounded by one of the two.
void build_high(const PlanRequest& request, BnbPlanner::Tables& t) {
  constexpr std::size_t kMaxHigh = 48;
  const Grid& grid = *request.grid;
  const ProductDag& dag = *request.dag;
  const int D = t.D, cells = grid.size();
  std::vector<double> positive;
  for (CellId c = 0; c < cells; ++c)
    if (grid.free(c) && request.rewards[c] > 0) positive.push_back(request.rewards[c]);
  std::sort(positive.begin(), positive.end());
  double mode = 0;
  for (std::size_t i = 0, run = 0, best_run = 0; i < positive.size(); ++i) {
    run = (i > 0 && positive[i] == positive[i - 1]) ? run + 1 : 1;
    if (run > best_run) best_run = run, mode = positive[i];
  }
  t.high_cells.clear();
  for (CellId c = 0; c < cells; ++c)
    if (grid.free(c) && request.rewards[c] > 1.5 * mode) t.high_cells.push_back(c);
  if (t.high_cells.size() > kMaxHigh) {
    std::nth_element(t.high_cells.begin(), t.high_cells.begin() + kMaxHigh, t.high_cells.end(),
                     [&](CellId a, CellId b) { return request.rewards[a] > request.rewards[b]; });
    t.high_cells.resize(kMaxHigh);
  }
  t.high_index.assign(static_cast<std::size_t>(cells), -1);
  for (std::size_t h = 0; h < t.high_cells.size(); ++h) t.high_index[t.high_cells[h]] = static_cast<int>(h);
  t.near_high.assign(static_cast<std::size_t>(cells), 0);
  for (CellId v = 0; v < cells; ++v)
    for (int k = t.term_first[v]; k < t.term_first[v + 1]; ++k)
      if (t.high_index[t.term_cell[k]] >= 0) t.near_high[v] = 1;
  // need[h][x][d] = min over y within d of c_h of |x - y|_1 + energy_to_goal(y): a lower bound
  // on the energy a plan from x needs to see c_h from distance d (moves cost >= 1).
  const auto& to_goal = dag.energy_to_goal();
  constexpr int kFar = 1 << 29;
  t.high_need.assign(t.high_cells.size() * static_cast<std::size_t>(cells) * (D + 1), kFar);
  for (std::size_t h = 0; h < t.high_cells.size(); ++h) {
    const CellId c = t.high_cells[h];
    for (CellId y = 0; y < cells; ++y) {
      const int d = grid.manhattan(c, y);
      if (d > D || grid.blocked(y) || to_goal[y] < 0) continue;
      for (CellId x = 0; x < cells; ++x) {
        std::int32_t* need = &t.high_need[(x * t.high_cells.size() + h) * (D + 1)];
        const int e = grid.manhattan(x, y) + to_goal[y];
        for (int k = d; k <= D; ++k) need[k] = std::min(need[k], e);
      }
    }
  }
}

// move_gain[z][m][s]: for a move into z in direction m from y, y entered in direction s from p
// (4: no p), the sum over c seen from z of max(0, w(c,z) - max(w(c,y), w(c,p))). Measured
// against the last two cells only, the gain bounds the true gain of the move (issue 3), and it
// depends on cells alone. (A third cell back adds nothing: on the grid, what it sees of z's
// neighbourhood is seen at least as closely from y or p; measured, identical bounds.)
void build_move_gains(const Grid& grid, BnbPlanner::Tables& t) {
  const int D = t.D;
  t.move_gain.assign(static_cast<std::size_t>(grid.size()) * 4 * kSlots, 0.0);
  auto w = [&](CellId c, int row, int col) {
    const Cell at = grid.cell(c);
    const int d = std::abs(at.row - row) + std::abs(at.col - col);
    return d <= D ? t.weight[static_cast<std::size_t>(c) * (D + 1) + d] : 0.0;
  };
  for (CellId z = 0; z < grid.size(); ++z) {
    if (grid.blocked(z)) continue;
    const Cell zc = grid.cell(z);
    for (int m = 0; m < 4; ++m) {
      const int yr = zc.row - kRowStep[m], ycol = zc.col - kColStep[m];
      if (!grid.inside(yr, ycol) || grid.blocked(grid.id(yr, ycol))) continue;
      for (int s = 0; s < kSlots; ++s) {
        const int pr = s == kNoSlot ? -1 : yr - kRowStep[s], pcol = s == kNoSlot ? -1 : ycol - kColStep[s];
        const bool has_p = s != kNoSlot && grid.inside(pr, pcol) && grid.free(grid.id(pr, pcol));
        if (s != kNoSlot && !has_p) continue;
        double gain = 0;
        for (int k = t.term_first[z]; k < t.term_first[z + 1]; ++k) {
          const CellId c = t.term_cell[k];
          if (t.high_index[c] >= 0) continue;
          double before = w(c, yr, ycol);
          if (has_p) before = std::max(before, w(c, pr, pcol));
          gain += std::max(0.0, t.weight[static_cast<std::size_t>(c) * (D + 1) + t.term_dist[k]] - before);
        }
        t.move_gain[(static_cast<std::size_t>(z) * 4 + m) * kSlots + s] = gain;
      }
    }
  }
}

// Backward DP over (node, direction into its cell): the best sum of move gains to a goal node.
// Indices increase along edges, so one sweep from the last node down to the source suffices.
void build_to_go(const PlanRequest& request, BnbPlanner::Tables& t) {
  const ProductDag& dag = *request.dag;
  t.to_go.resize(static_cast<std::size_t>(dag.node_count()) * kSlots);
  for (ProductNode v = dag.node_count() - 1; v >= request.source; --v) {
    double* out = &t.to_go[static_cast<std::size_t>(v) * kSlots];
    std::fill(out, out + kSlots, 0.0);
    if (dag.is_goal(v)) continue;
    std::fill(out, out + kSlots, kNegInf);
    const CellId y = dag.cell(v);
    for (ProductNode w : dag.successors(v)) {
      const CellId z = dag.cell(w);
      const int m = move_direction(y, z, t.cols);
      const double rest = t.to_go[static_cast<std::size_t>(w) * kSlots + m];
      const double* gain = &t.move_gain[(static_cast<std::size_t>(z) * 4 + m) * kSlots];
      for (int s = 0; s < kSlots; ++s) out[s] = std::max(out[s], gain[s] + rest);
    }
  }
}

}  // namespace

void build(const PlanRequest& request, BnbPlanner::Tables& t) {
  build_terms(request, t);
  build_high(request, t);
  build_move_gains(*request.grid, t);
  build_to_go(request, t);
}

}  // namespace eisp::bnb_bound
