#include "tubempc/exact/certificates.hpp"

#include <CGAL/QP_functions.h>
#include <CGAL/QP_models.h>

#include <cmath>
#include <limits>
#include <sstream>

#include "rational.hpp"
#include "tubempc/model/lti_system.hpp"
#include "tubempc/common/checks.hpp"

namespace tubempc {

using namespace exact_detail;

std::string Certificate::BriefReport() const {
  std::ostringstream os;
  const char* s = status == Status::kNotRun ? "NOT_RUN" : status == Status::kHolds ? "HOLDS" : "FAILS";
  os << "Certificate: " << s << " (" << what << "), " << checks << " exact checks, worst margin "
     << worst_margin;
  return os.str();
}

namespace {

double unit_margin(const Rational& margin, const RationalVector& a) {
  double na = 0;
  for (const auto& x : a) na += to_double(x) * to_double(x);
  return to_double(margin) / std::sqrt(std::max(na, 1e-300));
}

// The smallest exact margin (rhs - lhs) seen over the checked inequalities, with its normal.
struct WorstMargin {
  Rational worst{0};
  RationalVector normal;
  bool any = false;
  void add(Certificate& c, const Rational& margin, const RationalVector& a) {
    ++c.checks;
    if (!any || margin < worst) {
      worst = margin;
      normal = a;
      any = true;
    }
  }
  void finish(Certificate& c) const {
    c.status = (!any || worst >= 0) ? Certificate::Status::kHolds : Certificate::Status::kFails;
    c.worst_margin = any ? unit_margin(worst, normal) : std::numeric_limits<double>::infinity();
  }
};

// h_{D W}(a) exactly for a box W.
Rational box_image_support(const RationalVector& a, const RationalMatrix& D, const RationalVector& wc,
                           const RationalVector& wr) {
  Rational h(0);
  for (size_t j = 0; j < wc.size(); ++j) {
    Rational s(0);
    for (size_t i = 0; i < a.size(); ++i) s += a[i] * D[i][j];
    h += s * wc[j] + abs(s) * wr[j];
  }
  return h;
}

void check_system(const Eigen::MatrixXd& Phi, const Eigen::MatrixXd& D, const Box& W, Eigen::Index n) {
  require_size("Phi", Phi, n, n);
  require_size("D", D, n, W.dimension());
  require_finite("Phi", Phi);
  require_finite("D", D);
}

// Exact max a'x s.t. G x <= g (x free); returns false if infeasible, sets unbounded.
bool exact_lp_max(const RationalMatrix& G, const RationalVector& g, const RationalVector& a,
                  Rational* value, bool* unbounded) {
  using Program = CGAL::Quadratic_program<Rational>;
  Program lp(CGAL::SMALLER, false, 0, false, 0);
  for (size_t i = 0; i < G.size(); ++i) {
    for (size_t j = 0; j < a.size(); ++j) {
      if (G[i][j] != 0) lp.set_a(static_cast<int>(j), static_cast<int>(i), G[i][j]);
    }
    lp.set_b(static_cast<int>(i), g[i]);
  }
  for (size_t j = 0; j < a.size(); ++j) lp.set_c(static_cast<int>(j), -a[j]);
  const auto sol = CGAL::solve_linear_program(lp, Rational());
  *unbounded = false;
  if (sol.is_infeasible()) return false;
  if (sol.is_unbounded()) {
    *unbounded = true;
    return true;
  }
  const auto q = sol.objective_value();
  *value = -(q.numerator() / q.denominator());
  return true;
}

}  // namespace

Certificate certify_d_invariance(const Zonotope& S, const Eigen::MatrixXd& Phi, const Eigen::MatrixXd& D,
                                 const Box& W) {
  const Eigen::Index n = S.dimension();
  check_system(Phi, D, W, n);
  Certificate c;
  c.what = "Phi S (+) D W subset S, S a zonotope";
  const RationalMatrix gens = to_rational(S.generators());
  const RationalVector ctr = to_rational_vector(S.center());
  const RationalMatrix P = to_rational(Phi), Dq = to_rational(D);
  const RationalMatrix Pg = multiply(P, gens);
  const RationalVector Pc = column(multiply(P, to_rational(Eigen::MatrixXd(S.center()))), 0);
  const RationalVector wc = to_rational_vector(W.center()), wr = to_rational_vector(W.radius());
  const auto normals = zonotope_facet_normals(gens);
  if (normals.empty()) {
    throw DegenerateSetError("certify_d_invariance: the zonotope S (" + std::to_string(n) + "-D, " +
                             std::to_string(S.num_generators()) + " generators) is not full-dimensional");
  }
  WorstMargin wm;
  for (const auto& a0 : normals) {
    for (int sgn : {1, -1}) {
      RationalVector a = a0;
      if (sgn < 0) for (auto& x : a) x = -x;
      const Rational lhs = zonotope_support(a, Pc, Pg) + box_image_support(a, Dq, wc, wr);
      const Rational margin = zonotope_support(a, ctr, gens) - lhs;
      wm.add(c, margin, a);
    }
  }
  wm.finish(c);
  return c;
}

Certificate certify_d_invariance(const HPolytope& S, const Eigen::MatrixXd& Phi, const Eigen::MatrixXd& D,
                                 const Box& W) {
  const Eigen::Index n = S.dimension();
  check_system(Phi, D, W, n);
  Certificate c;
  c.what = "Phi S (+) D W subset S, S an H-polytope";
  const RationalMatrix G = to_rational(S.G());
  const RationalVector g = to_rational_vector(S.g());
  const RationalMatrix GP = multiply(G, to_rational(Phi));
  const RationalMatrix Dq = to_rational(D);
  const RationalVector wc = to_rational_vector(W.center()), wr = to_rational_vector(W.radius());
  WorstMargin wm;
  for (size_t i = 0; i < G.size(); ++i) {
    Rational value;
    bool unbounded = false;
    if (!exact_lp_max(G, g, GP[i], &value, &unbounded)) {
      throw DegenerateSetError("certify_d_invariance: S is empty");
    }
    if (unbounded) {
      ++c.checks;
      c.status = Certificate::Status::kFails;
      c.worst_margin = -std::numeric_limits<double>::infinity();
      c.what += " (S unbounded in a facet direction of Phi S)";
      return c;
    }
    const Rational margin = g[i] - value - box_image_support(G[i], Dq, wc, wr);
    wm.add(c, margin, G[i]);
  }
  wm.finish(c);
  return c;
}

Certificate certify_containment(const Zonotope& inner, const HPolytope& outer) {
  if (inner.dimension() != outer.dimension()) throw DimensionError("certify_containment: dimensions differ");
  Certificate c;
  c.what = "zonotope subset H-polytope";
  const RationalMatrix G = to_rational(outer.G()), gens = to_rational(inner.generators());
  const RationalVector g = to_rational_vector(outer.g()), ctr = to_rational_vector(inner.center());
  WorstMargin wm;
  for (size_t i = 0; i < G.size(); ++i) {
    const Rational margin = g[i] - zonotope_support(G[i], ctr, gens);
    wm.add(c, margin, G[i]);
  }
  wm.finish(c);
  return c;
}

Certificate certify_containment(const HPolytope& inner, const HPolytope& outer) {
  if (inner.dimension() != outer.dimension()) throw DimensionError("certify_containment: dimensions differ");
  Certificate c;
  c.what = "H-polytope subset H-polytope";
  const RationalMatrix Gi = to_rational(inner.G()), Go = to_rational(outer.G());
  const RationalVector gi = to_rational_vector(inner.g()), go = to_rational_vector(outer.g());
  WorstMargin wm;
  for (size_t i = 0; i < Go.size(); ++i) {
    Rational value;
    bool unbounded = false;
    if (!exact_lp_max(Gi, gi, Go[i], &value, &unbounded)) {
      c.status = Certificate::Status::kHolds;  // the empty set is contained in anything
      c.what += " (inner is empty)";
      c.worst_margin = std::numeric_limits<double>::infinity();
      return c;
    }
    if (unbounded) {
      ++c.checks;
      c.status = Certificate::Status::kFails;
      c.worst_margin = -std::numeric_limits<double>::infinity();
      return c;
    }
    const Rational margin = go[i] - value;
    wm.add(c, margin, Go[i]);
  }
  wm.finish(c);
  return c;
}

Certificate certify_rinf_condition(const RinfApproximation& rinf, const Eigen::MatrixXd& Phi) {
  const Eigen::MatrixXd& Wg = rinf.inflated_disturbance_generators;
  const Eigen::Index n = Phi.rows();
  require_size("Phi", Phi, n, n);
  Certificate c;
  c.what = "RKKM05 condition Phi^s W_D' subset alpha W_D'";
  if (rinf.s == 0) {
    c.status = Certificate::Status::kHolds;
    c.what = "W is a point: F = {c_inf} is RPI";
    c.worst_margin = 0.0;
    return c;
  }
  if (!(rinf.alpha < 1.0) || !(rinf.alpha >= 0.0)) {
    c.status = Certificate::Status::kFails;
    c.what += " (alpha not in [0, 1))";
    return c;
  }
  const RationalMatrix gens = to_rational(Wg);
  const RationalMatrix P = to_rational(Phi);
  // Phi^s by repeated squaring (exact, so the order of products does not matter).
  RationalMatrix Ps = to_rational(Eigen::MatrixXd::Identity(n, n)), base = P;
  for (int e = rinf.s; e > 0; e >>= 1) {
    if (e & 1) Ps = multiply(Ps, base);
    if (e > 1) base = multiply(base, base);
  }
  const RationalMatrix PsG = multiply(Ps, gens);
  const RationalVector zero(static_cast<size_t>(n), Rational(0));
  const Rational alpha(rinf.alpha);
  const auto normals = zonotope_facet_normals(gens);
  if (normals.empty()) throw DegenerateSetError("certify_rinf_condition: W_D' is not full-dimensional");
  WorstMargin wm;
  for (const auto& a : normals) {  // W_D' and Phi^s W_D' are symmetric: one sign suffices
    const Rational margin = alpha * zonotope_support(a, zero, gens) - zonotope_support(a, zero, PsG);
    wm.add(c, margin, a);
  }
  wm.finish(c);
  return c;
}

Certificate certify_returned_rinf(const RinfApproximation& rinf, const Eigen::MatrixXd& Phi, const Eigen::MatrixXd& D,
                                  const Box& W) {
  const Eigen::Index n = Phi.rows();
  check_system(Phi, D, W, n);
  Certificate c;
  c.what = "the returned F is RPI: offset (+) D W0 (+) rounding blocks (+) Phi G_{s-1} subset Z(G_0)";
  const Eigen::MatrixXd& G = rinf.set.generators();
  const Eigen::Index k = rinf.inflated_disturbance_generators.cols();
  if (rinf.s < 1 || k < 1 || G.cols() != k * rinf.s || rinf.set.dimension() != n) {
    c.status = Certificate::Status::kFails;
    c.what += " (the set does not have s blocks of W_D' generators)";
    return c;
  }
  const RationalMatrix P = to_rational(Phi), Gq = to_rational(G);
  auto block = [&](int b) {  // columns b k .. (b+1) k - 1 of the stored generators, exactly
    RationalMatrix out(static_cast<size_t>(n), RationalVector(static_cast<size_t>(k)));
    for (Eigen::Index i = 0; i < n; ++i)
      for (Eigen::Index j = 0; j < k; ++j) out[size_t(i)][size_t(j)] = Gq[size_t(i)][size_t(b * k + j)];
    return out;
  };
  // Left-hand generators: every Phi G_b - G_{b+1} (b < s-1), Phi G_{s-1} and D diag(wbar).
  const int s = rinf.s;
  RationalMatrix lhs(static_cast<size_t>(n));
  auto append = [&](const RationalMatrix& M) {
    for (Eigen::Index i = 0; i < n; ++i) lhs[size_t(i)].insert(lhs[size_t(i)].end(), M[size_t(i)].begin(), M[size_t(i)].end());
  };
  RationalMatrix current = block(0);
  for (int b = 0; b < s; ++b) {
    RationalMatrix image = multiply(P, current);
    if (b + 1 < s) {
      RationalMatrix next = block(b + 1);
      for (Eigen::Index i = 0; i < n; ++i)
        for (Eigen::Index j = 0; j < k; ++j) image[size_t(i)][size_t(j)] -= next[size_t(i)][size_t(j)];
      current = std::move(next);
    }
    append(image);
  }
  const RationalMatrix Dq = to_rational(D);
  const RationalVector wc = to_rational_vector(W.center()), wr = to_rational_vector(W.radius());
  RationalMatrix Dr(static_cast<size_t>(n), RationalVector(static_cast<size_t>(D.cols())));
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < D.cols(); ++j) Dr[size_t(i)][size_t(j)] = Dq[size_t(i)][size_t(j)] * wr[size_t(j)];
  append(Dr);
  // Offset Phi c + D m - c.
  const RationalVector cq = to_rational_vector(rinf.set.center());
  RationalVector offset(static_cast<size_t>(n), Rational(0));
  for (Eigen::Index i = 0; i < n; ++i) {
    Rational v = -cq[size_t(i)];
    for (Eigen::Index j = 0; j < n; ++j) v += P[size_t(i)][size_t(j)] * cq[size_t(j)];
    for (Eigen::Index j = 0; j < D.cols(); ++j) v += Dq[size_t(i)][size_t(j)] * wc[size_t(j)];
    offset[size_t(i)] = v;
  }
  const RationalMatrix G0 = block(0);
  const auto normals = zonotope_facet_normals(G0);
  if (normals.empty()) throw DegenerateSetError("certify_returned_rinf: G_0 does not span R^n");
  const RationalVector zero(static_cast<size_t>(n), Rational(0));
  WorstMargin wm;
  for (const auto& a : normals) {
    for (int sign : {1, -1}) {
      RationalVector d = a;
      if (sign < 0)
        for (auto& x : d) x = -x;
      const Rational margin = zonotope_support(d, zero, G0) - zonotope_support(d, offset, lhs);
      wm.add(c, margin, d);
    }
  }
  wm.finish(c);
  return c;
}

