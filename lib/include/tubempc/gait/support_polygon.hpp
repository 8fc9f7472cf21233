// Support polygons of a plane plan (DESIGN §3.1) and the decoupled per-axis ZMP boxes inside
// them. True polygon: in single support the sole rectangle turned by the foot's yaw; in double
// support the convex hull of both soles. Per-axis box (what the per-axis MPC constrains):
//  - single support: the axis-aligned box centred on the foot inside its rotated sole whose
//    half-sizes maximise hx hy^k (closed form below): k = 1, the default, the largest area; k > 1
//    widens the lateral (y) side at the expense of the sagittal one. On a sole turned by a
//    multiple of 90 degrees every k gives the sole itself, and the box varies continuously with
//    the yaw (a box maximising min(hx, hy) would not: at any yaw off the axes it is a square);
//  - double support: the box moving linearly from the previous support's box to the next one's
//    (centre and half-sizes interpolated). Both end boxes lie in the hull, which is convex, and
//    (1 - s) B1 (+) s B2 lies in it too, so every interpolated box is inside the true polygon.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "tubempc/gait/plane_plan.hpp"

namespace tubempc {

// A convex polygon, vertices counter-clockwise.
struct ConvexPolygon {
  std::vector<Eigen::Vector2d> vertices;
  // > 0 inside: the distance to the boundary; < 0 outside: minus the distance to the polygon.
  double signed_distance(const Eigen::Vector2d& p) const;
};

// The sole rectangle of a contact, counter-clockwise.
ConvexPolygon sole_polygon(const Contact& c, const Sole& s);
// Convex hull of points (Andrew's monotone chain), counter-clockwise, collinear points dropped.
ConvexPolygon convex_hull(std::vector<Eigen::Vector2d> points);
// The same into caller storage, for loops that must not allocate: a sole's four corners
// (counter-clockwise), and the hull of *points (sorted in place) into *out, which allocates only
// while out's capacity is below 2 |points|.
void sole_corners(const Contact& c, const Sole& s, Eigen::Vector2d corners[4]);
void convex_hull_into(std::vector<Eigen::Vector2d>* points, ConvexPolygon* out);

struct AxisBox {
  Eigen::Vector2d center = Eigen::Vector2d::Zero(), half = Eigen::Vector2d::Zero();
};
// The axis-aligned box centred on the contact inside its rotated sole maximising hx hy^y_weight
// (y_weight > 0; 1: the largest area; scenario key sampling.zmp_box_y_weight, at most
// kMaxZmpBoxYWeight there and from Python).
inline constexpr double kMaxZmpBoxYWeight = 100.0;
AxisBox inscribed_axis_box(const Contact& c, const Sole& s, double y_weight = 1.0);

// The true polygon and the per-axis box at time t (t past the end holds the last phase).
ConvexPolygon support_polygon_at(const PlanePlan& plan, double t);
AxisBox zmp_box_at(const PlanePlan& plan, double t, double y_weight = 1.0);

}  // namespace tubempc
