// eisp.Scenario and the readers (SPEC §5 "Scenario file", §8): a scenario is a value; options
// given to run, Mission or with_options apply to a copy.
#include <pybind11/stl.h>

#include <nlohmann/json.hpp>

#include "bindings.h"
#include "convert.h"
#include "eisp/input_error.h"
#include "eisp/io/scenario_io.h"
#include "eisp/planning/option_overrides.h"

namespace eisp::python {

namespace {

std::string repr(const Scenario& s) {
  const Cell a = s.grid.cell(s.start), b = s.grid.cell(s.goal);
  return "<eisp.Scenario " + std::to_string(s.grid.rows()) + "x" + std::to_string(s.grid.cols()) + ", start (" +
         std::to_string(a.row) + ", " + std::to_string(a.col) + "), goal (" + std::to_string(b.row) + ", " +
         std::to_string(b.col) + "), E = " + std::to_string(s.energy) +
         ", D = " + std::to_string(s.refinement.depth()) + ", policy " + s.planner.policy + ">";
}

py::list blocked_cells(const Scenario& s) {
  py::list out;
  for (CellId x = 0; x < s.grid.size(); ++x)
    if (s.grid.blocked(x)) out.append(cell_tuple(s.grid, x));
  return out;
}

Scenario from_json(py::object document) {
  if (py::isinstance<py::str>(document)) return parse_scenario(document.cast<std::string>(), "<string>");
  if (!py::isinstance<py::dict>(document))
    throw InputError("", "a scenario is JSON text (str) or a dict, got " +
                             std::string(py::str(py::type::handle_of(document).attr("__name__"))));
  const std::string text = py::module_::import("json").attr("dumps")(document).cast<std::string>();
  return parse_scenario(text, "<dict>");
}

}  // namespace

void bind_scenario(py::module_& m) {
  py::class_<Scenario>(m, "Scenario",
                       "A scenario (SPEC §5): grid, start, goal, energy budget, refinement, targets, hidden "
                       "environment and planner options.\n\nMade by eisp.load_scenario or eisp.scenario_from_json; a "
                       "value (options given to run, Mission or with_options apply to a copy).")
      .def_property_readonly("rows", [](const Scenario& s) { return s.grid.rows(); })
      .def_property_readonly("cols", [](const Scenario& s) { return s.grid.cols(); })
      .def_property_readonly(
          "shape", [](const Scenario& s) { return py::make_tuple(s.grid.rows(), s.grid.cols()); },
          "(rows, cols), the shape of reward and knowledge arrays")
      .def_property_readonly("start", [](const Scenario& s) { return cell_tuple(s.grid, s.start); })
      .def_property_readonly("goal", [](const Scenario& s) { return cell_tuple(s.grid, s.goal); })
      .def_property_readonly(
          "energy", [](const Scenario& s) { return s.energy; }, "the budget E")
      .def_property_readonly(
          "D", [](const Scenario& s) { return s.refinement.depth(); }, "the sensing range D")
      .def_property_readonly("blocked", &blocked_cells, "the blocked cells, [(row, col), ...]")
      .def_property_readonly(
          "targets",
          [](const Scenario& s) {
            py::dict out;
            for (const auto& t : s.targets) {
              py::dict info;
              info["reward"] = t.reward;
              info["service_energy"] = t.service_energy;
              out[py::str(t.symbol)] = info;
            }
            return out;
          },
          "{symbol: {'reward': r, 'service_energy': e}}")
      .def_property_readonly(
          "planner", [](const Scenario& s) { return to_python(scenario_to_json(s).at("planner")); },
          "the planner options, as the scenario file's \"planner\" object")
      .def(
          "to_json", [](const Scenario& s) { return to_python(scenario_to_json(s)); },
          "The scenario as a dict in the scenario file's format (eisp.scenario_from_json reads it back).")
      .def(
          "with_options",
          [](const Scenario& s, const py::kwargs& kwargs) {
            Scenario copy = s;
            OptionOverrides::parse(kwargs, "with_options").apply(copy);
            return copy;
          },
          ("with_options(**options) -> Scenario\n\nA copy with planner options overridden, as the CLI's flags "
           "do:\n" +
           OptionOverrides::doc())
              .c_str())
      .def("__copy__", [](const Scenario& s) { return s; })
      .def("__deepcopy__", [](const Scenario& s, py::dict) { return s; })
      .def("__repr__", &repr);

  m.def(
      "load_scenario",
      [](py::object path) { return read_scenario(py::str(py::module_::import("os").attr("fspath")(path))); },
      py::arg("path"),
      "load_scenario(path) -> Scenario\n\nReads a scenario file (JSON, SPEC §5). Raises eisp.InputError with the "
      "CLI's message (the JSON path of the field at fault) on bad input.");
  m.def("scenario_from_json", &from_json, py::arg("document"),
        "scenario_from_json(document) -> Scenario\n\nParses a scenario from JSON text (str) or a dict in the same "
        "format. Raises eisp.InputError as load_scenario does.");
}

}  // namespace eisp::python
