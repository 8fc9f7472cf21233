#include "random_systems.hpp"

#include "tubempc/common/checks.hpp"

namespace tubempc::verify {

namespace {
Eigen::MatrixXd uniform(std::mt19937& rng, Eigen::Index r, Eigen::Index c, double lo, double hi) {
  std::uniform_real_distribution<double> u(lo, hi);
  Eigen::MatrixXd m(r, c);
  for (Eigen::Index j = 0; j < c; ++j)
    for (Eigen::Index i = 0; i < r; ++i) m(i, j) = u(rng);
  return m;
}
}  // namespace

RandomStableSystem random_stable_system(std::uint32_t seed, int n, int p, double rho_min,
                                        double rho_max, bool identity_D, bool offset) {
  std::mt19937 rng(seed);
  RandomStableSystem s;
  s.seed = seed;
  Eigen::MatrixXd M = uniform(rng, n, n, -1, 1);
  double r = spectral_radius(M);
  while (r < 1e-3) {
    M = uniform(rng, n, n, -1, 1);
    r = spectral_radius(M);
  }
  std::uniform_real_distribution<double> ur(rho_min, rho_max);
  s.rho = ur(rng);
  s.Phi = M * (s.rho / r);
  if (identity_D) {
    s.D = Eigen::MatrixXd::Identity(n, n);
    p = n;
  } else {
    s.D = uniform(rng, n, p, -1, 1);
  }
  const Eigen::VectorXd wbar = uniform(rng, p, 1, 0.05, 1.0);
  Eigen::VectorXd centre = Eigen::VectorXd::Zero(p);
  if (offset) centre = wbar.cwiseProduct(uniform(rng, p, 1, -0.9, 0.9));
  s.W = Box::from_center(centre, wbar);
  s.rho = spectral_radius(s.Phi);
  return s;
}

RandomOpenLoop random_open_loop(std::uint32_t seed, int n, int m) {
  std::mt19937 rng(seed);
  RandomOpenLoop o;
  o.A = uniform(rng, n, n, -1.5, 1.5);
  o.B = uniform(rng, n, m, -1, 1);
  const Eigen::MatrixXd L = uniform(rng, n, n, -1, 1);
  o.Q = L * L.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd K = uniform(rng, m, m, -1, 1);
  o.R = K * K.transpose() + 0.1 * Eigen::MatrixXd::Identity(m, m);
  return o;
}

HPolytope random_polytope(std::uint32_t seed, int n, int rows, double r) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> nd(0.0, 1.0);
  std::uniform_real_distribution<double> ud(r, 2 * r);
  Eigen::MatrixXd G(rows + 2 * n, n);
  Eigen::VectorXd g(rows + 2 * n);
  for (int i = 0; i < rows; ++i) {
    Eigen::VectorXd a(n);
    for (int j = 0; j < n; ++j) a(j) = nd(rng);
    G.row(i) = a.normalized().transpose();
    g(i) = ud(rng);
  }
  G.bottomRows(2 * n) << Eigen::MatrixXd::Identity(n, n), -Eigen::MatrixXd::Identity(n, n);
  g.tail(2 * n).setConstant(3 * r);
  return HPolytope(G, g);
}

Zonotope random_zonotope(std::uint32_t seed, int n, int k, double scale, double c) {
  std::mt19937 rng(seed);
  return Zonotope(uniform(rng, n, 1, -c, c), uniform(rng, n, k, -scale, scale));
}

std::ostream& operator<<(std::ostream& os, const RandomStableSystem& s) {
  Eigen::IOFormat fmt(Eigen::FullPrecision, 0, ", ", ";\n", "[", "]");
  os << "RandomStableSystem seed=" << s.seed << " rho=" << s.rho << "\nPhi=\n"
     << s.Phi.format(fmt) << "\nD=\n" << s.D.format(fmt) << "\nW lower=" << s.W.lower().transpose()
     << " upper=" << s.W.upper().transpose();
  return os;
}

}  // namespace tubempc::verify

namespace tubempc::verify {

RandomMpcCase random_mpc_case(std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> dn(1, 6), d3(1, 3), d6(0, 5);
  std::uniform_real_distribution<double> u01(0, 1);
  RandomMpcCase c;
  c.seed = seed;
  const int n = dn(rng), m = d3(rng), q = d3(rng), p = d3(rng);
  const RandomOpenLoop o = random_open_loop(seed ^ 0x9e3779b9u, n, m);
  c.A = o.A;
  c.B = o.B;
  c.Q = o.Q;
  c.R = o.R;
  c.C = uniform(rng, q, n, -1, 1);
  c.D = uniform(rng, n, p, -1, 1);
  if (d6(rng) < 2) {  // rank-deficient: a zero column, or a repeated one
    if (p >= 2) c.D.col(p - 1) = c.D.col(0) * 0.5;
    else c.D.col(0).setZero(), c.D(0, 0) = 1.0;
  }
  Eigen::VectorXd wc(p), wr(p);
  for (int i = 0; i < p; ++i) {
    wr(i) = 0.002 + 0.02 * u01(rng);
    wc(i) = (2 * u01(rng) - 1) * 0.8 * wr(i);  // off-centre
  }
  c.W = Box(wc - wr, wc + wr);
  auto interval = [&](int size, double half, Eigen::VectorXd* lo, Eigen::VectorXd* hi) {
    lo->resize(size);
    hi->resize(size);
    for (int i = 0; i < size; ++i) {
      const double mid = (2 * u01(rng) - 1) * 0.2 * half;
      (*lo)(i) = mid - half * (0.8 + 0.4 * u01(rng));
      (*hi)(i) = mid + half * (0.8 + 0.4 * u01(rng));
    }
  };
  interval(q, 20.0, &c.y_lower, &c.y_upper);
  interval(m, 40.0, &c.u_lower, &c.u_upper);
  interval(n, 60.0, &c.x_lower, &c.x_upper);
  c.with_target = m == q && u01(rng) < 0.5;
  if (c.with_target) {
    c.target_output.resize(q);
    for (int i = 0; i < q; ++i) c.target_output(i) = 0.1 * (2 * u01(rng) - 1);
  }
  c.horizon = 2 + int(u01(rng) * 6);
  return c;
}

std::ostream& operator<<(std::ostream& os, const RandomMpcCase& c) {
  const Eigen::IOFormat f(4, 0, ", ", "; ", "", "", "[", "]");
  os << "seed " << c.seed << ": n " << c.A.rows() << ", m " << c.B.cols() << ", q " << c.C.rows() << ", p " << c.D.cols()
     << ", N " << c.horizon << "\n A = " << c.A.format(f) << "\n B = " << c.B.format(f) << "\n C = " << c.C.format(f)
     << "\n D = " << c.D.format(f) << "\n W = [" << c.W.lower().transpose().format(f) << ", "
     << c.W.upper().transpose().format(f) << "]" << (c.with_target ? " with target" : "");
  return os;
}

}  // namespace tubempc::verify
