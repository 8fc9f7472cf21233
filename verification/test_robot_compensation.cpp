// The compensated formulations on the robot (issue 32 item 3; DESIGN §9 "A decaying disturbance
// model"): JVRC-1's committed stabilised scenario (datasets/scenarios/jvrc1_stabilised.yaml) models
// the disturbance as decaying with tau_d = 0.5 s. On the long forward plans the held model
// (tau_d infinite) reads the whole-body controller's tracking lag as a disturbance and holds it
// over the 2 s horizon; the estimate and the compensation then form a loop that grows until the
// robot falls (with the 0.1 s estimate of the loop before stop 55, in the stand after the last
// landing; with the committed 0.028 s one, in the walk: forward_25cm_steps diverges at 6.11 s
// after 4 of its 6 landings, its estimate grown to 16 where the decaying model's stays below 0.62). Checked on the robot itself: the fall verdict, the
// feet against the plan, the logged estimate in the stand.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "robot_scenarios.hpp"
#include "tubempc/experiment/gait_experiment.hpp"
#include "tubempc/gait/balance.hpp"
#include "tubempc/io/gait_scenario.hpp"
#include "tubempc/plant/plant_kind.hpp"

using namespace tubempc;
using verify::walk_of;

namespace {

// The largest |d^| of either axis over the samples from `from` s on.
double largest_estimate_after(const GaitRunResult& r, double from, double delta) {
  double m = 0.0;
  for (size_t k = 0; k < r.log.size(); ++k)
    if (double(k) * delta >= from)
      for (int a = 0; a < 2; ++a) m = std::max(m, std::abs(r.log[k].disturbance_estimate[a]));
  return m;
}

}  // namespace

TEST(RobotCompensation, TheDecayingModelWalksTheForwardPlanWhereTheHeldOneGrowsUntilItFalls) {
  GaitScenario s = verify::on_hrp4_plan(verify::committed_scenario("jvrc1_stabilised.yaml", "compensated-mpc"), "forward_25cm_steps");
  ASSERT_EQ(s.observer.decay_time, 0.5) << "the committed scenario's observer";
  GaitExperiment g = build_gait_experiment(s);
  const GaitRunResult decaying = g.run();
  ASSERT_TRUE(decaying.summary.judged_by_fall);
  EXPECT_TRUE(is_balanced(decaying.summary)) << balance_failure(decaying.summary);
  const PlantLandings landed = g.last_run->landings();
  EXPECT_EQ(landed.landed, landed.planned);
  verify::expect_feet_within(g, 0.01, 2.0);
  // The stand: the plan's last phase (2 s of double support), in which the estimate dies out.
  const double stand = double(decaying.log.size()) * s.delta - 2.0;
  EXPECT_LT(largest_estimate_after(decaying, stand + 1.0, s.delta), 0.05);

  s.observer.decay_time = INFINITY;  // held over the horizon
  GaitExperiment h = build_gait_experiment(s);
  const GaitRunResult held = h.run();
  EXPECT_FALSE(is_balanced(held.summary)) << "the held model walked forward_25cm_steps: no case for the decay";
  const PlantLandings held_landed = h.last_run->landings();
  std::printf("held: %s; landed %d of %d; largest estimate %.3f (decaying: %.3f)\n", balance_failure(held.summary).c_str(),
              held_landed.landed, held_landed.planned, largest_estimate_after(held, 0.0, s.delta),
              largest_estimate_after(decaying, 0.0, s.delta));
  // The estimate grows without bound under the held model; under the decaying one it stays small.
  EXPECT_GT(largest_estimate_after(held, 0.0, s.delta), 2.0) << balance_failure(held.summary);
  EXPECT_LT(largest_estimate_after(decaying, 0.0, s.delta), 1.0);
}
