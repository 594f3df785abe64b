// The Python module `cellplan` (pybind11): load a cell, plan it, check it — the library's
// own pipeline (plan_with_checks), the same plans bit for bit as the CLI.
//   import cellplan
//   cell = cellplan.load_cell("cells/paper_pick_place.yaml")
//   result = cellplan.plan(cell)        # result.status, .duration, .sequence, .trajectory
//   verdict = cellplan.check(cell)      # the dict of `cellplan check --json`
// Bad input raises cellplan.InputError (a ValueError) with the FILE:LINE: FIELD: message.
#include <memory>
#include <optional>
#include <string>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "cellplan/cell_loader.h"
#include "cellplan/check_report.h"
#include "cellplan/error.h"
#include "cellplan/pipeline.h"
#include "cellplan/plan_output.h"

namespace py = pybind11;

namespace {

/// A plan with the cell it was planned for (its outputs need both).
struct PlanResult {
  std::shared_ptr<const cellplan::Cell> cell;
  cellplan::Plan plan;
};

/// A path as Python gives it: str or os.PathLike (pathlib.Path); anything else is a
/// TypeError, a NUL character a ValueError (the CLI's InputError), never a cut path.
std::string path_argument(const py::object& path, const char* function) {
  if (path.is_none() || !(py::isinstance<py::str>(path) || py::hasattr(path, "__fspath__"))) {
    throw py::type_error(std::string("cellplan.") + function + ": path must be str or os.PathLike, got " +
                         std::string(py::str(path.get_type().attr("__name__"))));
  }
  const py::object text = py::module_::import("os").attr("fspath")(path);
  if (!py::isinstance<py::str>(text)) {
    throw py::type_error(std::string("cellplan.") + function + ": path must be str or os.PathLike of str, got bytes");
  }
  const std::string p = text.cast<std::string>();
  if (p.find('\0') != std::string::npos) throw cellplan::InputError("", 0, "path", "a path cannot hold a NUL character");
  return p;
}

/// The cell argument: a cellplan.Cell, not None (pybind11 would pass None as a null cell).
const std::shared_ptr<const cellplan::Cell>& cell_argument(const std::shared_ptr<const cellplan::Cell>& cell, const char* function) {
  if (!cell) throw py::type_error(std::string("cellplan.") + function + ": cell must be a cellplan.Cell (from cellplan.load_cell), got None");
  return cell;
}

std::shared_ptr<const cellplan::Cell> load(const py::object& path) {
  const std::string p = path_argument(path, "load_cell");
  py::gil_scoped_release release;
  return std::make_shared<const cellplan::Cell>(cellplan::load_cell(p));
}

PlanResult plan(const std::shared_ptr<const cellplan::Cell>& cell, std::optional<std::uint64_t> seed,
               std::optional<std::string> metric) {
  std::shared_ptr<const cellplan::Cell> c = cell_argument(cell, "plan");
  cellplan::PlanOverrides overrides;
  overrides.seed = seed;
  if (metric) {
    try {
      overrides.metric = cellplan::parse_metric(*metric);
    } catch (const cellplan::InputError& e) {
      throw cellplan::InputError("", 0, "metric", e.message());
    }
  }
  if (!overrides.empty()) {  // the cell planned, with the overrides, is the result's
    auto copy = std::make_shared<cellplan::Cell>(*cell);
    cellplan::apply_overrides(*copy, overrides);
    c = copy;
  }
  PlanResult r{c, {}};
  {
    py::gil_scoped_release release;  // planning is long; other Python threads may run
    r.plan = cellplan::plan_with_checks(*c);
  }
  return r;
}

/// The samples of trajectory.csv as a float array: t, q1..qn, qd.., qdd.., tau.., power..
/// (tau and power NaN when the robot's masses are unknown; the CSV leaves them empty).
py::array_t<double> trajectory(const PlanResult& r) {
  const cellplan::TrajectorySamples& s = r.plan.samples;
  const int n = r.cell->group.dof();
  const py::ssize_t rows = static_cast<py::ssize_t>(s.t.size()), cols = 1 + 5 * n;
  py::array_t<double> a({rows, cols});
  auto m = a.mutable_unchecked<2>();
  const bool known = r.cell->robot.dynamics_known;
  for (py::ssize_t i = 0; i < rows; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    m(i, 0) = s.t[k];
    int c = 1;
    for (const auto* v : {&s.q[k], &s.qd[k], &s.qdd[k], &s.torque[k], &s.power[k]}) {
      const bool dyn = v == &s.torque[k] || v == &s.power[k];
      for (int j = 0; j < n; ++j) m(i, c++) = dyn && !known ? std::nan("") : (*v)[j];
    }
  }
  return a;
}

std::vector<std::string> trajectory_columns(const cellplan::Cell& cell) {
  std::vector<std::string> c = {"t"};
  for (const char* prefix : {"q", "qd", "qdd", "tau", "power"}) {
    for (int a = 1; a <= cell.group.dof(); ++a) c.push_back(prefix + std::to_string(a));
  }
  return c;
}

py::object json_loads(const std::string& text) { return py::module_::import("json").attr("loads")(text); }

}  // namespace

