// `eisp bench`: the runtime table of the paper (Table II) for both backends in one run, larger
// grids, a sweep of spare energy and a whole Mars mission.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "commands/commands.h"
#include "commands/output_paths.h"
#include "eisp/evaluation/scenario_generator.h"
#include "eisp/input_error.h"
#include "eisp/io/atomic_file.h"
#include "eisp/planning/planners/bnb_planner.h"
#include "eisp/planning/planners/bnb_runtime_instances.h"
#include "eisp/process_times.h"
#include "eisp/render/plots.h"

namespace eisp::cli {

namespace {

struct BenchArgs {
  int repeats = 5;
  double cbc_time_limit = 60;
  double bnb_time_limit = 60;
  bool quick = false;
  bool sweep_cbc = false;
  bool large = false;
  int large_steps = 50;
  std::string json_path;
  std::string csv_path;
  std::string plot_path;
};

// One instance of one table, both backends.
struct Row {
  std::string table;
  RuntimeCase c;
  int nodes = 0, edges = 0;
  int binaries = 0, continuous = 0;
  std::optional<double> cbc_s;  // median wall time; none when not run
  double cbc_cpu_s = 0;         // median CPU time (this process and the step's child)
  bool cbc_capped = false;      // stopped at the time limit
  double bnb_ms = 0;            // median wall time
  double bnb_cpu_ms = 0;        // median process CPU time
  std::int64_t bnb_nodes = 0;
  double objective = 0, bound = 0;
  std::string bnb_status;
  bool agree = true;  // both optimal with the same objective
};

std::string cpu_name() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  return "unknown CPU";
}

// As "12.3%", or "n/a".
std::string percent(std::optional<double> share) {
  if (!share) return "n/a";
  char text[32];
  std::snprintf(text, sizeof text, "%.1f%%", 100 * *share);
  return text;
}
// Prints the host's steal since `before` (the run's last line) and returns it.
std::optional<double> print_whole_run_steal(const HostTimes& before) {
  const std::optional<double> stolen = stolen_since(before);
  std::printf("Host steal over the whole run: %s of the CPU time it wanted.\n\n", percent(stolen).c_str());
  return stolen;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

Row measure(const std::string& table, const RuntimeCase& c, bool with_cbc, const BenchArgs& args) {
  const auto step = first_step(c);
  Row row;
  row.table = table;
  row.c = c;
  row.nodes = step->mission->dag().node_count();
  row.edges = step->mission->dag().edge_count();
  auto bnb = make_planner("bnb");
  std::vector<double> times, cpu;
  PlanResult r;
  for (int k = 0; k < args.repeats; ++k) {
    const double cpu0 = process_cpu_seconds();
    r = bnb->solve(step->request(args.bnb_time_limit));
    cpu.push_back(1000 * (process_cpu_seconds() - cpu0));
    times.push_back(r.solve_ms);
    if (!r.proven_optimal() || r.solve_ms > 5000) break;  // as for CBC: not repeated
  }
  row.bnb_ms = median(times);
  row.bnb_cpu_ms = median(cpu);
  row.bnb_nodes = r.nodes_explored;
  row.objective = r.objective;
  row.bound = r.bound;
  row.bnb_status = std::string(to_string(r.status));
  if (!with_cbc) return row;
  auto milp = make_planner("milp");
  times.clear();
  cpu.clear();
  for (int k = 0; k < args.repeats; ++k) {
    const double cpu0 = process_cpu_seconds();
    const PlanResult m = milp->solve(step->request(args.cbc_time_limit));
    cpu.push_back(process_cpu_seconds() - cpu0 + m.child_cpu_ms / 1000);  // CBC runs in a child process
    row.binaries = m.binaries;
    row.continuous = m.continuous;
    times.push_back(m.solve_ms / 1000);
    row.cbc_capped = !m.proven_optimal();
    row.agree = m.proven_optimal() && r.proven_optimal() && std::abs(m.objective - r.objective) <= 1e-6;
    if (row.cbc_capped || m.solve_ms > 5000) break;  // a capped or slow solve is not repeated
  }
  row.cbc_s = median(times);
  row.cbc_cpu_s = median(cpu);
  return row;
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string cbc_cell(const Row& r, const BenchArgs& args) {
  if (!r.cbc_s) return "-";
  return r.cbc_capped ? ">" + fmt("%g", args.cbc_time_limit) : fmt("%.3f", r.cbc_cpu_s);
}

void print_table(const std::vector<Row>& rows, const std::string& table, const BenchArgs& args) {
  std::printf(
      "| grid | spare | E_eps | product nodes | edges (xi) | MILP binaries | MILP continuous | CBC s (CPU) "
      "| bnb ms (CPU) | bnb ms (wall) | ratio CBC/bnb (CPU) | bnb search nodes | bnb status | J | bound |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Row& r : rows) {
    if (r.table != table) continue;
    const std::string ratio =
        r.cbc_s ? (r.cbc_capped ? ">" : "") + fmt("%.0f", r.cbc_cpu_s * 1000 / std::max(r.bnb_cpu_ms, 1e-3)) : "-";
    std::printf("| %s | %d | %d | %d | %d | %s | %s | %s | %.3f | %.3f | %s | %lld | %s | %.4f | %.4f |%s\n",
                r.c.label().c_str(), r.c.spare(), r.c.E_eps, r.nodes, r.edges,
                r.cbc_s ? std::to_string(r.binaries).c_str() : "-",
                r.cbc_s ? std::to_string(r.continuous).c_str() : "-", cbc_cell(r, args).c_str(), r.bnb_cpu_ms, r.bnb_ms,
                ratio.c_str(), static_cast<long long>(r.bnb_nodes), r.bnb_status.c_str(), r.objective, r.bound,
                r.cbc_s && !r.cbc_capped && !r.agree ? " MISMATCH" : "");
  }
  std::printf("\n");
  std::fflush(stdout);
}

// The Mars case study of SPEC §4 as a scenario: every step planned by bnb.
Scenario mars_scenario() {
  Scenario s;
  s.grid = Grid(8, 8);
  s.start = 0;
  s.goal = s.grid.id(7, 6);
  s.energy = 22;
  s.refinement = mars_refinement();
  s.targets = mars_targets(s.refinement);
  s.cells = {{{2, 3}, "Fossil", {}}, {{4, 7}, "Fossil", {}}, {{7, 2}, "Biomarker", {}}};
  return s;
}

struct MissionRow {
  int steps = 0;
  double total_ms = 0, max_step_ms = 0;
  bool all_optimal = true;
  double service_reward = 0;
};

MissionRow measure_mission(const BenchArgs& args) {
  const Scenario scenario = mars_scenario();
  std::vector<double> totals;
  MissionRow row;
  for (int k = 0; k < args.repeats; ++k) {
    auto bnb = make_planner("bnb");
    MissionOptions options;
    options.keep_maps = false;
    const MissionTrace trace = run_mission(scenario, *bnb, options);
    totals.push_back(trace.result.planning_ms);
    row.steps = static_cast<int>(trace.steps.size()) - 1;
    row.service_reward = trace.result.service_reward;
    for (const auto& s : trace.steps)
      if (s.plan) {
        row.all_optimal = row.all_optimal && s.plan->proven_optimal();
        row.max_step_ms = std::max(row.max_step_ms, s.plan->solve_ms);
      }
  }
  row.total_ms = median(totals);
  return row;
}

nlohmann::json to_json(const Row& r) {
  nlohmann::json j = {{"table", r.table},
                      {"grid", r.c.label()},
                      {"n", r.c.n},
                      {"spare", r.c.spare()},
                      {"E_eps", r.c.E_eps},
                      {"product_nodes", r.nodes},
                      {"edges", r.edges},
                      {"bnb_ms", r.bnb_ms},
                      {"bnb_cpu_ms", r.bnb_cpu_ms},
                      {"bnb_search_nodes", r.bnb_nodes},
                      {"bnb_status", r.bnb_status},
                      {"objective", r.objective},
                      {"bound", r.bound}};
  if (r.cbc_s) {
    j["cbc_s"] = *r.cbc_s;
    j["cbc_cpu_s"] = r.cbc_cpu_s;
    j["cbc_capped"] = r.cbc_capped;
    j["milp_binaries"] = r.binaries;
    j["milp_continuous"] = r.continuous;
    j["agree"] = r.agree;
  }
  return j;
}

std::string to_csv(const std::vector<Row>& rows) {
  std::ostringstream out;
  out << "table,grid,spare,E_eps,product_nodes,edges,milp_binaries,milp_continuous,cbc_s,cbc_cpu_s,cbc_capped,bnb_ms,"
         "bnb_cpu_ms,bnb_search_nodes,bnb_status,objective,bound\n";
  out.precision(9);
  for (const Row& r : rows) {
    out << r.table << ',' << r.c.label() << ',' << r.c.spare() << ',' << r.c.E_eps << ',' << r.nodes << ',' << r.edges
        << ',' << (r.cbc_s ? std::to_string(r.binaries) : "") << ',' << (r.cbc_s ? std::to_string(r.continuous) : "")
        << ',' << (r.cbc_s ? std::to_string(*r.cbc_s) : "") << ',' << (r.cbc_s ? std::to_string(r.cbc_cpu_s) : "")
        << ',' << (r.cbc_s ? (r.cbc_capped ? "1" : "0") : "") << ',' << r.bnb_ms << ',' << r.bnb_cpu_ms << ','
        << r.bnb_nodes << ',' << r.bnb_status << ',' << r.objective << ',' << r.bound << '\n';
  }
  return out.str();
}

// CPU seconds against grid side for the paper's table and the larger grids (spare energy 6-7), one
// line per backend; a capped CBC solve is drawn at its cap.
void write_plot(const std::vector<Row>& rows, const BenchArgs& args) {
  render::RuntimeSeries cbc{"CBC (MILP, capped at " + fmt("%g", args.cbc_time_limit) + " s)", {}};
  render::RuntimeSeries bnb{"bnb", {}};
  for (const Row& r : rows) {
    if (r.table != "paper" && r.table != "larger") continue;
    bnb.grid_size_to_seconds.push_back({r.c.n, r.bnb_cpu_ms / 1000});
    if (r.cbc_s) cbc.grid_size_to_seconds.push_back({r.c.n, r.cbc_cpu_s});
  }
  std::vector<render::RuntimeSeries> series;
  if (!cbc.grid_size_to_seconds.empty()) series.push_back(cbc);
  series.push_back(bnb);
  render::write_runtime_plot(args.plot_path, series);
  std::printf("Plot written to %s\n", args.plot_path.c_str());
}

// --large: the targets of large worlds (docs/benchmarks.md, "Large worlds").
struct StepStats {
  int steps = 0, proven = 0, within = 0;  // within: proven or within 0.1% of the bound
  double total_ms = 0, max_ms = 0;
  std::vector<double> gaps;  // (bound - J) / bound per step
};

// A step's result into the mission's stats.
void count_step(StepStats& st, const PlanResult& r) {
  st.total_ms += r.solve_ms;
  st.max_ms = std::max(st.max_ms, r.solve_ms);
  const double gap = r.relative_gap();
  st.gaps.push_back(gap);
  st.proven += r.proven_optimal();
  st.within += r.proven_optimal() || gap <= 1e-3 + 1e-9;  // (slack for a within_gap step's rounding)
}
// The first `max_steps` planning steps (0: all) of a mission of `scenario` planned by `planner`.
// Each of `others` solves every step's request too, into its `others_stats`: settings compared on
// the same states, which a mission of their own would leave after its first step that ended at
// the limit. The planners take turns going first (the order turns by one each step: the VM's
// speed drifts within a minute); the mission follows `planner`'s plan.
StepStats mission_steps(const Scenario& scenario, Planner& planner, double limit, int threads, int max_steps,
                        std::span<Planner* const> others = {}, std::span<StepStats> others_stats = {}) {
  Mission mission(scenario);
  StepStats st;
  const std::size_t n = others.size() + 1;  // 0: the planner that drives; k: others[k - 1]
  for (; max_steps == 0 || st.steps < max_steps; ++st.steps) {
    mission.arrive();
    if (mission.at_goal()) break;
    const auto rewards = mission.rewards();
    PlanRequest request = mission.request(rewards);
    request.time_limit_s = limit;
    request.threads = threads;
    PlanResult driven;
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t k = (i + static_cast<std::size_t>(st.steps)) % n;
      if (k == 0) {
        driven = planner.solve(request);
        count_step(st, driven);
      } else {
        count_step(others_stats[k - 1], others[k - 1]->solve(request));
      }
    }
    mission.advance(driven);
  }
  for (StepStats& other : others_stats) other.steps = st.steps;
  return st;
}
// The same with one planner on the driver's states.
StepStats mission_steps(const Scenario& scenario, Planner& planner, double limit, int threads, int max_steps,
                        Planner* same_states, StepStats* same_stats) {
  Planner* const others[] = {same_states};
  return mission_steps(scenario, planner, limit, threads, max_steps, others, {same_stats, 1});
}
StepStats mission_steps(const Scenario& scenario, const std::string& backend, double limit, int threads,
                        int max_steps) {
  return mission_steps(scenario, *make_planner(backend), limit, threads, max_steps);
}

void print_mission(const char* world, const std::string& backend, double limit, const StepStats& st) {
  std::printf("| %s | %s | %g | %d | %d | %d | %.0f | %.1f | %.4f%% |\n", world, backend.c_str(), limit, st.steps,
              st.proven, st.within, st.total_ms, st.max_ms, st.gaps.empty() ? 0.0 : 100 * median(st.gaps));
  std::fflush(stdout);
}

// One first step with 1 and 2 threads in the same run, each on a new planner (a cold solve, as
// a mission's first step is): pairs in turn, up to fifteen while the pairs so far took under
// 5 s, the median wall of each count shown (the VM's speed drifts by 15-40% within a minute, so
// a short step needs many pairs). Nodes, CPU and the busiest thread are of the first pair.
void threads_row(const RuntimeCase& c, const BenchArgs& args) {
  constexpr int kMaxPairs = 15;
  constexpr double kPairsMs = 5000;
  const auto step = first_step(c);
  PlanResult r[2];
  double cpu[2];
  std::int64_t longest[2];
  std::vector<double> wall[2];
  double spent = 0;
  bool same = true;
  const HostTimes host = host_times();
  for (int pair = 0; pair < kMaxPairs && (pair == 0 || spent < kPairsMs); ++pair)
    for (int k = 0; k < 2; ++k) {
      BnbPlanner bnb;
      PlanRequest request = step->request(args.bnb_time_limit);
      request.threads = k + 1;
      const double cpu0 = process_cpu_seconds();
      const PlanResult result = bnb.solve(request);
      wall[k].push_back(result.solve_ms);
      spent += result.solve_ms;
      if (pair > 0) {
        same = same && result.proven_optimal() == r[k].proven_optimal() &&
               (!result.proven_optimal() || result.path == r[k].path);
        continue;
      }
      cpu[k] = 1000 * (process_cpu_seconds() - cpu0);
      longest[k] = bnb.critical_path_nodes();
      r[k] = result;
    }
  same = same && r[0].proven_optimal() && r[1].proven_optimal() && r[0].path == r[1].path;
  const double wall1 = median(wall[0]), wall2 = median(wall[1]);
  std::printf(
      "| %s | %d | %zu | %.1f | %.1f | %.1f | %lld | %lld | %lld | %.2f | %.2f | %s / %s | %.6f | %.6f | %s | %s |\n",
      c.label().c_str(), c.spare(), wall[0].size(), wall1, wall2, cpu[1], static_cast<long long>(r[0].nodes_explored),
      static_cast<long long>(r[1].nodes_explored), static_cast<long long>(longest[1]), wall1 / std::max(wall2, 1e-3),
      static_cast<double>(r[0].nodes_explored) / static_cast<double>(std::max<std::int64_t>(longest[1], 1)),
      std::string(to_string(r[0].status)).c_str(), std::string(to_string(r[1].status)).c_str(), r[0].objective,
      r[1].objective, same ? "yes" : "no", percent(stolen_since(host)).c_str());
  std::fflush(stdout);
}

// A first step solved by bnb with `settings` on `threads` threads (0: every core).
template <class Step>
PlanResult first_solve(const Step& step, const BnbPlanner::Settings& settings, double limit, int threads = 1) {
  BnbPlanner bnb(settings);
  PlanRequest request = step->request(limit);
  request.threads = threads;
  return bnb.solve(request);
}

// One hard first step solved with settings `a`, then `b`, in the same run (each on a new planner):
// the time, nodes, gap and status of each, and b's time over a's, which it returns.
double pair_row(const RuntimeCase& c, const BnbPlanner::Settings& a, const BnbPlanner::Settings& b, double limit,
                int threads) {
  const auto step = first_step(c);
  std::printf("| %s | %d |", c.label().c_str(), c.spare());
  PlanResult r[2];
  for (int k = 0; k < 2; ++k) {
    r[k] = first_solve(step, k == 0 ? a : b, limit, threads);
    std::printf(" %.1f | %lld | %.3f%% | %s |", r[k].solve_ms, static_cast<long long>(r[k].nodes_explored),
                100 * r[k].relative_gap(), std::string(to_string(r[k].status)).c_str());
  }
  const double ratio = r[1].solve_ms / std::max(r[0].solve_ms, 1e-3);
  std::printf(" %.2f |\n", ratio);
  std::fflush(stdout);
  return ratio;
}

// One hard first step on one thread: the default, without the window search, without the
// widening phase and without the late descent, in the same run.
void incumbent_row(const RuntimeCase& c, double limit) {
  const auto step = first_step(c);
  std::printf("| %s | %d |", c.label().c_str(), c.spare());
  const BnbPlanner::Settings settings[] = {
      {}, {.window_moves = 0}, {.widening_beams = false}, {.late_descent_share = 0}};
  for (const BnbPlanner::Settings& setting : settings) {
    const PlanResult r = first_solve(step, setting, limit);
    std::printf(" %.6f | %.6f | %.3f%% | %s |", r.objective, r.bound, 100 * r.relative_gap(),
                std::string(to_string(r.status)).c_str());
  }
  std::printf("\n");
  std::fflush(stdout);
}

// The first steps of the grids n x n with these spare energies (--quick: 10x10 spare 20 only).
std::vector<RuntimeCase> spare_cases(bool quick, std::initializer_list<std::pair<int, int>> cases) {
  if (quick) return {RuntimeCase::with_spare(10, 20)};
  std::vector<RuntimeCase> out;
  for (const auto& [n, spare] : cases) out.push_back(RuntimeCase::with_spare(n, spare));
  return out;
}

// The incumbent and relaxation settings of bnb, each against the default in the same run.
void bench_settings(const BenchArgs& args) {
  std::printf(
      "## Incumbents: hard first steps on one thread (limit 1 s): the default, without the window search, "
      "without the widening phase (its beams and the window search), and without the late descent\n\n"
      "| grid | spare | J | bound | gap | status | J no window | bound | gap | status | J no widening | bound | gap | "
      "status | J no late descent | bound | gap | status |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& c : spare_cases(args.quick, {{10, 28}, {10, 30}, {20, 40}, {20, 50}})) incumbent_row(c, 1.0);
  std::printf(
      "\n## Relaxation: hard first steps on one thread, credits of memory 4 (default) and 2 (limit 10 s)\n\n"
      "| grid | spare | ms 4 | nodes 4 | gap 4 | status 4 | ms 2 | nodes 2 | gap 2 | status 2 | ms 2 / ms 4 |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& c : spare_cases(args.quick, {{10, 24}, {10, 26}, {10, 28}, {20, 36}, {20, 40}, {20, 44}}))
    pair_row(c, {.credit_memory = 4}, {.credit_memory = 2}, 10.0, 1);
  const double deflection = BnbPlanner::Settings{}.first_step_deflection;  // the default, in the labels
  std::printf(
      "\n## Descent: hard first steps on every core, the first step's deflection %g (default) and 0 (the "
      "plain descent; limit 10 s)\n\n"
      "| grid | spare | ms %g | nodes %g | gap %g | status %g | ms 0 | nodes 0 | gap 0 | status 0 | ms 0 / ms %g "
      "|\n|---|---|---|---|---|---|---|---|---|---|---|\n",
      deflection, deflection, deflection, deflection, deflection, deflection);
  double log_sum = 0;
  const auto deflected = spare_cases(args.quick, {{10, 20},
                                                  {10, 22},
                                                  {10, 24},
                                                  {10, 26},
                                                  {10, 28},
                                                  {20, 30},
                                                  {20, 34},
                                                  {20, 36},
                                                  {20, 38},
                                                  {20, 40},
                                                  {20, 42},
                                                  {20, 44}});
  for (const auto& c : deflected) log_sum += std::log(pair_row(c, {}, {.first_step_deflection = 0}, 10.0, 0));
  std::printf("\nGeometric mean of ms 0 / ms %g: %.2f\n", deflection,
              std::exp(log_sum / static_cast<double>(deflected.size())));
  if (args.quick) {
    std::printf("\n");
    return;
  }
  std::printf(
      "\n## Settings on whole missions, one thread: the default drives the mission, and at each step "
      "every setting solves the same request (a planner per setting, kept across the steps), in an order "
      "that turns by one each step\n\n"
      "| world | setting | s per step | steps | proven | proven or within 0.1%% | total ms | slowest step ms | "
      "median gap |\n|---|---|---|---|---|---|---|---|---|\n");
  const Scenario s24 = generate_scenario({24, 24, 96, 6}, 1);
  const std::pair<const char*, BnbPlanner::Settings> variants[] = {
      {"no early beams", {.early_beams = false}}, {"no widening beams", {.widening_beams = false}},
      {"no window search", {.window_moves = 0}},  {"warm multipliers", {.warm_multipliers = true}},
      {"credit memory 2", {.credit_memory = 2}},  {"pick by search", {.pick_in_pass = false}}};
  BnbPlanner by_default;
  std::vector<std::unique_ptr<BnbPlanner>> planners;
  std::vector<Planner*> others;
  for (const auto& variant : variants) {
    planners.push_back(std::make_unique<BnbPlanner>(variant.second));
    others.push_back(planners.back().get());
  }
  std::vector<StepStats> stats(others.size());
  print_mission("24x24 E=96 6 targets", "default", 10, mission_steps(s24, by_default, 10, 1, 0, others, stats));
  for (std::size_t k = 0; k < others.size(); ++k)
    print_mission("24x24 E=96 6 targets", variants[k].first, 10, stats[k]);
  std::printf("\n");
}

// The receding horizon (docs/design.md) against the full plan on the same states: the full plan
// drives the first `steps` steps of the mission, and at each one a planner per H (kept across the
// steps, as a mission keeps its planner) solves the same request with that horizon.
double horizon_rows(const Scenario& huge, int steps) {
  const std::vector<int> horizons = {4, 8, 12, 16};
  BnbPlanner full;
  std::vector<BnbPlanner> planners(horizons.size());
  std::vector<StepStats> stats(horizons.size() + 1);
  std::vector<int> fallback(horizons.size() + 1), better(horizons.size());
  std::vector<std::vector<double>> ratio(horizons.size());
  const auto count = [&](std::size_t k, const PlanResult& r) {
    ++stats[k].steps;
    stats[k].proven += r.proven_optimal();
    stats[k].total_ms += r.solve_ms;
    stats[k].max_ms = std::max(stats[k].max_ms, r.solve_ms);
    fallback[k] += r.status == PlanStatus::fallback;
  };
  Mission mission(huge);
  for (int step = 0; step < steps; ++step) {
    mission.arrive();
    if (mission.at_goal()) break;
    const auto rewards = mission.rewards();
    PlanRequest request = mission.request(rewards);
    request.time_limit_s = 0.5;
    request.threads = 0;
    const PlanResult r = full.solve(request);
    count(0, r);
    for (std::size_t k = 0; k < horizons.size(); ++k) {
      request.horizon = horizons[k];
      const PlanResult h = planners[k].solve(request);
      count(k + 1, h);
      ratio[k].push_back(r.objective > 0 ? h.objective / r.objective : 1);
      better[k] += h.objective > r.objective + 1e-9;
    }
    mission.advance(r);
  }
  std::printf(
      "\n## Receding horizon: 200x200 E=800 6 targets, the full plan's first %d steps, 0.5 s per step, every "
      "core\n\n| H | proven | fallback | total ms | slowest step ms | median J / J full | J > J full |\n"
      "|---|---|---|---|---|---|---|\n",
      steps);
  double worst = 0;
  for (std::size_t k = 0; k <= horizons.size(); ++k) {
    const StepStats& st = stats[k];
    std::printf("| %s | %d/%d | %d | %.0f | %.1f | %.3f | %s |\n",
                k ? std::to_string(horizons[k - 1]).c_str() : "0 (full)", st.proven, st.steps, fallback[k], st.total_ms,
                st.max_ms, k ? median(ratio[k - 1]) : 1.0, k ? std::to_string(better[k - 1]).c_str() : "-");
    worst = std::max(worst, st.max_ms);
  }
  return worst;
}

void bench_large(const BenchArgs& args) {
  const HostTimes host = host_times();
  std::printf("# eisp bench --large\n\nCPU: %s, %u hardware threads.\n\n", cpu_name().c_str(),
              std::thread::hardware_concurrency());
  std::printf(
      "## Threads: hard first steps, bnb with 1 and 2 threads in the same run (limit %g s)\n\n"
      "Each solve on a new planner; pairs (1 then 2 threads) in turn, up to 15 while they took under 5 s. "
      "speed-up = median wall(1) / median wall(2); balance = nodes(1) / nodes on the busiest thread of the "
      "2-thread run (the speed-up if every node cost the same, whatever else the machine runs); nodes, CPU and "
      "status of the first pair; same plan: every proven solve returned the same plan; host steal: the share of "
      "the CPU time the row wanted that the VM's host gave to others (/proc/stat; the speed-up is the host's, "
      "not the code's, when it is more than a few percent)\n\n"
      "| grid | spare | pairs | wall ms 1 thread | wall ms 2 threads | CPU ms 2 threads | nodes 1 | nodes 2 | busiest "
      "thread | speed-up | balance | status 1 / 2 | J 1 | J 2 | same plan | host steal "
      "|\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
      args.bnb_time_limit);
  for (const auto& c : spare_cases(args.quick, {{10, 26}, {10, 30}, {20, 40}, {20, 50}})) threads_row(c, args);
  std::printf("\n");
  bench_settings(args);

  std::printf(
      "## Whole generated missions (`eisp generate ... --seed 1`), every core\n\n"
      "| world | backend | s per step | steps | proven | proven or within 0.1%% | total ms | slowest step ms | "
      "median gap |\n|---|---|---|---|---|---|---|---|---|\n");
  const int steps = args.quick ? 5 : args.large_steps;
  // The time-limit check: every step's solve_ms <= 1.1 x limit + 5 ms (SPEC §6, time_limit_s).
  const Scenario huge = generate_scenario({200, 200, 800, 6}, 1);
  BnbPlanner huge_default, huge_no_window({.window_moves = 0}), huge_no_anneal({.anneal_share = 0}),
      huge_48_high({.max_high_cells = 48});
  Planner* const huge_others[] = {&huge_no_window, &huge_no_anneal, &huge_48_high};
  StepStats huge_without[std::size(huge_others)];
  const StepStats h = mission_steps(huge, huge_default, 0.5, 0, steps, huge_others, huge_without);
  const StepStats& hn = huge_without[0];
  print_mission("200x200 E=800 6 targets (first steps)", "bnb", 0.5, h);
  print_mission("200x200 E=800 6 targets (first steps)", "bnb, no window search, on the states of bnb", 0.5, hn);
  print_mission("200x200 E=800 6 targets (first steps)", "bnb, no annealing, on the states of bnb", 0.5,
                huge_without[1]);
  print_mission("200x200 E=800 6 targets (first steps)", "bnb, at most 48 high cells, on the states of bnb", 0.5,
                huge_without[2]);
  const StepStats hm = mission_steps(huge, "milp", 0.5, 0, std::min(steps, 5));
  print_mission("200x200 E=800 6 targets (first steps)", "milp", 0.5, hm);
  // A world whose MILP is built in time and that CBC cannot solve within its limit: the step's
  // child process is stopped there (docs/design.md 30).
  const Scenario mid = generate_scenario({100, 100, 350, 6}, 3);
  const StepStats mm = mission_steps(mid, "milp", 2, 0, args.quick ? 1 : 3);
  print_mission("100x100 E=350 6 targets seed 3 (first steps)", "milp", 2, mm);
  if (!args.quick) {
    const Scenario s24 = generate_scenario({24, 24, 96, 6}, 1);
    print_mission("24x24 E=96 6 targets", "bnb", 10, mission_steps(s24, "bnb", 10, 0, 0));
    BnbPlanner plain_on_one({.parallel_plain_edges = std::numeric_limits<double>::infinity()});
    print_mission("24x24 E=96 6 targets", "bnb, plain search on one thread", 10,
                  mission_steps(s24, plain_on_one, 10, 0, 0));
    // The default drives the mission; the window search, the annealing, the late gap, the late
    // descent and the number of high cells are measured on its states.
    const Scenario s32 = generate_scenario({32, 32, 128, 8}, 1);
    BnbPlanner by_default, no_window({.window_moves = 0}), no_anneal({.anneal_share = 0}), no_late({.late_gap = 0}),
        no_late_descent({.late_descent_share = 0}), at_most_48_high({.max_high_cells = 48});
    Planner* const others[] = {&no_window, &no_anneal, &no_late, &no_late_descent, &at_most_48_high};
    StepStats without[std::size(others)];
    print_mission("32x32 E=128 8 targets", "bnb", 1, mission_steps(s32, by_default, 1, 0, 0, others, without));
    BnbPlanner memory2({.credit_memory = 2});  // the relaxation's effect at 1 s per step
    print_mission("32x32 E=128 8 targets", "bnb, credit memory 2", 1, mission_steps(s32, memory2, 1, 0, 0));
    print_mission("32x32 E=128 8 targets", "bnb, no window search, on the states of bnb", 1, without[0]);
    print_mission("32x32 E=128 8 targets", "bnb, no annealing, on the states of bnb", 1, without[1]);
    print_mission("32x32 E=128 8 targets", "bnb, no late gap, on the states of bnb", 1, without[2]);
    print_mission("32x32 E=128 8 targets", "bnb, no late descent, on the states of bnb", 1, without[3]);
    print_mission("32x32 E=128 8 targets", "bnb, at most 48 high cells, on the states of bnb", 1, without[4]);
    Scenario s32_gap = s32;  // a mission of its own: its steps end once within 0.1% (docs/design.md 25)
    s32_gap.planner.gap_tolerance = 1e-3;
    BnbPlanner gap_default, gap_no_anneal({.anneal_share = 0});
    StepStats gap_without;
    print_mission("32x32 E=128 8 targets", "bnb, gap tolerance 0.001", 1,
                  mission_steps(s32_gap, gap_default, 1, 0, 0, &gap_no_anneal, &gap_without));
    print_mission("32x32 E=128 8 targets", "bnb, gap tolerance 0.001, no annealing, on its states", 1, gap_without);
  }
  const double worst = std::max({h.max_ms, hn.max_ms, huge_without[1].max_ms, huge_without[2].max_ms, hm.max_ms,
                                 horizon_rows(huge, args.quick ? 3 : 20)});
  std::printf("\nTime-limit check (200x200, 0.5 s): slowest step %.1f ms against 1.1 x 500 + 5 = 555 ms: %s\n", worst,
              worst <= 555 ? "holds" : "EXCEEDED");
  std::printf("Time-limit check (100x100, milp, 2 s): slowest step %.1f ms against 1.1 x 2000 + 5 = 2205 ms: %s\n\n",
              mm.max_ms, mm.max_ms <= 2205 ? "holds" : "EXCEEDED");
  print_whole_run_steal(host);
}

void bench(const BenchArgs& args) {
  if (args.large) return bench_large(args);
  if (!args.json_path.empty()) check_output_file(args.json_path, "--json");
  if (!args.csv_path.empty()) check_output_file(args.csv_path, "--csv");
  if (!args.plot_path.empty()) check_picture_path(args.plot_path, "--plot");
  const HostTimes host = host_times();
  const std::string cpu = cpu_name();
  std::printf(
      "# eisp bench: first planning step, bnb vs CBC\n\nCPU: %s (one core per solve; times are process "
      "CPU time unless marked wall). Medians of %d runs; CBC capped at %g s (shown as >T), bnb at %g s; capped or > 5 "
      "s solves are not repeated.\nInstances: Mars refinement and "
      "targets, n x n, start [0,0], goal [n-1,n-2], D = 2, E_kappa = %d (N = 3), no target placed.\n\n",
      cpu.c_str(), args.repeats, args.cbc_time_limit, args.bnb_time_limit, kRuntimeServiceEnergy);
  std::vector<Row> rows;
  std::vector<RuntimeCase> paper = paper_table_cases();
  if (args.quick) paper.resize(2);
  std::printf("## Paper Table II (first step)\n\n");
  for (const auto& c : paper) rows.push_back(measure("paper", c, true, args));
  print_table(rows, "paper", args);

  std::printf("## Larger grids, spare energy 6\n\n");
  const std::vector<int> larger = args.quick ? std::vector<int>{12} : std::vector<int>{12, 16, 20, 32};
  for (int n : larger) rows.push_back(measure("larger", RuntimeCase::with_spare(n, 6), true, args));
  print_table(rows, "larger", args);

  std::printf("## Spare energy sweep (E_eps minus the least energy to the goal)\n\n");
  for (int n : {10, 20}) {
    for (int spare = 6; spare <= (args.quick ? 8 : 30); spare += 2)
      rows.push_back(measure("sweep", RuntimeCase::with_spare(n, spare), args.sweep_cbc, args));
  }
  print_table(rows, "sweep", args);

  std::printf("## Whole Mars mission (SPEC §4), every step planned by bnb\n\n");
  const MissionRow m = measure_mission(args);
  std::printf(
      "| planning steps | total planning ms (median) | slowest step ms | all proven optimal | service reward |\n"
      "|---|---|---|---|---|\n| %d | %.3f | %.3f | %s | %g |\n\n",
      m.steps, m.total_ms, m.max_step_ms, m.all_optimal ? "yes" : "no", m.service_reward);
  const std::optional<double> stolen = print_whole_run_steal(host);

  if (!args.json_path.empty()) {
    nlohmann::json doc = {{"cpu", cpu},
                          {"host_steal", stolen ? nlohmann::json(*stolen) : nlohmann::json()},
                          {"repeats", args.repeats},
                          {"cbc_time_limit_s", args.cbc_time_limit},
                          {"bnb_time_limit_s", args.bnb_time_limit},
                          {"rows", nlohmann::json::array()},
                          {"mars_mission",
                           {{"steps", m.steps},
                            {"total_planning_ms", m.total_ms},
                            {"slowest_step_ms", m.max_step_ms},
                            {"all_optimal", m.all_optimal}}}};
    for (const Row& r : rows) doc["rows"].push_back(to_json(r));
    write_file_atomic(args.json_path, doc.dump(1) + "\n");
  }
  if (!args.csv_path.empty()) write_file_atomic(args.csv_path, to_csv(rows));
  if (!args.plot_path.empty()) write_plot(rows, args);
}

}  // namespace

void add_bench_command(CLI::App& app) {
  auto args = std::make_shared<BenchArgs>();
  CLI::App* cmd = app.add_subcommand(
      "bench",
      "Measure the first planning step like the paper's Table II: grids 4x4..9x9 with the paper's E_eps, larger\n"
      "grids and a sweep of spare energy, the CBC MILP and bnb on the same instances; then a whole Mars mission.\n"
      "Prints Markdown tables (see docs/benchmarks.md).");
  cmd->add_option("--repeats", args->repeats, "runs per instance; the median is shown")->check(CLI::Range(1, 1000));
  cmd->add_option("--cbc-time-limit", args->cbc_time_limit, "seconds per CBC solve; capped solves show as >T")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--bnb-time-limit", args->bnb_time_limit, "seconds per bnb solve")->check(CLI::PositiveNumber);
  cmd->add_flag("--quick", args->quick, "a small subset (smoke test)");
  cmd->add_flag("--large", args->large,
                "large worlds instead: 1 vs 2 threads on hard first steps, generated missions up to 200x200 and "
                "the time-limit check (--bnb-time-limit per first step; a few minutes)");
  cmd->add_option("--large-steps", args->large_steps, "with --large: planning steps of the 200x200 mission")
      ->check(CLI::Range(1, 100000));
  cmd->add_flag("--sweep-cbc", args->sweep_cbc,
                "also run CBC in the spare-energy sweep (slow: most solves hit the cap)");
  cmd->add_option("--json", args->json_path, "also write the rows as JSON to FILE");
  cmd->add_option("--csv", args->csv_path, "also write the rows as CSV to FILE");
  cmd->add_option("--plot", args->plot_path,
                  "also draw seconds against grid side (paper table and larger grids), one line per backend, to "
                  "FILE.png or FILE.svg");
  cmd->callback([args] { bench(*args); });
}

}  // namespace eisp::cli
