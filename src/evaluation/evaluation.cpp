// The regret evaluation runner (SPEC §3.7, §7): every scenario of the shard, F.I. and every policy
// on the same realised environment, on a pool of threads. Each scenario's seed depends only on (base seed,
// case, index), and rows are stored by position, so results do not depend on the thread count.
#include "eisp/evaluation/evaluation.h"

#include <atomic>
#include <exception>
#include <filesystem>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "eisp/evaluation/oracle.h"
#include "eisp/io/atomic_file.h"
#include "eisp/io/scenario_io.h"
#include "eisp/model/environment.h"
#include "eisp/planning/energy_split.h"
#include "eisp/planning/planner.h"
#include "eisp/policies/policy.h"
#include "eisp/world/mission.h"

namespace eisp {

namespace {

// One policy's mission on the realised environment.
ScenarioRow policy_row(const Scenario& base, const Environment& env, const std::string& policy, ScenarioRow row,
                       bool simulate_all) {
  Scenario scenario = base;
  scenario.planner.policy = policy;
  row.policy = policy;
  auto chosen = make_policy(scenario);
  if (const auto split = chosen->split()) {
    row.service_energy = split->E_kappa;
    if (!simulate_all && split->E_kappa < scenario.min_service_energy()) {
      row.simulated = false;
      row.reached_goal = true;  // the pruned product DAG makes every mission reach the goal (SPEC §3.2)
      return row;
    }
  }
  MissionOptions options;
  options.keep_maps = false;
  int unproven = 0;
  options.on_step = [&unproven](const StepRecord& step) {
    if ((step.plan && !step.plan->proven_optimal()) || step.at_limit) ++unproven;
  };
  const MissionTrace trace = run_mission(scenario, options, &env, std::move(chosen));
  const MissionSummary& r = trace.result;
  row.serviced = r.targets_serviced;
  row.reward = r.service_reward;
  row.energy_used = r.motion_energy_used + r.service_energy_used;
  row.moves = r.moves;
  row.reached_goal = r.reached_goal;
  row.unproven_steps = unproven;
  return row;
}

}  // namespace

std::vector<ScenarioRow> evaluate_scenario(const Scenario& scenario, int case_index, int index, std::uint64_t seed,
                                           const std::vector<std::string>& policies, bool simulate_all) {
  const Environment env = Environment::realise(scenario);
  const OracleResult fi = solve_full_information(scenario, env);
  ScenarioRow row;
  row.case_index = case_index;
  row.index = index;
  row.seed = seed;
  row.targets_present = fi.targets_present;
  row.fi_serviced = static_cast<int>(fi.serviced.size());
  row.fi_reward = fi.reward;
  row.fi_energy_used = fi.energy_used();
  std::vector<ScenarioRow> rows;
  for (const auto& policy : policies) rows.push_back(policy_row(scenario, env, policy, row, simulate_all));
  return rows;
}

std::vector<ScenarioRow> run_evaluation(const EvaluationConfig& config) {
  struct Task {
    int case_index, index;
  };
  std::vector<Task> tasks;
  int global = 0;
  for (int c = 0; c < static_cast<int>(config.cases.size()); ++c)
    for (int j = 0; j < config.scenarios; ++j, ++global)
      if (config.shard.holds(global)) tasks.push_back({c, j});
  if (!config.scenario_dir.empty()) std::filesystem::create_directories(config.scenario_dir);

  std::vector<std::vector<ScenarioRow>> rows(tasks.size());
  std::vector<std::exception_ptr> errors(tasks.size());
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex progress_mutex;
  int done = 0;
  const int jobs = std::max(1, std::min<int>(config.jobs, static_cast<int>(tasks.size())));
  // Planner threads "every core" (0) means the cores shared among the jobs: a proven step's plan
  // does not depend on the thread count, so the rows stay the same.
  const int threads_per_job = std::max(1, static_cast<int>(std::thread::hardware_concurrency()) / jobs);
  auto work = [&] {
    for (std::size_t t; !failed && (t = next.fetch_add(1)) < tasks.size();) {
      const Task& task = tasks[t];
      try {
        const std::uint64_t seed = scenario_seed(config.seed, task.case_index, task.index);
        Scenario s = generate_scenario(config.cases[static_cast<std::size_t>(task.case_index)].grid, seed);
        if (config.adjust) config.adjust(s);
        // Run exactly what `eisp run` reads from the scenario's file (the reader orders targets
        // by name, and the energy split draws in target order).
        s = scenario_from_json(scenario_to_json(s));
        if (!config.scenario_dir.empty())
          write_file_atomic(
              (std::filesystem::path(config.scenario_dir) /
               ("case" + std::to_string(task.case_index + 1) + "_" + std::to_string(task.index) + ".json"))
                  .string(),
              scenario_to_json(s).dump(1) + "\n");
        if (s.planner.threads == 0) s.planner.threads = threads_per_job;
        rows[t] = evaluate_scenario(s, task.case_index, task.index, seed, config.policies, config.simulate_all);
      } catch (...) {
        errors[t] = std::current_exception();
        failed = true;
      }
      if (config.progress) {
        const std::lock_guard lock(progress_mutex);
        config.progress(++done, static_cast<int>(tasks.size()));
      }
    }
  };
  {
    std::vector<std::jthread> pool;
    for (int i = 1; i < jobs; ++i) pool.emplace_back(work);
    work();
  }
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
  std::vector<ScenarioRow> flat;
  for (auto& scenario_rows : rows)
    for (auto& r : scenario_rows) flat.push_back(std::move(r));
  return flat;
}

}  // namespace eisp
