// `eisp evaluate`: the regret evaluation of paper Table I (SPEC §3.7, §4, §7): F.I. against every
// named policy on the same generated scenarios, in parallel (--jobs) and in slices (--shard) that `eisp merge`
// combines.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <thread>

#include "commands/commands.h"
#include "commands/evaluation_output.h"
#include "commands/output_paths.h"
#include "commands/planner_flags.h"
#include "eisp/evaluation/evaluation.h"
#include "eisp/input_error.h"
#include "eisp/io/atomic_file.h"
#include "eisp/policies/policy.h"

namespace eisp::cli {

namespace {

struct EvaluateArgs {
  std::string cases = "paper";
  int scenarios = 10;
  std::uint64_t seed = 1;
  int jobs = 0;
  std::string shard = "1/1";
  std::string out;
  std::string plot;
  bool save_scenarios = false;
  bool simulate_all = false;
  std::vector<std::string> policies{"eisp"};
  PlannerFlags flags;
};

std::string clock_text(double seconds) {
  const long s = std::lround(seconds);
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%ld:%02ld", s / 60, s % 60);
  return buffer;
}

// A one-line bar on stderr, redrawn in place: only when stderr is a terminal.
std::function<void(int, int)> progress_bar() {
  if (!isatty(STDERR_FILENO)) return {};
  const auto start = std::chrono::steady_clock::now();
  return [start](int done, int total) {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const int width = 30;
    const int filled = total > 0 ? done * width / total : width;
    const std::string eta = done > 0 ? clock_text(elapsed * (total - done) / done) : "?";
    std::fprintf(stderr, "\r[%s%s] %d/%d  elapsed %s  ETA %s ",
                 std::string(static_cast<std::size_t>(filled), '#').c_str(),
                 std::string(static_cast<std::size_t>(width - filled), '.').c_str(), done, total,
                 clock_text(elapsed).c_str(), eta.c_str());
    if (done == total) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  };
}

void run(const EvaluateArgs& args) {
  EvaluationConfig config;
  config.cases = args.cases == "paper" ? paper_cases() : read_cases(args.cases);
  if (args.scenarios < 1) throw InputError("--scenarios", "must be >= 1");
  config.scenarios = args.scenarios;
  config.seed = args.seed;
  config.jobs = args.jobs > 0 ? args.jobs : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  config.shard = parse_shard(args.shard);
  if (args.save_scenarios && args.out.empty()) throw InputError("--save-scenarios", "needs --out DIR");
  if (!args.out.empty()) check_output_dir(args.out, "--out");
  if (!args.plot.empty()) check_picture_path(args.plot, "--plot");
  if (args.save_scenarios) config.scenario_dir = args.out + "/scenarios";
  config.adjust = [&args](Scenario& s) { args.flags.apply(s); };
  config.progress = progress_bar();
  config.simulate_all = args.simulate_all;
  check_policy_list(args.policies, "--policies");
  config.policies = args.policies;

  // The options every scenario runs with (the planner seed aside), checked before the long run.
  Scenario probe = generate_scenario(config.cases.front().grid, 1);
  config.adjust(probe);
  Evaluation ev;
  ev.cases = config.cases;
  ev.scenarios = config.scenarios;
  ev.seed = config.seed;
  ev.planner = planner_description(probe.planner);
  ev.policies = config.policies;
  std::cerr << "eisp evaluate: " << config.cases.size() << " case(s) x " << config.scenarios << " scenario(s), seed "
            << config.seed << ", shard " << config.shard.index << "/" << config.shard.count << ", " << config.jobs
            << " job(s), policies " <<
      [&] {
        std::string list;
        for (const auto& p : ev.policies) list += (list.empty() ? "" : ",") + p;
        return list;
      }() << ", planner "
            << ev.planner << "\n";
  const auto start = std::chrono::steady_clock::now();
  ev.rows = run_evaluation(config);
  std::cerr << "done in " << clock_text(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count())
            << "\n";
  report_evaluation(ev, args.out, args.plot);
}

}  // namespace

void add_evaluate_command(CLI::App& app) {
  auto args = std::make_shared<EvaluateArgs>();
  CLI::App* cmd =
      app.add_subcommand("evaluate",
                         "regret of each policy against the full-information baseline on random scenarios (paper "
                         "Table I);\nprints a Markdown table beside the paper's numbers");
  cmd->add_option("--cases", args->cases,
                  "\"paper\" (the 7 cases of Table I) or a case file (JSON, docs/evaluation.md)")
      ->capture_default_str();
  cmd->add_option("--scenarios", args->scenarios, "random scenarios per case")->capture_default_str();
  cmd->add_option("--seed", args->seed, "base seed; scenario seeds derive from (seed, case, index)")
      ->capture_default_str();
  cmd->add_option("--jobs,-j", args->jobs, "worker threads (default: all cores); results do not depend on it");
  cmd->add_option("--shard", args->shard, "run only slice I of N (1 <= I <= N); combine with `eisp merge`")
      ->capture_default_str();
  cmd->add_option("--out", args->out, "write results.json, results.csv (one row per scenario) and table.md here");
  cmd->add_flag("--save-scenarios", args->save_scenarios,
                "also write each scenario to OUT/scenarios/ (for `eisp run`)");
  cmd->add_flag("--simulate-all", args->simulate_all,
                "also simulate missions with E_kappa below every service energy (reward 0 either way)");
  cmd->add_option("--plot", args->plot, "draw the regret per case and policy to this file (.png or .svg)");
  std::string names;
  for (const auto& n : policy_names()) names += (names.empty() ? "" : ",") + n;
  cmd->add_option("--policies", args->policies,
                  "policies to run on the same scenarios, comma-separated, from " + names + " (default: eisp)")
      ->delimiter(',')
      ->expected(1, -1);
  // --seed is the base seed (planner seeds are per scenario); --policies replaces --policy.
  args->flags.add_to(*cmd, /*with_seed=*/false, /*with_policy=*/false);
  cmd->callback([args] { run(*args); });
}

}  // namespace eisp::cli
