// Conversions between eisp's C++ values and Python objects for the module (SPEC §8): JSON
// documents, cells, exceptions, and the keyword arguments that override planner options, derived
// from the one option registry (include/eisp/planning/planner_options.h).
#pragma once

#include <pybind11/pybind11.h>

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "eisp/model/scenario.h"

namespace eisp::python {

namespace py = pybind11;

// JSON as Python values: objects as dicts, arrays as lists, null as None.
py::object to_python(const nlohmann::json& document);
// A cell as the tuple (row, col).
py::tuple cell_tuple(const Grid& grid, CellId x);
// A (row, col) pair of integers; InputError(path) otherwise.
Cell cell_pair(py::handle value, const std::string& path);
// A (row, col) pair of integers, inside the grid; InputError(path) otherwise.
CellId cell_from_python(const Grid& grid, py::handle value, const std::string& path);

// Registers eisp.InputError (a ValueError with the CLI's message and a `path` attribute) and
// eisp.RuleViolation (a RuntimeError: a request the world's rules forbid, SPEC §7).
void register_exceptions(py::module_& module);

// Planner options given as keyword arguments. Every option of the registry is a keyword: the
// numeric ones by their key (`lambda` as `lambda_`, since lambda is a Python keyword), the
// choices by their CLI flag without dashes (policy, planner, service_rule); and service_energy.
// None means "as the scenario says". Values are checked as the CLI checks its flags, with the
// keyword in place of the flag in the message.
class OptionOverrides {
 public:
  // `function` names the caller in TypeErrors for unknown keywords; `excluded` lists registry
  // keys the caller takes as its own parameters (evaluate: seed, policy).
  static OptionOverrides parse(const py::kwargs& kwargs, const char* function,
                               const std::vector<std::string>& excluded = {});
  void apply(Scenario& scenario) const;
  // The keywords with their descriptions, for docstrings.
  static std::string doc(const std::vector<std::string>& excluded = {});

 private:
  struct Number {
    std::size_t option;  // index into numeric_options()
    double value;
    std::string keyword;
  };
  struct Choice {
    std::size_t option;  // index into choice_options()
    std::string value;
    std::string keyword;
  };
  std::vector<Number> numbers_;
  std::vector<Choice> choices_;
  std::optional<int> service_energy_;
};

// The registry as a list of dicts (keyword, key, flag, kind, description, range or choices,
// default), for eisp.planner_options().
py::list option_table();

}  // namespace eisp::python
