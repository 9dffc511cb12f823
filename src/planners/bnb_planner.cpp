// Branch and bound for the maximum-coverage plan (SPEC §3.4, issue 3): DFS over product paths,
// exact coverage kept by per-(cell, distance) counters, pruning by a DP bound built per step.
#include "eisp/planners/bnb_planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "eisp/planners/bnb_bound.h"
#include "eisp/rng.h"

namespace eisp {

namespace {

using Clock = std::chrono::steady_clock;
using bnb_bound::kNoSlot;
using bnb_bound::kSlots;
using bnb_bound::move_direction;
inline int next_slot(int, int m) {
  return m;
}
// States with less spare energy than this skip the table of finished states (measured: their
// repeats are rare and a look-up is a cache miss).
constexpr int kSeenMinSpare = 4;
// Aspiration floor: incumbent + kAspiration * gap, while the gap exceeds kAspirationMinGap * J.
constexpr double kAspiration = 0.5;
constexpr double kAspirationLater = 0.25;  // after a failed pass: the optimum is nearer the incumbent
constexpr double kAspirationMinGap = 2e-3;
// Share of the time limit after which a floor pass that has not reached its floor is abandoned.
constexpr double kFloorTimeShare = 0.5;
constexpr double kNegInf = -std::numeric_limits<double>::infinity();

void prepare_seen(const Grid& grid, BnbPlanner::Tables& t) {
  t.seen.reset(grid.size());
  t.path_set.assign(t.seen.words(), 0);
  const std::size_t keys = 2 * static_cast<std::size_t>(grid.size());
  if (t.cell_key.size() != keys) {
    t.cell_key.resize(keys);
    for (std::size_t i = 0; i < keys; ++i) t.cell_key[i] = derive_seed(0x5eed, i);
  }
  t.visits.assign(static_cast<std::size_t>(grid.size()), 0);
}

// The DFS. Coverage is exact: count[c][d] path cells at distance d of c, nearest[c] the least
// such d; a move adds its terms and returns the increase of J, undo removes them again.
struct Search {
  const ProductDag& dag;
  BnbPlanner::Tables& t;
  const std::vector<int>& to_goal;
  Clock::time_point deadline;
  std::int64_t node_limit;
  std::vector<ProductNode> path;
  std::vector<ProductNode> best_path;
  double best = kNegInf;
  double open_bound = kNegInf;  // max bound of the subtrees left unexplored at a stop
  std::int64_t nodes = 0;
  PlanStatus status = PlanStatus::optimal;
  bool stopped = false;
  // A pass whose floor is still above the incumbent at this time is abandoned for a plain
  // search (`abandoned`): under a time limit a floor pass finds no incumbent below its floor.
  Clock::time_point floor_deadline = Clock::time_point::max();
  bool abandoned = false;
  double ordinary_left = 0;  // sum over the DP's cells of R(c) - current(c)

