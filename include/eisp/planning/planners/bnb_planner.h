// Exact depth-first branch and bound over plans of the sub-DAG: the default backend.
// Exact incremental coverage per move, and an additive bound solved once per step by a DP; for
// hard steps a Lagrangian version of that bound and a beam search for the incumbent.
#pragma once

#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <vector>

#include "eisp/planning/coverage.h"
#include "eisp/planning/planner.h"
#include "eisp/planning/planners/bnb_seen_table.h"
#include "eisp/planning/planners/huge_pages.h"
#include "eisp/planning/planners/worker_pool.h"

namespace eisp {

class BnbPlanner final : public Planner {
 public:
  // How a step's search is staged. The defaults are measured (docs/benchmarks.md); tests set
  // both warmup values to 0 to run the Lagrangian stage on small instances.
  struct Settings {
    // Search nodes of the first, plain search: max(warmup_nodes, warmup_per_edge x the edges
    // of the DAG from the source). A step it does not prove gets the Lagrangian bound and the
    // beam search, then the search again. 0.5 since 0.4.1 (2 before: docs/design.md 26).
    std::int64_t warmup_nodes = 1000;
    double warmup_per_edge = 0.5;
    // A DAG with more edges than parallel_plain_edges from the source, and at most
    // serial_plain_edges, runs the plain search on every thread (and then picks its plan as the
    // second stage does, so that it is the same for any count). Above, the plain search of a
    // step ends at its limit, and a second thread searching the next subtree slowed the first
    // one more than it found (measured on 200x200, docs/benchmarks.md).
    double parallel_plain_edges = 50000;
    double serial_plain_edges = 5e6;
    int tighten_iterations = 100;  // DP solves of the subgradient descent, at most
    int beam_width = 64;           // partial plans kept per depth by the beam search
    // The subgradient descent of a step starts from the multipliers the last step of this planner
    // ended with (the rewards change near the robot only), not from 0.
    bool warm_multipliers = false;
    // A step the passes have not proven in half its time limit: beams of growing width improve
    // the incumbent until 5/8 of it, then the window search until 3/4, then the passes go on.
    bool widening_beams = true;
    // Right after the first beam: beams of growing width (4x, 16x ...) for as long as the step
    // has taken so far. The search proves most hard steps soon once it has their optimum.
    bool early_beams = true;
    // The cells of the path the credits of a move are measured against on the steps that reach
    // the Lagrangian stage: 2 (the cell the move leaves and the one before), or 4 (and the two
    // before those: no credit for coming back to a distance of 4 moves before). The stage
    // descends at memory 2, then at 4 for at most long_memory_iterations more DP solves (first
    // step factor long_memory_theta), each over 17x the DP states (85 slots per node, not 5).
    // Memory 4 is skipped when its tables would exceed long_memory_max_mb.
    int credit_memory = 4;
    int long_memory_iterations = 50;
    double long_memory_theta = 1.0;
    // The memory-4 descent ends at this share of the step's time limit (counted from the step's
    // start), so that a tight limit leaves time for the beams and passes that use the bound: on
    // the 32x32 mission at 1 s per step the descent took ~280 of step 0's 1000 ms, and the passes
    // got 250 (docs/design.md 22). Steps that end before it are unchanged.
    double long_memory_share = 0.25;
    double long_memory_max_mb = 512;
    // The first beam runs at memory 2 too, before the memory-4 descent (on several threads, when
    // the memory-4 DP runs on one, beside it: the descent on a thread of its own, the beam on the
    // others), its plan held back until the early beams are done (docs/design.md 24).
    bool beam_before_descent = true;
    // With early beams, when the memory-2 beam beside the descent is done before it: a beam 4x as
    // wide at memory 2 there too, in the time the descent leaves those threads idle. It stands
    // for the early beams (memory 4, after the descent): they do not run then (docs/design.md 35).
    bool wide_beam_beside = true;
    // A step that reaches the memory-4 descent first searches at memory 2, on one thread, for
    // this share of the plain search's nodes; a step that search proves ends there (0: none;
    // docs/design.md 27).
    double memory2_warmup = 0.5;
    // A step not proven in half its limit: after the widening beams (to 5/8 of it), the window
    // search (improve, below) with windows of window_moves moves, then 2 more each time the
    // incumbent is a local optimum, until 3/4 of the limit; then the passes go on. Below 2: none.
    int window_moves = 8;
    // A step not proven in half its limit: simulated annealing over the incumbent's route
    // (route_anneal.h), one chain per thread, for this share of the limit from half of it; the
    // widening beams get what is left before 5/8 of it (docs/design.md 32). On a DAG above
    // serial_plain_edges, the annealing takes the first half of window_share instead. 0: none.
    double anneal_share = 0.125;
    // On a DAG with more edges from the source than serial_plain_edges (the plain search ends at
    // the limit, and there is no Lagrangian stage), the window search gets this last share of the
    // limit, from the plain search's incumbent.
    double window_share = 0.25;
    // A proven step's plan is the first within a tie tolerance of the optimum in the search's
    // order, whatever the thread count (the pick). With this on, the passes before it keep the
    // plans they complete near the incumbent, and prune nothing that could reach one: the pick
    // then takes the first of those, with no search of its own, when they hold its plan
    // (docs/design.md 31). Off: the pick always searches.
    bool pick_in_pass = true;
    // A step not proven by 3/4 of its limit, its incumbent not proven within this fraction of
    // its bound: its last passes search first only for plans above the floor where a pass that
    // finds none proves it within that gap (bound - J <= late_gap x bound), then go on to prove
    // it optimal (docs/design.md 34). 0: the passes as before 3/4. Clamped to [0, 0.5].
    double late_gap = 0.001;
    // A step not proven by 3/4 of its limit, with the Lagrangian stage's tables: the descent goes
    // on from its best multipliers for at most this share of the limit, before the late passes,
    // in rounds of at most late_descent_solves DP solves, each from a first step factor of
    // long_memory_theta again, while a round lowers the bound (docs/design.md 37). The first
    // descent stalls well above what its multipliers can reach. 0: none.
    double late_descent_share = 0.125;
    int late_descent_solves = 25;
    // At most this many high-reward cells (those with the largest rewards): their shares count
    // only while they are within reach, and their multipliers start at 1 (docs/design.md 38).
    // The others well above the common reward are DP cells. At least 0.
    int max_high_cells = 128;
    // The descent's direction: the subgradient g plus beta x the last direction d, beta =
    // descent_deflection x -g.d / |d|^2 when g.d < 0 (a deflected subgradient, as Camerini,
    // Fratta and Maffioli's; docs/design.md 39). 0: the subgradient alone.
    double descent_deflection = 0;
    // The same on a step without a warm start (a mission's first step: no plan to go on from),
    // in place of descent_deflection (docs/design.md 40).
    double first_step_deflection = 0.7;
  };
  // Search nodes of the last solve on its longest thread: the sequential stages plus, for each
  // parallel pass, its busiest thread. nodes_explored / this is the speed-up of the threads if
  // every node cost the same (a measure that does not depend on what else the machine runs).
  std::int64_t critical_path_nodes() const { return critical_nodes_; }
  // What the beams of the last solve did (the first beam and the early ones): the search nodes
  // they counted, and the best J of the plans they completed (-inf if none). Neither depends on
  // the thread count unless a limit stopped a beam.
  std::int64_t beams_nodes() const { return beams_nodes_; }
  double beams_best() const { return beams_best_; }
  // The J of the incumbent the last solve's search ended with: its result's objective (up to
  // rounding), whichever thread found the plan.
  double search_best() const { return search_best_; }
  // Whether the last solve's late passes proved its incumbent within Settings::late_gap (a pass
  // with that floor found no better plan).
  bool late_gap_proven() const { return late_gap_proven_; }
  // What the last solve's late descent did (Settings::late_descent_share): its rounds (0: it did
  // not run), and the step's bound on J from the root's tables before and after it.
  struct LateDescent {
    int rounds = 0;
    double before = 0;
    double after = 0;
  };
  const LateDescent& late_descent() const { return late_descent_; }
  // The deflection of the last solve's descents: Settings::first_step_deflection when its request
  // had no warm start, else descent_deflection (at least 0).
  double last_deflection() const { return tables_.deflection; }
  // Whether the last solve ran the wide memory-2 beam beside its descent (Settings::wide_beam_beside).
  bool wide_beam_beside_ran() const { return wide_beside_ran_; }
  // Subtrees the threads of the last solve's passes gave to each other (work sharing: a thread
  // out of subtrees takes the unexplored children of a busy one's shallowest open node).
  std::int64_t shared_subtrees() const { return shared_subtrees_; }
  // How the last solve's plan was picked: not (a step proven by the plain search on one thread,
  // or not proven), by the pick's own search, or from its last pass's ties (Settings::pick_in_pass).
  enum class Pick { none, searched, from_ties };
  Pick last_pick() const { return last_pick_; }
  // The threads a request asks for: request.threads, or every core when it is 0.
  static int threads_of(const PlanRequest& request);
  BnbPlanner() : BnbPlanner(Settings{}) {}
  explicit BnbPlanner(Settings settings);

