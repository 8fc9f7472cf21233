// The only translation unit with Ceres (with the benchmark's and the tests' callers of fit_lip).
#include "tubempc/fit/lip_fit.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "tubempc/common/errors.hpp"
#include "tubempc/common/number_text.hpp"
#include "tubempc/model/lti_system.hpp"

namespace tubempc {

namespace {

// The exact discrete LIP over dt with the ZMP linear from z0 to z1 (DESIGN §3).
template <typename T>
void lip_step(const T& om, double dt, const T& xc, const T& vc, const T& z0, const T& z1, T* xn, T* vn) {
  using std::cosh;
  using std::sinh;
  const T ch = cosh(om * dt), sh = sinh(om * dt);
  const T u = (z1 - z0) / dt;
  *xn = ch * xc + sh / om * vc + (T(1.0) - ch) * z0 + (T(dt) - sh / om) * u;
  *vn = om * sh * xc + ch * vc - om * sh * z0 + (T(1.0) - ch) * u;
}

// One-step prediction of the logged state (velocity logged), residuals normalised by scale.
struct OneStep {
  double dt, x0, v0, z0, z1, x1, v1, sx, sv;
  template <typename T>
  bool operator()(const T* om, const T* b, T* r) const {
    T xn, vn;
    lip_step(om[0], dt, T(x0), T(v0), T(z0) - b[0], T(z1) - b[0], &xn, &vn);
    r[0] = (T(x1) - xn) / sx;
    r[1] = (T(v1) - vn) / sv;
    return true;
  }
};

// Multiple shooting: a window's CoM positions from its own initial state s = (x0, v0).
struct Window {
  std::vector<double> dt, z, x;  // dt[j]: from sample j to j + 1; z, x: the window's samples
  double sx;
  template <typename T>
  bool operator()(T const* const* p, T* r) const {
    const T om = p[0][0], b = p[1][0];
    T xc = p[2][0], vc = p[2][1];
    r[0] = (T(x[0]) - xc) / sx;
    for (size_t j = 0; j + 1 < x.size(); ++j) {
      T xn, vn;
      lip_step(om, dt[j], xc, vc, T(z[j]) - b, T(z[j + 1]) - b, &xn, &vn);
      xc = xn;
      vc = vn;
      r[j + 1] = (T(x[j + 1]) - xc) / sx;
    }
    return true;
  }
};

double robust_scale(std::vector<double> v) {
  if (v.empty()) return 1.0;
  for (double& e : v) e = std::abs(e);
  std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(v.size() / 2), v.end());
  const double s = 1.4826 * v[v.size() / 2];
  return s > 0 ? s : 1e-12;
}

double quantile_abs(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  for (double& e : v) e = std::abs(e);
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, size_t(q * double(v.size() - 1) + 0.5))];
}

// Windows of `w` samples that do not cross a gap: [begin, end) sample ranges.
std::vector<std::pair<Eigen::Index, Eigen::Index>> windows(const GaitLog& log, int w) {
  std::vector<std::pair<Eigen::Index, Eigen::Index>> out;
  std::vector<char> gap(size_t(log.size()), 0);
  for (Eigen::Index g : log.gaps) gap[size_t(g)] = 1;
  Eigen::Index start = 0;
  for (Eigen::Index k = 0; k < log.size(); ++k) {
    const bool last = k + 1 == log.size() || gap[size_t(k)];
    if (k + 1 - start == w || last) {
      if (k + 1 - start >= 3) out.push_back({start, k + 1});
      start = k + 1;
    }
  }
  return out;
}

constexpr double kOmegaLowerBound = 0.05;

