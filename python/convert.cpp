#include "convert.h"

#include <pybind11/stl.h>

#include <algorithm>

#include "eisp/input_error.h"
#include "eisp/planning/option_overrides.h"
#include "eisp/world/world.h"

namespace eisp::python {

namespace {

py::handle input_error_type;
py::handle rule_violation_type;

constexpr const char* kServiceEnergy = "service_energy";

// A numeric option's keyword: its key, with a trailing '_' where the key is a Python keyword.
std::string keyword_of(const NumericOption& option) {
  const bool reserved = py::module_::import("keyword").attr("iskeyword")(option.key).cast<bool>();
  return std::string(option.key) + (reserved ? "_" : "");
}

// A choice's keyword: its CLI flag without the dashes ("--planner" -> "planner").
std::string keyword_of(const ChoiceOption& option) {
  std::string k = std::string(option.flag).substr(2);
  std::replace(k.begin(), k.end(), '-', '_');
  return k;
}

bool is_excluded(const std::vector<std::string>& excluded, const char* key) {
  return std::find(excluded.begin(), excluded.end(), key) != excluded.end();
}

std::string type_name(py::handle value) {
  return py::str(py::type::handle_of(value).attr("__name__"));
}

// int, or an integer type of NumPy (anything with __index__), but not bool.
bool is_integer(py::handle value) {
  return !py::isinstance<py::bool_>(value) && (py::isinstance<py::int_>(value) || py::hasattr(value, "__index__"));
}

// The value of an integer within +-2^30 (cells, energies), or nullopt.
std::optional<int> small_integer(py::handle value) {
  if (!is_integer(value)) return std::nullopt;
  const py::int_ i = py::reinterpret_borrow<py::object>(value);
  int overflow = 0;
  const long long v = PyLong_AsLongLongAndOverflow(i.ptr(), &overflow);
  if (overflow != 0 || v > (1 << 30) || v < -(1 << 30)) return std::nullopt;
  return static_cast<int>(v);
}

double number_from_python(py::handle value, const std::string& keyword) {
  if (py::isinstance<py::float_>(value)) return value.cast<double>();
  if (!is_integer(value)) throw InputError(keyword, "must be a number, got " + type_name(value));
  return py::float_(py::reinterpret_borrow<py::object>(value)).cast<double>();
}

[[noreturn]] void unknown_keyword(const char* function, const std::string& name,
                                  const std::vector<std::string>& excluded) {
  std::string known;
  for (const auto& o : numeric_options())
    if (!is_excluded(excluded, o.key)) known += (known.empty() ? "" : ", ") + keyword_of(o);
  for (const auto& o : choice_options())
    if (!is_excluded(excluded, o.key)) known += ", " + keyword_of(o);
  known += std::string(", ") + kServiceEnergy;
  throw py::type_error(std::string(function) + "() got an unexpected keyword argument '" + name +
                       "' (planner options: " + known + ")");
}

}  // namespace

py::object to_python(const nlohmann::json& j) {
  switch (j.type()) {
    case nlohmann::json::value_t::null:
      return py::none();
    case nlohmann::json::value_t::boolean:
      return py::bool_(j.get<bool>());
    case nlohmann::json::value_t::number_integer:
      return py::int_(j.get<std::int64_t>());
    case nlohmann::json::value_t::number_unsigned:
      return py::int_(j.get<std::uint64_t>());
    case nlohmann::json::value_t::number_float:
      return py::float_(j.get<double>());
    case nlohmann::json::value_t::string:
      return py::str(j.get_ref<const std::string&>());
    case nlohmann::json::value_t::array: {
      py::list out;
      for (const auto& item : j) out.append(to_python(item));
      return out;
    }
    case nlohmann::json::value_t::object: {
      py::dict out;
      for (const auto& [key, item] : j.items()) out[py::str(key)] = to_python(item);
      return out;
    }
    default:
      throw std::logic_error("to_python: a JSON value of an unexpected type");
  }
}

py::tuple cell_tuple(const Grid& grid, CellId x) {
  const Cell c = grid.cell(x);
  return py::make_tuple(c.row, c.col);
}

Cell cell_pair(py::handle value, const std::string& path) {
  const bool pair = (py::isinstance<py::tuple>(value) || py::isinstance<py::list>(value)) && py::len(value) == 2;
  std::optional<int> rc[2];
  if (pair)
    for (int i = 0; i < 2; ++i) rc[i] = small_integer(value[py::int_(i)]);
  if (!rc[0] || !rc[1])
    throw InputError(path, "a cell is a (row, col) pair of integers, got " + std::string(py::repr(value)));
  return {*rc[0], *rc[1]};
}

CellId cell_from_python(const Grid& grid, py::handle value, const std::string& path) {
  const Cell c = cell_pair(value, path);
  if (!grid.inside(c.row, c.col))
    throw InputError(path, "[" + std::to_string(c.row) + "," + std::to_string(c.col) + "] is outside the " +
                               std::to_string(grid.rows()) + "x" + std::to_string(grid.cols()) + " grid");
  return grid.id(c);
}

void register_exceptions(py::module_& module) {
  input_error_type = PyErr_NewExceptionWithDoc(
      "eisp.InputError",
      "Bad input (a scenario, an option, an observation), with the command-line tool's message; `path` names the "
      "field, flag, keyword or cell at fault.",
      PyExc_ValueError, nullptr);
  rule_violation_type = PyErr_NewExceptionWithDoc(
      "eisp.RuleViolation",
      "A request the world's rules forbid (SPEC §7): a move that is not to a free neighbour or leaves the goal "
      "out of reach, a second arrival without a move, ...",
      PyExc_RuntimeError, nullptr);
  module.add_object("InputError", input_error_type);
  module.add_object("RuleViolation", rule_violation_type);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      py::object error = py::reinterpret_borrow<py::object>(input_error_type)(py::str(e.what()));
      error.attr("path") = py::str(e.path());
      PyErr_SetObject(input_error_type.ptr(), error.ptr());
    } catch (const RuleViolation& e) {
      PyErr_SetString(rule_violation_type.ptr(), e.what());
    }
  });
}

