#include "tubempc/sets/reachable_sets.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>
#include <limits>
#include <sstream>

#include "tubempc/common/checks.hpp"
#include "tubempc/common/errors.hpp"
#include "tubempc/common/number_text.hpp"
#include "tubempc/common/resources.hpp"
#include "tubempc/sets/linear_program.hpp"

namespace tubempc {

namespace {
// A system has at least one state and one disturbance component (an empty Phi or W used to reach
// Eigen with 0 x 0 blocks: a crash from Python's minimal_rpi on empty arrays).
void require_system_size(const Eigen::MatrixXd& Phi, const Box& W) {
  if (Phi.rows() == 0 || Phi.cols() == 0)
    throw DimensionError("Phi (" + std::to_string(Phi.rows()) + "x" + std::to_string(Phi.cols()) + "): a system needs at least one state");
  if (W.dimension() == 0) throw DimensionError("W: the disturbance set needs at least one component");
}
}  // namespace

ReachableSetSequence::ReachableSetSequence(Eigen::MatrixXd Phi, Eigen::MatrixXd D, Box W)
    : Phi_(std::move(Phi)), D_(std::move(D)), W_(std::move(W)) {
  require_system_size(Phi_, W_);
  require_square("Phi", Phi_);
  require_size("D", D_, Phi_.rows(), W_.dimension());
  require_finite("Phi", Phi_);
  require_finite("D", D_);
  w_center_ = W_.center();
  w_radius_ = W_.radius();
}

void ReachableSetSequence::extend_generators(int count) const {
  const Eigen::Index p = D_.cols();
  if (count <= computed_powers_) return;
  if (powers_D_.cols() < count * p) {
    const int capacity = std::max(count, 2 * computed_powers_ + 8);
    Eigen::MatrixXd grown(state_dim(), capacity * p);
    if (computed_powers_ > 0) grown.leftCols(computed_powers_ * p) = powers_D_.leftCols(computed_powers_ * p);
    powers_D_.swap(grown);
  }
  for (int k = computed_powers_; k < count; ++k) {
    if (k == 0) powers_D_.leftCols(p) = D_;
    else powers_D_.middleCols(k * p, p).noalias() = Phi_ * powers_D_.middleCols((k - 1) * p, p);
  }
  computed_powers_ = count;
}

const std::vector<double>& ReachableSetSequence::support_sequence(const Eigen::VectorXd& a, int N) const {
  if (a.size() != state_dim()) {
    std::ostringstream os;
    os << "ReachableSetSequence: direction of size " << a.size() << " for state dimension " << state_dim();
    throw DimensionError(os.str());
  }
  if (N < 0) throw InvalidValueError("ReachableSetSequence: N = " + std::to_string(N) + " < 0");
  std::vector<double> key(a.data(), a.data() + a.size());
  auto it = cache_.find(key);
  if (it == cache_.end()) it = cache_.emplace(std::move(key), Entry{{0.0}}).first;
  Entry& e = it->second;
  const int have = static_cast<int>(e.prefix.size()) - 1;  // prefix sums up to R_have
  if (have >= N) return e.prefix;
  extend_generators(N);
  const Eigen::Index p = D_.cols();
  e.prefix.reserve(size_t(N) + 1);
  for (int k = have; k < N; ++k) {
    // h_{Phi^k D W}(a) = (a' Phi^k D) m + sum_i wbar_i |(a' Phi^k D)_i|
    double h = 0.0;
    for (Eigen::Index i = 0; i < p; ++i) {
      const double r = a.dot(powers_D_.col(k * p + i));
      h += r * w_center_(i) + std::abs(r) * w_radius_(i);
    }
    e.prefix.push_back(e.prefix.back() + h);
  }
  return e.prefix;
}

double ReachableSetSequence::support(const Eigen::VectorXd& a, int j) const {
  return support_sequence(a, j)[static_cast<size_t>(j)];
}

Zonotope ReachableSetSequence::set(int j) const {
  if (j < 0) throw InvalidValueError("ReachableSetSequence::set: j = " + std::to_string(j) + " < 0");
  const Eigen::Index n = state_dim(), p = D_.cols();
  Eigen::MatrixXd G(n, p * j);
  Eigen::VectorXd c = Eigen::VectorXd::Zero(n);
  Eigen::MatrixXd PD = D_;
  const Eigen::MatrixXd Dr = D_ * w_radius_.asDiagonal();
  Eigen::MatrixXd PDr = Dr;
  for (int k = 0; k < j; ++k) {
    G.middleCols(k * p, p) = PDr;
    c += PD * w_center_;
    PD = Phi_ * PD;
    PDr = Phi_ * PDr;
  }
  return Zonotope(c, G);
}

int RestrictedBounds::first_empty_step() const {
  for (Eigen::Index n = 0; n < lower.rows(); ++n) {
    if (((upper.row(n) - lower.row(n)).array() < 0).any()) return static_cast<int>(n);
  }
  return -1;
}

RestrictedBounds restricted_bounds(const ReachableSetSequence& reach, const Eigen::MatrixXd& M,
                                   const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                                   int N) {
  require_size("restricted_bounds M", M, -1, reach.state_dim());
  require_size("restricted_bounds lower", lower, M.rows(), 1);
  require_size("restricted_bounds upper", upper, M.rows(), 1);
  if (N < 0) throw InvalidValueError("restricted_bounds: N = " + std::to_string(N) + " < 0");
  require_finite("restricted_bounds M", M);
  for (Eigen::Index i = 0; i < M.rows(); ++i)
    if (std::isnan(lower(i)) || std::isnan(upper(i)))
      throw InvalidValueError("restricted_bounds: row " + std::to_string(i) + " has a NaN bound");
  // The bounds, two support sequences per row and the generators Phi^n D: refused before any
  // allocation when they would not fit.
  check_memory_estimate("restricted_bounds with N = " + std::to_string(N) + " and " + std::to_string(M.rows()) + " rows",
                        8.0 * (double(N) + 1.0) * (4.0 * double(M.rows()) + double(reach.state_dim()) * double(reach.D().cols())),
                        kDefaultMaxMemoryBytes);
  RestrictedBounds out;
  out.lower.resize(N + 1, M.rows());
  out.upper.resize(N + 1, M.rows());
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    const Eigen::VectorXd a = M.row(i).transpose();
    const std::vector<double>& hp = reach.support_sequence(a, N);  // map nodes are stable
    const std::vector<double>& hm = reach.support_sequence(-a, N);
    for (int n = 0; n <= N; ++n) {
      out.upper(n, i) = upper(i) - hp[static_cast<size_t>(n)];
      out.lower(n, i) = lower(i) + hm[static_cast<size_t>(n)];
    }
  }
  return out;
}