// Signed estimates of the push on xdot_c (D = [0; 1; 0], continuous) over non-overlapping windows
// of L intervals that span no gap, each plus omega^2 b (the push the offset absorbed):
//  - velocity logged: from the logged state at the window's start, the velocity at its end;
//  - position only: the start velocity and the push both fitted to the window's positions
//    (least squares, L >= 2).
std::vector<double> push_estimates(const GaitLog& log, const std::vector<char>& gap, int axis, double omega, double b, int L,
                                   bool vel) {
  std::vector<double> out;
  for (Eigen::Index s = 0; s + L < log.size(); s += L) {
    bool spans_gap = false;
    for (Eigen::Index k = s; k < s + L; ++k) spans_gap = spans_gap || gap[size_t(k)];
    if (spans_gap) continue;
    double xc = log.com(s, axis), vc = vel ? log.com_velocity(s, axis) : 0.0;
    double ax = 0.0, av = 1.0;  // response to a unit start velocity
    double ux = 0.0, uv = 0.0;  // response to a unit constant push
    double saa = 0, sab = 0, sbb = 0, sar = 0, sbr = 0;
    for (Eigen::Index k = s; k < s + L; ++k) {
      const double dt = log.t(k + 1) - log.t(k);
      double xn, vn;
      lip_step(omega, dt, xc, vc, log.zmp(k, axis) - b, log.zmp(k + 1, axis) - b, &xn, &vn);
      xc = xn;
      vc = vn;
      lip_step(omega, dt, ax, av, 0.0, 0.0, &xn, &vn);
      ax = xn;
      av = vn;
      const Eigen::Vector3d Dd = discretize_lip_disturbance(omega, dt, Eigen::Vector3d(0, 1, 0));
      lip_step(omega, dt, ux, uv, 0.0, 0.0, &xn, &vn);
      ux = xn + Dd(0);
      uv = vn + Dd(1);
      const double r = log.com(k + 1, axis) - xc;
      saa += ax * ax;
      sab += ax * ux;
      sbb += ux * ux;
      sar += ax * r;
      sbr += ux * r;
    }
    double w = 0.0;
    if (vel) {
      w = (log.com_velocity(s + L, axis) - vc) / uv;
    } else {
      const double det = saa * sbb - sab * sab;
      if (!(det > 1e-14 * saa * sbb)) continue;
      w = (saa * sbr - sab * sar) / det;
    }
    out.push_back(w + omega * omega * b);
  }
  return out;
}

// The least-squares slope s of (x_{k+1} - x_k) / dt against (v_k + v_{k+1}) / 2 (both centred):
// 1 up to O(dt^2) and noise when the velocity columns are the positions' velocity.
double velocity_slope(const GaitLog& log, const std::vector<char>& gap, int axis) {
  std::vector<double> d, v;
  for (Eigen::Index k = 0; k + 1 < log.size(); ++k) {
    if (gap[size_t(k)]) continue;
    d.push_back((log.com(k + 1, axis) - log.com(k, axis)) / (log.t(k + 1) - log.t(k)));
    v.push_back(0.5 * (log.com_velocity(k, axis) + log.com_velocity(k + 1, axis)));
  }
  if (d.size() < 2) return 1.0;
  // Least squares, then twice again without the pairs whose residual exceeds 4 robust scales
  // (an outlier in one position makes two differences wild).
  std::vector<char> keep(d.size(), 1);
  double slope = 0.0;
  for (int pass = 0; pass < 3; ++pass) {
    double md = 0, mv = 0, n = 0;
    for (size_t i = 0; i < d.size(); ++i)
      if (keep[i]) {
        md += d[i];
        mv += v[i];
        ++n;
      }
    if (n < 2) break;
    md /= n;
    mv /= n;
    double sdv = 0, svv = 0;
    for (size_t i = 0; i < d.size(); ++i)
      if (keep[i]) {
        sdv += (d[i] - md) * (v[i] - mv);
        svv += (v[i] - mv) * (v[i] - mv);
      }
    slope = svv > 0 ? sdv / svv : 0.0;
    std::vector<double> r(d.size());
    for (size_t i = 0; i < d.size(); ++i) r[i] = d[i] - md - slope * (v[i] - mv);
    const double scale = robust_scale(r);
    for (size_t i = 0; i < d.size(); ++i) keep[i] = std::abs(r[i]) <= 4.0 * scale;
  }
  return slope;
}

