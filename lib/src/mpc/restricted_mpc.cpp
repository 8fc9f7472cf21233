#include "tubempc/mpc/restricted_mpc.hpp"

#include <Eigen/LU>
#include <cmath>
#include <limits>
#include <sstream>

#include "tubempc/common/checks.hpp"
#include "tubempc/common/number_text.hpp"
#include "tubempc/sets/linear_program.hpp"

namespace tubempc {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}

void Bounds::validate(const std::string& name, Eigen::Index expected) const {
  if (lower.size() != upper.size()) {
    std::ostringstream os;
    os << name << ": lower has " << lower.size() << " entries, upper has " << upper.size();
    throw DimensionError(os.str());
  }
  if (empty()) return;
  if (lower.size() != expected) {
    std::ostringstream os;
    os << name << ": " << lower.size() << " entries, expected " << expected;
    throw DimensionError(os.str());
  }
  for (Eigen::Index i = 0; i < lower.size(); ++i) {
    if (std::isnan(lower(i)) || std::isnan(upper(i)) || lower(i) > upper(i) || lower(i) == kInf || upper(i) == -kInf) {
      std::ostringstream os;
      os << name << "[" << i << "]: lower = " << lower(i) << ", upper = " << upper(i) << " is not an interval";
      throw InvalidValueError(os.str());
    }
  }
}

bool RestrictedMpcOptions::IsValid(std::string* why) const {
  if (horizon < 1) {
    if (why) *why = "horizon = " + std::to_string(horizon) + " must be >= 1";
    return false;
  }
  if (max_terminal_index < 0) {
    if (why) *why = "max_terminal_index = " + std::to_string(max_terminal_index) + " must be >= 0";
    return false;
  }
  return true;
}

Equilibrium equilibrium_for_output(const LtiSystem& sys, const Eigen::VectorXd& y) {
  const Eigen::Index n = sys.state_dim(), m = sys.input_dim(), q = sys.output_dim();
  if (m != q) {
    std::ostringstream os;
    os << "equilibrium_for_output: needs as many inputs as outputs (m = " << m << ", q = " << q << ")";
    throw DimensionError(os.str());
  }
  require_size("target output", y, q, 1);
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n + q, n + m);
  M.topLeftCorner(n, n) = sys.A() - Eigen::MatrixXd::Identity(n, n);
  M.topRightCorner(n, m) = sys.B();
  M.bottomLeftCorner(q, n) = sys.C();
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n + q);
  rhs.tail(q) = y;
  Eigen::FullPivLU<Eigen::MatrixXd> lu(M);
  if (!lu.isInvertible()) throw DegenerateSetError("equilibrium_for_output: [A - I, B; C, 0] is singular (a zero at 1)");
  const Eigen::VectorXd s = lu.solve(rhs);
  return {s.head(n), s.tail(m)};
}

double RestrictedConstraintMpc::estimated_bytes(Eigen::Index n, Eigen::Index m, Eigen::Index q, int horizon,
                                                int terminal_steps) {
  // T, S, Tu, Su; the QP rows (output, input, state per step, plus the tail) in A_rows_, the
  // QP copy and the solver's copy; H, L^{-T}, J and R of the dense solver.
  const double N = horizon, nv = N * double(m);
  const double rows = (N + terminal_steps) * double(q + m + n);
  const double doubles = N * n * (n + nv) + nv * (n + nv) + 3.0 * rows * (nv + n) + 5.0 * nv * nv;
  return 8.0 * doubles;
}

const char* to_string(MpcBackend b) {
  return b == MpcBackend::kStage ? "stage" : "dense";
}

MpcBackend parse_mpc_backend(const std::string& s) {
  if (s == "stage") return MpcBackend::kStage;
  if (s == "dense") return MpcBackend::kCondensedDense;
  throw InvalidValueError("backend = '" + s + "' (expected stage or dense)");
}

const char* to_string(MpcStatus s) {
  switch (s) {
    case MpcStatus::kNotRun: return "NOT_RUN";
    case MpcStatus::kOptimal: return "OPTIMAL";
    case MpcStatus::kInfeasible: return "INFEASIBLE";
    case MpcStatus::kInfeasibleInitialState: return "INFEASIBLE_INITIAL_STATE";
    case MpcStatus::kMaxIterations: return "MAX_ITERATIONS";
  }
  return "?";
}

