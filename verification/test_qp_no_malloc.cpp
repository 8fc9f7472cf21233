// The solver's sources are compiled into this test with EIGEN_RUNTIME_NO_MALLOC, so any heap
// allocation by Eigen inside solve() or update_vectors() aborts the test.
#include <gtest/gtest.h>

#include "tubempc/qp/dense_qp_solver.hpp"
#include "tubempc/qp/random_qp.hpp"

using namespace tubempc;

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
