// Reads the mission trace JSON (SPEC §5, plus the extra keys targets/start/goal/D) into the
// renderers' Trace, checking every field the pictures rely on.
#include "eisp/render/trace.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "eisp/input_error.h"

namespace eisp::render {
namespace {

using nlohmann::json;

const json& field(const json& j, const std::string& key, const std::string& path) {
  if (!j.is_object()) throw InputError(path, "expected an object");
  auto it = j.find(key);
  if (it == j.end()) throw InputError(path.empty() ? key : path + "." + key, "missing field");
  return *it;
}

std::string join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

int as_int(const json& j, const std::string& path) {
  if (!j.is_number_integer()) throw InputError(path, "expected an integer");
  return j.get<int>();
}

double as_number(const json& j, const std::string& path) {
  if (!j.is_number()) throw InputError(path, "expected a number");
  return j.get<double>();
}

GridCell as_cell(const json& j, const std::string& path, int rows, int cols) {
  if (!j.is_array() || j.size() != 2) throw InputError(path, "expected a cell [row, col]");
  GridCell c{as_int(j[0], path + "[0]"), as_int(j[1], path + "[1]")};
  if (rows > 0 && (c.row < 0 || c.row >= rows || c.col < 0 || c.col >= cols))
    throw InputError(path, "cell outside the " + std::to_string(rows) + "x" + std::to_string(cols) + " grid");
  return c;
}

// A rows x cols array; calls each(value, path, flat index) for every entry.
template <class F>
void for_grid(const json& j, const std::string& path, int rows, int cols, F each) {
  if (!j.is_array() || static_cast<int>(j.size()) != rows)
    throw InputError(path, "expected " + std::to_string(rows) + " rows");
  for (int r = 0; r < rows; ++r) {
    const std::string rp = path + "[" + std::to_string(r) + "]";
    if (!j[r].is_array() || static_cast<int>(j[r].size()) != cols)
      throw InputError(rp, "expected " + std::to_string(cols) + " columns");
    for (int c = 0; c < cols; ++c) each(j[r][c], rp + "[" + std::to_string(c) + "]", r * cols + c);
  }
}

void read_environment(const json& env, Trace& trace) {
  const std::string path = "environment";
  if (!env.is_array() || env.empty() || !env[0].is_array() || env[0].empty())
    throw InputError(path, "expected a non-empty rows x cols array of chains");
  trace.rows = static_cast<int>(env.size());
  trace.cols = static_cast<int>(env[0].size());
  trace.environment.assign(trace.rows * trace.cols, std::nullopt);
  int chain_length = -1;
  for_grid(env, path, trace.rows, trace.cols, [&](const json& v, const std::string& p, int i) {
    if (v.is_null()) return;
    if (!v.is_array() || v.empty()) throw InputError(p, "expected a chain of symbols or null");
    std::vector<std::string> chain;
    for (const auto& s : v) {
      if (!s.is_string()) throw InputError(p, "chain symbols must be strings");
      chain.push_back(s.get<std::string>());
    }
    if (chain_length >= 0 && static_cast<int>(chain.size()) != chain_length)
      throw InputError(p, "every chain must have the same length (D + 1)");
    chain_length = static_cast<int>(chain.size());
    trace.environment[i] = std::move(chain);
  });
  if (chain_length < 0) throw InputError(path, "every cell is blocked");
  trace.D = chain_length - 1;
}

void read_targets(const json& j, Trace& trace) {
  if (!j.is_object()) throw InputError("targets", "expected an object of target types");
  for (const auto& [name, t] : j.items()) {
    const std::string p = "targets." + name;
    trace.targets[name] = {as_number(field(t, "reward", p), join(p, "reward")),
                           as_int(field(t, "service_energy", p), join(p, "service_energy"))};
  }
}

std::optional<Knowledge> read_knowledge(const json& v, const std::string& p, int D) {
  if (v.is_null()) return std::nullopt;
  Knowledge k;
  k.level = as_int(field(v, "level", p), join(p, "level"));
  if (k.level < 0 || k.level > D + 1) throw InputError(join(p, "level"), "level outside 0..D+1");
  const json& s = field(v, "symbol", p);
  if (s.is_string()) {
    k.symbol = s.get<std::string>();
  } else if (!s.is_null()) {
    throw InputError(join(p, "symbol"), "expected a string or null");
  }
  if (!k.symbol && k.level != D + 1) throw InputError(join(p, "symbol"), "only the root (level D+1) has no symbol");
  return k;
}

std::optional<int> as_optional_int(const json& j, const std::string& path) {
  if (j.is_null()) return std::nullopt;
  return as_int(j, path);
}

// energy_left always; motion and service both numbers (a split policy) or both null (a pooled
// one), SPEC §5 and §7.
void read_energies(const json& j, const std::string& p, TraceStep& s) {
  s.energy_left = as_int(field(j, "energy_left", p), join(p, "energy_left"));
  s.motion_energy_left = as_optional_int(field(j, "motion_energy_left", p), join(p, "motion_energy_left"));
  s.service_energy_left = as_optional_int(field(j, "service_energy_left", p), join(p, "service_energy_left"));
  if (s.motion_energy_left.has_value() != s.service_energy_left.has_value())
    throw InputError(join(p, "service_energy_left"), "must be null exactly when motion_energy_left is null");
}

TraceStep read_step(const json& j, const std::string& p, const Trace& trace) {
  TraceStep s;
  s.t = as_int(field(j, "t", p), join(p, "t"));
  s.cell = as_cell(field(j, "cell", p), join(p, "cell"), trace.rows, trace.cols);
  read_energies(j, p, s);
  if (const json& sv = field(j, "serviced", p); !sv.is_null()) {
    const std::string sp = join(p, "serviced");
    const json& sym = field(sv, "symbol", sp);
    if (!sym.is_string()) throw InputError(join(sp, "symbol"), "expected a string");
    s.serviced = ServiceEvent{sym.get<std::string>(), as_number(field(sv, "reward", sp), join(sp, "reward"))};
  }
  s.knowledge.resize(trace.rows * trace.cols);
  for_grid(field(j, "knowledge", p), join(p, "knowledge"), trace.rows, trace.cols,
           [&](const json& v, const std::string& cp, int i) {
             s.knowledge[i] = read_knowledge(v, cp, trace.D);
             if (s.knowledge[i].has_value() == !trace.environment[i].has_value())
               throw InputError(cp, "null exactly where the environment has a blocked cell");
           });
  if (const json& rw = field(j, "rewards", p); !rw.is_null()) {
    std::vector<double> values(trace.rows * trace.cols, std::numeric_limits<double>::quiet_NaN());
    for_grid(rw, join(p, "rewards"), trace.rows, trace.cols, [&](const json& v, const std::string& cp, int i) {
      if (!v.is_null()) values[i] = as_number(v, cp);
    });
    s.rewards = std::move(values);
  }
  if (const json& pl = field(j, "plan", p); !pl.is_null()) {
    if (!pl.is_array() || pl.empty()) throw InputError(join(p, "plan"), "expected a list of cells");
    std::vector<GridCell> plan;
    for (std::size_t k = 0; k < pl.size(); ++k)
      plan.push_back(as_cell(pl[k], join(p, "plan") + "[" + std::to_string(k) + "]", trace.rows, trace.cols));
    s.plan = std::move(plan);
  }
  if (auto it = j.find("objective"); it != j.end() && !it->is_null())
    s.objective = as_number(*it, join(p, "objective"));
  if (auto it = j.find("bound"); it != j.end() && !it->is_null()) s.bound = as_number(*it, join(p, "bound"));
  if (auto it = j.find("decide_ms"); it != j.end() && !it->is_null())
    s.decide_ms = as_number(*it, join(p, "decide_ms"));
  return s;
}

}  // namespace

std::optional<std::string> Trace::target_at(GridCell c) const {
  const auto& chain = environment[index(c)];
  if (!chain || !targets.contains(chain->back())) return std::nullopt;
  return chain->back();
}

int Trace::first_step_knowing(GridCell c) const {
  for (std::size_t k = 0; k < steps.size(); ++k) {
    const auto& m = steps[k].knowledge[index(c)];
    if (m && m->level == 0) return static_cast<int>(k);
  }
  return -1;
}

int Trace::service_step(GridCell c) const {
  for (std::size_t k = 0; k < steps.size(); ++k)
    if (steps[k].serviced && steps[k].cell == c) return static_cast<int>(k);
  return -1;
}

Trace parse_trace(const json& j) {
  if (!j.is_object()) throw InputError("", "a mission trace must be a JSON object");
  Trace trace;
  read_environment(field(j, "environment", ""), trace);
  if (auto it = j.find("D"); it != j.end() && as_int(*it, "D") != trace.D)
    throw InputError("D", "differs from the chain length - 1 of the environment");
  if (auto it = j.find("targets"); it != j.end()) read_targets(*it, trace);
  const json& steps = field(j, "steps", "");
  if (!steps.is_array() || steps.empty()) throw InputError("steps", "expected a non-empty list");
  for (std::size_t k = 0; k < steps.size(); ++k)
    trace.steps.push_back(read_step(steps[k], "steps[" + std::to_string(k) + "]", trace));
  // start and goal are extra keys; a trace without them still says where the robot began and
  // where it ended.
  trace.start = j.contains("start") ? as_cell(j["start"], "start", trace.rows, trace.cols) : trace.steps.front().cell;
  trace.goal = j.contains("goal") ? as_cell(j["goal"], "goal", trace.rows, trace.cols) : trace.steps.back().cell;
  field(j, "allocation", "");
  field(j, "result", "");
  if (auto it = j.find("policy"); it != j.end()) {
    const json& name = field(*it, "name", "policy");
    if (!name.is_string()) throw InputError("policy.name", "expected a string");
    trace.policy = name.get<std::string>();
  }
  trace.json = j;
  return trace;
}

Trace read_trace(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("", "cannot read trace file '" + path + "'");
  std::stringstream buffer;
  buffer << in.rdbuf();
  json j;
  try {
    j = json::parse(buffer.str());
  } catch (const json::parse_error& e) {
    throw InputError("", "trace file '" + path + "' is not valid JSON: " + e.what());
  }
  try {
    return parse_trace(j);
  } catch (const InputError& e) {
    // Keep the JSON path in the message; the file name tells which input is at fault.
    throw InputError("", "trace file '" + path + "': " + e.what());
  }
}

}  // namespace eisp::render