  double current(CellId c) const { return t.current[c]; }
  double apply(CellId z) {
    double gain = 0;
    for (int k = t.term_first[z]; k < t.term_first[z + 1]; ++k) {
      const CellId c = t.term_cell[k];
      const int d = t.term_dist[k];
      if (t.count[static_cast<std::size_t>(c) * (t.D + 1) + d]++ == 0 && d < t.nearest[c]) {
        const double delta = t.term_weight[k] - t.current[c];
        gain += delta;
        if (t.high_index[c] < 0) ordinary_left -= delta;
        t.current[c] = t.term_weight[k];
        t.nearest[c] = static_cast<std::int8_t>(d);
      }
    }
    return gain;
  }
  void undo(CellId z) {
    for (int k = t.term_first[z]; k < t.term_first[z + 1]; ++k) {
      const CellId c = t.term_cell[k];
      const int d = t.term_dist[k];
      const std::size_t base = static_cast<std::size_t>(c) * (t.D + 1);
      if (--t.count[base + d] == 0 && d == t.nearest[c]) {
        int e = d + 1;
        while (e <= t.D && t.count[base + e] == 0) ++e;
        t.nearest[c] = static_cast<std::int8_t>(e);
        const double now = e <= t.D ? t.weight[base + e] : 0.0;
        if (t.high_index[c] < 0) ordinary_left += t.current[c] - now;
        t.current[c] = now;
      }
    }
  }
  // Upper bound on what the high cells can still add from cell x with energy e.
  double high_capacity(CellId x, int e) const {
    double sum = 0;
    for (std::size_t h = 0; h < t.high_cells.size(); ++h) {
      const CellId c = t.high_cells[h];
      const std::int32_t* need = &t.high_need[(x * t.high_cells.size() + h) * (t.D + 1)];
      int d = 0;
      while (d <= t.D && need[d] > e) ++d;
      if (d <= t.D) sum += std::max(0.0, t.weight[static_cast<std::size_t>(c) * (t.D + 1) + d] - current(c));
    }
    return sum;
  }
  // The increase of J if z joined the path, without changing the state.
  // `ordinary` gets the part of it on the DP's cells.
  double gain_of(CellId z, double& ordinary) const {
    double gain = 0;
    ordinary = 0;
    for (int k = t.term_first[z]; k < t.term_first[z + 1]; ++k) {
      const CellId c = t.term_cell[k];
      const double g = std::max(0.0, t.term_weight[k] - t.current[c]);
      gain += g;
      if (t.high_index[c] < 0) ordinary += g;
    }
    return gain;
  }
  // bound(w, slot, J + gain) as if z = cell(w) had joined the path: of the state, only the high
  // cells' current weights and the ordinary cells' sum matter, so only they are changed (and
  // restored); `ordinary_gain` is the move's gain on the ordinary cells.
  double bound_after(ProductNode w, int slot, double J, double ordinary_gain) {
    constexpr int kMax = 64;
    const CellId z = dag.cell(w);
    const double left = ordinary_left - ordinary_gain;
    if (!t.near_high[z]) return bound(w, slot, J, left);
    CellId cell[kMax];
    double old[kMax];
    int changed = 0;
    for (int k = t.term_first[z]; k < t.term_first[z + 1] && changed < kMax; ++k) {
      const CellId c = t.term_cell[k];
      if (t.high_index[c] < 0 || t.term_weight[k] <= t.current[c]) continue;
      cell[changed] = c;
      old[changed++] = t.current[c];
      t.current[c] = t.term_weight[k];
    }
    const double b = bound(w, slot, J, left);
    while (changed > 0) {
      --changed;
      t.current[cell[changed]] = old[changed];
    }
    return b;
  }
  // J + the DP's bound on the ordinary cells, capped by what is left on them (the DP may collect
  // a cell again after a loop; the cap matters once most of a small grid is seen), + the high
  // cells' capacity. `left` carries a little slack for the rounding of its running sum.
  double bound(ProductNode v, int slot, double J, double left) const {
    return J + std::min(t.to_go[static_cast<std::size_t>(v) * kSlots + slot], left + 1e-9) +
           high_capacity(dag.cell(v), dag.energy(v));
  }
  double bound(ProductNode v, int slot, double J) const { return bound(v, slot, J, ordinary_left); }
  // Zobrist hash of the set of cells on the path (kept by visit / leave).
  std::uint64_t set_hash = 0;
  void flip_cell(CellId x) {
    set_hash ^= t.cell_key[2 * static_cast<std::size_t>(x)];
    t.path_set[static_cast<std::size_t>(x) >> 6] ^= std::uint64_t{1} << (x & 63);
  }
  void enter_cell(CellId x) {
    if (t.visits[x]++ == 0) flip_cell(x);
  }
  void leave_cell(CellId x) {
    if (--t.visits[x] == 0) flip_cell(x);
  }

  // A pass of the search may be given a floor above the incumbent (aspiration, see solve): it
  // then explores only what could beat max(best, floor).
  double floor = kNegInf;
  bool improves(double bound) const { return bound > std::max(best, floor) + 1e-9 * std::max(1.0, std::abs(best)); }

  void stop(PlanStatus why) {
    stopped = true;
    status = why;
  }

  struct Child {
    ProductNode node;
    int slot;
    double gain;
    double bound;
  };