  // The window search on its own: `plan`, a plan from request.source, is improved until no
  // stretch of it from a node i to node j = i + `moves` (or to its goal node) can be replaced by a
  // better walk of at most `moves` moves from node i to the cell of node j that leaves at least
  // node j's energy (when j is the goal node: to a goal node), the rest of the plan following with the
  // energy saved; or until the request's time or node limit. Each better plan found is taken at
  // once and the sweep starts again on it. Runs on one thread. Throws std::invalid_argument when
  // `plan` is not a plan of the request's DAG from its source.
  struct Improved {
    std::vector<ProductNode> path;
    double objective = 0;        // J of path
    bool local_optimum = false;  // no window of path can improve (false: a limit stopped it)
    std::int64_t nodes = 0;      // search nodes (a walk's move each)
  };
  Improved improve(const PlanRequest& request, std::span<const ProductNode> plan, int moves);

  std::string_view name() const override { return "bnb"; }
  bool plans_horizons() const override { return true; }
  // Honours the time and node limits; the result's bound is proven (>= objective) whatever the
  // status. The warm start, when it is a valid plan, is the first incumbent.
  PlanResult solve(const PlanRequest& request) override;

  // What one search thread changes as it moves: the exact coverage of its path and its table
  // of finished states. Each thread has its own; the bound tables below are shared, read-only.
  struct SearchState {
    std::vector<std::int32_t> count;   // [c * (D + 1) + d] = path cells at distance d of c
    std::vector<std::int8_t> nearest;  // per cell: least d with count > 0, D + 1 if none
    std::vector<double> current;       // per cell: weight at distance nearest (0 if none)
    // Finished search states (cell, set of plan cells) with their energy: a state reached again
    // with no more energy cannot do better (its completions are the finished one's).
    BnbSeenTable seen;
    std::vector<std::uint64_t> path_set;  // bitset of the cells on the current path
    std::vector<std::int32_t> visits;     // per cell: times on the current path
  };

