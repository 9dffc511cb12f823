// `eisp run SCENARIO [--trace FILE]`: the whole mission, one log line per step, and a summary.
#include <cstdio>
#include <iostream>
#include <memory>

#include "commands/commands.h"
#include "commands/planner_flags.h"
#include "eisp/io/atomic_file.h"
#include "eisp/io/scenario_io.h"
#include "eisp/io/trace_io.h"
#include "eisp/policies/policy.h"
#include "eisp/utf8_text.h"
#include "eisp/world/mission.h"

namespace eisp::cli {

namespace {

struct RunArgs {
  std::string scenario;
  std::string trace;
  bool quiet = false;
  PlannerFlags flags;
};

std::string cell_text(const Grid& g, CellId x) {
  return "[" + std::to_string(x / g.cols()) + "," + std::to_string(x % g.cols()) + "]";
}

std::string energy_text(const std::optional<int>& v) {
  return v ? std::to_string(*v) : "-";
}

void print_step(const Scenario& s, const StepRecord& step) {
  // Names come from the scenario file: printed escaped, so none reaches the terminal raw.
  const std::string serviced = step.serviced ? utf8::escape_for_terminal(step.serviced->symbol) + " +" +
                                                   std::to_string(static_cast<int>(step.serviced->reward))
                                             : "-";
  std::printf("%4d  %-8s %6d %7s %8s  %-13s ", step.t, cell_text(s.grid, step.cell).c_str(), step.energy_left,
              energy_text(step.motion_energy_left).c_str(), energy_text(step.service_energy_left).c_str(),
              serviced.c_str());
  if (step.plan)
    std::printf("%10.4f %10.4f %9.3f  %s\n", step.plan->objective, step.plan->bound, step.plan->solve_ms,
                std::string(to_string(step.plan->status)).c_str());
  else if (step.cell == s.goal)
    std::printf("%10s %10s %9s  %s\n", "-", "-", "-", "goal");
  else
    std::printf("%10s %10s %9.3f  %s\n", "-", "-", step.decide_ms, "decided");
  std::fflush(stdout);
}

void print_header(const RunArgs& args, const Scenario& scenario, const Mission& mission) {
  std::printf("scenario %s: %dx%d grid, start %s, goal %s, D = %d, policy %s",
              utf8::escape_for_terminal(args.scenario).c_str(), scenario.grid.rows(), scenario.grid.cols(),
              cell_text(scenario.grid, scenario.start).c_str(), cell_text(scenario.grid, scenario.goal).c_str(),
              scenario.refinement.depth(), std::string(mission.policy().name()).c_str());
  if (dynamic_cast<const PlanningPolicy*>(&mission.policy()))
    std::printf(", planner %s", scenario.planner.backend.c_str());
  std::printf("\n");
  const EnergySplit& split = mission.allocation();
  if (mission.policy().split())
    std::printf("energy: E = %d, E_goal = %d, E_kappa = %d (service), E_eps = %d (motion), N = %.3g\n", split.E,
                split.E_goal, split.E_kappa, split.E_eps, split.N);
  else
    std::printf("energy: E = %d, E_goal = %d, one pool for motion and service\n", split.E, split.E_goal);
  std::printf("%4s  %-8s %6s %7s %8s  %-13s %10s %10s %9s  %s\n", "t", "cell", "energy", "motion", "service",
              "serviced", "objective", "bound", "solve_ms", "status");
}

// How the steps' decisions ended: for the policies that solve a coverage plan, the plans' statuses
// and the largest gap of a plan not proven optimal ("planning: 125 steps; 48 optimal, 72
// within_gap, 5 time_limit; largest gap 0.499% (t = 10)"); for the others, the decisions their
// time limit cut short, if any. Nothing for a mission without a decision.
void print_decisions(const Scenario& s, const MissionTrace& trace) {
  constexpr PlanStatus kStatuses[] = {PlanStatus::optimal, PlanStatus::within_gap, PlanStatus::time_limit,
                                      PlanStatus::node_limit, PlanStatus::fallback};
  int planned = 0, decided = 0, cut = 0;
  int count[std::size(kStatuses)] = {};
  const StepRecord* widest = nullptr;  // the plan not proven optimal with the largest gap
  for (const StepRecord& step : trace.steps) {
    if (step.plan) {
      ++planned;
      for (std::size_t k = 0; k < std::size(kStatuses); ++k) count[k] += step.plan->status == kStatuses[k];
      if (!step.plan->proven_optimal() && (!widest || step.plan->relative_gap() > widest->plan->relative_gap()))
        widest = &step;
    } else if (step.cell != s.goal) {  // (as print_step: an arrival at the goal decides nothing)
      ++decided;
      cut += step.at_limit;
    }
  }
  if (planned > 0) {
    std::string statuses;
    for (std::size_t k = 0; k < std::size(kStatuses); ++k)
      if (count[k] > 0)
        statuses +=
            (statuses.empty() ? "" : ", ") + std::to_string(count[k]) + " " + std::string(to_string(kStatuses[k]));
    std::printf("planning: %d step%s; %s", planned, planned == 1 ? "" : "s", statuses.c_str());
    if (widest) std::printf("; largest gap %.3f%% (t = %d)", 100 * widest->plan->relative_gap(), widest->t);
    std::printf("\n");
  } else if (cut > 0) {
    std::printf("deciding: %d of %d decisions cut short by the time limit\n", cut, decided);
  }
}

void run(RunArgs& args) {
  Scenario scenario = read_scenario(args.scenario);
  args.flags.apply(scenario);
  if (!args.trace.empty()) check_output_file(args.trace, "--trace");
  MissionOptions options;
  if (!args.quiet) {
    options.on_start = [&](const Mission& mission) { print_header(args, scenario, mission); };
    options.on_step = [&](const StepRecord& step) { print_step(scenario, step); };
  }
  options.keep_maps = !args.trace.empty();
  const MissionTrace trace = run_mission(scenario, options);
  if (!args.trace.empty()) write_file_atomic(args.trace, trace_to_json(scenario, trace).dump(1) + "\n");
  const MissionSummary& r = trace.result;
  std::printf(
      "result: %s after %d moves; %d target%s serviced, service reward %g; energy used: motion %d, service %d; "
      "deciding %.1f ms in all\n",
      r.reached_goal ? "reached the goal" : "did NOT reach the goal", r.moves, r.targets_serviced,
      r.targets_serviced == 1 ? "" : "s", r.service_reward, r.motion_energy_used, r.service_energy_used, r.decide_ms);
  print_decisions(scenario, trace);
  if (!args.trace.empty()) std::printf("trace written to %s\n", utf8::escape_for_terminal(args.trace).c_str());
}

}  // namespace

void add_run_command(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand("run", "run a whole mission: one log line per step, then a summary");
  cmd->add_option("scenario", args->scenario, "scenario file (JSON, see docs/formats.md)")->required();
  cmd->add_option("--trace", args->trace, "write the mission trace (JSON, SPEC §5) to this file");
  cmd->add_flag("--quiet,-q", args->quiet, "print only the summary");
  args->flags.add_to(*cmd);
  cmd->callback([args] { run(*args); });
}

}  // namespace eisp::cli