// The lag-1 correlation of the one-step position residuals (velocity logged) or of the
// second-difference residuals x_{k+1} - pred(x_k, x_{k-1}) (position only), both axes pooled.
double lag1_correlation(const GaitLog& log, const std::vector<char>& gap, double omega, const double* b, bool vel) {
  double num = 0.0, den = 0.0;
  for (int axis = 0; axis < 2; ++axis) {
    std::vector<double> r;
    for (Eigen::Index k = 1; k + 1 < log.size(); ++k) {
      if (gap[size_t(k)] || gap[size_t(k - 1)]) {
        r.push_back(std::nan(""));
        continue;
      }
      double xn, vn;
      if (vel) {
        lip_step(omega, log.t(k + 1) - log.t(k), log.com(k, axis), log.com_velocity(k, axis), log.zmp(k, axis) - b[axis],
                 log.zmp(k + 1, axis) - b[axis], &xn, &vn);
      } else {
        // The velocity at k from the positions at k - 1 and k (the exact LIP, no push).
        const double dt0 = log.t(k) - log.t(k - 1);
        double x1, v1, x2, v2;
        lip_step(omega, dt0, log.com(k - 1, axis), 0.0, log.zmp(k - 1, axis) - b[axis], log.zmp(k, axis) - b[axis], &x1, &v1);
        lip_step(omega, dt0, 0.0, 1.0, 0.0, 0.0, &x2, &v2);
        const double v0 = (log.com(k, axis) - x1) / x2;
        const double vk = v1 + v2 * v0;
        lip_step(omega, log.t(k + 1) - log.t(k), log.com(k, axis), vk, log.zmp(k, axis) - b[axis], log.zmp(k + 1, axis) - b[axis],
                 &xn, &vn);
      }
      r.push_back(log.com(k + 1, axis) - xn);
    }
    double mean = 0.0;
    int n = 0;
    for (double v : r)
      if (std::isfinite(v)) {
        mean += v;
        ++n;
      }
    mean = n ? mean / n : 0.0;
    for (size_t i = 0; i < r.size(); ++i) {
      if (!std::isfinite(r[i])) continue;
      den += (r[i] - mean) * (r[i] - mean);
      if (i + 1 < r.size() && std::isfinite(r[i + 1])) num += (r[i] - mean) * (r[i + 1] - mean);
    }
  }
  return den > 0 ? num / den : 0.0;
}

}  // namespace

double normal_two_sided_quantile(double confidence) {
  if (!(confidence > 0 && confidence < 1)) throw InvalidValueError("confidence = " + number_text(confidence) + " must lie in (0, 1)");
  // P(|Z| <= z) = erf(z / sqrt 2): bisection.
  double lo = 0, hi = 40;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (std::erf(mid / std::sqrt(2.0)) < confidence ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

bool LipFitOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!(gravity > 0)) return fail("gravity must be positive");
  if (!(confidence > 0 && confidence < 1)) return fail("--confidence = " + number_text(confidence) + " must lie in (0, 1)");
  if (window < 3) return fail("--window = " + std::to_string(window) + " must be >= 3");
  if (!(initial_com_height > 0)) return fail("initial_com_height must be positive");
  if (!(residual_quantile > 0 && residual_quantile <= 1)) return fail("residual_quantile must lie in (0, 1]");
  if (max_iterations < 1) return fail("max_iterations must be >= 1");
  if (push_window < 0) return fail("--push-window = " + std::to_string(push_window) + " must be >= 0 (0: the shortest)");
  if (!(min_com_height > 0 && max_com_height > min_com_height)) return fail("need 0 < min_com_height < max_com_height");
  if (!(max_omega_relative_error > 0)) return fail("max_omega_relative_error must be positive");
  if (!(max_residual_correlation > 0 && max_residual_correlation <= 1)) return fail("max_residual_correlation must lie in (0, 1]");
  if (!(known_omega >= 0) || !std::isfinite(known_omega)) return fail("--omega = " + number_text(known_omega) + " must be finite and > 0");
  const double known_height = known_omega > 0 ? gravity / (known_omega * known_omega) : 0.0;
  if (known_omega > 0 && !(known_height >= min_com_height && known_height <= max_com_height)) {
    return fail("--omega = " + number_text(known_omega) + " 1/s is h_CoM = g / omega^2 = " + number_text(known_height) +
                " m, outside [" + number_text(min_com_height) + ", " + number_text(max_com_height) + "] m");
  }
  return true;
}