bool RinfOptions::IsValid(std::string* why) const {
  if (!(epsilon > 0) || !std::isfinite(epsilon)) {
    if (why) *why = "epsilon = " + number_text(epsilon) + " must be finite and > 0";
    return false;
  }
  if (max_s < 1) {
    if (why) *why = "max_s = " + std::to_string(max_s) + " must be >= 1";
    return false;
  }
  return true;
}

RinfApproximation approximate_minimal_rpi(const Eigen::MatrixXd& Phi, const Eigen::MatrixXd& D,
                                          const Box& W, const RinfOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InvalidValueError("RinfOptions: " + why);
  require_system_size(Phi, W);
  require_square("Phi", Phi);
  require_size("D", D, Phi.rows(), W.dimension());
  require_finite("Phi", Phi);
  require_finite("D", D);
  require_schur("Phi (for the R_inf approximation)", Phi);
  const Eigen::Index n = Phi.rows();
  const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(n, n);

  // Refuse up front what would run for minutes: s grows like ln(epsilon / h_W) / ln(rho), and so
  // does the series of |Phi^k| below (checked against the work budget with n^3 per term).
  double rho = 0.0;
  {
    const Eigen::VectorXcd ev = Phi.eigenvalues();
    for (Eigen::Index i = 0; i < ev.size(); ++i) rho = std::max(rho, std::abs(ev(i)));
  }
  {
    const double hw = std::max(1e-300, (D * W.radius().asDiagonal()).cwiseAbs().rowwise().sum().maxCoeff());
    const double terms = rho > 0 ? std::log(std::min(0.5, std::min(options.epsilon / hw, 1e-17))) / std::log(rho) : 1.0;
    const double per_term = 2.0 * double(n) * n * n;
    if (terms > options.max_s || terms * per_term > options.max_flops) {
      std::ostringstream os;
      os << "approximate_minimal_rpi: rho(Phi) = " << rho << " needs about " << terms << " terms of " << per_term
         << " flops for epsilon = " << options.epsilon << ", above the budget (RinfOptions::max_flops = "
         << options.max_flops << ", max_s = " << options.max_s << ")";
      throw ResourceLimitError(os.str());
    }
  }

  RinfApproximation out;
  out.center = (I - Phi).partialPivLu().solve(D * W.center());

  // sum_{k>=0} |e_i' Phi^k|_1, the support of (+)_k Phi^k B_inf in direction e_i (for eta).
  Eigen::VectorXd inflation_sum = Eigen::VectorXd::Zero(n);
  {
    Eigen::MatrixXd Pk = I;
    for (int k = 0; k < 10000000; ++k) {
      const Eigen::VectorXd rows = Pk.cwiseAbs().rowwise().sum();
      inflation_sum += rows;
      if (rows.maxCoeff() <= 1e-17 * std::max(1.0, inflation_sum.maxCoeff())) break;
      Pk = Phi * Pk;
      if (k == 9999999) throw ConvergenceError("approximate_minimal_rpi: sum of |Phi^k| did not converge");
    }
  }

  // W_D' generators; inflate when D W0 has an empty interior.
  const Eigen::MatrixXd Dr = D * W.radius().asDiagonal();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(Dr);
  const double smax = Dr.size() ? svd.singularValues()(0) : 0.0;
  const bool full = Dr.cols() >= n && smax > 0 && svd.singularValues()(n - 1) > 1e-9 * smax;
  if (smax == 0.0) {
    // W is a single point: R_inf is the point c_inf and F = {c_inf} is exactly RPI.
    out.s = 0;
    out.alpha = 0.0;
    out.epsilon = 0.0;
    out.set = Zonotope::point(out.center);
    out.inflated_disturbance_generators = Eigen::MatrixXd::Zero(n, 0);
    return out;
  }
  const double eta = full ? 0.0 : 0.5 * options.epsilon / inflation_sum.maxCoeff();
  Eigen::MatrixXd Wg(n, Dr.cols() + (full ? 0 : n));
  Wg.leftCols(Dr.cols()) = Dr;
  if (!full) Wg.rightCols(n) = eta * I;
  const Zonotope WD(Eigen::VectorXd::Zero(n), Wg);
  const HPolytope WDh = WD.to_hpolytope();
  // Self-check of the H-representation the whole computation rests on: it must be bounded and
  // exact, i.e. its LP support in every +-e_i equals the zonotope's (a missing facet, e.g. from
  // underflow, makes it larger or unbounded).
  for (Eigen::Index i = 0; i < n; ++i) {
    for (double sg : {1.0, -1.0}) {
      const Eigen::VectorXd e = sg * I.col(i);
      const double hz = WD.support(e);
      const LpResult lp = maximize_linear(WDh.G(), WDh.g(), e);
      if (lp.status != LpStatus::kOptimal || !(std::abs(lp.value - hz) <= 1e-7 * std::max(hz, 1e-300) + 1e-300)) {
        std::ostringstream os;
        os << "approximate_minimal_rpi: the H-representation of D W (" << WDh.num_constraints() << " facets) does not "
           << "reproduce its support in direction " << (sg > 0 ? "+" : "-") << "e_" << i << " (zonotope " << hz
           << ", H-representation " << (lp.status == LpStatus::kOptimal ? number_text(lp.value) : "unbounded")
           << "): refusing a wrong outer approximation";
        throw ConvergenceError(os.str());
      }
    }
  }
  out.eta = eta;
  out.inflated_disturbance_generators = Wg;
  out.inflated_disturbance_hrep = WDh;

  // Work per s: Phi^s (n^3) plus the facet ratios (facets x (n^2 + n k)).
  const double per_s = double(n) * n * n + double(WDh.num_constraints()) * (double(n) * n + double(n) * Wg.cols());
  const double s_budget = std::min<double>(options.max_s, std::max(1.0, options.max_flops / per_s));
  constexpr double kSlack = 1e-12;  // see below: the returned set is scaled by 1 + kSlack
  // Iterate s: alpha(s) = max_i h_{W_D'}((Phi^s)' f_i) / g_i  (RKKM05 eq. 11 for a polytope).
  Eigen::MatrixXd Ps = I;                 // Phi^s
  Eigen::VectorXd Fs_support = Eigen::VectorXd::Zero(n);   // h_{F_s}(e_i) (symmetric set)
  Eigen::VectorXd eta_support = Eigen::VectorXd::Zero(n);  // sum_{k<s} |e_i' Phi^k|_1
  for (int s = 1; s <= static_cast<int>(s_budget); ++s) {
    for (Eigen::Index i = 0; i < n; ++i) {
      Fs_support(i) += (Ps.row(i) * Wg).cwiseAbs().sum();
      eta_support(i) += Ps.row(i).cwiseAbs().sum();
    }
    Ps = Phi * Ps;
    double alpha = 0.0;
    for (Eigen::Index f = 0; f < WDh.num_constraints(); ++f) {
      const Eigen::RowVectorXd a = WDh.G().row(f) * Ps;
      alpha = std::max(alpha, (a * Wg).cwiseAbs().sum() / WDh.g()(f));
    }
    // Round alpha up so that Phi^s W_D' subset alpha W_D' also holds in exact arithmetic
    // (certify_rinf_condition): the floating-point ratio may be below the exact one by ulps.
    alpha = alpha * (1.0 + 1e-9);
    if (!(alpha < 1.0)) continue;
    const double eps = eta * eta_support.maxCoeff() + (alpha + kSlack) / (1.0 - alpha) * Fs_support.maxCoeff();
    if (eps <= options.epsilon) {
      out.s = s;
      out.alpha = alpha;
      out.epsilon = eps;
      // F is scaled by 1 + 1e-12 about its centre: still RPI (lambda F0 is RPI for lambda >= 1,
      // W0 being symmetric), and the slack absorbs the rounding of the stored generators, so
      // that the returned set itself is RPI exactly (certify_returned_rinf); epsilon counts it.
      Eigen::MatrixXd G(n, Wg.cols() * s);
      Eigen::MatrixXd Pk = Wg;
      for (int k = 0; k < s; ++k) {
        G.middleCols(k * Wg.cols(), Wg.cols()) = Pk * ((1.0 + kSlack) / (1.0 - alpha));
        Pk = Phi * Pk;
      }
      out.set = Zonotope(out.center, G);
      if (!(alpha >= 0.0 && alpha < 1.0) || !(eps >= 0.0 && eps <= options.epsilon) || !out.set.generators().allFinite()) {
        throw ConvergenceError("approximate_minimal_rpi: the result fails its self-check (alpha = " + number_text(alpha) +
                               ", epsilon = " + number_text(eps) + ")");
      }
      return out;
    }
  }
  std::ostringstream os;
  os << "approximate_minimal_rpi: epsilon = " << options.epsilon << " not reached within max_s = "
     << options.max_s << " steps";
  throw ConvergenceError(os.str());
}

}  // namespace tubempc
