// gait: footstep plans in the plane. The 29 HRP-4 files of the LIPM walking controller
// (datasets/plans/lwc-hrp4, copied from shared/external/lwc-plans) are read as they are -- the
// four template-only ones refused -- and their derived phases, durations and counts agree with
// this library's state machine; bad plans are refused with the contact index and the field; the
// standard plans validate, round-trip, and the committed files are the generators' output.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <set>

#include "tubempc/common/errors.hpp"
#include "tubempc/gait/lip_reference.hpp"
#include "tubempc/gait/support_polygon.hpp"
#include "tubempc/model/lti_system.hpp"
#include "tubempc/io/plan.hpp"

using namespace tubempc;
namespace fs = std::filesystem;

namespace {
const fs::path kPlans = fs::path(TUBEMPC_SOURCE_DIR) / "datasets" / "plans";

std::string error_of(const std::string& text) {
  try {
    parse_plan(text);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Hrp4Plans, AllAreReadAndTheirDerivedFieldsMatchTheStateMachine) {
  const std::set<std::string> templates{"custom_backward", "custom_forward", "custom_lateral", "external"};
  const std::set<std::string> stairs{"airbus_staircase_climb", "comanoid_airbus_staircase"};
  int read = 0, refused = 0;
  for (const auto& e : fs::directory_iterator(kPlans / "lwc-hrp4")) {
    const std::string name = e.path().stem().string();
    if (templates.count(name)) {
      try {
        load_plan(e.path());
        ADD_FAILURE() << name << " (template only) was accepted";
      } catch (const ScenarioError& err) {
        EXPECT_NE(std::string(err.what()).find("template_only"), std::string::npos) << err.what();
        ++refused;
      }
      continue;
    }
    PlanePlan p;
    ASSERT_NO_THROW(p = load_plan(e.path())) << name;  // num_steps, total_duration, phases, omega checked
    ++read;
    EXPECT_EQ(p.name, name);
    EXPECT_EQ(p.has_height_changes(), stairs.count(name) == 1) << name;
    EXPECT_DOUBLE_EQ(p.sole.half_length, 0.112);
    EXPECT_DOUBLE_EQ(p.sole.half_width, 0.065);
    // shared/external/README: the left foot lies 0.136-0.18 m left of the right one in its frame.
    // Measured here between consecutive contacts in the earlier foot's frame, only the lower
    // bound holds: the lateral plans reach 0.28 m, and the initial stance of curved_15cm_steps
    // is 0.199 m (in the right foot's frame). The lower bound is what rules out crossed feet.
    for (size_t i = 1; i < p.contacts.size(); ++i) {
      const Contact &a = p.contacts[i - 1], &b = p.contacts[i];
      const double lateral = -std::sin(a.yaw) * (b.x - a.x) + std::cos(a.yaw) * (b.y - a.y);
      const double left_of_right = a.foot == Foot::kRight ? lateral : -lateral;
      EXPECT_GE(left_of_right, 0.136 - 1e-9) << name << " contact " << i;
    }
  }
  EXPECT_EQ(read, 25);
  EXPECT_EQ(refused, 4);
}

TEST(Hrp4Plans, TheLocalCopiesEqualTheSharedOnes) {
  const fs::path shared = fs::path(TUBEMPC_SOURCE_DIR) / ".." / "shared" / "external" / "lwc-plans";
  if (!fs::exists(shared)) GTEST_SKIP() << "no shared/ beside the clone";
  for (const auto& e : fs::directory_iterator(shared)) {
    EXPECT_EQ(read_file(e.path()), read_file(kPlans / "lwc-hrp4" / e.path().filename())) << e.path().filename();
  }
}

TEST(PlanePlans, BadPlansNameTheContactAndTheField) {
  const std::string base = read_file(kPlans / "straight_10.yaml");
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string s = base;
    const size_t p = s.find(from);
    EXPECT_NE(p, std::string::npos) << from;
    if (p != std::string::npos) s.replace(p, from.size(), to);
    return s;
  };
  struct Bad {
    std::string from, to, expect;
  };
  const std::vector<Bad> cases{
      {"single_support_duration: 0.7", "single_support_duration: 0", "timing.single_support_duration: must be finite and > 0"},
      {"double_support_duration: 0.1", "double_support_duration: -0.1", "timing.double_support_duration"},
      {"half_width: 0.065", "half_width: 0", "sole.half_width"},
      {"{index: 3, foot: left, x: 0.4, y: 0.09", "{index: 3, foot: left, x: .nan, y: 0.09", "footsteps[3].x"},
      {"{index: 3, foot: left, x: 0.4, y: 0.09", "{index: 3, foot: left, x: 1.5, y: 0.09", "footsteps[3].x: the left foot swings"},
      {"{index: 3, foot: left, x: 0.4, y: 0.09", "{index: 3, foot: left, x: 0.4, y: -0.2", "footsteps[3].y: the feet cross"},
      {"{index: 3, foot: left", "{index: 3, foot: right", "footsteps[3].foot: the feet must alternate"},
      {"{index: 3, foot: left", "{index: 4, foot: left", "footsteps[3].index"},
      {"total_duration: ", "total_duration: 1.0\nx_total_duration: ", "x_total_duration: unknown key"},
      {"num_steps: 10", "num_steps: 9", "num_steps: says 9"},
      {"name: straight_10", "name: straight_10\nname: again", "name: duplicate key"},
  };
  for (const Bad& b : cases) {
    const std::string err = error_of(replaced(b.from, b.to));
    EXPECT_NE(err.find(b.expect), std::string::npos) << b.to << " gave: '" << err << "'";
  }
  // Phases whose times do not follow the state machine (not increasing, wrong duration).
  std::string hrp4 = read_file(kPlans / "lwc-hrp4" / "forward_15cm_steps.yaml");
  const size_t p = hrp4.find("start: 1.3");
  ASSERT_NE(p, std::string::npos);
  hrp4.replace(p, 10, "start: 0.2");
  EXPECT_NE(error_of(hrp4).find("phases["), std::string::npos) << error_of(hrp4);
}

TEST(PlanePlans, StandardPlansRoundTripAndTheCommittedFilesAreTheirOutput) {
  for (const PlanePlan& p : standard_plans()) {
    const std::string text = plan_to_yaml(p);
    const PlanePlan back = parse_plan(text);
    ASSERT_EQ(back.contacts.size(), p.contacts.size());
    for (size_t i = 0; i < p.contacts.size(); ++i) {
      EXPECT_EQ(back.contacts[i].x, p.contacts[i].x);
      EXPECT_EQ(back.contacts[i].y, p.contacts[i].y);
      EXPECT_EQ(back.contacts[i].yaw, p.contacts[i].yaw);
      EXPECT_EQ(back.contacts[i].foot, p.contacts[i].foot);
    }
    EXPECT_EQ(back.duration(), p.duration());
    EXPECT_EQ(read_file(kPlans / (p.name + ".yaml")), text)
        << p.name << ": regenerate with `tubempc standard-plans -o datasets/plans`";
  }
  // Durations by hand: straight_10 = 0.6 + 10 * 0.7 + 9 * 0.1 + 0.6; the stop adds 2 - 0.1.
  EXPECT_NEAR(standard_plans()[0].duration(), 0.6 + 7.0 + 0.9 + 0.6, 1e-12);
  EXPECT_NEAR(standard_plans()[3].duration(), 0.6 + 7.0 + 0.9 + 0.6 + 1.9, 1e-12);
  EXPECT_THROW(stop_and_go_plan(4, 0.2, 4, 1.0), InvalidValueError);
}

namespace {
// Signed distance to a contact's sole by its local coordinates: an independent formula.
double sole_distance_by_local_coordinates(const Contact& c, const Sole& s, const Eigen::Vector2d& p) {
  const double cs = std::cos(c.yaw), sn = std::sin(c.yaw);
  const double lx = cs * (p.x() - c.x) + sn * (p.y() - c.y), ly = -sn * (p.x() - c.x) + cs * (p.y() - c.y);
  const double dx = std::abs(lx) - s.half_length, dy = std::abs(ly) - s.half_width;
  if (dx <= 0 && dy <= 0) return std::min(-dx, -dy);
  return -std::hypot(std::max(dx, 0.0), std::max(dy, 0.0));
}
}  // namespace

TEST(SupportPolygons, SignedDistanceMatchesLocalCoordinatesAndTheHullContainsBothSoles) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-1, 1);
  const Sole sole{0.112, 0.065};
  for (int trial = 0; trial < 200; ++trial) {
    const Contact c{Foot::kLeft, U(rng), U(rng), 0.0, 3.2 * U(rng), -1.0};
    const ConvexPolygon poly = sole_polygon(c, sole);
    for (int k = 0; k < 20; ++k) {
      const Eigen::Vector2d p(c.x + 0.2 * U(rng), c.y + 0.2 * U(rng));
      EXPECT_NEAR(poly.signed_distance(p), sole_distance_by_local_coordinates(c, sole, p), 1e-12);
    }
    const Contact d{Foot::kRight, c.x + 0.3 * U(rng), c.y + 0.3 * U(rng), 0.0, 3.2 * U(rng), -1.0};
    std::vector<Eigen::Vector2d> pts = poly.vertices;
    for (const auto& v : sole_polygon(d, sole).vertices) pts.push_back(v);
    const ConvexPolygon hull = convex_hull(pts);
    for (const auto& v : pts) EXPECT_GE(hull.signed_distance(v), -1e-12);
  }
}

