// The solver's sources are compiled into this test with EIGEN_RUNTIME_NO_MALLOC, so any heap
// allocation by Eigen inside solve() or update_vectors() aborts the test.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "tubempc/qp/dense_qp_solver.hpp"
#include "tubempc/qp/random_qp.hpp"
#include "tubempc/qp/tridiagonal_qp.hpp"

using namespace tubempc;

// Every heap allocation of the program, counted (EIGEN_RUNTIME_NO_MALLOC sees only Eigen's; a
// std::vector's growth goes through operator new). Not under AddressSanitizer, whose runtime
// replaces operator new itself (a replacement here mixes its new with our free): the count is then
// skipped and Eigen's guard alone checks.
#if defined(__SANITIZE_ADDRESS__)
#define TUBEMPC_COUNT_ALLOCATIONS 0
#else
#define TUBEMPC_COUNT_ALLOCATIONS 1
#endif
namespace {
std::atomic<long> heap_allocations{0};
}  // namespace
#if TUBEMPC_COUNT_ALLOCATIONS
void* operator new(std::size_t n) {
  heap_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
#endif

TEST(QpNoMalloc, SolveDoesNotAllocateAfterSetup) {
  for (std::uint32_t seed = 1; seed <= 40; ++seed) {
    RandomQpOptions opt;
    opt.min_variables = 5;
    opt.max_variables = 30;
    const RandomQp inst = random_qp(seed, opt);
    DenseQpSolver solver;
    solver.setup(inst.problem);
    const Eigen::VectorXd f = inst.problem.f * 0.5, e = inst.problem.e, l = inst.problem.l, u = inst.problem.u;
    std::vector<ActiveConstraint> warm;
    warm.reserve(64);
    Eigen::internal::set_is_malloc_allowed(false);
    const QpStatus cold = solver.solve().status;
    warm = solver.result().active_set;  // std::vector: not an Eigen allocation; capacity reserved
    const QpStatus hot = solver.solve(warm).status;
    solver.update_vectors(f, e, l, u);
    const QpStatus shifted = solver.solve(warm).status;
    Eigen::internal::set_is_malloc_allowed(true);
    EXPECT_NE(cold, QpStatus::kNotRun);
    EXPECT_EQ(cold, hot);
    EXPECT_NE(shifted, QpStatus::kNotRun);
  }
}

TEST(QpNoMalloc, TheGuardIsArmed) {
  // Proves that the check can fail: an Eigen allocation while disallowed asserts.
  EXPECT_DEATH(
      {
        Eigen::internal::set_is_malloc_allowed(false);
        Eigen::VectorXd v(1000);
        v.setZero();
      },
      "");
}

#include "tubempc/gait/footstep_plan.hpp"
#include "tubempc/lqr/dare.hpp"
#include "tubempc/model/examples.hpp"
#include "tubempc/model/lti_system.hpp"
#include "tubempc/mpc/is_mpc.hpp"
#include "tubempc/mpc/examples.hpp"
#include "tubempc/mpc/restricted_mpc.hpp"

TEST(MpcNoMalloc, RestrictedMpcStepDoesNotAllocate) {
  RestrictedConstraintMpc mpc = examples::section23_mpc(20);
  const Eigen::MatrixXd &A = mpc.system().A(), &B = mpc.system().B();
  Eigen::VectorXd x = Eigen::Vector2d(1.0, -0.5), next(2);
  const Eigen::VectorXd w = Eigen::Vector2d(-0.2, 0.2);
  int optimal = 0;
  for (int k = 0; k < 100; ++k) {
    Eigen::internal::set_is_malloc_allowed(false);
    const MpcSolution& s = mpc.solve(x);
    next.noalias() = A * x;
    next.noalias() += B * s.input;
    next += w;
    Eigen::internal::set_is_malloc_allowed(true);
    optimal += s.status == MpcStatus::kOptimal;
    x = next;
  }
  EXPECT_EQ(optimal, 100);
}

namespace {
// IsMpcController on straight_walk (N = 100, delta = 0.01, the tracking cost) on the exact LIP,
// every step under the allocation guard; kick: added to the CoM velocity every 50 samples (from
// sample 25). Returns the steps that were OPTIMAL and those answered by the nearest bounded plan.
struct GuardedIsMpcWalk {
  int steps = 0, optimal = 0, nearest = 0;
};
GuardedIsMpcWalk guarded_is_mpc_walk(IsMpcInfeasibleRule rule, double kick) {
  const FootstepPlan plan = straight_walk();
  const double delta = 0.01;
  const Eigen::Index K = static_cast<Eigen::Index>(std::ceil(plan.duration() / delta)) + 1;
  IsMpcOptions o;
  o.omega = lip_omega(9.81, 0.8);
  o.delta = delta;
  o.horizon = 100;
  o.zmp_tracking_weight = 100.0;
  o.on_infeasible = rule;
  const IsMpcQp qp(o, sample_zmp_bounds(plan, delta, K));
  const LtiSystem lip = lip_discrete_closed_form(o.omega, delta, Eigen::Vector3d::Zero());
  IsMpcController controller(qp);
  Eigen::Vector3d x = Eigen::Vector3d::Zero(), next;
  GuardedIsMpcWalk walk;
  for (Eigen::Index k = 0; k + 1 < K; ++k) {
    if (k % 50 == 25) x(1) += kick;
    Eigen::internal::set_is_malloc_allowed(false);
    const IsMpcController::Step s = controller.step(x, k);
    next.noalias() = lip.A() * x;
    next += lip.B() * s.input;
    Eigen::internal::set_is_malloc_allowed(true);
    ++walk.steps;
    walk.optimal += s.status == QpStatus::kOptimal;
    walk.nearest += s.nearest_bounded;
    x = next;
  }
  return walk;
}
}  // namespace

TEST(MpcNoMalloc, IsMpcControllerStepDoesNotAllocate) {
  const GuardedIsMpcWalk walk = guarded_is_mpc_walk(IsMpcInfeasibleRule::kPreviousPlan, 0.0);
  EXPECT_EQ(walk.optimal, walk.steps);
}

// The nearest bounded plan of an infeasible step (is_mpc.on_infeasible: nearest-bounded) does not
// allocate either: a CoM kicked by 0.5 m/s every 50 samples leaves the feasible set.
TEST(MpcNoMalloc, IsMpcNearestBoundedStepDoesNotAllocate) {
  const GuardedIsMpcWalk walk = guarded_is_mpc_walk(IsMpcInfeasibleRule::kNearestBounded, 0.5);
  EXPECT_GT(walk.nearest, 0);
}

#include "tubempc/gait/lqr_tube_gait.hpp"
#include "tubempc/gait/gait_loop.hpp"

TEST(MpcNoMalloc, LqrTubeGaitStepDoesNotAllocate) {
  // The two-axis gait controller's step on straight_10 (N = 100, delta = 0.01), with velocity
  // kicks so that ZMP rows enter and leave the working set; both backends of Section 2.3 too.
  const PlanePlan plan = standard_plans()[0];
  const SampledPlan sp = sample_plan(plan, 0.01, 100);
  const double omega = lip_omega(9.81, plan.com_height);
  const Eigen::Vector3d D(0, 0.01, 0);
  LqrTubeOptions o;
  o.horizon = 100;
  LqrTubeAxis ax(sp, 0, omega, {D, -0.12, 0.12}, o), ay(sp, 1, omega, {D, -0.12, 0.12}, o);
  const Eigen::Matrix3d A = ax.model().A();
  const Eigen::Vector3d B = ax.model().B();
  Eigen::Vector3d x[2] = {ax.reference_states().row(0).transpose(), ay.reference_states().row(0).transpose()};
  LqrTubeAxis* axes[2] = {&ax, &ay};
  int active = 0;
  for (int k = 0; k < sp.samples; ++k) {
    for (int a = 0; a < 2; ++a) {
      Eigen::internal::set_is_malloc_allowed(false);
      const AxisStepResult& r = axes[a]->step(k, x[a]);
      const double u = r.input;
      Eigen::internal::set_is_malloc_allowed(true);
      ASSERT_EQ(r.status, QpStatus::kOptimal) << k << " axis " << a << ": " << axes[a]->last_qp().message;
      active += r.active > 0;
      x[a] = A * x[a] + B * u + D * (k % 2 ? 0.12 : -0.12);
      if (k % 50 == 25) x[a](1) += (k % 100 == 25 ? 0.13 : -0.13);
    }
  }
  EXPECT_GT(active, 20);
  RestrictedMpcOptions d = examples::section23_mpc(20).options();
  d.backend = MpcBackend::kCondensedDense;
  RestrictedConstraintMpc dense(examples::section23_system(), examples::section23_mpc(20).lqr(),
                                {Eigen::VectorXd::Constant(1, 0.05), Eigen::VectorXd::Constant(1, 2.0)},
                                {Eigen::VectorXd::Constant(1, -1.0), Eigen::VectorXd::Constant(1, 1.0)}, Bounds{},
                                Box::symmetric(2, 0.2), d);
  Eigen::VectorXd xs = Eigen::Vector2d(1.0, -0.5);
  for (int k = 0; k < 50; ++k) {
    Eigen::internal::set_is_malloc_allowed(false);
    const MpcSolution& s = dense.solve(xs);
    Eigen::internal::set_is_malloc_allowed(true);
    ASSERT_EQ(s.status, MpcStatus::kOptimal);
    xs = dense.system().A() * xs + dense.system().B() * s.input + Eigen::Vector2d(-0.2, 0.2);
  }
}

#include "tubempc/gait/compensated_axis.hpp"

TEST(MpcNoMalloc, CompensatedStepDoesNotAllocate) {
  // The observer's update and the compensation around the LQR tube (DESIGN §9), under a constant
  // push that the observer takes: the whole step, observer included, without an allocation.
  const PlanePlan plan = standard_plans()[0];
  const SampledPlan sp = sample_plan(plan, 0.01, 100);
  const double omega = lip_omega(9.81, plan.com_height);
  const Eigen::Vector3d D(0, 0.01, 0);
  LqrTubeOptions o;
  o.horizon = 100;
  auto inner = std::make_unique<LqrTubeAxis>(sp, 0, omega, AxisDisturbance{D, -0.05, 0.05}, o);
  const Eigen::Matrix3d A = inner->model().A();
  const Eigen::Vector3d B = inner->model().B();
  Eigen::Vector3d x = inner->reference_states().row(0).transpose();
  CompensatedAxis c(std::move(inner), A, B, D, 0.01, ObserverOptions{});
  for (int k = 0; k < sp.samples; ++k) {
    Eigen::internal::set_is_malloc_allowed(false);
    const double u = c.step(k, x).input;
    Eigen::internal::set_is_malloc_allowed(true);
    x = A * x + B * u + D * 0.3;
  }
  EXPECT_NEAR(c.estimate(), 0.3, 1e-6);
}

// tridiagonal_qp.hpp's reserve(n): solve() does not allocate at size n, and at any other size
// up to n once a problem of that size has been solved (the result's vectors take the problem's
// size). Reserved once for 60: the first solves at 60 allocate nothing; at 7, 20 and 33 the first
// solve may resize the result, and every later solve (cold and warm, box rows active on both
// sides, with and without the equality row) allocates nothing, Eigen's or any other. The counter
// is live: a problem above the reservation allocates.
TEST(QpNoMalloc, TheTridiagonalSolverDoesNotAllocateAfterReserve) {
  auto problem = [](int n, bool equality) {
    TridiagonalQp qp;
    qp.diagonal = Eigen::VectorXd::LinSpaced(n, 2.0, 3.0);
    qp.off_diagonal = Eigen::VectorXd::Constant(n - 1, -0.6);
    qp.f = Eigen::VectorXd::LinSpaced(n, -4.0, 4.0);
    qp.lower = Eigen::VectorXd::Constant(n, -0.5);
    qp.upper = Eigen::VectorXd::Constant(n, 0.8);
    qp.has_equality = equality;
    if (equality) {
      qp.equality_row = Eigen::VectorXd::Ones(n);
      qp.equality_rhs = 0.1 * n;
    }
    return qp;
  };
  TridiagonalQpSolver solver;
  solver.reserve(60);
  std::vector<signed char> warm;
  warm.reserve(64);
  int optimal = 0, solves = 0;
  auto counted = [&](const TridiagonalQp& qp) {
    const long before = heap_allocations.load();
    Eigen::internal::set_is_malloc_allowed(false);
    const QpStatus cold = solver.solve(qp).status;
    warm.assign(solver.result().bound_state.begin(), solver.result().bound_state.end());
    const QpStatus hot = solver.solve(qp, warm).status;
    Eigen::internal::set_is_malloc_allowed(true);
    optimal += (cold == QpStatus::kOptimal) + (hot == QpStatus::kOptimal);
    solves += 2;
    return TUBEMPC_COUNT_ALLOCATIONS ? heap_allocations.load() - before : 0L;
  };
  for (bool equality : {false, true}) EXPECT_EQ(counted(problem(60, equality)), 0) << "at the reserved size";
  for (int n : {7, 20, 33}) {
    solver.solve(problem(n, false));  // the result takes the size n
    for (bool equality : {false, true}) EXPECT_EQ(counted(problem(n, equality)), 0) << "n " << n << " equality " << equality;
  }
  EXPECT_EQ(optimal, solves);
  const long before = heap_allocations.load();
  solver.solve(problem(90, true));
  if (TUBEMPC_COUNT_ALLOCATIONS) EXPECT_GT(heap_allocations.load() - before, 0) << "the counter saw no allocation where the solver must grow";
}
