// The bound tables of the bnb planner: see bnb_bound.h.
#include "eisp/planning/planners/bnb_bound.h"

#include <algorithm>
#include <atomic>
#include <cfenv>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <optional>
#include <thread>
#include <type_traits>
#include <utility>

namespace eisp::bnb_bound {

namespace {

constexpr double kNegInf = -std::numeric_limits<double>::infinity();

void build_terms(const PlanRequest& request, BnbPlanner::Tables& t) {
  const Grid& grid = *request.grid;
  const int D = request.D;
  t.D = D;
  t.cols = grid.cols();
  t.coverage.assign(grid, request.rewards, D, request.lambda);
  t.weight.assign(static_cast<std::size_t>(grid.size()) * (D + 1), 0.0);
  for (CellId c = 0; c < grid.size(); ++c) {
    const double R = request.rewards[c];
    if (grid.blocked(c) || !(R > 0)) continue;
    for (int d = 0; d <= D; ++d) t.weight[static_cast<std::size_t>(c) * (D + 1) + d] = std::pow(request.lambda, d) * R;
  }
  t.state.count.assign(t.weight.size(), 0);
  t.state.nearest.assign(static_cast<std::size_t>(grid.size()), static_cast<std::int8_t>(D + 1));
  t.state.current.assign(static_cast<std::size_t>(grid.size()), 0.0);
}

// f(row, col) for the cells of a rows x cols box within distance k of cell `centre`, by rows,
// then columns.
template <class F>
void for_each_within(int rows, int cols, Cell centre, int k, F&& f) {
  for (int r = std::max(0, centre.row - k); r <= std::min(rows - 1, centre.row + k); ++r) {
    const int span = k - std::abs(r - centre.row);
    for (int col = std::max(0, centre.col - span); col <= std::min(cols - 1, centre.col + span); ++col) f(r, col);
  }
}
// The same for the cells of the grid.
template <class F>
void for_each_within(const Grid& grid, Cell centre, int k, F&& f) {
  for_each_within(grid.rows(), grid.cols(), centre, k, std::forward<F>(f));
}

// need_k(x) = min over y within distance k of c of |x - y|_1 + to_goal(y), for k = 0..D, into
// t.high_need at high cell h: an L1 distance transform (a forward and a backward sweep) from the
// cells within k of c, whose start values are their energies to the goal.
void high_need_of(const Grid& grid, const std::vector<int>& to_goal, std::size_t h, BnbPlanner::Tables& t,
                  std::vector<std::int32_t>& field) {
  constexpr std::int32_t kFar = 1 << 29;
  const int rows = grid.rows(), cols = grid.cols(), D = t.D;
  const std::size_t high = t.high_cells.size();
  const Cell cc = grid.cell(t.high_cells[h]);
  for (int k = 0; k <= D; ++k) {
    field.assign(static_cast<std::size_t>(grid.size()), kFar);
    for_each_within(grid, cc, k, [&](int r, int col) {
      const CellId y = grid.id(r, col);
      if (grid.free(y) && to_goal[y] >= 0) field[y] = to_goal[y];
    });
    for (int r = 0; r < rows; ++r)
      for (int col = 0; col < cols; ++col) {
        std::int32_t& f = field[static_cast<std::size_t>(r) * cols + col];
        if (r > 0) f = std::min(f, field[static_cast<std::size_t>(r - 1) * cols + col] + 1);
        if (col > 0) f = std::min(f, field[static_cast<std::size_t>(r) * cols + col - 1] + 1);
      }
    for (int r = rows - 1; r >= 0; --r)
      for (int col = cols - 1; col >= 0; --col) {
        std::int32_t& f = field[static_cast<std::size_t>(r) * cols + col];
        if (r + 1 < rows) f = std::min(f, field[static_cast<std::size_t>(r + 1) * cols + col] + 1);
        if (col + 1 < cols) f = std::min(f, field[static_cast<std::size_t>(r) * cols + col + 1] + 1);
      }
    for (CellId x = 0; x < grid.size(); ++x) t.high_need[(x * high + h) * (D + 1) + k] = std::min(field[x], kFar);
  }
}

// Picks the high-reward cells (well above the most common reward, which is the unobserved cells'
// one; all cells with R > 0 when there are at most kFew of them and they are a small part of
// the grid, e.g. when unobserved cells are worth 0), at most t.max_high of them, those with the
// largest rewards: the DP could collect them again after every loop, so their multipliers start
// at 1 (the bound then counts their capacity, not their credits), and the search counts their
// shares only while a cell within D of them is still reachable with the energy left (high_need).
// Those left out are DP cells, their multipliers from 0, whose credits the DP counts again after
// each loop until the descent raises them; a mission has more such cells as it observes more
// of its grid (docs/design.md 38).
bool build_high(const PlanRequest& request, BnbPlanner::Tables& t, Clock::time_point deadline) {
  constexpr std::size_t kFew = 48;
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
  // Few rewarding cells on a large grid (unobserved cells worth 0): all of them. On a small grid
  // where most cells reward, the DP stays cheaper (measured: 4x slower Table II steps otherwise).
  const bool few = positive.size() <= kFew && 4 * positive.size() <= static_cast<std::size_t>(grid.free_count());
  t.high_cells.clear();
  for (CellId c = 0; c < cells; ++c)
    if (grid.free(c) && request.rewards[c] > 0 && (few || request.rewards[c] > 1.5 * mode)) t.high_cells.push_back(c);
  if (t.high_cells.size() > t.max_high) {
    std::nth_element(t.high_cells.begin(), t.high_cells.begin() + static_cast<std::ptrdiff_t>(t.max_high),
                     t.high_cells.end(), [&](CellId a, CellId b) { return request.rewards[a] > request.rewards[b]; });
    t.high_cells.resize(t.max_high);
  }
  t.high_index.assign(static_cast<std::size_t>(cells), -1);
  for (std::size_t h = 0; h < t.high_cells.size(); ++h) t.high_index[t.high_cells[h]] = static_cast<int>(h);
  t.near_high.assign(static_cast<std::size_t>(cells), 0);
  for (CellId v = 0; v < cells; ++v)
    for (const CoverageTerm& term : t.coverage.seen_from(v))
      if (t.high_index[term.cell] >= 0) t.near_high[v] = 1;
  // need[h][x][d] = min over y within d of c_h of |x - y|_1 + energy_to_goal(y): a lower bound
  // on the energy a plan from x needs to see c_h from distance d (moves cost >= 1).
  t.high_need.resize(t.high_cells.size() * static_cast<std::size_t>(cells) * (D + 1));
  std::vector<std::int32_t> field;
  for (std::size_t h = 0; h < t.high_cells.size(); ++h) {
    if (Clock::now() > deadline) return false;
    high_need_of(grid, dag.energy_to_goal(), h, t, field);
  }
  return true;
}

// The cells a move credits. For a move into z in direction m from y, y entered in direction s
// from p (kNoSlot: no p), the gain measured against the last two cells (docs/benchmarks.md, "How bnb gets there"),
// sum over c seen from z of max(0, w(c,z) - max(w(c,y), w(c,p))), is on the grid exactly
// sum of Delta(c, d) over the cells c at distance d of z with |c - y| = d + 1 and |c - p| = d + 2
// (distances change by one per move and weights fall with distance): the move *credits* level
// d of c. Every level a path reaches (its least distance to c, and the levels between it and
// its first view) is credited at least once, at the move that first reaches it, so the credits
// bound J; loops credit a level again. With a longer memory (the slot names the moves into y, p,
// q, ...), a credit needs every remembered cell farther than d from c: the same argument. A
// memory of 3 credits as 2 does (q is a neighbour of p, at d + 1 or d + 3); 4 and more do not
// credit a path that comes back to a distance it had 4 moves before.
// The free cells c within D of z are enumerated by geometry (not only the rewarding ones: a cell
// without reward has Delta = 0, so its credits add nothing), so that the lists depend on the grid
// alone.
struct MoveCells {
  int back = 1;        // remembered cells: y, then p, q, ...
  int row[4], col[4];  // back[0] = y (the cell the move leaves); memory 4 remembers 4
};

MoveCells move_cells(Cell zc, int m, int s) {
  MoveCells mc;
  mc.row[0] = zc.row - kRowStep[m], mc.col[0] = zc.col - kColStep[m];
  const int L = slot_moves(s);
  for (int i = 0, code = slot_code(s); i < L; ++i, code /= 4) {
    mc.row[i + 1] = mc.row[i] - kRowStep[code % 4], mc.col[i + 1] = mc.col[i] - kColStep[code % 4];
    ++mc.back;
  }
  return mc;
}
MoveCells move_cells(const Grid& grid, CellId z, int m, int s) {
  return move_cells(grid.cell(z), m, s);
}

// A move (z, m, s) credits the free cells c within D of z that are farther from every cell it
// remembers (y, then p, q, ...) than from z, at their distance d from z. Which offsets from z
// those are depends on (m, s) only: here in for_each_within's order (rows, then columns; the
// cells within D of the centre of a box of side 2D + 1, none clipped), so that the credits of a
// move are the offsets inside the grid on free cells, in that order.
struct CreditOffset {
  int row, col, d;
};
std::vector<CreditOffset> credit_offsets(int D, int m, int s) {
  const MoveCells mc = move_cells(Cell{0, 0}, m, s);
  std::vector<CreditOffset> offsets;
  for_each_within(2 * D + 1, 2 * D + 1, Cell{D, D}, D, [&](int r, int col) {
    r -= D, col -= D;
    const int d = std::abs(r) + std::abs(col);
    bool farther = true;
    for (int i = 0; i < mc.back && farther; ++i) farther = std::abs(r - mc.row[i]) + std::abs(col - mc.col[i]) > d;
    if (farther) offsets.push_back({r, col, d});
  });
  return offsets;
}

// The free cells within distance D of z.
std::size_t free_within(const Grid& grid, CellId z, int D) {
  std::size_t count = 0;
  for_each_within(grid, grid.cell(z), D, [&](int r, int col) { count += grid.free(grid.id(r, col)) ? 1 : 0; });
  return count;
}

// Whether the move (z, m, s) exists on this grid: the cell it leaves and the earlier cells its
// slot names are free.
bool move_exists(const Grid& grid, CellId z, int m, int s) {
  const MoveCells mc = move_cells(grid, z, m, s);
  for (int i = 0; i < mc.back; ++i)
    if (!grid.inside(mc.row[i], mc.col[i]) || grid.blocked(grid.id(mc.row[i], mc.col[i]))) return false;
  return true;
}

// Delta(c, d) = w(c, d) - w(c, d + 1): what reaching level d of c adds to J.
double level_delta(const BnbPlanner::Tables& t, CellId c, int d) {
  const std::size_t base = static_cast<std::size_t>(c) * (t.D + 1);
  return t.weight[base + d] - (d < t.D ? t.weight[base + d + 1] : 0.0);
}

// What credit lists are built for: the free cells and the columns (and D, kept beside).
std::vector<std::uint8_t> credits_key(const Grid& grid) {
  std::vector<std::uint8_t> key(static_cast<std::size_t>(grid.size()) + 4);
  for (int b = 0; b < 4; ++b) key[grid.size() + b] = static_cast<std::uint8_t>(grid.cols() >> (8 * b));
  for (CellId c = 0; c < grid.size(); ++c) key[c] = grid.blocked(c) ? 0 : 1;
  return key;
}
// Whether `lists` were built, completely, for the request's grid and D.
bool credits_kept(const PlanRequest& request, const BnbPlanner::Tables::Credits& lists) {
  return lists.D == request.D && lists.built_for == credits_key(*request.grid);
}

// The levels each move credits, for `slots` slots, as indices c * (D + 1) + d, into `lists`
// (t.credits() of a memory's tables, or the memory-4 lists built on a thread of their own:
// prepare_long_memory). They depend on the grid and D only, so they are kept while those stay
// the same (between the steps of a mission).
bool build_credits(const PlanRequest& request, int slots, BnbPlanner::Tables::Credits& lists,
                   Clock::time_point deadline, std::stop_token stop = {}) {
  if (credits_kept(request, lists)) return true;
  const Grid& grid = *request.grid;
  const int D = request.D;
  lists.built_for.clear();  // the lists are incomplete until the end
  // Built in vectors of this function (their memory taken from the lists), which are moved into
  // the lists at the end: on another thread (prepare_long_memory), writes of the lists' own
  // ends at every credit cost the step's search more than the lists' work (their cache line
  // holds fields it reads), measured 4 ms on a 10x10 step.
  PageVector<std::int32_t> first = std::move(lists.first), level = std::move(lists.level);
  // Room for all of them at once: a move credits free cells within D of its cell. The lists do
  // not grow by copies then (each copy touches fresh pages).
  constexpr std::size_t kMaxReserved = std::size_t{1} << 24;
  std::size_t most = 0;
  for (CellId z = 0; z < grid.size(); ++z)
    if (grid.free(z)) most += free_within(grid, z, D);
  first.reserve(static_cast<std::size_t>(grid.size()) * 4 * slots + 1);
  level.reserve(std::min(kMaxReserved, most * 4 * static_cast<std::size_t>(slots)));
  first.assign(1, 0);
  level.clear();
  std::vector<std::vector<CreditOffset>> offsets(static_cast<std::size_t>(4 * slots));
  for (int m = 0; m < 4; ++m)
    for (int s = 0; s < slots; ++s) offsets[static_cast<std::size_t>(m * slots + s)] = credit_offsets(D, m, s);
  for (CellId z = 0; z < grid.size(); ++z) {
    if (stop.stop_requested() || ((z & 255) == 0 && Clock::now() > deadline)) return false;
    const Cell zc = grid.cell(z);
    for (int m = 0; m < 4; ++m)
      for (int s = 0; s < slots; ++s) {
        if (grid.free(z) && move_exists(grid, z, m, s))
          for (const CreditOffset& o : offsets[static_cast<std::size_t>(m * slots + s)]) {
            const int r = zc.row + o.row, col = zc.col + o.col;
            if (!grid.inside(r, col)) continue;
            const CellId c = grid.id(r, col);
            if (grid.free(c)) level.push_back(static_cast<std::int32_t>(c * (D + 1) + o.d));
          }
        first.push_back(static_cast<std::int32_t>(level.size()));
      }
  }
  lists.first = std::move(first);
  lists.level = std::move(level);
  lists.built_for = credits_key(grid);
  lists.D = D;
  return true;
}
bool build_credits(const PlanRequest& request, BnbPlanner::Tables& t, Clock::time_point deadline) {
  return build_credits(request, t.slots, t.credits(), deadline);
}

// Credits above this are summed on every thread. Below it the threads cost more than they save:
// the DP that follows reads every gain on the calling thread, so the other threads' halves have
// to move to its core (10x10's 95k credits: the memory-4 descent took 15.0-15.4 ms on one thread
// and 16.1-19.5 ms on two; 20x20's 497k: 90-92 and 65-68 ms; docs/benchmarks.md "Re-run on
// 0.3.6").
constexpr std::size_t kParallelCredits = 1 << 18;

// Upward rounding on this thread while it lives (the trial tables' sums and floats then stay
// above the exact values: still bounds). The file is compiled with -frounding-math, so nothing
// here assumes round-to-nearest.
struct UpwardRounding {
  int mode = std::fegetround();
  UpwardRounding() { std::fesetround(FE_UPWARD); }
  ~UpwardRounding() { std::fesetround(mode); }
  UpwardRounding(const UpwardRounding&) = delete;
  UpwardRounding& operator=(const UpwardRounding&) = delete;
};

// gains[z][m][s]: the move's credits, each level's Delta less its Lagrange share nu (t.move_gain,
// or t.trial_gain: as floats, summed and rounded upward).
template <class Gains>
bool build_move_gains(BnbPlanner::Tables& t, Gains& gains, Clock::time_point deadline) {
  const BnbPlanner::Tables::Credits& lists = t.credits();
  const std::size_t moves = lists.first.size() - 1;
  gains.resize(moves);
  std::vector<double> net(t.delta.size());  // per level: Delta - nu (one read per credit, not two)
  for (std::size_t i = 0; i < net.size(); ++i) net[i] = t.delta[i] - t.nu[i];
  const int threads = lists.level.size() > kParallelCredits ? t.threads : 1;
  std::atomic<bool> late = false;
  constexpr bool upward = std::is_same_v<typename Gains::value_type, float>;
  t.pool->run(threads, [&](int part) {
    std::optional<UpwardRounding> rounding;
    if constexpr (upward) rounding.emplace();
    const std::size_t end = moves * (part + 1) / threads;
    for (std::size_t i = moves * part / threads; i < end; ++i) {
      if ((i & 16383) == 0 && (late || Clock::now() > deadline)) return void(late = true);
      double gain = 0;
      for (std::int32_t k = lists.first[i]; k < lists.first[i + 1]; ++k) gain += net[lists.level[k]];
      gains[i] = static_cast<typename Gains::value_type>(gain);
    }
  });
  return !late;
}
bool build_move_gains(BnbPlanner::Tables& t, Clock::time_point deadline = Clock::time_point::max()) {
  return build_move_gains(t, t.move_gain, deadline);
}

// The slots of a memory of four (85), and where a move m takes slot s, as to_go_of unrolls it.
constexpr int kLongSlots = slot_count(4);
constexpr int long_slot_after(int m, int s) {
  return s == kNoSlot ? m : s < kNoSlot ? 5 + m + 4 * s : 21 + m + 4 * ((s - 5) % 16);
}
constexpr bool long_slots_unrolled() {
  for (int m = 0; m < 4; ++m)
    for (int s = 0; s < kLongSlots; ++s)
      if (long_slot_after(m, s) != next_slot(kLongSlots, m, s)) return false;
  return true;
}
static_assert(kLongSlots == 85 && long_slots_unrolled());

// One node of the backward DP over (node, direction into its cell): the best sum of move gains
// from v to a goal node, per slot, from its successors' (which have higher indices). Slots is
// 5 or 85 (loops the compiler unrolls), or 0: another count, read from the tables.
// T is double (to_go, move_gain) or float (trial_to_go, trial_gain: rounded upward by the caller).
template <int Slots, class T>
[[gnu::always_inline]] inline void to_go_of(const ProductDag& dag, const BnbPlanner::Tables& t, ProductNode v, T* table,
                                            const T* gains) {
  const int slots = Slots > 0 ? Slots : t.slots;
  T* out = &table[static_cast<std::size_t>(v) * slots];
  std::fill(out, out + slots, T{0});
  if (dag.is_goal(v)) return;
  std::fill(out, out + slots, -std::numeric_limits<T>::infinity());
  const CellId y = dag.cell(v);
  for (ProductNode w : dag.successors(v)) {
    const CellId z = dag.cell(w);
    const int m = move_direction(y, z, t.cols);
    const T* rest = &table[static_cast<std::size_t>(w) * slots];
    const T* gain = &gains[(static_cast<std::size_t>(z) * 4 + m) * slots];
    if constexpr (Slots == kSlots) {
      for (int s = 0; s < kSlots; ++s) out[s] = std::max(out[s], gain[s] + rest[m]);
    } else if constexpr (Slots == kLongSlots) {
      // The slots after m (long_slot_after): 4 -> m, c < 4 -> 5 + m + 4c, and the 16 slots
      // 5 + 16k + j of each k -> 21 + m + 4j, so those five blocks add the same 16 values.
      T r[16];
      for (int j = 0; j < 16; ++j) r[j] = rest[21 + m + 4 * j];
      for (int c = 0; c < 4; ++c) out[c] = std::max(out[c], gain[c] + rest[5 + m + 4 * c]);
      out[kNoSlot] = std::max(out[kNoSlot], gain[kNoSlot] + rest[m]);
      for (int k = 0; k < 5; ++k) {
        T* o = out + 5 + 16 * k;
        const T* g = gain + 5 + 16 * k;
        for (int j = 0; j < 16; ++j) o[j] = std::max(o[j], g[j] + r[j]);
      }
    } else {
      const std::uint16_t* after = &t.slot_after[static_cast<std::size_t>(m) * slots];
      for (int s = 0; s < slots; ++s) out[s] = std::max(out[s], gain[s] + rest[after[s]]);
    }
  }
}

// The DP over the nodes [first, last), from the last down. Compiled for AVX-512 and AVX2 too
// (picked at load time by the processor): the 85-slot DP runs 1.6-1.9x faster with AVX-512
// than with the SSE2 of the default x86-64 target (docs/benchmarks.md).
// (Not under ThreadSanitizer: its run time is not yet up when the loader calls the clones'
// resolver, which then crashes.)
#if defined(__SANITIZE_THREAD__)
#define EISP_DP_CLONES
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define EISP_DP_CLONES
#endif
#endif
#ifndef EISP_DP_CLONES
#define EISP_DP_CLONES [[gnu::target_clones("avx512f", "avx2", "default")]]
#endif
template <class T>
[[gnu::always_inline]] inline void to_go_of(const ProductDag& dag, const BnbPlanner::Tables& t, ProductNode first,
                                            ProductNode last, T* table, const T* gains) {
  if (t.slots == kSlots)
    for (ProductNode v = last - 1; v >= first; --v) to_go_of<kSlots>(dag, t, v, table, gains);
  else if (t.slots == kLongSlots)
    for (ProductNode v = last - 1; v >= first; --v) to_go_of<kLongSlots>(dag, t, v, table, gains);
  else
    for (ProductNode v = last - 1; v >= first; --v) to_go_of<0>(dag, t, v, table, gains);
}
EISP_DP_CLONES void to_go_of(const ProductDag& dag, BnbPlanner::Tables& t, ProductNode first, ProductNode last) {
  to_go_of(dag, t, first, last, t.to_go.get(), t.move_gain.data());
}
// In floats rounded upward (every sum at least the exact one: the table bounds the doubles' from
// above).
EISP_DP_CLONES void trial_to_go_of(const ProductDag& dag, BnbPlanner::Tables& t, ProductNode first, ProductNode last) {
  const UpwardRounding rounding;
  to_go_of(dag, t, first, last, t.trial_to_go.get(), t.trial_gain.data());
}
// The DP over the nodes [first, last) of the search's table or the trial one.
void dp_range(const ProductDag& dag, BnbPlanner::Tables& t, ProductNode first, ProductNode last, bool trial) {
  if (trial)
    trial_to_go_of(dag, t, first, last);
  else
    to_go_of(dag, t, first, last);
}

// DPs with more states than this (nodes from the source x slots) run on every thread (below
// it, the barrier at each energy level costs more than the threads save).
constexpr std::int64_t kParallelDpWork = 1 << 19;

// The DP level by level on `threads` threads: nodes are numbered by decreasing energy and every
// edge lowers it, so the nodes of one energy are independent and their successors are done.
bool parallel_to_go(const ProductDag& dag, BnbPlanner::Tables& t, ProductNode source, int threads,
                    Clock::time_point deadline, bool trial) {
  std::vector<ProductNode> first{source};  // levels [first[k], first[k + 1])
  for (ProductNode v = source + 1; v < dag.node_count(); ++v)
    if (dag.energy(v) != dag.energy(v - 1)) first.push_back(v);
  first.push_back(dag.node_count());
  bool late = false;
  std::ptrdiff_t level = static_cast<std::ptrdiff_t>(first.size()) - 2;
  t.pool->run(threads, [&](int i) {
    while (level >= 0 && !late) {
      const ProductNode a = first[level], n = first[level + 1] - a;
      dp_range(dag, t, a + n * i / threads, a + n * (i + 1) / threads, trial);
      t.pool->arrive_and_wait([&] {
        --level;
        if (Clock::now() > deadline) late = true;
      });
    }
  });
  return !late;
}

// A table of `size` values at least (not value-initialised).
template <class T>
void reserve_table(std::unique_ptr<T[], HugePageDeleter<T>>& table, std::size_t& capacity, std::size_t size) {
  if (capacity >= size) return;
  table.reset(static_cast<T*>(allocate_pages(size * sizeof(T))));
  capacity = size;
}

// Backward DP over (node, direction into its cell): the best sum of move gains to a goal node,
// into to_go (or, with `trial`, trial_to_go from trial_gain). Indices increase along edges, so
// one sweep from the last node down to the source suffices.
bool build_to_go(const PlanRequest& request, BnbPlanner::Tables& t, Clock::time_point deadline, bool trial = false) {
  const ProductDag& dag = *request.dag;
  const auto start = Clock::now();
  const std::size_t size = static_cast<std::size_t>(dag.node_count()) * t.slots;
  if (trial)
    reserve_table(t.trial_to_go, t.trial_to_go_size, size);
  else
    reserve_table(t.to_go, t.to_go_size, size);
  bool done = true;
  if (parallel_dp(request, t, t.slots)) {
    done = parallel_to_go(dag, t, request.source, t.threads, deadline, trial);
  } else {
    for (ProductNode last = dag.node_count(); last > request.source && done; last -= 4096) {
      dp_range(dag, t, std::max(request.source, last - 4096), last, trial);
      done = Clock::now() <= deadline;
    }
  }
  (trial ? t.trial_dp_seconds : t.dp_seconds) = std::chrono::duration<double>(Clock::now() - start).count();
  return done;
}

// nu_prefix[c][k] = sum of nu(c, l) over l < k: the Lagrange share of the levels of c a state
// whose nearest distance to c is k has not reached.
void build_prefix(BnbPlanner::Tables& t) {
  const int D = t.D, cells = static_cast<int>(t.state.nearest.size());
  t.nu_prefix.assign(static_cast<std::size_t>(cells) * (D + 2), 0.0);
  for (CellId c = 0; c < cells; ++c)
    for (int l = 0; l <= D; ++l)
      t.nu_prefix[static_cast<std::size_t>(c) * (D + 2) + l + 1] =
          t.nu_prefix[static_cast<std::size_t>(c) * (D + 2) + l] + t.nu[static_cast<std::size_t>(c) * (D + 1) + l];
}

// Least distance of each cell to the source's cell (D + 1 beyond D): the levels the root has.
std::vector<std::int8_t> root_nearest(const PlanRequest& request, const BnbPlanner::Tables& t) {
  std::vector<std::int8_t> nearest(t.state.nearest.size(), static_cast<std::int8_t>(t.D + 1));
  const CellId r = request.dag->cell(request.source);
  for (const CoverageTerm& term : t.coverage.seen_from(r)) nearest[term.cell] = static_cast<std::int8_t>(term.distance);
  return nearest;
}

// The DP's best plan from the source (following to_go) into `plan`, and how often it credits
// each level into `credits`.
// (From the trial tables with `trial`.)
template <class T>
void best_dp_plan(const PlanRequest& request, const BnbPlanner::Tables& t, const T* table, const T* gains,
                  std::vector<ProductNode>& plan, std::vector<std::int32_t>& credits) {
  const ProductDag& dag = *request.dag;
  std::fill(credits.begin(), credits.end(), 0);
  plan.assign(1, request.source);
  ProductNode v = request.source;
  int slot = kNoSlot;
  while (!dag.is_goal(v)) {
    ProductNode next = kNoNode;
    int next_m = 0, next_slot = kNoSlot;
    double best = kNegInf;
    for (ProductNode w : dag.successors(v)) {
      const int m = move_direction(dag.cell(v), dag.cell(w), t.cols);
      const int after = t.next(m, slot);
      const double got = static_cast<double>(gains[(static_cast<std::size_t>(dag.cell(w)) * 4 + m) * t.slots + slot]) +
                         static_cast<double>(table[static_cast<std::size_t>(w) * t.slots + after]);
      if (got > best) best = got, next = w, next_m = m, next_slot = after;
    }
    const std::size_t move = (static_cast<std::size_t>(dag.cell(next)) * 4 + next_m) * t.slots + slot;
    const BnbPlanner::Tables::Credits& lists = t.credits();
    for (std::int32_t k = lists.first[move]; k < lists.first[move + 1]; ++k) ++credits[lists.level[k]];
    v = next, slot = next_slot;
    plan.push_back(v);
  }
}

void best_dp_plan(const PlanRequest& request, const BnbPlanner::Tables& t, bool trial, std::vector<ProductNode>& plan,
                  std::vector<std::int32_t>& credits) {
  if (trial)
    best_dp_plan(request, t, t.trial_to_go.get(), t.trial_gain.data(), plan, credits);
  else
    best_dp_plan(request, t, t.to_go.get(), t.move_gain.data(), plan, credits);
}

// root_bound with the root's nearest distances given (tighten evaluates it once per DP solve),
// of the trial tables with `trial`.
double root_bound(const PlanRequest& request, const BnbPlanner::Tables& t, const std::vector<std::int8_t>& nearest,
                  bool trial = false) {
  double M = 0;
  for (CellId c = 0; c < static_cast<CellId>(nearest.size()); ++c)
    M += t.nu_prefix[static_cast<std::size_t>(c) * (t.D + 2) + nearest[c]];
  const std::size_t root = static_cast<std::size_t>(request.source) * t.slots + kNoSlot;
  return M + (trial ? static_cast<double>(t.trial_to_go[root]) : t.to_go[root]);
}

// The slots of a memory and their transitions.
void set_memory(BnbPlanner::Tables& t, int memory) {
  t.slots = slot_count(memory);
  t.slot_after.resize(static_cast<std::size_t>(t.slots) * 4);
  for (int m = 0; m < 4; ++m)
    for (int s = 0; s < t.slots; ++s)
      t.slot_after[static_cast<std::size_t>(m) * t.slots + s] = static_cast<std::uint16_t>(next_slot(t.slots, m, s));
}

}  // namespace

namespace {

constexpr int kLong = 4;

// Whether the tables of a memory of four fit in max_mb: the DP's (the search's and the trial
// one), and the credit lists, about 17x memory 2's (85 slots for 5, each crediting fewer levels).
bool long_memory_fits(const PlanRequest& request, const BnbPlanner::Tables& t, double max_mb) {
  const double nodes = request.dag->node_count() - request.source;
  const double bytes = nodes * slot_count(kLong) * (sizeof(double) + sizeof(float)) +
                       17.0 * static_cast<double>(t.credit_lists[0].level.size() + t.credit_lists[0].first.size()) *
                           sizeof(std::int32_t);
  return bytes <= max_mb * (1 << 20);
}

}  // namespace

std::jthread prepare_long_memory(const PlanRequest& request, BnbPlanner::Tables& t, double max_mb,
                                 Clock::time_point deadline) {
  if (t.threads < 2 || credits_kept(request, t.credit_lists[1]) || !long_memory_fits(request, t, max_mb)) return {};
  const std::size_t to_go_size = static_cast<std::size_t>(request.dag->node_count()) * slot_count(kLong);
  const std::size_t moves = static_cast<std::size_t>(request.grid->size()) * 4 * slot_count(kLong);
  const bool to_go_short = t.to_go_size < to_go_size, gains_short = t.move_gain.capacity() < moves;
  return std::jthread([&request, &t, deadline, to_go_size, moves, to_go_short, gains_short](std::stop_token stop) {
    try {
      if (!build_credits(request, slot_count(kLong), t.credit_lists[1], deadline, stop)) return;
      // The memory-4 DP and move gain tables too, their pages touched here (a fresh page's first
      // touch is a fault: 4 KiB pages took ~12 us each on a 2-vCPU VM, ~3 ms per MiB).
      constexpr std::size_t kChunk = 512;  // values between two looks at the stop (a 4 KiB page)
      if (to_go_short) {
        t.long_to_go_size = 0;
        t.long_to_go.reset(static_cast<double*>(allocate_pages(to_go_size * sizeof(double))));
        for (std::size_t i = 0; i < to_go_size; i += kChunk) {
          if (stop.stop_requested()) return;
          std::fill(t.long_to_go.get() + i, t.long_to_go.get() + std::min(to_go_size, i + kChunk), 0.0);
        }
        t.long_to_go_size = to_go_size;
      }
      if (gains_short) {
        t.long_move_gain.reserve(moves);
        for (std::size_t i = 0; i < moves && !stop.stop_requested(); i += kChunk)
          t.long_move_gain.resize(std::min(moves, i + kChunk));
      }
    } catch (const std::bad_alloc&) {
      // What is not built is built on the step's own thread when it is needed (and fails there).
    }
  });
}

bool lengthen_memory(const PlanRequest& request, BnbPlanner::Tables& t, double max_mb, Clock::time_point deadline) {
  // Measured on 10x10-24x24 steps: the DP at memory 4 takes 10-12x the time of memory 2's.
  constexpr double kDpRatio = 12;
  constexpr double kDpsAhead = 4;  // the switch, and time for a few DP solves after it
  if (t.slots != kSlots || !long_memory_fits(request, t, max_mb)) return false;
  if (Clock::now() + std::chrono::duration_cast<Clock::duration>(
                         std::chrono::duration<double>(kDpRatio * kDpsAhead * t.dp_seconds)) >
      deadline)
    return false;
  set_memory(t, kLong);
  // The tables prepare_long_memory made ready, when the step's own are smaller.
  if (t.to_go_size < t.long_to_go_size) {
    std::swap(t.to_go, t.long_to_go);
    std::swap(t.to_go_size, t.long_to_go_size);
  }
  if (t.move_gain.capacity() < t.long_move_gain.size()) t.move_gain.swap(t.long_move_gain);
  if (build_credits(request, t, deadline) && build_move_gains(t, deadline) && build_to_go(request, t, deadline))
    return true;
  set_memory(t, 2);  // too late: back to memory 2 (its lists are kept), the multipliers as they are
  rebuild(request, t);
  return false;
}

bool parallel_dp(const PlanRequest& request, const BnbPlanner::Tables& t, int slots) {
  return t.threads > 1 &&
         static_cast<std::int64_t>(request.dag->node_count() - request.source) * slots > kParallelDpWork;
}

void lend_descent(const PlanRequest& request, BnbPlanner::Tables& t, BnbPlanner::Tables& descent) {
  // The memory-4 buffers go with the descent. When the step's own DP table is the larger (kept
  // from an earlier step's memory 4), its memory-2 values move into the smaller one and the
  // larger goes: a fresh table would cost the descent a first touch of every page.
  const std::size_t live = static_cast<std::size_t>(request.dag->node_count()) * t.slots;
  if (t.long_to_go_size < t.to_go_size && t.long_to_go_size >= live) {
    std::copy(t.to_go.get(), t.to_go.get() + live, t.long_to_go.get());
    std::swap(t.to_go, t.long_to_go);
    std::swap(t.to_go_size, t.long_to_go_size);
  }
  if (t.long_move_gain.capacity() < t.move_gain.capacity()) {
    t.long_move_gain.assign(t.move_gain.begin(), t.move_gain.end());
    t.move_gain.swap(t.long_move_gain);
  }
  descent.to_go = std::move(t.long_to_go);
  descent.to_go_size = std::exchange(t.long_to_go_size, 0);
  descent.move_gain = std::move(t.long_move_gain);
  t.long_move_gain.clear();
  for (int m = 0; m < 2; ++m) std::swap(descent.credit_lists[m], t.credit_lists[m]);
  descent.D = t.D;
  descent.cols = t.cols;
  descent.coverage = t.coverage;
  descent.state.nearest.assign(t.state.nearest.size(), static_cast<std::int8_t>(t.D + 1));
  descent.delta = t.delta;
  descent.nu = t.nu;
  descent.nu_prefix = t.nu_prefix;
  descent.slots = t.slots;
  descent.slot_after = t.slot_after;
  descent.dp_seconds = t.dp_seconds;
  descent.deflection = t.deflection;
  descent.threads = 1;
}

void take_descent(BnbPlanner::Tables& t, BnbPlanner::Tables& descent, bool lengthened) {
  for (int m = 0; m < 2; ++m) std::swap(descent.credit_lists[m], t.credit_lists[m]);
  if (lengthened) {
    // The step's memory-2 buffers become the next memory-4 descent's spares.
    t.long_to_go = std::move(t.to_go);
    t.long_to_go_size = std::exchange(t.to_go_size, 0);
    t.long_move_gain = std::move(t.move_gain);
    t.move_gain.clear();
    t.to_go = std::move(descent.to_go);
    t.to_go_size = std::exchange(descent.to_go_size, 0);
    t.move_gain = std::move(descent.move_gain);
    t.nu.swap(descent.nu);
    t.nu_prefix.swap(descent.nu_prefix);
    t.slots = descent.slots;
    t.slot_after.swap(descent.slot_after);
    t.dp_seconds = descent.dp_seconds;
  } else {
    t.long_to_go = std::move(descent.to_go);
    t.long_to_go_size = std::exchange(descent.to_go_size, 0);
    t.long_move_gain = std::move(descent.move_gain);
  }
  descent.move_gain.clear();
}

bool rebuild(const PlanRequest& request, BnbPlanner::Tables& t, Clock::time_point deadline) {
  build_prefix(t);
  build_move_gains(t);
  return build_to_go(request, t, deadline);
}

namespace {

// rebuild_trial without its root bound (tighten has the root's nearest distances at hand).
void build_trial_tables(const PlanRequest& request, BnbPlanner::Tables& t) {
  build_prefix(t);
  build_move_gains(t, t.trial_gain, Clock::time_point::max());
  build_to_go(request, t, Clock::time_point::max(), true);
}

}  // namespace

double rebuild_trial(const PlanRequest& request, BnbPlanner::Tables& t) {
  build_trial_tables(request, t);
  return root_bound(request, t, root_nearest(request, t), true);
}

bool build(const PlanRequest& request, BnbPlanner::Tables& t, Clock::time_point deadline) {
  build_terms(request, t);
  set_memory(t, 2);
  t.delta.resize(t.weight.size());
  for (CellId c = 0; c < request.grid->size(); ++c)
    for (int d = 0; d <= t.D; ++d) t.delta[static_cast<std::size_t>(c) * (t.D + 1) + d] = level_delta(t, c, d);
  if (Clock::now() > deadline || !build_high(request, t, deadline)) return false;
  // Levels the root has already reached are never reached again: their credits are pure
  // overcount, so their multiplier is 1 (nu = Delta) from the start. So are the high cells'
  // (build_high); the others start at 0.
  const auto nearest = root_nearest(request, t);
  t.nu.assign(t.weight.size(), 0.0);
  for (CellId c = 0; c < static_cast<CellId>(nearest.size()); ++c)
    for (int l = t.high_index[c] >= 0 ? 0 : nearest[c]; l <= t.D; ++l)
      t.nu[static_cast<std::size_t>(c) * (t.D + 1) + l] = t.delta[static_cast<std::size_t>(c) * (t.D + 1) + l];
  if (!build_credits(request, t, deadline) || !build_move_gains(t, deadline)) return false;
  build_prefix(t);
  return Clock::now() <= deadline && build_to_go(request, t, deadline);
}

double root_bound(const PlanRequest& request, const BnbPlanner::Tables& t) {
  return root_bound(request, t, root_nearest(request, t));
}

// Subgradient descent on the multipliers: Polyak steps theta (L - target) / |g|^2, theta halved
// after kStall iterations without improvement. The subgradient of root_bound in nu(c, d) is
// 1 - (times the DP's best plan credits level d of c), over the levels the root has not reached.
double tighten(const PlanRequest& request, BnbPlanner::Tables& t, double target, int iterations,
               std::chrono::steady_clock::time_point deadline,
               const std::function<double(std::span<const ProductNode>)>& on_plan, std::span<const double> start,
               double first_theta, std::chrono::steady_clock::time_point restore_by) {
  // Measured on the 10x10..20x20 first steps at spare energy 16..30: patience of 5.
  constexpr int kStall = 5;
  constexpr double kMinTheta = 1e-4;
  constexpr double kClose = 1e-4;     // stop when the bound is this close to the target (relative)
  constexpr double kDpMargin = 1.25;  // a DP may take this much longer than the last one
  const auto nearest = root_nearest(request, t);
  const int D = t.D, cells = static_cast<int>(nearest.size());
  // The multipliers of the search's tables (to_go, move_gain): the trial ones go to the trial
  // tables, and only the best of them, at the end, to the search's.
  const std::vector<double> table_nu = t.nu;
  std::vector<double> best_nu = t.nu;
  bool trial = false;  // whether t.nu is in the trial tables (else in the search's)
  // Small DPs solve in the search's tables (the trial tables' saving there is less than the
  // extra DP at the end and their pages' first touch).
  const bool trials = static_cast<std::int64_t>(request.dag->node_count() - request.source) * t.slots >= kTrialStates;
  double best = root_bound(request, t, nearest);
  double theta = first_theta;
  int stall = 0;
  std::vector<std::int32_t> credits(t.nu.size(), 0);
  std::vector<double> direction(t.nu.size(), 0.0);  // the last step's (0 at the start)
  std::vector<ProductNode> plan;
  // An iteration ends with a trial DP (and the descent with a DP of the search's table, unless
  // its best multipliers are the first): it starts only if both are expected to end in time. The
  // trial DP's time is the double one's until one was measured.
  double trial_seconds = t.dp_seconds;
  const auto fits = [&](double seconds, Clock::time_point by) {
    return Clock::now() +
               std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds * kDpMargin)) <=
           by;
  };
  const auto try_nu = [&] {
    if (!trials) return void(rebuild(request, t));
    build_trial_tables(request, t);
    trial = true;
    trial_seconds = t.trial_dp_seconds;
  };
  // A warm start (the last step's multipliers): the descent goes on from there, on the levels
  // still free (not fixed at Delta by the root's view); the cold multipliers stay the best until
  // the warm ones bound lower.
  if (start.size() == t.nu.size() && fits(2 * trial_seconds + t.dp_seconds, deadline)) {
    for (std::size_t i = 0; i < t.nu.size(); ++i)
      if (t.nu[i] < t.delta[i]) t.nu[i] = std::clamp(start[i], 0.0, t.delta[i]);
    try_nu();
  }

  for (int it = 0; it < iterations && fits(trial_seconds + t.dp_seconds, deadline); ++it) {
    const double L = root_bound(request, t, nearest, trial);
    if (L < best - 1e-12) {
      best = L;
      best_nu = t.nu;
      stall = 0;
    } else if (it > 0 && ++stall >= kStall) {
      theta /= 2;
      stall = 0;
    }
    best_dp_plan(request, t, trial, plan, credits);
    target = std::max(target, on_plan(plan));
    if (L - target <= kClose * std::max(1.0, std::abs(target)) || theta < kMinTheta) break;
    // The direction: the subgradient, deflected by the last direction when the two point apart
    // (t.deflection > 0), with the components that cannot move (a multiplier at 0 or Delta
    // pushed beyond it) set to 0.
    double gd = 0, dd = 0;
    if (t.deflection > 0)
      for (CellId c = 0; c < cells; ++c)
        for (int d = 0; d < nearest[c]; ++d) {
          const std::size_t i = static_cast<std::size_t>(c) * (D + 1) + d;
          gd += (1.0 - credits[i]) * direction[i];
          dd += direction[i] * direction[i];
        }
    const double beta = dd > 0 && gd < 0 ? -t.deflection * gd / dd : 0.0;
    double norm = 0;
    for (CellId c = 0; c < cells; ++c) {
      for (int d = 0; d < nearest[c]; ++d) {
        const std::size_t i = static_cast<std::size_t>(c) * (D + 1) + d;
        double g = 1.0 - credits[i] + beta * direction[i];
        if (!((g > 0 && t.nu[i] > 0) || (g < 0 && t.nu[i] < t.delta[i]))) g = 0;
        direction[i] = g;
        norm += g * g;
      }
    }
    if (norm == 0) break;  // no multiplier can move
    const double step = theta * (L - target) / norm;
    for (CellId c = 0; c < cells; ++c) {
      for (int d = 0; d < nearest[c]; ++d) {
        const std::size_t i = static_cast<std::size_t>(c) * (D + 1) + d;
        t.nu[i] = std::clamp(t.nu[i] - step * direction[i], 0.0, t.delta[i]);
      }
    }
    try_nu();
  }
  // The search's tables at the best multipliers. They hold the current ones, or after a trial the
  // first ones; without time for a DP they stay as they are (just as valid a bound, less tight).
  const std::vector<double>& held = trial ? table_nu : t.nu;
  if (best_nu != held && fits(t.dp_seconds, std::max(deadline, restore_by))) {
    t.nu = std::move(best_nu);
    rebuild(request, t);
  } else if (trial) {
    t.nu = table_nu;
    build_prefix(t);
  }
  return root_bound(request, t, nearest);
}

}  // namespace eisp::bnb_bound
