// The regret evaluation: regret >= 0 on many seeds, results independent of the thread count,
// shard + merge equal to one run, case files, aggregation, and the CLI end to end.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "eisp/evaluation/evaluation.h"
#include "eisp/evaluation/oracle.h"
#include "eisp/input_error.h"
#include "eisp/io/scenario_io.h"
#include "eisp/planning/energy_split.h"

namespace eisp {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("eisp_test_evaluation_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(dir);
  return dir;
}

std::vector<EvaluationCase> small_cases() {
  return {{"a", {4, 4, 15, 3}, PaperRow{2.8, 1.5, 9.6}},
          {"b", {5, 5, 17, 3}, std::nullopt},
          {"c", {4, 5, 16, 2}, std::nullopt}};
}

EvaluationConfig small_config(int jobs) {
  EvaluationConfig config;
  config.cases = small_cases();
  config.scenarios = 4;
  config.seed = 77;
  config.jobs = jobs;
  return config;
}

Evaluation as_evaluation(const EvaluationConfig& config, std::vector<ScenarioRow> rows) {
  return {config.cases, config.scenarios, config.seed, "bnb", config.policies, std::move(rows)};
}

TEST(Evaluation, FullInformationNeverLosesToEisp) {
  // With the drawn split and with all spare energy given to servicing (EISP services more).
  int eisp_serviced = 0;
  for (int i = 0; i < 40; ++i) {
    const GeneratorCase c = i % 2 ? GeneratorCase{4, 4, 15, 3} : GeneratorCase{5, 5, 17, 4};
    Scenario s = generate_scenario(c, 500 + static_cast<std::uint64_t>(i));
    if (i % 4 >= 2) s.planner.service_energy = s.energy - EnergySplit::compute(s).E_goal;
    const ScenarioRow row = evaluate_scenario(s, 0, i, 0).at(0);
    EXPECT_GE(row.regret(), -1e-9) << "scenario " << i;
    EXPECT_TRUE(row.simulated);
    EXPECT_TRUE(row.reached_goal);
    EXPECT_LE(row.energy_used, s.energy);
    EXPECT_LE(row.fi_energy_used, s.energy);
    eisp_serviced += row.serviced;
  }
  EXPECT_GT(eisp_serviced, 10);  // the check is not vacuous
}

TEST(Evaluation, SkippingUnserviceableMissionsChangesNoReward) {
  int skipped = 0;
  for (int i = 0; i < 20; ++i) {
    const Scenario s = generate_scenario({4, 4, 15, 3}, 900 + static_cast<std::uint64_t>(i));
    const ScenarioRow full = evaluate_scenario(s, 0, i, 0, {"eisp"}, true).at(0);
    const ScenarioRow quick = evaluate_scenario(s, 0, i, 0, {"eisp"}, false).at(0);
    EXPECT_EQ(full.reward, quick.reward);
    EXPECT_EQ(full.serviced, quick.serviced);
    EXPECT_EQ(full.fi_reward, quick.fi_reward);
    skipped += quick.simulated ? 0 : 1;
  }
  EXPECT_GT(skipped, 0);
}

TEST(Evaluation, SameResultsWhateverTheThreadCount) {
  const auto one = run_evaluation(small_config(1));
  const auto two = run_evaluation(small_config(2));
  const auto three = run_evaluation(small_config(3));
  ASSERT_EQ(one.size(), 12u);
  EXPECT_EQ(one, two);
  EXPECT_EQ(one, three);
  EXPECT_EQ(rows_csv(as_evaluation(small_config(1), one)), rows_csv(as_evaluation(small_config(2), two)));
  for (std::size_t i = 0; i < one.size(); ++i) {
    // Any row re-runs alone from its seed and a scenario file.
    const Scenario file =
        scenario_from_json(scenario_to_json(generate_scenario(small_cases()[i / 4].grid, one[i].seed)));
    EXPECT_EQ(evaluate_scenario(file, one[i].case_index, one[i].index, one[i].seed, {"eisp"}, false).at(0), one[i]);
    EXPECT_EQ(one[i].case_index, static_cast<int>(i / 4));
    EXPECT_EQ(one[i].index, static_cast<int>(i % 4));
    EXPECT_EQ(one[i].seed, scenario_seed(77, one[i].case_index, one[i].index));
  }
}

TEST(Evaluation, ShardsMergeIntoTheSingleRun) {
  const EvaluationConfig whole = small_config(2);
  const Evaluation single = as_evaluation(whole, run_evaluation(whole));
  std::vector<std::string> dirs;
  std::size_t total = 0;
  for (int i = 1; i <= 3; ++i) {
    EvaluationConfig part = small_config(1);
    part.shard = parse_shard(std::to_string(i) + "/3");
    const Evaluation ev = as_evaluation(part, run_evaluation(part));
    total += ev.rows.size();
    dirs.push_back(fresh_dir("shard" + std::to_string(i)).string());
    write_evaluation(dirs.back(), ev);
  }
  EXPECT_EQ(total, single.rows.size());
  const Evaluation merged = merge_evaluations({dirs[2], dirs[0], dirs[1]});
  EXPECT_EQ(merged.rows, single.rows);
  EXPECT_EQ(markdown_table(merged), markdown_table(single));
  EXPECT_EQ(rows_csv(merged), rows_csv(single));
  EXPECT_THROW(merge_evaluations({dirs[0], dirs[0]}), InputError);

  EvaluationConfig other = small_config(1);
  other.seed = 78;
  other.shard = parse_shard("1/3");
  const fs::path odd = fresh_dir("other");
  write_evaluation(odd.string(), as_evaluation(other, run_evaluation(other)));
  EXPECT_THROW(merge_evaluations({dirs[1], odd.string()}), InputError);
  for (const auto& d : dirs) fs::remove_all(d);
  fs::remove_all(odd);
}

TEST(Evaluation, ThePlannerDescriptionNamesTheOptionsThatDifferFromTheirDefaults) {
  PlannerOptions o;
  const std::string base = planner_description(o);
  EXPECT_EQ(base, "bnb lambda=0.5 exploration_reward=0.1 geometric_p=0.5 time_limit_s=10 node_limit=1e+12");
  o.horizon = 5;
  o.gap_tolerance = 0.01;
  o.service_rule = "value";
  o.threads = 3;  // (changes no proven plan: not named)
  EXPECT_EQ(planner_description(o), base + " horizon=5 gap_tolerance=0.01 service_rule=value");
}

TEST(Evaluation, ShardParsing) {
  EXPECT_EQ(parse_shard("2/5").index, 2);
  EXPECT_EQ(parse_shard("2/5").count, 5);
  for (const char* bad : {"0/3", "4/3", "1/0", "1-3", "1/3x", "", "a/b"})
    EXPECT_THROW(parse_shard(bad), InputError) << bad;
  // Every scenario lands in exactly one of N shards.
  for (int g = 0; g < 50; ++g) {
    int owners = 0;
    for (int i = 1; i <= 4; ++i) owners += Shard{i, 4}.holds(g) ? 1 : 0;
    EXPECT_EQ(owners, 1);
  }
}

TEST(Evaluation, CaseFiles) {
  EXPECT_EQ(read_cases(std::string(EISP_TEST_DATA) + "/../../cases/paper.json"), paper_cases());
  EXPECT_EQ(cases_from_json(cases_to_json(small_cases())), small_cases());
  auto field = [](const char* text) {
    try {
      cases_from_json(nlohmann::json::parse(text));
    } catch (const InputError& e) {
      return e.path();
    }
    return std::string("none");
  };
  EXPECT_EQ(field(R"({"cases": [{"rows": 4, "cols": 4, "energy": 15, "targets": 3}]})"), "none");
  EXPECT_EQ(field(R"({"cases": [{"rows": 4, "cols": 4, "energy": 15}]})"), "cases.0.targets");
  EXPECT_EQ(field(R"({"cases": [{"rows": 4, "cols": 4, "energy": 15, "targets": 3, "colour": 1}]})"), "cases.0.colour");
  EXPECT_EQ(field(R"({"cases": [{"rows": 4, "cols": 4, "energy": 2, "targets": 3}]})"), "cases.0.energy");
  EXPECT_EQ(field(R"({"cases": [{"rows": 4, "cols": 4, "energy": 15, "targets": 3, "paper": {"fi": 1}}]})"),
            "cases.0.paper.nii");
  EXPECT_EQ(field(R"({"cases": []})"), "cases");
}

TEST(Evaluation, SummaryStatistics) {
  Evaluation ev{small_cases(), 3, 1, "bnb", {"eisp"}, {}};
  for (int i = 0; i < 3; ++i) {
    ScenarioRow r;
    r.case_index = 0;
    r.index = i;
    r.fi_serviced = 2;
    r.fi_reward = 16;
    r.serviced = i;
    r.reward = 6.0 * i;  // regrets 16, 10, 4
    ev.rows.push_back(r);
  }
  const auto all = summarise(ev);
  ASSERT_EQ(all.size(), small_cases().size());
  ASSERT_EQ(all[0].size(), 1u);
  const CaseSummary s[2] = {all[0][0], all[1][0]};
  EXPECT_EQ(s[0].scenarios, 3);
  EXPECT_DOUBLE_EQ(s[0].regret, 10);
  EXPECT_DOUBLE_EQ(s[0].regret_std, 6);  // sample std of 16, 10, 4
  EXPECT_DOUBLE_EQ(s[0].regret_min, 4);
  EXPECT_DOUBLE_EQ(s[0].regret_max, 16);
  EXPECT_DOUBLE_EQ(s[0].serviced, 1);
  EXPECT_EQ(s[1].scenarios, 0);
  const std::string table = markdown_table(ev);
  EXPECT_NE(table.find("| a | 4 x 4 | 15 | 3 | 3 | eisp | 2.0 | 1.0 | 10.0 | 6.0 | 4 | 16 | 2.8 | 1.5 | 9.6 |"),
            std::string::npos)
      << table;
  EXPECT_NE(table.find("| b | 5 x 5 | 17 | 3 | 0 | eisp | - |"), std::string::npos) << table;
}

std::string run_cli(const std::string& arguments, int* status = nullptr) {
  const std::string command = std::string(EISP_BINARY) + " " + arguments + " 2>/dev/null";
  FILE* pipe = popen(command.c_str(), "r");
  std::string out;
  char buffer[4096];
  for (std::size_t n; (n = fread(buffer, 1, sizeof buffer, pipe)) > 0;) out.append(buffer, n);
  const int rc = pclose(pipe);
  if (status) *status = WEXITSTATUS(rc);
  return out;
}

TEST(EvaluationCli, JobsShardsAndMergeGiveOneTable) {
  const fs::path dir = fresh_dir("cli");
  fs::create_directories(dir);
  const std::string cases = (dir / "cases.json").string();
  std::ofstream(cases) << cases_to_json(small_cases()).dump();
  const std::string common = "evaluate --cases " + cases + " --scenarios 3 --seed 5";
  int status = -1;
  const std::string one = run_cli(common + " --jobs 1 --out " + (dir / "one").string(), &status);
  EXPECT_EQ(status, 0);
  EXPECT_EQ(run_cli(common + " --jobs 2"), one);
  EXPECT_NE(one.find("| a | 4 x 4 | 15 | 3 | 3 |"), std::string::npos) << one;
  run_cli(common + " --jobs 1 --shard 1/2 --out " + (dir / "s1").string());
  run_cli(common + " --jobs 1 --shard 2/2 --out " + (dir / "s2").string());
  EXPECT_EQ(run_cli("merge " + (dir / "s1").string() + " " + (dir / "s2").string()), one);
  std::ifstream csv(dir / "one" / "results.csv");
  std::stringstream buffer;
  buffer << csv.rdbuf();
  const std::string text = buffer.str();
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1 + 9);
  run_cli(common + " --shard 3/2", &status);
  EXPECT_EQ(status, 2);
  fs::remove_all(dir);
}

