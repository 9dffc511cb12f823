// Bad input through the real `eisp run` binary: every row of the table in
// docs/errors.md is run and must give exactly its message and exit code and leave no trace file
// behind. The table is the one source of truth: this test reads it, so the two cannot disagree.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "cli_support.h"
#include "eisp/input_error.h"
#include "eisp/io/scenario_io.h"
#include "eisp/utf8_text.h"
#include "scratch_dir.h"

namespace eisp {
namespace {

namespace fs = std::filesystem;

const std::string kBad = std::string(EISP_TEST_DATA) + "/bad";
const std::string kTable = std::string(EISP_TEST_DATA) + "/../../docs/errors.md";
// A message cell ending in this is compared as a prefix (its tail depends on the machine).
const std::string kEllipsis = " \u2026";

struct ErrorRow {
  std::string file;  // in tests/data/bad
  std::string args;  // extra arguments of `eisp run`
  std::string what;  // the bad input, in words
  int exit_code = 0;
  std::string message;  // stderr after "eisp: error: ", <file> standing for the scenario path
  int line = 0;         // in docs/errors.md, for failure messages
};

void PrintTo(const ErrorRow& row, std::ostream* os) {
  *os << row.file << (row.args.empty() ? "" : " " + row.args);
}

std::string trim(std::string s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '`')) s.erase(s.begin());
  while (!s.empty() && (s.back() == ' ' || s.back() == '`')) s.pop_back();
  return s;
}

// Rows are the table lines whose first cell is a `file`; cells are separated by " | " (no
// message contains a '|').
std::vector<ErrorRow> table_rows() {
  std::ifstream in(kTable);
  std::vector<ErrorRow> rows;
  std::string text;
  for (int line = 1; std::getline(in, text); ++line) {
    if (text.rfind("| `", 0) != 0) continue;
    std::vector<std::string> cells;
    std::size_t at = 1;
    for (std::size_t bar; (bar = text.find('|', at)) != std::string::npos; at = bar + 1)
      cells.push_back(trim(text.substr(at, bar - at)));
    if (cells.size() != 5) {
      ADD_FAILURE() << kTable << ":" << line << ": expected 5 cells, got " << cells.size();
      continue;
    }
    rows.push_back({cells[0], cells[1], cells[2], std::stoi(cells[3]), cells[4], line});
  }
  return rows;
}

std::string quoted(const std::string& s) {
  return "'" + s + "'";
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t p = 0; (p = s.find(from, p)) != std::string::npos; p += to.size()) s.replace(p, from.size(), to);
  return s;
}

// A fresh empty directory for one test's output files (removed at exit).
fs::path scratch_dir(const std::string& name) {
  return test::scratch_dir("eisp_errors", name);
}

std::vector<std::string> files_in(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  return names;
}

// Bytes below 0x20 and DEL in text, not counting one newline that ends it.
int control_bytes_before_the_end(const std::string& text) {
  int n = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto b = static_cast<unsigned char>(text[i]);
    if ((b < 0x20 || b == 0x7F) && !(i + 1 == text.size() && b == '\n')) ++n;
  }
  return n;
}

std::string test_name(const testing::TestParamInfo<ErrorRow>& info) {
  std::string name = info.param.file == "." ? "directory" : info.param.file.substr(0, info.param.file.find('.'));
  if (!info.param.args.empty()) name += "_flag" + std::to_string(info.index);
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return name;
}

class ErrorTable : public testing::TestWithParam<ErrorRow> {};

TEST_P(ErrorTable, GivesTheMessageAndExitCodeAndNoTrace) {
  const ErrorRow& row = GetParam();
  const std::string path = kBad + "/" + row.file;
  const fs::path dir = scratch_dir("row" + std::to_string(row.line));
  const fs::path trace = dir / "trace.json";
  const auto r = test::run_eisp("run " + quoted(path) + " " + row.args + " --trace " + quoted(trace.string()));
  SCOPED_TRACE(kTable + ":" + std::to_string(row.line) + " (" + row.what + ")");
  EXPECT_EQ(r.exit_code, row.exit_code) << r.err;
  const std::string expected = "eisp: error: " + replace_all(row.message, "<file>", path);
  if (expected.size() > kEllipsis.size() && expected.ends_with(kEllipsis)) {
    const std::string prefix = expected.substr(0, expected.size() - kEllipsis.size());
    EXPECT_EQ(r.err.substr(0, prefix.size()), prefix);
  } else {
    EXPECT_EQ(r.err, expected + "\n");
  }
  // One message: a single line on stderr, and no control byte (C0 or DEL) but its final newline,
  // whatever the input held (the name rows hold ESC, BEL, CSI, DEL and a stray 0xFF).
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(control_bytes_before_the_end(r.err), 0) << r.err;
  // Neither the trace nor its temporary file was written.
  EXPECT_TRUE(files_in(dir).empty()) << files_in(dir).front();
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Docs, ErrorTable, testing::ValuesIn(table_rows()), test_name);

