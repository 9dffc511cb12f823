#include "eisp/io/scenario_io.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "eisp/input_error.h"
#include "eisp/model/environment.h"
#include "eisp/planning/planner.h"
#include "eisp/utf8_text.h"

namespace eisp {

using nlohmann::json;

namespace {

constexpr int kMaxSide = 100000;
// Worlds are refused up front when their estimated memory exceeds the smaller of this and 3/4 of
// the machine's physical memory, so that a too-large world fails with a message instead of
// being killed by the OOM killer half-way through building the product DAG.
constexpr double kMaxWorldBytes = 16.0 * 1024 * 1024 * 1024;
// Least energies are 32-bit sums of entering costs: keeping every sum of free-cell costs below
// this means Dijkstra and the product DAG never overflow.
constexpr long long kMaxCostSum = 1LL << 30;
// Rewards above this could overflow J (a sum over cells of rewards times N) to infinity.
constexpr double kMaxReward = 1e12;
// Longest symbol or target name, in Unicode code points (not bytes, not grapheme clusters).
constexpr std::size_t kMaxNameLength = 64;

std::string join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}
std::string join(const std::string& path, std::size_t i) {
  return join(path, std::to_string(i));
}

std::string type_name(const json& j) {
  if (j.is_number_integer() || j.is_number_unsigned()) return "an integer";
  if (j.is_number_float()) return "a number";
  const std::string name = j.type_name();
  return (name == "array" || name == "object" ? "an " : "a ") + name;
}

void expect(bool ok, const json& j, const std::string& path, const char* what) {
  if (!ok) throw InputError(path, std::string("expected ") + what + ", got " + type_name(j));
}

// Rejects keys not in `allowed` and returns obj (after checking it is an object).
const json& object(const json& j, const std::string& path, const std::vector<std::string>& allowed) {
  expect(j.is_object(), j, path, "an object");
  for (const auto& item : j.items()) {
    // A named copy, not a structured binding: clang 14 cannot capture bindings in lambdas.
    const std::string key = item.key();
    if (std::none_of(allowed.begin(), allowed.end(), [&](const std::string& a) { return key == a; })) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw InputError(join(path, key), "unknown key (allowed here: " + list + ")");
    }
  }
  return j;
}

const json& required(const json& obj, const std::string& path, const char* key) {
  if (!obj.contains(key)) throw InputError(join(path, key), "is missing");
  return obj.at(key);
}

