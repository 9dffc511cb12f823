// results.csv against spreadsheets: a case name that is a formula (`=cmd|' /C calc'!A0`) is
// neutralised with a leading apostrophe, quoting follows RFC 4180, and the file parses back
// (with a small RFC 4180 reader here, since eisp itself reads results.json) to the same rows.
// Case names are the only text that reaches the CSV: symbol names never do.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_support.h"
#include "eisp/evaluation/evaluation.h"

namespace eisp {
namespace {

namespace fs = std::filesystem;

const std::string kFormula = "=cmd|' /C calc'!A0";

// RFC 4180 section 2: records end in a line break; a field is quoted when it holds a comma, a
// quote or a line break, and a quote inside it is doubled.
std::vector<std::vector<std::string>> parse_csv(const std::string& text) {
  std::vector<std::vector<std::string>> records(1);
  std::string field;
  bool quoted = false, was_quoted = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char ch = text[i];
    if (quoted) {
      if (ch == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (ch == '"') {
        quoted = false;
      } else {
        field += ch;
      }
    } else if (ch == '"' && field.empty() && !was_quoted) {
      quoted = was_quoted = true;
    } else if (ch == ',' || ch == '\n') {
      records.back().push_back(field);
      field.clear();
      was_quoted = false;
      if (ch == '\n') records.emplace_back();
    } else {
      field += ch;
    }
  }
  EXPECT_FALSE(quoted) << "unterminated quoted field";
  if (records.back().empty()) records.pop_back();
  return records;
}

// What the writer's apostrophe rule asks of a reader: drop one leading apostrophe.
std::string unprefixed(const std::string& field) {
  return !field.empty() && field.front() == '\'' ? field.substr(1) : field;
}

struct ParsedRow {
  std::string case_name;
  ScenarioRow row;
};

// The CSV back into rows, column by column as rows_csv writes them; checks the grid columns
// against the cases on the way.
std::vector<ParsedRow> rows_from_csv(const std::string& text, const std::vector<EvaluationCase>& cases) {
  const auto records = parse_csv(text);
  EXPECT_FALSE(records.empty());
  std::vector<ParsedRow> out;
  for (std::size_t i = 1; i < records.size(); ++i) {
    const auto& f = records[i];
    EXPECT_EQ(f.size(), records[0].size()) << "record " << i;
    if (f.size() != 22) continue;
    ParsedRow p;
    ScenarioRow& r = p.row;
    r.case_index = std::stoi(f[0]) - 1;
    p.case_name = unprefixed(f[1]);
    const GeneratorCase& grid = cases.at(static_cast<std::size_t>(r.case_index)).grid;
    EXPECT_EQ(f[2], std::to_string(grid.rows));
    EXPECT_EQ(f[3], std::to_string(grid.cols));
    EXPECT_EQ(f[4], std::to_string(grid.energy));
    EXPECT_EQ(f[5], std::to_string(grid.targets));
    r.index = std::stoi(f[6]);
    r.seed = std::stoull(f[7]);
    r.policy = unprefixed(f[8]);
    r.targets_present = std::stoi(f[9]);
    r.fi_serviced = std::stoi(f[10]);
    r.fi_reward = std::stod(f[11]);
    r.fi_energy_used = std::stoi(f[12]);
    r.serviced = std::stoi(f[13]);
    r.reward = std::stod(f[14]);
    r.energy_used = std::stoi(f[15]);
    r.moves = std::stoi(f[16]);
    r.reached_goal = f[17] == "true";
    r.simulated = f[18] == "true";
    if (!f[19].empty()) r.service_energy = std::stoi(f[19]);
    EXPECT_DOUBLE_EQ(std::stod(f[20]), r.fi_reward - r.reward);
    r.unproven_steps = std::stoi(f[21]);
    out.push_back(p);
  }
  return out;
}

TEST(ReportCsv, FormulaNamesAreNeutralisedAndParseBackToTheSameRows) {
  const std::vector<std::string> names = {
      kFormula, "+1",       "-2 + 3",     "@SUM(A1:A9)", "'already quoted",
      "\ttab",  "a, \"b\"", "two\nlines", "plain",       "\u00e9t\u00e9 \U0001F996"};
  Evaluation ev;
  for (std::size_t i = 0; i < names.size(); ++i) {
    ev.cases.push_back({names[i], {4 + static_cast<int>(i), 5, 15 + static_cast<int>(i), 3}, std::nullopt});
    ScenarioRow r;
    r.case_index = static_cast<int>(i);
    r.index = static_cast<int>(i % 3);
    r.seed = 1000 + i;
    r.targets_present = 3;
    r.fi_serviced = 2;
    r.fi_reward = 13.5 + static_cast<double>(i);
    r.fi_energy_used = 14;
    r.serviced = 1;
    r.reward = 8;
    r.energy_used = 12;
    r.moves = 9;
    r.reached_goal = i % 2 == 0;
    r.simulated = i % 3 != 0;
    r.service_energy = 4;
    r.unproven_steps = static_cast<int>(i % 2);
    ev.rows.push_back(r);
  }
  const std::string csv = rows_csv(ev);
  const auto records = parse_csv(csv);
  ASSERT_EQ(records.size(), names.size() + 1);
  // No text field starts a formula, the apostrophe-led name included (it gets its own prefix).
  for (std::size_t i = 1; i < records.size(); ++i) {
    const std::string& field = records[i][1];
    ASSERT_FALSE(field.empty());
    EXPECT_EQ(std::string("=+-@\t\r").find(field.front()), std::string::npos) << field;
  }
  EXPECT_EQ(records[1][1], "'" + kFormula);
  EXPECT_EQ(records[5][1], "''already quoted");
  EXPECT_EQ(records[9][1], "plain");
  // Quoted exactly where RFC 4180 needs it.
  EXPECT_NE(csv.find(",\"a, \"\"b\"\"\","), std::string::npos) << csv;
  EXPECT_NE(csv.find(",\"two\nlines\","), std::string::npos) << csv;
  EXPECT_NE(csv.find(",'" + kFormula + ","), std::string::npos) << csv;

  const auto parsed = rows_from_csv(csv, ev.cases);
  ASSERT_EQ(parsed.size(), ev.rows.size());
  for (std::size_t i = 0; i < parsed.size(); ++i) {
    EXPECT_EQ(parsed[i].case_name, names[i]);
    EXPECT_EQ(parsed[i].row, ev.rows[i]) << "row " << i;
  }
}

// The real path: a case file whose case is named like a formula, through `eisp evaluate`.
TEST(ReportCsv, EvaluateWritesAFormulaCaseNameNeutralised) {
  const fs::path dir = fs::temp_directory_path() / ("eisp_report_csv_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path cases = dir / "cases.json";
  std::ofstream(cases)
      << nlohmann::json{{"cases", {{{"name", kFormula}, {"rows", 4}, {"cols", 4}, {"energy", 12}, {"targets", 2}}}}}
             .dump();
  const auto r = test::run_eisp("evaluate --cases '" + cases.string() + "' --scenarios 2 --jobs 1 --out '" +
                                (dir / "out").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // The Markdown table keeps the name in its cell: its '|' is escaped.
  EXPECT_NE(r.out.find("| =cmd\\|' /C calc'!A0 | 4 x 4 |"), std::string::npos) << r.out;
  const std::string csv = test::read_text((dir / "out" / "results.csv").string());
  const auto records = parse_csv(csv);
  ASSERT_EQ(records.size(), 3u) << csv;
  EXPECT_EQ(records[0][1], "case_name");
  const std::vector<EvaluationCase> read = read_cases(cases.string());
  const auto parsed = rows_from_csv(csv, read);
  ASSERT_EQ(parsed.size(), 2u);
  for (std::size_t i = 0; i < parsed.size(); ++i) {
    EXPECT_EQ(records[i + 1][1], "'" + kFormula);
    EXPECT_EQ(parsed[i].case_name, kFormula);
    EXPECT_EQ(parsed[i].row.index, static_cast<int>(i));
    EXPECT_TRUE(parsed[i].row.reached_goal);
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace eisp