PYBIND11_MODULE(cellplan, m) {
  m.doc() = "cellplan: collision-aware robot workcell planning (ELMO, MINPATH, time-optimal timing, drive torques)";
  py::register_exception<cellplan::InputError>(m, "InputError", PyExc_ValueError);

  py::class_<cellplan::Cell, std::shared_ptr<cellplan::Cell>>(m, "Cell", "A loaded cell file (immutable)")
      .def_property_readonly("name", [](const cellplan::Cell& c) { return c.name; })
      .def_property_readonly("file", [](const cellplan::Cell& c) { return c.file; })
      .def_property_readonly("dof", [](const cellplan::Cell& c) { return c.group.dof(); })
      .def_property_readonly("joint_names", [](const cellplan::Cell& c) { return c.group.joint_names; })
      .def_property_readonly("support_points", [](const cellplan::Cell& c) { return c.support_points.size(); })
      .def_property_readonly("seed", [](const cellplan::Cell& c) { return c.planner.seed; })
      .def("__repr__", [](const cellplan::Cell& c) {
        return "<cellplan.Cell '" + c.name + "': " + std::to_string(c.group.dof()) + " joints, " +
               std::to_string(c.support_points.size()) + " support points>";
      });

  py::class_<PlanResult>(m, "Plan", "The outcome of planning a cell")
      .def_property_readonly("status", [](const PlanResult& r) { return std::string(cellplan::to_string(r.plan.status)); })
      .def_property_readonly("duration", [](const PlanResult& r) -> std::optional<double> {
        if (r.plan.status != cellplan::PlanStatus::kSuccess || !r.plan.timing) return std::nullopt;
        return r.plan.timing->trajectory.duration();
      })
      .def_property_readonly("sequence", [](const PlanResult& r) { return r.plan.path.sequence; })
      // As the CLI withholds trajectory.csv: no samples of a plan that did not succeed.
      .def_property_readonly("trajectory", [](const PlanResult& r) -> std::optional<py::array_t<double>> {
        if (r.plan.status != cellplan::PlanStatus::kSuccess) return std::nullopt;
        return trajectory(r);
      })
      .def_property_readonly("trajectory_columns", [](const PlanResult& r) { return trajectory_columns(*r.cell); })
      .def_property_readonly("diagnosis", [](const PlanResult& r) { return r.plan.diagnosis; })
      .def_property_readonly("warnings", [](const PlanResult& r) { return cellplan::check_verdict(*r.cell, r.plan).warnings; })
      .def("json", [](const PlanResult& r) { return json_loads(cellplan::dump_json(cellplan::plan_to_json(*r.cell, r.plan))); },
           "plan.json as a dict")
      .def("__repr__", [](const PlanResult& r) {
        std::string s = "<cellplan.Plan " + std::string(cellplan::to_string(r.plan.status));
        if (r.plan.timing) s += ", " + cellplan::format_number(r.plan.timing->trajectory.duration()) + " s";
        return s + ">";
      });

  m.def("load_cell", &load, py::arg("path"),
        "Loads and validates a cell file, a str or os.PathLike (raises InputError, TypeError for another type)");
  m.def("plan", &plan, py::arg("cell"), py::arg("seed") = py::none(), py::arg("metric") = py::none(),
        "Plans the cell as `cellplan plan` does; seed and metric ('time' or 'energy') override planner.seed and "
        "planner.metric, as the CLI's --seed and --metric do");
  m.def(
      "check",
      [](const std::shared_ptr<const cellplan::Cell>& cell) {
        const PlanResult r = plan(cell_argument(cell, "check"), std::nullopt, std::nullopt);
        const cellplan::CheckVerdict v = cellplan::check_verdict(*r.cell, r.plan);
        return json_loads(cellplan::dump_json(cellplan::check_to_json(*r.cell, r.plan, v)));
      },
      py::arg("cell"), "The deployment verdict as `cellplan check --json` prints it");
}
