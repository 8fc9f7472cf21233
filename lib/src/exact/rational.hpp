// Private helpers of the exact module: Eigen <-> exact rationals (CGAL::Gmpq).
#pragma once

#include <CGAL/Gmpq.h>

#include <Eigen/Core>
#include <vector>

namespace tubempc::exact_detail {

using Rational = CGAL::Gmpq;
using RationalMatrix = std::vector<std::vector<Rational>>;  // row-major
using RationalVector = std::vector<Rational>;

RationalMatrix to_rational(const Eigen::MatrixXd& m);
RationalVector to_rational_vector(const Eigen::VectorXd& v);
RationalMatrix multiply(const RationalMatrix& a, const RationalMatrix& b);
RationalMatrix transpose(const RationalMatrix& a);
Rational dot(const RationalVector& a, const RationalVector& b);
Rational abs(const Rational& q);
Rational determinant(RationalMatrix m);
double to_double(const Rational& q);
RationalVector column(const RationalMatrix& m, size_t j);

// Exact facet normals (canonical: first non-zero entry +-1, one per +-pair) of the zonotope
// with the given generators (columns); empty if they do not span.
std::vector<RationalVector> zonotope_facet_normals(const RationalMatrix& generators);

// h_Z(a) = a'c + sum_j |a' g_j| exactly.
Rational zonotope_support(const RationalVector& a, const RationalVector& center,
                          const RationalMatrix& generators);

}  // namespace tubempc::exact_detail
