#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/convex_hull_2.h>
#include <CGAL/convex_hull_3.h>

#include <Eigen/LU>
#include <sstream>
#include <vector>

#include "tubempc/common/checks.hpp"
#include "tubempc/exact/certificates.hpp"

namespace tubempc {

namespace {
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;

std::vector<Eigen::VectorXd> candidate_vertices(const HPolytope& P, double tol) {
  const Eigen::Index n = P.dimension(), m = P.num_constraints();
  std::vector<Eigen::VectorXd> pts;
  std::vector<Eigen::Index> idx(static_cast<size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) idx[size_t(i)] = i;
  if (m < n) return pts;
  Eigen::MatrixXd M(n, n);
  Eigen::VectorXd b(n);
  const double scale = std::max(1.0, P.g().cwiseAbs().maxCoeff());
  while (true) {
    for (Eigen::Index r = 0; r < n; ++r) {
      M.row(r) = P.G().row(idx[size_t(r)]);
      b(r) = P.g()(idx[size_t(r)]);
    }
    Eigen::FullPivLU<Eigen::MatrixXd> lu(M);
    if (lu.isInvertible()) {
      const Eigen::VectorXd x = lu.solve(b);
      if (P.contains(x, tol * scale)) pts.push_back(x);
    }
    Eigen::Index i = n - 1;
    while (i >= 0 && idx[size_t(i)] == m - n + i) --i;
    if (i < 0) break;
    ++idx[size_t(i)];
    for (Eigen::Index j = i + 1; j < n; ++j) idx[size_t(j)] = idx[size_t(j - 1)] + 1;
  }
  return pts;
}
}  // namespace

Eigen::MatrixXd enumerate_vertices(const HPolytope& P, double tol) {
  const Eigen::Index n = P.dimension();
  if (n < 1 || n > 3) {
    std::ostringstream os;
    os << "enumerate_vertices: dimension " << n << " (supported: 1, 2, 3)";
    throw DimensionError(os.str());
  }
  const auto pts = candidate_vertices(P, tol);
  if (pts.empty()) throw DegenerateSetError("enumerate_vertices: the polytope is empty or unbounded");
  if (n == 1) {
    double lo = pts[0](0), hi = pts[0](0);
    for (const auto& p : pts) {
      lo = std::min(lo, p(0));
      hi = std::max(hi, p(0));
    }
    Eigen::MatrixXd V(1, lo == hi ? 1 : 2);
    V(0, 0) = lo;
    if (lo != hi) V(0, 1) = hi;
    return V;
  }
  if (n == 2) {
    std::vector<Kernel::Point_2> in, out;
    for (const auto& p : pts) in.emplace_back(p(0), p(1));
    CGAL::convex_hull_2(in.begin(), in.end(), std::back_inserter(out));
    Eigen::MatrixXd V(2, static_cast<Eigen::Index>(out.size()));
    for (size_t k = 0; k < out.size(); ++k) V.col(Eigen::Index(k)) << out[k].x(), out[k].y();
    return V;
  }
  std::vector<Kernel::Point_3> in, out;
  for (const auto& p : pts) in.emplace_back(p(0), p(1), p(2));
  CGAL::extreme_points_3(in, std::back_inserter(out));
  Eigen::MatrixXd V(3, static_cast<Eigen::Index>(out.size()));
  for (size_t k = 0; k < out.size(); ++k) V.col(Eigen::Index(k)) << out[k].x(), out[k].y(), out[k].z();
  return V;
}

}  // namespace tubempc
