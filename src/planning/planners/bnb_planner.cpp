// Branch and bound for the maximum-coverage plan (SPEC §3.4): DFS over product paths,
// exact coverage kept by per-(cell, distance) counters, pruning by a DP bound built per step
// (made Lagrangian for the steps the plain search does not prove quickly).
#include "eisp/planning/planners/bnb_planner.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <limits>
#include <mutex>
#include <new>
#include <stdexcept>
#include <thread>

#include "eisp/planning/horizon.h"
#include "eisp/planning/planners/bnb_bound.h"
#include "eisp/planning/planners/route_anneal.h"
#include "eisp/rng.h"

namespace eisp {

namespace {

using Clock = std::chrono::steady_clock;
using bnb_bound::kNoSlot;
using bnb_bound::move_direction;
// States with less spare energy than this skip the table of finished states (measured: their
// repeats are rare and a look-up is a cache miss).
constexpr int kSeenMinSpare = 4;
// Aspiration floor: incumbent + kAspiration * gap, while the gap exceeds kAspirationMinGap * J.
constexpr double kAspiration = 0.5;
constexpr double kAspirationLater = 0.25;  // after a failed pass: the optimum is nearer the incumbent
constexpr double kAspirationMinGap = 2e-3;
constexpr double kNegInf = -std::numeric_limits<double>::infinity();

// The least energy of a move (into a free cell), 0 on a grid without free cells.
int least_move_cost(const Grid& grid) {
  int least = std::numeric_limits<int>::max();
  for (CellId x = 0; x < grid.size(); ++x)
    if (grid.free(x)) least = std::min(least, grid.cost(x));
  return least == std::numeric_limits<int>::max() ? 0 : least;
}
// Plans within this (relative) of the proven optimum are ties, broken by the search's order.
constexpr double kTieTolerance = 3e-9;
// What an objective must exceed `value` by to count as better: 1e-9 relative (absolute below 1).
double beyond(double value) {
  return 1e-9 * std::max(1.0, std::abs(value));
}
// Children whose bounds are this near (relative) are visited in the order of the DAG's successors.
constexpr double kOrderTolerance = 1e-11;
// Subtrees per thread of a parallel pass (more: finer balance, fewer shared table entries).
constexpr std::size_t kItemsPerThread = 64;
// Subtrees per thread of the pick after a proof (first_plan). A subtree there is searched by one
// thread until its first plan, so the subtree that holds the plan is the pick's critical path:
// smaller ones spread the refutation of the subtrees before it. Measured on two threads (picks
// of cold first steps, docs/benchmarks.md "Re-run on 0.3.6"): 20x20 spare 40 took 106-132 ms
// with 64 and 75-83 ms with 256 or 1024; 10x10 spare 26 5.8-7.8, 6.2-6.7 and 16.1-16.6 ms.
constexpr std::size_t kPickItemsPerThread = 256;

void prepare_seen(const Grid& grid, BnbPlanner::Tables& t) {
  BnbPlanner::SearchState& s = t.state;
  s.seen.reset(grid.size());
  s.path_set.assign(s.seen.words(), 0);
  const std::size_t keys = 2 * static_cast<std::size_t>(grid.size());
  if (t.cell_key.size() != keys) {
    t.cell_key.resize(keys);
    for (std::size_t i = 0; i < keys; ++i) t.cell_key[i] = derive_seed(0x5eed, i);
  }
  s.visits.assign(static_cast<std::size_t>(grid.size()), 0);
}

// What the threads of a parallel pass share: the incumbent, the node count and the stop. The
// incumbent and the stop, read at every node, sit on other cache lines than the node count,
// which every thread adds to every 64 nodes.
struct Shared {
  alignas(64) std::atomic<double> best{kNegInf};
  std::atomic<bool> stop{false};
  std::atomic<PlanStatus> status{PlanStatus::optimal};
  alignas(64) std::atomic<std::int64_t> nodes{0};
  alignas(64) std::mutex mutex;  // guards best_path (and best's updates)
  std::vector<ProductNode> best_path;
  void offer(double J, const std::vector<ProductNode>& path) {
    const std::lock_guard lock(mutex);
    if (J <= best.load(std::memory_order_relaxed)) return;
    best_path = path;
    best.store(J, std::memory_order_relaxed);
  }
};

// A subtree of a parallel pass: the moves from the root to its node, its slot, J and bound.
struct Item {
  std::vector<ProductNode> prefix;
  int slot;
  double J;
  double bound;
};

// Work sharing in a pass on several threads: a thread out of subtrees waits here (hungry), and
// busy threads hand over the unexplored children of the shallowest node on their path that has
// some (Search::share). The pass ends when no thread is busy and nothing is queued.
struct Donations {
  alignas(64) std::atomic<int> hungry{0};  // read by every busy thread every 64 nodes
  alignas(64) std::atomic<int> busy{0};    // threads searching a subtree (they may give)
  std::atomic<int> queued{0};
  std::mutex mutex;  // guards items and given
  std::vector<Item> items;
  std::int64_t given = 0;  // subtrees given in all

  void give(std::vector<Item>& subtrees) {
    const std::lock_guard lock(mutex);
    for (Item& item : subtrees) items.push_back(std::move(item));
    given += static_cast<std::int64_t>(subtrees.size());
    queued.store(static_cast<int>(items.size()));
  }
  // A thread done with its subtree: the next one given away, waiting while a busy thread may
  // still give one; false when none will come or `stop` is set.
  bool take(Item& out, const std::atomic<bool>& stop) {
    busy.fetch_sub(1);
    bool counted = false;
    for (int spins = 0;; ++spins) {
      if (queued.load() > 0) {
        const std::lock_guard lock(mutex);
        if (!items.empty()) {
          out = std::move(items.front());
          items.erase(items.begin());
          queued.store(static_cast<int>(items.size()));
          busy.fetch_add(1);
          if (counted) hungry.fetch_sub(1);
          return true;
        }
      }
      if (busy.load() == 0 || stop.load()) break;
      if (!counted) hungry.fetch_add(1), counted = true;
      // Spin, then yield the core, then (after a millisecond or so) nap: a busy thread gives
      // work within 64 nodes of being asked, but may have none to give for long.
      if (spins > 20000)
        std::this_thread::sleep_for(std::chrono::microseconds(20));
      else if (spins > 1000)
        std::this_thread::yield();
    }
    if (counted) hungry.fetch_sub(1);
    return false;
  }
};

// The DFS. Coverage is exact: count[c][d] path cells at distance d of c, nearest[c] the least
// such d; a move adds its terms and returns the increase of J, undo removes them again.
struct alignas(64) Search {  // cache-line aligned: each thread writes its own
  const ProductDag& dag;
  const BnbPlanner::Tables& t;
  BnbPlanner::SearchState& s;
  const std::vector<int>& to_goal;
  Clock::time_point deadline;
  std::int64_t node_limit;
  std::vector<ProductNode> path;
  std::vector<ProductNode> best_path;
  double best = kNegInf;
  double open_bound = kNegInf;    // max bound of the subtrees left unexplored at a stop
  double gap_tolerance = 0;       // PlanRequest::gap_tolerance
  double floor_gap = 0;           // the passes' least floor gap (Settings::late_gap, passes)
  bool floor_gap_proven = false;  // a pass with the floor of floor_gap found no better plan
  std::int64_t nodes = 0;
  PlanStatus status = PlanStatus::optimal;
  bool stopped = false;
  // Running sums over the ordinary (not high) cells with R > 0:
  double ordinary_left = 0;  // R(c) - current(c): what is left of them
  double unreached_nu = 0;   // nu_prefix(c, nearest(c)): the shares of their unreached levels
  // In a parallel pass: what the threads share (the incumbent is there, not in best_path).
  Shared* shared = nullptr;
  Donations* donations = nullptr;  // in a pass that shares work: where subtrees are given
  bool share_wanted = false;       // a thread is hungry: give at the next node
  std::int64_t flushed = 0;        // nodes already added to shared->nodes
  bool stop_at_first = false;      // stop at the first plan found (the deterministic pick)
  // The pick done by the passes themselves (Settings::pick_in_pass, docs/design.md 31): with
  // collect_ties a pass prunes only what cannot reach tie_floor(incumbent) (so it visits every
  // plan the pick could take) and keeps in `ties` the plans above that floor it completes.
  bool collect_ties = false;
  struct Tie {
    double J;
    std::vector<ProductNode> plan;
  };
  std::vector<Tie> ties{};
  bool ties_overflow = false;  // more than kMaxTies at once: the pick searches
  // Main's, after a pass that collected: whether its ties (the threads' together) hold the pick's
  // plan: the pass ended unstopped, none overflowed, and below (the pass's floor) no lower than
  // the pick's.
  bool ties_ready = false;
  double ties_floor = kNegInf;
  // In the pick on several threads: the first subtree known to hold a plan, and this search's;
  // a search of a later subtree is abandoned (whatever it finds comes after that plan).
  const std::atomic<std::size_t>* first_found = nullptr;
  std::size_t item_index = 0;
  bool abandoned = false;
  // Called once, at the first poll after this many nodes (a serial search only).
  std::int64_t progress_nodes = std::numeric_limits<std::int64_t>::max();
  std::function<void()> on_progress = nullptr;

  double nu_before(CellId c, int d) const { return t.nu_prefix[static_cast<std::size_t>(c) * (t.D + 2) + d]; }
  // The two running sums from scratch (after the multipliers changed).
  void recount(std::span<const double> rewards) {
    ordinary_left = unreached_nu = 0;
    for (CellId c = 0; c < static_cast<CellId>(s.nearest.size()); ++c) {
      if (t.high_index[c] >= 0 || !(rewards[c] > 0)) continue;
      ordinary_left += rewards[c] - s.current[c];
      unreached_nu += nu_before(c, s.nearest[c]);
    }
  }

