// The bnb backend: its optimum equals brute force and CBC, whole missions agree with
// CBC step by step, and stopped searches return valid plans with admissible bounds.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <limits>
#include <optional>
#include <random>
#include <stdexcept>
#include <utility>
#include <vector>

#include "eisp/evaluation/scenario_generator.h"
#include "eisp/planning/coverage.h"
#include "eisp/planning/energy_split.h"
#include "eisp/planning/planners/bnb_bound.h"
#include "eisp/planning/planners/bnb_planner.h"
#include "eisp/planning/planners/bnb_runtime_instances.h"
#include "eisp/planning/planners/bnb_seen_table.h"
#include "eisp/planning/planners/brute_force_planner.h"
#include "eisp/planning/planners/huge_pages.h"
#include "eisp/planning/planners/milp_planner.h"
#include "eisp/world/mission.h"
#include "test_support.h"

namespace eisp {
namespace {

using Built = test::BuiltInstance;
constexpr auto build = test::random_built;

// The default staging, and one that runs the Lagrangian stage (multipliers, beam search) from
// the start: the small instances below are otherwise proven before it begins.
struct Variant {
  const char* name;
  BnbPlanner::Settings settings;
};
const Variant kVariants[] = {
    {"default", {}},
    {"lagrangian", {.warmup_nodes = 0, .warmup_per_edge = 0}},
    {"lagrangian, memory 2", {.warmup_nodes = 0, .warmup_per_edge = 0, .credit_memory = 2}},
    {"lagrangian, no early beams", {.warmup_nodes = 0, .warmup_per_edge = 0, .early_beams = false}},
    {"lagrangian, plain descent", {.warmup_nodes = 0, .warmup_per_edge = 0, .first_step_deflection = 0}},
    {"lagrangian, deflection 1",
     {.warmup_nodes = 0, .warmup_per_edge = 0, .descent_deflection = 1, .first_step_deflection = 1}}};

// Some node reachable from the DAG's source (later mission steps plan from inner nodes).
ProductNode some_source(const ProductDag& dag, std::mt19937& rng) {
  const auto reach = dag.reachable_from(dag.source());
  return reach[std::uniform_int_distribution<std::size_t>(0, reach.size() - 1)(rng)];
}

// For both variants, one planner each (its tables are reused between solves): bnb's optimum
// equals the reference's on `count` instances of make(rng, i), which returns the instance and
// the node to plan from.
template <class Make>
void expect_agreement(Planner& reference, std::uint32_t seed, int count, Make make) {
  for (const Variant& variant : kVariants) {
    SCOPED_TRACE(variant.name);
    std::mt19937 rng(seed);
    BnbPlanner bnb(variant.settings);
    for (int i = 0; i < count; ++i) {
      SCOPED_TRACE("instance " + std::to_string(i));
      const auto [b, source] = make(rng, i);
      test::expect_same_optimum(reference, bnb, b.request(source));
    }
  }
}

TEST(Bnb, EqualsBruteForceOnRandomTinyInstances) {
  BruteForcePlanner brute;
  expect_agreement(brute, 3, 300, [](std::mt19937& rng, int i) {
    Built b = build(rng, 3 + i % 2, 3 + (i / 2) % 2, 5);
    const ProductNode source = i % 3 == 2 ? some_source(b.dag, rng) : b.dag.source();
    return std::pair{std::move(b), source};
  });
}

TEST(Bnb, StoppedSearchesKeepAnAdmissibleBound) {
  // With a node limit the bound must still be >= the true optimum (found by brute force).
  for (const Variant& variant : kVariants) {
    SCOPED_TRACE(variant.name);
    std::mt19937 rng(11);
    BnbPlanner bnb(variant.settings);
    BruteForcePlanner brute;
    int stopped = 0;
    for (int i = 0; i < 200; ++i) {
      SCOPED_TRACE("instance " + std::to_string(i));
      const Built b = build(rng, 4, 4, 6);
      const double best = brute.solve(b.request(b.dag.source())).objective;
      const PlanResult r = bnb.solve(b.request(b.dag.source(), 60, 1 + i % 7));
      test::expect_valid_plan(b.request(b.dag.source()), r);
      EXPECT_GE(r.bound, best - 1e-9);
      EXPECT_LE(r.objective, best + 1e-9);
      if (r.status == PlanStatus::node_limit)
        ++stopped;
      else
        EXPECT_NEAR(r.objective, best, 1e-6);
    }
    EXPECT_GT(stopped, 20);
  }
}

TEST(Bnb, EqualsCbcOnSmallInstances) {
  MilpPlanner milp;
  expect_agreement(milp, 5, 60, [](std::mt19937& rng, int i) {
    Built b = build(rng, 5, 5 + i % 2, 4);
    b.t.D = 2;  // the sensing range of the Mars scenarios
    const ProductNode source = i % 4 == 3 ? some_source(b.dag, rng) : b.dag.source();
    return std::pair{std::move(b), source};
  });
}

TEST(Bnb, EqualsCbcOnThePaperTableFirstSteps) {
  BnbPlanner bnb;
  MilpPlanner milp;
  for (const RuntimeCase& c : paper_table_cases()) {
    if (c.n > 5) continue;  // CBC takes seconds beyond 5x5
    SCOPED_TRACE(c.label());
    const auto step = first_step(c);
    test::expect_same_optimum(milp, bnb, step->request(60));
  }
}

TEST(Bnb, WholeMissionsAgreeWithCbcAtEveryStep) {
  const GeneratorCase cases[] = {{4, 4, 15, 3}, {5, 5, 17, 3}, {5, 5, 15, 2}, {4, 4, 13, 2}};
  BnbPlanner bnb;
  MilpPlanner milp;
  int steps = 0;
  for (int seed = 1; seed <= 12; ++seed) {
    const Scenario scenario = generate_scenario(cases[seed % 4], static_cast<std::uint64_t>(seed));
    Mission mission(scenario);
    for (int t = 0;; ++t) {
      mission.arrive();
      if (mission.at_goal()) break;
      SCOPED_TRACE("seed " + std::to_string(seed) + " step " + std::to_string(t));
      const auto rewards = mission.rewards();
      const PlanRequest req = mission.request(rewards);
      const PlanResult got = bnb.solve(req);
      const PlanResult want = milp.solve(req);
      test::expect_valid_plan(req, got);
      ASSERT_EQ(got.status, PlanStatus::optimal);
      ASSERT_EQ(want.status, PlanStatus::optimal);
      EXPECT_NEAR(got.objective, want.objective, 1e-6);
      mission.advance(got);
      ++steps;
    }
    EXPECT_TRUE(mission.at_goal());
  }
  EXPECT_GT(steps, 100);
}

TEST(Bnb, TinyTimeLimitOnALargeInstanceReturnsAValidPlan) {
  const auto step = first_step({32, 61 + 40});  // 32x32, spare energy 40
  BnbPlanner bnb;
  const PlanRequest req = step->request(1e-4);
  const PlanResult r = bnb.solve(req);
  test::expect_valid_plan(req, r);
  // Stopped in the search, or before its bound tables were done (a least-energy path).
  EXPECT_TRUE(r.status == PlanStatus::time_limit || r.status == PlanStatus::fallback) << to_string(r.status);
  EXPECT_FALSE(r.proven_optimal());
  EXPECT_GE(r.bound, r.objective);
  EXPECT_GT(r.bound, r.objective);  // far from proven in 0.1 ms
}

TEST(Bnb, NodeLimitStopsTheSearch) {
  const auto step = first_step({10, 17 + 20});
  BnbPlanner bnb;
  PlanRequest req = step->request(60);
  req.node_limit = 100;
  const PlanResult r = bnb.solve(req);
  test::expect_valid_plan(req, r);
  EXPECT_EQ(r.status, PlanStatus::node_limit);
  EXPECT_LE(r.nodes_explored, 101);
  EXPECT_GE(r.bound, r.objective);
}

TEST(Bnb, AGapToleranceEndsAHardStepOnceItsPlanIsProvenWithinIt) {
  // 10x10 spare 22, a step that reaches the Lagrangian stage: with a tolerance of 1% it ends
  // within it, before its beams, in fewer nodes, J within 1% of the optimum, for 1 and 2 threads.
  const auto step = first_step(RuntimeCase::with_spare(10, 22));
  BnbPlanner exact_planner;
  PlanRequest req = step->request(60);
  req.threads = 1;
  const PlanResult exact = exact_planner.solve(req);
  ASSERT_EQ(exact.status, PlanStatus::optimal);
  for (const int threads : {1, 2}) {
    SCOPED_TRACE(std::to_string(threads) + " threads");
    BnbPlanner bnb;
    PlanRequest within = req;
    within.threads = threads;
    within.gap_tolerance = 0.01;
    const PlanResult r = bnb.solve(within);
    test::expect_valid_plan(within, r);
    EXPECT_EQ(r.status, PlanStatus::within_gap);
    EXPECT_FALSE(r.proven_optimal());
    EXPECT_GE(r.bound, exact.objective - 1e-9);
    EXPECT_LE(r.bound - r.objective, 0.01 * r.bound + 1e-9);
    EXPECT_GE(r.objective, 0.99 * exact.objective);
    EXPECT_LT(r.nodes_explored, exact.nodes_explored / 2);
  }
}

// A hard first step, its request on one thread, and what a planner with no limit that matters
// (60 s) returns for it: the optimum, for the tests that cut the step short.
struct SolvedStep {
  explicit SolvedStep(const RuntimeCase& c) : step(first_step(c)), request(step->request(60)) {
    request.threads = 1;
    BnbPlanner planner;
    exact = planner.solve(request);
  }
  std::unique_ptr<FirstStep> step;
  PlanRequest request;
  PlanResult exact;
};

TEST(Bnb, LateGapFloorsProveBoundsThatHold) {
  // Hard first steps cut short at their limit: with a late gap their last passes first search
  // above the floor that proves the incumbent within it. Every bound is at least the optimum (of
  // a planner with no limit) and every J at most it; a step whose late floor was proven is
  // within the late gap. The limits put some steps' last quarter after their descent and beams
  // (the late passes), and some of those steps are proven within the gap there. The late descent
  // is off: it would take an eighth of the limit from those passes (its own test is below, with
  // the late gap on).
  int proven = 0, cut = 0;
  for (const RuntimeCase c : {RuntimeCase::with_spare(10, 24), RuntimeCase::with_spare(10, 26),
                              RuntimeCase::with_spare(20, 36), RuntimeCase::with_spare(20, 44)}) {
    const SolvedStep solved(c);
    const PlanRequest& req = solved.request;
    const PlanResult& exact = solved.exact;
    ASSERT_EQ(exact.status, PlanStatus::optimal) << c.label();
    for (const double limit : {0.02, 0.05, 0.1, 0.2})
      for (const double late_gap : {0.0005, 0.001, 0.003}) {
        SCOPED_TRACE(c.label() + " spare " + std::to_string(c.spare()) + ", limit " + std::to_string(limit) +
                     " s, late gap " + std::to_string(late_gap));
        BnbPlanner bnb({.late_gap = late_gap, .late_descent_share = 0});
        PlanRequest cut_short = req;
        cut_short.time_limit_s = limit;
        const PlanResult r = bnb.solve(cut_short);
        test::expect_valid_plan(cut_short, r);
        EXPECT_GE(r.bound, exact.objective - 1e-9);
        EXPECT_LE(r.objective, exact.objective + 1e-9);
        cut += r.status == PlanStatus::time_limit;
        if (bnb.late_gap_proven()) {
          ++proven;
          EXPECT_LE(r.bound - r.objective, late_gap * r.bound + 1e-9);
        }
      }
  }
  RecordProperty("cut_short", cut);
  RecordProperty("late_gap_proven", proven);
  EXPECT_GT(proven, 0);
}

TEST(Bnb, TheLateDescentLowersTheBoundItStartsFromAndKeepsItAdmissible) {
  // Hard first steps cut short at their limit, on 1 and 2 threads: a step not proven by 3/4 of
  // its limit goes on with the descent there (Settings::late_descent_share). Every bound is at
  // least the optimum (of a planner with no limit) and every J at most it; the root's bound after
  // the late descent is at most the one before, at least the optimum, and at least the step's
  // bound; with a share of 0 it never runs. The limits put some steps' last quarter after their
  // first descent, and the late descent lowers some of their bounds.
  int ran = 0, lowered = 0;
  for (const RuntimeCase c :
       {RuntimeCase::with_spare(10, 24), RuntimeCase::with_spare(10, 26), RuntimeCase::with_spare(20, 36)}) {
    const SolvedStep solved(c);
    const PlanRequest& req = solved.request;
    const PlanResult& exact = solved.exact;
    ASSERT_EQ(exact.status, PlanStatus::optimal) << c.label();
    for (const double limit : {0.02, 0.05, 0.1, 0.2})
      for (const int threads : {1, 2})
        for (const double share : {0.0, 0.125, 0.25}) {
          SCOPED_TRACE(c.label() + " spare " + std::to_string(c.spare()) + ", limit " + std::to_string(limit) + " s, " +
                       std::to_string(threads) + " threads, share " + std::to_string(share));
          BnbPlanner bnb({.late_descent_share = share});
          PlanRequest cut_short = req;
          cut_short.time_limit_s = limit;
          cut_short.threads = threads;
          const PlanResult r = bnb.solve(cut_short);
          test::expect_valid_plan(cut_short, r);
          EXPECT_GE(r.bound, exact.objective - 1e-9);
          EXPECT_LE(r.objective, exact.objective + 1e-9);
          const BnbPlanner::LateDescent& late = bnb.late_descent();
          if (share == 0) {
            EXPECT_EQ(late.rounds, 0);
          }
          if (late.rounds == 0) continue;
          ++ran;
          EXPECT_LE(late.after, late.before + 1e-9);
          EXPECT_GE(late.after, exact.objective - 1e-9);
          EXPECT_LE(r.bound, late.after + 1e-9);  // the step's bound is the lowered one, or lower
          lowered += late.after < late.before - 1e-9;
        }
  }
  RecordProperty("late_descents", ran);
  RecordProperty("late_descents_lowered", lowered);
  EXPECT_GT(lowered, 0);
}

TEST(Bnb, AWarmStartIsKeptWithNoNodesAtAll) {
  // The optimum as warm start and a node limit of 0: it is returned, unproven. (Warm starts that
  // keep the optimum: the contract suite, for every backend.)
  std::mt19937 rng(21);
  BnbPlanner bnb;
  BruteForcePlanner brute;
  for (int i = 0; i < 30; ++i) {
    const Built b = build(rng, 4, 4, 4);
    const PlanResult want = brute.solve(b.request(b.dag.source()));
    PlanRequest req = b.request(b.dag.source(), 60, 0);
    req.warm_start = want.path;
    const PlanResult kept = bnb.solve(req);
    EXPECT_NEAR(kept.objective, want.objective, 1e-9);
    EXPECT_EQ(kept.status, PlanStatus::node_limit);
  }
}

TEST(BnbSeenTable, KeysAreExactAndGenerationsForget) {
  // Colliding hashes with different sets or cells must not count as finished.
  BnbSeenTable table;
  table.reset(130);  // three words per set
  std::vector<std::uint64_t> a(table.words(), 0), b(table.words(), 0);
  a[2] = 1;
  b[2] = 2;
  table.insert(42, 7, a.data(), 5);
  EXPECT_TRUE(table.finished(42, 7, a.data(), 5));
  EXPECT_TRUE(table.finished(42, 7, a.data(), 3));
  EXPECT_FALSE(table.finished(42, 7, a.data(), 6));  // more energy: not dominated
  EXPECT_FALSE(table.finished(42, 7, b.data(), 5));  // same key, another set
  EXPECT_FALSE(table.finished(42, 8, a.data(), 5));  // same key, another cell
  table.insert(42, 7, a.data(), 2);                  // a weaker entry does not replace it
  EXPECT_TRUE(table.finished(42, 7, a.data(), 5));
  // Growing keeps the entries.
  for (std::uint64_t k = 1000; k < 5000; ++k) table.insert(k * 0x9e3779b97f4a7c15ull, 1, b.data(), 1);
  EXPECT_TRUE(table.finished(1000 * 0x9e3779b97f4a7c15ull, 1, b.data(), 1));
  table.next_generation();
  EXPECT_FALSE(table.finished(1000 * 0x9e3779b97f4a7c15ull, 1, b.data(), 1));
  EXPECT_FALSE(table.finished(42, 7, a.data(), 5));
}

TEST(Bnb, EqualsBruteForceWithMoreSpareEnergy) {
  // Larger spare energy: several aspiration passes and many repeated states.
  BruteForcePlanner brute;
  expect_agreement(brute, 17, 40, [](std::mt19937& rng, int) {
    Built b = build(rng, 4, 4, 8);
    const ProductNode source = b.dag.source();
    return std::pair{std::move(b), source};
  });
}

// The Lagrangian bound (bnb_bound.h): a plan's coverage is at most the root's + the unreached
// levels' shares nu + the sum over its moves of their credits less nu, for any nu in [0, Delta].
TEST(BnbBound, CreditsOfAStraightCorridorAddUpToItsCoverage) {
  // 1x6 corridor, R = 1, D = 2, lambda = 0.5, energy 5: the only plan walks 0..5 and sees every
  // cell at distance 0 (J = 6). The root sees 1 + 0.5 + 0.25; the first four moves credit
  // Delta = 0.5, 0.25, 0.25 of the cells 1, 2, 3 ahead (1.0 each, the last two lose the cells
  // beyond the end: 0.75, 0.5). With nu = 0 off the root's levels the bound is exact.
  Grid grid(1, 6);
  const ProductDag dag = ProductDag::build(grid, 0, 5, 5);
  const std::vector<double> R(6, 1.0);
  const PlanRequest request{&grid, &dag, dag.source(), R, 2, 0.5, 10, INT64_MAX, {}};
  BnbPlanner::Tables t;
  bnb_bound::build(request, t);
  EXPECT_NEAR(bnb_bound::root_bound(request, t), 1.0 + 1.0 + 1.0 + 0.75 + 0.5, 1e-12);
  const PlanResult r = BnbPlanner({.warmup_nodes = 0, .warmup_per_edge = 0}).solve(request);
  EXPECT_NEAR(r.objective, 6.0, 1e-12);
  EXPECT_NEAR(r.bound, 6.0, 1e-12);
}

// Random multipliers and random plans of the DAG: the credits of every plan (at memory 2, and
// at memory 4 after lengthen_memory) plus the unreached levels' shares bound its coverage.
void expect_any_multipliers_bound_every_plan(bool long_memory) {
  std::mt19937 rng(29);
  std::uniform_real_distribution<double> unit(0, 1);
  int walks = 0;
  for (int i = 0; i < 60; ++i) {
    SCOPED_TRACE("instance " + std::to_string(i));
    const Built b = build(rng, 3 + i % 4, 3 + (i / 4) % 4, 10);
    const PlanRequest request = b.request(b.dag.source());
    BnbPlanner::Tables t;
    bnb_bound::build(request, t);
    for (double& nu : t.nu) nu = 0;
    for (std::size_t k = 0; k < t.nu.size(); ++k) t.nu[k] = (i % 3 == 0 ? 0.0 : unit(rng)) * t.delta[k];
    bnb_bound::rebuild(request, t);
    if (long_memory) {
      ASSERT_TRUE(bnb_bound::lengthen_memory(request, t, 1e6));
    }
    ASSERT_EQ(t.slots, long_memory ? 85 : 5);
    const Coverage coverage(b.t.grid, b.t.rewards, b.t.D, b.t.lambda);
    const CellId root = b.dag.cell(b.dag.source());
    const double J0 = coverage.objective(std::vector<CellId>{root});
    const double to_go = t.to_go[static_cast<std::size_t>(b.dag.source()) * t.slots + bnb_bound::kNoSlot];
    const double shares = bnb_bound::root_bound(request, t) - to_go;
    EXPECT_GE(shares, -1e-12);
    for (int w = 0; w < 50; ++w) {  // random plans of the DAG
      std::vector<CellId> cells{root};
      ProductNode v = b.dag.source();
      int slot = bnb_bound::kNoSlot;
      double credits = 0;
      while (!b.dag.is_goal(v)) {
        const auto succ = b.dag.successors(v);
        ASSERT_FALSE(succ.empty());
        const ProductNode next = succ[std::uniform_int_distribution<std::size_t>(0, succ.size() - 1)(rng)];
        const int m = bnb_bound::move_direction(b.dag.cell(v), b.dag.cell(next), b.t.grid.cols());
        credits += t.move_gain[(static_cast<std::size_t>(b.dag.cell(next)) * 4 + m) * t.slots + slot];
        v = next, slot = bnb_bound::next_slot(t.slots, m, slot);
        cells.push_back(b.dag.cell(v));
      }
      EXPECT_LE(coverage.objective(cells), J0 + shares + credits + 1e-9);
      EXPECT_LE(credits, to_go + 1e-9);  // the DP's value is the best sum of credits
      ++walks;
    }
  }
  EXPECT_EQ(walks, 3000);
}

TEST(BnbBound, AnyMultipliersBoundEveryPlan) {
  expect_any_multipliers_bound_every_plan(false);
}
TEST(BnbBound, AnyMultipliersBoundEveryPlanWithAMemoryOfFour) {
  expect_any_multipliers_bound_every_plan(true);
}

// A 12x12 world whose cells are worth 0.01 but for `high` of them, at random, each worth more
// than 1.5x that (0.5 + 0.01 i, all different); start and goal in the first row, 5 moves apart.
struct ManyHighCells {
  Built world;
  std::vector<CellId> high;  // by reward, the largest first
  ManyHighCells(std::mt19937& rng, int count, int spare, int D) {
    test::TinyInstance& t = world.t;
    t.grid = Grid(12, 12);
    t.start = 0, t.goal = 5;
    t.energy = 5 + spare;
    t.D = D;
    t.rewards.assign(144, 0.01);
    std::vector<CellId> cells(144);
    for (CellId c = 0; c < 144; ++c) cells[c] = c;
    std::shuffle(cells.begin(), cells.end(), rng);
    high.assign(cells.begin(), cells.begin() + count);
    for (int i = 0; i < count; ++i) t.rewards[high[i]] = 0.5 + 0.01 * (count - i);
    world.dag = ProductDag::build(t.grid, t.start, t.goal, t.energy);
  }
  PlanRequest request(double time_limit = 60, std::int64_t node_limit = INT64_MAX) const {
    return world.request(world.dag.source(), time_limit, node_limit);
  }
};

TEST(BnbBound, TheHighCellsAreEveryRewardWellAboveTheCommonOneUpToTheirMaximum) {
  std::mt19937 rng(23);
  for (const int count : {60, 140}) {
    for (const std::size_t max_high : {std::size_t{0}, std::size_t{48}, std::size_t{128}}) {
      SCOPED_TRACE(std::to_string(count) + " high-reward cells, at most " + std::to_string(max_high));
      const ManyHighCells w(rng, count, 4, 2);
      BnbPlanner::Tables t;
      t.max_high = max_high;
      ASSERT_TRUE(bnb_bound::build(w.request(), t));
      const std::size_t kept = std::min<std::size_t>(count, max_high);
      ASSERT_EQ(t.high_cells.size(), kept);
      // the largest rewards: exactly the first `kept` of w.high
      std::vector<CellId> got(t.high_cells.begin(), t.high_cells.end()), want(w.high.begin(), w.high.begin() + kept);
      std::sort(got.begin(), got.end());
      std::sort(want.begin(), want.end());
      EXPECT_EQ(got, want);
      for (CellId c = 0; c < 144; ++c)
        EXPECT_EQ(t.high_index[c] >= 0, std::binary_search(want.begin(), want.end(), c)) << "cell " << c;
    }
  }
}

TEST(Bnb, WithManyHighCellsItsOptimaAndStoppedBoundsAreBruteForces) {
  // More high-reward cells than the 48 of earlier versions: each maximum, the Lagrangian stage
  // from the start (where the high cells' multipliers and reach matter most), 1 and 2 threads.
  std::mt19937 rng(29);
  BruteForcePlanner brute;
  int stopped = 0;
  for (int i = 0; i < 24; ++i) {
    SCOPED_TRACE("instance " + std::to_string(i));
    const ManyHighCells w(rng, 60 + i % 3 * 30, 2 + i % 3, 1 + i % 2);
    const double best = brute.solve(w.request()).objective;
    for (const int max_high : {48, 128}) {
      BnbPlanner bnb({.warmup_nodes = 0, .warmup_per_edge = 0, .max_high_cells = max_high});
      for (const int threads : {1, 2}) {
        SCOPED_TRACE("at most " + std::to_string(max_high) + " high cells, " + std::to_string(threads) + " threads");
        PlanRequest request = w.request();
        request.threads = threads;
        const PlanResult r = bnb.solve(request);
        test::expect_valid_plan(request, r);
        EXPECT_EQ(r.status, PlanStatus::optimal);
        EXPECT_NEAR(r.objective, best, 1e-6);
        PlanRequest limited = w.request(60, 1 + i % 5);
        limited.threads = threads;
        const PlanResult s = bnb.solve(limited);
        test::expect_valid_plan(limited, s);
        EXPECT_GE(s.bound, best - 1e-9);
        EXPECT_LE(s.objective, best + 1e-9);
        stopped += s.status == PlanStatus::node_limit;
      }
    }
  }
  EXPECT_GT(stopped, 40);
}

TEST(BnbBound, AMemoryFourDescentOnLentTablesIsTheOneInPlace) {
  // The descent beside the beams (lend_descent, then lengthen_memory and tighten on the lent
  // tables, then take_descent) ends with the multipliers, bound and DP table of the same descent
  // on the step's own tables, on two steps of one planner's tables (the second reuses the buffers
  // the first gave back); while it runs, the step's memory-2 tables stay as they were.
  const auto step = first_step(RuntimeCase::with_spare(8, 16));
  const PlanRequest request = step->request(600);
  BnbPlanner::Tables in_place, kept, lent;
  kept.threads = lent.threads = in_place.threads = 1;
  const auto descend = [&](BnbPlanner::Tables& t) {
    ASSERT_TRUE(bnb_bound::lengthen_memory(request, t, 1e6));
    bnb_bound::tighten(
        request, t, 0.0, 20, std::chrono::steady_clock::time_point::max(),
        [](std::span<const ProductNode>) { return 0.0; }, {}, 1.0);
  };
  bnb_bound::build(request, in_place);
  descend(in_place);
  const std::size_t source = static_cast<std::size_t>(request.source) * 85;
  for (int round = 0; round < 2; ++round) {
    SCOPED_TRACE("step " + std::to_string(round));
    bnb_bound::build(request, kept);
    const std::vector<double> nu2 = kept.nu;
    const double bound2 = bnb_bound::root_bound(request, kept);
    bnb_bound::lend_descent(request, kept, lent);
    EXPECT_TRUE(kept.credit_lists[1].level.empty());  // (lent)
    descend(lent);
    EXPECT_EQ(kept.slots, 5);
    EXPECT_EQ(kept.nu, nu2);
    EXPECT_EQ(bnb_bound::root_bound(request, kept), bound2);
    bnb_bound::take_descent(kept, lent, true);
    EXPECT_EQ(kept.slots, 85);
    EXPECT_EQ(kept.nu, in_place.nu);
    EXPECT_EQ(bnb_bound::root_bound(request, kept), bnb_bound::root_bound(request, in_place));
    EXPECT_LT(bnb_bound::root_bound(request, kept), bound2);
    EXPECT_EQ(kept.credit_lists[1].level, in_place.credit_lists[1].level);
    for (int s = 0; s < 85; ++s) ASSERT_EQ(kept.to_go[source + s], in_place.to_go[source + s]) << "slot " << s;
    EXPECT_EQ(kept.move_gain.size(), in_place.move_gain.size());
  }
  // A descent that did not lengthen (not taken) leaves the step at memory 2, its lists back.
  bnb_bound::build(request, kept);
  const double bound2 = bnb_bound::root_bound(request, kept);
  bnb_bound::lend_descent(request, kept, lent);
  bnb_bound::take_descent(kept, lent, false);
  EXPECT_EQ(kept.slots, 5);
  EXPECT_EQ(bnb_bound::root_bound(request, kept), bound2);
  EXPECT_EQ(kept.credit_lists[1].level, in_place.credit_lists[1].level);
}

TEST(BnbBound, SlotsOfAMemoryOfFourNameTheLastThreeMoves) {
  // From the root: S (2), S, E (1): the slot holds E + 4 S + 16 S = 41 after the 21 slots of
  // fewer moves; a fourth move N (0) drops the oldest S: N + 4 E + 16 S = 36.
  int slot = bnb_bound::kNoSlot;
  for (const int m : {2, 2, 1}) slot = bnb_bound::next_slot(85, m, slot);
  EXPECT_EQ(slot, 21 + 41);
  EXPECT_EQ(bnb_bound::slot_moves(slot), 3);
  EXPECT_EQ(bnb_bound::next_slot(85, 0, slot), 21 + 36);
  EXPECT_EQ(bnb_bound::next_slot(85, 3, bnb_bound::kNoSlot), 3);
  EXPECT_EQ(bnb_bound::next_slot(85, 3, 1), 5 + (3 + 4 * 1));  // W after E, after the 5 slots of fewer moves
  EXPECT_EQ(bnb_bound::next_slot(5, 3, 1), 3);                 // memory 2: the last move only
}

TEST(BnbBound, AMemoryOfFourCreditsNoLevelThePathHadFourMovesBefore) {
  // 5x5, D = 3. The path r (1,1) -S-> q (2,1) -S-> p (3,1) -E-> y (3,2) -N-> z (2,2). Seen from
  // z, cell (0,3) is at distance 3, as it was from r: memory 2 (y at 4, p at 5) credits its
  // level 3, memory 4 does not. Cell (2,3) is at 1 from z and at 2, 3, 2, 3 from y, p, q, r:
  // both credit its level 1.
  test::TinyInstance inst;
  inst.grid = Grid(5, 5);
  inst.start = inst.grid.id(1, 1);
  inst.goal = inst.grid.id(4, 4);
  inst.energy = 20;
  inst.D = 3;
  inst.rewards.assign(25, 1.0);
  const Built b{inst, ProductDag::build(inst.grid, inst.start, inst.goal, inst.energy)};
  const PlanRequest request = b.request(b.dag.source());
  BnbPlanner::Tables t;
  bnb_bound::build(request, t);
  ASSERT_TRUE(bnb_bound::lengthen_memory(request, t, 1e6));
  const auto credited = [&](int memory, int slot, CellId c, int d) {
    const auto& lists = t.credit_lists[memory == 2 ? 0 : 1];
    const std::size_t move = (static_cast<std::size_t>(inst.grid.id(2, 2)) * 4 + 0) * (memory == 2 ? 5 : 85) + slot;
    const auto level = static_cast<std::int32_t>(c * (inst.D + 1) + d);
    return std::count(lists.level.begin() + lists.first[move], lists.level.begin() + lists.first[move + 1], level);
  };
  const int slot4 = 21 + (1 + 4 * 2 + 16 * 2);  // into y: E, into p: S, into q: S
  EXPECT_EQ(credited(2, 1, inst.grid.id(0, 3), 3), 1);
  EXPECT_EQ(credited(4, slot4, inst.grid.id(0, 3), 3), 0);
  EXPECT_EQ(credited(2, 1, inst.grid.id(2, 3), 1), 1);
  EXPECT_EQ(credited(4, slot4, inst.grid.id(2, 3), 1), 1);
  EXPECT_EQ(credited(2, 1, inst.grid.id(2, 1), 1), 0);  // q: at 1 from z, at 1 from p already
}

// The credit lists (built from offsets per move and slot since 0.4.7) against their definition,
// cell by cell in row-major order: a move (z, m, s) whose cells are free credits each free cell
// c within D of z, at its distance d, that is farther than d from every cell the move remembers
// (the cell it leaves, then the earlier ones its slot names). 60 random grids with blocked
// cells, D = 1-4, memories 2 and 4.
TEST(BnbBound, TheCreditListsAreTheirDefinition) {
  std::mt19937 rng(515);
  std::int64_t credits = 0;
  for (int trial = 0; trial < 60; ++trial) {
    test::BuiltInstance b = test::random_built(rng, 3 + trial % 6, 4 + trial % 5, 6);
    b.t.D = 1 + trial % 4;
    const PlanRequest request = b.request(b.dag.source());
    BnbPlanner::Tables t;
    bnb_bound::build(request, t);
    ASSERT_TRUE(bnb_bound::lengthen_memory(request, t, 1e6));
    const Grid& grid = b.t.grid;
    const int D = b.t.D;
    for (const int memory : {2, 4}) {
      const auto& lists = t.credit_lists[memory == 2 ? 0 : 1];
      const int slots = bnb_bound::slot_count(memory);
      ASSERT_EQ(lists.first.size(), static_cast<std::size_t>(grid.size()) * 4 * slots + 1);
      for (CellId z = 0; z < grid.size(); ++z)
        for (int m = 0; m < 4; ++m)
          for (int s = 0; s < slots; ++s) {
            // the remembered cells: y = z less the move, then back along the slot's moves
            std::vector<Cell> back{
                {grid.cell(z).row - bnb_bound::kRowStep[m], grid.cell(z).col - bnb_bound::kColStep[m]}};
            for (int i = 0, code = bnb_bound::slot_code(s); i < bnb_bound::slot_moves(s); ++i, code /= 4)
              back.push_back(
                  {back.back().row - bnb_bound::kRowStep[code % 4], back.back().col - bnb_bound::kColStep[code % 4]});
            const bool exists = grid.free(z) && std::all_of(back.begin(), back.end(), [&](Cell y) {
                                  return grid.inside(y.row, y.col) && grid.free(grid.id(y.row, y.col));
                                });
            std::vector<std::int32_t> expected;
            for (CellId c = 0; c < grid.size() && exists; ++c) {
              const auto dist = [&](Cell a) {
                return std::abs(grid.cell(c).row - a.row) + std::abs(grid.cell(c).col - a.col);
              };
              const int d = dist(grid.cell(z));
              if (grid.free(c) && d <= D && std::all_of(back.begin(), back.end(), [&](Cell y) { return dist(y) > d; }))
                expected.push_back(static_cast<std::int32_t>(c * (D + 1) + d));
            }
            const std::size_t move = (static_cast<std::size_t>(z) * 4 + m) * slots + s;
            const std::vector<std::int32_t> built(lists.level.begin() + lists.first[move],
                                                  lists.level.begin() + lists.first[move + 1]);
            ASSERT_EQ(built, expected) << "trial " << trial << ", memory " << memory << ", move " << move;
            credits += static_cast<std::int64_t>(expected.size());
          }
    }
  }
  EXPECT_GT(credits, 10000);
}

TEST(BnbBound, MemoryFourCreditsBuiltOnAThreadOfTheirOwnAreThoseBuiltInLine) {
  const auto step = first_step(RuntimeCase::with_spare(6, 10));
  PlanRequest request = step->request(600);
  BnbPlanner::Tables inline_tables, early;
  bnb_bound::build(request, inline_tables);
  ASSERT_TRUE(bnb_bound::lengthen_memory(request, inline_tables, 1e6));
  early.threads = 2;
  bnb_bound::build(request, early);
  const std::size_t to_go_size = static_cast<std::size_t>(request.dag->node_count()) * bnb_bound::slot_count(4);
  {
    std::jthread lists = bnb_bound::prepare_long_memory(request, early, 1e6);
    ASSERT_TRUE(lists.joinable());
    lists.join();
  }
  EXPECT_EQ(early.credit_lists[1].first, inline_tables.credit_lists[1].first);
  EXPECT_EQ(early.credit_lists[1].level, inline_tables.credit_lists[1].level);
  // The DP and move gain tables of memory 4 made ready too, and taken by lengthen_memory.
  EXPECT_EQ(early.long_to_go_size, to_go_size);
  EXPECT_EQ(early.long_move_gain.size(), inline_tables.move_gain.size());
  EXPECT_FALSE(bnb_bound::prepare_long_memory(request, early, 1e6).joinable());  // kept: nothing to build
  ASSERT_TRUE(bnb_bound::lengthen_memory(request, early, 1e6));
  EXPECT_EQ(early.to_go_size, to_go_size);
  EXPECT_LT(early.long_to_go_size, to_go_size);  // memory 2's table, given back
  EXPECT_EQ(bnb_bound::root_bound(request, early), bnb_bound::root_bound(request, inline_tables));
  early.threads = 1;
  early.credit_lists[1] = {};
  EXPECT_FALSE(bnb_bound::prepare_long_memory(request, early, 1e6).joinable());  // one thread: in line
  early.threads = 2;
  EXPECT_FALSE(bnb_bound::prepare_long_memory(request, early, 1e-6).joinable());  // too large
}

// A stop request (the thread's destructor, when the step ends before it needs the lists) leaves
// the lists complete or unbuilt, never in part: memory 4 then bounds as when built in line.
TEST(BnbBound, MemoryFourCreditsStoppedEarlyAreCompleteOrUnbuilt) {
  const auto step = first_step(RuntimeCase::with_spare(8, 12));
  PlanRequest request = step->request(600);
  BnbPlanner::Tables inline_tables;
  bnb_bound::build(request, inline_tables);
  ASSERT_TRUE(bnb_bound::lengthen_memory(request, inline_tables, 1e6));
  int unbuilt = 0;
  for (int run = 0; run < 8; ++run) {
    BnbPlanner::Tables early;
    early.threads = 2;
    bnb_bound::build(request, early);
    {
      std::jthread lists = bnb_bound::prepare_long_memory(request, early, 1e6);
      ASSERT_TRUE(lists.joinable());
      if (run == 0)
        lists.join();  // to the end
      else
        lists.request_stop();
    }
    const auto& lists = early.credit_lists[1];
    if (lists.built_for.empty()) {
      ++unbuilt;
      EXPECT_TRUE(lists.first.empty());
      EXPECT_TRUE(lists.level.empty());
    } else {
      EXPECT_EQ(lists.first, inline_tables.credit_lists[1].first);
      EXPECT_EQ(lists.level, inline_tables.credit_lists[1].level);
    }
    ASSERT_TRUE(bnb_bound::lengthen_memory(request, early, 1e6));
    EXPECT_EQ(bnb_bound::root_bound(request, early), bnb_bound::root_bound(request, inline_tables));
  }
  EXPECT_LT(unbuilt, 8);  // run 0
  EXPECT_GT(unbuilt, 0);  // a stop before the first cell ends it at once
}

TEST(HugePages, LargeBlocksAreAlignedToAHugePageAndEveryBlockIsUsable) {
  for (const std::size_t bytes : {std::size_t{0}, std::size_t{24}, kHugePageMin - 8, kHugePageMin, 5 * kHugePage + 3}) {
    auto* p = static_cast<unsigned char*>(allocate_pages(bytes));
    ASSERT_NE(p, nullptr);
    if (bytes >= kHugePageMin) {
      EXPECT_EQ(reinterpret_cast<std::uintptr_t>(p) % kHugePage, 0u) << bytes;
    }
    for (std::size_t i = 0; i < bytes; i += 4096) p[i] = static_cast<unsigned char>(i);
    if (bytes > 0) p[bytes - 1] = 7;
    release_pages(p);
  }
  std::vector<double, HugePageAllocator<double>> v(kHugePage / sizeof(double), 1.5);
  EXPECT_EQ(v.back(), 1.5);
}

TEST(BnbBound, AMemoryOfFourBoundsNoHigherAndStaysAboveTheOptimum) {
  std::mt19937 rng(37);
  std::uniform_real_distribution<double> unit(0, 1);
  BruteForcePlanner brute;
  int lower = 0;
  for (int i = 0; i < 60; ++i) {
    SCOPED_TRACE("instance " + std::to_string(i));
    const Built b = build(rng, 3 + i % 3, 4, 10);
    const PlanRequest request = b.request(b.dag.source());
    BnbPlanner::Tables t;
    bnb_bound::build(request, t);
    for (std::size_t k = 0; k < t.nu.size(); ++k)
      if (t.nu[k] < t.delta[k]) t.nu[k] = (i % 2 == 0 ? 0.0 : unit(rng)) * t.delta[k];
    bnb_bound::rebuild(request, t);
    const double two = bnb_bound::root_bound(request, t);
    ASSERT_TRUE(bnb_bound::lengthen_memory(request, t, 1e6));
    const double four = bnb_bound::root_bound(request, t);
    const Coverage coverage(b.t.grid, b.t.rewards, b.t.D, b.t.lambda);
    const double J0 = coverage.objective(std::vector<CellId>{b.dag.cell(b.dag.source())});
    EXPECT_LE(four, two + 1e-12);
    EXPECT_GE(J0 + four, brute.solve(request).objective - 1e-9);
    if (four < two - 1e-9) ++lower;
  }
  EXPECT_GT(lower, 5);  // the longer memory does tighten the bound
}

TEST(BnbBound, TighteningLowersTheRootBoundAndKeepsItAboveTheOptimum) {
  // With the plain subgradient and with deflected directions (Settings::descent_deflection).
  std::mt19937 rng(31);
  BruteForcePlanner brute;
  int lowered[3] = {}, deflected = 0;
  for (int i = 0; i < 40; ++i) {
    SCOPED_TRACE("instance " + std::to_string(i));
    const Built b = build(rng, 4, 4, 8);
    const PlanRequest request = b.request(b.dag.source());
    const PlanResult best = brute.solve(request);
    const Coverage coverage(b.t.grid, b.t.rewards, b.t.D, b.t.lambda);
    const double J0 = coverage.objective(std::vector<CellId>{b.dag.cell(b.dag.source())});
    double plain = 0;
    for (int k = 0; k < 3; ++k) {
      const double deflection = 0.5 * k;
      SCOPED_TRACE("deflection " + std::to_string(deflection));
      BnbPlanner::Tables t;
      t.deflection = deflection;
      bnb_bound::build(request, t);
      const double before = bnb_bound::root_bound(request, t);
      int plans = 0;
      const double after = bnb_bound::tighten(
          request, t, 0.0, 50, std::chrono::steady_clock::time_point::max(), [&](std::span<const ProductNode> plan) {
            // every DP plan is a plan of the DAG, no better than the optimum
            test::expect_plan_of_dag(b.dag, b.dag.source(), plan);
            EXPECT_LE(coverage.objective(path_cells(b.dag, plan)), best.objective + 1e-9);
            ++plans;
            return 0.0;
          });
      EXPECT_GT(plans, 0);
      EXPECT_LE(after, before + 1e-12);
      EXPECT_NEAR(after, bnb_bound::root_bound(request, t), 1e-9);  // the tables hold the best multipliers
      EXPECT_GE(J0 + after, best.objective - 1e-9);
      if (after < before - 1e-6) ++lowered[k];
      if (k == 0) plain = after;
      if (k > 0 && std::abs(after - plain) > 1e-9) ++deflected;
    }
  }
  for (const int n : lowered) EXPECT_GT(n, 10);
  EXPECT_GT(deflected, 0);  // the deflection changes where the descent goes (2 of 40 here)
}

TEST(BnbBound, ADeflectedDescentGoesElsewhereAndStaysAboveTheOptimum) {
  // The 10x10 spare-22 first step: 30 solves of the descent with deflections 0, 0.5 and 1 end at
  // three different bounds, each at least the optimum that bnb proves.
  const auto step = first_step(RuntimeCase::with_spare(10, 22));
  const PlanRequest request = step->request(60);
  BnbPlanner bnb;
  const PlanResult best = bnb.solve(request);
  ASSERT_TRUE(best.proven_optimal());
  const Coverage coverage(*request.grid, request.rewards, request.D, request.lambda);
  const double J0 = coverage.objective(std::vector<CellId>{request.dag->cell(request.source)});
  std::vector<double> bounds;
  for (const double deflection : {0.0, 0.5, 1.0}) {
    SCOPED_TRACE("deflection " + std::to_string(deflection));
    BnbPlanner::Tables t;
    t.deflection = deflection;
    ASSERT_TRUE(bnb_bound::build(request, t));
    const double before = bnb_bound::root_bound(request, t);
    const double after = bnb_bound::tighten(request, t, 0.0, 30, std::chrono::steady_clock::time_point::max(),
                                            [](std::span<const ProductNode>) { return 0.0; });
    EXPECT_LT(after, before);
    EXPECT_GE(J0 + after, best.objective - 1e-9);
    for (const double other : bounds) EXPECT_GT(std::abs(after - other), 1e-9);
    bounds.push_back(after);
  }
}

TEST(Bnb, AStepWithoutAWarmStartDescendsWithTheFirstStepsDeflection) {
  // The 10x10 spare-24 first step on one thread, whose search reaches the descent: without a
  // warm start the descent's deflection is first_step_deflection, with one descent_deflection
  // (a negative one is 0). Every pair of settings proves the same optimum.
  const auto step = first_step(RuntimeCase::with_spare(10, 24));
  PlanRequest request = step->request(60);
  request.threads = 1;
  // A warm start that is not the optimum (a least-energy path), so that the search still runs.
  const std::vector<ProductNode> warm = least_energy_path(*request.dag, request.source);
  std::optional<double> optimum;
  for (const auto& [first, later] : std::vector<std::pair<double, double>>{{1, 0}, {0, 0.7}, {-1, 0.5}, {0.5, -2}}) {
    for (const bool warmed : {false, true}) {
      SCOPED_TRACE("first step " + std::to_string(first) + ", later " + std::to_string(later) +
                   (warmed ? ", warm start" : ", no warm start"));
      BnbPlanner bnb({.descent_deflection = later, .first_step_deflection = first});
      PlanRequest r = request;
      if (warmed) r.warm_start = warm;
      const PlanResult result = bnb.solve(r);
      EXPECT_EQ(bnb.last_deflection(), std::max(0.0, warmed ? later : first));
      ASSERT_TRUE(result.proven_optimal());
      if (!optimum) optimum = result.objective;
      EXPECT_NEAR(result.objective, *optimum, 1e-9);
    }
  }
}

TEST(BnbBound, TheDescentsFloatTablesLieAboveTheSearchsAndCloseToThem) {
  // Random multipliers at memory 2 and 4: every trial gain and every trial DP value (floats
  // rounded upward) is at least the search's double for the same multipliers, within a few
  // float steps of it, and so is the root bound.
  std::mt19937 rng(41);
  std::uniform_real_distribution<double> unit(0, 1);
  for (int i = 0; i < 40; ++i) {
    SCOPED_TRACE("instance " + std::to_string(i));
    const Built b = build(rng, 3 + i % 4, 3 + (i / 4) % 4, 10);
    const PlanRequest request = b.request(b.dag.source());
    BnbPlanner::Tables t;
    bnb_bound::build(request, t);
    if (i % 2 == 1) {
      ASSERT_TRUE(bnb_bound::lengthen_memory(request, t, 1e6));
    }
    for (std::size_t k = 0; k < t.nu.size(); ++k)
      if (t.nu[k] < t.delta[k]) t.nu[k] = (i % 3 == 0 ? 0.0 : unit(rng)) * t.delta[k];
    bnb_bound::rebuild(request, t);
    const double exact = bnb_bound::root_bound(request, t);
    const double trial = bnb_bound::rebuild_trial(request, t);
    const auto near = [](double above, double value) { return above - value <= 1e-5 * (1 + std::abs(value)); };
    EXPECT_GE(trial, exact);
    EXPECT_TRUE(near(trial, exact)) << trial << " vs " << exact;
    ASSERT_EQ(t.trial_gain.size(), t.move_gain.size());
    for (std::size_t k = 0; k < t.move_gain.size(); ++k) {
      ASSERT_GE(static_cast<double>(t.trial_gain[k]), t.move_gain[k]) << "gain " << k;
      ASSERT_TRUE(near(t.trial_gain[k], t.move_gain[k])) << "gain " << k;
    }
    for (std::size_t k = static_cast<std::size_t>(b.dag.source()) * t.slots;
         k < static_cast<std::size_t>(b.dag.node_count()) * t.slots; ++k) {
      const double value = t.to_go[k], above = t.trial_to_go[k];
      if (std::isinf(value)) {
        ASSERT_EQ(above, value) << "state " << k;  // (no path to a goal node in that slot)
      } else {
        ASSERT_GE(above, value) << "state " << k;
        ASSERT_TRUE(near(above, value)) << "state " << k << ": " << above << " vs " << value;
      }
    }
  }
}

TEST(BnbBound, ADescentOnTheTrialTablesLeavesTheSearchsAtItsBestMultipliers) {
  // The 10x10 first step with 26 spare moves (optimum 21.268085): the memory-4 DP has more than
  // kTrialStates states, so the descent there, towards the optimum, solves in the trial tables.
  // It ends with the search's tables at the multipliers it returns the bound of, below where it
  // began and above the optimum.
  const auto step = first_step({10, 17 + 26});
  PlanRequest request = step->request(600);
  request.threads = 1;
  const PlanResult best = BnbPlanner().solve(request);
  ASSERT_TRUE(best.proven_optimal());
  EXPECT_NEAR(best.objective, 21.268085, 1e-6);
  const Coverage coverage(*request.grid, request.rewards, request.D, request.lambda);
  const double J0 = coverage.objective(std::vector<CellId>{request.dag->cell(request.source)});
  BnbPlanner::Tables t;
  bnb_bound::build(request, t);
  const auto none = [](std::span<const ProductNode>) { return 0.0; };
  const auto forever = std::chrono::steady_clock::time_point::max();
  bnb_bound::tighten(request, t, best.objective - J0, 100, forever, none);
  ASSERT_TRUE(bnb_bound::lengthen_memory(request, t, 1e6));
  ASSERT_GE(static_cast<std::int64_t>(request.dag->node_count() - request.source) * t.slots, bnb_bound::kTrialStates);
  const double before = bnb_bound::root_bound(request, t);
  const double after = bnb_bound::tighten(request, t, best.objective - J0, 50, forever, none, {}, 1.0);
  EXPECT_EQ(after, bnb_bound::root_bound(request, t));
  bnb_bound::rebuild(request, t);  // the search's tables were those of t.nu
  EXPECT_EQ(bnb_bound::root_bound(request, t), after);
  EXPECT_LT(after, before - 1e-3);
  EXPECT_GE(J0 + after, best.objective - 1e-9);
}

TEST(Bnb, ProvesTheTwentyByTwentyFirstStepWithSpareEnergy30) {
  // The optimum 13.001675 was first proven by the search without the Lagrangian bound
  // (350M nodes, 67 s); the Lagrangian bound lowers the root bound from 13.548 to ~13.07.
  const auto step = first_step({20, 37 + 30});
  const PlanRequest req = step->request(120);
  BnbPlanner::Tables t;
  bnb_bound::build(req, t);
  const Coverage coverage(step->scenario.grid, req.rewards, req.D, req.lambda);
  const double J0 = coverage.objective(std::vector<CellId>{req.dag->cell(req.source)});
  EXPECT_NEAR(J0 + bnb_bound::root_bound(req, t), 13.548, 5e-4);
  const double tightened = J0 + bnb_bound::tighten(req, t, 0.0, 100, std::chrono::steady_clock::time_point::max(),
                                                   [](std::span<const ProductNode>) { return 0.0; });
  EXPECT_LT(tightened, 13.2);
  EXPECT_GE(tightened, 13.001675 - 1e-6);
  const PlanResult r = BnbPlanner().solve(req);
  test::expect_valid_plan(req, r);
  EXPECT_EQ(r.status, PlanStatus::optimal);
  EXPECT_NEAR(r.objective, 13.001675, 1e-6);
}

TEST(Bnb, TheMemoryFourDescentEndsAtItsShareOfTheTimeLimit) {
  // The 10x10 first step with 24 spare moves reaches the memory-4 descent (51 DP solves, well
  // under a second). A quarter of a 600 s limit is never reached: the default share solves as a
  // descent without one does, node for node (on one thread, without the early beams, whose
  // widths depend on the clock), with the plain descent and with a deflected one. A share of 0
  // ends the descent before its first DP: the search then explores another number of nodes and
  // proves the same optimum (with the plain descent the same plan; with the deflected one the
  // same J, which may be another plan of it: the pick among ties reads the bound tables).
  const auto step = first_step({10, 17 + 24});
  PlanRequest request = step->request(600);
  request.threads = 1;
  EXPECT_EQ(BnbPlanner::Settings{}.long_memory_share, 0.25);
  for (const double deflection : {0.0, 1.0}) {
    SCOPED_TRACE("deflection " + std::to_string(deflection));
    const auto solve = [&](double share) {
      return BnbPlanner({.early_beams = false, .long_memory_share = share, .first_step_deflection = deflection})
          .solve(request);
    };
    const PlanResult unlimited = solve(1), quarter = solve(BnbPlanner::Settings{}.long_memory_share), none = solve(0);
    for (const PlanResult* r : {&unlimited, &quarter, &none}) {
      test::expect_valid_plan(request, *r);
      ASSERT_EQ(r->status, PlanStatus::optimal);
    }
    EXPECT_EQ(quarter.nodes_explored, unlimited.nodes_explored);
    EXPECT_EQ(quarter.cells, unlimited.cells);
    EXPECT_NE(none.nodes_explored, unlimited.nodes_explored);
    if (deflection == 0) {
      EXPECT_EQ(none.cells, unlimited.cells);
    }
    EXPECT_NEAR(none.objective, unlimited.objective, 1e-9);
  }
}

TEST(Bnb, ProvesEveryStepOfALargeMissionWhereOnlyAFewCellsAreWorthAnything) {
  // A generated 32x32 mission with E_kappa = 0: unobserved cells are worth 0 and only the few
  // observed cells near the robot count. Every node's bound used to be the same (what is left
  // of them), so nothing was pruned: steps of this mission ran into the 10 s limit after
  // ~500M nodes. Bounded by their reachable capacity, every step is proven within 44k nodes;
  // the limit here is 2M.
  const Scenario scenario = generate_scenario({32, 32, 96, 4}, 2);
  Mission mission(scenario);
  BnbPlanner bnb;
  int steps = 0;
  for (;;) {
    mission.arrive();
    if (mission.at_goal()) break;
    SCOPED_TRACE("step " + std::to_string(steps));
    const auto rewards = mission.rewards();
    PlanRequest req = mission.request(rewards);
    req.node_limit = 2'000'000;
    req.time_limit_s = 600;
    const PlanResult r = bnb.solve(req);
    test::expect_valid_plan(req, r);
    ASSERT_EQ(r.status, PlanStatus::optimal);
    mission.advance(r);
    ++steps;
  }
  EXPECT_EQ(EnergySplit::compute(scenario).E_kappa, 0);
  EXPECT_GT(steps, 60);
}

TEST(Bnb, ProvenPlansDoNotDependOnTheThreadCount) {
  // Staged from the start (multipliers, beam, parallel passes): the optimum and the plan itself
  // are the same for 1, 2 and 4 threads, on random instances and on a 10x10 first step with
  // 20 spare moves.
  std::mt19937 rng(41);
  std::vector<std::pair<Built, ProductNode>> instances;
  for (int i = 0; i < 30; ++i) {
    Built b = build(rng, 5, 5, 8);
    const ProductNode source = b.dag.source();
    instances.emplace_back(std::move(b), source);
  }
  const auto step = first_step({10, 17 + 20});
  std::vector<PlanRequest> requests;
  for (const auto& [b, source] : instances) requests.push_back(b.request(source));
  requests.push_back(step->request(120));
  for (std::size_t i = 0; i < requests.size(); ++i) {
    SCOPED_TRACE("instance " + std::to_string(i));
    PlanResult first;
    for (int threads : {1, 2, 4}) {
      BnbPlanner bnb({.warmup_nodes = 0, .warmup_per_edge = 0});
      PlanRequest req = requests[i];
      req.threads = threads;
      const PlanResult r = bnb.solve(req);
      test::expect_valid_plan(req, r);
      ASSERT_EQ(r.status, PlanStatus::optimal);
      if (threads == 1) {
        first = r;
        continue;
      }
      EXPECT_EQ(r.path, first.path) << threads << " threads";
      EXPECT_EQ(r.objective, first.objective);
    }
  }
}

// The search at memory 2 before the memory-4 descent (Settings::memory2_warmup): on first
// steps that the plain search does not prove but the memory-2 bound does within its nodes, the
// step ends there, before any beam, with the optimum that the full stages find (memory2_warmup
// 0), and with the same plan on 1, 2 and 4 threads (it runs on one).
TEST(Bnb, TheSearchAtMemoryTwoEndsTheStepsItProves) {
  for (const auto& [n, spare] : {std::pair{9, 16}, {10, 12}, {12, 18}}) {
    SCOPED_TRACE(std::to_string(n) + "x" + std::to_string(n) + " spare " + std::to_string(spare));
    const auto step = first_step({n, 2 * n - 3 + spare});
    BnbPlanner staged({.memory2_warmup = 0});
    PlanRequest req = step->request(120);
    req.threads = 1;
    const PlanResult full = staged.solve(req);
    ASSERT_EQ(full.status, PlanStatus::optimal);
    EXPECT_GT(staged.beams_nodes(), 0);
    std::vector<ProductNode> plan;
    for (int threads : {1, 2, 4}) {
      BnbPlanner bnb;
      req.threads = threads;
      const PlanResult r = bnb.solve(req);
      ASSERT_EQ(r.status, PlanStatus::optimal);
      EXPECT_EQ(bnb.beams_nodes(), 0) << threads << " threads";
      EXPECT_NEAR(r.objective, full.objective, 1e-9);
      EXPECT_LT(r.nodes_explored, full.nodes_explored);
      if (threads == 1) plan = r.path;
      EXPECT_EQ(r.path, plan) << threads << " threads";
    }
  }
}

TEST(Bnb, TheBeamDoesNotDependOnTheThreadCount) {
  // The first beam (early beams off: theirs is a time budget) after the Lagrangian stage, its
  // levels' plans split between the threads: the nodes it counts and the best plan it completes
  // are the same for 1, 2 and 4 threads, on first steps of 8x8-12x12 grids with 14-24 spare
  // moves. A width of 3, so that the width decides which plans go on. The same with the first
  // beam at memory 2 too (beam_before_descent: on several threads beside the memory-4 descent,
  // on one before it).
  int completed = 0;
  for (const bool before_descent : {false, true}) {
    for (const auto& [n, spare] : {std::pair{8, 14}, {9, 16}, {10, 18}, {10, 22}, {12, 20}, {12, 24}}) {
      SCOPED_TRACE(std::to_string(n) + "x" + std::to_string(n) + " spare " + std::to_string(spare) +
                   (before_descent ? ", a beam before the descent" : ""));
      const auto step = first_step({n, 2 * n - 3 + spare});
      std::int64_t nodes = 0;
      double best = 0;
      std::vector<ProductNode> plan;
      for (int threads : {1, 2, 4}) {
        BnbPlanner bnb({.warmup_nodes = 0,
                        .warmup_per_edge = 0,
                        .beam_width = 3,
                        .early_beams = false,
                        .beam_before_descent = before_descent});
        PlanRequest req = step->request(120);
        req.threads = threads;
        const PlanResult r = bnb.solve(req);
        ASSERT_EQ(r.status, PlanStatus::optimal);
        EXPECT_GT(bnb.beams_nodes(), 0);
        if (threads == 1) {
          nodes = bnb.beams_nodes();
          best = bnb.beams_best();
          plan = r.path;
          completed += best > -std::numeric_limits<double>::infinity();
        } else {
          EXPECT_EQ(bnb.beams_nodes(), nodes) << threads << " threads";
          EXPECT_EQ(bnb.beams_best(), best) << threads << " threads";
          EXPECT_EQ(r.path, plan) << threads << " threads";  // the proven plan too
        }
      }
    }
  }
  EXPECT_GE(completed, 2);
}

// The wide beam beside the descent (Settings::wide_beam_beside): on 2 and 4 threads, first
// steps whose memory-4 descent runs on a thread of its own (it outlasts the first beam beside it
// on 9x9-10x10 grids with 20-26 spare moves) run a memory-2 beam 4x as wide there, in place of
// the early beams after the descent. The proven plan is the one thread's, with it or without it.
// The beam runs when the descent is still going after the first one: a matter of timing, so the
// test runs in the Release suite only (scripts/sanitize.sh). There it ran on all four steps on
// 2 threads in three runs (and on 1-3 of them on 4 threads, on 2 cores).
TEST(Bnb, TheWideBeamBesideTheDescentKeepsTheProvenPlan) {
  int ran = 0;  // on 2 threads (on 4, the three beam threads and the descent share 2 cores here)
  for (const auto& [n, spare] : {std::pair{9, 20}, {10, 22}, {10, 24}, {10, 26}}) {
    SCOPED_TRACE(std::to_string(n) + "x" + std::to_string(n) + " spare " + std::to_string(spare));
    const auto step = first_step({n, 2 * n - 3 + spare});
    PlanRequest req = step->request(120);
    req.threads = 1;
    BnbPlanner one;
    const PlanResult proven = one.solve(req);
    ASSERT_EQ(proven.status, PlanStatus::optimal);
    EXPECT_FALSE(one.wide_beam_beside_ran());  // (no thread beside the descent)
    for (int threads : {2, 4})
      for (const bool wide : {true, false}) {
        SCOPED_TRACE(std::to_string(threads) + " threads" + (wide ? "" : ", no wide beam"));
        BnbPlanner bnb({.wide_beam_beside = wide});
        req.threads = threads;
        const PlanResult r = bnb.solve(req);
        ASSERT_EQ(r.status, PlanStatus::optimal);
        EXPECT_EQ(r.path, proven.path);
        EXPECT_NEAR(r.objective, proven.objective, 1e-9);
        if (wide) {
          if (threads == 2) ran += bnb.wide_beam_beside_ran();
        } else {
          EXPECT_FALSE(bnb.wide_beam_beside_ran());
        }
      }
  }
  RecordProperty("wide_beam_ran", ran);
  EXPECT_GE(ran, 3);
}

TEST(Bnb, ThreadsShareSubtreesAndKeepTheOptimumAndAnAdmissibleBound) {
  // First steps whose passes take 10^5-10^6 nodes: on 2 and 4 threads the passes hand subtrees
  // to idle threads (work sharing), the proven plan is the one thread's, and with a node limit
  // that stops the search early (subtrees still queued) the bound stays above the optimum.
  std::int64_t shared = 0;
  for (const auto& [n, spare] : {std::pair{10, 24}, {10, 26}, {12, 26}}) {
    SCOPED_TRACE(std::to_string(n) + "x" + std::to_string(n) + " spare " + std::to_string(spare));
    const auto step = first_step({n, 2 * n - 3 + spare});
    BnbPlanner one;
    PlanRequest req = step->request(120);
    req.threads = 1;
    const PlanResult proven = one.solve(req);
    ASSERT_EQ(proven.status, PlanStatus::optimal);
    for (int threads : {2, 4}) {
      SCOPED_TRACE(std::to_string(threads) + " threads");
      BnbPlanner bnb;
      req.threads = threads;
      req.node_limit = std::numeric_limits<std::int64_t>::max();
      const PlanResult r = bnb.solve(req);
      ASSERT_EQ(r.status, PlanStatus::optimal);
      EXPECT_EQ(r.path, proven.path);
      EXPECT_NEAR(r.objective, proven.objective, 1e-9);
      shared += bnb.shared_subtrees();
      // (limits of this count's own search: the early beams' widths follow the clock, so the
      // nodes of a step vary, and much more under a sanitizer's timing)
      for (const std::int64_t limit : {r.nodes_explored / 8, r.nodes_explored / 4}) {
        req.node_limit = limit;
        const PlanResult stopped = bnb.solve(req);
        EXPECT_EQ(stopped.status, PlanStatus::node_limit) << limit;
        EXPECT_GE(stopped.bound, proven.objective - 1e-9) << limit;
        EXPECT_LE(stopped.objective, proven.objective + 1e-9) << limit;
      }
    }
  }
  EXPECT_GT(shared, 0);
}

TEST(Bnb, ALimitedStepReturnsTheBestPlanItsSearchFound) {
  // Steps stopped by a node limit in the passes after the Lagrangian stage, on 1, 2 and 4
  // threads: the plan returned is the incumbent the search ended with, also when the calling
  // thread found it (it used to raise its J but return the plan from before the pass, on any
  // thread count: 10x10 first steps with 22-28 spare moves). The limit holds: never more than a
  // poll's worth of nodes per thread past it, also when the proof comes first and the tie-break
  // search on every thread takes the rest (spare 26 at 120k nodes on 4 threads ended at 131.9k
  // before 0.3.8), and all of it is spent when the step stops there (a pass must not shrink the
  // budget of the next one).
  int limited = 0;
  for (int spare : {22, 24, 26, 28}) {
    const auto step = first_step({10, 17 + spare});
    for (int threads : {1, 2, 4})
      for (std::int64_t limit : {30'000, 60'000, 120'000, 240'000}) {
        SCOPED_TRACE("spare " + std::to_string(spare) + ", " + std::to_string(threads) + " threads, node limit " +
                     std::to_string(limit));
        BnbPlanner bnb;
        PlanRequest req = step->request(120);
        req.threads = threads;
        req.node_limit = limit;
        const PlanResult r = bnb.solve(req);
        test::expect_valid_plan(req, r);
        EXPECT_NEAR(r.objective, bnb.search_best(), 1e-9);
        EXPECT_LE(r.nodes_explored, limit + 64 * threads) << to_string(r.status);
        if (r.status == PlanStatus::node_limit) {
          EXPECT_GE(r.nodes_explored, limit - 64 * threads);
        }
        EXPECT_GE(r.bound, r.objective);
        limited += r.status == PlanStatus::node_limit;
      }
  }
  EXPECT_GE(limited, 24);
}

TEST(Bnb, PlansProvenByTheParallelPlainSearchDoNotDependOnTheThreadCount) {
  // The plain search on every thread (as on large DAGs), then the plan picked: optimum and plan
  // are the same for 1, 2 and 4 threads, and the optimum is brute force's.
  BruteForcePlanner brute;
  std::mt19937 rng(47);
  int plain = 0;
  for (int i = 0; i < 40; ++i) {
    SCOPED_TRACE("instance " + std::to_string(i));
    const Built b = build(rng, 4, 4 + i % 2, 7);
    const PlanRequest request = b.request(i % 3 == 2 ? some_source(b.dag, rng) : b.dag.source());
    const double best = brute.solve(request).objective;
    PlanResult first;
    for (int threads : {1, 2, 4}) {
      BnbPlanner bnb({.parallel_plain_edges = 0});
      PlanRequest req = request;
      req.threads = threads;
      const PlanResult r = bnb.solve(req);
      test::expect_valid_plan(req, r);
      ASSERT_EQ(r.status, PlanStatus::optimal);
      EXPECT_NEAR(r.objective, best, 1e-9);
      plain += r.nodes_explored < 1000;  // proven by the plain search (its budget: 1000 nodes)
      if (threads == 1) {
        first = r;
        continue;
      }
      EXPECT_EQ(r.path, first.path) << threads << " threads";
      EXPECT_EQ(r.objective, first.objective);
    }
  }
  EXPECT_GT(plain, 60);
}

TEST(Bnb, WholeMissionsPlanTheSameForEveryThreadCount) {
  // Generated 14x14 worlds with 25-30 spare moves: many steps reach the parallel passes, and their
  // plans hold ties that the order of children of equal bound decides. Every step's plan is the
  // same for 1 and 4 threads (seed 3 once differed at step 9, when the running sums kept the
  // rounding of the subtrees each thread had searched).
  // Seed 1 again with the plain search on every thread (as on DAGs of over 50,000 edges).
  for (const auto& [seed, settings] :
       {std::pair{1, BnbPlanner::Settings{}}, {3, {}}, {1, {.parallel_plain_edges = 0}}}) {
    SCOPED_TRACE("seed " + std::to_string(seed) + ", parallel plain search above " +
                 std::to_string(settings.parallel_plain_edges) + " edges");
    const Scenario scenario = generate_scenario({14, 14, 56, 5}, static_cast<std::uint64_t>(seed));
    Mission one(scenario), four(scenario);
    BnbPlanner bnb1(settings), bnb4(settings);
    for (int step = 0;; ++step) {
      SCOPED_TRACE("step " + std::to_string(step));
      one.arrive();
      four.arrive();
      ASSERT_EQ(one.at_goal(), four.at_goal());
      if (one.at_goal()) break;
      const auto rewards1 = one.rewards(), rewards4 = four.rewards();
      PlanRequest r1 = one.request(rewards1), r4 = four.request(rewards4);
      r1.threads = 1;
      r4.threads = 4;
      r1.time_limit_s = r4.time_limit_s = 600;
      const PlanResult p1 = bnb1.solve(r1), p4 = bnb4.solve(r4);
      ASSERT_EQ(p1.status, PlanStatus::optimal);
      ASSERT_EQ(p4.status, PlanStatus::optimal);
      ASSERT_EQ(p1.cells, p4.cells);
      one.advance(p1);
      four.advance(p4);
    }
  }
}

// The pick from the last pass's ties (Settings::pick_in_pass) takes the plan that the pick's own
// search takes (the setting off): on random instances staged from the start (also with a
// horizon), on three hard first
// steps and on every step of a generated mission, each solved with 1, 2 and 4 threads. Not
// vacuous: the hard first steps and some of the mission's are picked from the ties (the random
// ones mostly by the pick's search: their bound meets the incumbent before any pass runs), and
// the 6x6 first step with 16 spare moves, whose optimum covers every cell (more than kMaxTies
// plans tie), by the search after an overflow.
TEST(Bnb, ThePickFromThePassesTiesIsThePickSearchsPlan) {
  const BnbPlanner::Settings staged{.warmup_nodes = 0, .warmup_per_edge = 0};
  BnbPlanner::Settings staged_search = staged, search;
  staged_search.pick_in_pass = search.pick_in_pass = false;
  // Solves `request` with the pick searching (on one thread) into `expected`, and with the pick
  // from the ties on 1, 2 and 4 threads: the same plan. Returns how many of those were picked
  // from the ties, and how many by the search.
  PlanResult expected;
  const auto check = [&](const PlanRequest& request, const BnbPlanner::Settings& off, const BnbPlanner::Settings& on) {
    BnbPlanner reference(off);
    PlanRequest one = request;
    one.threads = 1;
    expected = reference.solve(one);
    EXPECT_EQ(expected.status, PlanStatus::optimal);
    std::pair<int, int> picks{0, 0};
    for (int threads : {1, 2, 4}) {
      SCOPED_TRACE(std::to_string(threads) + " threads");
      BnbPlanner bnb(on);
      PlanRequest req = request;
      req.threads = threads;
      const PlanResult r = bnb.solve(req);
      test::expect_valid_plan(req, r);
      EXPECT_EQ(r.status, PlanStatus::optimal);
      EXPECT_EQ(r.path, expected.path);
      picks.first += bnb.last_pick() == BnbPlanner::Pick::from_ties;
      picks.second += bnb.last_pick() == BnbPlanner::Pick::searched;
    }
    return picks;
  };
  std::mt19937 rng(43);
  for (int i = 0; i < 30; ++i) {
    SCOPED_TRACE("random instance " + std::to_string(i));
    const Built b = build(rng, 5, 5, 8);
    check(b.request(b.dag.source()), staged_search, staged);
    // With a horizon: a plan's moves after it are the completion, which ranks nothing.
    PlanRequest horizon = b.request(b.dag.source());
    horizon.horizon = 2 + i % 3;
    check(horizon, staged_search, staged);
  }
  for (const auto& [n, spare] : {std::pair{10, 20}, {10, 26}}) {
    SCOPED_TRACE(std::to_string(n) + "x" + std::to_string(n) + " spare " + std::to_string(spare));
    EXPECT_EQ(check(first_step(RuntimeCase::with_spare(n, spare))->request(120), search, {}).first, 3);
  }
  {
    SCOPED_TRACE("10x10 spare 20, horizon 8");
    const auto step = first_step(RuntimeCase::with_spare(10, 20));
    PlanRequest request = step->request(120);
    request.horizon = 8;
    EXPECT_EQ(check(request, search, {}).first, 3);
  }
  const Scenario scenario = generate_scenario({14, 14, 56, 5}, 3);
  Mission mission(scenario);
  int mission_from_ties = 0;
  for (int step = 0;; ++step) {
    SCOPED_TRACE("mission step " + std::to_string(step));
    mission.arrive();
    if (mission.at_goal()) break;
    const auto rewards = mission.rewards();
    PlanRequest request = mission.request(rewards);
    request.time_limit_s = 600;
    mission_from_ties += check(request, search, {}).first;
    mission.advance(expected);
  }
  EXPECT_GE(mission_from_ties, 3);
  // The overflow: the pick searches, and takes the same plan.
  EXPECT_EQ(check(first_step(RuntimeCase::with_spare(6, 16))->request(120), search, {}), std::pair(0, 3));
  // A step with no time to build its tables picks nothing (it does not report the last pick).
  const auto step = first_step(RuntimeCase::with_spare(10, 20));
  BnbPlanner bnb;
  PlanRequest request = step->request(120);
  bnb.solve(request);
  EXPECT_EQ(bnb.last_pick(), BnbPlanner::Pick::from_ties);
  request.time_limit_s = 1e-6;
  EXPECT_EQ(bnb.solve(request).status, PlanStatus::fallback);
  EXPECT_EQ(bnb.last_pick(), BnbPlanner::Pick::none);
}

TEST(Bnb, EqualsBruteForceWithEveryThreadCountInTheParallelPasses) {
  BruteForcePlanner brute;
  for (int threads : {2, 4}) {
    SCOPED_TRACE(std::to_string(threads) + " threads");
    std::mt19937 rng(43);
    BnbPlanner bnb({.warmup_nodes = 0, .warmup_per_edge = 0});
    for (int i = 0; i < 60; ++i) {
      SCOPED_TRACE("instance " + std::to_string(i));
      Built b = build(rng, 4, 4 + i % 2, 8);
      PlanRequest req = b.request(i % 3 == 2 ? some_source(b.dag, rng) : b.dag.source());
      req.threads = threads;
      test::expect_same_optimum(brute, bnb, req);
    }
  }
}

// A random plan of the DAG from `source`: a random successor at every node.
std::vector<ProductNode> random_plan(const ProductDag& dag, ProductNode source, std::mt19937& rng) {
  std::vector<ProductNode> plan{source};
  while (!dag.is_goal(plan.back())) {
    const auto succ = dag.successors(plan.back());
    plan.push_back(succ[std::uniform_int_distribution<std::size_t>(0, succ.size() - 1)(rng)]);
  }
  return plan;
}

// Every replacement the window search may make, by brute force: for each window [i, j] of
// `plan` with j - i <= moves, every walk of at most `moves` moves from plan[i] to the cell of
// plan[j] with at least its energy left (to a goal node when j ends the plan), then the rest of
// the plan with the energy saved. Returns the best J of the plans so made.
double best_window_replacement(const ProductDag& dag, const Coverage& coverage, const std::vector<ProductNode>& plan,
                               int moves) {
  const std::size_t n = plan.size() - 1;
  double best = -std::numeric_limits<double>::infinity();
  std::vector<ProductNode> walk;
  for (std::size_t i = 0; i < n; ++i) {
    {
      const std::size_t j = std::min(n, i + static_cast<std::size_t>(moves));
      const CellId target = dag.cell(plan[j]);
      const int energy = j == n ? 0 : dag.energy(plan[j]);
      const auto visit = [&](auto& self, ProductNode v) -> void {
        for (ProductNode w : dag.successors(v)) {
          if (dag.is_goal(w) && dag.cell(w) != target) continue;
          walk.push_back(w);
          if (dag.cell(w) == target && dag.energy(w) >= energy) {
            std::vector<ProductNode> made(plan.begin(), plan.begin() + static_cast<std::ptrdiff_t>(i) + 1);
            made.insert(made.end(), walk.begin(), walk.end());
            const int saved = dag.energy(w) - dag.energy(plan[j]);
            for (std::size_t k = j + 1; k <= n; ++k)
              made.push_back(dag.find(dag.cell(plan[k]), dag.energy(plan[k]) + saved));
            EXPECT_TRUE(valid_plan(dag, plan.front(), made));
            best = std::max(best, coverage.objective(path_cells(dag, made)));
          }
          if (!dag.is_goal(w) && walk.size() < static_cast<std::size_t>(moves)) self(self, w);
          walk.pop_back();
        }
      };
      visit(visit, plan[i]);
    }
  }
  return best;
}

TEST(BnbWindows, AnImprovedPlanHasNoBetterWindowByBruteForce) {
  // Random plans of random worlds (move costs 1-3, so walks can save energy) improved with
  // windows of 2-4 moves: a valid plan at least as good, at a local optimum that the brute force
  // over every window confirms.
  std::mt19937 rng(41);
  BnbPlanner bnb;
  int improved = 0, windows = 0;
  for (int i = 0; i < 300; ++i) {
    SCOPED_TRACE("instance " + std::to_string(i));
    const Built b = build(rng, 4 + i % 3, 4 + (i / 3) % 3, 8);
    const ProductNode source = i % 4 == 3 ? some_source(b.dag, rng) : b.dag.source();
    const PlanRequest request = b.request(source);
    const Coverage coverage(b.t.grid, b.t.rewards, b.t.D, b.t.lambda);
    const std::vector<ProductNode> start = random_plan(b.dag, source, rng);
    const int moves = 2 + i % 3;
    const BnbPlanner::Improved r = bnb.improve(request, start, moves);
    ASSERT_TRUE(valid_plan(b.dag, source, r.path));
    EXPECT_TRUE(r.local_optimum);
    const double before = coverage.objective(path_cells(b.dag, start));
    EXPECT_NEAR(r.objective, coverage.objective(path_cells(b.dag, r.path)), 1e-12);
    EXPECT_GE(r.objective, before - 1e-12);
    improved += r.objective > before + 1e-9;
    if (start.size() < 2) continue;
    ++windows;
    EXPECT_LE(best_window_replacement(b.dag, coverage, r.path, moves), r.objective * (1 + 1e-9) + 1e-9);
  }
  EXPECT_GT(improved, 100);  // many random plans are not local optima (116 of 267 here)
  EXPECT_GT(windows, 200);
}

TEST(BnbWindows, OneWindowOverTheWholePlanFindsTheOptimum) {
  // With windows as long as any plan, the window from the source to the goal is every plan of
  // the DAG: from a least-energy path, the window search ends at brute force's optimum.
  std::mt19937 rng(43);
  BnbPlanner bnb;
  BruteForcePlanner brute;
  for (int i = 0; i < 60; ++i) {
    SCOPED_TRACE("instance " + std::to_string(i));
    const Built b = build(rng, 3 + i % 2, 4, 4);
    const PlanRequest request = b.request(b.dag.source());
    const BnbPlanner::Improved r =
        bnb.improve(request, least_energy_path(b.dag, b.dag.source()), b.dag.energy(b.dag.source()));
    EXPECT_TRUE(r.local_optimum);
    EXPECT_NEAR(r.objective, brute.solve(request).objective, 1e-9);
  }
}

TEST(BnbWindows, ALimitStopsTheWindowSearchWithAValidPlan) {
  const auto step = first_step({10, 17 + 20});
  BnbPlanner bnb;
  PlanRequest request = step->request(60);
  request.node_limit = 50;
  const std::vector<ProductNode> start = least_energy_path(*request.dag, request.source);
  const BnbPlanner::Improved r = bnb.improve(request, start, 8);
  EXPECT_FALSE(r.local_optimum);
  EXPECT_LE(r.nodes, 51);
  EXPECT_TRUE(valid_plan(*request.dag, request.source, r.path));
  EXPECT_THROW(bnb.improve(request, std::vector<ProductNode>{request.source}, 8), std::invalid_argument);
}

TEST(Bnb, IsTheDefaultBackend) {
  EXPECT_EQ(make_planner("bnb")->name(), "bnb");
}

}  // namespace
}  // namespace eisp
