// The regret evaluation (SPEC §3.7, §4, §7 "Comparison", paper Table I): cases, the parallel and
// shardable runner of F.I. against every named policy on the same generated scenarios,
// aggregation, the Markdown table, CSV/JSON output.
#pragma once

#include <cstdint>
#include <functional>
#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>
#include <vector>

#include "eisp/evaluation/scenario_generator.h"
#include "eisp/model/scenario.h"

namespace eisp {

// The paper's Table I numbers of a case, shown beside ours.
struct PaperRow {
  double fi_serviced = 0;
  double nii_serviced = 0;
  double regret = 0;
  friend bool operator==(const PaperRow&, const PaperRow&) = default;
};

struct EvaluationCase {
  std::string name;
  GeneratorCase grid;
  std::optional<PaperRow> paper;
  friend bool operator==(const EvaluationCase&, const EvaluationCase&) = default;
};

// The 7 cases of Table I (SPEC §4) with the paper's numbers.
std::vector<EvaluationCase> paper_cases();
// {"cases": [{"name", "rows", "cols", "energy", "targets", "paper": {"fi", "nii", "regret"}}]};
// name and paper optional. Throws InputError naming the field.
std::vector<EvaluationCase> cases_from_json(const nlohmann::json& document);
std::vector<EvaluationCase> read_cases(const std::string& path);
nlohmann::json cases_to_json(const std::vector<EvaluationCase>& cases);

// I-th (1-based) of N disjoint slices: scenario g of the flattened list belongs to (g mod N) + 1.
struct Shard {
  int index = 1;
  int count = 1;
  bool holds(int global) const { return global % count == index - 1; }
};
// Parses "I/N" with 1 <= I <= N; throws InputError("--shard").
Shard parse_shard(const std::string& text);

struct EvaluationConfig {
  std::vector<EvaluationCase> cases;
  int scenarios = 10;                         // per case
  std::uint64_t seed = 1;                     // base seed; scenario seeds via scenario_seed(seed, case, index)
  int jobs = 1;                               // worker threads
  std::vector<std::string> policies{"eisp"};  // each runs on every scenario (SPEC §7)
  Shard shard;
  // Applied to each generated scenario before it is run (planner backend and options).
  std::function<void(Scenario&)> adjust;
  // Called after each finished scenario with (done, total), from one thread at a time.
  std::function<void(int, int)> progress;
  // When not empty, each scenario (after adjust) is written here as case<C>_<J>.json.
  std::string scenario_dir;
  // When false, a mission of a policy with the paper's split whose E_kappa is below every
  // target's service energy is not simulated: it services nothing whatever its path (SPEC §3.5),
  // so its reward is 0 without planning.
  bool simulate_all = false;
};

// One scenario's outcome for one policy. Timings are left out so that results do not depend on
// --jobs.
struct ScenarioRow {
  int case_index = 0;
  int index = 0;           // scenario index within the case
  std::uint64_t seed = 0;  // `eisp generate --seed` of the case's grid reproduces the scenario
  std::string policy = "eisp";
  int targets_present = 0;
  int fi_serviced = 0;
  double fi_reward = 0;
  int fi_energy_used = 0;
  int serviced = 0;  // the policy's mission
  double reward = 0;
  int energy_used = 0;
  int moves = 0;
  bool reached_goal = false;
  bool simulated = true;              // false: E_kappa < min e, reward 0 known without planning; moves 0
  std::optional<int> service_energy;  // E_kappa of the energy split (none under one pool)
  int unproven_steps = 0;             // planning steps stopped at a limit (results may vary with load)
  double regret() const { return fi_reward - reward; }
  friend bool operator==(const ScenarioRow&, const ScenarioRow&) = default;
};

struct Evaluation {
  std::vector<EvaluationCase> cases;
  int scenarios = 0;
  std::uint64_t seed = 0;
  std::string planner;  // planner_description of the options the scenarios ran with
  std::vector<std::string> policies{"eisp"};
  std::vector<ScenarioRow> rows;  // sorted by (case, index, position of the policy in `policies`)
};

// "bnb lambda=0.5 exploration_reward=0.1 ..." (the paper's options, then every other option of
// the registry that differs from its default, but the per-scenario seed and the thread count),
// so that merge can refuse shards run with different planners.
std::string planner_description(const PlannerOptions& options);

// Runs the config's shard of the scenarios, `jobs` at a time; rows in (case, index, policy)
// order. The first error (in scenario order) is rethrown after all workers stop.
std::vector<ScenarioRow> run_evaluation(const EvaluationConfig& config);
// One scenario: F.I. and each policy on the same realised environment, a row per policy.
std::vector<ScenarioRow> evaluate_scenario(const Scenario& scenario, int case_index, int index, std::uint64_t seed,
                                           const std::vector<std::string>& policies = {"eisp"},
                                           bool simulate_all = true);

// One policy on one case.
struct CaseSummary {
  int scenarios = 0;       // rows present
  double fi_serviced = 0;  // means
  double serviced = 0;
  double fi_reward = 0;
  double reward = 0;
  double regret = 0;
  double regret_std = 0;  // sample standard deviation (n - 1); 0 for one scenario
  double regret_min = 0;
  double regret_max = 0;
  int unproven_steps = 0;
};
// [case][position of the policy in evaluation.policies].
std::vector<std::vector<CaseSummary>> summarise(const Evaluation& evaluation);

// The table in the paper's layout, a row per (case, policy), with the paper's numbers beside
// ours when known.
std::string markdown_table(const Evaluation& evaluation);
std::string rows_csv(const Evaluation& evaluation);
// One row as in results.json: case (1-based), index, seed, policy, the F.I. and policy outcomes, regret.
nlohmann::json scenario_row_to_json(const ScenarioRow& row);
nlohmann::json evaluation_to_json(const Evaluation& evaluation);
Evaluation evaluation_from_json(const nlohmann::json& document, const std::string& source);

// Writes DIR/results.json, DIR/results.csv and DIR/table.md (atomically, creating DIR).
void write_evaluation(const std::string& dir, const Evaluation& evaluation);
// Reads DIR/results.json of each shard and combines them; throws InputError when they come from
// different evaluations (cases, seed, planner options, policies) or hold the same scenario twice. Missing scenarios are
// allowed (the table says how many each case has).
Evaluation merge_evaluations(const std::vector<std::string>& dirs);

}  // namespace eisp