TEST(EvaluationCli, GenerateThenOracle) {
  const fs::path dir = fresh_dir("generate");
  fs::create_directories(dir);
  const std::string file = (dir / "s.json").string();
  int status = -1;
  run_cli("generate --rows 5 --cols 5 --energy 17 --targets 3 --seed 42 -o " + file, &status);
  ASSERT_EQ(status, 0);
  const Scenario s = read_scenario(file);
  const Scenario expected = generate_scenario({5, 5, 17, 3}, 42);
  EXPECT_EQ(s.environment_seed, expected.environment_seed);
  EXPECT_EQ(s.planner.seed, expected.planner.seed);
  const OracleResult direct = solve_full_information(expected, Environment::realise(expected));
  const auto printed = nlohmann::json::parse(run_cli("oracle --json " + file, &status));
  EXPECT_EQ(status, 0);
  EXPECT_EQ(printed.at("service_reward").get<double>(), direct.reward);
  EXPECT_EQ(printed.at("energy_used").get<int>(), direct.energy_used());
  EXPECT_EQ(printed.at("path").size(), direct.path.size());
  // The evaluation row of this seed is what `eisp run` of the file gives.
  const ScenarioRow row = evaluate_scenario(s, 0, 0, 42).at(0);
  std::ostringstream expect;
  expect << row.serviced << " target" << (row.serviced == 1 ? "" : "s") << " serviced, service reward " << row.reward
         << ";";
  EXPECT_NE(run_cli("run -q " + file).find(expect.str()), std::string::npos) << expect.str();
  run_cli("generate --rows 5 --cols 5 --energy 3 --targets 3", &status);
  EXPECT_EQ(status, 2);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace eisp