LipFitResult fit_lip(const GaitLog& log, const LipFitOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw InvalidValueError("fit: " + why);
  if (log.size() < 10) throw InvalidValueError("fit_lip: the log has " + std::to_string(log.size()) + " samples (>= 10 needed)");
  const auto t0 = std::chrono::steady_clock::now();
  // Ceres' and glog's own lines (e.g. a rank-deficient covariance) would interleave with the
  // report: the result carries every message instead.
  struct QuietGlog {
    int saved = FLAGS_minloglevel;
    QuietGlog() { FLAGS_minloglevel = google::GLOG_FATAL; }
    ~QuietGlog() { FLAGS_minloglevel = saved; }
  } quiet;
  LipFitResult res;
  res.confidence = o.confidence;
  res.gaps = int(log.gaps.size());
  const bool vel = log.has_velocity();
  std::vector<char> gap(size_t(log.size()), 0);
  for (Eigen::Index g : log.gaps) gap[size_t(g)] = 1;
  const auto wins = windows(log, o.window);
  const bool given = o.known_omega > 0;
  res.omega_given = given;
  double omega = given ? o.known_omega : std::sqrt(o.gravity / o.initial_com_height);
  double b[2] = {0.0, 0.0};
  std::vector<std::array<double, 2>> states;  // window initial states (position-only logs)
  for (int axis = 0; axis < 2; ++axis)
    for (const auto& [s, e] : wins) {
      const double dt = log.t(s + 1) - log.t(s);
      states.push_back({log.com(s, axis), (log.com(s + 1, axis) - log.com(s, axis)) / dt});  // a start only
    }
  double sx = 1.0, sv = 1.0;
  // The robust scales (1.4826 MAD) of the position and velocity residuals at the current parameters.
  auto update_scales = [&]() {
      std::vector<double> rx, rv;
    if (vel) {
      for (int axis = 0; axis < 2; ++axis)
        for (Eigen::Index k = 0; k + 1 < log.size(); ++k) {
          if (gap[size_t(k)]) continue;
          double xn, vn;
          lip_step(omega, log.t(k + 1) - log.t(k), log.com(k, axis), log.com_velocity(k, axis), log.zmp(k, axis) - b[axis],
                   log.zmp(k + 1, axis) - b[axis], &xn, &vn);
          rx.push_back(log.com(k + 1, axis) - xn);
          rv.push_back(log.com_velocity(k + 1, axis) - vn);
        }
      sv = robust_scale(rv);
    } else {
      size_t wi = 0;
      for (int axis = 0; axis < 2; ++axis)
        for (const auto& [s, e] : wins) {
          double xc = states[wi][0], vc = states[wi][1];
          rx.push_back(log.com(s, axis) - xc);
          for (Eigen::Index k = s; k + 1 < e; ++k) {
            double xn, vn;
            lip_step(omega, log.t(k + 1) - log.t(k), xc, vc, log.zmp(k, axis) - b[axis], log.zmp(k + 1, axis) - b[axis], &xn, &vn);
            xc = xn;
            vc = vn;
            rx.push_back(log.com(k + 1, axis) - xc);
          }
          ++wi;
        }
    }
    sx = robust_scale(rx);
    res.residual_scale = sx;
  };
  update_scales();  // at the starting point: both passes use the robust loss on normalised residuals
  ceres::Solver::Summary summary;
  for (int pass = 0; pass < 2; ++pass) {
    ceres::Problem::Options po;
    ceres::Problem problem(po);
    ceres::LossFunction* loss = nullptr;
    problem.AddParameterBlock(&omega, 1);
    problem.SetParameterLowerBound(&omega, 0, kOmegaLowerBound);
    if (given) problem.SetParameterBlockConstant(&omega);
    for (int axis = 0; axis < 2; ++axis) {
      problem.AddParameterBlock(&b[axis], 1);
      if (!o.fit_offsets) problem.SetParameterBlockConstant(&b[axis]);
    }
    auto make_loss = [&]() -> ceres::LossFunction* {
      if (o.loss == LipFitOptions::Loss::kNone) return nullptr;
      if (o.loss == LipFitOptions::Loss::kHuber) return new ceres::HuberLoss(1.345);
      return new ceres::CauchyLoss(2.385);
    };
    int nres = 0;
    if (vel) {
      res.method = std::string("one-step prediction of the logged state (velocity logged)") + (given ? "; omega given" : "");
      for (int axis = 0; axis < 2; ++axis) {
        for (Eigen::Index k = 0; k + 1 < log.size(); ++k) {
          if (gap[size_t(k)]) continue;
          auto* f = new ceres::AutoDiffCostFunction<OneStep, 2, 1, 1>(
              new OneStep{log.t(k + 1) - log.t(k), log.com(k, axis), log.com_velocity(k, axis), log.zmp(k, axis),
                          log.zmp(k + 1, axis), log.com(k + 1, axis), log.com_velocity(k + 1, axis), sx, sv});
          problem.AddResidualBlock(f, make_loss(), &omega, &b[axis]);
          nres += 2;
        }
      }
    } else {
      res.method = "multiple shooting over windows of " + std::to_string(o.window) + " samples (position only)" + (given ? "; omega given" : "");
      size_t wi = 0;
      for (int axis = 0; axis < 2; ++axis) {
        for (const auto& [s, e] : wins) {
          auto* w = new Window;
          for (Eigen::Index k = s; k < e; ++k) {
            w->z.push_back(log.zmp(k, axis));
            w->x.push_back(log.com(k, axis));
            if (k + 1 < e) w->dt.push_back(log.t(k + 1) - log.t(k));
          }
          w->sx = sx;
          auto* f = new ceres::DynamicAutoDiffCostFunction<Window, 4>(w);
          f->AddParameterBlock(1);
          f->AddParameterBlock(1);
          f->AddParameterBlock(2);
          f->SetNumResiduals(int(e - s));
          problem.AddResidualBlock(f, make_loss(), std::vector<double*>{&omega, &b[axis], states[wi].data()});
          nres += int(e - s);
          ++wi;
        }
      }
    }
    (void)loss;
    ceres::Solver::Options so;
    so.linear_solver_type = vel ? ceres::DENSE_QR : ceres::DENSE_SCHUR;
    so.max_num_iterations = o.max_iterations;
    so.function_tolerance = 1e-12;
    so.parameter_tolerance = 1e-12;
    so.num_threads = 1;
    so.logging_type = ceres::SILENT;
    ceres::Solve(so, &problem, &summary);
    res.iterations += int(summary.iterations.size());
    res.residuals = nres;
    if (!summary.IsSolutionUsable()) {
      res.status = LipFitResult::Status::kFailed;
      res.message = "Ceres: " + summary.message;
      res.ceres_report = summary.BriefReport();
      return res;
    }
    if (pass == 0) {
      update_scales();
      continue;
    }
    if (given) break;  // no interval to compute: omega is the given value
    // Covariance of omega on the normalised problem.
    ceres::Covariance::Options co;
    // Sparse QR: the multiple-shooting problem has thousands of window states, and a dense
    // SVD of its Jacobian would cost O(params^3) (100 s for a 10 000-sample log).
    co.algorithm_type = ceres::SPARSE_QR;
    ceres::Covariance cov(co);
    std::vector<std::pair<const double*, const double*>> blocks{{&omega, &omega}};
    double var = 0.0;
    if (cov.Compute(blocks, &problem) && cov.GetCovarianceBlock(&omega, &omega, &var) && var >= 0) {
      res.omega_sigma = std::sqrt(var);
    } else {
      res.status = LipFitResult::Status::kFailed;
      res.message = "ceres::Covariance could not be computed (the problem is rank deficient)";
    }
  }
  res.ceres_report = summary.BriefReport();
  res.omega = omega;
  res.zmp_offset = Eigen::Vector2d(b[0], b[1]);
  const double z = normal_two_sided_quantile(o.confidence);
  res.omega_lower = omega - z * res.omega_sigma;
  res.omega_upper = omega + z * res.omega_sigma;
  res.omega_relative_error = z * res.omega_sigma / omega;
  res.com_height = o.gravity / (omega * omega);
  res.com_height_lower = o.gravity / (res.omega_upper * res.omega_upper);
  res.com_height_upper = o.gravity / (std::max(res.omega_lower, 1e-9) * std::max(res.omega_lower, 1e-9));
  // The equivalent push on xdot_c (D = [0; 1; 0]): the fitted ZMP offset b absorbs a steady
  // push w = omega^2 b (xddot = omega^2 (x - z + b) = omega^2 (x - z) + omega^2 b), so every
  // estimate is the window's push plus omega^2 b: a constant offset and a constant push cannot be
  // told apart from one log, and the fragment's bound covers either.
  res.offset_push = omega * omega * Eigen::Vector2d(b[0], b[1]);
  const int longest = std::max(1, o.window - 1);
  const int first = vel ? 1 : 2;
  std::vector<int> lengths;
  for (int L = first; L < longest; L *= 2) lengths.push_back(L);
  lengths.push_back(longest);
  if (o.push_window > 0 && std::find(lengths.begin(), lengths.end(), o.push_window) == lengths.end()) {
    lengths.push_back(o.push_window);
    std::sort(lengths.begin(), lengths.end());
  }
  const int chosen = o.push_window > 0 ? o.push_window : first;
  for (int L : lengths) {
    LipFitResult::PushEstimate pe;
    pe.intervals = L;
    for (int axis = 0; axis < 2; ++axis) {
      // The estimates at omega-hat and at both ends of its interval: the bound holds for every
      // omega the log allows (an unmodelled push biases omega-hat itself).
      std::vector<double> w = push_estimates(log, gap, axis, omega, b[axis], L, vel);
      for (double om : {res.omega_lower, res.omega_upper}) {
        // Only physical ends (a refused fit's interval may run to 1e5 1/s, where e^{omega dt} overflows).
        if (!(om >= std::sqrt(o.gravity / o.max_com_height) && om <= std::sqrt(o.gravity / o.min_com_height))) continue;
        const std::vector<double> e = push_estimates(log, gap, axis, om, b[axis], L, vel);
        w.insert(w.end(), e.begin(), e.end());
      }
      pe.windows = int(w.size());
      pe.max(axis) = quantile_abs(w, 1.0);
      pe.quantile(axis) = quantile_abs(w, o.residual_quantile);
    }
    if (L == chosen) {
      res.w_max = pe.max;
      res.w_quantile = pe.quantile;
      res.push_window = L;
      if (pe.windows == 0) {
        res.status = LipFitResult::Status::kRefused;
        res.message = "no window of " + std::to_string(L) + " intervals without a gap: no push estimate";
      }
    }
    res.push_estimates.push_back(pe);
  }
  // Window-end residuals (the model's fit quality, in the logged units).
  for (int axis = 0; axis < 2; ++axis) {
    std::vector<double> rres;
    size_t wi = size_t(axis) * wins.size();
    for (const auto& [s0, e] : wins) {
      double xc = vel ? log.com(s0, axis) : states[wi][0], vc = vel ? log.com_velocity(s0, axis) : states[wi][1];
      for (Eigen::Index k = s0; k + 1 < e; ++k) {
        double xn, vn;
        lip_step(omega, log.t(k + 1) - log.t(k), xc, vc, log.zmp(k, axis) - b[axis], log.zmp(k + 1, axis) - b[axis], &xn, &vn);
        xc = xn;
        vc = vn;
      }
      rres.push_back(vel ? log.com_velocity(e - 1, axis) - vc : log.com(e - 1, axis) - xc);
      ++wi;
    }
    res.residual_max(axis) = quantile_abs(rres, 1.0);
    res.residual_quantile(axis) = quantile_abs(rres, o.residual_quantile);
  }
  // A result only where it is one: omega off its search bound, a physical CoM height and
  // interval, and one-step residuals that are not one systematic misfit (lag-1 correlation).
  if (res.status == LipFitResult::Status::kNotRun) {
    const double h = res.com_height;
    std::ostringstream why;
    why.precision(6);
    const double lag1 = lag1_correlation(log, gap, omega, b, vel);
    res.residual_lag1 = lag1;
    for (int axis = 0; axis < 2 && vel; ++axis) res.velocity_slope(axis) = velocity_slope(log, gap, axis);
    const double slope_error = vel ? (res.velocity_slope.array() - 1.0).abs().maxCoeff() : 0.0;
    // With omega given only the units check applies: the other rules judge an omega estimate (the
    // header's last paragraph).
    if (!given && omega <= kOmegaLowerBound * (1 + 1e-3)) {
      why << "omega = " << omega << " 1/s sits on its search bound " << kOmegaLowerBound
          << " (are the times in seconds? the columns mapped right?)";
    } else if (vel && !(slope_error <= o.max_velocity_slope_error)) {
      why << "the logged velocity disagrees with the logged positions: (x_{k+1} - x_k) / dt = s (v_k + v_{k+1}) / 2 with s = "
          << res.velocity_slope(0) << " / " << res.velocity_slope(1) << " (x / y), not 1 +- " << o.max_velocity_slope_error
          << " (velocity columns in other units, swapped or mislabelled?)";
    } else if (given) {
      // omega held: nothing more to judge.
    } else if (!(h >= o.min_com_height && h <= o.max_com_height)) {
      why << "h_CoM = " << h << " m lies outside the physical range [" << o.min_com_height << ", " << o.max_com_height << "] m";
    } else if (!(res.omega_lower > 0) || !(res.omega_relative_error <= o.max_omega_relative_error) ||
               !(res.com_height_upper <= o.max_com_height) || !(res.com_height_lower >= o.min_com_height)) {
      why << "the omega interval [" << res.omega_lower << ", " << res.omega_upper << "] (h in [" << res.com_height_lower << ", "
          << res.com_height_upper << "] m, relative error " << res.omega_relative_error
          << ") leaves the physical range or is wider than +-" << o.max_omega_relative_error
          << " (too short a --window, too few samples?)";
    } else if (!(lag1 <= o.max_residual_correlation)) {
      // White measurement noise gives -0.5 (one-step residuals difference it) and a push that
      // flips every sample -1; a slow component the model misses gives close to +1.
      why << "the one-step residuals are one slow misfit: lag-1 correlation " << lag1 << " above " << o.max_residual_correlation
          << " (the model does not explain the log: swapped or mislabelled columns, wrong units?)";
    }
    if (!why.str().empty()) {
      res.status = LipFitResult::Status::kRefused;
      res.message = why.str();
    }
  }
  if (res.status == LipFitResult::Status::kNotRun) {
    res.status = summary.termination_type == ceres::CONVERGENCE ? LipFitResult::Status::kConverged
                                                                : LipFitResult::Status::kNoConvergence;
    if (res.status == LipFitResult::Status::kNoConvergence) res.message = "Ceres: " + summary.message;
  }
  res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return res;
}