long long integer(const json& j, const std::string& path, long long lo, long long hi) {
  if (j.is_number_float() && std::floor(j.get<double>()) == j.get<double>()) {
    // 3.0 is accepted as 3.
  } else {
    expect(j.is_number_integer() || j.is_number_unsigned(), j, path, "an integer");
  }
  const double v = j.get<double>();
  // The message prints the JSON text: casting an out-of-range double to an integer is undefined.
  if (!(v >= static_cast<double>(lo) && v <= static_cast<double>(hi)))
    throw InputError(path, j.dump() + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return static_cast<long long>(v);
}

double number(const json& j, const std::string& path) {
  expect(j.is_number(), j, path, "a number");
  return j.get<double>();
}

Cell cell(const json& j, const std::string& path, int rows, int cols) {
  expect(j.is_array(), j, path, "a [row, col] pair");
  if (j.size() != 2) throw InputError(path, "expected a [row, col] pair, got " + std::to_string(j.size()) + " values");
  const int r = static_cast<int>(integer(j[0], join(path, 0), INT32_MIN, INT32_MAX));
  const int c = static_cast<int>(integer(j[1], join(path, 1), INT32_MIN, INT32_MAX));
  if (r < 0 || r >= rows || c < 0 || c >= cols)
    throw InputError(path, "[" + std::to_string(r) + ", " + std::to_string(c) + "] is outside the " +
                               std::to_string(rows) + "x" + std::to_string(cols) + " grid");
  return {r, c};
}

struct GridSize {
  int rows = 0;
  int cols = 0;
  double cells() const { return static_cast<double>(rows) * cols; }
};

// The grid's size alone, so that a world too large for memory is refused before its arrays
// are allocated.
GridSize read_grid_size(const json& j) {
  object(j, "grid", {"rows", "cols", "blocked", "cost"});
  GridSize size;
  size.rows = static_cast<int>(integer(required(j, "grid", "rows"), "grid.rows", 1, kMaxSide));
  size.cols = static_cast<int>(integer(required(j, "grid", "cols"), "grid.cols", 1, kMaxSide));
  if (size.cells() > 1e8)
    throw InputError("grid",
                     std::to_string(static_cast<long long>(size.cells())) + " cells is more than the 1e8 supported");
  return size;
}

Grid read_grid(const json& j, GridSize size) {
  const int rows = size.rows, cols = size.cols;
  const std::size_t n = static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols);
  std::vector<std::uint8_t> blocked(n, 0);
  if (j.contains("blocked") && !j["blocked"].is_null()) {
    const json& b = j["blocked"];
    expect(b.is_array(), b, "grid.blocked", "an array of [row, col] pairs");
    for (std::size_t i = 0; i < b.size(); ++i) {
      const Cell c = cell(b[i], join("grid.blocked", i), rows, cols);
      auto& slot = blocked[static_cast<std::size_t>(c.row) * cols + c.col];
      if (slot)
        throw InputError(join("grid.blocked", i),
                         "duplicate cell [" + std::to_string(c.row) + ", " + std::to_string(c.col) + "]");
      slot = 1;
    }
  }
  std::vector<int> cost(n, 1);
  if (j.contains("cost") && !j["cost"].is_null()) {
    const json& c = j["cost"];
    expect(c.is_array(), c, "grid.cost", "null or a rows x cols array of integers");
    long long cost_sum = 0;
    if (static_cast<int>(c.size()) != rows)
      throw InputError("grid.cost", "has " + std::to_string(c.size()) + " rows, expected " + std::to_string(rows));
    for (int r = 0; r < rows; ++r) {
      const std::string rp = join("grid.cost", r);
      expect(c[r].is_array(), c[r], rp, "an array of integers");
      if (static_cast<int>(c[r].size()) != cols)
        throw InputError(rp, "has " + std::to_string(c[r].size()) + " columns, expected " + std::to_string(cols));
      for (int k = 0; k < cols; ++k) {
        const std::size_t x = static_cast<std::size_t>(r) * cols + k;
        // The cost of a blocked cell is ignored (SPEC §6).
        if (blocked[x]) continue;
        const long long v = integer(c[r][k], join(rp, k), INT32_MIN, INT32_MAX);
        if (v < 1) throw InputError(join(rp, k), "entering cost " + std::to_string(v) + " is below 1");
        if (v > 1'000'000) throw InputError(join(rp, k), "entering cost " + std::to_string(v) + " is above 1000000");
        cost[x] = static_cast<int>(v);
        cost_sum += v;
      }
    }
    if (cost_sum > kMaxCostSum)
      throw InputError("grid.cost", "the entering costs of the free cells sum to " + std::to_string(cost_sum) +
                                        ", more than " + std::to_string(kMaxCostSum) +
                                        " (energies are 32-bit integers)");
  }
  return Grid(rows, cols, std::move(blocked), std::move(cost));
}

// A symbol or target name: non-empty, valid UTF-8, at most kMaxNameLength code points and no C0,
// DEL or C1 control character. Printable Unicode, '<', '&' and quotes are allowed: the replay
// page writes names as text, never as markup, and the terminal gets them escaped. `path` is the
// object holding the name, `what` says whose name it is ("a child").
void check_name(const std::string& name, const std::string& path, const std::string& what) {
  if (name.empty()) throw InputError(path, what + " has an empty name");
  const std::string quoted = what + "'s name \"" + name + "\"";
  std::size_t length = 0;
  for (std::size_t at = 0; at < name.size(); ++length) {
    const utf8::Decoded d = utf8::decode_at(name, at);
    if (d.bytes == 0) throw InputError(path, quoted + " is not valid UTF-8");
    if (utf8::is_control(d.code_point)) {
      char code[16];
      std::snprintf(code, sizeof code, "U+%04X", static_cast<unsigned>(d.code_point));
      throw InputError(path, quoted + " holds the control character " + code +
                                 " (names may not hold C0, DEL or C1 control characters)");
    }
    at += d.bytes;
  }
  if (length > kMaxNameLength)
    throw InputError(path, quoted + " has " + std::to_string(length) + " characters (Unicode code points), more than " +
                               std::to_string(kMaxNameLength));
}

Refinement::ChildMap read_children(const json& j, const std::string& path) {
  expect(j.is_object(), j, path, "an object of child symbols and probabilities");
  Refinement::ChildMap children;
  for (const auto& [name, p] : j.items()) {
    check_name(name, path, "a child");
    children[name] = number(p, join(path, name));
  }
  return children;
}