OptionOverrides OptionOverrides::parse(const py::kwargs& kwargs, const char* function,
                                       const std::vector<std::string>& excluded) {
  OptionOverrides out;
  const auto numbers = numeric_options();
  const auto choices = choice_options();
  for (const auto& [name_handle, value] : kwargs) {
    const std::string name = py::str(name_handle);
    if (value.is_none()) continue;
    bool known = false;
    for (std::size_t i = 0; i < numbers.size() && !known; ++i) {
      if (is_excluded(excluded, numbers[i].key) || (name != keyword_of(numbers[i]) && name != numbers[i].key)) continue;
      const double v = number_from_python(value, name);
      check_option(numbers[i], v, name);
      out.numbers_.push_back({i, v, name});
      known = true;
    }
    for (std::size_t i = 0; i < choices.size() && !known; ++i) {
      if (is_excluded(excluded, choices[i].key) || name != keyword_of(choices[i])) continue;
      if (!py::isinstance<py::str>(value)) throw InputError(name, "must be a string, got " + type_name(value));
      check_choice(choices[i], value.cast<std::string>(), name);
      out.choices_.push_back({i, value.cast<std::string>(), name});
      known = true;
    }
    if (!known && name == kServiceEnergy) {
      out.service_energy_ = small_integer(value);
      if (!out.service_energy_) throw InputError(name, "must be an integer, got " + std::string(py::repr(value)));
      known = true;
    }
    if (!known) unknown_keyword(function, name, excluded);
  }
  return out;
}

void OptionOverrides::apply(Scenario& scenario) const {
  // The order of the CLI's PlannerFlags::apply: choices, numbers (geometric_p drops a fixed
  // service energy), then service_energy.
  for (const auto& c : choices_) override_choice(scenario, choice_options()[c.option], c.value, c.keyword);
  for (const auto& n : numbers_) override_option(scenario, numeric_options()[n.option], n.value, n.keyword);
  if (service_energy_) override_service_energy(scenario, *service_energy_, kServiceEnergy);
}

std::string OptionOverrides::doc(const std::vector<std::string>& excluded) {
  std::string out;
  for (const auto& o : choice_options())
    if (!is_excluded(excluded, o.key))
      out += "    " + keyword_of(o) + ": " + o.description + "; one of " + choice_list(o, ", ") + "\n";
  for (const auto& o : numeric_options())
    if (!is_excluded(excluded, o.key))
      out += "    " + keyword_of(o) + ": " + o.description + ", in " + option_range(o) + "\n";
  out += std::string("    ") + kServiceEnergy + ": fix E_kappa instead of drawing it (an integer)\n";
  return out;
}

py::list option_table() {
  const PlannerOptions defaults;
  py::list out;
  for (const auto& o : numeric_options()) {
    py::dict row;
    row["keyword"] = keyword_of(o);
    row["key"] = o.key;
    row["flag"] = option_flag(o);
    row["kind"] = "number";
    row["description"] = o.description;
    row["range"] = option_range(o);
    row["default"] = defaults.*o.field;
    out.append(row);
  }
  for (const auto& o : choice_options()) {
    py::dict row;
    row["keyword"] = keyword_of(o);
    row["key"] = o.key;
    row["flag"] = o.flag;
    row["kind"] = "choice";
    row["description"] = o.description;
    row["choices"] = o.choices();
    row["default"] = defaults.*o.field;
    out.append(row);
  }
  return out;
}

}  // namespace eisp::python