RestrictedConstraintMpc::RestrictedConstraintMpc(const LtiSystem& sys, const LqrSolution& lqr, const Bounds& output,
                                                 const Bounds& input, const Bounds& state, const Box& W,
                                                 const RestrictedMpcOptions& options, std::optional<Equilibrium> target)
    : sys_(sys), lqr_(lqr), output_(output), input_(input), state_(state), options_(options),
      reach_(lqr.Phi, sys.D(), W) {
  std::string why;
  if (!options_.IsValid(&why)) throw InvalidValueError("RestrictedMpcOptions: " + why);
  if (sys_.domain() != TimeDomain::kDiscrete) throw InvalidValueError("RestrictedConstraintMpc: the system must be discrete");
  const Eigen::Index n = sys_.state_dim(), m = sys_.input_dim(), q = sys_.output_dim();
  require_size("F", lqr_.F, m, n);
  require_size("Phi", lqr_.Phi, n, n);
  require_size("Psi", lqr_.Psi, m, m);
  require_schur("Phi = A + B F", lqr_.Phi);
  output_.validate("constraints.output", q);
  input_.validate("constraints.input", m);
  state_.validate("constraints.state", n);
  target_ = target.value_or(Equilibrium{Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(m)});
  require_size("target state", target_.state, n, 1);
  require_size("target input", target_.input, m, 1);
  const Eigen::VectorXd eq = sys_.A() * target_.state + sys_.B() * target_.input - target_.state;
  if (eq.cwiseAbs().maxCoeff() > 1e-9 * std::max(1.0, target_.state.cwiseAbs().maxCoeff())) {
    throw InvalidValueError("target: (x_s, u_s) is not an equilibrium, |A x_s + B u_s - x_s| = " +
                            number_text(eq.cwiseAbs().maxCoeff()));
  }
  const int N = options_.horizon;
  check_memory_estimate("horizon = " + std::to_string(N) + " (" + std::to_string(N * m) + " QP variables)",
                        estimated_bytes(n, m, q, N, options_.terminal_constraint ? options_.max_terminal_index + 1 : 0),
                        options_.max_memory_bytes);
  // Predictions through Phi (DESIGN §2).
  T_.resize(N * n, n);
  S_ = Eigen::MatrixXd::Zero(N * n, N * m);
  Tu_.resize(N * m, n);
  Su_ = Eigen::MatrixXd::Zero(N * m, N * m);
  Eigen::MatrixXd Pk = Eigen::MatrixXd::Identity(n, n);  // Phi^k
  std::vector<Eigen::MatrixXd> PB;                        // Phi^k B
  for (int k = 0; k < N; ++k) {
    Tu_.middleRows(k * m, m) = lqr_.F * Pk;
    PB.push_back(Pk * sys_.B());
    Pk = lqr_.Phi * Pk;
    T_.middleRows(k * n, n) = Pk;
  }
  for (int r = 0; r < N; ++r) {       // x_{r+1} = ... + sum_{i<=r} Phi^{r-i} B c_i
    for (int i = 0; i <= r; ++i) S_.block(r * n, i * m, n, m) = PB[size_t(r - i)];
  }
  for (int r = 0; r < N; ++r) {       // u_r = F x_r + c_r, x_r uses c_i, i < r
    Su_.block(r * m, r * m, m, m).setIdentity();
    for (int i = 0; i < r; ++i) Su_.block(r * m, i * m, m, m) = lqr_.F * PB[size_t(r - 1 - i)];
  }
  const int Nt = N + (options_.terminal_constraint ? options_.max_terminal_index + 1 : 0);
  auto bounds_or_inf = [](const Bounds& b, Eigen::Index size, bool lower) {
    if (!b.empty()) return lower ? b.lower : b.upper;
    return Eigen::VectorXd::Constant(size, lower ? -kInf : kInf).eval();
  };
  const Eigen::VectorXd ylo = bounds_or_inf(output_, q, true), yhi = bounds_or_inf(output_, q, false);
  const Eigen::VectorXd ulo = bounds_or_inf(input_, m, true), uhi = bounds_or_inf(input_, m, false);
  const Eigen::VectorXd xlo = bounds_or_inf(state_, n, true), xhi = bounds_or_inf(state_, n, false);
  if (options_.restriction) {
    output_bounds_ = restricted_bounds(reach_, sys_.C(), ylo, yhi, Nt);
    input_bounds_ = restricted_bounds(reach_, lqr_.F, ulo, uhi, Nt);
    state_bounds_ = restricted_bounds(reach_, Eigen::MatrixXd::Identity(n, n), xlo, xhi, Nt);
  } else {
    auto constant = [&](const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
      RestrictedBounds b;
      b.lower = lo.transpose().replicate(Nt + 1, 1);
      b.upper = hi.transpose().replicate(Nt + 1, 1);
      return b;
    };
    output_bounds_ = constant(ylo, yhi);
    input_bounds_ = constant(ulo, uhi);
    state_bounds_ = constant(xlo, xhi);
  }
  for (const auto* b : {&output_bounds_, &input_bounds_, &state_bounds_}) {
    const int e = RestrictedBounds{b->lower.topRows(N + 1), b->upper.topRows(N + 1)}.first_empty_step();
    if (e >= 0) {
      const char* which = b == &output_bounds_ ? "output" : b == &input_bounds_ ? "input" : "state";
      std::ostringstream os;
      os << "RestrictedConstraintMpc: the restricted " << which << " constraint is empty at prediction step " << e
         << " (the disturbance's reachable set R_" << e << " no longer fits: shorten the horizon or change F)";
      throw DegenerateSetError(os.str());
    }
  }
  build_rows();
  qp_.H = Eigen::MatrixXd::Zero(N * m, N * m);
  for (int k = 0; k < N; ++k) qp_.H.block(k * m, k * m, m, m) = 2.0 * lqr_.Psi;  // 1/2 c'Hc = sum c'Psi c
  qp_.f = Eigen::VectorXd::Zero(N * m);
  qp_.E.resize(0, N * m);
  qp_.e.resize(0);
  qp_.A = A_rows_;
  qp_.l = lo_;
  qp_.u = hi_;
  solver_.setup(qp_);
  stage_.emplace(StageQpProblem{lqr_.Phi, sys_.B(), lqr_.Psi, N, stage_of_row_, stage_state_rows_, stage_input_rows_});
  warm_.reserve(size_t(A_rows_.rows()) + size_t(N * m));
  xi_.resize(n);
  shift_.resize(A_rows_.rows());
  y_.resize(q);
  solution_.c = Eigen::VectorXd::Zero(N * m);
  solution_.input = Eigen::VectorXd::Zero(m);
  solution_.qp = solver_.result();
  solution_.qp.x.resize(N * m);
  solution_.qp.y_equality.resize(0);
  solution_.qp.z_inequality.resize(A_rows_.rows());
  solution_.qp.active_set.reserve(size_t(N * m));
  solution_.message.reserve(128);
}

