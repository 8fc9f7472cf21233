// A small dense linear program used for support functions and emptiness of H-polytopes:
//   maximise a'x  subject to  G x <= g   (x free).
// It is solved through its dual  min g'y  s.t.  G'y = a, y >= 0  by a two-phase tableau
// simplex with Bland's rule (no cycling). Intended for the small sets of this library
// (tens of rows, a handful of columns), not as a general LP solver. Each phase's final basis is
// re-solved from the data (the tableau drifts over many pivots on thin sets) and the tableau is
// rebuilt from it when that shows it infeasible or not optimal; the value returned is the fresh
// one. When the dual reads as unbounded although the polyhedron is not empty (a degenerate dual
// of a thin set), the LP is solved once more with g widened by 1e-10 max(1, |G|, |g|): an upper
// bound within that margin.
#pragma once

#include <Eigen/Core>

namespace tubempc {

enum class LpStatus { kOptimal, kUnbounded, kInfeasible };

struct LpResult {
  LpStatus status = LpStatus::kInfeasible;
  double value = 0.0;  // max a'x when optimal, +inf when unbounded
};

LpResult maximize_linear(const Eigen::MatrixXd& G, const Eigen::VectorXd& g, const Eigen::VectorXd& a);

// True when {x : G x <= g} is empty.
bool polyhedron_is_empty(const Eigen::MatrixXd& G, const Eigen::VectorXd& g);

}  // namespace tubempc
