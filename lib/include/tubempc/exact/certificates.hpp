// Exact (rational, CGAL::Gmpq) certificates for floating-point sets: every double is converted
// exactly, so a verdict of `holds` is a proof for the sets as stored, not up to a tolerance.
// This header is CGAL-free; CGAL lives only in lib/src/exact/*.cpp.
#pragma once

#include <Eigen/Core>
#include <string>

#include "tubempc/sets/reachable_sets.hpp"
#include "tubempc/sets/sets.hpp"

namespace tubempc {

struct Certificate {
  enum class Status { kNotRun, kHolds, kFails };
  Status status = Status::kNotRun;
  // min over the checked inequalities of (rhs - lhs), rounded to double; >= 0 iff kHolds
  // (exactly; the rounded value may print as 0 for a tiny exact margin). Per unit normal
  // where a normal is defined.
  double worst_margin = 0.0;
  long checks = 0;  // number of exact inequalities checked
  std::string what;
  bool holds() const { return status == Status::kHolds; }
  std::string BriefReport() const;
};

// Phi S (+) D W subset S for a full-dimensional zonotope S, through its exact facets
// (cost grows like C(generators, n-1)).
Certificate certify_d_invariance(const Zonotope& S, const Eigen::MatrixXd& Phi,
                                 const Eigen::MatrixXd& D, const Box& W);
// Phi S (+) D W subset S for an H-polytope S: one exact LP per facet.
Certificate certify_d_invariance(const HPolytope& S, const Eigen::MatrixXd& Phi,
                                 const Eigen::MatrixXd& D, const Box& W);

// inner subset outer.
Certificate certify_containment(const Zonotope& inner, const HPolytope& outer);
Certificate certify_containment(const HPolytope& inner, const HPolytope& outer);

// The RKKM05 condition Phi^s W_D' subset alpha W_D' with alpha < 1, checked exactly; by
// RKKM05 Thm 1 it proves that the set F(alpha, s) with the stored generators is RPI:
// Phi F (+) W_D' = (1-a)^{-1} (+)_{1<=k<s} Phi^k W_D' (+) (1-a)^{-1} Phi^s W_D' (+) W_D'
//              subset (1-a)^{-1} (+)_{1<=k<s} Phi^k W_D' (+) (a/(1-a) + 1) W_D' = F.
// It also checks exactly that the stored generators of F are the Phi^k W_D' / (1-alpha) up to
// the rounding of the product and reports it in `what` (the certificate uses the exact ones).
Certificate certify_rinf_condition(const RinfApproximation& rinf, const Eigen::MatrixXd& Phi);

// The set that approximate_minimal_rpi returns, F = c + Z(G_0, ..., G_{s-1}) (its stored centre
// and generators in blocks of k = W_D' columns), is RPI for x+ = Phi x + D w, w in W: proved
// exactly, in any dimension, by the sufficient condition
//   (Phi c + D m - c) + D W0 (+) (+)_{k<s-1} Z(Phi G_k - G_{k+1}) (+) Z(Phi G_{s-1})  subset  Z(G_0)
// (then Phi F (+) D W subset c + Z(G_1..G_{s-1}) (+) Z(G_0) = F, because Phi Z(G_k) is inside
// Z(G_{k+1}) (+) Z(Phi G_k - G_{k+1})), checked on the exact facets of Z(G_0) -- few, since G_0
// has only the p (+ n) columns of W_D'. Independent of the stored alpha: a wrong set fails.
Certificate certify_returned_rinf(const RinfApproximation& rinf, const Eigen::MatrixXd& Phi, const Eigen::MatrixXd& D,
                                  const Box& W);

// The restriction horizon of IS-MPC (paper Sec. 4): with R_n = (+)_{i<n} A^i D W (open loop,
// W = [w_lower, w_upper]) and an output row c, the restricted interval
// [lower + h_{R_n}(-c), upper - h_{R_n}(c)] is non-empty for n = h and empty for n = h + 1,
// proved exactly for the matrices and numbers as stored (every double converted exactly,
// A^i D in exact rationals). Holds iff both statements hold; `what` gives both exact widths.
Certificate certify_restriction_horizon(const Eigen::MatrixXd& A, const Eigen::VectorXd& D, const Eigen::RowVectorXd& c,
                                        double w_lower, double w_upper, double lower, double upper, int h);

// A restriction's hold checked exactly on a schedule's tightest box (the sample with the
// narrowest box), h there (the last n <= N whose restricted box is non-empty, in floating point)
// and the certificate that Y_h is non-empty and Y_{h+1} empty for that box
// (formulations/is_mpc_certificate.hpp builds it for an IS-MPC QP).
struct RestrictionHorizonReport {
  Eigen::Index sample = -1;
  double width = 0.0;
  int h = -1;
  Certificate certificate;
};

// Vertices (columns) of a bounded H-polytope in 1-3 dimensions: candidate points from every
// choice of `dim` active facets, then CGAL's convex hull keeps the extreme ones (counter-
// clockwise in 2-D). Throws DimensionError for other dimensions, DegenerateSetError if empty.
Eigen::MatrixXd enumerate_vertices(const HPolytope& P, double tol = 1e-9);

}  // namespace tubempc