void RestrictedConstraintMpc::build_rows() {
  const Eigen::Index n = sys_.state_dim(), m = sys_.input_dim(), q = sys_.output_dim();
  const int N = options_.horizon;
  const Eigen::VectorXd ys = sys_.C() * target_.state;
  std::vector<Eigen::RowVectorXd> arows, xrows, srows, irows;
  std::vector<double> los, his;
  std::vector<int> stages;
  // Condensed row (a c + xr xi) and its stage form (stage, a_state' e_stage + a_input' c_stage).
  auto add_staged = [&](const Eigen::RowVectorXd& a, const Eigen::RowVectorXd& xr, double lo, double hi, int stage,
                        const Eigen::RowVectorXd& sr, const Eigen::RowVectorXd& ir) {
    if (lo == -kInf && hi == kInf) return;
    arows.push_back(a);
    xrows.push_back(xr);
    los.push_back(lo);
    his.push_back(hi);
    stages.push_back(stage);
    srows.push_back(sr);
    irows.push_back(ir);
  };
  const Eigen::RowVectorXd no_input = Eigen::RowVectorXd::Zero(m);
  // Prediction steps: inputs n = 0..N-1, outputs and states n = 1..N (shifted coordinates).
  for (int k = 0; k < N; ++k) {
    for (Eigen::Index i = 0; i < m; ++i) {
      add_staged(Su_.row(k * m + i), Tu_.row(k * m + i), input_bounds_.lower(k, i) - target_.input(i),
                 input_bounds_.upper(k, i) - target_.input(i), k, lqr_.F.row(i),
                 Eigen::RowVectorXd::Unit(m, i));
    }
    const Eigen::MatrixXd CS = sys_.C() * S_.middleRows((k) * n, n), CT = sys_.C() * T_.middleRows(k * n, n);
    for (Eigen::Index i = 0; i < q; ++i) {
      add_staged(CS.row(i), CT.row(i), output_bounds_.lower(k + 1, i) - ys(i), output_bounds_.upper(k + 1, i) - ys(i),
                 k + 1, sys_.C().row(i), no_input);
    }
    for (Eigen::Index i = 0; i < n; ++i) {
      add_staged(S_.row(k * n + i), T_.row(k * n + i), state_bounds_.lower(k + 1, i) - target_.state(i),
                 state_bounds_.upper(k + 1, i) - target_.state(i), k + 1, Eigen::RowVectorXd::Unit(n, i), no_input);
    }
  }
  if (options_.terminal_constraint) {
    // Tail x_{N+j} = Phi^j x_N, j >= 0, with G x <= g_j (C, F and I rows tightened by R_{N+j}).
    std::vector<Eigen::RowVectorXd> G;
    std::vector<std::pair<int, int>> which;  // (kind: 0 output, 1 input, 2 state; index)
    std::vector<int> sign;
    auto limit = [&](int kind, int idx, int sgn, int j) {
      const RestrictedBounds& b = kind == 0 ? output_bounds_ : kind == 1 ? input_bounds_ : state_bounds_;
      const double shift = kind == 0 ? ys(idx) : kind == 1 ? target_.input(idx) : target_.state(idx);
      return sgn > 0 ? b.upper(N + j, idx) - shift : -(b.lower(N + j, idx) - shift);
    };
    auto push_rows = [&](const Eigen::MatrixXd& M, int kind, const Bounds& src) {
      if (src.empty()) return;
      for (Eigen::Index i = 0; i < M.rows(); ++i) {
        if (std::isfinite(src.upper(i))) {
          G.push_back(M.row(i));
          which.push_back({kind, int(i)});
          sign.push_back(+1);
        }
        if (std::isfinite(src.lower(i))) {
          G.push_back(-M.row(i));
          which.push_back({kind, int(i)});
          sign.push_back(-1);
        }
      }
    };
    push_rows(sys_.C(), 0, output_);
    push_rows(lqr_.F, 1, input_);
    push_rows(Eigen::MatrixXd::Identity(n, n), 2, state_);
    const Eigen::Index rows = static_cast<Eigen::Index>(G.size());
    Eigen::MatrixXd Gm(rows, n);
    for (Eigen::Index r = 0; r < rows; ++r) Gm.row(r) = G[size_t(r)];
    const int jmax = options_.max_terminal_index;
    // Limit right side ginf <= g_j for all j: tightened by the RKKM outer approximation F of
    // R_inf (F contains every R_{N+j}), so the tail test against ginf is sufficient.
    Eigen::VectorXd ginf(rows);
    Eigen::VectorXd hF = Eigen::VectorXd::Zero(rows);
    if (options_.restriction) {
      const RinfApproximation F = approximate_minimal_rpi(lqr_.Phi, sys_.D(), reach_.W(), {1e-9});
      for (Eigen::Index r = 0; r < rows; ++r) hF(r) = F.set.support(Gm.row(r).transpose());
    }
    for (Eigen::Index r = 0; r < rows; ++r) {
      const auto [kind, idx] = which[size_t(r)];
      const Bounds& src = kind == 0 ? output_ : kind == 1 ? input_ : state_;
      const double shift = kind == 0 ? ys(idx) : kind == 1 ? target_.input(idx) : target_.state(idx);
      ginf(r) = (sign[size_t(r)] > 0 ? src.upper(idx) - shift : -(src.lower(idx) - shift)) - hF(r);
      if (!(ginf(r) > 0)) {
        std::ostringstream os;
        os << "RestrictedConstraintMpc: the terminal tail needs the target strictly inside the constraints "
              "restricted by R_inf; row " << r << " (" << (kind == 0 ? "output " : kind == 1 ? "input " : "state ")
           << idx << (sign[size_t(r)] > 0 ? " upper" : " lower") << ") has margin " << ginf(r)
           << " (use a target or switch terminal off)";
        throw DegenerateSetError(os.str());
      }
    }
    // G Phi^j for j = 0..jmax+1, shared by the searches below and the final rows.
    std::vector<Eigen::MatrixXd> GPhi{Gm};
    for (int j = 1; j <= jmax + 1; ++j) GPhi.push_back(GPhi.back() * lqr_.Phi);
    // Gilbert-Tan for the constant right side ginf: smallest t' with O'_{t'} = O'_{t'+1}.
    auto stacked = [&](int t, const Eigen::VectorXd* rhs_const, Eigen::MatrixXd* A, Eigen::VectorXd* b) {
      A->resize((t + 1) * rows, n);
      b->resize((t + 1) * rows);
      for (int j = 0; j <= t; ++j) {
        A->middleRows(j * rows, rows) = GPhi[size_t(j)];
        for (Eigen::Index r = 0; r < rows; ++r) {
          const auto [kind, idx] = which[size_t(r)];
          (*b)(j * rows + r) = rhs_const ? (*rhs_const)(r) : limit(kind, idx, sign[size_t(r)], j);
        }
      }
    };
    auto implied = [&](const Eigen::MatrixXd& A, const Eigen::VectorXd& b, int j) {
      for (Eigen::Index r = 0; r < rows; ++r) {
        const LpResult lp = maximize_linear(A, b, GPhi[size_t(j)].row(r).transpose());
        if (lp.status != LpStatus::kOptimal || lp.value > ginf(r) + 1e-12 * std::max(1.0, ginf(r))) return false;
      }
      return true;
    };
    int tconst = -1;
    for (int t = 0; t <= jmax; ++t) {
      Eigen::MatrixXd A;
      Eigen::VectorXd b;
      stacked(t, &ginf, &A, &b);
      if (implied(A, b, t + 1)) {
        tconst = t;
        break;
      }
    }
    if (tconst < 0) {
      throw DegenerateSetError("RestrictedConstraintMpc: the constant-limit admissible set was not determined within max_terminal_index = " +
                               std::to_string(jmax));
    }
    // Smallest t such that O_t implies Phi^{t+1} x in O'_{tconst} (then every j > t holds:
    // g_j >= ginf), with O_t the tail rows j = 0..t at their own tightening R_{N+j}.
    terminal_index_ = -1;
    for (int t = 0; t + tconst + 1 <= jmax; ++t) {
      Eigen::MatrixXd A;
      Eigen::VectorXd b;
      stacked(t, nullptr, &A, &b);
      bool ok = true;
      for (int j = t + 1; j <= t + 1 + tconst && ok; ++j) ok = implied(A, b, j);
      if (ok) {
        terminal_index_ = t;
        break;
      }
    }
    if (terminal_index_ < 0) {
      throw DegenerateSetError("RestrictedConstraintMpc: terminal determination index not found within max_terminal_index = " +
                               std::to_string(jmax));
    }
    // x_N = T_N x0 + S_N c.
    const Eigen::MatrixXd SN = S_.bottomRows(n), TN = T_.bottomRows(n);
    for (int j = 0; j <= terminal_index_; ++j) {
      const Eigen::MatrixXd& GP = GPhi[size_t(j)];
      for (Eigen::Index r = 0; r < rows; ++r) {
        const auto [kind, idx] = which[size_t(r)];
        add_staged(GP.row(r) * SN, GP.row(r) * TN, -kInf, limit(kind, idx, sign[size_t(r)], j), N, GP.row(r), no_input);
      }
    }
  }
  const Eigen::Index rcount = static_cast<Eigen::Index>(arows.size());
  A_rows_.resize(rcount, N * m);
  X_rows_.resize(rcount, n);
  lo_.resize(rcount);
  hi_.resize(rcount);
  stage_state_rows_.resize(rcount, n);
  stage_input_rows_.resize(rcount, m);
  for (Eigen::Index r = 0; r < rcount; ++r) {
    A_rows_.row(r) = arows[size_t(r)];
    X_rows_.row(r) = xrows[size_t(r)];
    lo_(r) = los[size_t(r)];
    hi_(r) = his[size_t(r)];
    stage_state_rows_.row(r) = srows[size_t(r)];
    stage_input_rows_.row(r) = irows[size_t(r)];
  }
  stage_of_row_ = stages;
}

