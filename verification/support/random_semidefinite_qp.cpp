#include "random_semidefinite_qp.hpp"

#include <Eigen/QR>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>

namespace tubempc::verify {

SemidefiniteQpCase random_semidefinite_qp(std::uint32_t seed, int min_n, int max_n, bool unbounded) {
  // Every number below is an integer times a power of two, small enough that each product and
  // sum is exact in double: H = V V' is then exactly positive semidefinite (the exact oracle
  // checks it in rationals) and the ray's orthogonality relations hold exactly, not to rounding.
  std::mt19937 rng(seed);
  auto integer = [&](int a, int b) { return std::uniform_int_distribution<int>(a, b)(rng); };
  auto int_vector = [&](int n, int lo, int hi) -> Eigen::VectorXd {  // evaluated here (the expression would outlive lo, hi)
    return Eigen::VectorXd::NullaryExpr(n, [&] { return double(integer(lo, hi)); });
  };
  const double inf = std::numeric_limits<double>::infinity();
  SemidefiniteQpCase c;
  const int n = integer(min_n, max_n);
  c.unbounded = unbounded;
  c.rank = integer(0, n - 1);
  const double scale = std::ldexp(1.0, integer(-6, 6));  // the Hessian's magnitude, 2^-6 .. 2^6
  Eigen::VectorXd d = int_vector(n, -2, 2);
  if (d.isZero()) d(0) = 1.0;
  const double dd = d.squaredNorm();
  // (d'd) v - (d'v) d: an integer vector exactly orthogonal to d.
  auto orthogonal = [&](const Eigen::VectorXd& v) -> Eigen::VectorXd { return dd * v - d.dot(v) * d; };
  Eigen::MatrixXd V(n, c.rank);
  for (int j = 0; j < c.rank; ++j) V.col(j) = unbounded ? orthogonal(int_vector(n, -3, 3)) : int_vector(n, -3, 3);
  c.problem.H = scale * (V * V.transpose());
  // f: in H's range only (a face of minimisers), with null-space slope, or generic.
  const int f_kind = integer(0, 2);
  Eigen::VectorXd f = int_vector(n, -4, 4);
  if (f_kind == 0 && c.rank > 0 && !unbounded) f = V * int_vector(c.rank, -2, 2);
  if (unbounded) f = orthogonal(int_vector(n, -3, 3)) - double(integer(1, 4)) * d;  // f'd <= -d'd < 0
  c.problem.f = f;
  c.feasible_point = int_vector(n, -8, 8) / 4.0;
  const Eigen::VectorXd& x0 = c.feasible_point;
  const int me = integer(0, n / 2);
  c.problem.E.resize(me, n);
  for (int i = 0; i < me; ++i) c.problem.E.row(i) = (unbounded ? orthogonal(int_vector(n, -3, 3)) : int_vector(n, -3, 3)).transpose();
  c.problem.e = c.problem.E * x0;
  const int mi = integer(0, 2 * n);
  std::vector<Eigen::VectorXd> rows;
  std::vector<double> lo, hi;
  for (int i = 0; i < mi; ++i) {
    Eigen::VectorXd a = int_vector(n, -3, 3);
    const int side = integer(0, 2);  // 0 two-sided, 1 lower only, 2 upper only
    if (unbounded) {
      if (side == 0) a = orthogonal(a);                                        // a'd = 0
      else if ((side == 1) != (a.dot(d) > 0)) a = dd * a - 2 * a.dot(d) * d;  // reflected: a'd of the side's sign
    }
    const double v = a.dot(x0);
    rows.push_back(a);
    lo.push_back(side == 2 ? -inf : v - integer(0, 6) / 4.0);
    hi.push_back(side == 1 ? inf : v + integer(0, 6) / 4.0);
  }
  if (!unbounded)
    for (int j = 0; j < n; ++j) {
      rows.push_back(Eigen::VectorXd::Unit(n, j));
      lo.push_back(x0(j) - integer(2, 12) / 4.0);
      hi.push_back(x0(j) + integer(2, 12) / 4.0);
    }
  c.problem.A.resize(Eigen::Index(rows.size()), n);
  c.problem.l.resize(Eigen::Index(rows.size()));
  c.problem.u.resize(Eigen::Index(rows.size()));
  for (size_t i = 0; i < rows.size(); ++i) {
    c.problem.A.row(Eigen::Index(i)) = rows[i].transpose();
    c.problem.l(Eigen::Index(i)) = lo[i];
    c.problem.u(Eigen::Index(i)) = hi[i];
  }
  if (unbounded) c.ray = d;
  std::ostringstream os;
  os << "n " << n << ", rank " << c.rank << ", |H| scale " << scale << ", f "
     << (unbounded ? "with slope along d" : f_kind == 0 ? "in H's range" : "generic") << ", " << me << " equalities, "
     << rows.size() << " rows" << (unbounded ? ", unbounded along d" : ", boxed");
  c.description = os.str();
  return c;
}

QpProblem centroidal_quadruped_qp(int horizon, double force_weight) {
  const double dt = 0.05, mass = 12.0, mu = 0.6, f_max = 150.0, g = -9.81;
  const int nx = 6, nf = 12, per = nx + nf, n = horizon * per;
  QpProblem qp;
  qp.H = Eigen::MatrixXd::Zero(n, n);
  qp.f = Eigen::VectorXd::Zero(n);
  // The reference: the CoM rising from 0.25 m to 0.30 m and moving forward at 0.2 m/s.
  const Eigen::Vector3d x_start(0.0, 0.0, 0.25), v_start(0.0, 0.0, 0.0);
  for (int k = 0; k < horizon; ++k) {
    const int s = k * per;
    const double t = (k + 1) * dt;
    const Eigen::Vector3d p_ref(0.2 * t, 0.0, 0.25 + 0.05 * std::min(1.0, t / (horizon * dt)));
    for (int i = 0; i < 3; ++i) {
      qp.H(s + i, s + i) = 100.0;  // position
      qp.f(s + i) = -100.0 * p_ref(i);
      qp.H(s + 3 + i, s + 3 + i) = 1.0;  // velocity
      qp.f(s + 3 + i) = -1.0 * (i == 0 ? 0.2 : 0.0);
    }
    for (int j = 0; j < nf; ++j) qp.H(s + nx + j, s + nx + j) = force_weight;
  }
  // Dynamics: the state of step k from the state of step k - 1 (or the start) and the forces of step k.
  qp.E = Eigen::MatrixXd::Zero(horizon * nx, n);
  qp.e = Eigen::VectorXd::Zero(horizon * nx);
  for (int k = 0; k < horizon; ++k) {
    const int s = k * per, r = k * nx;
    for (int i = 0; i < 3; ++i) {
      // p_k - p_{k-1} - dt v_{k-1} = 0
      qp.E(r + i, s + i) = 1.0;
      // v_k - v_{k-1} - dt sum f / m = dt g_i
      qp.E(r + 3 + i, s + 3 + i) = 1.0;
      for (int leg = 0; leg < 4; ++leg) qp.E(r + 3 + i, s + nx + 3 * leg + i) = -dt / mass;
      qp.e(r + 3 + i) = i == 2 ? dt * g : 0.0;
      if (k == 0) {
        qp.e(r + i) = x_start(i) + dt * v_start(i);
        qp.e(r + 3 + i) += v_start(i);
      } else {
        const int p = (k - 1) * per;
        qp.E(r + i, p + i) = -1.0;
        qp.E(r + i, p + 3 + i) = -dt;
        qp.E(r + 3 + i, p + 3 + i) = -1.0;
      }
    }
  }
  // Friction pyramid and normal-force bounds per foot and step.
  const int rows = horizon * 4 * 5;
  qp.A = Eigen::MatrixXd::Zero(rows, n);
  qp.l = Eigen::VectorXd::Constant(rows, -std::numeric_limits<double>::infinity());
  qp.u = Eigen::VectorXd::Zero(rows);
  int r = 0;
  for (int k = 0; k < horizon; ++k)
    for (int leg = 0; leg < 4; ++leg) {
      const int c = k * per + nx + 3 * leg;
      for (int axis = 0; axis < 2; ++axis)
        for (const double sign : {1.0, -1.0}) {  // sign f_axis - mu f_z <= 0
          qp.A(r, c + axis) = sign;
          qp.A(r, c + 2) = -mu;
          ++r;
        }
      qp.A(r, c + 2) = 1.0;  // 0 <= f_z <= f_max
      qp.l(r) = 0.0;
      qp.u(r) = f_max;
      ++r;
    }
  return qp;
}

}  // namespace tubempc::verify
