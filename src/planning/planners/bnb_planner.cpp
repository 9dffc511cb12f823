// Branch and bound for the maximum-coverage plan (SPEC §3.4): DFS over product paths,
// exact coverage kept by per-(cell, distance) counters, pruning by a DP bound built per step
// (made Lagrangian for the steps the plain search does not prove quickly).
#include "eisp/planning/planners/bnb_planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "eisp/planning/planners/bnb_bound.h"
#include "eisp/rng.h"

namespace eisp {

namespace {

using Clock = std::chrono::steady_clock;
using bnb_bound::kNoSlot;
using bnb_bound::kSlots;
using bnb_bound::move_direction;
// States with less spare energy than this skip the table of finished states (measured: their
// repeats are rare and a look-up is a cache miss).
constexpr int kSeenMinSpare = 4;
// Aspiration floor: incumbent + kAspiration * gap, while the gap exceeds kAspirationMinGap * J.
constexpr double kAspiration = 0.5;
constexpr double kAspirationLater = 0.25;  // after a failed pass: the optimum is nearer the incumbent
constexpr double kAspirationMinGap = 2e-3;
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
  // Running sums over the ordinary (not high) cells with R > 0:
  double ordinary_left = 0;  // R(c) - current(c): what is left of them
  double unreached_nu = 0;   // nu_prefix(c, nearest(c)): the shares of their unreached levels

  double nu_before(CellId c, int d) const { return t.nu_prefix[static_cast<std::size_t>(c) * (t.D + 2) + d]; }
  // The two running sums from scratch (after the multipliers changed).
  void recount(std::span<const double> rewards) {
    ordinary_left = unreached_nu = 0;
    for (CellId c = 0; c < static_cast<CellId>(t.nearest.size()); ++c) {
      if (t.high_index[c] >= 0 || !(rewards[c] > 0)) continue;
      ordinary_left += rewards[c] - t.current[c];
      unreached_nu += nu_before(c, t.nearest[c]);
    }
  }