TEST(ErrorTableFiles, EveryBadFileHasARowAndEveryRowAFile) {
  std::set<std::string> in_table;
  for (const auto& row : table_rows()) in_table.insert(row.file);
  ASSERT_GT(in_table.size(), 40u);
  for (const auto& name : files_in(kBad)) {
    if (name == "base.json") continue;
    EXPECT_TRUE(in_table.count(name)) << "tests/data/bad/" << name << " has no row in docs/errors.md";
  }
  for (const auto& name : in_table) {
    if (name == "missing.json") {
      EXPECT_FALSE(fs::exists(kBad + "/" + name)) << "the missing-file row needs a file that does not exist";
      continue;
    }
    EXPECT_TRUE(fs::exists(kBad + "/" + name)) << "docs/errors.md lists " << name << ", which does not exist";
  }
}

// The control: every bad file is the base with one thing wrong, and the base itself runs.
TEST(ErrorTableFiles, TheBaseScenarioIsValid) {
  const auto r = test::run_eisp("run " + quoted(kBad + "/base.json") + " --quiet");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_NE(r.out.find("reached the goal"), std::string::npos) << r.out;
}

// A name may hold printable Unicode and layout characters such as U+202E (right-to-left
// override), which would reorder the terminal line around it: the step table prints it escaped.
TEST(TerminalNames, TheStepTablePrintsInvisibleLayoutCharactersEscaped) {
  const fs::path dir = scratch_dir("layout");
  std::string text = test::read_text(kBad + "/base.json");
  const std::string from = "\"Fossil\"", to = "\"Fossil\\u202ex\"";
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  const fs::path scenario = dir / "layout.json";
  std::ofstream(scenario) << text;
  const auto r = test::run_eisp("run " + quoted(scenario.string()) + " --service-energy 3");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // With E_kappa = 3 the mission services the Fossil given at [0, 2] on its way.
  EXPECT_NE(r.out.find("Fossil\\u202ex +8"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("\u202e"), std::string::npos) << "a raw U+202E reached the terminal";
  fs::remove_all(dir);
}

TEST(TerminalNames, EscapingWritesEveryControlAndStrayByteAsAnEscape) {
  using utf8::escape_for_terminal;
  EXPECT_EQ(escape_for_terminal("Rock"), "Rock");
  EXPECT_EQ(escape_for_terminal("pH<7 & \"x\" \u00e9 \U0001F996"), "pH<7 & \"x\" \u00e9 \U0001F996");
  EXPECT_EQ(escape_for_terminal("a\x1b]0;t\x07"
                                "b"),
            "a\\u001b]0;t\\u0007b");
  EXPECT_EQ(escape_for_terminal(std::string("\0\n\t\x7f", 4)), "\\u0000\\u000a\\u0009\\u007f");
  EXPECT_EQ(escape_for_terminal("\u009b31m\u202e\u2028"), "\\u009b31m\\u202e\\u2028");
  // Not UTF-8: a stray continuation byte, a truncated sequence, an overlong '/', a surrogate.
  EXPECT_EQ(escape_for_terminal("\x80|\xe2\x82|\xc0\xaf|\xed\xa0\x80"), "\\x80|\\xe2\\x82|\\xc0\\xaf|\\xed\\xa0\\x80");
  EXPECT_EQ(escape_for_terminal("\xf4\x90\x80\x80"), "\\xf4\\x90\\x80\\x80");  // above U+10FFFF
  // Once is enough: the output is printable ASCII or valid UTF-8 without controls.
  const std::string once = escape_for_terminal("\x1b[2J\xff\u0085");
  EXPECT_EQ(escape_for_terminal(once), once);
  const InputError e("refinement.root.a\x1b", "name \"a\x1b\"");
  EXPECT_EQ(std::string(e.what()), "refinement.root.a\\u001b: name \"a\\u001b\"");
  EXPECT_EQ(e.path(), "refinement.root.a\\u001b");
}

// What a name may hold (SPEC §5 scenario file; docs/errors.md): up to 64 code points of
// printable Unicode, '<', '&' and quotes included; not valid UTF-8 is refused even when the
// document was built in C++ (the JSON reader refuses it in files).
TEST(TerminalNames, NamesAreCheckedByCodePointsAndValidUtf8) {
  const nlohmann::json base = nlohmann::json::parse(test::read_text(kBad + "/base.json"));
  auto with_target = [&](const std::string& name) {
    std::string text = base.dump();
    const std::string from = "\"Fossil\"", to = nlohmann::json(name).dump();
    for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
      text.replace(at, from.size(), to);
    return nlohmann::json::parse(text);
  };
  std::string dinos;
  for (int i = 0; i < 64; ++i) dinos += "\U0001F996";  // 64 code points, 256 bytes
  for (const std::string& fine : {std::string("pH<7"), std::string("Fish &amp; \"Chips\" 'n'"), dinos}) {
    const Scenario s = scenario_from_json(with_target(fine));
    EXPECT_TRUE(std::any_of(s.targets.begin(), s.targets.end(), [&](const Target& t) { return t.symbol == fine; }))
        << fine;
  }
  try {
    scenario_from_json(with_target(dinos + "\U0001F996"));
    ADD_FAILURE() << "65 code points accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "refinement.levels.1.Rock");
    EXPECT_NE(std::string(e.what()).find("has 65 characters (Unicode code points), more than 64"), std::string::npos);
  }
  nlohmann::json bad = base;
  bad["refinement"]["root"]
     ["R\xff"
      "ck"] = 0.5;
  bad["refinement"]["root"].erase("Rock");
  try {
    scenario_from_json(bad);
    ADD_FAILURE() << "invalid UTF-8 accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "refinement.root: a child's name \"R\\xffck\" is not valid UTF-8");
  }
}

TEST(ExitCodes, FailingRunLeavesAnExistingTraceUntouched) {
  const fs::path dir = scratch_dir("untouched");
  const fs::path trace = dir / "trace.json";
  std::ofstream(trace) << "previous trace\n";
  const auto r = test::run_eisp("run " + quoted(kBad + "/probability_sum.json") + " --trace " + quoted(trace.string()));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(test::read_text(trace.string()), "previous trace\n");
  EXPECT_EQ(files_in(dir).size(), 1u);
  fs::remove_all(dir);
}

TEST(ExitCodes, UsageErrorsExitTwoWithAMessage) {
  const std::string base = quoted(kBad + "/base.json");
  for (const std::string& args :
       {std::string(""), std::string("run"), std::string("frobnicate"), "run " + base + " --no-such-flag",
        "run " + base + " --planner gurobi", "run " + base + " --lambda", "run " + base + " --time-limit-s soon"}) {
    SCOPED_TRACE("eisp " + args);
    const auto r = test::run_eisp(args);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_FALSE(r.err.empty());
  }
}

TEST(ExitCodes, HelpExitsZero) {
  for (const char* args : {"--help", "run --help", "plan --help"}) {
    SCOPED_TRACE(args);
    const auto r = test::run_eisp(args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << r.out;
  }
  EXPECT_NE(test::run_eisp("run --help").out.find("--trace"), std::string::npos);
}

// An output path that cannot be written is refused before the work (exit 2, one line naming
// the flag), for every command that writes files; nothing is written.
TEST(ExitCodes, UnwritableOutputPathsAreRefusedBeforeTheWork) {
  const fs::path dir = scratch_dir("unwritable");
  const std::string missing = (dir / "no_such_dir" / "out.json").string();
  const std::string file = (dir / "a_file").string();
  std::ofstream(file) << "x\n";
  const std::string scenario = quoted(kBad + "/base.json");
  const struct {
    std::string args, message;
  } cases[] = {
      {"run " + scenario + " --trace " + quoted(missing),
       "--trace: " + missing + ": the directory " + (dir / "no_such_dir").string() + " does not exist"},
      {"run " + scenario + " --trace " + quoted(dir.string()),
       "--trace: " + dir.string() + ": is a directory, not a file"},
      {"bench --quick --json " + quoted(missing),
       "--json: " + missing + ": the directory " + (dir / "no_such_dir").string() + " does not exist"},
      {"bench --quick --plot " + quoted((dir / "plot.pdf").string()),
       "--plot: '" + (dir / "plot.pdf").string() + "': picture files must end in .png or .svg"},
      {"evaluate --cases paper --scenarios 1 --out " + quoted(file + "/sub"),
       "--out: " + file + "/sub: " + file + " is not a directory"},
      {"generate --rows 4 --cols 4 --energy 10 --targets 1 --out " + quoted(missing),
       "--out: " + missing + ": the directory " + (dir / "no_such_dir").string() + " does not exist"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.args);
    const auto r = test::run_eisp(c.args);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(r.err, "eisp: error: " + c.message + "\n");
    EXPECT_EQ(r.out, "");  // refused before any work or output
  }
  EXPECT_EQ(files_in(dir), std::vector<std::string>{"a_file"});
  fs::remove_all(dir);
}

}  // namespace
}  // namespace eisp