Refinement read_refinement(const json& j) {
  object(j, "refinement", {"root", "levels"});
  const auto root = read_children(required(j, "refinement", "root"), "refinement.root");
  Refinement::LevelMap levels;
  if (j.contains("levels")) {
    const json& l = j["levels"];
    expect(l.is_object(), l, "refinement.levels", "an object keyed by level");
    for (const auto& [key, symbols] : l.items()) {
      const std::string path = join("refinement.levels", key);
      int d = 0;
      std::size_t used = 0;
      try {
        d = std::stoi(key, &used);
      } catch (...) {
        used = 0;
      }
      // "01" or " 1" would silently merge with "1": only the plain spelling is a level key.
      if (used != key.size() || key.empty() || std::to_string(d) != key)
        throw InputError(path, "level keys must be integers such as \"1\"");
      expect(symbols.is_object(), symbols, path, "an object of symbols");
      for (const auto& [name, children] : symbols.items()) {
        check_name(name, path, "a symbol");
        levels[d][name] = read_children(children, join(path, name));
      }
      if (symbols.empty()) throw InputError(path, "has no symbols");
    }
  }
  return Refinement::build(root, levels);
}

std::vector<Target> read_targets(const json& j, const Refinement& refinement) {
  expect(j.is_object(), j, "targets", "an object of target symbols");
  if (j.empty()) throw InputError("targets", "at least one target is needed");
  std::vector<Target> targets;
  for (const auto& [name, t] : j.items()) {
    check_name(name, "targets", "a target");
    const std::string path = join("targets", name);
    object(t, path, {"reward", "service_energy"});
    Target target;
    target.symbol = name;
    const auto leaf = refinement.find(0, name);
    if (!leaf) throw InputError(path, "\"" + name + "\" is not a level-0 symbol of the refinement");
    target.node = *leaf;
    target.reward = number(required(t, path, "reward"), join(path, "reward"));
    if (!(target.reward > 0)) throw InputError(join(path, "reward"), "must be > 0");
    if (!(target.reward <= kMaxReward))
      throw InputError(join(path, "reward"), "must be at most 1e12 (larger rewards could overflow the objective)");
    target.service_energy = static_cast<int>(
        integer(required(t, path, "service_energy"), join(path, "service_energy"), INT32_MIN, INT32_MAX));
    if (target.service_energy <= 0) throw InputError(join(path, "service_energy"), "must be > 0");
    targets.push_back(std::move(target));
  }
  return targets;
}

void read_environment(const json& j, Scenario& s) {
  object(j, "environment", {"seed", "cells"});
  if (j.contains("seed"))
    s.environment_seed = static_cast<std::uint64_t>(integer(j["seed"], "environment.seed", 0, 9007199254740991LL));
  if (!j.contains("cells")) return;
  const json& cells = j["cells"];
  expect(cells.is_array(), cells, "environment.cells", "an array");
  std::map<CellId, std::size_t> seen;  // cell -> index of the entry that gave it
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const std::string path = join("environment.cells", i);
    object(cells[i], path, {"cell", "symbol", "chain"});
    CellSpec spec;
    spec.cell = cell(required(cells[i], path, "cell"), join(path, "cell"), s.grid.rows(), s.grid.cols());
    const CellId x = s.grid.id(spec.cell);
    if (s.grid.blocked(x))
      throw InputError(join(path, "cell"), "[" + std::to_string(spec.cell.row) + ", " + std::to_string(spec.cell.col) +
                                               "] is a blocked cell");
    if (const auto [at, fresh] = seen.emplace(x, i); !fresh)
      throw InputError(join(path, "cell"), "duplicate cell [" + std::to_string(spec.cell.row) + ", " +
                                               std::to_string(spec.cell.col) + "] (also given by environment.cells." +
                                               std::to_string(at->second) + ")");
    const bool has_symbol = cells[i].contains("symbol"), has_chain = cells[i].contains("chain");
    if (has_symbol == has_chain) throw InputError(path, "give exactly one of \"symbol\" and \"chain\"");
    if (has_symbol) {
      const json& sym = cells[i]["symbol"];
      expect(sym.is_string(), sym, join(path, "symbol"), "a string");
      spec.symbol = sym.get<std::string>();
      if (!s.refinement.find(0, *spec.symbol))
        throw InputError(join(path, "symbol"), "\"" + *spec.symbol + "\" is not a level-0 symbol");
    } else {
      const json& ch = cells[i]["chain"];
      expect(ch.is_array(), ch, join(path, "chain"), "an array of symbols");
      std::vector<std::string> names;
      for (std::size_t k = 0; k < ch.size(); ++k) {
        expect(ch[k].is_string(), ch[k], join(join(path, "chain"), k), "a string");
        names.push_back(ch[k].get<std::string>());
      }
      resolve_chain(s.refinement, names, join(path, "chain"));  // validates now
      spec.chain = std::move(names);
    }
    s.cells.push_back(std::move(spec));
  }
}

