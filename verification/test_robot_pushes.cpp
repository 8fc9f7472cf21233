// Push margins on the multibody humanoid (report/robot_pushes.hpp).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>

#include "tubempc/io/gait_scenario.hpp"
#include "tubempc/report/robot_pushes.hpp"

using namespace tubempc;

namespace {

GaitScenario jvrc1_scenario(const std::string& formulation) {
  GaitScenario s = load_gait_scenario(std::string(TUBEMPC_SOURCE_DIR) + "/datasets/scenarios/jvrc1_straight_10.yaml");
  s.formulation = formulation;
  return s;
}

}  // namespace

TEST(RobotPushes, Explore) {
  for (std::string f : {"lqr-tube", "nominal-mpc", "tracking-is-mpc", "restricted-tracking-is-mpc"}) {
    GaitScenario s = jvrc1_scenario(f);
    RobotPushOptions o;
    for (std::string d : {"forward", "left"})
      for (std::string p : {"mid-single-support", "start-double-support"}) {
        auto t0 = std::chrono::steady_clock::now();
        RobotPushCell c = robot_push_cell(s, d, p, o);
        double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::printf("%s %s %s t=%.2f: walks %d margin %.3f grid %.3f fail %.3f runs %d | lip %.3f (unb %d) runs %d  %.1fs  %s\n",
                    f.c_str(), d.c_str(), p.c_str(), c.push_time, c.walks_unpushed, c.margin, c.grid_failure, c.failing_impulse,
                    c.runs, c.lip_margin, c.lip_unbounded, c.lip_runs, sec, c.first_failure.substr(0, 150).c_str());
        std::fflush(stdout);
      }
  }
}
