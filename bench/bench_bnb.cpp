// Google Benchmark of the bnb inner loop: one first-step solve (tables, DP and search) of the
// runtime-table instances (paper Table II and larger grids beyond the paper), and the Lagrangian
// stage (tables and subgradient descent) alone.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>

#include "eisp/planning/planners/bnb_bound.h"
#include "eisp/planning/planners/bnb_planner.h"
#include "eisp/planning/planners/bnb_runtime_instances.h"

namespace {

// The first step of the runtime case (n, spare energy) = the benchmark's args.
std::unique_ptr<eisp::FirstStep> first_step_of(const benchmark::State& state) {
  return eisp::first_step(
      eisp::RuntimeCase::with_spare(static_cast<int>(state.range(0)), static_cast<int>(state.range(1))));
}

// Args: n, spare energy (E_eps minus the least energy to the goal).
void BM_BnbFirstStep(benchmark::State& state) {
  const auto step = first_step_of(state);
  const eisp::PlanRequest request = step->request(600);
  eisp::BnbPlanner planner;
  std::int64_t nodes = 0;
  bool optimal = true;
  for (auto _ : state) {
    const eisp::PlanResult r = planner.solve(request);
    nodes = r.nodes_explored;
    optimal = optimal && r.proven_optimal();
    benchmark::DoNotOptimize(r.objective);
  }
  state.counters["search_nodes"] = static_cast<double>(nodes);
  state.counters["optimal"] = optimal ? 1 : 0;
}

// Paper Table II: (4, 11) (5, 13) (6, 16) (7, 18) (8, 20) (9, 21) as (n, spare).
BENCHMARK(BM_BnbFirstStep)
    ->Args({4, 6})
    ->Args({5, 6})
    ->Args({6, 7})
    ->Args({7, 7})
    ->Args({8, 7})
    ->Args({9, 6})
    ->Args({20, 6})
    ->Args({32, 6})
    ->Args({10, 10})
    ->Args({20, 10})
    ->Args({20, 20})
    ->Args({20, 30})
    ->Unit(benchmark::kMillisecond);

// The Lagrangian stage alone: the bound tables and the subgradient descent (100 DP solves at
// most) of a first step, and the root bound it reaches. Args as above.
void BM_BnbLagrangianBound(benchmark::State& state) {
  const auto step = first_step_of(state);
  const eisp::PlanRequest request = step->request(600);
  eisp::BnbPlanner::Tables tables;
  double bound = 0;
  for (auto _ : state) {
    eisp::bnb_bound::build(request, tables);
    bound = eisp::bnb_bound::tighten(request, tables, 0.0, 100, std::chrono::steady_clock::time_point::max(),
                                     [](std::span<const eisp::ProductNode>) { return 0.0; });
    benchmark::DoNotOptimize(bound);
  }
  state.counters["root_bound_gain"] = bound;
}
BENCHMARK(BM_BnbLagrangianBound)->Args({10, 20})->Args({20, 30})->Args({32, 30})->Unit(benchmark::kMillisecond);

// A cold step's bound tables at memory 2 (bnb_bound::build) and then at memory 4
// (lengthen_memory: the memory-4 credit lists, their move gains and a DP), on fresh tables each
// time, one thread (docs/design.md 36). Args: n, spare.
void BM_BnbLongMemoryTables(benchmark::State& state) {
  const auto step = first_step_of(state);
  eisp::PlanRequest request = step->request(600);
  request.threads = 1;
  std::size_t credits = 0;
  for (auto _ : state) {
    eisp::BnbPlanner::Tables tables;
    tables.threads = 1;
    eisp::bnb_bound::build(request, tables);
    if (!eisp::bnb_bound::lengthen_memory(request, tables, 4096)) state.SkipWithError("memory 4 does not fit");
    credits = tables.credit_lists[1].level.size();
    benchmark::DoNotOptimize(tables.to_go[static_cast<std::size_t>(request.source) * tables.slots]);
  }
  state.counters["credits"] = static_cast<double>(credits);
}
BENCHMARK(BM_BnbLongMemoryTables)->Args({10, 26})->Args({20, 40})->Args({32, 30})->Unit(benchmark::kMillisecond);

// One DP solve of the bound (the tables rebuilt for the multipliers, as each iteration of the
// subgradient descent does) at memory 2 or 4, on one thread, in the search's double tables or
// (trial 1) the descent's float ones (docs/design.md 29). Args: n, spare, memory, trial.
void BM_BnbBoundDp(benchmark::State& state) {
  const auto step = first_step_of(state);
  eisp::PlanRequest request = step->request(600);
  request.threads = 1;
  eisp::BnbPlanner::Tables tables;
  tables.threads = 1;
  eisp::bnb_bound::build(request, tables);
  if (state.range(2) == 4 && !eisp::bnb_bound::lengthen_memory(request, tables, 4096))
    state.SkipWithError("memory 4 does not fit");
  const bool trial = state.range(3) != 0;
  for (auto _ : state) {
    if (trial) {
      benchmark::DoNotOptimize(eisp::bnb_bound::rebuild_trial(request, tables));
    } else {
      eisp::bnb_bound::rebuild(request, tables);
      benchmark::DoNotOptimize(tables.to_go[static_cast<std::size_t>(request.source) * tables.slots]);
    }
  }
  state.counters["dp_states"] = static_cast<double>(request.dag->node_count() - request.source) * tables.slots;
  // of the last solve: the DP without the move gains
  state.counters["to_go_ms"] = 1e3 * (trial ? tables.trial_dp_seconds : tables.dp_seconds);
}
BENCHMARK(BM_BnbBoundDp)
    ->ArgNames({"n", "spare", "memory", "trial"})
    ->Args({10, 26, 2, 0})
    ->Args({10, 26, 4, 0})
    ->Args({10, 26, 4, 1})
    ->Args({20, 40, 2, 0})
    ->Args({20, 40, 4, 0})
    ->Args({20, 40, 4, 1})
    ->Args({32, 30, 4, 0})
    ->Args({32, 30, 4, 1})
    ->Unit(benchmark::kMillisecond);

// `bench_bnb --probe N SPARE REPEATS [TIME_LIMIT_S [THREADS]]`: fixed repeats of one solve,
// printing nodes, objective, bound and status (for callgrind, which needs a fixed amount of work).
int probe(int argc, char** argv) {
  if (argc < 5) return 2;
  const int n = std::atoi(argv[2]), spare = std::atoi(argv[3]), repeats = std::atoi(argv[4]);
  const double limit = argc > 5 ? std::atof(argv[5]) : 600;
  const int threads = argc > 6 ? std::atoi(argv[6]) : 0;
  const auto step = eisp::first_step(eisp::RuntimeCase::with_spare(n, spare));
  eisp::BnbPlanner planner;
  for (int k = 0; k < repeats; ++k) {
    eisp::PlanRequest request = step->request(limit);
    request.threads = threads;
    const eisp::PlanResult r = planner.solve(request);
    std::printf(
        "%dx%d spare %d, %d threads: %.3f ms, %lld nodes (%lld on the longest thread), J %.6f, bound %.6f, "
        "gap %.3f%%, %s\n",
        n, n, spare, eisp::BnbPlanner::threads_of(request), r.solve_ms, static_cast<long long>(r.nodes_explored),
        static_cast<long long>(planner.critical_path_nodes()), r.objective, r.bound,
        100 * (r.bound - r.objective) / r.objective, std::string(eisp::to_string(r.status)).c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::strcmp(argv[1], "--probe") == 0) return probe(argc, argv);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
