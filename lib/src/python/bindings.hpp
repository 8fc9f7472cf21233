// The pieces of the tubempc Python module (module.cpp calls each bind_* once) and the conversions
// they share. The module is a thin layer: every number it returns is computed by the C++ library,
// the same code the command-line program runs.
#pragma once

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>

#include "tubempc/io/files.hpp"

namespace tubempc::python {

namespace py = pybind11;

void bind_errors(py::module_& m);
void bind_scenarios(py::module_& m);
void bind_runs(py::module_& m);
void bind_sets(py::module_& m);
void bind_qp(py::module_& m);
void bind_studies(py::module_& m);
void bind_fit(py::module_& m);

// A CSV table as {column: 1-D float64 array} in the header's order (the CLI's CSV, unrounded).
py::dict columns(const CsvTable& table);
// A JSON text (what the CLI writes) as Python values (json.loads: the same numbers bit for bit).
py::object json_value(const std::string& text);
// A read-only NumPy view of `rows x cols` doubles at `data` (row-major), kept alive by `owner`.
py::array view(const double* data, py::ssize_t rows, py::ssize_t cols, py::handle owner);

}  // namespace tubempc::python

#include "tubempc/experiment/gait_experiment.hpp"
#include "tubempc/robot/humanoid_gait.hpp"

namespace tubempc::python {

// One closed loop's record: the library's result, the robot's landings, joints and contact forces
// (plant.kind = mujoco), and the per-sample quantities as contiguous row-major arrays that the
// Python properties view without copying.
struct RunRecord {
  GaitRunResult result;
  std::string summary_json;  // run_summary_json: summary.json as `tubempc run` writes it
  bool robot = false;
  double model_omega = 0.0, delta = 0.0;
  std::vector<FootLanding> landings;
  PlanePlan plan;           // the plan walked (the residuals' phases)
  HumanoidJointLog joints;  // robot: joints and contact forces per sample (empty on the LIP)
  Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor> state, reference;  // per axis (x_c, xdot_c, x_z)
  Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor> input, disturbance, dcm_error, box_lower, box_upper;
  Eigen::VectorXd t, polygon_margin;
};
// A built experiment as Python holds it: it runs once (its controllers keep their state).
struct Experiment {
  GaitExperiment g;
  bool ran = false;
};

// InvalidValueError for a sample k outside the plan; the horizon's ZMP bounds at sample k (the
// CSV of `tubempc sets`, horizon_bounds_table) after that check.
void check_sample(const SampledPlan& plan, int k);
CsvTable horizon_bounds_of(const GaitExperiment& g, int k);

// Runs the experiment (the caller has released the GIL) and fills the record.
RunRecord run_experiment(GaitExperiment& experiment);

}  // namespace tubempc::python
