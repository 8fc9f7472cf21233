// A filmstrip of a robot walk (robot/humanoid_gait.hpp): every frame's links as line segments
// from the body frames, in a side view (x, z) and a top view (x, y) with the soles (loaded ones
// drawn solid), each frame's true support polygon (the convex hull of the loaded soles, what the
// ZMP is judged against), the plan's contacts (when the plan is given), the CoM's ground
// projection and the measured ZMP. Written as CSV plus a gnuplot
// script, drawn to SVG and PDF through ReportBuilder::plot (no OpenGL).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "tubempc/io/report_builder.hpp"
#include "tubempc/robot/humanoid_gait.hpp"

namespace tubempc {

// A push drawn as an arrow at the CoM of the frame nearest its start.
struct FilmstripPush {
  double t = 0.0;
  Eigen::Vector2d direction = Eigen::Vector2d::UnitX();
};

// Writes `name`_links.csv, `name`_soles.csv, `name`_support.csv, `name`_points.csv (and
// `name`_plan.csv with a plan) and the figures `name`_side, `name`_top.
void write_robot_filmstrip(ReportBuilder& rb, const std::string& name, const std::vector<HumanoidFrame>& frames,
                           const Eigen::Vector2d& sole_half_size, const std::string& title, const FilmstripPush* push = nullptr,
                           const PlanePlan* plan = nullptr);

}  // namespace tubempc
