// Plans, gait scenarios, the formulation registry and built experiments, from Python.
#include <pybind11/stl/filesystem.h>

#include <sstream>

#include "bindings.hpp"
#include "tubempc/experiment/push.hpp"
#include "tubempc/formulations/formulation.hpp"
#include "tubempc/gait/footstep_plan.hpp"
#include "tubempc/gait/plane_plan.hpp"
#include "tubempc/io/gait_scenario.hpp"
#include "tubempc/io/plan.hpp"
#include "tubempc/sim/disturbance_source.hpp"

namespace tubempc::python {

namespace {

const char* kind_name(PlanePhase::Kind k) { return k == PlanePhase::Kind::kSingleSupport ? "single-support" : "double-support"; }

void check_axis(int axis) {
  if (axis != 0 && axis != 1) throw InvalidValueError("axis: " + std::to_string(axis) + " is not 0 (x, sagittal) or 1 (y, lateral)");
}

}  // namespace

void check_sample(const SampledPlan& plan, int k) {
  if (k < 0 || k >= plan.samples)
    throw InvalidValueError("sample: " + std::to_string(k) + " is outside the plan's 0.." + std::to_string(plan.samples - 1));
}

CsvTable horizon_bounds_of(const GaitExperiment& g, int k) {
  check_sample(g.plan, k);
  return horizon_bounds_table(*g.x, *g.y, k, g.plan.dt);
}

void bind_scenarios(py::module_& m) {
  py::class_<PlanePlan>(m, "Plan", R"(A footstep plan in the plane (DESIGN §3): contacts (foot, x, y, z, yaw), the
walking controller's timing, the sole and the CoM height. Contacts 0 and 1 are the initial stance;
step k lands contact k + 2 after a single support on contact k + 1.)")
      .def_readonly("name", &PlanePlan::name)
      .def_readonly("com_height", &PlanePlan::com_height, "the plan's CoM height [m]")
      .def_property_readonly("num_steps", &PlanePlan::num_steps)
      .def_property_readonly("duration", &PlanePlan::duration, "[s]")
      .def_property_readonly("has_height_changes", &PlanePlan::has_height_changes)
      .def_property_readonly(
          "contacts",
          [](const PlanePlan& p) {
            py::array_t<double> a({py::ssize_t(p.contacts.size()), py::ssize_t(4)});
            auto v = a.mutable_unchecked<2>();
            for (size_t i = 0; i < p.contacts.size(); ++i) {
              const Contact& c = p.contacts[i];
              v(py::ssize_t(i), 0) = c.x, v(py::ssize_t(i), 1) = c.y, v(py::ssize_t(i), 2) = c.z, v(py::ssize_t(i), 3) = c.yaw;
            }
            return a;
          },
          "contacts x 4 array: x, y, z [m], yaw [rad]")
      .def_property_readonly("feet",
                             [](const PlanePlan& p) {
                               std::vector<std::string> f;
                               for (const Contact& c : p.contacts) f.push_back(to_string(c.foot));
                               return f;
                             })
      .def_property_readonly("sole", [](const PlanePlan& p) {
        py::dict d;
        d["half_length"] = p.sole.half_length;
        d["half_width"] = p.sole.half_width;
        return d;
      })
      .def_property_readonly("phases",
                             [](const PlanePlan& p) {
                               py::list l;
                               for (const PlanePhase& ph : p.phases()) {
                                 py::dict d;
                                 d["kind"] = kind_name(ph.kind);
                                 d["t_start"] = ph.t_start;
                                 d["duration"] = ph.duration;
                                 d["support"] = ph.support_second < 0 ? py::make_tuple(ph.support_first) : py::make_tuple(ph.support_first, ph.support_second);
                                 l.append(d);
                               }
                               return l;
                             })
      .def("to_yaml", &plan_to_yaml, "The plan as the YAML `tubempc standard-plans` writes.")
      .def("__repr__", [](const PlanePlan& p) {
        return "<tubempc.Plan '" + p.name + "': " + std::to_string(p.num_steps()) + " steps, " + format_double(p.duration()) + " s>";
      });
  m.def("load_plan", [](const std::filesystem::path& path) { return load_plan(path); }, py::arg("path"),
        "Reads a footstep plan (YAML, datasets/README.md); ScenarioError names the field.");
  m.def("parse_plan", [](const std::string& text) { return parse_plan(text); }, py::arg("yaml_text"));
  m.def("standard_plans", &standard_plans, "The four standard plans (straight_10, turning_12, side_step_8, stop_and_go_10).");

  py::class_<Formulation>(m, "Formulation", R"(A registered gait controller formulation: its key (scenario files, sweeps, CSV),
label, description, source, whether it restricts the constraints by the scenario's disturbance
bound (the tube), and the key of its nominal counterpart.)")
      .def_readonly("key", &Formulation::key)
      .def_readonly("label", &Formulation::label)
      .def_readonly("description", &Formulation::description)
      .def_readonly("source", &Formulation::source)
      .def_readonly("restricted", &Formulation::restricted)
      .def_readonly("nominal", &Formulation::nominal, "the key of the same controller without its restriction ('' if none)")
      .def("__repr__", [](const Formulation& f) { return "<tubempc.Formulation '" + f.key + "'>"; });
  m.def("formulations", []() { return default_formulations().all(); }, "The registered formulations, in their table order.");
  m.def("formulation", [](const std::string& key) { return default_formulations().at(key, "key"); }, py::arg("key"),
        "The registry's entry for `key`; ScenarioError lists the keys.");

  py::class_<GaitScenario>(m, "GaitScenario", R"(A gait scenario (YAML `kind: gait`, datasets/README.md): the LIP model
  xddot_c = omega^2 (x_c - x_z),  omega = sqrt(g / h),  u = xdot_z,
sampled at delta with horizon N, a footstep plan, the formulation, the disturbance per axis
(w in [lower, upper] through D), the plant's omega* = omega * plant_omega_scale, and the tube.
Values are copied: setting a property changes this object only.)")
      .def(py::init<const GaitScenario&>(), "A copy.")
      .def_readwrite("name", &GaitScenario::name)
      .def_readwrite("formulation", &GaitScenario::formulation, "a registry key (checked when the experiment is built)")
      .def_property(
          "horizon", [](const GaitScenario& s) { return s.horizon; },
          [](GaitScenario& s, int n) {
            if (n < 1) throw InvalidValueError("horizon: " + std::to_string(n) + "; the horizon needs at least 1 step");
            s.horizon = s.lqr.horizon = s.is_mpc.horizon = n;
          },
          "N, the prediction horizon (samples)")
      .def_property(
          "zmp_box_y_weight", [](const GaitScenario& s) { return s.zmp_box_y_weight; },
          [](GaitScenario& s, double k) {
            if (!(k > 0) || !(k <= kMaxZmpBoxYWeight)) {
              throw InvalidValueError("zmp_box_y_weight: " + format_double(k) + "; expected in (0, " + format_double(kMaxZmpBoxYWeight) + "]");
            }
            s.zmp_box_y_weight = k;
          },
          "k: the ZMP box inside a turned sole maximises hx hy^k (sampling.zmp_box_y_weight; 1, the default: the largest area)")
      .def_property(
          "delta", [](const GaitScenario& s) { return s.delta; },
          [](GaitScenario& s, double d) {
            if (!(d > 0)) throw InvalidValueError("delta: " + format_double(d) + " s; the sampling time must be > 0");
            s.delta = d;
          },
          "the sampling time [s]")
      .def_readonly("com_height", &GaitScenario::com_height, "the model's h [m]")
      .def_readonly("gravity", &GaitScenario::gravity)
      .def_property_readonly("omega", &GaitScenario::omega, "the model's omega = sqrt(g / h) [1/s]")
      .def_readonly("plan", &GaitScenario::plan)
      .def_readonly("plan_source", &GaitScenario::plan_source)
      .def_readwrite("plant_omega_scale", &GaitScenario::plant_omega_scale, "omega* = omega * this (the plant's true CoM height)")
      .def_readwrite("start_at_rest", &GaitScenario::start_at_rest)
      .def_readwrite("tube_omega_error", &GaitScenario::tube_omega_error, "e of the tube's omega (1 +- e) term (DESIGN §5), or None")
      .def_readonly("plant_kind", &GaitScenario::plant_kind, "plant.kind: a key of the plant kinds' registry")
      .def_property_readonly("D", [](const GaitScenario& s) { return Eigen::Vector3d(s.D); }, "the disturbance input, as given")
      .def(
          "disturbance",
          [](const GaitScenario& s, int axis) {
            check_axis(axis);
            py::dict d;
            d["lower"] = s.axis[axis].lower;
            d["upper"] = s.axis[axis].upper;
            d["seed"] = s.axis[axis].generator.seed;
            d["vertex"] = s.axis[axis].generator.vertex;
            return d;
          },
          py::arg("axis"), "W on one axis (0: x, 1: y): {lower, upper, seed, vertex}.")
      .def(
          "set_disturbance",
          [](GaitScenario& s, int axis, double lower, double upper) {
            check_axis(axis);
            if (!(lower <= upper)) throw InvalidValueError("disturbance: lower " + format_double(lower) + " > upper " + format_double(upper));
            s.axis[axis].lower = lower;
            s.axis[axis].upper = upper;
          },
          py::arg("axis"), py::arg("lower"), py::arg("upper"))
      .def(
          "set_generator",
          [](GaitScenario& s, const std::string& kind, std::optional<std::uint32_t> seed) {
            check_draws_scenario_disturbance(s, "set_generator");
            const DisturbanceKind k = parse_disturbance_kind(kind);
            for (int a = 0; a < 2; ++a) {
              s.axis[a].generator.kind = k;
              if (seed) s.axis[a].generator.seed = axis_seed(*seed, a);
            }
          },
          py::arg("kind"), py::arg("seed") = py::none(),
          "The disturbance generator on both axes (what `tubempc run --disturbance KIND` sets); a seed gives the x axis "
          "`seed` and the y axis `seed + 1000` (the one seeding rule, as with_push and the scenario file's defaults).")
      .def(
          "with_push",
          [](const GaitScenario& s, const std::string& direction, const std::string& generator, double wbar, std::uint32_t seed) {
            return with_push(s, direction, generator, wbar, seed);
          },
          py::arg("direction"), py::arg("generator"), py::arg("wbar"), py::arg("seed") = 1,
          R"(The scenario under a push of amplitude wbar, as `margins` and `sweep` apply it:
direction eq17 (|w| <= wbar on xddot_c), eq18 (on xdot_z) or eq19 (on xdot_c), generator
constant+, constant-, flip, random or adversarial; the tube's W is the push's box.)")
      .def(
          "on_plan", [](const GaitScenario& s, const PlanePlan& p, const std::string& source) { return scenario_on_plan(s, p, source); },
          py::arg("plan"), py::arg("source") = "python",
          "The scenario on another plan (the CoM-height rule of compare and sweep).")
      .def(
          "nominal",
          [](const GaitScenario& s) {
            GaitScenario n = s;
            n.formulation = default_formulations().nominal_of(s.formulation);
            return n;
          },
          "The scenario under its formulation's nominal counterpart (`run --nominal`).")
      .def("__repr__", [](const GaitScenario& s) {
        return "<tubempc.GaitScenario '" + s.name + "': " + s.formulation + ", N = " + std::to_string(s.horizon) + ", delta = " +
               format_double(s.delta) + ", plan " + s.plan.name + ">";
      });
  m.def("load_scenario", [](const std::filesystem::path& path) { return load_gait_scenario(path); }, py::arg("path"),
        "Reads a gait scenario (YAML, `kind: gait`); relative paths resolve from its folder. ScenarioError names the key.");
  m.def("parse_scenario",
        [](const std::string& text, const std::filesystem::path& base_dir) { return parse_gait_scenario(text, base_dir); },
        py::arg("text"), py::arg("base_dir") = ".", "A gait scenario from YAML (or JSON) text; base_dir resolves relative files.");

  py::class_<Experiment>(m, "Experiment", R"(A gait scenario made runnable (build_gait_experiment, the one mapping every tool
uses): the sampled plan, the formulation's two axis controllers, the tube's W per axis and the plant.)")
      .def_property_readonly("formulation", [](const Experiment& e) { return e.g.formulation->key; })
      .def_property_readonly("samples", [](const Experiment& e) { return e.g.plan.samples; })
      .def_property_readonly("horizon", [](const Experiment& e) { return e.g.plan.horizon; })
      .def_property_readonly("dt", [](const Experiment& e) { return e.g.plan.dt; })
      .def_property_readonly("plant_omega", [](const Experiment& e) { return e.g.plant.omega; }, "omega* of the LIP plant")
      .def_property_readonly("is_robot", [](const Experiment& e) { return e.g.plant_model->can_fall(); }, "the plant can fall (the robot)")
      .def_property_readonly("box_lower", [](const Experiment& e) -> const Eigen::MatrixXd& { return e.g.plan.box_lower; },
                             "(samples + N + 1) x 2: the ZMP box's lower corner per padded sample")
      .def_property_readonly("box_upper", [](const Experiment& e) -> const Eigen::MatrixXd& { return e.g.plan.box_upper; })
      .def_property_readonly("zmp_reference", [](const Experiment& e) -> const Eigen::MatrixXd& { return e.g.plan.zmp_reference; })
      .def(
          "polygon",
          [](const Experiment& e, int k) {
            const GaitExperiment& g = e.g;
            if (k < 0) throw InvalidValueError("sample: " + std::to_string(k) + " < 0");
            const ConvexPolygon& p = g.plan.polygon(k);
            Eigen::MatrixXd v(p.vertices.size(), 2);
            for (size_t i = 0; i < p.vertices.size(); ++i) v.row(Eigen::Index(i)) = p.vertices[i].transpose();
            return v;
          },
          py::arg("sample"), "The true support polygon at sample k (vertices x 2, counter-clockwise).")
      .def(
          "reference_states",
          [](const Experiment& e, int axis) {
            const GaitExperiment& g = e.g;
            check_axis(axis);
            return Eigen::MatrixXd(g.axis(axis).reference_states());
          },
          py::arg("axis"), "The nominal trajectory (padded samples x 3: x_c, xdot_c, x_z) the DCM check compares with.")
      .def(
          "tube_disturbance",
          [](const Experiment& e, int axis) {
            const GaitExperiment& g = e.g;
            check_axis(axis);
            py::dict d;
            d["D"] = Eigen::Vector3d(g.tube_disturbance[axis].D);
            d["lower"] = g.tube_disturbance[axis].lower;
            d["upper"] = g.tube_disturbance[axis].upper;
            return d;
          },
          py::arg("axis"), "The W a restricted formulation tightens by on this axis: w in [lower, upper] through D.")
      .def(
          "describe_restriction",
          [](const Experiment& e, int axis, int k) {
            const GaitExperiment& g = e.g;
            check_axis(axis);
            return g.axis(axis).describe_restriction(k);
          },
          py::arg("axis"), py::arg("sample") = 0)
      .def(
          "condensed_qp",
          [](const Experiment& e, int axis, int k, const Eigen::Vector3d& x) {
            const GaitExperiment& g = e.g;
            check_axis(axis);
            check_sample(g.plan, k);
            return g.axis(axis).condensed_qp(k, x);
          },
          py::arg("axis"), py::arg("sample"), py::arg("state"),
          "The QP that the axis controller solves at sample k from state x (what `run --dump-qp` writes).")
      .def(
          "horizon_bounds",
          [](const Experiment& e, int k) { return columns(horizon_bounds_of(e.g, k)); },
          py::arg("sample") = 0,
          "The ZMP bounds of prediction steps j = 1..N at sample k, before and after the restriction (the CSV of `tubempc sets`).")
      .def(
          "run",
          [](Experiment& e) {
            if (e.ran) throw InvalidValueError("Experiment.run: this experiment has run; its controllers keep their state, so build it again (tubempc.build) to rerun");
            e.ran = true;
            py::gil_scoped_release release;
            return run_experiment(e.g);
          },
          "Runs the closed loop once (an experiment's controllers keep their state: build again to rerun).");
  m.def(
      "build",
      [](const GaitScenario& s) {
        py::gil_scoped_release release;
        return Experiment{build_gait_experiment(s)};
      },
      py::arg("scenario"),
      "Builds the scenario's experiment. DegenerateSetError where the restriction is empty, IllConditionedError for a "
      "horizon beyond double precision, ScenarioError for an unknown formulation.");
  m.def("robot_plant_available", &robot_plant_available, "Whether this build has the MuJoCo humanoid plant (plant.kind: mujoco).");
}

}  // namespace tubempc::python