  double current(CellId c) const { return s.current[c]; }
  double apply(CellId z) {
    double gain = 0;
    for (const CoverageTerm& term : t.coverage.seen_from(z)) {
      const CellId c = term.cell;
      const int d = term.distance;
      if (s.count[static_cast<std::size_t>(c) * (t.D + 1) + d]++ == 0 && d < s.nearest[c]) {
        const double delta = term.weight - s.current[c];
        gain += delta;
        if (t.high_index[c] < 0) {
          ordinary_left -= delta;
          unreached_nu -= nu_before(c, s.nearest[c]) - nu_before(c, d);
        }
        s.current[c] = term.weight;
        s.nearest[c] = static_cast<std::int8_t>(d);
      }
    }
    return gain;
  }
  void undo(CellId z) {
    for (const CoverageTerm& term : t.coverage.seen_from(z)) {
      const CellId c = term.cell;
      const int d = term.distance;
      const std::size_t base = static_cast<std::size_t>(c) * (t.D + 1);
      if (--s.count[base + d] == 0 && d == s.nearest[c]) {
        int e = d + 1;
        while (e <= t.D && s.count[base + e] == 0) ++e;
        s.nearest[c] = static_cast<std::int8_t>(e);
        const double now = e <= t.D ? t.weight[base + e] : 0.0;
        if (t.high_index[c] < 0) {
          ordinary_left += s.current[c] - now;
          unreached_nu += nu_before(c, e) - nu_before(c, d);
        }
        s.current[c] = now;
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
      while (d < s.nearest[c] && need[d] > e) ++d;
      if (d >= s.nearest[c]) continue;
      sum.capacity += t.weight[static_cast<std::size_t>(c) * (t.D + 1) + d] - current(c);
      sum.nu += nu_before(c, s.nearest[c]) - nu_before(c, d);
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
      const double g = term.weight - s.current[c];
      if (!(g > 0)) continue;
      gain += g;
      if (t.high_index[c] < 0) {
        ordinary += g;
        nu_taken += nu_before(c, s.nearest[c]) - nu_before(c, term.distance);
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
      if (t.high_index[c] < 0 || term.weight <= s.current[c]) continue;
      cell[changed] = c;
      old_nearest[changed] = s.nearest[c];
      old[changed++] = s.current[c];
      s.current[c] = term.weight;
      s.nearest[c] = static_cast<std::int8_t>(term.distance);
    }
    const double b = bound(w, slot, J, left, nu);
    while (changed > 0) {
      --changed;
      s.current[cell[changed]] = old[changed];
      s.nearest[cell[changed]] = old_nearest[changed];
    }
    return b;
  }
  // J + the Lagrangian bound on what is still to come: the DP's credits (less nu) + the shares nu
  // of the levels not reached yet (of the high cells: only those still within reach), capped by
  // what is left (of the high cells: their capacity within reach). The running sums carry a
  // little slack for their rounding.
  double bound(ProductNode v, int slot, double J, double left, double nu) const {
    if (dag.is_goal(v)) return J + 1e-9;  // a plan: nothing more to come
    return bound(t.to_go[static_cast<std::size_t>(v) * t.slots + slot], J, left, nu, high(dag.cell(v), dag.energy(v)));
  }
  static double bound(double to_go, double J, double left, double nu, High h) {
    return J + std::min(to_go + nu + h.nu, left + h.capacity) + 1e-9;
  }
  double bound(ProductNode v, int slot, double J) const { return bound(v, slot, J, ordinary_left, unreached_nu); }
  // Zobrist hash of the set of cells on the path (kept by visit / leave).
  std::uint64_t set_hash = 0;
  void flip_cell(CellId x) {
    set_hash ^= t.cell_key[2 * static_cast<std::size_t>(x)];
    s.path_set[static_cast<std::size_t>(x) >> 6] ^= std::uint64_t{1} << (x & 63);
  }
  void enter_cell(CellId x) {
    if (s.visits[x]++ == 0) flip_cell(x);
  }
  void leave_cell(CellId x) {
    if (--s.visits[x] == 0) flip_cell(x);
  }

  // A pass of the search may be given a floor above the incumbent (aspiration, see solve): it
  // then explores only what could beat max(best, floor).
  double floor = kNegInf;
  bool improves(double bound) const {
    const double b = incumbent();
    if (collect_ties) {
      const double f = std::max(tie_floor(b), floor);
      return bound > f + beyond(f);
    }
    return bound > std::max(b, floor) + beyond(b);
  }
  double incumbent() const { return shared ? std::max(best, shared->best.load(std::memory_order_relaxed)) : best; }
  // The floor of the pick after a proof that no plan beats `proven` (Search::pick): plans above
  // it are ties of the optimum.
  static double tie_floor(double proven) { return proven - kTieTolerance * std::max(1.0, std::abs(proven)); }
  static constexpr std::size_t kMaxTies = 64;
  // A plan `path` of coverage J completed in a pass that collects ties.
  void note_tie(double J) {
    const double f = std::max(tie_floor(incumbent()), floor);
    if (!(J > f)) return;
    std::erase_if(ties, [&](const Tie& tie) { return !(tie.J > f); });
    if (ties.size() == kMaxTies) {  // (then the pick searches: the rest of the pass prunes as usual)
      ties_overflow = true;
      collect_ties = false;
      ties.clear();
      return;
    }
    ties.push_back({J, path});
  }

  void stop(PlanStatus why) {
    stopped = true;
    status = why;
    if (shared) {
      shared->status.store(why);
      shared->stop.store(true);
    }
  }
  // A plan better than best: `path` ends at a goal node with coverage J.
  void record(double J) {
    best = J;
    if (shared)
      shared->offer(J, path);
    else
      best_path.assign(path.begin(), path.end());
    if (stop_at_first) stop(PlanStatus::optimal);
  }
  // Every 64 nodes (a node on a large grid can take 20 us: its exact state key is a bitset of the
  // grid): the clock, and in a parallel pass the shared node count and stop.
  void poll() {
    if (Clock::now() > deadline) return stop(PlanStatus::time_limit);
    if (nodes >= progress_nodes) {
      progress_nodes = std::numeric_limits<std::int64_t>::max();
      on_progress();
    }
    if (first_found && first_found->load(std::memory_order_relaxed) < item_index) stopped = abandoned = true;
    if (!shared) return;
    const std::int64_t total = shared->nodes.fetch_add(nodes - flushed) + (nodes - flushed);
    flushed = nodes;
    if (total > node_limit) return stop(PlanStatus::node_limit);
    if (shared->stop.load()) {
      stopped = true;
      status = shared->status.load();
    }
    if (donations && donations->hungry.load(std::memory_order_relaxed) > 0) share_wanted = true;
  }
  // Counts a node; false when the search must stop.
  bool count_node() {
    if (++nodes > node_limit && !shared)
      stop(PlanStatus::node_limit);
    else if ((nodes & 63) == 0)
      poll();
    return !stopped;
  }

  struct Child {
    ProductNode node;
    int slot;
    double gain;
    double bound;
  };
  // The children of each node on the path (frames[d] for path[d]) that visit is going through:
  // children [next, n) are not yet explored, and share can give them away.
  struct Frame {
    Child child[4];
    int n = 0;
    int next = 0;
    double J = 0;
  };
  std::vector<Frame> frames{};  // one per depth (resize before a search)
  std::size_t item_root = 0;    // the depth of the subtree's root (share gives nothing above it)

  // Gives the unexplored children of the shallowest node of this subtree that has some (and
  // can improve) to the hungry threads, as subtrees of their own. Their node counts as finished
  // here (it may enter the table of finished states): the pass searches them before it ends, and
  // at a stop their bounds are in the pass's open bound.
  void share() {
    share_wanted = false;
    for (std::size_t d = item_root; d < path.size(); ++d) {
      Frame& f = frames[d];
      std::vector<Item> given;
      for (int i = f.next; i < f.n && improves(f.child[i].bound); ++i) {
        Item item{{path.begin() + 1, path.begin() + static_cast<std::ptrdiff_t>(d) + 1},
                  f.child[i].slot,
                  f.J + f.child[i].gain,
                  f.child[i].bound};
        item.prefix.push_back(f.child[i].node);
        given.push_back(std::move(item));
      }
      f.n = f.next;
      if (!given.empty()) return donations->give(given);
    }
  }

  // v: the last node of `path`, its last moves in `slot`, J the coverage of `path`.
  void visit(ProductNode v, int slot, double J) {
    if (!count_node()) {
      open_bound = std::max(open_bound, bound(v, slot, J));
      return;
    }
    if (dag.is_goal(v) || at_horizon()) return complete(v, slot, J);
    const CellId x = dag.cell(v);
    // States with little spare energy left have small subtrees: searching them again is cheaper
    // than a table look-up (a cache miss).
    // (Not with a horizon: a state's subtree then depends on its depth and exact energy too.)
    const bool use_seen = t.horizon == 0 && s.seen.enabled() && dag.energy(v) - to_goal[x] >= kSeenMinSpare &&
                          dag.energy(v) <= BnbSeenTable::kMaxEnergy;
    const std::uint64_t key = set_hash ^ t.cell_key[2 * static_cast<std::size_t>(x) + 1];
    if (use_seen && s.seen.finished(key, x, s.path_set.data(), dag.energy(v))) return;
    Frame& f = frames[path.size() - 1];
    const Child* child = f.child;
    f.n = children(v, slot, J, f.child);
    f.J = J;
    for (int i = 0; i < f.n; ++i) {
      if (stopped) {
        open_bound = std::max(open_bound, child[i].bound);
        continue;
      }
      if (!improves(child[i].bound)) break;
      f.next = i + 1;
      if (share_wanted) share();
      descend(child[i], [&] { visit(child[i].node, child[i].slot, J + child[i].gain); });
    }
    // Only finished states go into the table (a state on the stack is still being explored):
    // by induction on finishing order, a pruned repeat never hides a better plan.
    if (!stopped && use_seen) s.seen.insert(key, x, s.path_set.data(), dag.energy(v));
  }
  // Runs f with `c` appended to the path (its coverage applied), then restores the state.
  template <class F>
  void descend(const Child& c, F&& f) {
    const CellId z = dag.cell(c.node);
    apply(z);
    enter_cell(z);
    path.push_back(c.node);
    f();
    path.pop_back();
    leave_cell(z);
    undo(z);
  }

  // The children of v (the last node of `path`, J its coverage) that may improve, with their
  // exact gains, in decreasing order of bound (the first dive follows the bound and gives a
  // strong incumbent). Returns their number.
  int children(ProductNode v, int slot, double J, Child* child) {
    const CellId x = dag.cell(v);
    int n = 0;
    // A cheap bound first: the move's credits instead of its exact gain, and the parent's shares,
    // what is left and the high cells' reach (which only shrinks along moves: need() is monotone)
    // cover what the move and its completions can add. Most children stop here.
    const High high_here = high(x, dag.energy(v));
    for (ProductNode w : dag.successors(v)) {
      const CellId z = dag.cell(w);
      const int m = move_direction(x, z, t.cols);
      const int after = t.next(m, slot);
      const double optimistic = bound(t.move_gain[(static_cast<std::size_t>(z) * 4 + m) * t.slots + slot] +
                                          t.to_go[static_cast<std::size_t>(w) * t.slots + after],
                                      J, ordinary_left, unreached_nu, high_here);
      if (!improves(optimistic)) {
        if (stopped) open_bound = std::max(open_bound, optimistic);
        continue;
      }
      if (s.seen.enabled() && dag.energy(w) - to_goal[z] >= kSeenMinSpare && dag.energy(w) <= BnbSeenTable::kMaxEnergy)
        s.seen.prefetch(set_hash ^ (s.visits[z] == 0 ? t.cell_key[2 * static_cast<std::size_t>(z)] : 0) ^
                        t.cell_key[2 * static_cast<std::size_t>(z) + 1]);
      double ordinary = 0, nu_taken = 0;
      const double gain = gain_of(z, ordinary, nu_taken);
      Child c{w, after, gain, bound_after(w, after, J + gain, ordinary, nu_taken)};
      int i = n++;
      // Bounds within kOrderTolerance are ties, left in the successors' order: their last bits
      // carry the rounding of the running sums, which depends on the path the search took.
      const double above = c.bound - kOrderTolerance * std::max(1.0, std::abs(c.bound));
      for (; i > 0 && child[i - 1].bound < above; --i) child[i] = child[i - 1];
      child[i] = c;
    }
    return n;
  }

  // The subtrees of a parallel pass: the nodes `depth` moves below v (the last node of `path`)
  // that may improve, in the order the search would visit them (goal nodes met on the way are
  // plans, recorded at once, or with `plans_as_items` subtrees of their own, in their place).
  void split(ProductNode v, int slot, double J, int depth, std::vector<Item>& out, bool plans_as_items = false) {
    ++nodes;
    const bool plan = dag.is_goal(v) || at_horizon();
    if (plan && (!plans_as_items || path.size() == 1)) return complete(v, slot, J);  // (a root plan: no subtree)
    if (depth == 0 || plan) {
      out.push_back({{path.begin() + 1, path.end()}, slot, J, bound(v, slot, J)});
      return;
    }
    Child child[4];
    const int n = children(v, slot, J, child);
    for (int i = 0; i < n && improves(child[i].bound); ++i)
      descend(child[i],
              [&] { split(child[i].node, child[i].slot, J + child[i].gain, depth - 1, out, plans_as_items); });
  }
  // Searches one subtree of a parallel pass (the root applied).
  void search_item(const Item& item) {
    for (ProductNode v : item.prefix) {
      apply(dag.cell(v));
      enter_cell(dag.cell(v));
      path.push_back(v);
    }
    item_root = path.size() - 1;
    visit(item.prefix.back(), item.slot, item.J);
    item_root = 0;
    for (auto it = item.prefix.rbegin(); it != item.prefix.rend(); ++it) {
      path.pop_back();
      leave_cell(dag.cell(*it));
      undo(dag.cell(*it));
    }
  }

  // A greedy dive from v (the last node of `path`): always the child of highest bound, down to a
  // goal node (or to the horizon, then the completion); its plan is offered as incumbent and the
  // state is restored. Its nodes count against the node limit; at the limit it is abandoned.
  void dive(ProductNode v, int slot, double J) {
    const std::size_t depth = path.size();
    while (!dag.is_goal(v) && !at_horizon() && count_node()) {
      Child pick{kNoNode, 0, 0, kNegInf};
      for (ProductNode w : dag.successors(v)) {
        const CellId z = dag.cell(w);
        const int after = t.next(move_direction(dag.cell(v), z, t.cols), slot);
        double ordinary = 0, nu_taken = 0;
        const double gain = gain_of(z, ordinary, nu_taken);
        const double b = bound_after(w, after, J + gain, ordinary, nu_taken);
        if (b > pick.bound) pick = {w, after, gain, b};
      }
      apply(dag.cell(pick.node));
      path.push_back(pick.node);
      v = pick.node, slot = pick.slot, J += pick.gain;
    }
    if (!stopped) complete(v, slot, J);
    while (path.size() > depth) {
      undo(dag.cell(path.back()));
      path.pop_back();
    }
  }
  // With a horizon (docs/design.md, "Receding horizon"): whether `path` has its `horizon` moves.
  bool at_horizon() const { return t.horizon > 0 && path.size() > static_cast<std::size_t>(t.horizon); }
  // The plan of `path` (v its last node, J its coverage): at a goal node `path` itself, at the
  // horizon `path` then the completion (horizon.h), offered on the exact coverage and the state
  // restored. The completion's moves count as nodes; a stop abandons it, v's subtree left open.
  void complete(ProductNode v, int slot, double J) {
    const std::size_t depth = path.size();
    const double J_at_v = J;
    const ProductNode at = v;
    while (!dag.is_goal(v) && count_node()) {
      v = completion_step(dag, t.coverage, s.current, v);
      J += apply(dag.cell(v));
      path.push_back(v);
    }
    const bool done = dag.is_goal(v);
    if (done && J > best) record(J);
    if (done && collect_ties) note_tie(J);
    while (path.size() > depth) {
      undo(dag.cell(path.back()));
      path.pop_back();
    }
    if (!done) open_bound = std::max(open_bound, bound(at, slot, J_at_v));
  }

  // The coverage of a complete plan, or -inf if it is not a plan from `source` to a goal node.
  double evaluate(std::span<const ProductNode> plan, ProductNode source) {
    if (!valid_plan(dag, source, plan)) return kNegInf;
    double J = 0;
    for (ProductNode v : plan) J += apply(dag.cell(v));
    for (ProductNode v : plan) undo(dag.cell(v));
    return J;
  }
  // With a gap tolerance: when the incumbent is proven within it of `upper`, the step stops
  // there (status within_gap, its bound `upper`), and true.
  bool stop_within_gap(double upper) {
    if (!(gap_tolerance > 0) || stopped) return false;
    if (upper - best > gap_tolerance * std::abs(upper) + beyond(best)) return false;
    stopped = true;
    status = PlanStatus::within_gap;
    floor = kNegInf;
    open_bound = upper;
    return true;
  }
  // The floor f whose pass, if it finds no plan above it, proves the incumbent within `gap` of
  // its bound: f - best = gap x f.
  double floor_within(double gap) const { return best + gap * std::abs(best) / (1 - gap); }
  // Aspiration passes (run_pass searches from the root; `upper` is a proven bound): while the
  // gap between the incumbent and `upper` is large, search only for plans above a floor halfway
  // between them. A pass that finds one ends as a plain search (its floor is then below the
  // incumbent): the optimum. A pass that completes without one proves that no plan exceeds the
  // floor, which becomes `upper`.
  template <class RunPass>
  void passes(double& upper, RunPass&& run_pass) {
    int pass = 0;
    while (!stopped) {
      const double gap = upper - best;
      if (gap <= beyond(best) || stop_within_gap(upper)) break;
      const double share = pass++ == 0 ? kAspiration : kAspirationLater;
      floor = gap > kAspirationMinGap * std::max(1.0, std::abs(best)) ? best + share * gap : kNegInf;
      // With a gap tolerance, no floor below the one whose pass (if it finds no better plan) ends
      // the step.
      if (gap_tolerance > 0) floor = std::max(floor, floor_within(gap_tolerance));
      // With a floor gap, the same floor for it while the gap is above it (a pass that finds no
      // better plan then proves the incumbent within it; the next ones search without a floor).
      const double gap_floor = floor_within(floor_gap);
      const bool at_gap_floor = floor_gap > 0 && gap > gap_floor - best + beyond(best) && gap_floor >= floor;
      if (at_gap_floor) floor = gap_floor;
      run_pass();  // its table entries are forgotten after it: they were finished under the floor
      if (stopped || best > floor) break;
      upper = floor;
      floor_gap_proven = floor_gap_proven || at_gap_floor;
    }
  }
  void passes(ProductNode source, double J0, double& upper) {
    passes(upper, [&] {
      visit(source, kNoSlot, J0);
      s.seen.next_generation();
    });
  }
  // After a proof that no plan beats `best`: the plan returned is the first one within
  // kTieTolerance of it in the search's own order (fixed by the tables, not by the threads
  // that made the proof), so that a proven step's plan does not depend on the thread count.
  // `first_plan` (ParallelPasses::first_plan) finds it from the floor set here, or returns false
  // when the limits stop it first: the proof's plan then stays. The running sums are counted
  // afresh first (the passes' apply/undo left rounding in them).
  // When the last pass collected ties (ties_ready), the plan is the first of them in that order
  // instead, with no search (pick_from_ties): the same plan. J0: the coverage of the root.
  template <class FirstPlan>
  void pick(std::span<const double> rewards, double J0, FirstPlan&& first_plan) {
    recount(rewards);
    const double proven = best;
    std::vector<ProductNode> proof_plan = best_path;
    best = floor = tie_floor(proven);
    const bool from_ties = ties_ready && pick_from_ties(J0);
    picked = from_ties ? BnbPlanner::Pick::from_ties : BnbPlanner::Pick::searched;
    if (!from_ties && !first_plan()) {
      best = proven;
      best_path = std::move(proof_plan);
    }
    ties_ready = false;
    ties.clear();
    stopped = false;
    status = PlanStatus::optimal;
    floor = open_bound = kNegInf;
  }
  BnbPlanner::Pick picked = BnbPlanner::Pick::none;  // how the last pick took its plan
  // The pick's plan from the ties of the last pass (best and floor are the pick's, the root
  // applied): of those it would take (above its floor, and reached by its search: ranks), the
  // first in its order. False, the incumbent unchanged, when none is, or when their floor was
  // above the pick's (the pass may have pruned the plan: aspiration, gap tolerance).
  bool pick_from_ties(double J0) {
    if (ties_floor > floor) return false;
    const Tie* first = nullptr;
    std::vector<int> first_rank, rank;
    for (const Tie& tie : ties) {
      rank.clear();
      if (!(tie.J > best) || tie.plan.front() != path.front() || !ranks(tie.plan, 1, kNoSlot, J0, rank)) continue;
      if (!first || rank < first_rank) {
        first = &tie;
        first_rank = rank;
      }
    }
    if (!first) return false;
    best = first->J;
    best_path = first->plan;
    return true;
  }
  // The pick's order of plans from the root: for each node of `plan` from its i-th on (path is
  // plan's first i nodes, applied; the last in `slot`, J their coverage), its place among its
  // parent's children as the search lists them (children, the pick's best and floor), appended
  // to `rank`; plans compare as their ranks do. False when the search would not reach the plan (a
  // node of it is not listed, or a child before it or itself cannot improve). With a horizon,
  // the moves after it are the completion: not ranked.
  bool ranks(std::span<const ProductNode> plan, std::size_t i, int slot, double J, std::vector<int>& rank) {
    if (i == plan.size() || at_horizon()) return true;
    Child child[4];
    const int n = children(plan[i - 1], slot, J, child);
    int k = 0;
    while (k < n && child[k].node != plan[i] && improves(child[k].bound)) ++k;
    if (k == n || child[k].node != plan[i] || !improves(child[k].bound)) return false;
    rank.push_back(k);
    bool reached = false;
    descend(child[k], [&] { reached = ranks(plan, i + 1, child[k].slot, J + child[k].gain, rank); });
    return reached;
  }
  // Undoes a stop (of a node budget below the request's): the next passes start afresh.
  void resume() {
    stopped = false;
    status = PlanStatus::optimal;
    open_bound = floor = kNegInf;
    s.seen.next_generation();
  }

  // A plan from the root while the root is applied: its J from a clean state.
  void offer_from_root(std::span<const ProductNode> plan) {
    undo(dag.cell(plan.front()));
    offer(plan, plan.front());
    apply(dag.cell(plan.front()));
  }
  // Window search on the incumbent (best_path, a plan from the root; the root applied, path
  // {root}): for each node i of it, the stretch to node j = i + `moves` (or the plan's end) is
  // replaced by the best walk of at most `moves` moves from node i to the cell of node j that
  // leaves at least node j's energy (when j ends the plan: to a goal node), the rest of the plan
  // following with the energy saved. A DFS finds it, with the rest of the plan's cells applied (so
  // J is exact), pruned by the bound (valid here too: the walk and the rest are a path from the
  // walk's node). The first window, in the plan's order, with a better plan gives the incumbent,
  // and the sweep starts again on it; the search ends when a sweep finds none (no window of the
  // incumbent can improve: returns true), at a stop, or at `until` (the search's deadline
  // meanwhile: at most the step's). `min_cost`: the least energy of a move (a walk needs at least
  // min_cost x the Manhattan distance). Its nodes count as search nodes.
  bool refine(const Grid& grid, int moves, int min_cost, Clock::time_point until) {
    const Clock::time_point deadline_before = deadline;
    deadline = until;
    const bool local_optimum =
        refine_with(moves, [&](const std::vector<ProductNode>& plan, std::vector<ProductNode>& found) {
          return window_sweep(grid, plan, 0, plan.size() - 1, moves, min_cost, nullptr, found);
        });
    deadline = deadline_before;
    return local_optimum;
  }
  // The sweeps of refine: sweep(plan, found) searches the windows of `plan` (a copy of
  // best_path) and returns the first with a better plan (in `found`), or kNoWindow. Returns
  // whether the incumbent ended at a local optimum.
  template <class Sweep>
  bool refine_with(int moves, const Sweep& sweep) {
    if (moves < 2 || t.horizon > 0 || best_path.size() < 2) return true;
    std::vector<ProductNode> found;
    while (!stopped) {
      const std::vector<ProductNode> plan = best_path;
      if (sweep(plan, found) == kNoWindow) return !stopped;
      const double old = best;
      offer_from_root(found);
      if (!(best > old)) return true;  // (the walk's J was above best only by rounding)
    }
    return false;
  }
  static constexpr std::size_t kNoWindow = std::numeric_limits<std::size_t>::max();
  // One sweep of the window search over the windows from nodes [lo, hi) of `plan` (a copy of
  // best_path; the root applied, path {root}): the first of them with a walk above `best`, its
  // new plan in `found`; kNoWindow if none. With `first` (a sweep on several threads, each over a
  // part of the windows), it gives up at the windows after *first (an earlier one is found). The
  // state is left as it was.
  std::size_t window_sweep(const Grid& grid, const std::vector<ProductNode>& plan, std::size_t lo, std::size_t hi,
                           int moves, int min_cost, const std::atomic<std::size_t>* first,
                           std::vector<ProductNode>& found) {
    const std::size_t n = plan.size() - 1;
    found.clear();
    // Window lo: plan[1 .. lo] (after the root) and plan[j .. n] applied, slot that of plan[lo].
    int slot = kNoSlot;
    for (std::size_t k = 1; k <= lo; ++k) {
      slot = t.next(move_direction(dag.cell(plan[k - 1]), dag.cell(plan[k]), t.cols), slot);
      apply(dag.cell(plan[k]));
    }
    std::size_t before = lo + 1;  // plan[1 .. before) is applied
    std::size_t j = std::min(n, lo + static_cast<std::size_t>(moves));
    for (std::size_t k = j; k <= n; ++k) apply(dag.cell(plan[k]));
    std::size_t at = kNoWindow;
    for (std::size_t i = lo; i < hi && !stopped; ++i) {
      if (first && first->load(std::memory_order_relaxed) < i) break;
      if (i > lo) {  // the window moves on by one node: plan[i] joins the part before it
        slot = t.next(move_direction(dag.cell(plan[i - 1]), dag.cell(plan[i]), t.cols), slot);
        apply(dag.cell(plan[before++]));
        if (j < n) undo(dag.cell(plan[j++]));
      }
      double J = 0;
      for (double c : s.current) J += c;
      Walk walk{grid,
                dag.cell(plan[j]),
                j == n ? 0 : dag.energy(plan[j]),
                min_cost,
                static_cast<std::size_t>(moves),
                best,
                {},
                {}};
      walk_from(walk, plan[i], slot, J);
      if (walk.best.empty()) continue;
      // The new plan: the nodes up to the window, the walk, the rest with the energy saved.
      found.assign(plan.begin(), plan.begin() + static_cast<std::ptrdiff_t>(i) + 1);
      found.insert(found.end(), walk.best.begin(), walk.best.end());
      const int saved = dag.energy(walk.best.back()) - dag.energy(plan[j]);
      for (std::size_t k = j + 1; k <= n && found.back() != kNoNode; ++k)
        found.push_back(dag.find(dag.cell(plan[k]), dag.energy(plan[k]) + saved));
      if (found.back() == kNoNode) {  // (cannot happen: more energy at a node of the DAG is one too)
        found.clear();
        continue;
      }
      at = i;
      break;
    }
    for (std::size_t k = j; k <= n; ++k) undo(dag.cell(plan[k]));
    for (std::size_t k = 1; k < before; ++k) undo(dag.cell(plan[k]));
    return at;
  }
  // A window of the incumbent: walks end at `target` with at least `energy` left (any goal node
  // when the window ends the plan), in at most `moves` moves; the best one above J `J`.
  struct Walk {
    const Grid& grid;
    CellId target;
    int energy;
    int min_cost;
    std::size_t moves;
    double J;
    std::vector<ProductNode> nodes, best;
  };
  void walk_from(Walk& walk, ProductNode v, int slot, double J) {
    const CellId x = dag.cell(v);
    for (ProductNode w : dag.successors(v)) {
      if (stopped || !count_node()) return;
      const CellId z = dag.cell(w);
      const bool goal = dag.is_goal(w);
      if (goal && z != walk.target) continue;  // the goal ends a plan
      if (dag.energy(w) - walk.min_cost * walk.grid.manhattan(z, walk.target) < walk.energy) continue;
      const int after = t.next(move_direction(x, z, t.cols), slot);
      double ordinary = 0, nu_taken = 0;
      const double gain = gain_of(z, ordinary, nu_taken);
      if (!(bound_after(w, after, J + gain, ordinary, nu_taken) > walk.J + beyond(walk.J))) continue;
      apply(z);
      walk.nodes.push_back(w);
      if (z == walk.target && dag.energy(w) >= walk.energy && J + gain > walk.J + beyond(walk.J)) {
        walk.J = J + gain;
        walk.best = walk.nodes;
      }
      if (!goal && walk.nodes.size() < walk.moves) walk_from(walk, w, after, J + gain);
      walk.nodes.pop_back();
      undo(z);
    }
  }
  void offer(std::span<const ProductNode> plan, ProductNode source) {
    std::vector<ProductNode> horizon;  // with a horizon, the plan's horizon plan is offered
    if (t.horizon > 0 && valid_plan(dag, source, plan)) plan = horizon = horizon_plan(dag, t.coverage, plan, t.horizon);
    const double J = evaluate(plan, source);
    if (J > best) {
      best = J;
      best_path.assign(plan.begin(), plan.end());
    }
  }
};

// Rounds of work(i) on `threads` threads of `pool` (i = 0 the calling one), with between two
// rounds between() on one of them while the others wait; the rounds end when it returns false.
template <class Work, class Between>
void in_lockstep(WorkerPool& pool, std::size_t threads, const Work& work, const Between& between) {
  bool more = true;
  pool.run(static_cast<int>(threads), [&](int i) {
    while (more) {
      work(static_cast<std::size_t>(i));
      pool.arrive_and_wait([&] { more = between(); });
    }
  });
}

// The passes of the second stage on several threads: the root's subtrees `depth` moves down
// (Item) are searched in their order by whichever thread is free, against a shared incumbent.
// The calling thread is the first; each other has its own search state.
class ParallelPasses {
 public:
  ParallelPasses(Search& main, std::vector<BnbPlanner::SearchState>& states, int threads, ProductNode source, double J0)
      : main_(main), main_limit_(main.node_limit), source_(source), J0_(J0) {
    // (states are kept for other runs with more threads: their tables keep their memory)
    if (states.size() < static_cast<std::size_t>(threads - 1)) states.resize(static_cast<std::size_t>(threads - 1));
    for (std::size_t i = 0; i + 1 < static_cast<std::size_t>(threads); ++i) {
      BnbPlanner::SearchState& st = states[i];
      st.count = main.s.count;
      st.nearest = main.s.nearest;
      st.current = main.s.current;
      st.path_set = main.s.path_set;
      st.visits = main.s.visits;
      st.seen.reset(static_cast<int>(st.visits.size()));
      Search w{main.dag, main.t, st, main.to_goal, main.deadline, main.node_limit, main.path, {}};
      w.frames.resize(main.frames.size());
      w.ordinary_left = main.ordinary_left;
      w.unreached_nu = main.unreached_nu;
      w.set_hash = main.set_hash;
      others_.push_back(std::move(w));
    }
  }
  // The subtrees of a pass, deepened until there are `per_thread` of them per thread, or until
  // the next depth could take main past its node limit (a split walks the tree above its depth
  // again, about 6 nodes per subtree of the depth before, and does not stop at the limit).
  void split_items(bool plans_as_items, std::size_t per_thread) {
    std::size_t previous = 0;
    for (int depth = 1; depth <= kMaxDepth; ++depth) {
      if (depth > 1 && main_.nodes + 6 * static_cast<std::int64_t>(items_.size()) > main_.node_limit) break;
      items_.clear();
      main_.split(source_, kNoSlot, J0_, depth, items_, plans_as_items);
      if (items_.size() >= per_thread * (others_.size() + 1) || (depth > 1 && items_.size() <= previous)) break;
      previous = items_.size();
    }
  }
  // The first plan above main's floor in the search's order (Search::pick), on every thread:
  // the subtrees in their order, each searched alone until its first plan; the first subtree
  // that holds one gives it. A finished state of a thread's table holds no such plan, so the
  // tables change nothing, and the plan is the one a single thread finds. False when a limit
  // stopped a subtree.
  bool first_plan() {
    split_items(true, kPickItemsPerThread);
    std::atomic<std::size_t> next = 0, found = items_.size();
    std::atomic<bool> limit = false;
    std::mutex mutex;
    std::vector<ProductNode> plan;
    double plan_J = kNegInf;
    const std::int64_t base = main_.nodes;
    std::atomic<std::int64_t> nodes = 0;
    // Each search set up here, before the threads start (main's own fields last: the others read
    // them). The threads count their nodes alone here: each gets its part of the nodes left.
    const std::int64_t left = (main_.node_limit - base) / static_cast<std::int64_t>(others_.size() + 1);
    for_each_search([&](Search& w) {
      w.floor = main_.floor;
      w.stop_at_first = true;
      w.nodes = 0;
      w.node_limit = left;
      w.s.seen.next_generation();
      if (!others_.empty()) w.first_found = &found;
    });
    const auto work = [&](Search& w) {
      for (std::size_t k; !limit && (k = next++) < found.load();) {
        w.best = w.floor;
        w.stopped = w.abandoned = false;
        w.status = PlanStatus::optimal;
        w.item_index = k;
        if (w.improves(items_[k].bound)) w.search_item(items_[k]);
        if (w.status != PlanStatus::optimal) {
          limit = true;
        } else if (w.stopped && !w.abandoned) {
          const std::lock_guard lock(mutex);
          if (k < found) {
            found = k;
            plan = w.best_path;
            plan_J = w.best;
          }
        }
      }
      w.s.seen.next_generation();
      w.stop_at_first = w.stopped = w.abandoned = false;
      w.first_found = nullptr;
      nodes += w.nodes;
    };
    run(work, base, nodes);
    if (limit || found == items_.size()) return false;
    main_.best = plan_J;
    main_.best_path = std::move(plan);
    return true;
  }
  void pass() {
    for_each_search([&](Search& w) {
      w.collect_ties = collect_ties;
      w.ties.clear();
      w.ties_overflow = false;
    });
    main_.ties_ready = false;
    split_items(false, kItemsPerThread);
    Shared shared;
    shared.best = main_.best;
    shared.best_path = main_.best_path;
    const std::int64_t base = main_.nodes;
    std::atomic<std::size_t> next = 0;
    Donations donations;
    donations.busy = static_cast<int>(others_.size()) + 1;
    for_each_search([&](Search& w) { join(w, shared, base); });
    const auto work = [&](Search& w) {
      w.open_bound = kNegInf;
      const auto search = [&](const Item& item) {
        if (w.stopped)
          w.open_bound = std::max(w.open_bound, item.bound);
        else if (w.improves(item.bound))
          w.search_item(item);
      };
      // The subtrees in their order, then (on several threads) those the others give away.
      if (!others_.empty()) w.donations = &donations;
      for (std::size_t k; (k = next++) < items_.size();) search(items_[k]);
      for (Item item; !others_.empty() && donations.take(item, shared.stop);) {
        // A given subtree comes before what this thread searched since its last: with ties
        // collected, the table must hold only states that come before the ones it prunes.
        if (collect_ties) w.s.seen.next_generation();
        search(item);
      }
      w.donations = nullptr;
      w.share_wanted = false;
      leave(w, shared);
      w.s.seen.next_generation();
    };
    run(work, base, shared.nodes);
    main_.stopped = shared.stop.load();
    main_.status = main_.stopped ? shared.status.load() : PlanStatus::optimal;
    for (const Search& w : others_) main_.open_bound = std::max(main_.open_bound, w.open_bound);
    for (const Item& item : donations.items) main_.open_bound = std::max(main_.open_bound, item.bound);  // a stop
    shared_subtrees += donations.given;
    // The shared incumbent, whoever found it (main's record() raises main_.best, not its path,
    // so a test of shared.best > main_.best would keep main's older plan).
    main_.best = shared.best.load();
    main_.best_path = std::move(shared.best_path);
    if (collect_ties) gather_ties();
  }
  // Whether its passes collect ties for the pick (Search::collect_ties).
  bool collect_ties = false;

  // The window search (Search::refine) with each sweep split between the threads, each over a
  // part of the windows in order: the first window of all with a better plan is taken, the one
  // a sweep on one thread takes, so the plans are those of one thread until a limit stops it.
  // Returns whether the incumbent ended at a local optimum.
  bool refine(const Grid& grid, int moves, int min_cost, Clock::time_point until) {
    if (others_.empty()) return main_.refine(grid, moves, min_cost, until);
    const std::size_t threads = others_.size() + 1;
    const Clock::time_point deadline = main_.deadline;
    for_each_search([&](Search& w) { w.deadline = until; });
    const bool local_optimum =
        main_.refine_with(moves, [&](const std::vector<ProductNode>& plan, std::vector<ProductNode>& chosen) {
          const std::size_t n = plan.size() - 1;
          Shared shared;
          shared.best = main_.best;
          const std::int64_t base = main_.nodes;
          for_each_search([&](Search& w) { join(w, shared, base); });
          std::atomic<std::size_t> first = Search::kNoWindow;
          std::mutex mutex;
          const auto work = [&](Search& w) {
            const std::size_t part = &w == &main_ ? 0 : static_cast<std::size_t>(&w - others_.data()) + 1;
            std::vector<ProductNode> found;
            const std::size_t at = w.window_sweep(grid, plan, n * part / threads, n * (part + 1) / threads, moves,
                                                  min_cost, &first, found);
            if (at != Search::kNoWindow) {
              const std::lock_guard lock(mutex);
              if (at < first) {
                first = at;
                chosen = std::move(found);
              }
            }
            leave(w, shared);
          };
          run(work, base, shared.nodes);
          main_.stopped = shared.stop.load();
          main_.status = main_.stopped ? shared.status.load() : PlanStatus::optimal;
          return first.load();
        });
    for_each_search([&](Search& w) { w.deadline = deadline; });
    return local_optimum;
  }

  // Beam search from the root (applied in main, J0 its coverage): level by level, the `width`
  // partial plans of highest bound are extended by one move; a move into a goal node is a
  // complete plan. A heuristic for strong incumbents (the DFS proves); its candidates count as
  // search nodes. Partial plans are kept as parent links and replayed onto each thread's exact
  // coverage. A level's plans are split in order between the threads, and pruned against the
  // incumbent of the level's start (and again after it), so the beam does not depend on the
  // thread count. Returns the best J of the plans it completed (-inf if none).
  double beam(std::size_t width) {
    struct Entry {
      ProductNode node;
      int slot;
      std::int32_t parent;
      double J;
      double left, nu;  // the running sums after its path (Search::ordinary_left, unreached_nu)
    };
    struct Candidate {
      double bound;
      Entry entry;
    };
    struct Goal {  // the best plan a thread completed in a level
      double J = kNegInf;
      std::int32_t parent = -1;
      ProductNode node = kNoNode;
    };
    const std::size_t threads = others_.size() + 1;
    const auto search_of = [&](std::size_t i) -> Search& { return i == 0 ? main_ : others_[i - 1]; };
    // Every partial plan the beam extends, reserved at once (a level adds at most `width`).
    PageVector<Entry> pool;
    pool.reserve(width * (static_cast<std::size_t>(main_.dag.energy(source_)) + 1) + 1);
    pool.push_back({source_, kNoSlot, -1, J0_, main_.ordinary_left, main_.unreached_nu});
    std::vector<std::int32_t> level{0};
    struct alignas(64) Found {  // what a thread found in a level (a cache line of its own)
      std::vector<Candidate> candidates;
      Goal goal;
    };
    std::vector<Found> found(threads);
    Shared shared;
    shared.best = main_.best;
    const std::int64_t base = main_.nodes, main_limit = main_.node_limit;
    for_each_search([&](Search& w) { join(w, shared, base); });
    // The `width` candidates of highest bound, the first in their order among equal bounds (so
    // that the beam does not depend on how the level was split), in their order.
    const auto keep_best = [](std::vector<Candidate>& list, std::size_t width) {
      if (list.size() <= width) return;
      std::vector<double> bounds;
      bounds.reserve(list.size());
      for (const Candidate& c : list) bounds.push_back(c.bound);
      std::nth_element(bounds.begin(), bounds.begin() + static_cast<std::ptrdiff_t>(width - 1), bounds.end(),
                       std::greater<>());
      const double last = bounds[width - 1];
      std::size_t ties = width - static_cast<std::size_t>(std::count_if(
                                     list.begin(), list.end(), [last](const Candidate& c) { return c.bound > last; }));
      std::erase_if(list, [&](const Candidate& c) { return c.bound < last || (c.bound == last && ties-- == 0); });
    };
    // A thread goes from one partial plan of its part of the level to the next by undoing the
    // moves after their last common one and applying the next plan's (the level is in the order
    // of a depth-first walk of the plans' tree, so neighbours share most of their moves).
    const auto expand = [&](std::size_t i) {
      Search& w = search_of(i);
      std::vector<std::int32_t> trail, next;  // the plans applied now and the next, leaf first
      found[i].candidates.clear();
      found[i].goal = Goal{};
      const double ordinary_left = w.ordinary_left, unreached_nu = w.unreached_nu;
      const std::size_t n = level.size();
      for (std::size_t k = n * i / threads; k < n * (i + 1) / threads && !w.stopped; ++k) {
        if (Clock::now() > w.deadline) w.stop(PlanStatus::time_limit);
        if (w.stopped) break;
        const std::int32_t index = level[k];
        next.clear();
        std::size_t keep = trail.size();  // trail[keep - 1 ..] are ancestors shared with index
        std::int32_t j = index;
        for (; pool[j].parent >= 0 && (keep == 0 || trail[trail.size() - keep] != j); j = pool[j].parent) {
          next.push_back(j);
          if (keep > 0) --keep;
        }
        for (std::size_t a = 0; a + keep < trail.size(); ++a) w.undo(w.dag.cell(pool[trail[a]].node));
        trail.erase(trail.begin(), trail.end() - static_cast<std::ptrdiff_t>(keep));
        for (auto it = next.rbegin(); it != next.rend(); ++it) w.apply(w.dag.cell(pool[*it].node));
        trail.insert(trail.begin(), next.begin(), next.end());
        // The plan's own running sums (apply and undo leave rounding in them that depends on the
        // plans this thread walked before, and so would the bounds).
        const Entry from = pool[index];
        w.ordinary_left = from.left;
        w.unreached_nu = from.nu;
        for (ProductNode v : w.dag.successors(from.node)) {
          if (!w.count_node()) break;
          const CellId z = w.dag.cell(v);
          const int m = w.t.next(move_direction(w.dag.cell(from.node), z, w.t.cols), from.slot);
          double ordinary = 0, nu_taken = 0;
          const double gain = w.gain_of(z, ordinary, nu_taken);
          const Entry child{v, m, index, from.J + gain, from.left - ordinary, from.nu - nu_taken};
          if (w.dag.is_goal(v)) {
            if (child.J > found[i].goal.J) found[i].goal = {child.J, index, v};
            continue;
          }
          const double b = w.bound_after(v, m, child.J, ordinary, nu_taken);
          if (w.improves(b)) found[i].candidates.push_back({b, child});
        }
      }
      for (const std::int32_t a : trail) w.undo(w.dag.cell(pool[a].node));
      w.ordinary_left = ordinary_left;
      w.unreached_nu = unreached_nu;
      // In the order of a depth-first walk of the plans' tree: by parent, then node (a parent's
      // successors are distinct nodes); the threads' parts of the level are in that order one
      // after the other. Then the thread's own best `width` in that order (among equal bounds the
      // first): a superset of what the level's best `width` has of this part, whatever the split.
      std::sort(found[i].candidates.begin(), found[i].candidates.end(), [](const Candidate& a, const Candidate& b) {
        return a.entry.parent != b.entry.parent ? a.entry.parent < b.entry.parent : a.entry.node < b.entry.node;
      });
      keep_best(found[i].candidates, width);
    };
    std::vector<Candidate> candidates;
    // Between levels, on one thread: the plans completed, then the next level.
    double completed = kNegInf;
    const auto next_level = [&]() {
      for (const Found& f : found) {
        const Goal& g = f.goal;
        completed = std::max(completed, g.J);
        if (g.J <= main_.best) continue;
        main_.best = g.J;
        main_.best_path.assign(1, g.node);
        for (std::int32_t j = g.parent; j >= 0; j = pool[j].parent) main_.best_path.push_back(pool[j].node);
        std::reverse(main_.best_path.begin(), main_.best_path.end());
      }
      shared.best = main_.best;
      level.clear();
      if (shared.stop.load()) return false;
      candidates.clear();
      for (const Found& f : found)
        for (const Candidate& c : f.candidates)
          if (main_.improves(c.bound)) candidates.push_back(c);
      keep_best(candidates, width);
      for (const Candidate& c : candidates) {
        level.push_back(static_cast<std::int32_t>(pool.size()));
        pool.push_back(c.entry);
      }
      return !level.empty();
    };
    in_lockstep(*main_.t.pool, threads, expand, next_level);
    for (std::size_t i = 0; i < threads; ++i) leave(search_of(i), shared);
    tally(base, main_limit, shared.nodes.load());
    main_.stopped = shared.stop.load();
    main_.status = main_.stopped ? shared.status.load() : PlanStatus::optimal;
    return completed;
  }

  // Nodes of the passes, and of their busiest threads (summed over the passes); subtrees the
  // threads of the passes gave to each other.
  std::int64_t parallel = 0, longest = 0, shared_subtrees = 0;

 private:
  static constexpr int kMaxDepth = 24;

  // Runs work(w) on the calling thread for main and on one thread for each other search, then
  // counts their nodes (`explored` in all, main's count at the start `base`) into main and the
  // totals; main's node limit, which work may change, is restored.
  template <class Work>
  void run(const Work& work, std::int64_t base, const std::atomic<std::int64_t>& explored) {
    const std::int64_t main_limit = main_limit_;
    main_.t.pool->run(static_cast<int>(others_.size()) + 1,
                      [&](int i) { work(i == 0 ? main_ : others_[static_cast<std::size_t>(i) - 1]); });
    tally(base, main_limit, explored.load());
  }
  // Counts a run's nodes (`explored` in all, main's count at its start `base`) into main and the
  // totals, and restores main's node limit, which the run changed.
  void tally(std::int64_t base, std::int64_t main_limit, std::int64_t explored) {
    main_.node_limit = main_limit;
    std::int64_t most = main_.nodes;  // the calling thread's nodes of this run
    for (const Search& w : others_) most = std::max(most, w.nodes);
    longest += most;
    parallel += explored;
    main_.nodes = base + explored;
  }
  // f(w) for every search, main's last (the others' set-up reads main's fields).
  template <class F>
  void for_each_search(const F& f) {
    for (Search& w : others_) f(w);
    f(main_);
  }
  // A search (main or another) joins a run against `shared`: main's floor and incumbent, and
  // the nodes left of main's budget (main's count at the run's start `base`). leave adds the
  // nodes it has not yet added to the shared count.
  void join(Search& w, Shared& shared, std::int64_t base) const {
    w.shared = &shared;
    w.floor = main_.floor;
    w.best = main_.best;
    w.nodes = w.flushed = 0;
    w.node_limit = main_.node_limit - base;
    w.stopped = false;
  }
  static void leave(Search& w, Shared& shared) {
    shared.nodes += w.nodes - w.flushed;
    w.shared = nullptr;
  }

  // After a pass that collected ties: the threads' in main's, and whether they hold the pick's
  // plan (Search::ties_ready). Every search stops collecting.
  void gather_ties() {
    bool overflow = false;
    for_each_search([&](Search& w) {
      overflow = overflow || w.ties_overflow;
      w.collect_ties = false;
    });
    for (Search& w : others_) {
      for (Search::Tie& tie : w.ties) main_.ties.push_back(std::move(tie));
      w.ties.clear();
    }
    main_.ties_ready = !main_.stopped && !overflow;
    main_.ties_floor = main_.floor;
  }

  Search& main_;
  std::int64_t main_limit_;  // main's node limit (a run lowers it by the nodes before it, then restores it)
  ProductNode source_;
  double J0_;
  std::vector<Search> others_;
  std::vector<Item> items_;
};

// For a step whose bound tables were not done in time: the better of the warm start and a
// least-energy path, bounded by every cell's best weight.
PlanResult untimely_result(const PlanRequest& request, const Coverage& coverage) {
  PlanResult result;
  result.path = least_energy_path(*request.dag, request.source);
  result.status = PlanStatus::fallback;
  std::vector<ProductNode> warm(request.warm_start.begin(), request.warm_start.end());
  if (request.horizon > 0 && valid_plan(*request.dag, request.source, warm))
    warm = horizon_plan(*request.dag, coverage, warm, request.horizon);
  if (valid_plan(*request.dag, request.source, warm) &&
      coverage.objective(path_cells(*request.dag, warm)) > coverage.objective(path_cells(*request.dag, result.path))) {
    result.path.assign(warm.begin(), warm.end());
    result.status = PlanStatus::time_limit;
  }
  result.bound = coverage.trivial_bound();
  finish_result(request, coverage, result);
  return result;
}

// Beams of growing width (4x each) from `width` until `until` (or the largest a beam may be:
// it keeps every partial plan it extended, width x depth entries, at most about 2^21), or, if
// `while_improving`, until one does not improve the incumbent. Used when the first beam is done
// (early beams) and when the passes have not proven the step in half its time (then the window
// search, and the passes to the limit). Returns the width of the next beam: the one `until` stopped, or the one
// after the last.
template <class Beam>
std::size_t widening_beams(Search& search, ProductNode source, const Beam& beam, Clock::time_point until,
                           std::size_t width, bool while_improving = false) {
  constexpr std::size_t kMaxEntries = std::size_t{1} << 21;
  const std::size_t max_width = kMaxEntries / (static_cast<std::size_t>(search.dag.energy(source)) + 1);
  const auto deadline = search.deadline;
  search.resume();
  search.deadline = until;
  for (; !search.stopped && width <= max_width; width *= 4) {
    const double before = search.best;
    beam(width);
    if (while_improving && !search.stopped && search.best <= before) {
      width *= 4;
      break;
    }
  }
  if (search.status == PlanStatus::time_limit) search.stopped = false;  // the beams' own deadline
  search.deadline = deadline;
  return width;
}

}  // namespace

// The settings the bound tables read that are fixed for the planner's life.
BnbPlanner::BnbPlanner(Settings settings) : settings_(settings) {
  tables_.max_high = static_cast<std::size_t>(std::max(0, settings_.max_high_cells));
}

BnbPlanner::Improved BnbPlanner::improve(const PlanRequest& request, std::span<const ProductNode> plan, int moves) {
  const ProductDag& dag = *request.dag;
  if (!valid_plan(dag, request.source, plan))
    throw std::invalid_argument(
        "BnbPlanner::improve: the plan is not a path of the DAG from its source to a goal node");
  const auto start = Clock::now();
  const auto deadline =
      start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(request.time_limit_s));
  tables_.threads = 1;
  Improved out;
  out.path.assign(plan.begin(), plan.end());
  // (build sets the request's coverage first, also when it runs out of time)
  if (!bnb_bound::build(request, tables_, deadline)) {
    out.objective = tables_.coverage.objective(path_cells(dag, out.path));
    return out;
  }
  prepare_seen(*request.grid, tables_);
  tables_.horizon = 0;
  Search search{dag, tables_, tables_.state, dag.energy_to_goal(), deadline, request.node_limit, {}, {}};
  search.offer(plan, request.source);
  search.recount(request.rewards);
  search.path.push_back(request.source);
  search.apply(dag.cell(request.source));
  out.local_optimum = search.refine(*request.grid, moves, least_move_cost(*request.grid), deadline);
  search.undo(dag.cell(request.source));
  out.path = std::move(search.best_path);
  out.objective = tables_.coverage.objective(path_cells(dag, out.path));
  out.nodes = search.nodes;
  return out;
}

int BnbPlanner::threads_of(const PlanRequest& request) {
  if (request.threads > 0) return request.threads;
  return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

PlanResult BnbPlanner::solve(const PlanRequest& request) {
  const auto start = Clock::now();
  const double gap_tolerance = checked_gap_tolerance(request);
  const auto deadline =
      start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(request.time_limit_s));
  const ProductDag& dag = *request.dag;
  tables_.threads = threads_of(request);
  tables_.deflection =
      std::max(0.0, request.warm_start.empty() ? settings_.first_step_deflection : settings_.descent_deflection);
  beams_best_ = search_best_ = kNegInf;
  late_gap_proven_ = wide_beside_ran_ = false;
  late_descent_ = {};
  beams_nodes_ = shared_subtrees_ = 0;
  last_pick_ = Pick::none;
  const bool built = bnb_bound::build(request, tables_, deadline);
  if (!built) {
    PlanResult result = untimely_result(request, tables_.coverage);
    result.solve_ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    return result;
  }
  prepare_seen(*request.grid, tables_);
  tables_.horizon = request.horizon;

  Search search{dag, tables_, tables_.state, dag.energy_to_goal(), deadline, request.node_limit, {}, {}};
  search.gap_tolerance = gap_tolerance;
  search.path.reserve(static_cast<std::size_t>(dag.energy(request.source)) + 2);
  search.frames.resize(search.path.capacity());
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
  // then the search again, on every thread.
  const double edges_from_source =
      static_cast<double>(dag.edge_count()) * (dag.node_count() - request.source) / dag.node_count();
  const std::int64_t plain_nodes =
      std::max(settings_.warmup_nodes, static_cast<std::int64_t>(settings_.warmup_per_edge * edges_from_source));
  search.node_limit = std::min(request.node_limit, plain_nodes);
  // On a large DAG the plain search runs on every thread too. Its plan is then picked as after
  // the second stage (the first within tolerance in the search's order), for every thread count.
  std::int64_t parallel_nodes = 0, longest_nodes = 0;
  // With `collect`, the passes collect ties for the pick (Settings::pick_in_pass): not where they
  // have a node budget of their own, within which their looser pruning would change what they find.
  const auto run_passes = [&](Clock::time_point until, int threads, bool collect = false) {
    search.deadline = until;
    ParallelPasses parallel(search, workers_, threads, request.source, J0);
    parallel.collect_ties = collect && settings_.pick_in_pass;
    search.passes(upper, [&] { parallel.pass(); });
    parallel_nodes += parallel.parallel;
    longest_nodes += parallel.longest;
    shared_subtrees_ += parallel.shared_subtrees;
  };
  const auto pick = [&] {
    search.pick(request.rewards, J0, [&] {
      ParallelPasses parallel(search, workers_, tables_.threads, request.source, J0);
      const bool found = parallel.first_plan();
      parallel_nodes += parallel.parallel;
      longest_nodes += parallel.longest;
      return found;
    });
  };
  const bool parallel_plain =
      edges_from_source > settings_.parallel_plain_edges && edges_from_source <= settings_.serial_plain_edges;
  // The memory-4 credit lists (when they are not kept from an earlier step) are built on a thread
  // of their own: from the plain search's kLongListsAfter-th node on when it runs on one thread
  // (the other cores are idle then; it gives up after warmup_nodes, at least, 1000 by default),
  // else during the descent at memory 2. The thread stops, its lists left unbuilt, if the step
  // ends first.
  constexpr std::int64_t kLongListsAfter = 512;
  std::jthread long_credits;
  const auto prepare_long_credits = [&] {
    if (settings_.credit_memory >= 4 && !long_credits.joinable())
      long_credits = bnb_bound::prepare_long_memory(request, tables_, settings_.long_memory_max_mb, deadline);
  };
  if (!parallel_plain && tables_.threads > 1) {
    search.progress_nodes = kLongListsAfter;
    search.on_progress = prepare_long_credits;
  }
  // The window search with windows of window_moves moves, then 2 more each time the incumbent
  // is a local optimum, until `until` (or windows longer than any walk).
  const auto window_search = [&](Clock::time_point until) {
    if (tables_.horizon > 0) return;  // (its plans are horizon plans)
    const int min_cost = least_move_cost(*request.grid);
    const int longest = dag.energy(request.source) / std::max(1, min_cost);
    for (int moves = settings_.window_moves; moves >= 2 && moves <= longest + 2 && !search.stopped; moves += 2) {
      ParallelPasses parallel(search, workers_, tables_.threads, request.source, J0);
      const bool local_optimum = parallel.refine(*request.grid, moves, min_cost, until);
      parallel_nodes += parallel.parallel;
      longest_nodes += parallel.longest;
      if (!local_optimum) break;
    }
    if (search.stopped && search.status == PlanStatus::time_limit && Clock::now() <= deadline) search.stopped = false;
  };
  // Simulated annealing from the incumbent until `until`, a chain per thread (seeds derived from
  // the source node and the thread's index); the best plan of the first chain that found the
  // highest J is offered.
  const auto anneal = [&](Clock::time_point until) {
    if (tables_.horizon > 0 || settings_.anneal_share <= 0 || search.best_path.empty() || Clock::now() >= until) return;
    std::vector<AnnealResult> chains(static_cast<std::size_t>(tables_.threads), AnnealResult{{}, kNegInf, 0});
    tables_.pool->run(tables_.threads, [&](int i) {  // (the incumbent does not change meanwhile)
      try {
        chains[static_cast<std::size_t>(i)] =
            anneal_route(request, tables_.coverage, search.best_path, until,
                         derive_seed(static_cast<std::uint64_t>(request.source), static_cast<std::uint64_t>(i)));
      } catch (const std::bad_alloc&) {
        // (a pool thread must not throw: that chain found nothing)
      }
    });
    const auto best = std::max_element(chains.begin(), chains.end(), [](const AnnealResult& a, const AnnealResult& b) {
      return a.objective < b.objective;
    });
    if (!best->path.empty()) search.offer_from_root(best->path);
  };
  // On a DAG too large for the Lagrangian stage (the plain search ends at its limit), the window
  // search gets the last window_share of the limit: on the 200x200 E=800 mission at 0.5 s it
  // raised J by 18-37% at steps 13-19 (docs/benchmarks.md, "Re-run on 0.3.8"). Since 0.4.5 the
  // annealing takes the first half of that share.
  const bool huge =
      edges_from_source > settings_.serial_plain_edges && settings_.window_moves >= 2 && request.horizon == 0;
  if (huge)
    search.deadline = start + std::chrono::duration_cast<Clock::duration>(
                                  (deadline - start) * (1 - std::clamp(settings_.window_share, 0.0, 1.0)));
  if (parallel_plain)
    run_passes(deadline, tables_.threads);
  else
    search.passes(request.source, J0, upper);
  if (huge && search.stopped && search.status == PlanStatus::time_limit && Clock::now() < deadline) {
    search.deadline = deadline;
    search.stopped = false;
    // Annealing the route for the first half of it (docs/design.md 32), the window search after.
    anneal(Clock::now() + (deadline - Clock::now()) / 2);
    window_search(deadline);
    if (!search.stopped || search.status != PlanStatus::node_limit) search.status = PlanStatus::time_limit;
    search.stopped = true;  // the plain search did not end: its open bound stays
  }
  if (parallel_plain && !search.stopped) pick();
  // The second stage (when the plain search ends at its node limit): the Lagrangian bound, a
  // search at memory 2, then the memory-4 descent, beams and the search again.
  const auto second_stage = [&] {
    search.resume();
    search.node_limit = request.node_limit;
    const auto offer = [&](std::span<const ProductNode> plan) {
      search.offer_from_root(plan);
      return search.best - J0;
    };
    // The late descent (Settings::late_descent_share; docs/design.md 37): rounds of the descent on
    // the search's tables, from their multipliers, each from its first step factor again, while a
    // round lowers the root's bound; its plans are offered as it finds them. The search's running
    // sums are then counted afresh, and `upper` takes the new root bound.
    const auto late_descent = [&] {
      const double share = std::clamp(settings_.late_descent_share, 0.0, 1.0);
      if (!(share > 0) || settings_.late_descent_solves < 1 || search.stopped) return;
      const auto until =
          std::min(deadline, Clock::now() + std::chrono::duration_cast<Clock::duration>((deadline - start) * share));
      late_descent_.before = search.bound(request.source, kNoSlot, J0);
      double root = bnb_bound::root_bound(request, tables_);
      while (Clock::now() < until) {
        const double lowered = bnb_bound::tighten(request, tables_, search.best - J0, settings_.late_descent_solves,
                                                  until, offer, {}, settings_.long_memory_theta, deadline);
        ++late_descent_.rounds;
        if (!(lowered < root)) break;
        root = lowered;
      }
      search.recount(request.rewards);
      late_descent_.after = search.bound(request.source, kNoSlot, J0);
      upper = std::min(upper, late_descent_.after);
    };
    search.progress_nodes = std::numeric_limits<std::int64_t>::max();
    prepare_long_credits();  // (the descent at memory 2 reads none of the lists)
    bnb_bound::tighten(request, tables_, search.best - J0, settings_.tighten_iterations, search.deadline, offer,
                       settings_.warm_multipliers ? std::span<const double>(last_nu_) : std::span<const double>());
    if (settings_.warm_multipliers) last_nu_ = tables_.nu;
    // A short search at memory 2 before the memory-4 descent (bnb setting memory2_warmup):
    // on one thread, so that whether it proves the step within its nodes, and so the tables the
    // step's plan is picked with, do not depend on the thread count. The memory-4 lists are
    // built beside it.
    const auto memory2_nodes = static_cast<std::int64_t>(settings_.memory2_warmup * static_cast<double>(plain_nodes));
    if (settings_.credit_memory >= 4 && memory2_nodes > 0 && tables_.horizon == 0) {
      search.recount(request.rewards);
      upper = std::min(upper, search.bound(request.source, kNoSlot, J0));
      search.node_limit = std::min(request.node_limit, search.nodes + memory2_nodes);
      run_passes(deadline, 1);
      search.node_limit = request.node_limit;
      if (!search.stopped) {
        pick();  // proven at memory 2
        return;
      }
      if (search.status != PlanStatus::node_limit || search.nodes > request.node_limit) return;  // out of time
      search.resume();
    }
    if (long_credits.joinable()) long_credits.join();
    // Then credits with a longer memory, the descent going on from the multipliers found (with
    // a shorter first step: they are close to their best already), until its share of the limit.
    const auto long_until =
        std::min(search.deadline, start + std::chrono::duration_cast<Clock::duration>(
                                              (deadline - start) * std::clamp(settings_.long_memory_share, 0.0, 1.0)));
    // The first beam runs twice, at memory 2 before the memory-4 descent and at memory 4 after it:
    // the two bounds rank partial plans differently, and either can find the better plan (on the
    // 10x10 spare-26 first step the memory-4 beam, 21.212 against 21.095; on 20x20 spare 40 the
    // memory-2 one, the optimum, 14.228 against 14.214). The memory-2 beam's plan is held back
    // until the early beams are done, so that they run as without it (they go on while they
    // improve the incumbent). On several threads, when the memory-4 DP runs on one, the descent
    // runs on a thread of its own, on descent_, beside the memory-2 beam on the others; its plans
    // are offered when it is done, in the order it found them.
    const bool long_memory = settings_.credit_memory >= 4;
    const bool two_beams = long_memory && settings_.beam_before_descent && tables_.horizon == 0;
    const bool beside =
        two_beams && tables_.threads > 1 && !bnb_bound::parallel_dp(request, tables_, bnb_bound::slot_count(4));
    int beam_threads = tables_.threads;
    const auto beam = [&](std::size_t width) {
      if (search.stopped) return;  // (a limit ended the step: no beam starts after it)
      ParallelPasses parallel(search, workers_, beam_threads, request.source, J0);
      const std::int64_t before = search.nodes;
      beams_best_ = std::max(beams_best_, parallel.beam(width));
      beams_nodes_ += search.nodes - before;
      parallel_nodes += parallel.parallel;
      longest_nodes += parallel.longest;
    };
    const auto width = static_cast<std::size_t>(std::max(1, settings_.beam_width));
    if (two_beams) search.recount(request.rewards);  // (of the multipliers the memory-2 descent left)
    std::vector<ProductNode> held;                   // the memory-2 beams' best plan, if it was better
    double held_J = kNegInf;
    const auto held_beam = [&](std::size_t w) {
      const double before = search.best;
      std::vector<ProductNode> incumbent = search.best_path;
      beam(w);
      if (search.best > std::max(before, held_J)) {
        held = std::move(search.best_path);
        held_J = search.best;
      }
      if (search.best > before) {
        search.best = before;
        search.best_path = std::move(incumbent);
      }
    };
    // The descent (on `t`: tables_, or descent_ on its own thread) starts from the incumbent
    // before the beam, and its plans are offered after it, so that it is the same either way.
    bool lengthened = false;
    std::vector<std::vector<ProductNode>> descent_plans;
    const auto descend = [&, target = search.best - J0, until = search.deadline](BnbPlanner::Tables& t) {
      double known = target;
      const auto collect = [&](std::span<const ProductNode> plan) {
        descent_plans.emplace_back(plan.begin(), plan.end());
        return known = std::max(known, t.coverage.objective(path_cells(dag, plan)) - J0);
      };
      lengthened = long_memory && bnb_bound::lengthen_memory(request, t, settings_.long_memory_max_mb, until);
      if (lengthened)
        bnb_bound::tighten(request, t, known, settings_.long_memory_iterations, std::min(long_until, until), collect,
                           {}, settings_.long_memory_theta, until);
    };
    // With early beams, the first of them (4x as wide) runs at memory 2 beside the descent too,
    // when the descent is still running after the first beam (Settings::wide_beam_beside). It
    // then stands for the early beams at memory 4 after the descent (docs/design.md 35;
    // wide_beside_ran_).
    if (beside) {
      bnb_bound::lend_descent(request, tables_, descent_);
      std::exception_ptr error;
      std::atomic<bool> descended = false;
      std::jthread descent([&] {
        try {
          descend(descent_);
        } catch (...) {
          error = std::current_exception();  // (rethrown on the step's thread)
        }
        descended.store(true, std::memory_order_release);
      });
      --beam_threads;
      held_beam(width);
      if (settings_.early_beams && settings_.wide_beam_beside && !search.stopped &&
          !descended.load(std::memory_order_acquire)) {
        wide_beside_ran_ = true;
        held_beam(4 * width);
      }
      descent.join();
      beam_threads = tables_.threads;
      bnb_bound::take_descent(tables_, descent_, lengthened);
      if (error) std::rethrow_exception(error);
    } else {
      if (two_beams) held_beam(width);
      descend(tables_);
    }
    for (const auto& plan : descent_plans) search.offer_from_root(plan);
    search.recount(request.rewards);
    upper = std::min(upper, search.bound(request.source, kNoSlot, J0));
    if (!search.stopped) search.dive(request.source, kNoSlot, J0);
    // Beams for the incumbent (they make full plans: not with a horizon). The first (again, at
    // memory 4), then (early beams) wider ones while they improve it, for as long as the step
    // has taken so far (not after the wide beam beside the descent: it stood for them). None
    // when the incumbent is already within the gap tolerance, or a limit stopped the beams before.
    const bool within = search.stop_within_gap(upper);
    std::size_t next_width = 4 * width;
    if (tables_.horizon == 0 && (!two_beams || lengthened) && !within) beam(width);
    if (settings_.early_beams && tables_.horizon == 0 && !search.stopped && !wide_beside_ran_) {
      const auto now = Clock::now();
      next_width =
          widening_beams(search, request.source, beam, std::min(deadline, now + (now - start)), next_width, true);
      if (!search.stopped) search.resume();
    }
    if (!held.empty()) search.offer_from_root(held);
    if (search.stopped) search.open_bound = upper;
    const bool widen = settings_.widening_beams && tables_.horizon == 0 && !search.stopped;  // beams make full plans
    run_passes(widen ? start + (deadline - start) / 2 : deadline, tables_.threads, true);
    if (widen && search.stopped && search.status == PlanStatus::time_limit && Clock::now() < deadline) {
      // Simulated annealing over the incumbent's route and widening beams until 5/8 of the limit,
      // then the window search until 3/4, the late descent, then the passes (first to within
      // late_gap).
      const auto beams_until = start + (deadline - start) * 5 / 8;
      anneal(
          std::min(beams_until, Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                   (deadline - start) * std::clamp(settings_.anneal_share, 0.0, 1.0))));
      widening_beams(search, request.source, beam, beams_until, next_width);
      window_search(start + (deadline - start) * 3 / 4);
      late_descent();
      search.open_bound = upper;  // the floors the passes proved are in upper
      if (!search.stopped) {
        search.resume();
        search.floor_gap = std::clamp(settings_.late_gap, 0.0, 0.5);
        run_passes(deadline, tables_.threads, true);
      }
    }
    if (!search.stopped) pick();
  };
  if (search.stopped && search.status == PlanStatus::node_limit && search.nodes <= request.node_limit) second_stage();
  critical_nodes_ = search.nodes - parallel_nodes + longest_nodes;
  last_pick_ = search.picked;
  search_best_ = search.best;
  late_gap_proven_ = search.floor_gap_proven;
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