void read_planner(const json& j, PlannerOptions& o) {
  // The keys in the order of the option tables, energy_split where geometric_p would be.
  std::vector<std::string> keys;
  for (const auto& option : numeric_options())
    keys.push_back(std::string(option.key) == "geometric_p" ? "energy_split" : option.key);
  for (const auto& option : choice_options()) keys.push_back(option.key);
  object(j, "planner", keys);
  for (const auto& option : numeric_options()) {
    if (std::string(option.key) == "geometric_p" || !j.contains(option.key)) continue;
    const std::string path = join("planner", option.key);
    const double v = number(j[option.key], path);
    check_option(option, v, path);
    o.*option.field = v;
  }
  for (const auto& option : choice_options()) {
    if (!j.contains(option.key)) continue;
    const std::string path = join("planner", option.key);
    expect(j[option.key].is_string(), j[option.key], path, "a string");
    const auto name = j[option.key].get<std::string>();
    check_choice(option, name, path);
    o.*option.field = name;
  }
  if (j.contains("energy_split")) {
    const json& e = object(j["energy_split"], "planner.energy_split", {"geometric_p", "service_energy"});
    if (e.contains("geometric_p") && e.contains("service_energy"))
      throw InputError("planner.energy_split", "give geometric_p or service_energy, not both");
    if (e.contains("geometric_p")) {
      const double v = number(e["geometric_p"], "planner.energy_split.geometric_p");
      check_option(numeric_option("geometric_p"), v, "planner.energy_split.geometric_p");
      o.geometric_p = v;
    }
    if (e.contains("service_energy"))
      o.service_energy =
          static_cast<int>(integer(e["service_energy"], "planner.energy_split.service_energy", 0, INT32_MAX));
  }
}

CellId free_cell(const json& root, const char* key, const Grid& grid) {
  const Cell c = cell(required(root, "", key), key, grid.rows(), grid.cols());
  if (grid.blocked(grid.id(c)))
    throw InputError(key, "[" + std::to_string(c.row) + ", " + std::to_string(c.col) + "] is a blocked cell");
  return grid.id(c);
}

// Memory a mission on this world could need, from its size alone (an upper bound: blocked cells
// and the pruning of the product DAG only make it smaller). Mirrors the layouts of
// ProductDag (index table, per-node arrays, at most four successors), the bnb tables (five
// doubles per node, terms per cell), Coverage (one term per cell seen) and the per-cell state.
double world_bytes(GridSize size, int energy, int D) {
  const double cells = size.cells();
  const double slots = cells * (energy + 1.0);
  const double dag = slots * (4.0 + 3 * 4.0 + 4 * 4.0);
  const double planner = slots * 5 * 8.0;
  const double seen = std::min(2.0 * D * D + 2.0 * D + 1, cells);
  const double terms = cells * seen * (16.0 + 5.0);
  // bnb: 20 moves per cell (direction in, direction before), each with its gain, offsets and
  // credited levels (at most one per cell seen, about 2D + 1 in practice); per-level arrays.
  const double moves = cells * 20 * (8.0 + 4.0 + 4.0 * std::min(2.0 * D + 1, seen));
  const double per_cell = cells * (64.0 + 16.0 * (D + 1.0) + 40.0 * (D + 2.0));
  return dag + planner + terms + moves + per_cell;
}

double memory_limit_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page <= 0) return kMaxWorldBytes;
  return std::min(kMaxWorldBytes, 0.75 * static_cast<double>(pages) * static_cast<double>(page));
}

void check_world_size(GridSize size, int energy, int D) {
  const double bytes = world_bytes(size, energy, D), limit = memory_limit_bytes();
  if (bytes <= limit) return;
  constexpr double kGiB = 1024.0 * 1024 * 1024;
  std::ostringstream out;
  out.precision(3);
  out << "a " << size.rows << "x" << size.cols << " grid with energy " << energy << " and D = " << D
      << " would need about " << bytes / kGiB
      << " GiB of memory for the product DAG and the planner, over the limit of " << limit / kGiB << " GiB";
  throw InputError("energy", out.str());
}

