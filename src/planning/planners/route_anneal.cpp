// See route_anneal.h.
#include "eisp/planning/planners/route_anneal.h"

#include <algorithm>
#include <cmath>

#include "eisp/planning/planners/bnb_bound.h"
#include "eisp/rng.h"

namespace eisp {

namespace {

using Clock = std::chrono::steady_clock;
using bnb_bound::kColStep;
using bnb_bound::kRowStep;

constexpr int opposite(int m) {
  return (m + 2) % 4;
}

// A plan as the cells of its walk and the energy left at each: a string of moves is a plan when
// its walk from the source stays on the grid and on nodes of the product DAG (the energy left at
// a cell at least the least energy from it to the goal: the DAG's nodes, ProductDag::build) and
// first reaches the goal at its end.
class Route {
 public:
  Route(const PlanRequest& request)
      : dag_(*request.dag), grid_(*request.grid), to_goal_(request.dag->energy_to_goal()), cols_(grid_.cols()) {}

  std::vector<int> moves_of(std::span<const ProductNode> plan) const {
    std::vector<int> moves;
    moves.reserve(plan.size());
    for (std::size_t k = 1; k < plan.size(); ++k)
      moves.push_back(bnb_bound::move_direction(dag_.cell(plan[k - 1]), dag_.cell(plan[k]), cols_));
    return moves;
  }
  std::vector<int> energies_of(std::span<const ProductNode> plan) const {
    std::vector<int> energies;
    energies.reserve(plan.size());
    for (const ProductNode v : plan) energies.push_back(dag_.energy(v));
    return energies;
  }
  std::vector<ProductNode> nodes_of(std::span<const CellId> cells, std::span<const int> energies) const {
    std::vector<ProductNode> nodes(cells.size());
    for (std::size_t k = 0; k < cells.size(); ++k) nodes[k] = dag_.find(cells[k], energies[k]);
    return nodes;
  }

  // The walk of `moves` into cells and energies, false when it is not a plan. cells and
  // energies hold the walk's first `from` + 1 entries already (a walk of a string with the same
  // first `from` moves).
  bool walk(const std::vector<int>& moves, std::size_t from, std::vector<CellId>& cells,
            std::vector<int>& energies) const {
    CellId c = cells[from];
    int e = energies[from];
    for (std::size_t k = from; k < moves.size(); ++k) {
      if (c == dag_.goal()) return false;  // a plan ends at its first goal node
      const int row = c / cols_ + kRowStep[moves[k]], col = c % cols_ + kColStep[moves[k]];
      if (row < 0 || row >= grid_.rows() || col < 0 || col >= cols_) return false;
      c = row * cols_ + col;
      e -= grid_.cost(c);
      if (to_goal_[c] < 0 || e < to_goal_[c]) return false;  // (blocked cells: -1)
      cells.push_back(c);
      energies.push_back(e);
    }
    return c == dag_.goal();
  }