std::string LipFitResult::BriefReport() const {
  std::ostringstream os;
  os.precision(6);
  os << "fit: " << (status == Status::kConverged ? "CONVERGED" : status == Status::kNoConvergence ? "NO_CONVERGENCE"
                                                                 : status == Status::kFailed     ? "FAILED"
                                                                 : status == Status::kRefused    ? "REFUSED"
                                                                                                 : "NOT_RUN")
     << " (" << method << ")\n"
     << "omega = " << omega << " 1/s, ";
  if (omega_given) {
    os << "given (not fitted)\n";
  } else {
    os << confidence * 100 << " % interval [" << omega_lower << ", " << omega_upper << "] (sigma " << omega_sigma << ")\n";
  }
  os
     << "h_CoM = " << com_height << " m, interval [" << com_height_lower << ", " << com_height_upper << "]\n"
     << "ZMP offsets: x " << zmp_offset(0) << " m, y " << zmp_offset(1) << " m\n"
     << "window-end residuals: max " << residual_max(0) << " / " << residual_max(1) << ", quantile " << residual_quantile(0)
     << " / " << residual_quantile(1) << " (x / y)\n"
     << "push on xdot_c absorbed by the ZMP offsets (omega^2 b): " << offset_push(0) << " / " << offset_push(1)
     << " m/s^2 (a steady push and a sensor bias look alike: the bound covers either)\n"
     << "equivalent push on xdot_c (D = [0; 1; 0]) over windows of " << push_window << " intervals, offsets included: max "
     << w_max(0) << " / " << w_max(1) << " m/s^2, quantile " << w_quantile(0) << " / " << w_quantile(1) << "\n"
     << "push bound by window length (intervals: max x / y; short windows see fast pushes, long ones average the noise):";
  for (const PushEstimate& p : push_estimates) os << " " << p.intervals << ": " << p.max(0) << " / " << p.max(1) << ";";
  os << "\n"
     << "one-step residuals: lag-1 correlation " << residual_lag1 << "\n"
     << residuals << " residuals, " << gaps << " gaps, " << iterations << " iterations, " << seconds << " s\n"
     << "Ceres: " << ceres_report << "\n";
  if (!message.empty()) os << "message: " << message << "\n";
  return os.str();
}

