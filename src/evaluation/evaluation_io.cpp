// Evaluation results on disk: DIR/results.json (everything merge needs), DIR/results.csv (one
// row per scenario) and DIR/table.md; and the merge of shard directories into one evaluation.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <tuple>

#include "eisp/evaluation/evaluation.h"
#include "eisp/input_error.h"
#include "eisp/io/atomic_file.h"

namespace eisp {

using nlohmann::json;

namespace {

constexpr const char* kFormat = "eisp-evaluation";
constexpr int kVersion = 2;  // 2: a row per (scenario, policy)

ScenarioRow row_from_json(const json& j) {
  ScenarioRow r;
  r.case_index = j.at("case").get<int>() - 1;
  r.index = j.at("index").get<int>();
  r.seed = j.at("seed").get<std::uint64_t>();
  r.policy = j.at("policy").get<std::string>();
  r.targets_present = j.at("targets_present").get<int>();
  r.fi_serviced = j.at("fi_serviced").get<int>();
  r.fi_reward = j.at("fi_reward").get<double>();
  r.fi_energy_used = j.at("fi_energy_used").get<int>();
  r.serviced = j.at("serviced").get<int>();
  r.reward = j.at("reward").get<double>();
  r.energy_used = j.at("energy_used").get<int>();
  r.moves = j.at("moves").get<int>();
  r.reached_goal = j.at("reached_goal").get<bool>();
  r.simulated = j.at("simulated").get<bool>();
  if (!j.at("service_energy").is_null()) r.service_energy = j.at("service_energy").get<int>();
  r.unproven_steps = j.at("unproven_steps").get<int>();
  return r;
}

}  // namespace

json scenario_row_to_json(const ScenarioRow& r) {
  return {{"case", r.case_index + 1},
          {"index", r.index},
          {"seed", r.seed},
          {"policy", r.policy},
          {"targets_present", r.targets_present},
          {"fi_serviced", r.fi_serviced},
          {"fi_reward", r.fi_reward},
          {"fi_energy_used", r.fi_energy_used},
          {"serviced", r.serviced},
          {"reward", r.reward},
          {"energy_used", r.energy_used},
          {"moves", r.moves},
          {"reached_goal", r.reached_goal},
          {"simulated", r.simulated},
          {"service_energy", r.service_energy ? json(*r.service_energy) : json(nullptr)},
          {"regret", r.regret()},
          {"unproven_steps", r.unproven_steps}};
}

json evaluation_to_json(const Evaluation& ev) {
  json rows = json::array();
  for (const auto& r : ev.rows) rows.push_back(scenario_row_to_json(r));
  return {{"format", kFormat},
          {"version", kVersion},
          {"seed", ev.seed},
          {"scenarios", ev.scenarios},
          {"planner", ev.planner},
          {"policies", ev.policies},
          {"cases", cases_to_json(ev.cases).at("cases")},
          {"rows", rows}};
}

Evaluation evaluation_from_json(const json& document, const std::string& source) {
  if (!document.is_object() || document.value("format", "") != kFormat)
    throw InputError("", source + " is not an eisp evaluation result (results.json of `eisp evaluate --out`)");
  Evaluation ev;
  try {
    if (document.at("version").get<int>() != kVersion) throw InputError("version", source + ": unsupported version");
    ev.seed = document.at("seed").get<std::uint64_t>();
    ev.scenarios = document.at("scenarios").get<int>();
    ev.planner = document.at("planner").get<std::string>();
    ev.policies = document.at("policies").get<std::vector<std::string>>();
    ev.cases = cases_from_json(json{{"cases", document.at("cases")}});
    for (const auto& r : document.at("rows")) ev.rows.push_back(row_from_json(r));
  } catch (const json::exception& e) {
    throw InputError("", source + ": malformed evaluation result: " + e.what());
  }
  for (const auto& r : ev.rows)
    if (r.case_index < 0 || r.case_index >= static_cast<int>(ev.cases.size()) || r.index < 0 || r.index >= ev.scenarios)
      throw InputError("rows", source + ": a row names case " + std::to_string(r.case_index + 1) + " scenario " +
                                   std::to_string(r.index) + ", which the evaluation does not have");
  return ev;
}

void write_evaluation(const std::string& dir, const Evaluation& ev) {
  std::filesystem::create_directories(dir);
  const std::filesystem::path base(dir);
  write_file_atomic((base / "results.json").string(), evaluation_to_json(ev).dump(1) + "\n");
  write_file_atomic((base / "results.csv").string(), rows_csv(ev));
  write_file_atomic((base / "table.md").string(), markdown_table(ev));
}

Evaluation merge_evaluations(const std::vector<std::string>& dirs) {
  if (dirs.empty()) throw InputError("DIR", "no result directories given");
  Evaluation merged;
  std::set<std::pair<int, int>> seen;
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    const std::string file = (std::filesystem::path(dirs[i]) / "results.json").string();
    std::ifstream in(file);
    if (!in) throw InputError("", "cannot open " + file);
    json document;
    try {
      document = json::parse(in);
    } catch (const json::parse_error& e) {
      throw InputError("", file + ": invalid JSON: " + e.what());
    }
    Evaluation ev = evaluation_from_json(document, file);
    if (i == 0) {
      merged.cases = ev.cases;
      merged.scenarios = ev.scenarios;
      merged.seed = ev.seed;
      merged.planner = ev.planner;
      merged.policies = ev.policies;
    } else if (ev.cases != merged.cases || ev.scenarios != merged.scenarios || ev.seed != merged.seed ||
               ev.planner != merged.planner || ev.policies != merged.policies) {
      throw InputError("", file + " comes from a different evaluation than " + dirs[0] +
                               " (cases, --scenarios, --seed, planner options or --policies differ)");
    }
    std::set<std::pair<int, int>> here;
    for (const auto& r : ev.rows) here.insert({r.case_index, r.index});
    for (const auto& key : here)
      if (seen.count(key))
        throw InputError("", file + " repeats case " + std::to_string(key.first + 1) + " scenario " +
                                 std::to_string(key.second) + " (the same shard given twice?)");
    seen.insert(here.begin(), here.end());
    merged.rows.insert(merged.rows.end(), ev.rows.begin(), ev.rows.end());
  }
  const auto position = [&](const std::string& p) {
    return std::find(merged.policies.begin(), merged.policies.end(), p) - merged.policies.begin();
  };
  std::sort(merged.rows.begin(), merged.rows.end(), [&](const ScenarioRow& a, const ScenarioRow& b) {
    return std::tuple(a.case_index, a.index, position(a.policy)) <
           std::tuple(b.case_index, b.index, position(b.policy));
  });
  return merged;
}

}  // namespace eisp
