// Support polygons of a plane plan (DESIGN §3.1) and the decoupled per-axis ZMP boxes inside
// them. True polygon: in single support the sole rectangle turned by the foot's yaw; in double
// support the convex hull of both soles. Per-axis box (what the per-axis MPC constrains):
//  - single support: the largest-area axis-aligned box centred on the foot inside its rotated
//    sole (closed form below);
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
// Largest-area axis-aligned box centred on the contact inside its rotated sole.
AxisBox inscribed_axis_box(const Contact& c, const Sole& s);

// The true polygon and the per-axis box at time t (t past the end holds the last phase).
ConvexPolygon support_polygon_at(const PlanePlan& plan, double t);
AxisBox zmp_box_at(const PlanePlan& plan, double t);

}  // namespace tubempc
