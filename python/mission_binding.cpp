// eisp.Mission (SPEC §8): a mission stepped by the caller, with the simulated sensor or with the
// caller's observations. A thin skin over eisp::Mission: the heavy calls release the GIL, and a
// mutex keeps two Python threads out of one mission at the same time.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <memory>
#include <mutex>

#include "bindings.h"
#include "convert.h"
#include "eisp/input_error.h"
#include "eisp/io/trace_io.h"
#include "eisp/world/mission.h"

namespace eisp::python {

namespace {

// The mission with the scenario it runs on (the C++ mission keeps a reference to it).
struct PyMission {
  std::unique_ptr<Scenario> scenario;
  std::unique_ptr<Mission> mission;
  std::mutex busy;

  const Grid& grid() const { return scenario->grid; }
};

std::unique_ptr<PyMission> make_mission(const Scenario& scenario, bool external, const py::kwargs& kwargs) {
  auto out = std::make_unique<PyMission>();
  out->scenario = std::make_unique<Scenario>(scenario);
  OptionOverrides::parse(kwargs, "Mission").apply(*out->scenario);
  py::gil_scoped_release release;
  out->mission = external ? std::make_unique<Mission>(*out->scenario, ExternalObservations{})
                          : std::make_unique<Mission>(*out->scenario);
  return out;
}

py::object service_dict(const std::optional<Service>& s) {
  if (!s) return py::none();
  py::dict out;
  out["symbol"] = s->symbol;
  out["reward"] = s->reward;
  return out;
}

py::object arrive(PyMission& pm, py::object observation) {
  const std::lock_guard lock(pm.busy);
  Mission& m = *pm.mission;
  if (observation.is_none()) {
    if (m.external())
      throw InputError("observation",
                       "an external mission needs this arrival's observation, {(row, col): symbol, ...} ({} when "
                       "nothing was seen)");
    return service_dict(m.arrive());
  }
  if (!m.external())
    throw InputError("observation",
                     "a simulated mission observes its scenario's environment; for a caller's observations use "
                     "eisp.Mission(scenario, external=True)");
  if (!py::isinstance<py::dict>(observation))
    throw InputError("observation", "an observation is a dict {(row, col): symbol, ...}");
  std::vector<std::pair<Cell, std::string>> seen;
  for (const auto& [key, value] : observation.cast<py::dict>()) {
    const Cell c = cell_pair(key, "observation");
    if (!py::isinstance<py::str>(value))
      throw InputError("observation[" + std::to_string(c.row) + "," + std::to_string(c.col) + "]",
                       "a symbol is a name (str), got " + std::string(py::repr(value)));
    seen.emplace_back(c, value.cast<std::string>());
  }
  return service_dict(m.arrive(observation_from_names(pm.grid(), m.scenario().refinement, m.cell(), seen)));
}

py::array_t<double> rewards(PyMission& pm) {
  const std::lock_guard lock(pm.busy);
  const std::vector<double> R = pm.mission->rewards();
  const Grid& g = pm.grid();
  py::array_t<double> out({g.rows(), g.cols()});
  auto view = out.mutable_unchecked<2>();
  for (CellId x = 0; x < g.size(); ++x)
    view(x / g.cols(), x % g.cols()) = g.blocked(x) ? std::nan("") : R[static_cast<std::size_t>(x)];
  return out;
}

py::list cell_list(const Grid& g, const std::vector<CellId>& cells) {
  py::list out;
  for (const CellId x : cells) out.append(cell_tuple(g, x));
  return out;
}

py::dict plan_dict(const Grid& g, const PlanResult& p) {
  py::dict out;
  out["cells"] = cell_list(g, p.cells);
  out["objective"] = p.objective;
  out["bound"] = p.bound;
  out["proven_optimal"] = p.proven_optimal();
  out["solve_ms"] = p.solve_ms;
  out["status"] = std::string(to_string(p.status));
  out["nodes_explored"] = p.nodes_explored;
  return out;
}

// A decision away from the goal, computed with the GIL released and the mission locked.
template <class F>
auto before_goal(PyMission& pm, const char* call, F compute) {
  py::gil_scoped_release release;
  const std::lock_guard lock(pm.busy);
  if (pm.mission->at_goal()) throw std::logic_error(std::string(call) + ": the mission is at the goal");
  return compute(*pm.mission);
}

py::dict plan(PyMission& pm) {
  return plan_dict(pm.grid(), before_goal(pm, "Mission.plan", [](Mission& m) { return m.plan(); }));
}

// A plan given back by the caller (a plan() dict, or any cells to the goal): its product path,
// the energy falling by each entered cell's cost from the current node.
PlanResult plan_from_python(const Mission& m, py::handle plan) {
  py::object cells =
      py::isinstance<py::dict>(plan) ? plan.cast<py::dict>()["cells"] : py::reinterpret_borrow<py::object>(plan);
  const Grid& g = m.scenario().grid;
  const ProductDag& dag = m.dag();
  PlanResult p;
  p.path.push_back(m.node());
  for (std::size_t i = 0; i < py::len(cells); ++i) {
    const std::string path = "plan.cells[" + std::to_string(i) + "]";
    const CellId x = cell_from_python(g, cells[py::int_(i)], path);
    p.cells.push_back(x);
    if (i == 0) {
      if (x != m.cell()) throw InputError(path, "a plan starts at the robot's cell");
      continue;
    }
    const ProductNode from = p.path.back();
    const ProductNode to = g.free(x) ? dag.find(x, dag.energy(from) - g.cost(x)) : kNoNode;
    const auto next = dag.successors(from);
    if (to == kNoNode || std::find(next.begin(), next.end(), to) == next.end())
      throw InputError(path, "not a move the energy left allows on the way to the goal");
    p.path.push_back(to);
  }
  if (p.path.size() < 2 || !dag.is_goal(p.path.back()))
    throw InputError("plan.cells", "a plan has at least one move and ends at the goal");
  return p;
}

void advance(PyMission& pm, py::object plan) {
  const std::lock_guard lock(pm.busy);
  pm.mission->advance(plan_from_python(*pm.mission, plan));
}

py::dict decide(PyMission& pm) {
  const Decision d = before_goal(pm, "Mission.decide", [](Mission& m) { return m.decide(); });
  py::dict out;
  out["next"] = cell_tuple(pm.grid(), d.next);
  out["plan"] = d.plan ? py::object(plan_dict(pm.grid(), *d.plan)) : py::none();
  out["intended"] = cell_list(pm.grid(), d.intended);
  return out;
}

py::object step(PyMission& pm) {
  nlohmann::json j;
  {
    py::gil_scoped_release release;
    const std::lock_guard lock(pm.busy);
    if (pm.mission->external())
      throw std::logic_error("Mission.step: an external mission arrives with arrive(observation)");
    j = step_to_json(*pm.scenario, take_step(*pm.mission));
  }
  return to_python(j);
}

std::optional<int> locked_int(PyMission& pm, std::optional<int> (Mission::*get)() const) {
  const std::lock_guard lock(pm.busy);
  return ((*pm.mission).*get)();
}

template <class F>
auto locked(F read) {
  return [read](PyMission& pm) {
    const std::lock_guard lock(pm.busy);
    return read(*pm.mission);
  };
}

}  // namespace

void bind_mission(py::module_& m) {
  const std::string doc =
      std::string(
          "A mission stepped by the caller (SPEC §8).\n\n"
          "Mission(scenario, external=False, **options): simulated sensing from the scenario's hidden "
          "environment, or (external=True) observations from the caller, e.g. a robot's perception.\n"
          "Each arrival (the start, then after every move): arrive() / arrive(observation) observes "
          "and services the target found here if the policy wants to; then, unless at_goal, plan() and "
          "advance(plan) (policies that plan) or decide() and move(cell) take one move.\n\n"
          "Options (as run's; None: as the scenario says):\n") +
      OptionOverrides::doc();
  py::class_<PyMission>(m, "Mission", doc.c_str())
      .def(py::init(&make_mission), py::arg("scenario"), py::arg("external") = false,
           "Mission(scenario, external=False, **options)")
      .def("arrive", &arrive, py::arg("observation") = py::none(),
           "arrive(observation=None) -> dict | None\n\n"
           "An arrival at the robot's cell: observe, update the knowledge, service the target here if the policy "
           "wants to. Returns the service, {'symbol', 'reward'}, or None.\n"
           "A simulated mission takes no observation. An external one takes {(row, col): symbol name} for cells "
           "within D of the robot, the level of each symbol being its Manhattan distance from the robot (cells not "
           "given were not seen this time; {} when nothing was seen). A cell outside the grid, blocked, out of "
           "range, given twice, a name that is no symbol of its level, or a symbol that contradicts the cell's "
           "knowledge raises eisp.InputError naming the cell ('observation[r,c]: ...') and changes nothing.")
      .def("rewards", &rewards,
           "rewards() -> numpy.ndarray\n\nR(x) of every cell now (SPEC §3.3), a float array of shape (rows, cols), "
           "NaN where blocked. Policies that plan only (eisp, eisp-adaptive).")
      .def("plan", &plan,
           "plan() -> dict\n\nA maximum-coverage plan from the robot's state (SPEC §3.4-3.5), with the GIL "
           "released: {'cells': [(r, c), ...] (the current cell first, the goal last), 'objective', 'bound', "
           "'proven_optimal', 'solve_ms', 'status', 'nodes_explored'}. Policies that plan only.")
      .def("advance", &advance, py::arg("plan"),
           "advance(plan)\n\nTakes the first move of a plan: a plan() dict, or any cells from the robot's cell to the "
           "goal that the energy left allows (eisp.InputError naming the cell otherwise).")
      .def("decide", &decide,
           "decide() -> dict\n\nThe policy's decision of this step, for any policy, with the GIL released: "
           "{'next': (r, c), 'plan': a plan dict or None, 'intended': [(r, c), ...]}. Take it with move(next).")
      .def(
          "move",
          [](PyMission& pm, py::object cell) {
            const std::lock_guard lock(pm.busy);
            pm.mission->move(cell_from_python(pm.grid(), cell, "cell"));
          },
          py::arg("cell"),
          "move(cell)\n\nMoves to a free N/E/S/W neighbour (eisp.RuleViolation when the rules forbid it).")
      .def("step", &step,
           "step() -> dict\n\nOne whole step of a simulated mission (arrive, then decide and move unless at the "
           "goal), as the trace's step record (SPEC §5).")
      .def(
          "knowledge",
          [](PyMission& pm) {
            return to_python(
                locked([](Mission& x) { return knowledge_to_json(x.scenario(), x.knowledge().knowledge()); })(pm));
          },
          "knowledge() -> list\n\nm(x) of every cell as in a trace step: rows x cols of {'symbol', 'level'} (the "
          "root, unobserved: symbol None, level D + 1), None for blocked cells.")
      .def(
          "environment",
          [](PyMission& pm) {
            return to_python(locked([](Mission& x) { return environment_to_json(x.scenario(), x.environment()); })(pm));
          },
          "environment() -> list\n\nThe hidden chains of a simulated mission (level D first), as in a trace.")
      .def_property_readonly(
          "cell", [](PyMission& pm) { return cell_tuple(pm.grid(), locked([](Mission& x) { return x.cell(); })(pm)); },
          "the robot's cell (row, col)")
      .def_property_readonly(
          "t", [](PyMission& pm) { return locked([](Mission& x) { return x.world().t(); })(pm); },
          "arrivals so far, from 0 at the start (-1 before the first)")
      .def_property_readonly("at_goal", locked([](Mission& x) { return x.at_goal(); }))
      .def_property_readonly("energy_left", locked([](Mission& x) { return x.energy_left(); }),
                             "E minus all motion and service energy used so far")
      .def_property_readonly(
          "motion_energy_left", [](PyMission& pm) { return locked_int(pm, &Mission::motion_energy_left); },
          "E_eps minus the moves' energy so far; None under one energy pool")
      .def_property_readonly(
          "service_energy_left", [](PyMission& pm) { return locked_int(pm, &Mission::service_energy_left); },
          "E_kappa minus the services' energy so far; None under one energy pool")
      .def_property_readonly("external", locked([](Mission& x) { return x.external(); }),
                             "whether observations come from the caller")
      .def_property_readonly("policy", locked([](Mission& x) { return std::string(x.policy().name()); }),
                             "the policy's name")
      .def_property_readonly(
          "allocation",
          [](PyMission& pm) {
            return to_python(locked(
                [](Mission& x) { return allocation_to_json(x.allocation(), !x.policy().split().has_value()); })(pm));
          },
          "the energy split {E, E_goal, E_kappa, E_eps, N} (the last three None under one pool)")
      .def_property_readonly(
          "result",
          [](PyMission& pm) {
            return to_python(locked([](Mission& x) {
              MissionSummary s = x.summary();
              s.reached_goal = x.at_goal();
              return result_to_json(s);
            })(pm));
          },
          "the mission's outcome so far, as the trace's result")
      .def_property_readonly(
          "scenario", [](PyMission& pm) { return *pm.scenario; },
          "a copy of the scenario the mission runs (options applied)")
      .def("__repr__", [](PyMission& pm) {
        const Cell c = pm.grid().cell(locked([](Mission& x) { return x.cell(); })(pm));
        return "<eisp.Mission policy " + std::string(pm.mission->policy().name()) +
               (pm.mission->external() ? ", external" : ", simulated") + ", at (" + std::to_string(c.row) + ", " +
               std::to_string(c.col) + ")>";
      });
}

}  // namespace eisp::python