  // The tables below are kept between steps so that a mission's solves reuse their memory.
  struct Tables {
    int D = 0;
    int cols = 0;
    Coverage coverage;           // the terms seen from each cell (cell, distance, weight)
    std::vector<double> weight;  // [c * (D + 1) + d] = lambda^d R(c)
    SearchState state;           // the calling thread's search state (count etc. reset by build)
    // Lagrangian relaxation of "each level (c, d) adds to J once": nu(c, d) in [0, Delta(c, d)]
    // is paid up front for every level not yet reached and taken off each credit of it.
    std::vector<double> delta;              // [c * (D + 1) + d] = w(c, d) - w(c, d + 1)
    int slots = 5;                          // DP slots per node (bnb_bound.h: 5, or 85 with a memory of 4)
    std::vector<std::uint16_t> slot_after;  // [m * slots + s]: the slot after a move m from slot s
    int next(int m, int s) const { return slots == 5 ? m : slot_after[static_cast<std::size_t>(m) * slots + s]; }
    // The levels each move credits, for one memory (bnb_bound.cpp), kept while the grid and D
    // stay the same (between the steps of a mission).
    struct Credits {
      PageVector<std::int32_t> first;       // per move (z * 4 + m) * slots + s: offsets into level
      PageVector<std::int32_t> level;       // levels c * (D + 1) + d the move credits
      std::vector<std::uint8_t> built_for;  // the free cells and the columns they were built for
      int D = -1;
    };
    Credits credit_lists[2];  // memory 2 and memory 4
    const Credits& credits() const { return credit_lists[slots == 5 ? 0 : 1]; }
    Credits& credits() { return credit_lists[slots == 5 ? 0 : 1]; }
    std::vector<double> nu;         // [c * (D + 1) + d]
    std::vector<double> nu_prefix;  // [c * (D + 2) + k] = sum of nu(c, d) over d < k
    PageVector<double> move_gain;   // [(z * 4 + m) * slots + s]: a move's credits less their nu
    // [node * slots + s]: DP bound on the gain still to come (not value-initialised: on a large DAG
    // the first touch of its pages is part of the DP, which watches the clock)
    std::unique_ptr<double[], HugePageDeleter<double>> to_go;  // (in huge pages: huge_pages.h)
    std::size_t to_go_size = 0;
    // The memory-4 move gains and DP table, their pages touched by prepare_long_memory's thread
    // while the step goes on at memory 2; lengthen_memory takes them.
    PageVector<double> long_move_gain;
    std::unique_ptr<double[], HugePageDeleter<double>> long_to_go;
    std::size_t long_to_go_size = 0;
    double dp_seconds = 0;  // how long the last DP over to_go took
    // The DP of the subgradient descent's trial multipliers (bnb_bound::tighten): floats rounded
    // upward (so still a bound), half the memory traffic of to_go; only its best multipliers'
    // table is built in doubles, for the search (a float's rounding would keep it from pruning
    // the subtrees of plans that tie with the incumbent).
    PageVector<float> trial_gain;
    std::unique_ptr<float[], HugePageDeleter<float>> trial_to_go;
    std::size_t trial_to_go_size = 0;
    double trial_dp_seconds = 0;  // how long the last DP over trial_to_go took
    // The few high-reward cells: their Lagrange shares and capacity count only while they are
    // still within reach (the others' are kept as running sums by the search).
    std::vector<std::int32_t> high_index;  // per cell: index in high_cells, or -1 (DP cells)
    std::vector<std::int32_t> high_cells;
    std::vector<std::int32_t> high_need;  // [(x * high_cells + h) * (D + 1) + d]: energy needed
                                          // from x to see high cell h within distance d
    std::vector<std::uint8_t> near_high;  // per cell v: some high cell is seen from v
    std::size_t max_high = 128;           // at most this many high cells (Settings::max_high_cells)
    double deflection = 0;                // of the descent's direction (Settings::descent_deflection, the step's)
    std::vector<std::uint64_t> cell_key;  // Zobrist keys: [2 x]: x in the set, [2 x + 1]: at x
    int threads = 1;                      // threads of this step (the DP and the search)
    std::unique_ptr<WorkerPool> pool = std::make_unique<WorkerPool>();  // their threads
    int horizon = 0;  // moves searched before the completion (0: all), PlanRequest
  };

 private:
  Settings settings_;
  Tables tables_;
  Tables descent_;                    // the memory-4 descent's, beside the beam (Settings::beam_before_descent)
  std::vector<SearchState> workers_;  // the other threads' states, kept between steps
  std::vector<double> last_nu_;       // the multipliers the last Lagrangian stage ended with
  std::int64_t critical_nodes_ = 0;
  std::int64_t beams_nodes_ = 0;
  std::int64_t shared_subtrees_ = 0;
  Pick last_pick_ = Pick::none;
  double beams_best_ = -std::numeric_limits<double>::infinity();
  double search_best_ = -std::numeric_limits<double>::infinity();
  bool late_gap_proven_ = false;
  bool wide_beside_ran_ = false;
  LateDescent late_descent_;
};

}  // namespace eisp