  // v: the last node of `path`, its last moves in `slot`, J the coverage of `path`.
  void visit(ProductNode v, int slot, double J) {
    if (++nodes > node_limit)
      stop(PlanStatus::node_limit);
    else if ((nodes & 1023) == 0) {
      const auto now = Clock::now();
      if (now > deadline)
        stop(PlanStatus::time_limit);
      else if (now > floor_deadline && floor > best)
        abandoned = stopped = true;
    }
    if (stopped) {
      open_bound = std::max(open_bound, bound(v, slot, J));
      return;
    }
    if (dag.is_goal(v)) {
      if (J > best) {
        best = J;
        best_path.assign(path.begin(), path.end());
      }
      return;
    }
    const CellId x = dag.cell(v);
    // States with little spare energy left have small subtrees: searching them again is cheaper
    // than a table look-up (a cache miss).
    const bool use_seen = dag.energy(v) - to_goal[x] >= kSeenMinSpare && dag.energy(v) <= BnbSeenTable::kMaxEnergy;
    const std::uint64_t key = set_hash ^ t.cell_key[2 * static_cast<std::size_t>(x) + 1];
    if (use_seen && t.seen.finished(key, x, t.path_set.data(), dag.energy(v))) return;
    // Children with their exact gains, explored in decreasing order of bound: the first dive
    // follows the bound and gives a strong incumbent.
    Child child[4];
    int n = 0;
    const CellId y = x;
    // A cheap bound first: the move's ordinary gain is at most its DP gain against the last two
    // cells of the path, and the high cells' capacity here covers what the move and its
    // completions can take of them (need() is monotone along moves). Most children stop here.
    const double high_here = high_capacity(x, dag.energy(v));
    for (ProductNode w : dag.successors(v)) {
      const CellId z = dag.cell(w);
      const int m = move_direction(y, z, t.cols);
      const double optimistic = J +
                                std::min(t.move_gain[(static_cast<std::size_t>(z) * 4 + m) * kSlots + slot] +
                                             t.to_go[static_cast<std::size_t>(w) * kSlots + m],
                                         ordinary_left) +
                                high_here + 1e-9;
      if (!improves(optimistic)) {
        if (stopped) open_bound = std::max(open_bound, optimistic);
        continue;
      }
      const int s = next_slot(slot, m);
      if (dag.energy(w) - to_goal[z] >= kSeenMinSpare && dag.energy(w) <= BnbSeenTable::kMaxEnergy)
        t.seen.prefetch(set_hash ^ (t.visits[z] == 0 ? t.cell_key[2 * static_cast<std::size_t>(z)] : 0) ^
                        t.cell_key[2 * static_cast<std::size_t>(z) + 1]);
      double ordinary = 0;
      const double gain = gain_of(z, ordinary);
      Child c{w, s, gain, bound_after(w, s, J + gain, ordinary)};
      int i = n++;
      for (; i > 0 && child[i - 1].bound < c.bound; --i) child[i] = child[i - 1];
      child[i] = c;
    }
    for (int i = 0; i < n; ++i) {
      if (stopped) {
        open_bound = std::max(open_bound, child[i].bound);
        continue;
      }
      if (!improves(child[i].bound)) break;
      const CellId z = dag.cell(child[i].node);
      apply(z);
      enter_cell(z);
      path.push_back(child[i].node);
      visit(child[i].node, child[i].slot, J + child[i].gain);
      path.pop_back();
      leave_cell(z);
      undo(z);
    }
    // Only finished states go into the table (a state on the stack is still being explored):
    // by induction on finishing order, a pruned repeat never hides a better plan.
    if (!stopped && use_seen) t.seen.insert(key, x, t.path_set.data(), dag.energy(v));
  }

  // A greedy dive from v (the last node of `path`): always the child of highest bound, down to a
  // goal node; its plan is offered as incumbent and the state is restored. Its nodes count
  // against the node limit; at the limit the dive is abandoned.
  void dive(ProductNode v, int slot, double J) {
    const std::size_t depth = path.size();
    while (!dag.is_goal(v) && !stopped) {
      if (++nodes > node_limit) {
        stop(PlanStatus::node_limit);
        break;
      }
      Child pick{kNoNode, 0, 0, kNegInf};
      for (ProductNode w : dag.successors(v)) {
        const CellId z = dag.cell(w);
        const int s = next_slot(slot, move_direction(dag.cell(v), z, t.cols));
        double ordinary = 0;
        const double gain = gain_of(z, ordinary);
        const double b = bound_after(w, s, J + gain, ordinary);
        if (b > pick.bound) pick = {w, s, gain, b};
      }
      apply(dag.cell(pick.node));
      path.push_back(pick.node);
      v = pick.node, slot = pick.slot, J += pick.gain;
    }
    if (!stopped && J > best) {
      best = J;
      best_path.assign(path.begin(), path.end());
    }
    while (path.size() > depth) {
      undo(dag.cell(path.back()));
      path.pop_back();
    }
  }