std::string LipFitResult::to_yaml(const std::string& source) const {
  std::ostringstream os;
  os.precision(17);
  os << "# tubempc fit " << source << ": " << method << "\n"
     << "# omega = " << omega << " 1/s (";
  if (omega_given) {
    os << "given, not fitted";
  } else {
    os << confidence * 100 << " % interval [" << omega_lower << ", " << omega_upper << "]";
  }
  os << "), h_CoM = " << com_height << " m, ZMP offsets " << zmp_offset(0) << ", " << zmp_offset(1) << " m\n"
     << "# the tube: the omega interval as a relative error (DESIGN §5) and the largest equivalent push per axis over\n"
     << "# windows of " << push_window << " intervals, including the push the ZMP offsets absorbed (" << offset_push(0) << ", "
     << offset_push(1) << " m/s^2)\n"
     << "model: {com_height: " << com_height << "}\n"
     << "tube: {omega_error: " << omega_relative_error;
  if (deviation_horizon > 0) {
    os << ",\n  # W~ of the compensated formulations: w - d^ held over " << deviation_horizon << " samples; w itself spans ["
       << residual_w_lower(0) << ", " << residual_w_upper(0) << "] on x and [" << residual_w_lower(1) << ", " << residual_w_upper(1)
       << "] on y\n  deviation: {x: {lower: " << deviation_lower(0) << ", upper: " << deviation_upper(0) << "}, y: {lower: "
       << deviation_lower(1) << ", upper: " << deviation_upper(1) << "}}";
  }
  os << "}\n"
     << "disturbance:\n  D: [0, 1, 0]\n  time: continuous\n"
     << "  x: {lower: " << -w_max(0) << ", upper: " << w_max(0) << "}\n"
     << "  y: {lower: " << -w_max(1) << ", upper: " << w_max(1) << "}\n";
  return os.str();
}

}  // namespace tubempc