// The brute-force search of the box tests: the largest objective(hx, hy) over hx = 0.2 i / 20000
// (i = 1..20000), hy the largest with the corners (+-hx, +-hy) inside the sole turned by yaw.
namespace {
template <class Objective>
double brute_force_best_box(const Sole& sole, double yaw, Objective objective) {
  const double C = std::abs(std::cos(yaw)), S = std::abs(std::sin(yaw));
  double best = 0;
  for (int i = 1; i <= 20000; ++i) {
    const double hx = 0.2 * i / 20000;
    double hy = INFINITY;
    if (S > 0) hy = std::min(hy, (sole.half_length - hx * C) / S);
    if (C > 0) hy = std::min(hy, (sole.half_width - hx * S) / C);
    if (S == 0 && hx > sole.half_length) hy = -1;
    if (C == 0 && hx > sole.half_width) hy = -1;
    if (hy > 0) best = std::max(best, objective(hx, hy));
  }
  return best;
}
}  // namespace

// The inscribed box against a brute-force search over hx (hy the largest feasible for it).
TEST(SupportPolygons, InscribedAxisBoxIsTheLargestByBruteForce) {
  const Sole sole{0.112, 0.065};
  for (double yaw = -3.2; yaw <= 3.2; yaw += 0.05) {
    const Contact c{Foot::kLeft, 0.3, -0.2, 0.0, yaw, -1.0};
    const AxisBox box = inscribed_axis_box(c, sole);
    const double best = brute_force_best_box(sole, yaw, [](double hx, double hy) { return hx * hy; });
    EXPECT_GE(box.half.prod(), best * (1 - 1e-3)) << "yaw " << yaw;
    for (double sx : {-1.0, 1.0})
      for (double sy : {-1.0, 1.0})
        EXPECT_GE(sole_polygon(c, sole).signed_distance(box.center + Eigen::Vector2d(sx * box.half.x(), sy * box.half.y())), -1e-12)
            << "yaw " << yaw;
  }
}