void RestrictedConstraintMpc::fill_bounds(const Eigen::VectorXd& x, Eigen::VectorXd* l, Eigen::VectorXd* u) const {
  const Eigen::VectorXd xi = x - target_.state;
  const Eigen::VectorXd shift = X_rows_ * xi;
  *l = lo_ - shift;
  *u = hi_ - shift;
}

QpProblem RestrictedConstraintMpc::qp_at(const Eigen::VectorXd& x) const {
  require_size("x", x, sys_.state_dim(), 1);
  QpProblem qp = qp_;
  fill_bounds(x, &qp.l, &qp.u);
  return qp;
}

const MpcSolution& RestrictedConstraintMpc::solve(const Eigen::VectorXd& x, bool warm) {
  require_size("x", x, sys_.state_dim(), 1);
  require_finite("x", x);
  xi_.noalias() = x - target_.state;
  MpcSolution& s = solution_;
  s.dense_fallback = false;
  const QpResult* rp = nullptr;
  if (options_.backend == MpcBackend::kStage) {
    rp = &stage_->solve(xi_, lo_, hi_);
    if (rp->status != QpStatus::kOptimal && rp->status != QpStatus::kInfeasible) {
      s.dense_fallback = true;
      rp = nullptr;
      warm = false;
    }
  }
  if (!rp) {
    shift_.noalias() = X_rows_ * xi_;
    qp_.l.noalias() = lo_ - shift_;
    qp_.u.noalias() = hi_ - shift_;
    solver_.update_vectors(qp_.f, qp_.e, qp_.l, qp_.u);
    rp = warm ? &solver_.solve(warm_) : &solver_.solve();
  }
  const QpResult& r = *rp;
  s.qp = r;
  s.message.clear();
  s.current_margin = std::numeric_limits<double>::infinity();
  y_.noalias() = sys_.C() * x;
  for (Eigen::Index i = 0; i < output_.size(); ++i)
    s.current_margin = std::min({s.current_margin, y_(i) - output_.lower(i), output_.upper(i) - y_(i)});
  for (Eigen::Index i = 0; i < state_.size(); ++i)
    s.current_margin = std::min({s.current_margin, x(i) - state_.lower(i), state_.upper(i) - x(i)});
  if (r.status == QpStatus::kOptimal) {
    s.status = MpcStatus::kOptimal;
    s.c = r.x;
    warm_ = r.active_set;  // the next QP starts from this working set
  } else {
    s.status = r.status == QpStatus::kMaxIterations ? MpcStatus::kMaxIterations : MpcStatus::kInfeasible;
    s.c.setZero();
    // Name the row the solver could not satisfy: the most violated at its last iterate.
    shift_.noalias() = X_rows_ * xi_;
    qp_.l.noalias() = lo_ - shift_;
    qp_.u.noalias() = hi_ - shift_;
    Eigen::Index worst = -1;
    double v = 0.0;
    for (Eigen::Index i = 0; i < A_rows_.rows(); ++i) {
      const double ax = A_rows_.row(i).dot(r.x);
      const double viol = std::max(qp_.l(i) - ax, ax - qp_.u(i));
      if (viol > v) {
        v = viol;
        worst = i;
      }
    }
    std::ostringstream os;
    os << "QP " << tubempc::to_string(r.status);
    if (worst >= 0) os << ": constraint row " << worst << " violated by " << v;
    s.message = os.str();
    warm_.clear();
  }
  const Eigen::Index m = sys_.input_dim();
  s.input.noalias() = lqr_.F * xi_;
  s.input += target_.input + s.c.head(m);
  return s;
}

}  // namespace tubempc