 private:
  const ProductDag& dag_;
  const Grid& grid_;
  const std::vector<int>& to_goal_;
  int cols_;
};

// A pair of opposite moves put in `moves` at random places (the cells between shift by one):
// the place of the first.
std::ptrdiff_t put_in_pair(std::vector<int>& moves, Rng& rng) {
  const auto size = static_cast<std::uint64_t>(moves.size()) + 1;
  auto i = static_cast<std::ptrdiff_t>(rng.below(size)), j = static_cast<std::ptrdiff_t>(rng.below(size));
  if (i > j) std::swap(i, j);
  const int m = static_cast<int>(rng.below(4));
  moves.insert(moves.begin() + j, opposite(m));
  moves.insert(moves.begin() + i, m);
  return i;
}

// One random change of `moves` into `out`: the number of its first moves that it keeps (-1 when
// the draw gave none).
std::ptrdiff_t change(const std::vector<int>& moves, std::vector<int>& out, Rng& rng) {
  const auto n = static_cast<std::uint64_t>(moves.size());
  if (n < 2) return -1;
  out = moves;
  const auto kind = rng.below(5);
  auto i = static_cast<std::ptrdiff_t>(rng.below(n)), j = static_cast<std::ptrdiff_t>(rng.below(n));
  switch (kind) {
    case 0: {  // a move taken out and put in elsewhere
      if (i == j) return -1;
      const int m = out[i];
      out.erase(out.begin() + i);
      out.insert(out.begin() + j, m);
      return std::min(i, j);
    }
    case 1:  // two moves swapped
      if (out[i] == out[j]) return -1;
      std::swap(out[i], out[j]);
      return std::min(i, j);
    case 2:
    case 4: {  // a pair of opposite moves taken out (4: and another put in)
      if (i > j) std::swap(i, j);
      if (kind == 4) {  // look for a partner of i
        j = -1;
        for (int tries = 0; tries < 64 && j < 0; ++tries) {
          const auto k = static_cast<std::ptrdiff_t>(rng.below(n));
          if (out[k] == opposite(out[i])) j = k;
        }
        if (j < 0) return -1;
        if (i > j) std::swap(i, j);
      }
      if (i == j || out[j] != opposite(out[i])) return -1;
      out.erase(out.begin() + j);
      out.erase(out.begin() + i);
      return kind == 2 ? i : std::min(i, put_in_pair(out, rng));
    }
    default:  // a pair of opposite moves put in
      return put_in_pair(out, rng);
  }
}

}  // namespace

AnnealResult anneal_route(const PlanRequest& request, const Coverage& coverage, std::span<const ProductNode> plan,
                          Clock::time_point until, std::uint64_t seed) {
  AnnealResult best{{plan.begin(), plan.end()}, 0, 0};
  std::vector<CellId> cells = path_cells(*request.dag, plan), trial_cells;
  best.objective = coverage.objective(cells);
  const Route route(request);
  std::vector<int> moves = route.moves_of(plan), changed, energies = route.energies_of(plan), trial_energies;
  // J of the current walk (its own rounding), changed by the cells a change replaces.
  CoverageCount count(coverage, cells);
  const double hot = 1e-3 * std::max(best.objective, 1e-9), cold = 1e-5 * std::max(best.objective, 1e-9);
  const double new_best = 1e-12 * std::max(best.objective, 1e-9);  // (above the running sum's rounding)
  const auto start = Clock::now();
  const double span = std::max(1e-9, std::chrono::duration<double>(until - start).count());
  Rng rng(seed);
  // The clock is read at every change (tens of nanoseconds, against a J of a few microseconds on
  // a 32x32 grid and more on larger ones: the limit holds at any size).
  for (auto now = start; now < until; now = Clock::now()) {
    const std::ptrdiff_t kept = change(moves, changed, rng);
    if (kept < 0) continue;
    const auto first = static_cast<std::size_t>(kept) + 1;  // the walks' first cells in common
    trial_cells.assign(cells.begin(), cells.begin() + static_cast<std::ptrdiff_t>(first));
    trial_energies.assign(energies.begin(), energies.begin() + static_cast<std::ptrdiff_t>(first));
    if (!route.walk(changed, static_cast<std::size_t>(kept), trial_cells, trial_energies)) continue;
    ++best.evaluations;
    // The walks differ between their first `first` cells and the last cells they share.
    std::size_t a = cells.size(), b = trial_cells.size();
    while (a > first && b > first && cells[a - 1] == trial_cells[b - 1]) --a, --b;
    const std::span<const CellId> out(cells.data() + first, a - first), in(trial_cells.data() + first, b - first);
    const double current = count.objective();
    count.replace(out, in);
    const double J = count.objective();
    if (J < current) {
      const double T =
          hot * std::pow(cold / hot, std::min(1.0, std::chrono::duration<double>(now - start).count() / span));
      if (rng.uniform() >= std::exp((J - current) / T)) {
        count.replace(in, out);
        continue;
      }
    }
    moves.swap(changed);
    cells.swap(trial_cells);
    energies.swap(trial_energies);
    if (J > best.objective + new_best) {
      const double exact = coverage.objective(cells);
      if (exact > best.objective) {
        best.objective = exact;
        best.path = route.nodes_of(cells, energies);
      }
    }
  }
  return best;
}

}  // namespace eisp
