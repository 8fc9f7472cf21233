// Identification from Python: walking logs (a CSV file, arrays, or a simulated run) and the Ceres
// fit of omega and the push bound that a scenario's tube includes.
#include <pybind11/stl/filesystem.h>


#include "bindings.hpp"
#include "tubempc/experiment/synthetic_log.hpp"
#include "tubempc/fit/gait_log.hpp"
#include "tubempc/fit/lip_fit.hpp"

namespace tubempc::python {

namespace {

const char* status_name(LipFitResult::Status s) {
  switch (s) {
    case LipFitResult::Status::kNotRun: return "NOT_RUN";
    case LipFitResult::Status::kConverged: return "CONVERGED";
    case LipFitResult::Status::kNoConvergence: return "NO_CONVERGENCE";
    case LipFitResult::Status::kFailed: return "FAILED";
    case LipFitResult::Status::kRefused: return "REFUSED";
  }
  return "?";
}

LipFitOptions::Loss loss_of(const std::string& name) {
  if (name == "cauchy") return LipFitOptions::Loss::kCauchy;
  if (name == "huber") return LipFitOptions::Loss::kHuber;
  if (name == "none") return LipFitOptions::Loss::kNone;
  throw InvalidValueError("loss: '" + name + "' is not one of cauchy, huber, none");
}

// Arrays -> the log's CSV text (GaitLog::to_csv) -> parse_gait_log: arrays are checked exactly as a
// file is (%.17g round-trips every double).
GaitLog log_of_arrays(const Eigen::VectorXd& t, const Eigen::MatrixXd& com, const Eigen::MatrixXd& zmp,
                      const std::optional<Eigen::MatrixXd>& velocity) {
  const Eigen::Index n = t.size();
  auto check = [&](const Eigen::MatrixXd& M, const char* name) {
    if (M.rows() != n || M.cols() != 2)
      throw DimensionError(std::string(name) + ": " + std::to_string(M.rows()) + " x " + std::to_string(M.cols()) + ", expected " +
                           std::to_string(n) + " x 2 (samples x (x, y), as t)");
  };
  check(com, "com");
  check(zmp, "zmp");
  if (velocity) check(*velocity, "com_velocity");
  GaitLog log;
  log.t = t;
  log.com = com;
  log.zmp = zmp;
  if (velocity) log.com_velocity = *velocity;
  return parse_gait_log(log.to_csv());
}

}  // namespace

void bind_fit(py::module_& m) {
  py::class_<GaitLog>(m, "GaitLog", R"(A walking log: time, the CoM and the ZMP on both axes (samples x 2), optionally the
CoM velocity; gaps (intervals above 5 x the median) are not spanned by the fit.)")
      .def_readonly("t", &GaitLog::t)
      .def_readonly("com", &GaitLog::com)
      .def_readonly("zmp", &GaitLog::zmp)
      .def_readonly("com_velocity", &GaitLog::com_velocity, "samples x 2, or 0 x 2 when not logged")
      .def_property_readonly("has_velocity", &GaitLog::has_velocity)
      .def_readonly("median_interval", &GaitLog::median_interval)
      .def_readonly("gaps", &GaitLog::gaps)
      .def("__len__", &GaitLog::size)
      .def("to_csv", &GaitLog::to_csv, "The log in the format `tubempc fit` reads.");
  m.def(
      "load_gait_log",
      [](const std::filesystem::path& p, const std::string& columns) {
        GaitLogOptions o;
        if (!columns.empty()) o.columns = GaitLogColumns::parse_mapping(columns);
        return load_gait_log(p, o);
      },
      py::arg("path"), py::arg("columns") = "", "A log CSV; columns maps other header names (\"t=time,com_x=cx\").");
  m.def("gait_log", &log_of_arrays, py::arg("t"), py::arg("com"), py::arg("zmp"), py::arg("com_velocity") = py::none(),
        "A log from arrays (t: samples, com and zmp: samples x 2), checked as a file is.");
  m.def(
      "simulate_log",
      [](const GaitScenario& s, double position_sigma, double velocity_sigma, double outliers, double outlier_size, bool velocity,
         std::uint32_t seed) {
        LogNoise n;
        n.position_sigma = position_sigma;
        n.velocity_sigma = velocity_sigma;
        n.outlier_fraction = outliers;
        n.outlier_size = outlier_size;
        n.velocity = velocity;
        n.seed = seed;
        std::string why;
        if (!n.IsValid(&why)) throw InvalidValueError("simulate_log: " + why);
        py::gil_scoped_release release;
        GaitExperiment g = build_gait_experiment(s);
        const GaitRunResult run = simulate_gait(g.plan, *g.x, *g.y, g.plant);
        return make_gait_log(run, n);
      },
      py::arg("scenario"), py::arg("position_sigma") = LogNoise{}.position_sigma, py::arg("velocity_sigma") = LogNoise{}.velocity_sigma,
      py::arg("outliers") = LogNoise{}.outlier_fraction, py::arg("outlier_size") = LogNoise{}.outlier_size,
      py::arg("velocity") = LogNoise{}.velocity, py::arg("seed") = LogNoise{}.seed,
      "`tubempc simulate-log`: the scenario's closed loop on the LIP plant, logged with Gaussian noise and outliers.");

  py::class_<LipFitResult>(m, "FitResult", R"(The LIP fitted to a log (DESIGN §6): omega of xddot_c = omega^2 (x_c - x_z + b)
with its interval, the CoM height h = g / omega^2, the ZMP offsets b, and the push bound w_max per
axis (omega^2 b included: a steady push and a sensor bias are one in the LIP). Status CONVERGED
only when every check passed (REFUSED, FAILED, NO_CONVERGENCE: message says why).)")
      .def_property_readonly("status", [](const LipFitResult& r) { return std::string(status_name(r.status)); })
      .def_readonly("method", &LipFitResult::method)
      .def_readonly("omega", &LipFitResult::omega)
      .def_readonly("omega_sigma", &LipFitResult::omega_sigma)
      .def_readonly("omega_lower", &LipFitResult::omega_lower)
      .def_readonly("omega_upper", &LipFitResult::omega_upper)
      .def_readonly("com_height", &LipFitResult::com_height)
      .def_readonly("com_height_lower", &LipFitResult::com_height_lower)
      .def_readonly("com_height_upper", &LipFitResult::com_height_upper)
      .def_readonly("confidence", &LipFitResult::confidence)
      .def_readonly("zmp_offset", &LipFitResult::zmp_offset)
      .def_readonly("w_max", &LipFitResult::w_max, "the fragment's push bound per axis [m/s^2]")
      .def_readonly("w_quantile", &LipFitResult::w_quantile)
      .def_readonly("residual_max", &LipFitResult::residual_max)
      .def_readonly("push_window", &LipFitResult::push_window)
      .def_readonly("residuals", &LipFitResult::residuals)
      .def_readonly("iterations", &LipFitResult::iterations)
      .def_readonly("seconds", &LipFitResult::seconds)
      .def_readonly("message", &LipFitResult::message)
      .def("brief_report", &LipFitResult::BriefReport)
      .def("to_yaml", &LipFitResult::to_yaml, py::arg("source"),
           "The fragment a gait scenario includes (model.com_height, tube.omega_error, the disturbance bounds).");
  m.def(
      "fit",
      [](const GaitLog& log, const std::string& loss, int window, double confidence, int push_window) {
        LipFitOptions o;
        o.loss = loss_of(loss);
        o.window = window;
        o.confidence = confidence;
        o.push_window = push_window;
        std::string why;
        if (!o.IsValid(&why)) throw InvalidValueError("fit options: " + why);
        py::gil_scoped_release release;
        return fit_lip(log, o);
      },
      py::arg("log"), py::arg("loss") = "cauchy", py::arg("window") = 25, py::arg("confidence") = 0.95, py::arg("push_window") = 0,
      "`tubempc fit`: omega, the ZMP offsets and the push bound from a log (Ceres, robust loss).");
}

}  // namespace tubempc::python
