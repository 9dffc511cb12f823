// `eisp plan SCENARIO [--json]`: the first planning step only, as a trace step record.
#include <cstdio>
#include <iostream>
#include <memory>

#include "commands/commands.h"
#include "commands/planner_flags.h"
#include "eisp/io/scenario_io.h"
#include "eisp/io/trace_io.h"
#include "eisp/world/mission.h"

namespace eisp::cli {

namespace {

struct PlanArgs {
  std::string scenario;
  bool json = false;
  PlannerFlags flags;
};

void plan(PlanArgs& args) {
  Scenario scenario = read_scenario(args.scenario);
  args.flags.apply(scenario);
  Mission mission(scenario);
  const StepRecord step = take_step(mission);
  if (args.json) {
    std::cout << step_to_json(scenario, step).dump(1) << "\n";
    return;
  }
  if (mission.world().t() == 0 && step.cell == scenario.goal) {
    std::printf("the start is the goal: nothing to plan\n");
    return;
  }
  if (!step.plan) {
    std::printf("first step from [%d,%d] (policy %s): move to [%d,%d]\n", step.cell / scenario.grid.cols(),
                step.cell % scenario.grid.cols(), std::string(mission.policy().name()).c_str(),
                mission.cell() / scenario.grid.cols(), mission.cell() % scenario.grid.cols());
    return;
  }
  const PlanResult& p = *step.plan;
  std::printf("first step from [%d,%d] with motion energy %d (policy %s, planner %s)\n",
              step.cell / scenario.grid.cols(), step.cell % scenario.grid.cols(),
              step.motion_energy_left.value_or(step.energy_left), std::string(mission.policy().name()).c_str(),
              scenario.planner.backend.c_str());
  std::printf("plan (%zu cells):", p.cells.size());
  for (CellId x : p.cells) std::printf(" [%d,%d]", x / scenario.grid.cols(), x % scenario.grid.cols());
  std::printf("\nobjective %.6f, bound %.6f, status %s, %lld nodes, %.3f ms\n", p.objective, p.bound,
              std::string(to_string(p.status)).c_str(), static_cast<long long>(p.nodes_explored), p.solve_ms);
  if (p.binaries > 0)
    std::printf("model: %d binaries, %d continuous, %d constraints\n", p.binaries, p.continuous, p.constraints);
}

}  // namespace

void add_plan_command(CLI::App& app) {
  auto args = std::make_shared<PlanArgs>();
  CLI::App* cmd = app.add_subcommand("plan", "solve the first planning step only");
  cmd->add_option("scenario", args->scenario, "scenario file (JSON)")->required();
  cmd->add_flag("--json", args->json, "print the step record (as in a trace) as JSON");
  args->flags.add_to(*cmd);
  cmd->callback([args] { plan(*args); });
}

}  // namespace eisp::cli
