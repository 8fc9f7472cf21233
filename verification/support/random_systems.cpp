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