// The box maximising hx hy^k against a brute-force search over hx (hy the largest feasible for
// it), for k below, at and above 1 and soles longer than wide, square and wider than long; on a
// sole turned by a multiple of 90 degrees it is the sole itself for every k, and near one it is
// near the sole (the box is continuous in the yaw).
TEST(SupportPolygons, LateralWeightedBoxIsTheLargestWeightedProductByBruteForce) {
  for (const Sole& sole : {Sole{0.112, 0.065}, Sole{0.0995, 0.042}, Sole{0.05, 0.05}, Sole{0.03, 0.08}}) {
    for (const double k : {0.5, 1.0, 2.0, 4.0}) {
      for (double yaw = -3.2; yaw <= 3.2; yaw += 0.05) {
        const Contact c{Foot::kLeft, 0.3, -0.2, 0.0, yaw, -1.0};
        const AxisBox box = inscribed_axis_box(c, sole, k);
        const double best = brute_force_best_box(sole, yaw, [k](double hx, double hy) { return hx * std::pow(hy, k); });
        EXPECT_GE(box.half.x() * std::pow(box.half.y(), k), best * (1 - 1e-3)) << "yaw " << yaw << " k " << k;
        for (double sx : {-1.0, 1.0})
          for (double sy : {-1.0, 1.0})
            EXPECT_GE(sole_polygon(c, sole).signed_distance(box.center + Eigen::Vector2d(sx * box.half.x(), sy * box.half.y())), -1e-12)
                << "yaw " << yaw << " k " << k;
      }
      for (const double yaw : {0.0, M_PI, 1e-9, M_PI_2 - 1e-9}) {
        const AxisBox box = inscribed_axis_box(Contact{Foot::kLeft, 0.0, 0.0, 0.0, yaw, -1.0}, sole, k);
        const bool turned = std::abs(yaw - M_PI_2) < 0.1;
        EXPECT_NEAR(box.half.x(), turned ? sole.half_width : sole.half_length, 1e-8) << "yaw " << yaw << " k " << k;
        EXPECT_NEAR(box.half.y(), turned ? sole.half_length : sole.half_width, 1e-8) << "yaw " << yaw << " k " << k;
      }
    }
  }
}