// nlohmann::json keeps the last of repeated keys silently; a scenario must not say two things
// about one field, so a second pass over the text finds repeats and names them.
class DuplicateKeyFinder : public nlohmann::json_sax<json> {
 public:
  std::string duplicate;  // path of the first repeated key

  bool null() override { return value(); }
  bool boolean(bool) override { return value(); }
  bool number_integer(number_integer_t) override { return value(); }
  bool number_unsigned(number_unsigned_t) override { return value(); }
  bool number_float(number_float_t, const string_t&) override { return value(); }
  bool string(string_t&) override { return value(); }
  bool binary(binary_t&) override { return value(); }
  bool start_object(std::size_t) override { return open(true); }
  bool end_object() override { return close(); }
  bool start_array(std::size_t) override { return open(false); }
  bool end_array() override { return close(); }
  bool key(string_t& k) override {
    Frame& f = frames_.back();
    if (!f.keys.insert(k).second) {
      duplicate = join(path(), k);
      return false;
    }
    f.key = k;
    return true;
  }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override { return false; }

 private:
  struct Frame {
    bool is_object = false;
    std::string name;  // this container's path component
    std::set<std::string> keys;
    std::string key;        // the member being read (objects)
    std::size_t count = 0;  // elements so far (arrays)
  };
  std::vector<Frame> frames_;

  std::string child_name() {
    if (frames_.empty()) return "";
    Frame& f = frames_.back();
    return f.is_object ? f.key : std::to_string(f.count++);
  }
  bool value() {
    child_name();  // advances an array's element count
    return true;
  }
  bool open(bool is_object) {
    Frame f;
    f.is_object = is_object;
    f.name = child_name();
    frames_.push_back(std::move(f));
    return true;
  }
  bool close() {
    frames_.pop_back();
    return true;
  }
  std::string path() const {
    std::string p;
    for (std::size_t i = 1; i < frames_.size(); ++i) p = join(p, frames_[i].name);
    return p;
  }
};

void check_duplicate_keys(std::string_view text) {
  DuplicateKeyFinder finder;
  json::sax_parse(text, &finder);
  if (!finder.duplicate.empty()) throw InputError(finder.duplicate, "duplicate key (each key may be given once)");
}

}  // namespace

Scenario scenario_from_json(const json& doc) {
  if (!doc.is_object()) throw InputError("", "a scenario must be a JSON object, got " + type_name(doc));
  object(doc, "",
         {"description", "grid", "start", "goal", "energy", "refinement", "targets", "environment", "planner"});
  if (doc.contains("description"))
    expect(doc["description"].is_string(), doc["description"], "description", "a string");
  Scenario s;
  const json& grid = required(doc, "", "grid");
  const GridSize size = read_grid_size(grid);
  s.energy = static_cast<int>(integer(required(doc, "", "energy"), "energy", INT32_MIN, INT32_MAX));
  if (s.energy <= 0) throw InputError("energy", "must be > 0");
  s.refinement = read_refinement(required(doc, "", "refinement"));
  check_world_size(size, s.energy, s.refinement.depth());
  s.grid = read_grid(grid, size);
  s.start = free_cell(doc, "start", s.grid);
  s.goal = free_cell(doc, "goal", s.grid);
  s.targets = read_targets(required(doc, "", "targets"), s.refinement);
  if (doc.contains("environment")) read_environment(doc["environment"], s);
  if (doc.contains("planner")) read_planner(doc["planner"], s.planner);

  const int to_goal = s.grid.least_energy_from(s.start)[s.goal];
  if (to_goal < 0) throw InputError("goal", "cannot be reached from the start (blocked cells cut it off)");
  if (s.energy < to_goal)
    throw InputError("energy",
                     std::to_string(s.energy) + " is below the least energy to the goal, " + std::to_string(to_goal));
  if (s.planner.service_energy && s.energy - *s.planner.service_energy < to_goal)
    throw InputError("planner.energy_split.service_energy",
                     std::to_string(*s.planner.service_energy) +
                         " leaves E_eps = " + std::to_string(s.energy - *s.planner.service_energy) +
                         " below the least energy to the goal, " + std::to_string(to_goal));
  return s;
}

