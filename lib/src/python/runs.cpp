// Closed loops from Python: tubempc.run(scenario) and Experiment.run() return a Run, the library's
// GaitRunResult with its arrays viewed without copies.
#include <pybind11/stl/filesystem.h>

#include "bindings.hpp"
#ifdef TUBEMPC_HAVE_ROBOT
#include "tubempc/plant/robot_plant.hpp"
#endif
#include "tubempc/gait/balance.hpp"
#include "tubempc/gait/lip_residual.hpp"

namespace tubempc::python {

RunRecord run_experiment(GaitExperiment& g) {
  RunRecord r;
  r.result = g.run();
  r.summary_json = run_summary_json(r.result.summary, g);
  r.robot = g.plant_model->can_fall();
  r.model_omega = g.plant_model->model_omega();
  r.delta = g.plan.dt;
  r.plan = g.plane_plan;
#ifdef TUBEMPC_HAVE_ROBOT
  if (RobotPlantRun* robot = g.run_as<RobotPlantRun>()) {
    r.landings = std::move(robot->landed);
    r.joints = std::move(robot->joints);
  }
#endif
  const auto& log = r.result.log;
  const Eigen::Index n = Eigen::Index(log.size());
  r.state.resize(n, 6);
  r.reference.resize(n, 6);
  r.input.resize(n, 2);
  r.disturbance.resize(n, 2);
  r.dcm_error.resize(n, 2);
  r.box_lower.resize(n, 2);
  r.box_upper.resize(n, 2);
  r.t.resize(n);
  r.polygon_margin.resize(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const GaitStepLog& L = log[size_t(k)];
    r.t(k) = L.t;
    r.polygon_margin(k) = L.polygon_margin;
    for (int a = 0; a < 2; ++a) {
      r.state.block<1, 3>(k, 3 * a) = L.x[a].transpose();
      r.reference.block<1, 3>(k, 3 * a) = L.x_ref[a].transpose();
      r.input(k, a) = L.u[a];
      r.disturbance(k, a) = L.w[a];
      r.dcm_error(k, a) = L.dcm_error[a];
      r.box_lower(k, a) = L.box_lower[a];
      r.box_upper(k, a) = L.box_upper[a];
    }
  }
  return r;
}

namespace {

// samples x 2 x 3 over a row-major samples x 6 matrix: per axis (x_c, xdot_c, x_z), or per foot (fx, fy, fz).
template <typename M>
py::array axes_view(const M& m, py::handle owner) {
  return view(m.data(), m.rows(), 6, owner).attr("reshape")(m.rows(), 2, 3);
}

template <typename M>
py::array matrix_view(const M& m, py::handle owner) {
  return view(m.data(), m.rows(), m.cols(), owner);
}

py::array vector_view(const Eigen::VectorXd& v, py::handle owner) { return view(v.data(), v.size(), 1, owner).attr("reshape")(v.size()); }

}  // namespace

void bind_runs(py::module_& m) {
  py::class_<RunRecord>(m, "Run", R"(One closed loop of the gait (simulate_gait on the LIP, or the multibody humanoid):
per sample k the true state x_k = (x_c, xdot_c, x_z) of each axis, the reference, the input
u = xdot_z, the disturbance w, the true-polygon margin of the ZMP and the DCM error
|x_u - x_u,ref| with x_u = x_c + xdot_c / omega*. Arrays are read-only views of the result.)")
      .def_property_readonly("t", [](py::object self) { return vector_view(self.cast<const RunRecord&>().t, self); }, "[s]")
      .def_property_readonly("state", [](py::object self) { return axes_view(self.cast<const RunRecord&>().state, self); },
                             "samples x 2 x 3: per axis (0: x, 1: y) x_c [m], xdot_c [m/s], x_z [m]")
      .def_property_readonly("reference", [](py::object self) { return axes_view(self.cast<const RunRecord&>().reference, self); },
                             "samples x 2 x 3, as state: the nominal gait")
      .def_property_readonly("input", [](py::object self) { return matrix_view(self.cast<const RunRecord&>().input, self); },
                             "samples x 2: u = xdot_z [m/s]")
      .def_property_readonly("disturbance", [](py::object self) { return matrix_view(self.cast<const RunRecord&>().disturbance, self); },
                             "samples x 2: w")
      .def_property_readonly("zmp", [](py::object self) -> py::object { return axes_view(self.cast<const RunRecord&>().state, self)[py::make_tuple(py::ellipsis(), 2)]; },
                             "samples x 2: the true ZMP (x, y) [m]")
      .def_property_readonly("box_lower", [](py::object self) { return matrix_view(self.cast<const RunRecord&>().box_lower, self); })
      .def_property_readonly("box_upper", [](py::object self) { return matrix_view(self.cast<const RunRecord&>().box_upper, self); })
      .def_property_readonly("dcm_error", [](py::object self) { return matrix_view(self.cast<const RunRecord&>().dcm_error, self); })
      .def_property_readonly("polygon_margin", [](py::object self) { return vector_view(self.cast<const RunRecord&>().polygon_margin, self); },
                             "signed distance of the true ZMP to the true support polygon [m] (> 0 inside; NaN on the robot at a sample with no foot on the floor)")
      .def_property_readonly("trajectory", [](const RunRecord& r) { return columns(r.result.to_csv()); },
                             "{column: array}: the columns of `tubempc run`'s trajectory.csv (status codes as numbers)")
      .def("to_csv", [](const RunRecord& r) { return r.result.to_csv().to_string(); }, "trajectory.csv's text")
      .def_property_readonly("summary", [](const RunRecord& r) { return json_value(r.summary_json); },
                             "summary.json as a dict")
      .def_property_readonly("balanced", [](const RunRecord& r) { return is_balanced(r.result.summary); },
                             "the one definition of balance (gait/balance.hpp): every sample in the true polygon, no "
                             "infeasible QP, the DCM within its limit, the whole plan")
      .def_property_readonly("balance_failure", [](const RunRecord& r) { return balance_failure(r.result.summary); },
                             "why not balanced ('' when balanced)")
      .def_readonly("is_robot", &RunRecord::robot)
      .def_property_readonly("landings",
                             [](const RunRecord& r) {
                               py::list l;
                               for (const FootLanding& f : r.landings) {
                                 py::dict d;
                                 d["contact"] = f.contact;
                                 d["t"] = f.t;
                                 d["position_error"] = f.position_error;
                                 d["yaw_error"] = f.yaw_error;
                                 l.append(d);
                               }
                               return l;
                             },
                             "robot: every touchdown (the plan's contact, planned time, position [m] and yaw [rad] error)")
      .def_property_readonly("joint_names", [](const RunRecord& r) { return r.joints.joints; },
                             "robot: the actuated joints, in actuator order (the columns of the joint arrays)")
      .def_property_readonly("joint_positions", [](py::object self) { return matrix_view(self.cast<const RunRecord&>().joints.q, self); },
                             "robot: samples x joints [rad] (joints.csv's q_ columns)")
      .def_property_readonly("joint_velocities", [](py::object self) { return matrix_view(self.cast<const RunRecord&>().joints.qdot, self); },
                             "robot: samples x joints [rad/s]")
      .def_property_readonly("joint_torques", [](py::object self) { return matrix_view(self.cast<const RunRecord&>().joints.tau, self); },
                             "robot: samples x joints, the servo's torque [N m] (actuator plus the legs' joint damping)")
      .def_property_readonly("contact_forces",
                             [](py::object self) { return axes_view(self.cast<const RunRecord&>().joints.contact_force, self); },
                             "robot: samples x 2 x 3, the floor's force on the left and the right foot (world frame, z up) [N]")
      .def(
          "lip_residuals",
          [](const RunRecord& r) {
            LipResiduals res;
            LipResidualPhases phases;
            {
              py::gil_scoped_release release;
              res = lip_residuals(r.result, r.model_omega, r.delta);
              phases = lip_residuals_by_phase(res, r.plan);
            }
            py::dict d;
            d["table"] = columns(res.to_csv());
            d["stats"] = json_value(res.to_json());
            d["by_phase"] = json_value(phases.to_json());
            return d;
          },
          R"(The one-step residual of the measured state against the model's prediction,
x_{k+1} - (A x_k + B u_k) per axis (gait/lip_residual.hpp): the w that eqs. 17-19 model;
by_phase: the statistics in double and in single support.)")
      .def("__repr__", [](const RunRecord& r) {
        const GaitSummary& s = r.result.summary;
        return "<tubempc.Run: " + std::to_string(s.steps) + " samples, " + (is_balanced(s) ? "balanced" : "NOT balanced: " + balance_failure(s)) + ">";
      });

  m.def(
      "run",
      [](const GaitScenario& s) {
        py::gil_scoped_release release;
        GaitExperiment g = build_gait_experiment(s);
        return run_experiment(g);
      },
      py::arg("scenario"),
      "Builds the scenario's experiment and runs its closed loop: the numbers `tubempc run SCENARIO` writes.");
}

}  // namespace tubempc::python
