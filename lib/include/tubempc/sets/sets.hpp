// Convex sets of DESIGN §1: boxes (intervals are 1-D boxes), H-polytopes {z : G z <= g},
// zonotopes c + sum_j xi_j g_j (|xi_j| <= 1) and V-polytopes conv{v_k}; support functions,
// linear maps, Minkowski sums, Pontryagin differences, emptiness and containment.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string>

namespace tubempc {

// Anything with a support function h(a) = max_{x in S} a'x.
class ConvexSet {
 public:
  virtual ~ConvexSet() = default;
  virtual Eigen::Index dimension() const = 0;
  // h_S(a); throws DimensionError when a has the wrong size. +inf for an unbounded direction.
  virtual double support(const Eigen::VectorXd& a) const = 0;
};

class Zonotope;
class HPolytope;

// {x : lower <= x <= upper}. Throws InvalidValueError for NaN/Inf or lower_i > upper_i.
class Box final : public ConvexSet {
 public:
  Box(Eigen::VectorXd lower, Eigen::VectorXd upper);
  // Box centre +- radius; throws InvalidValueError for a negative radius (a set that would
  // not contain its own centre).
  static Box from_center(const Eigen::VectorXd& center, const Eigen::VectorXd& radius);
  // The symmetric box {|x_i| <= r}.
  static Box symmetric(Eigen::Index dim, double radius);

  Eigen::Index dimension() const override { return lower_.size(); }
  double support(const Eigen::VectorXd& a) const override;
  const Eigen::VectorXd& lower() const { return lower_; }
  const Eigen::VectorXd& upper() const { return upper_; }
  Eigen::VectorXd center() const { return 0.5 * (lower_ + upper_); }
  Eigen::VectorXd radius() const { return 0.5 * (upper_ - lower_); }
  bool contains(const Eigen::VectorXd& x, double tol = 0.0) const;
  Zonotope to_zonotope() const;
  HPolytope to_hpolytope() const;
  // Vertices as columns (2^dim of them, duplicates where a radius is zero).
  Eigen::MatrixXd vertices() const;

 private:
  Eigen::VectorXd lower_, upper_;
};

// {z : G z <= g}. Rows with g_i = +inf are allowed (no constraint).
class HPolytope final : public ConvexSet {
 public:
  HPolytope(Eigen::MatrixXd G, Eigen::VectorXd g);
  Eigen::Index dimension() const override { return G_.cols(); }
  // By a small LP (linear_program.hpp); +inf when unbounded in direction a; throws
  // DegenerateSetError when the polytope is empty.
  double support(const Eigen::VectorXd& a) const override;
  const Eigen::MatrixXd& G() const { return G_; }
  const Eigen::VectorXd& g() const { return g_; }
  Eigen::Index num_constraints() const { return G_.rows(); }
  bool is_empty() const;
  bool contains(const Eigen::VectorXd& x, double tol = 0.0) const;
  // {x : M x in P} = {x : G M x <= g}, e.g. the states whose output C x lies in Y.
  HPolytope affine_preimage(const Eigen::MatrixXd& M) const;

 private:
  Eigen::MatrixXd G_;
  Eigen::VectorXd g_;
};

// c + G xi, |xi|_inf <= 1. Columns of `generators` are the generators (may be zero columns).
class Zonotope final : public ConvexSet {
 public:
  Zonotope(Eigen::VectorXd center, Eigen::MatrixXd generators);
  // The singleton {x}.
  static Zonotope point(const Eigen::VectorXd& x);
  Eigen::Index dimension() const override { return center_.size(); }
  // a'c + sum_j |a' g_j| (DESIGN §1).
  double support(const Eigen::VectorXd& a) const override;
  const Eigen::VectorXd& center() const { return center_; }
  const Eigen::MatrixXd& generators() const { return generators_; }
  Eigen::Index num_generators() const { return generators_.cols(); }
  // {M x : x in Z} (M may be rectangular).
  Zonotope linear_map(const Eigen::MatrixXd& M) const;
  // Z (+) other: centres add, generators concatenate.
  Zonotope minkowski_sum(const Zonotope& other) const;
  Zonotope scaled(double factor) const;
  // Exact H-representation of a full-dimensional zonotope: each facet normal is orthogonal to
  // dim-1 independent generators. Throws DegenerateSetError if the generators do not span the
  // space, and InvalidValueError if more than `max_facet_candidates` subsets would be examined.
  HPolytope to_hpolytope(long max_facet_candidates = 2000000) const;
  // Drops zero generators and merges parallel ones (same set, fewer generators).
  Zonotope simplified(double tol = 1e-14) const;

 private:
  Eigen::VectorXd center_;
  Eigen::MatrixXd generators_;
};

// conv{columns of V}.
class VPolytope final : public ConvexSet {
 public:
  explicit VPolytope(Eigen::MatrixXd vertices);
  Eigen::Index dimension() const override { return vertices_.rows(); }
  double support(const Eigen::VectorXd& a) const override;
  const Eigen::MatrixXd& vertices() const { return vertices_; }
  VPolytope linear_map(const Eigen::MatrixXd& M) const;
  // All pairwise sums (a superset of the vertices of the sum).
  VPolytope minkowski_sum(const VPolytope& other) const;

 private:
  Eigen::MatrixXd vertices_;
};

// P (-) Q = {z : G_i z <= g_i - h_Q(G_i')} for an H-polytope P and any compact Q (DESIGN §1).
HPolytope pontryagin_difference(const HPolytope& P, const ConvexSet& Q);

// min_i (g_i - h_inner(G_i')) / |G_i|_2 : >= 0 iff inner is contained in outer (a signed
// distance-like margin); -inf if inner is unbounded in a facet direction.
double containment_margin(const HPolytope& outer, const ConvexSet& inner);
bool is_contained(const ConvexSet& inner, const HPolytope& outer, double tol = 1e-9);

// Hausdorff-type gap max over the given directions (columns, unit norm assumed) of
// |h_A(d) - h_B(d)|.
double support_gap(const ConvexSet& A, const ConvexSet& B, const Eigen::MatrixXd& directions);

}  // namespace tubempc
