// See route_anneal.h.
#include "eisp/planning/planners/route_anneal.h"

#include <algorithm>
#include <cmath>

#include "eisp/planning/planners/bnb_bound.h"
#include "eisp/rng.h"

namespace eisp {

namespace {

using Clock = std::chrono::steady_clock;

constexpr int kRowStep[4] = {-1, 0, 1, 0};  // N, E, S, W (bnb_bound::move_direction)
constexpr int kColStep[4] = {0, 1, 0, -1};
constexpr int opposite(int m) {
  return (m + 2) % 4;
}

class Route {
 public:
  Route(const PlanRequest& request)
      : dag_(*request.dag), source_(request.source), cols_(request.grid->cols()), rows_(request.grid->rows()) {}

  std::vector<int> moves_of(std::span<const ProductNode> plan) const {
    std::vector<int> moves;
    moves.reserve(plan.size());
    for (std::size_t k = 1; k < plan.size(); ++k)
      moves.push_back(bnb_bound::move_direction(dag_.cell(plan[k - 1]), dag_.cell(plan[k]), cols_));
    return moves;
  }

  // The walk of `moves` from the source into nodes and cells; false when it is not a plan.
  bool walk(const std::vector<int>& moves, std::vector<ProductNode>& nodes, std::vector<CellId>& cells) const {
    ProductNode v = source_;
    nodes.assign(1, v);
    cells.assign(1, dag_.cell(v));
    for (const int m : moves) {
      if (dag_.is_goal(v)) return false;  // a plan ends at its first goal node
      const CellId c = dag_.cell(v);
      const int row = c / cols_ + kRowStep[m], col = c % cols_ + kColStep[m];
      if (row < 0 || row >= rows_ || col < 0 || col >= cols_) return false;
      const CellId z = row * cols_ + col;
      ProductNode next = kNoNode;
      for (const ProductNode w : dag_.successors(v))
        if (dag_.cell(w) == z) {
          next = w;
          break;
        }
      if (next == kNoNode) return false;
      v = next;
      nodes.push_back(v);
      cells.push_back(z);
    }
    return dag_.is_goal(v);
  }

 private:
  const ProductDag& dag_;
  ProductNode source_;
  int cols_, rows_;
};

// One random change of `moves` into `out`; false when the draw gave none.
bool change(const std::vector<int>& moves, std::vector<int>& out, Rng& rng) {
  const auto n = static_cast<std::uint64_t>(moves.size());
  if (n < 2) return false;
  out = moves;
  const auto kind = rng.below(5);
  auto i = static_cast<std::ptrdiff_t>(rng.below(n)), j = static_cast<std::ptrdiff_t>(rng.below(n));
  switch (kind) {
    case 0: {  // a move taken out and put in elsewhere
      if (i == j) return false;
      const int m = out[i];
      out.erase(out.begin() + i);
      out.insert(out.begin() + j, m);
      return true;
    }
    case 1:  // two moves swapped
      if (out[i] == out[j]) return false;
      std::swap(out[i], out[j]);
      return true;
    case 2:
    case 4: {  // a pair of opposite moves taken out (4: and another put in)
      if (i > j) std::swap(i, j);
      if (kind == 4) {  // look for a partner of i
        j = -1;
        for (int tries = 0; tries < 64 && j < 0; ++tries) {
          const auto k = static_cast<std::ptrdiff_t>(rng.below(n));
          if (out[k] == opposite(out[i])) j = k;
        }
        if (j < 0) return false;
        if (i > j) std::swap(i, j);
      }
      if (i == j || out[j] != opposite(out[i])) return false;
      out.erase(out.begin() + j);
      out.erase(out.begin() + i);
      if (kind == 2) return true;
      [[fallthrough]];
    }
    default: {  // a pair of opposite moves put in: the cells between shift by one
      const auto size = static_cast<std::uint64_t>(out.size()) + 1;
      i = static_cast<std::ptrdiff_t>(rng.below(size));
      j = static_cast<std::ptrdiff_t>(rng.below(size));
      if (i > j) std::swap(i, j);
      const int m = static_cast<int>(rng.below(4));
      out.insert(out.begin() + j, opposite(m));
      out.insert(out.begin() + i, m);
      return true;
    }
  }
}

}  // namespace

AnnealResult anneal_route(const PlanRequest& request, const Coverage& coverage, std::span<const ProductNode> plan,
                          Clock::time_point until, std::uint64_t seed) {
  AnnealResult best{{plan.begin(), plan.end()}, 0, 0};
  std::vector<CellId> cells = path_cells(*request.dag, plan);
  best.objective = coverage.objective(cells);
  const Route route(request);
  std::vector<int> moves = route.moves_of(plan), changed;
  std::vector<ProductNode> nodes;
  double current = best.objective;
  const double hot = 1e-3 * std::max(best.objective, 1e-9), cold = 1e-5 * std::max(best.objective, 1e-9);
  const auto start = Clock::now();
  const double span = std::max(1e-9, std::chrono::duration<double>(until - start).count());
  Rng rng(seed);
  // The clock is read at every change (tens of nanoseconds, against a J of a few microseconds on
  // a 32x32 grid and more on larger ones: the limit holds at any size).
  for (auto now = start; now < until; now = Clock::now()) {
    if (!change(moves, changed, rng) || !route.walk(changed, nodes, cells)) continue;
    ++best.evaluations;
    const double J = coverage.objective(cells);
    if (J < current) {
      const double T =
          hot * std::pow(cold / hot, std::min(1.0, std::chrono::duration<double>(now - start).count() / span));
      if (rng.uniform() >= std::exp((J - current) / T)) continue;
    }
    current = J;
    moves.swap(changed);
    if (J > best.objective) {
      best.objective = J;
      best.path = nodes;
    }
  }
  return best;
}

}  // namespace eisp
