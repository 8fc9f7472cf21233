// Reachable sets of x+ = Phi x + D w, w in W (a box):  R_0 = {0},
// R_{j+1} = Phi R_j (+) D W = (+)_{n<j} Phi^n D W  (DESIGN §1, paper eqs. 10 and 25), and the
// epsilon outer approximation of R_inf (Rakovic, Kerrigan, Kouramas, Mayne 2005).
#pragma once

#include <Eigen/Core>
#include <map>
#include <vector>

#include "tubempc/sets/sets.hpp"

namespace tubempc {

// Immutable data plus a cache of support-function prefix sums keyed by direction.
// Not thread-safe (the cache is mutable): use one instance per thread.
class ReachableSetSequence {
 public:
  // Phi n x n (no stability requirement: the open-loop A of IS-MPC is allowed), D n x p, W a box
  // in R^p. Throws DimensionError on size mismatches.
  ReachableSetSequence(Eigen::MatrixXd Phi, Eigen::MatrixXd D, Box W);

  Eigen::Index state_dim() const { return Phi_.rows(); }
  const Eigen::MatrixXd& Phi() const { return Phi_; }
  const Eigen::MatrixXd& D() const { return D_; }
  const Box& W() const { return W_; }

  // h_{R_j}(a) = sum_{n<j} h_{DW}((Phi^n)' a); O(1) after the first query of (a, >= j).
  double support(const Eigen::VectorXd& a, int j) const;
  // [h_{R_0}(a), ..., h_{R_N}(a)]. The generators Phi^k D are computed once for all directions
  // (O(n^2 p) per new k) and each direction's prefix sums cost O(n p) per step, so the
  // restricted bounds of `rows` constraint rows over N steps cost O(N n p rows) plus the shared
  // O(N n^2 p); repeated queries are O(1).
  const std::vector<double>& support_sequence(const Eigen::VectorXd& a, int N) const;
  // R_j as a zonotope with generators Phi^n D_i wbar_i (n < j) and centre sum Phi^n D m.
  Zonotope set(int j) const;
  size_t cached_directions() const { return cache_.size(); }

 private:
  struct Entry {
    std::vector<double> prefix;   // prefix[j] = h_{R_j}(a)
  };
  void extend_generators(int count) const;  // Phi^k D for k < count
  Eigen::MatrixXd Phi_, D_;
  Box W_;
  Eigen::VectorXd w_center_, w_radius_;
  mutable std::map<std::vector<double>, Entry> cache_;
  mutable Eigen::MatrixXd powers_D_;  // [D, Phi D, Phi^2 D, ...] (n x p*K), grown by doubling
  mutable int computed_powers_ = 0;
};

// Per-row bounds lower_n <= M x <= upper_n restricted by M R_n, for n = 0..N:
//   upper_n = upper - h_{R_n}(M_i'),  lower_n = lower + h_{R_n}(-M_i').
struct RestrictedBounds {
  Eigen::MatrixXd lower;  // (N+1) x rows
  Eigen::MatrixXd upper;  // (N+1) x rows
  // First step n at which some row is empty (lower_n > upper_n), or -1.
  int first_empty_step() const;
};

// M: rows x n (C for outputs, F for inputs, I for states); bounds of size rows (+-inf allowed).
RestrictedBounds restricted_bounds(const ReachableSetSequence& reach, const Eigen::MatrixXd& M,
                                   const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                                   int N);

struct RinfOptions {
  double epsilon = 1e-6;  // requested: F(alpha, s) within R_inf (+) epsilon B_inf
  int max_s = 100000;
  // Work budget of the s search (floating-point operations, about 10 s here); the search is
  // refused up front when the estimate s ~ ln(epsilon / h_W) / ln(rho(Phi)) exceeds it.
  double max_flops = 2e10;
  bool IsValid(std::string* why) const;
};

// F(alpha, s) = c_inf + (1 - alpha)^{-1} (+)_{n<s} Phi^n W_D', with W_D' = D W0 (+) eta B_inf
// (eta = 0 when D W0 is full-dimensional); W0 = W - m the centred box and
// c_inf = (I - Phi)^{-1} D m. RPI for x+ = Phi x + D w and R_inf subset F subset R_inf (+) eps B.
struct RinfApproximation {
  int s = 0;
  double alpha = 0.0;
  double epsilon = 0.0;  // achieved: eta share + alpha/(1-alpha) max_i h_{F_s}(+-e_i)
  double eta = 0.0;      // inflation of D W0 (0 if not needed)
  Zonotope set{Eigen::VectorXd::Zero(1), Eigen::MatrixXd::Zero(1, 0)};
  Eigen::MatrixXd inflated_disturbance_generators;  // generators of W_D' (n x k)
  HPolytope inflated_disturbance_hrep{Eigen::MatrixXd::Zero(0, 1), Eigen::VectorXd::Zero(0)};
  Eigen::VectorXd center;  // c_inf
};

// Throws NotSchurError (with rho) if Phi is not Schur, DimensionError on sizes,
// ConvergenceError if no s <= max_s reaches epsilon or the result fails its self-checks (the
// H-representation of D W must reproduce its supports; 0 <= alpha < 1, epsilon <= requested),
// ResourceLimitError if the estimated work exceeds max_flops.
RinfApproximation approximate_minimal_rpi(const Eigen::MatrixXd& Phi, const Eigen::MatrixXd& D,
                                          const Box& W, const RinfOptions& options = {});

}  // namespace tubempc