// On every HRP-4 plan and standard plan, sampled at 10 ms, for the largest-area box and a box
// weighted to the lateral side (k = 3): the per-axis box is inside the true support polygon (its four corners), non-degenerate, and moves continuously.
TEST(SupportPolygons, PerAxisBoxesLieInsideTheTruePolygonOnEveryPlan) {
  std::vector<PlanePlan> plans = standard_plans();
  for (const auto& e : fs::directory_iterator(kPlans / "lwc-hrp4")) {
    try {
      plans.push_back(load_plan(e.path()));
    } catch (const ScenarioError&) {  // the four templates
    }
  }
  ASSERT_EQ(plans.size(), 29u);
  for (const double k : {1.0, 3.0}) {
    for (const PlanePlan& p : plans) {
      Eigen::Vector2d prev = zmp_box_at(p, 0.0, k).center;
      double worst = INFINITY;
      for (double t = 0.0; t <= p.duration() + 0.5; t += 0.01) {
        const AxisBox b = zmp_box_at(p, t, k);
        const ConvexPolygon poly = support_polygon_at(p, t);
        ASSERT_GT(b.half.minCoeff(), 0.01) << p.name << " t " << t;
        for (double sx : {-1.0, 1.0})
          for (double sy : {-1.0, 1.0})
            worst = std::min(worst, poly.signed_distance(b.center + Eigen::Vector2d(sx * b.half.x(), sy * b.half.y())));
        // Per 10 ms the box moves at most (step length) x 10 ms / (shortest DSP of 0.1 s).
        EXPECT_LE((b.center - prev).norm(), 0.8 * 0.01 / 0.1 + 1e-9) << p.name << " t " << t;
        prev = b.center;
      }
      EXPECT_GE(worst, -1e-12) << p.name << " k " << k;
    }
  }
}

// The walking reference: an exact trajectory of the discrete LIP (closed form of DESIGN §3)
// whose ZMP is the per-axis box centre, bounded over the whole plan, and whose x_u(0) equals the
// bounded-solution integral omega int_0^inf e^{-omega t} x_z(t) dt computed by quadrature.
TEST(LipReference, IsAnExactBoundedLipTrajectoryOnEveryAxisOfEveryPlan) {
  std::vector<PlanePlan> plans = standard_plans();
  plans.push_back(load_plan(kPlans / "lwc-hrp4" / "curved_20cm_steps.yaml"));
  plans.push_back(load_plan(kPlans / "lwc-hrp4" / "koopa_50cm_steps.yaml"));
  const double delta = 0.01;
  for (const PlanePlan& p : plans) {
    const double omega = std::sqrt(9.81 / p.com_height);
    const LtiSystem lip = lip_discrete_closed_form(omega, delta, Eigen::MatrixXd::Zero(3, 1));
    const Eigen::Index K = static_cast<Eigen::Index>(std::ceil(p.duration() / delta)) + 100;
    for (int axis = 0; axis < 2; ++axis) {
      Eigen::VectorXd z(K + 1);
      for (Eigen::Index k = 0; k <= K; ++k) z(k) = zmp_box_at(p, double(k) * delta).center(axis);
      const LipReference r = lip_reference(omega, delta, z);
      double worst = 0, excursion = 0;
      for (Eigen::Index k = 0; k < K; ++k) {
        const Eigen::Vector3d next = lip.A() * r.states.row(k).transpose() + lip.B() * r.inputs(k);
        worst = std::max(worst, (next - r.states.row(k + 1).transpose()).cwiseAbs().maxCoeff());
        excursion = std::max(excursion, std::abs(r.states(k, 0) - r.states(k, 2)));
      }
      EXPECT_LE(worst, 1e-12) << p.name << " axis " << axis;
      EXPECT_LE(excursion, 0.5) << p.name << " axis " << axis << ": the CoM runs away from the ZMP";
      // Coming to rest at the end (the stable mode still decays like e^{-omega t}).
      EXPECT_LE(std::abs(r.states(K, 1)), 0.02) << p.name << " axis " << axis;
      // x_u(0) by the trapezoidal rule on the piecewise-linear ZMP (z held after K), step delta/50.
      long double integral = 0.0L;
      const int sub = 50;
      const double h = delta / sub;
      for (Eigen::Index k = 0; k < K; ++k) {
        for (int j = 0; j < sub; ++j) {
          const double t0 = k * delta + j * h, t1 = t0 + h;
          const double z0 = z(k) + (z(k + 1) - z(k)) * j / sub, z1 = z(k) + (z(k + 1) - z(k)) * (j + 1) / sub;
          integral += 0.5L * h * (std::exp(-omega * t0) * z0 + std::exp(-omega * t1) * z1);
        }
      }
      integral += std::exp(-omega * K * delta) / omega * z(K);
      const double xu0 = r.states(0, 0) + r.states(0, 1) / omega;
      EXPECT_NEAR(xu0, double(omega * integral), 1e-6) << p.name << " axis " << axis;
    }
  }
}