Certificate certify_restriction_horizon(const Eigen::MatrixXd& A, const Eigen::VectorXd& D, const Eigen::RowVectorXd& c,
                                        double w_lower, double w_upper, double lower, double upper, int h) {
  using namespace exact_detail;
  if (A.rows() != A.cols() || D.size() != A.rows() || c.size() != A.rows()) {
    throw DimensionError("certify_restriction_horizon: A " + std::to_string(A.rows()) + "x" + std::to_string(A.cols()) +
                         ", D " + std::to_string(D.size()) + ", c " + std::to_string(c.size()));
  }
  if (h < 0) throw InvalidValueError("certify_restriction_horizon: h = " + std::to_string(h) + " must be >= 0");
  const RationalMatrix Aq = to_rational(A);
  RationalVector g = to_rational_vector(D);
  const RationalVector cq = to_rational_vector(c.transpose());
  const Rational wl(w_lower), wu(w_upper), lo(lower), up(upper);
  // t(n) = h_{R_n}(c) + h_{R_n}(-c) = sum_{i<n} (max(c'g_i wl, c'g_i wu) + max(-c'g_i wl, -c'g_i wu)).
  Rational t(0), t_h(0);
  for (int n = 1; n <= h + 1; ++n) {
    const Rational cg = dot(cq, g);
    const Rational a = cg * wl, b = cg * wu;
    t += (a > b ? a : b) + (-a > -b ? -a : -b);
    if (n == h) t_h = t;
    RationalVector next(g.size(), Rational(0));
    for (size_t r = 0; r < g.size(); ++r)
      for (size_t q = 0; q < g.size(); ++q) next[r] += Aq[r][q] * g[q];
    g = next;
  }
  const Rational width = up - lo;
  const Rational margin_h = width - t_h, margin_next = width - t;  // >= 0: non-empty
  Certificate cert;
  cert.checks = 2;
  const bool nonempty_h = margin_h >= Rational(0), empty_next = margin_next < Rational(0);
  cert.status = nonempty_h && empty_next ? Certificate::Status::kHolds : Certificate::Status::kFails;
  cert.worst_margin = std::min(to_double(margin_h), -to_double(margin_next));
  std::ostringstream os;
  os << "restricted width at n = " << h << ": " << to_double(margin_h) << (nonempty_h ? " (>= 0, non-empty)" : " (< 0: EMPTY)")
     << "; at n = " << h + 1 << ": " << to_double(margin_next) << (empty_next ? " (< 0, empty)" : " (>= 0: NOT empty)");
  cert.what = os.str();
  return cert;
}

}  // namespace tubempc