  double current(CellId c) const { return t.current[c]; }
  double apply(CellId z) {
    double gain = 0;
    for (const CoverageTerm& term : t.coverage.seen_from(z)) {
      const CellId c = term.cell;
      const int d = term.distance;
      if (t.count[static_cast<std::size_t>(c) * (t.D + 1) + d]++ == 0 && d < t.nearest[c]) {
        const double delta = term.weight - t.current[c];
        gain += delta;
        if (t.high_index[c] < 0) {
          ordinary_left -= delta;
          unreached_nu -= nu_before(c, t.nearest[c]) - nu_before(c, d);
        }
        t.current[c] = term.weight;
        t.nearest[c] = static_cast<std::int8_t>(d);
      }
    }
    return gain;
  }
  void undo(CellId z) {
    for (const CoverageTerm& term : t.coverage.seen_from(z)) {
      const CellId c = term.cell;
      const int d = term.distance;
      const std::size_t base = static_cast<std::size_t>(c) * (t.D + 1);
      if (--t.count[base + d] == 0 && d == t.nearest[c]) {
        int e = d + 1;
        while (e <= t.D && t.count[base + e] == 0) ++e;
        t.nearest[c] = static_cast<std::int8_t>(e);
        const double now = e <= t.D ? t.weight[base + e] : 0.0;
        if (t.high_index[c] < 0) {
          ordinary_left += t.current[c] - now;
          unreached_nu += nu_before(c, e) - nu_before(c, d);
        }
        t.current[c] = now;
      }
    }
  }
  // What the high cells can still add from cell x with energy e: `capacity`, each at its best
  // weight still reachable less its current one, and `nu`, the Lagrange shares of their levels
  // still reachable and not reached (a level out of reach is never credited: it needs no share).
  struct High {
    double capacity = 0;
    double nu = 0;
  };
  High high(CellId x, int e) const {
    High sum;
    for (std::size_t h = 0; h < t.high_cells.size(); ++h) {
      const CellId c = t.high_cells[h];
      const std::int32_t* need = &t.high_need[(x * t.high_cells.size() + h) * (t.D + 1)];
      int d = 0;
      while (d < t.nearest[c] && need[d] > e) ++d;
      if (d >= t.nearest[c]) continue;
      sum.capacity += t.weight[static_cast<std::size_t>(c) * (t.D + 1) + d] - current(c);
      sum.nu += nu_before(c, t.nearest[c]) - nu_before(c, d);
    }
    return sum;
  }
  // The increase of J if z joined the path, without changing the state.
  // `ordinary` gets the part of it on the DP's cells, `nu_taken` the drop of unreached_nu.
  double gain_of(CellId z, double& ordinary, double& nu_taken) const {
    double gain = 0;
    ordinary = nu_taken = 0;
    for (const CoverageTerm& term : t.coverage.seen_from(z)) {
      const CellId c = term.cell;
      const double g = term.weight - t.current[c];
      if (!(g > 0)) continue;
      gain += g;
      if (t.high_index[c] < 0) {
        ordinary += g;
        nu_taken += nu_before(c, t.nearest[c]) - nu_before(c, term.distance);
      }
    }
    return gain;
  }
  // bound(w, slot, J + gain) as if z = cell(w) had joined the path: of the state, only the high
  // cells' current weights and nearest distances and the running sums matter, so only they are
  // changed (and restored); `ordinary_gain` and `nu_taken` are the move's changes of the sums.
  double bound_after(ProductNode w, int slot, double J, double ordinary_gain, double nu_taken) {
    constexpr int kMax = 64;
    const CellId z = dag.cell(w);
    const double left = ordinary_left - ordinary_gain, nu = unreached_nu - nu_taken;
    if (!t.near_high[z]) return bound(w, slot, J, left, nu);
    CellId cell[kMax];
    double old[kMax];
    std::int8_t old_nearest[kMax];
    int changed = 0;
    for (const CoverageTerm& term : t.coverage.seen_from(z)) {
      if (changed == kMax) break;
      const CellId c = term.cell;
      if (t.high_index[c] < 0 || term.weight <= t.current[c]) continue;
      cell[changed] = c;
      old_nearest[changed] = t.nearest[c];
      old[changed++] = t.current[c];
      t.current[c] = term.weight;
      t.nearest[c] = static_cast<std::int8_t>(term.distance);
    }
    const double b = bound(w, slot, J, left, nu);
    while (changed > 0) {
      --changed;
      t.current[cell[changed]] = old[changed];
      t.nearest[cell[changed]] = old_nearest[changed];
    }
    return b;
  }
  // J + the Lagrangian bound on what is still to come: the DP's credits (less nu) + the shares nu
  // of the levels not reached yet (of the high cells: only those still within reach), capped by
  // what is left (of the high cells: their capacity within reach). The running sums carry a
  // little slack for their rounding.
  double bound(ProductNode v, int slot, double J, double left, double nu) const {
    if (dag.is_goal(v)) return J + 1e-9;  // a plan: nothing more to come
    return bound(t.to_go[static_cast<std::size_t>(v) * kSlots + slot], J, left, nu, high(dag.cell(v), dag.energy(v)));
  }
  static double bound(double to_go, double J, double left, double nu, High h) {
    return J + std::min(to_go + nu + h.nu, left + h.capacity) + 1e-9;
  }
  double bound(ProductNode v, int slot, double J) const { return bound(v, slot, J, ordinary_left, unreached_nu); }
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
      if (now > deadline) stop(PlanStatus::time_limit);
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
    // A cheap bound first: the move's credits instead of its exact gain, and the parent's shares,
    // what is left and the high cells' reach (which only shrinks along moves: need() is monotone)
    // cover what the move and its completions can add. Most children stop here.
    const High high_here = high(x, dag.energy(v));
    for (ProductNode w : dag.successors(v)) {
      const CellId z = dag.cell(w);
      const int m = move_direction(x, z, t.cols);
      const double optimistic = bound(t.move_gain[(static_cast<std::size_t>(z) * 4 + m) * kSlots + slot] +
                                          t.to_go[static_cast<std::size_t>(w) * kSlots + m],
                                      J, ordinary_left, unreached_nu, high_here);
      if (!improves(optimistic)) {
        if (stopped) open_bound = std::max(open_bound, optimistic);
        continue;
      }
      if (dag.energy(w) - to_goal[z] >= kSeenMinSpare && dag.energy(w) <= BnbSeenTable::kMaxEnergy)
        t.seen.prefetch(set_hash ^ (t.visits[z] == 0 ? t.cell_key[2 * static_cast<std::size_t>(z)] : 0) ^
                        t.cell_key[2 * static_cast<std::size_t>(z) + 1]);
      double ordinary = 0, nu_taken = 0;
      const double gain = gain_of(z, ordinary, nu_taken);
      Child c{w, m, gain, bound_after(w, m, J + gain, ordinary, nu_taken)};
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
        const int s = move_direction(dag.cell(v), z, t.cols);
        double ordinary = 0, nu_taken = 0;
        const double gain = gain_of(z, ordinary, nu_taken);
        const double b = bound_after(w, s, J + gain, ordinary, nu_taken);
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

  // Beam search from the root (applied, J0 its coverage): level by level, the `width` partial
  // plans of highest bound are extended by one move; a move into a goal node is a complete plan
  // and offered. A heuristic for strong incumbents (the DFS proves); its candidates count as
  // search nodes. Partial plans are kept as parent links and replayed onto the exact coverage.
  void beam(ProductNode source, double J0, std::size_t width) {
    struct Entry {
      ProductNode node;
      int slot;
      std::int32_t parent;
      double J;
    };
    struct Candidate {
      double bound;
      Entry entry;
    };
    std::vector<Entry> pool{{source, kNoSlot, -1, J0}};
    std::vector<std::int32_t> level{0};
    std::vector<Candidate> candidates;
    std::vector<ProductNode> trail;
    while (!level.empty() && !stopped) {
      candidates.clear();
      for (const std::int32_t index : level) {
        trail.clear();
        for (std::int32_t i = index; pool[i].parent >= 0; i = pool[i].parent) trail.push_back(pool[i].node);
        for (auto it = trail.rbegin(); it != trail.rend(); ++it) apply(dag.cell(*it));
        const Entry from = pool[index];
        for (ProductNode w : dag.successors(from.node)) {
          if (++nodes > node_limit)
            stop(PlanStatus::node_limit);
          else if ((nodes & 1023) == 0 && Clock::now() > deadline)
            stop(PlanStatus::time_limit);
          if (stopped) break;
          const CellId z = dag.cell(w);
          const int m = move_direction(dag.cell(from.node), z, t.cols);
          double ordinary = 0, nu_taken = 0;
          const double gain = gain_of(z, ordinary, nu_taken);
          const Entry child{w, m, index, from.J + gain};
          if (dag.is_goal(w)) {
            if (child.J > best) {
              best = child.J;
              best_path.assign(1, w);
              for (auto it = trail.begin(); it != trail.end(); ++it) best_path.push_back(*it);
              best_path.push_back(source);
              std::reverse(best_path.begin(), best_path.end());
            }
            continue;
          }
          const double b = bound_after(w, m, child.J, ordinary, nu_taken);
          if (improves(b)) candidates.push_back({b, child});
        }
        for (auto it = trail.begin(); it != trail.end(); ++it) undo(dag.cell(*it));
        if (stopped) break;
      }
      if (candidates.size() > width) {
        std::nth_element(candidates.begin(), candidates.begin() + static_cast<std::ptrdiff_t>(width), candidates.end(),
                         [](const Candidate& a, const Candidate& b) { return a.bound > b.bound; });
        candidates.resize(width);
      }
      level.clear();
      for (const Candidate& c : candidates) {
        level.push_back(static_cast<std::int32_t>(pool.size()));
        pool.push_back(c.entry);
      }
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
  // Aspiration passes from the root (applied, J0 its coverage; `upper` a proven bound): while the
  // gap between the incumbent and `upper` is large, search only for plans above a floor halfway
  // between them. A pass that finds one ends as a plain search (its floor is then below the
  // incumbent): the optimum. A pass that completes without one proves that no plan exceeds the
  // floor, which becomes `upper`.
  void passes(ProductNode source, double J0, double& upper) {
    int pass = 0;
    while (!stopped) {
      const double tolerance = 1e-9 * std::max(1.0, std::abs(best));
      const double gap = upper - best;
      if (gap <= tolerance) break;
      const double share = pass++ == 0 ? kAspiration : kAspirationLater;
      floor = gap > kAspirationMinGap * std::max(1.0, std::abs(best)) ? best + share * gap : kNegInf;
      visit(source, kNoSlot, J0);
      t.seen.next_generation();  // its entries were finished under the floor
      if (stopped || best > floor) break;
      upper = floor;
    }
  }
  // Undoes a stop (of a node budget below the request's): the next passes start afresh.
  void resume() {
    stopped = false;
    status = PlanStatus::optimal;
    open_bound = floor = kNegInf;
    t.seen.next_generation();
  }

  // A plan from the root while the root is applied: its J from a clean state.
  void offer_from_root(std::span<const ProductNode> plan) {
    undo(dag.cell(plan.front()));
    offer(plan, plan.front());
    apply(dag.cell(plan.front()));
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
  search.path.reserve(static_cast<std::size_t>(dag.energy(request.source)) + 2);
  search.best_path.reserve(search.path.capacity());
  // First incumbents: the warm start (e.g. the rest of the last plan) and a least-energy path,
  // so that a plan exists whatever the limits.
  search.offer(request.warm_start, request.source);
  search.offer(least_energy_path(dag, request.source), request.source);

  search.recount(request.rewards);
  search.path.push_back(request.source);
  const double J0 = search.apply(dag.cell(request.source));
  search.enter_cell(dag.cell(request.source));
  // The root counts as an explored node (its bound is computed even when the dive proves it).
  if (++search.nodes > search.node_limit) search.stop(PlanStatus::node_limit);
  search.dive(request.source, kNoSlot, J0);
  double upper = search.bound(request.source, kNoSlot, J0);
  search.open_bound = search.stopped ? upper : kNegInf;
  // Most steps are proven by the search alone within a few thousand nodes. A step that is not
  // gets the Lagrangian bound (tighten: tens of DP solves) and a beam search for its incumbent,
  // then the search again.
  const double edges_from_source =
      static_cast<double>(dag.edge_count()) * (dag.node_count() - request.source) / dag.node_count();
  search.node_limit = std::min(
      request.node_limit,
      std::max(settings_.warmup_nodes, static_cast<std::int64_t>(settings_.warmup_per_edge * edges_from_source)));
  search.passes(request.source, J0, upper);
  if (search.stopped && search.status == PlanStatus::node_limit && search.nodes <= request.node_limit) {
    search.resume();
    search.node_limit = request.node_limit;
    bnb_bound::tighten(request, tables_, search.best - J0, settings_.tighten_iterations, search.deadline,
                       [&](std::span<const ProductNode> plan) {
                         search.offer_from_root(plan);
                         return search.best - J0;
                       });
    search.recount(request.rewards);
    upper = std::min(upper, search.bound(request.source, kNoSlot, J0));
    search.dive(request.source, kNoSlot, J0);
    search.beam(request.source, J0, static_cast<std::size_t>(std::max(1, settings_.beam_width)));
    if (search.stopped) search.open_bound = upper;
    search.passes(request.source, J0, upper);
  }
  search.undo(dag.cell(request.source));

  PlanResult result;
  result.path = std::move(search.best_path);
  result.status = search.stopped ? search.status : PlanStatus::optimal;
  result.nodes_explored = search.nodes;
  result.bound =
      search.stopped ? std::min(upper, std::max({search.best, search.floor, search.open_bound})) : search.best;
  finish_result(request, tables_.coverage, result);
  if (!search.stopped) result.bound = result.objective;
  result.solve_ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
  return result;
}

}  // namespace eisp
