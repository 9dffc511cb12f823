// End-to-end: the eisp binary on the Mars scenario.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <vector>

#include "cli_support.h"
#include "scratch_dir.h"

namespace eisp {
namespace {

const std::string kMars = std::string(EISP_SCENARIOS) + "/mars.json";

TEST(Cli, RunMarsEndsAtTheDockAndWritesATrace) {
  const auto trace = std::filesystem::temp_directory_path() / "eisp_cli_trace.json";
  std::filesystem::remove(trace);
  const auto r = test::run_eisp("run " + kMars + " --trace " + trace.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("reached the goal"), std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(test::read_text(trace.string()));
  EXPECT_EQ(j["steps"].back()["cell"], nlohmann::json::array({7, 6}));
  EXPECT_TRUE(j["result"]["reached_goal"].get<bool>());
  // SPEC §5: the energies are the robot's at each cell; at the start all of E_eps and E_kappa.
  const auto& first = j["steps"][0];
  EXPECT_EQ(first["motion_energy_left"], 17);
  EXPECT_EQ(first["service_energy_left"], 5);
  EXPECT_EQ(first["energy_left"], 22);
  for (const auto& step : j["steps"])
    EXPECT_EQ(step["energy_left"], step["motion_energy_left"].get<int>() + step["service_energy_left"].get<int>());
  const auto& last = j["steps"].back();
  EXPECT_EQ(last["motion_energy_left"], 17 - j["result"]["motion_energy_used"].get<int>());
  EXPECT_EQ(last["energy_left"],
            22 - j["result"]["motion_energy_used"].get<int>() - j["result"]["service_energy_used"].get<int>());
  EXPECT_EQ(j["policy"]["name"], "eisp");
  std::filesystem::remove(trace);
}

TEST(Cli, RunSummarisesThePlansStatuses) {
  // Every step of the Mars mission is proven (README: 17 steps, t = 0-16).
  const auto proven = test::run_eisp("run " + kMars + " --quiet");
  ASSERT_EQ(proven.exit_code, 0) << proven.err;
  EXPECT_NE(proven.out.find("\nplanning: 17 steps; 17 optimal\n"), std::string::npos) << proven.out;

  // A node limit of 30 stops some steps: the line is the trace's statuses and largest gap.
  const auto trace = std::filesystem::temp_directory_path() / "eisp_cli_summary_trace.json";
  const auto r = test::run_eisp("run " + kMars + " --quiet --node-limit 30 --threads 1 --trace " + trace.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(test::read_text(trace.string()));
  std::filesystem::remove(trace);
  int planned = 0, optimal = 0, stopped = 0, widest_t = -1;
  double widest = -1;
  for (const auto& step : j["steps"]) {
    if (step["status"].is_null()) continue;  // the goal
    ++planned;
    if (step["status"] == "optimal") {
      ++optimal;
      continue;
    }
    EXPECT_EQ(step["status"], "node_limit");
    ++stopped;
    const double gap = (step["bound"].get<double>() - step["objective"].get<double>()) / step["bound"].get<double>();
    if (gap > widest) widest = gap, widest_t = step["t"].get<int>();
  }
  ASSERT_GT(optimal, 0);
  ASSERT_GT(stopped, 0);
  char expected[160];
  std::snprintf(expected, sizeof expected,
                "\nplanning: %d steps; %d optimal, %d node_limit; largest gap %.3f%% (t = %d)\n", planned, optimal,
                stopped, 100 * widest, widest_t);
  EXPECT_NE(r.out.find(expected), std::string::npos) << expected << r.out;

  // A policy that solves no coverage plan: its decisions cut short by time_per_step_s.
  const auto cut =
      test::run_eisp("run " + kMars + " --quiet --policy pomcp --simulations 1000000 --time-per-step-s 0.001");
  ASSERT_EQ(cut.exit_code, 0) << cut.err;
  EXPECT_EQ(cut.out.find("planning:"), std::string::npos) << cut.out;
  EXPECT_NE(cut.out.find("decisions cut short by the time limit\n"), std::string::npos) << cut.out;
}

TEST(Docs, OptionTableIsTheRegistry) {
  // docs/formats.md holds `eisp options` verbatim between its markers.
  const auto r = test::run_eisp("options");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string doc = test::read_text(std::string(EISP_DOCS) + "/formats.md");
  const std::string begin = "<!-- options: begin (eisp options) -->\n", end = "<!-- options: end -->";
  const auto b = doc.find(begin), e = doc.find(end);
  ASSERT_NE(b, std::string::npos);
  ASSERT_NE(e, std::string::npos);
  EXPECT_EQ(doc.substr(b + begin.size(), e - b - begin.size()), r.out)
      << "regenerate the table in docs/formats.md with `eisp options`";
}

TEST(Cli, VersionIsTheCMakeProjectVersion) {
  const auto r = test::run_eisp("--version");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, std::string("eisp ") + EISP_PROJECT_VERSION + "\n");
}

TEST(Cli, PlanJsonPrintsOneStepRecord) {
  const auto r = test::run_eisp("plan " + kMars + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["t"], 0);
  EXPECT_EQ(j["cell"], nlohmann::json::array({0, 0}));
  EXPECT_EQ(j["plan"][0], nlohmann::json::array({0, 0}));
  EXPECT_TRUE(j["proven_optimal"].get<bool>());
  EXPECT_EQ(j["knowledge"].size(), 8u);
}

TEST(Cli, MalformedFieldFailsNamingIt) {
  const auto bad = std::filesystem::temp_directory_path() / "eisp_cli_bad.json";
  auto doc = nlohmann::json::parse(test::read_text(kMars));
  doc["targets"]["Fossil"]["reward"] = -8;
  std::ofstream(bad) << doc.dump();
  const auto r = test::run_eisp("run " + bad.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.err, "eisp: error: targets.Fossil.reward: must be > 0\n");
  std::filesystem::remove(bad);
}

TEST(Cli, HelpAndUsage) {
  EXPECT_EQ(test::run_eisp("--help").exit_code, 0);
  const auto run_help = test::run_eisp("run --help");
  EXPECT_EQ(run_help.exit_code, 0);
  EXPECT_NE(run_help.out.find("--trace"), std::string::npos);
  EXPECT_NE(run_help.out.find("--time-limit-s"), std::string::npos);
  EXPECT_EQ(test::run_eisp("").exit_code, 2);
  EXPECT_EQ(test::run_eisp("run").exit_code, 2);
  EXPECT_EQ(test::run_eisp("run " + kMars + " --lambda 2").exit_code, 2);
}

// The cells of the Markdown table row of `out` that starts with `start`, trimmed (empty if none).
std::vector<std::string> table_row(const std::string& out, const std::string& start) {
  std::istringstream lines(out);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind(start, 0) != 0) continue;
    std::vector<std::string> cells;
    std::istringstream parts(line.substr(1));
    for (std::string cell; std::getline(parts, cell, '|');) {
      const auto first = cell.find_first_not_of(' '), last = cell.find_last_not_of(' ');
      cells.push_back(first == std::string::npos ? "" : cell.substr(first, last - first + 1));
    }
    return cells;
  }
  return {};
}

// The host's steal share, as `eisp bench` prints it ("%.1f%%": digits, a point, one digit and
// %) and at most 100%, or n/a off Linux.
bool steal_text(const std::string& text) {
  if (text == "n/a") return true;
  const auto digit = [](char c) { return c >= '0' && c <= '9'; };
  const std::size_t n = text.size();
  if (n < 4 || text[n - 1] != '%' || !digit(text[n - 2]) || text[n - 3] != '.' ||
      !std::all_of(text.begin(), text.end() - 3, digit))
    return false;
  return std::stod(text.substr(0, n - 1)) <= 100;
}

// The text of `out` between `before` and the next `until` (empty if `before` is not there).
std::string between(const std::string& out, const std::string& before, const std::string& until) {
  const auto from = out.find(before);
  if (from == std::string::npos) return "";
  const auto start = from + before.size();
  return out.substr(start, out.find(until, start) - start);
}

// bench --quick: bnb and CBC agree on every instance both solved, bnb proves every step, and the
// host's steal is reported (line and JSON field, a share in [0, 1]).
TEST(Bench, QuickAgreesWithCbcAndReportsTheHostSteal) {
  const auto json_path = test::scratch_dir("eisp_cli", "bench") / "bench.json";
  const auto r = test::run_eisp("bench --quick --repeats 1 --cbc-time-limit 5 --json " + json_path.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = nlohmann::json::parse(test::read_text(json_path.string()));
  int compared = 0;
  for (const auto& row : j["rows"]) {
    SCOPED_TRACE(row.dump());
    EXPECT_EQ(row["bnb_status"], "optimal");
    EXPECT_DOUBLE_EQ(row["objective"].get<double>(), row["bound"].get<double>());
    if (row.contains("cbc_capped") && !row["cbc_capped"].get<bool>()) {
      EXPECT_TRUE(row["agree"].get<bool>());
      ++compared;
    }
  }
  EXPECT_GE(compared, 2);                                            // the two paper instances of --quick at least
  EXPECT_NEAR(j["rows"][0]["objective"].get<double>(), 25.2, 1e-9);  // 4x4, as in docs/benchmarks.md
  if (!j["host_steal"].is_null()) {
    EXPECT_GE(j["host_steal"].get<double>(), 0.0);
    EXPECT_LE(j["host_steal"].get<double>(), 1.0);
  }
  EXPECT_TRUE(steal_text(between(r.out, "Host steal over the whole run: ", " of the CPU time"))) << r.out;
}

// bench --large --quick: the threads row (one and two threads prove the same plan), its host
// steal, the time-limit checks' lines with the slowest steps they saw, and the descent table.
TEST(Bench, LargeQuickProvesTheSamePlanOnOneAndTwoThreads) {
  const auto r = test::run_eisp("bench --large --quick --bnb-time-limit 5");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto header = table_row(r.out, "| grid | spare | pairs |");
  const auto row = table_row(r.out, "| 10x10 | 20 |");
  ASSERT_EQ(header.size(), 16u) << r.out;
  ASSERT_EQ(row.size(), header.size()) << r.out;
  EXPECT_EQ(header[11], "status 1 / 2");
  EXPECT_EQ(row[11], "optimal / optimal");
  EXPECT_EQ(row[12], row[13]);  // J 1, J 2
  EXPECT_EQ(row[14], "yes");    // same plan
  EXPECT_EQ(header[15], "host steal");
  EXPECT_TRUE(steal_text(row[15])) << row[15];
  const std::string slowest = between(r.out, "Time-limit check (200x200, 0.5 s): slowest step ", " ms");
  ASSERT_FALSE(slowest.empty()) << r.out;
  EXPECT_GT(std::stod(slowest), 0.0);
  // The MILP's model of the 100x100 world is built, and CBC runs to the limit (its root LP alone
  // takes longer) before its process is stopped: the step lasts its limit at least.
  const auto milp = table_row(r.out, "| 100x100 E=350 6 targets seed 3 (first steps) | milp |");
  ASSERT_EQ(milp.size(), 9u) << r.out;
  EXPECT_EQ(milp[3], "1");  // steps
  const std::string milp_slowest = between(r.out, "Time-limit check (100x100, milp, 2 s): slowest step ", " ms");
  ASSERT_FALSE(milp_slowest.empty()) << r.out;
  EXPECT_GE(std::stod(milp_slowest), 2000.0);
  // The descent table: the step proven with the first step's deflection and without it, the
  // ratio of their times, and (one step in --quick) a geometric mean equal to it.
  const auto descent_at = r.out.find("## Descent: hard first steps");
  ASSERT_NE(descent_at, std::string::npos) << r.out;
  const std::string descent = r.out.substr(descent_at);
  const auto descent_header = table_row(descent, "| grid | spare |");
  const auto deflected = table_row(descent, "| 10x10 | 20 |");
  ASSERT_EQ(descent_header.size(), 11u) << descent;
  ASSERT_EQ(deflected.size(), descent_header.size()) << descent;
  EXPECT_EQ(descent_header[2], "ms 0.7");
  EXPECT_EQ(deflected[5], "optimal");
  EXPECT_EQ(deflected[9], "optimal");
  EXPECT_EQ(deflected[4], "0.000%");
  const double ratio = std::stod(deflected[10]);
  EXPECT_NEAR(ratio, std::stod(deflected[6]) / std::stod(deflected[2]), 0.01 + 0.001 * ratio);
  EXPECT_EQ(between(descent, "Geometric mean of ms 0 / ms 0.7: ", "\n"), deflected[10]);
}

}  // namespace
}  // namespace eisp