  // The coverage of a complete plan, or -inf if it is not a plan from `source` to a goal node.
  double evaluate(std::span<const ProductNode> plan, ProductNode source) {
    if (plan.empty() || plan.front() != source || !dag.is_goal(plan.back())) return kNegInf;
    for (std::size_t i = 1; i < plan.size(); ++i) {
      const auto succ = dag.successors(plan[i - 1]);
      if (std::find(succ.begin(), succ.end(), plan[i]) == succ.end()) return kNegInf;
    }
    double J = 0;
    for (ProductNode v : plan) J += apply(dag.cell(v));
    for (ProductNode v : plan) undo(dag.cell(v));
    return J;
  }
  void offer(std::span<const ProductNode> plan, ProductNode source) {
    const double J = evaluate(plan, source);
    if (J > best) {
      best = J;
      best_path.assign(plan.begin(), plan.end());
    }
  }
};

}  // namespace

PlanResult BnbPlanner::solve(const PlanRequest& request) {
  const auto start = Clock::now();
  const ProductDag& dag = *request.dag;
  bnb_bound::build(request, tables_);
  prepare_seen(*request.grid, tables_);

  Search search{
      dag,
      tables_,
      dag.energy_to_goal(),
      start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(request.time_limit_s)),
      request.node_limit,
      {},
      {}};
  search.floor_deadline = start + std::chrono::duration_cast<Clock::duration>(
                                      std::chrono::duration<double>(kFloorTimeShare * request.time_limit_s));
  search.path.reserve(static_cast<std::size_t>(dag.energy(request.source)) + 2);
  search.best_path.reserve(search.path.capacity());
  // First incumbents: the warm start (e.g. the rest of the last plan) and a least-energy path,
  // so that a plan exists whatever the limits.
  search.offer(request.warm_start, request.source);
  search.offer(least_energy_path(dag, request.source), request.source);

  for (CellId c = 0; c < request.grid->size(); ++c)
    if (request.grid->free(c) && request.rewards[c] > 0 && tables_.high_index[c] < 0)
      search.ordinary_left += request.rewards[c];
  search.path.push_back(request.source);
  const double J0 = search.apply(dag.cell(request.source));
  search.enter_cell(dag.cell(request.source));
  // The root counts as an explored node (its bound is computed even when the dive proves it).
  if (++search.nodes > search.node_limit) search.stop(PlanStatus::node_limit);
  search.dive(request.source, kNoSlot, J0);
  // Aspiration passes: while the gap between the incumbent and the proven upper bound is large,
  // search only for plans above a floor halfway between them. A pass that finds one ends as a
  // plain search (its floor is then below the incumbent): the optimum. A pass that completes
  // without one proves that no plan exceeds the floor, which becomes the upper bound.
  double upper = search.bound(request.source, kNoSlot, J0);
  search.open_bound = search.stopped ? upper : kNegInf;
  int passes = 0;
  while (!search.stopped) {
    const double tolerance = 1e-9 * std::max(1.0, std::abs(search.best));
    const double gap = upper - search.best;
    if (gap <= tolerance) break;
    const double share = passes++ == 0 ? kAspiration : kAspirationLater;
    search.floor = gap > kAspirationMinGap * std::max(1.0, std::abs(search.best)) ? search.best + share * gap : kNegInf;
    search.visit(request.source, kNoSlot, J0);
    tables_.seen.next_generation();  // its entries were finished under the floor
    if (search.abandoned) {          // proves nothing: start again without a floor
      search.abandoned = search.stopped = false;
      search.open_bound = kNegInf;
      search.floor = kNegInf;
      search.visit(request.source, kNoSlot, J0);
      break;
    }
    if (search.stopped || search.best > search.floor) break;
    upper = search.floor;
  }
  search.undo(dag.cell(request.source));

  PlanResult result;
  result.path = std::move(search.best_path);
  result.status = search.stopped ? search.status : PlanStatus::optimal;
  result.nodes_explored = search.nodes;
  result.bound =
      search.stopped ? std::min(upper, std::max({search.best, search.floor, search.open_bound})) : search.best;
  const Coverage coverage(*request.grid, request.rewards, request.D, request.lambda);
  finish_result(request, coverage, result);
  if (!search.stopped) result.bound = result.objective;
  result.solve_ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
  return result;
}

}  // namespace eisp
