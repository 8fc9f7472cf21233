// The LQR pre-stabilised restricted-constraint MPC of DESIGN §2 (Chisci, Rossiter, Zappa 2001):
// u = F (x - x_s) + u_s + c; the QP decides c_0..c_{N-1} with cost sum c' Psi c; predictions
// through Phi; y_n in Y (-) C R_n, u_n in U (-) F R_n, x_n in X (-) R_n (R_0 = {0}); optionally
// the c = 0 tail beyond N through the output admissible set of x+ = Phi x with the constraints
// tightened by R_{N+j}, truncated at its computed determination index (Gilbert & Tan 1991).
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>

#include "tubempc/common/resources.hpp"
#include "tubempc/lqr/dare.hpp"
#include "tubempc/model/lti_system.hpp"
#include "tubempc/qp/dense_qp_solver.hpp"
#include "tubempc/qp/stage_qp.hpp"
#include "tubempc/sets/reachable_sets.hpp"

namespace tubempc {

// Componentwise bounds lower <= v <= upper; +-inf allowed (an unbounded side).
struct Bounds {
  Eigen::VectorXd lower, upper;
  Eigen::Index size() const { return lower.size(); }
  bool empty() const { return lower.size() == 0; }
  // Throws InvalidValueError/DimensionError naming `name`.
  void validate(const std::string& name, Eigen::Index expected_size) const;
};

// How the QP is solved: kStage, the stage-form dual active-set solver (StageQpSolver: no
// condensed matrices, O(N) per iteration); kCondensedDense, the condensed QP through
// DenseQpSolver (warm-started from the previous working set). Both are checked against the
// CGAL oracle in the tests; kStage falls back to the dense path on INACCURATE or MAX_ITERATIONS.
enum class MpcBackend { kStage, kCondensedDense };
const char* to_string(MpcBackend b);
MpcBackend parse_mpc_backend(const std::string& s);  // "stage", "dense"; InvalidValueError otherwise

struct RestrictedMpcOptions {
  int horizon = 20;
  MpcBackend backend = MpcBackend::kStage;
  bool restriction = true;            // false: the nominal MPC (no tightening)
  bool terminal_constraint = false;   // the c = 0 tail beyond the horizon
  int max_terminal_index = 500;       // bound on the Gilbert-Tan search
  // Estimated peak memory of the condensed QP (prediction matrices, rows, solver workspace),
  // checked before anything is allocated; 0: no limit.
  std::uint64_t max_memory_bytes = kDefaultMaxMemoryBytes;
  bool IsValid(std::string* why) const;
};

// An equilibrium (x_s, u_s): (A - I) x_s + B u_s = 0. Computed from a desired output y_s for a
// square system (inputs = outputs): [A - I, B; C, 0] [x_s; u_s] = [0; y_s].
struct Equilibrium {
  Eigen::VectorXd state, input;
};
Equilibrium equilibrium_for_output(const LtiSystem& sys, const Eigen::VectorXd& output);

enum class MpcStatus { kNotRun, kOptimal, kInfeasible, kInfeasibleInitialState, kMaxIterations };
const char* to_string(MpcStatus s);

struct MpcSolution {
  MpcStatus status = MpcStatus::kNotRun;
  Eigen::VectorXd c;      // c_0..c_{N-1} stacked (N m)
  Eigen::VectorXd input;  // u_0 = F (x - x_s) + u_s + c_0
  QpResult qp;            // the solver's record (iterations, residuals, times)
  std::string message;    // on infeasibility: the violated constraint row
  // min distance of the current y_0 = C x to Y and of x to X (no c can change them; < 0: the
  // current state already violates, so x is outside the feasible region even if the QP is not).
  double current_margin = 0.0;
  bool dense_fallback = false;  // kStage's answer was not OPTIMAL/INFEASIBLE and the dense path answered
};

class RestrictedConstraintMpc {
 public:
  // sys discrete; lqr from solve_lqr or closed_loop_from_gain; W a box in R^p (p = D's columns).
  // Throws NotSchurError if Phi is not Schur, DegenerateSetError naming the step index if a
  // restricted constraint is empty inside the horizon (or the terminal set needs an
  // equilibrium strictly inside), DimensionError / InvalidValueError on bad sizes or values.
  RestrictedConstraintMpc(const LtiSystem& sys, const LqrSolution& lqr, const Bounds& output,
                          const Bounds& input, const Bounds& state, const Box& W,
                          const RestrictedMpcOptions& options,
                          std::optional<Equilibrium> target = std::nullopt);

