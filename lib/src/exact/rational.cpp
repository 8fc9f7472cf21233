#include "rational.hpp"

#include <CGAL/Gmpq.h>

#include <set>

namespace tubempc::exact_detail {

RationalMatrix to_rational(const Eigen::MatrixXd& m) {
  RationalMatrix r(static_cast<size_t>(m.rows()), RationalVector(static_cast<size_t>(m.cols())));
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (Eigen::Index j = 0; j < m.cols(); ++j) r[size_t(i)][size_t(j)] = Rational(m(i, j));  // exact
  }
  return r;
}

RationalVector to_rational_vector(const Eigen::VectorXd& v) {
  RationalVector r(static_cast<size_t>(v.size()));
  for (Eigen::Index i = 0; i < v.size(); ++i) r[size_t(i)] = Rational(v(i));
  return r;
}

RationalMatrix multiply(const RationalMatrix& a, const RationalMatrix& b) {
  const size_t n = a.size(), k = b.size(), m = b.empty() ? 0 : b[0].size();
  RationalMatrix r(n, RationalVector(m, Rational(0)));
  for (size_t i = 0; i < n; ++i) {
    for (size_t l = 0; l < k; ++l) {
      if (a[i][l] == 0) continue;
      for (size_t j = 0; j < m; ++j) r[i][j] += a[i][l] * b[l][j];
    }
  }
  return r;
}

RationalMatrix transpose(const RationalMatrix& a) {
  if (a.empty()) return {};
  RationalMatrix r(a[0].size(), RationalVector(a.size()));
  for (size_t i = 0; i < a.size(); ++i) {
    for (size_t j = 0; j < a[0].size(); ++j) r[j][i] = a[i][j];
  }
  return r;
}

Rational dot(const RationalVector& a, const RationalVector& b) {
  Rational s(0);
  for (size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
  return s;
}

Rational abs(const Rational& q) { return q < 0 ? -q : q; }

Rational determinant(RationalMatrix m) {
  const size_t n = m.size();
  Rational det(1);
  for (size_t c = 0; c < n; ++c) {
    size_t piv = c;
    while (piv < n && m[piv][c] == 0) ++piv;
    if (piv == n) return Rational(0);
    if (piv != c) {
      std::swap(m[piv], m[c]);
      det = -det;
    }
    det *= m[c][c];
    for (size_t r = c + 1; r < n; ++r) {
      if (m[r][c] == 0) continue;
      const Rational f = m[r][c] / m[c][c];
      for (size_t k = c; k < n; ++k) m[r][k] -= f * m[c][k];
    }
  }
  return det;
}

double to_double(const Rational& q) { return q.to_double(); }

RationalVector column(const RationalMatrix& m, size_t j) {
  RationalVector v(m.size());
  for (size_t i = 0; i < m.size(); ++i) v[i] = m[i][j];
  return v;
}

std::vector<RationalVector> zonotope_facet_normals(const RationalMatrix& gens) {
  const size_t n = gens.size();
  const size_t k = n ? gens[0].size() : 0;
  std::vector<RationalVector> out;
  if (n == 1) {
    for (size_t j = 0; j < k; ++j) {
      if (gens[0][j] != 0) return {RationalVector{Rational(1)}};
    }
    return {};
  }
  if (k < n - 1) return {};
  std::set<RationalVector> seen;
  std::vector<size_t> idx(n - 1);
  for (size_t i = 0; i < n - 1; ++i) idx[i] = i;
  while (true) {
    RationalVector a(n);
    bool nonzero = false;
    for (size_t r = 0; r < n; ++r) {
      RationalMatrix minor;
      minor.reserve(n - 1);
      for (size_t i = 0; i < n; ++i) {
        if (i == r) continue;
        RationalVector row(n - 1);
        for (size_t c = 0; c < n - 1; ++c) row[c] = gens[i][idx[c]];
        minor.push_back(std::move(row));
      }
      a[r] = determinant(std::move(minor));
      if (r % 2) a[r] = -a[r];
      if (a[r] != 0) nonzero = true;
    }
    if (nonzero) {
      size_t first = 0;
      while (a[first] == 0) ++first;
      const Rational scale = abs(a[first]);
      for (auto& x : a) x /= scale;
      if (a[first] < 0) {
        for (auto& x : a) x = -x;
      }
      if (seen.insert(a).second) out.push_back(a);
    }
    int i = static_cast<int>(n) - 2;
    while (i >= 0 && idx[size_t(i)] == k - (n - 1) + size_t(i)) --i;
    if (i < 0) break;
    ++idx[size_t(i)];
    for (size_t j = size_t(i) + 1; j < n - 1; ++j) idx[j] = idx[j - 1] + 1;
  }
  return out;
}

Rational zonotope_support(const RationalVector& a, const RationalVector& center,
                          const RationalMatrix& gens) {
  Rational h = dot(a, center);
  const size_t k = gens.empty() ? 0 : gens[0].size();
  for (size_t j = 0; j < k; ++j) {
    Rational s(0);
    for (size_t i = 0; i < a.size(); ++i) s += a[i] * gens[i][j];
    h += abs(s);
  }
  return h;
}

}  // namespace tubempc::exact_detail
