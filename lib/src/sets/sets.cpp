#include "tubempc/sets/sets.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <cmath>
#include <limits>
#include <sstream>
#include <vector>

#include "tubempc/common/checks.hpp"
#include "tubempc/sets/linear_program.hpp"

namespace tubempc {

namespace {
void require_direction(const ConvexSet& s, const Eigen::VectorXd& a) {
  if (a.size() != s.dimension()) {
    std::ostringstream os;
    os << "support direction of size " << a.size() << " for a set of dimension " << s.dimension();
    throw DimensionError(os.str());
  }
}
}  // namespace

// ---------------------------------------------------------------- Box
Box::Box(Eigen::VectorXd lower, Eigen::VectorXd upper) : lower_(std::move(lower)), upper_(std::move(upper)) {
  if (lower_.size() != upper_.size()) {
    std::ostringstream os;
    os << "Box: lower has size " << lower_.size() << " but upper has size " << upper_.size();
    throw DimensionError(os.str());
  }
  require_finite("Box lower", lower_);
  require_finite("Box upper", upper_);
  for (Eigen::Index i = 0; i < lower_.size(); ++i) {
    if (lower_(i) > upper_(i)) {
      std::ostringstream os;
      os << "Box: inverted interval at index " << i << ": lower = " << lower_(i)
         << " > upper = " << upper_(i);
      throw InvalidValueError(os.str());
    }
  }
}

Box Box::from_center(const Eigen::VectorXd& center, const Eigen::VectorXd& radius) {
  if (center.size() != radius.size()) {
    std::ostringstream os;
    os << "Box::from_center: center has size " << center.size() << " but radius has size " << radius.size();
    throw DimensionError(os.str());
  }
  require_finite("Box center", center);
  require_finite("Box radius", radius);
  for (Eigen::Index i = 0; i < radius.size(); ++i) {
    if (radius(i) < 0) {
      std::ostringstream os;
      os << "Box::from_center: radius(" << i << ") = " << radius(i)
         << " < 0: the set would not contain its centre";
      throw InvalidValueError(os.str());
    }
  }
  return Box(center - radius, center + radius);
}

Box Box::symmetric(Eigen::Index dim, double radius) {
  return from_center(Eigen::VectorXd::Zero(dim), Eigen::VectorXd::Constant(dim, radius));
}

double Box::support(const Eigen::VectorXd& a) const {
  require_direction(*this, a);
  return a.dot(center()) + a.cwiseAbs().dot(radius());
}

bool Box::contains(const Eigen::VectorXd& x, double tol) const {
  if (x.size() != dimension()) throw DimensionError("Box::contains: point of wrong size");
  return ((x - lower_).array() >= -tol).all() && ((upper_ - x).array() >= -tol).all();
}

Zonotope Box::to_zonotope() const { return Zonotope(center(), radius().asDiagonal().toDenseMatrix()); }

HPolytope Box::to_hpolytope() const {
  const Eigen::Index n = dimension();
  Eigen::MatrixXd G(2 * n, n);
  G << Eigen::MatrixXd::Identity(n, n), -Eigen::MatrixXd::Identity(n, n);
  Eigen::VectorXd g(2 * n);
  g << upper_, -lower_;
  return HPolytope(G, g);
}

Eigen::MatrixXd Box::vertices() const {
  const Eigen::Index n = dimension();
  const Eigen::Index count = Eigen::Index(1) << n;
  Eigen::MatrixXd V(n, count);
  for (Eigen::Index k = 0; k < count; ++k) {
    for (Eigen::Index i = 0; i < n; ++i) V(i, k) = ((k >> i) & 1) ? upper_(i) : lower_(i);
  }
  return V;
}

// ---------------------------------------------------------------- HPolytope
HPolytope::HPolytope(Eigen::MatrixXd G, Eigen::VectorXd g) : G_(std::move(G)), g_(std::move(g)) {
  if (G_.rows() != g_.size()) {
    std::ostringstream os;
    os << "HPolytope: G has " << G_.rows() << " rows but g has size " << g_.size();
    throw DimensionError(os.str());
  }
  require_finite("HPolytope G", G_);
  for (Eigen::Index i = 0; i < g_.size(); ++i) {
    if (std::isnan(g_(i)) || g_(i) == -std::numeric_limits<double>::infinity()) {
      std::ostringstream os;
      os << "HPolytope: g(" << i << ") = " << g_(i) << " (only finite values or +inf allowed)";
      throw InvalidValueError(os.str());
    }
  }
  // Drop the rows with g_i = +inf: they constrain nothing.
  std::vector<Eigen::Index> keep;
  for (Eigen::Index i = 0; i < g_.size(); ++i) {
    if (std::isfinite(g_(i))) keep.push_back(i);
  }
  if (static_cast<Eigen::Index>(keep.size()) != g_.size()) {
    Eigen::MatrixXd G2(static_cast<Eigen::Index>(keep.size()), G_.cols());
    Eigen::VectorXd g2(static_cast<Eigen::Index>(keep.size()));
    for (size_t k = 0; k < keep.size(); ++k) {
      G2.row(static_cast<Eigen::Index>(k)) = G_.row(keep[k]);
      g2(static_cast<Eigen::Index>(k)) = g_(keep[k]);
    }
    G_ = std::move(G2);
    g_ = std::move(g2);
  }
}

double HPolytope::support(const Eigen::VectorXd& a) const {
  require_direction(*this, a);
  const LpResult r = maximize_linear(G_, g_, a);
  if (r.status == LpStatus::kInfeasible) {
    throw DegenerateSetError("HPolytope::support: the polytope is empty");
  }
  return r.value;
}

bool HPolytope::is_empty() const { return polyhedron_is_empty(G_, g_); }

bool HPolytope::contains(const Eigen::VectorXd& x, double tol) const {
  if (x.size() != dimension()) throw DimensionError("HPolytope::contains: point of wrong size");
  return ((G_ * x - g_).array() <= tol).all();
}

HPolytope HPolytope::affine_preimage(const Eigen::MatrixXd& M) const {
  require_size("affine_preimage M", M, dimension(), -1);
  return HPolytope(G_ * M, g_);
}

// ---------------------------------------------------------------- Zonotope
Zonotope::Zonotope(Eigen::VectorXd center, Eigen::MatrixXd generators)
    : center_(std::move(center)), generators_(std::move(generators)) {
  if (generators_.cols() == 0) generators_.resize(center_.size(), 0);
  require_size("Zonotope generators", generators_, center_.size(), -1);
  require_finite("Zonotope center", center_);
  require_finite("Zonotope generators", generators_);
}

Zonotope Zonotope::point(const Eigen::VectorXd& x) { return Zonotope(x, Eigen::MatrixXd(x.size(), 0)); }

double Zonotope::support(const Eigen::VectorXd& a) const {
  require_direction(*this, a);
  return a.dot(center_) + (a.transpose() * generators_).cwiseAbs().sum();
}

Zonotope Zonotope::linear_map(const Eigen::MatrixXd& M) const {
  require_size("Zonotope::linear_map M", M, -1, dimension());
  return Zonotope(M * center_, M * generators_);
}

Zonotope Zonotope::minkowski_sum(const Zonotope& other) const {
  if (other.dimension() != dimension()) {
    std::ostringstream os;
    os << "Zonotope::minkowski_sum: dimensions " << dimension() << " and " << other.dimension();
    throw DimensionError(os.str());
  }
  Eigen::MatrixXd G(dimension(), num_generators() + other.num_generators());
  G << generators_, other.generators_;
  return Zonotope(center_ + other.center_, G);
}

Zonotope Zonotope::scaled(double factor) const {
  if (!std::isfinite(factor)) throw InvalidValueError("Zonotope::scaled: factor is not finite");
  return Zonotope(factor * center_, factor * generators_);
}

Zonotope Zonotope::simplified(double tol) const {
  std::vector<Eigen::VectorXd> kept;
  for (Eigen::Index j = 0; j < num_generators(); ++j) {
    Eigen::VectorXd gj = generators_.col(j);
    const double nj = gj.norm();
    if (nj <= tol) continue;
    bool merged = false;
    for (auto& k : kept) {
      const double nk = k.norm();
      const double cosang = k.dot(gj) / (nk * nj);
      if (std::abs(std::abs(cosang) - 1.0) <= 1e-13) {
        k += (cosang > 0 ? 1.0 : -1.0) * gj;  // parallel: |xi| g + |eta| h spans (|g|+|h|) direction
        merged = true;
        break;
      }
    }
    if (!merged) kept.push_back(gj);
  }
  Eigen::MatrixXd G(dimension(), static_cast<Eigen::Index>(kept.size()));
  for (size_t k = 0; k < kept.size(); ++k) G.col(static_cast<Eigen::Index>(k)) = kept[k];
  return Zonotope(center_, G);
}

namespace {
// Calls f(indices) for every k-subset of {0..n-1} in lexicographic order.
template <typename F>
void for_each_subset(int n, int k, F&& f) {
  std::vector<int> idx(static_cast<size_t>(k));
  for (int i = 0; i < k; ++i) idx[static_cast<size_t>(i)] = i;
  if (k > n) return;
  while (true) {
    f(idx);
    int i = k - 1;
    while (i >= 0 && idx[static_cast<size_t>(i)] == n - k + i) --i;
    if (i < 0) return;
    ++idx[static_cast<size_t>(i)];
    for (int j = i + 1; j < k; ++j) idx[static_cast<size_t>(j)] = idx[static_cast<size_t>(j - 1)] + 1;
  }
}

double binomial(int n, int k) {
  double r = 1;
  for (int i = 1; i <= k; ++i) r = r * (n - k + i) / i;
  return r;
}
}  // namespace

HPolytope Zonotope::to_hpolytope(long max_facet_candidates) const {
  const Zonotope z = simplified();
  const Eigen::Index n = dimension();
  const Eigen::MatrixXd& Gz = z.generators();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(Gz);
  const double smax = Gz.cols() ? svd.singularValues()(0) : 0.0;
  if (Gz.cols() < n || svd.singularValues()(n - 1) <= 1e-12 * std::max(1.0, smax)) {
    std::ostringstream os;
    os << "Zonotope::to_hpolytope: the " << Gz.cols() << " generators do not span R^" << n
       << " (the zonotope is not full-dimensional)";
    throw DegenerateSetError(os.str());
  }
  if (n == 1) {
    Eigen::MatrixXd G(2, 1);
    G << 1, -1;
    Eigen::VectorXd g(2);
    g << z.support(Eigen::VectorXd::Ones(1)), z.support(-Eigen::VectorXd::Ones(1));
    return HPolytope(G, g);
  }
  const int k = static_cast<int>(Gz.cols());
  if (binomial(k, static_cast<int>(n - 1)) > static_cast<double>(max_facet_candidates)) {
    std::ostringstream os;
    os << "Zonotope::to_hpolytope: " << k << " generators in R^" << n << " give "
       << binomial(k, static_cast<int>(n - 1)) << " facet candidates, above the limit "
       << max_facet_candidates;
    throw InvalidValueError(os.str());
  }
  std::vector<Eigen::VectorXd> normals;
  Eigen::MatrixXd M(n, n - 1);
  // Facet normals depend only on the generators' directions: unit columns keep the minors'
  // determinants of order 1 (with |w| <= 1e-8 in 22-D or 55-D the raw products underflow to 0).
  Eigen::MatrixXd Gu = Gz;
  for (Eigen::Index c = 0; c < Gu.cols(); ++c) Gu.col(c) /= Gu.col(c).norm();
  for_each_subset(k, static_cast<int>(n - 1), [&](const std::vector<int>& idx) {
    for (Eigen::Index c = 0; c < n - 1; ++c) M.col(c) = Gu.col(idx[static_cast<size_t>(c)]);
    // Generalised cross product: normal_r = (-1)^r det(M without row r).
    Eigen::VectorXd a(n);
    Eigen::MatrixXd minor(n - 1, n - 1);
    for (Eigen::Index r = 0; r < n; ++r) {
      Eigen::Index rr = 0;
      for (Eigen::Index i = 0; i < n; ++i) {
        if (i == r) continue;
        minor.row(rr++) = M.row(i);
      }
      a(r) = ((r % 2) ? -1.0 : 1.0) * minor.determinant();
    }
    const double na = a.norm();
    double scale = 1.0;
    for (Eigen::Index c = 0; c < n - 1; ++c) scale *= M.col(c).norm();
    if (na <= 1e-12 * scale) return;  // dependent generators: no facet
    a /= na;
    for (const auto& b : normals) {
      if (std::abs(std::abs(a.dot(b)) - 1.0) <= 1e-12) return;
    }
    normals.push_back(a);
  });
  Eigen::MatrixXd G(2 * static_cast<Eigen::Index>(normals.size()), n);
  Eigen::VectorXd g(G.rows());
  for (size_t i = 0; i < normals.size(); ++i) {
    const auto r = static_cast<Eigen::Index>(2 * i);
    G.row(r) = normals[i].transpose();
    G.row(r + 1) = -normals[i].transpose();
    g(r) = z.support(normals[i]);
    g(r + 1) = z.support(-normals[i]);
  }
  return HPolytope(G, g);
}

// ---------------------------------------------------------------- VPolytope
VPolytope::VPolytope(Eigen::MatrixXd vertices) : vertices_(std::move(vertices)) {
  if (vertices_.cols() == 0) throw DegenerateSetError("VPolytope: no vertices (the empty set)");
  require_finite("VPolytope vertices", vertices_);
}

double VPolytope::support(const Eigen::VectorXd& a) const {
  require_direction(*this, a);
  return (a.transpose() * vertices_).maxCoeff();
}

VPolytope VPolytope::linear_map(const Eigen::MatrixXd& M) const {
  require_size("VPolytope::linear_map M", M, -1, dimension());
  return VPolytope(M * vertices_);
}

VPolytope VPolytope::minkowski_sum(const VPolytope& other) const {
  if (other.dimension() != dimension()) throw DimensionError("VPolytope::minkowski_sum: dimensions differ");
  Eigen::MatrixXd V(dimension(), vertices_.cols() * other.vertices_.cols());
  for (Eigen::Index i = 0; i < vertices_.cols(); ++i) {
    for (Eigen::Index j = 0; j < other.vertices_.cols(); ++j) {
      V.col(i * other.vertices_.cols() + j) = vertices_.col(i) + other.vertices_.col(j);
    }
  }
  return VPolytope(V);
}

// ---------------------------------------------------------------- operations
HPolytope pontryagin_difference(const HPolytope& P, const ConvexSet& Q) {
  if (P.dimension() != Q.dimension()) {
    std::ostringstream os;
    os << "pontryagin_difference: P has dimension " << P.dimension() << ", Q has dimension " << Q.dimension();
    throw DimensionError(os.str());
  }
  Eigen::VectorXd g = P.g();
  for (Eigen::Index i = 0; i < P.num_constraints(); ++i) {
    const double h = Q.support(P.G().row(i).transpose());
    if (!std::isfinite(h)) throw DegenerateSetError("pontryagin_difference: Q is unbounded");
    g(i) -= h;
  }
  return HPolytope(P.G(), g);
}

double containment_margin(const HPolytope& outer, const ConvexSet& inner) {
  if (outer.dimension() != inner.dimension()) throw DimensionError("containment_margin: dimensions differ");
  double margin = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < outer.num_constraints(); ++i) {
    const Eigen::VectorXd a = outer.G().row(i).transpose();
    const double na = a.norm();
    if (na == 0.0) {
      margin = std::min(margin, outer.g()(i) >= 0 ? margin : -std::numeric_limits<double>::infinity());
      continue;
    }
    margin = std::min(margin, (outer.g()(i) - inner.support(a)) / na);
  }
  return margin;
}

bool is_contained(const ConvexSet& inner, const HPolytope& outer, double tol) {
  return containment_margin(outer, inner) >= -tol;
}

double support_gap(const ConvexSet& A, const ConvexSet& B, const Eigen::MatrixXd& directions) {
  double gap = 0.0;
  for (Eigen::Index j = 0; j < directions.cols(); ++j) {
    gap = std::max(gap, std::abs(A.support(directions.col(j)) - B.support(directions.col(j))));
  }
  return gap;
}

}  // namespace tubempc
