#include "tubempc/gait/support_polygon.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tubempc {

namespace {
double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}
double segment_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d d = b - a;
  const double len2 = d.squaredNorm();
  const double s = len2 > 0 ? std::clamp((p - a).dot(d) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + s * d)).norm();
}
}  // namespace

double ConvexPolygon::signed_distance(const Eigen::Vector2d& p) const {
  const size_t n = vertices.size();
  bool inside = n >= 3;
  double boundary = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d& a = vertices[i];
    const Eigen::Vector2d& b = vertices[(i + 1) % n];
    if (cross(a, b, p) < 0) inside = false;  // right of a counter-clockwise edge: outside
    boundary = std::min(boundary, segment_distance(p, a, b));
  }
  return inside ? boundary : -boundary;
}

void sole_corners(const Contact& c, const Sole& s, Eigen::Vector2d corners[4]) {
  const double cs = std::cos(c.yaw), sn = std::sin(c.yaw);
  int i = 0;
  for (const auto& [u, v] : {std::pair{1.0, -1.0}, std::pair{1.0, 1.0}, std::pair{-1.0, 1.0}, std::pair{-1.0, -1.0}}) {
    const double lx = u * s.half_length, ly = v * s.half_width;
    corners[i++] = Eigen::Vector2d(c.x + cs * lx - sn * ly, c.y + sn * lx + cs * ly);
  }
}

ConvexPolygon sole_polygon(const Contact& c, const Sole& s) {
  ConvexPolygon poly;
  poly.vertices.resize(4);
  sole_corners(c, s, poly.vertices.data());
  return poly;
}

ConvexPolygon convex_hull(std::vector<Eigen::Vector2d> pts) {
  ConvexPolygon out;
  convex_hull_into(&pts, &out);
  return out;
}

void convex_hull_into(std::vector<Eigen::Vector2d>* points, ConvexPolygon* out) {
  std::vector<Eigen::Vector2d>& pts = *points;
  std::sort(pts.begin(), pts.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  std::vector<Eigen::Vector2d>& h = out->vertices;
  h.resize(2 * pts.size());
  size_t k = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  for (size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 2], h[k - 1], pts[i]) <= 0) --k;
    h[k++] = pts[i];
  }
  h.resize(k > 1 ? k - 1 : k);
}

// Corners (+-hx, +-hy) inside the rectangle of half-sizes (a, b) turned by yaw iff
// hx |c| + hy |s| <= a and hx |s| + hy |c| <= b. The largest hx hy^k (log-concave, so one
// maximiser) lies where a row's own maximum (on p hx + q hy = r: hx = r / ((k + 1) p),
// hy = k r / ((k + 1) q)) is feasible, or at the rows' intersection.
AxisBox inscribed_axis_box(const Contact& c, const Sole& s, double y_weight) {
  const double C = std::abs(std::cos(c.yaw)), S = std::abs(std::sin(c.yaw)), a = s.half_length, b = s.half_width, k = y_weight;
  auto feasible = [&](double hx, double hy) { return hx >= 0 && hy >= 0 && hx * C + hy * S <= a * (1 + 1e-12) && hx * S + hy * C <= b * (1 + 1e-12); };
  std::vector<std::pair<double, double>> candidates;
  const double det = C * C - S * S;
  if (std::abs(det) > 1e-12) candidates.push_back({(a * C - b * S) / det, (b * C - a * S) / det});
  if (C > 0 && S > 0) {
    candidates.push_back({a / ((k + 1) * C), k * a / ((k + 1) * S)});
    candidates.push_back({b / ((k + 1) * S), k * b / ((k + 1) * C)});
  }
  // Degenerate directions: an axis-aligned sole, or a sole at 45 degrees.
  if (S == 0) candidates.push_back({a / C, b / C});
  if (C == 0) candidates.push_back({b / S, a / S});
  const double m = std::min(a, b) / (C + S);
  candidates.push_back({m, m});
  AxisBox box;
  box.center = Eigen::Vector2d(c.x, c.y);
  double best = -1;
  for (const auto& [hx, hy] : candidates) {
    if (feasible(hx, hy) && hx * std::pow(hy, k) > best) {
      best = hx * std::pow(hy, k);
      box.half = Eigen::Vector2d(hx, hy);
    }
  }
  return box;
}

namespace {
// The phase at time t and how far into it (0..1); past the end, the end of the last phase.
std::pair<PlanePhase, double> phase_at(const PlanePlan& plan, double t) {
  const std::vector<PlanePhase> phases = plan.phases();
  for (const PlanePhase& p : phases) {
    if (t < p.t_start + p.duration) return {p, std::clamp((t - p.t_start) / p.duration, 0.0, 1.0)};
  }
  return {phases.back(), 1.0};
}
}  // namespace

ConvexPolygon support_polygon_at(const PlanePlan& plan, double t) {
  const auto [p, s] = phase_at(plan, t);
  const ConvexPolygon a = sole_polygon(plan.contacts[size_t(p.support_first)], plan.sole);
  if (p.kind == PlanePhase::Kind::kSingleSupport) return a;
  std::vector<Eigen::Vector2d> pts = a.vertices;
  const ConvexPolygon b = sole_polygon(plan.contacts[size_t(p.support_second)], plan.sole);
  pts.insert(pts.end(), b.vertices.begin(), b.vertices.end());
  return convex_hull(pts);
}

AxisBox zmp_box_at(const PlanePlan& plan, double t, double y_weight) {
  const auto [p, s] = phase_at(plan, t);
  const AxisBox first = inscribed_axis_box(plan.contacts[size_t(p.support_first)], plan.sole, y_weight);
  if (p.kind == PlanePhase::Kind::kSingleSupport) return first;
  // Every double support, the initial and the final one too, moves the box from its first
  // contact to its second (the final one thus ends on the last contact's box).
  const AxisBox second = inscribed_axis_box(plan.contacts[size_t(p.support_second)], plan.sole, y_weight);
  AxisBox box;
  box.center = (1 - s) * first.center + s * second.center;
  box.half = (1 - s) * first.half + s * second.half;
  return box;
}

}  // namespace tubempc