Scenario parse_scenario(std::string_view text, const std::string& source) {
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::parse_error& e) {
    // Turn the byte offset into a line and column.
    const std::size_t at = std::min<std::size_t>(e.byte == 0 ? 0 : e.byte - 1, text.size());
    const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n');
    const auto last_newline = at == 0 ? std::string_view::npos : text.rfind('\n', at - 1);
    const auto column = at - (last_newline == std::string_view::npos ? 0 : last_newline + 1) + 1;
    std::string message = e.what();
    if (auto p = message.find("syntax error"); p != std::string::npos) message = message.substr(p);
    throw InputError("", source + ":" + std::to_string(line) + ":" + std::to_string(column) + ": JSON " + message);
  } catch (const json::exception& e) {
    // A number too large for a double (1e400) is an out_of_range error, without a position.
    std::string message = e.what();
    if (auto p = message.find("] "); p != std::string::npos) message = message.substr(p + 2);
    throw InputError("", source + ": JSON " + message);
  }
  check_duplicate_keys(text);
  return scenario_from_json(doc);
}

Scenario read_scenario(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError("", path + ": is a directory, not a scenario file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("", path + ": cannot open the scenario file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parse_scenario(buffer.str(), path);
}

json scenario_to_json(const Scenario& s) {
  const Grid& g = s.grid;
  auto pair = [&](CellId x) { return json::array({x / g.cols(), x % g.cols()}); };
  json grid = {{"rows", g.rows()}, {"cols", g.cols()}};
  json blocked = json::array();
  bool any_cost = false;
  json cost = json::array();
  for (int r = 0; r < g.rows(); ++r) {
    json row = json::array();
    for (int c = 0; c < g.cols(); ++c) {
      const CellId x = g.id(r, c);
      if (g.blocked(x)) blocked.push_back(pair(x));
      row.push_back(g.cost(x));
      any_cost = any_cost || (g.free(x) && g.cost(x) != 1);
    }
    cost.push_back(std::move(row));
  }
  grid["blocked"] = blocked;
  grid["cost"] = any_cost ? cost : json(nullptr);

  const Refinement& ref = s.refinement;
  json root = json::object();
  for (const auto& [child, p] : ref.node(ref.root()).children) root[ref.name(child)] = p;
  json levels = json::object();
  for (SymbolId m = 1; m < ref.size(); ++m) {
    if (ref.level(m) == 0) continue;
    json children = json::object();
    for (const auto& [child, p] : ref.node(m).children) children[ref.name(child)] = p;
    levels[std::to_string(ref.level(m))][ref.name(m)] = children;
  }
  json targets = json::object();
  for (const auto& t : s.targets) targets[t.symbol] = {{"reward", t.reward}, {"service_energy", t.service_energy}};
  json cells = json::array();
  for (const auto& c : s.cells) {
    json e = {{"cell", json::array({c.cell.row, c.cell.col})}};
    if (c.symbol) e["symbol"] = *c.symbol;
    if (c.chain) e["chain"] = *c.chain;
    cells.push_back(std::move(e));
  }
  const PlannerOptions& o = s.planner;
  json split = o.service_energy ? json{{"service_energy", *o.service_energy}} : json{{"geometric_p", o.geometric_p}};
  json planner = {{"lambda", o.lambda},
                  {"exploration_reward", o.exploration_reward},
                  {"seed", s.planner.seed_value()},
                  {"energy_split", split},
                  {"time_limit_s", o.time_limit_s},
                  {"backend", o.backend}};
  if (o.node_limit != PlannerOptions{}.node_limit) planner["node_limit"] = o.node_limit;
  // Options beyond the paper's are written only when they differ from their defaults, so that
  // the scenario files of the paper's setting stay as they were.
  for (const auto& option : numeric_options()) {
    const std::string key = option.key;
    if (planner.contains(key) || key == "geometric_p") continue;
    if (o.*option.field != PlannerOptions{}.*option.field) planner[key] = o.*option.field;
  }
  for (const auto& option : choice_options())
    if (!planner.contains(option.key) && o.*option.field != PlannerOptions{}.*option.field)
      planner[option.key] = o.*option.field;
  return {{"grid", grid},
          {"start", pair(s.start)},
          {"goal", pair(s.goal)},
          {"energy", s.energy},
          {"refinement", {{"root", root}, {"levels", levels}}},
          {"targets", targets},
          {"environment", {{"seed", s.environment_seed}, {"cells", cells}}},
          {"planner", planner}};
}

}  // namespace eisp