  // Estimated bytes of the condensed formulation for these sizes (what the constructor checks).
  static double estimated_bytes(Eigen::Index n, Eigen::Index m, Eigen::Index q, int horizon, int terminal_rows_steps);

  // Solves the QP at x (the dense backend warm-starts from the previous active set when `warm`). The result
  // lives in a preallocated workspace (valid until the next call): on the feasible path the
  // step does not allocate (checked under EIGEN_RUNTIME_NO_MALLOC).
  const MpcSolution& solve(const Eigen::VectorXd& x, bool warm = true);
  // The QP at x (for dumps and other solvers).
  QpProblem qp_at(const Eigen::VectorXd& x) const;

  // Prediction matrices through Phi (DESIGN §2): x = T x0 + S c (n = 1..N), u = Tu x0 + Su c.
  const Eigen::MatrixXd& T() const { return T_; }
  const Eigen::MatrixXd& S() const { return S_; }
  const Eigen::MatrixXd& Tu() const { return Tu_; }
  const Eigen::MatrixXd& Su() const { return Su_; }
  // Restricted bounds per prediction step n = 0..N (rows), in the original coordinates.
  const RestrictedBounds& output_bounds() const { return output_bounds_; }
  const RestrictedBounds& input_bounds() const { return input_bounds_; }
  const RestrictedBounds& state_bounds() const { return state_bounds_; }  // +-inf rows if none
  // Gilbert-Tan determination index t* of the terminal tail (-1 when off).
  int terminal_index() const { return terminal_index_; }
  const LqrSolution& lqr() const { return lqr_; }
  const LtiSystem& system() const { return sys_; }
  const RestrictedMpcOptions& options() const { return options_; }
  const Equilibrium& target() const { return target_; }
  const ReachableSetSequence& reachable_sets() const { return reach_; }
  // The stage form of the QP (rows in the order of qp_at's rows; bounds lo/hi in the shifted
  // coordinates x - x_s, independent of x).
  const StageQpSolver& stage_solver() const { return *stage_; }
  const Eigen::VectorXd& stage_lower() const { return lo_; }
  const Eigen::VectorXd& stage_upper() const { return hi_; }

 private:
  void build_rows();
  void fill_bounds(const Eigen::VectorXd& x, Eigen::VectorXd* l, Eigen::VectorXd* u) const;
  LtiSystem sys_;
  LqrSolution lqr_;
  Bounds output_, input_, state_;
  RestrictedMpcOptions options_;
  Equilibrium target_;
  ReachableSetSequence reach_;
  Eigen::MatrixXd T_, S_, Tu_, Su_;
  RestrictedBounds output_bounds_, input_bounds_, state_bounds_;
  int terminal_index_ = -1;
  // Rows of the QP: A_rows c + B_rows (x0 - x_s) in [lo, hi] (shifted coordinates).
  Eigen::MatrixXd A_rows_, X_rows_;
  Eigen::VectorXd lo_, hi_;
  QpProblem qp_;
  DenseQpSolver solver_;
  std::optional<StageQpSolver> stage_;
  std::vector<int> stage_of_row_;
  Eigen::MatrixXd stage_state_rows_, stage_input_rows_;
  std::vector<ActiveConstraint> warm_;
  // Workspace of solve().
  Eigen::VectorXd xi_, shift_, y_;
  MpcSolution solution_;
};

}  // namespace tubempc
