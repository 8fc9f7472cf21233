#include "tubempc/plant/robot_plant.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "tubempc/gait/balance.hpp"
#include "tubempc/gait/lip_residual.hpp"
#include "tubempc/gait/push_timing.hpp"
#include "tubempc/io/report_builder.hpp"
#include "tubempc/plant/measured_log.hpp"
#include "tubempc/robot/model_fingerprint.hpp"
#include "tubempc/robot/robot_description.hpp"
#include "tubempc/robot/robot_filmstrip.hpp"

namespace tubempc {

ScenarioError robot_files_error(const IoError& e) { return ScenarioError(std::string("plant.robot: ") + e.what()); }

RobotPlantRun::RobotPlantRun(const RobotPlantModel& model, const SampledPlan& plan, const PlanePlan& plane_plan)
    : model_(model), dt_(plan.dt), plane_plan_(plane_plan) {
  plant_ = make_humanoid_walking_plant(plane_plan_, plan, model.model_omega(), *model.robot, model.walk, &landed, &film, &stats, &joints);
}

std::string RobotPlantRun::summary_json(const GaitSummary& summary) const {
  if (model_.walk.pushes.empty()) return summary.to_json();
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(summary.to_json());
  nlohmann::ordered_json pushes = nlohmann::ordered_json::array();
  for (const PelvisPush& p : model_.walk.pushes) {
    const Eigen::Vector2d unit = p.impulse.normalized();
    pushes.push_back({{"direction", {unit.x(), unit.y()}}, {"impulse", p.impulse.norm()}, {"t_start", p.t_start}, {"duration", p.duration}});
  }
  j["push"] = pushes.size() == 1 ? pushes.front() : pushes;
  return j.dump(2) + "\n";
}

PlantLandings RobotPlantRun::landings() const {
  PlantLandings l;
  l.landed = int(landed.size());
  for (const PlanePhase& ph : plane_plan_.phases())
    if (ph.kind == PlanePhase::Kind::kSingleSupport && ph.swing_to >= 0) ++l.planned;
  for (const FootLanding& f : landed) {
    l.worst_position = std::max(l.worst_position, f.position_error);
    l.worst_yaw = std::max(l.worst_yaw, f.yaw_error);
  }
  return l;
}

std::string RobotPlantRun::write_artifacts(OutputDirectory& out, const std::string& title, const GaitRunResult& r) const {
  // The disturbance the LIP sees on the robot (gait/lip_residual.hpp).
  const LipResiduals residuals = lip_residuals(r, model_.model_omega(), dt_);
  out.write("lip_residuals.csv", residuals.to_csv().to_string());
  out.write("lip_residuals.json", residuals.to_json());
  const LipResidualPhases by_phase = lip_residuals_by_phase(residuals, plane_plan_);
  out.write("lip_residuals_by_phase.json", by_phase.to_json());
  std::ostringstream landings;
  landings << "contact,t,position_error,yaw_error\n";
  for (const FootLanding& l : landed)
    landings << l.contact << "," << format_double(l.t) << "," << format_double(l.position_error) << "," << format_double(l.yaw_error) << "\n";
  out.write("landings.csv", landings.str());
  out.write("joints.csv", joints.joints_csv().to_string());
  out.write("contact_forces.csv", joints.contact_forces_csv().to_string());
  // The measured CoM, CoM velocity and ZMP in the log format `tubempc fit` reads.
  out.write("robot_log.csv", gait_log_of_run(r).to_csv());
  if (!film.empty()) {
    ReportBuilder rb;
    rb.output = &out;
    std::optional<FilmstripPush> arrow;
    const std::vector<PelvisPush>& pushes = model_.walk.pushes;
    if (!pushes.empty()) arrow = FilmstripPush{pushes.front().t_start, pushes.front().impulse.normalized()};
    const std::string film_title = (title.empty() ? std::string("robot walk") : title) +
                                   (arrow ? ", pushed " + format_double(pushes.front().impulse.norm()) + " N s" : std::string());
    write_robot_filmstrip(rb, "filmstrip", film, model_.robot->sole_half_size(), film_title, arrow ? &*arrow : nullptr, &plane_plan_);
  }
  std::ostringstream os;
  os << "robot: the LIP's one-step velocity residual, p99 / max: x " << format_double(residuals.stats[0].p99(1)) << " / "
     << format_double(residuals.stats[0].max_abs(1)) << ", y " << format_double(residuals.stats[1].p99(1)) << " / "
     << format_double(residuals.stats[1].max_abs(1)) << " m/s per sample (lip_residuals.{csv,json}); p99 in single / double support: x "
     << format_double(by_phase.stats[1][0].p99(1)) << " / " << format_double(by_phase.stats[0][0].p99(1)) << ", y "
     << format_double(by_phase.stats[1][1].p99(1)) << " / " << format_double(by_phase.stats[0][1].p99(1))
     << " (lip_residuals_by_phase.json)\n";
  return os.str();
}

std::unique_ptr<PlantRun> RobotPlantModel::start(const SampledPlan& plan, const PlanePlan& plane_plan, const GaitPlant& lip) {
  for (int a = 0; a < 2; ++a) walk.dcm_limit[a] = lip.dcm_limit[a];
  return std::make_unique<RobotPlantRun>(*this, plan, plane_plan);
}

namespace {

const RobotPlantSpec& spec_of(const GaitScenario& s) {
  if (!s.robot) throw ScenarioError("plant.robot: plant.kind: mujoco needs a robot description (datasets/robots/<name>/robot.yaml)");
  return *s.robot;
}

}  // namespace

RobotDescription scenario_robot_description(const GaitScenario& s) {
  try {
    return load_robot_description(spec_of(s).robot);
  } catch (const IoError& e) {
    throw robot_files_error(e);
  }
}

namespace {

PlantSetup make_robot_plant(const GaitScenario& s) {
  const RobotPlantSpec& spec = spec_of(s);
  if (s.start_at_rest)
    throw ScenarioError("simulation.start: rest is for the LIP plant (the robot starts standing on the reference's CoM)");
  PlantSetup setup;
  setup.plan = robot_walk_plan(s);  // the walk starts from rest (before the pushes are timed on it)
  auto model = std::make_shared<RobotPlantModel>();
  HumanoidOptions ho;
  ho.robot = scenario_robot_description(s);
  try {
    model->robot = std::make_shared<Humanoid>(ho);
  } catch (const IoError& e) {
    throw robot_files_error(e);
  }
  const Humanoid& robot = *model->robot;
  const double control_sample = robot.steps_per_sample() * robot.timestep();
  if (std::abs(control_sample - s.delta) > 1e-9)
    throw ScenarioError("sampling.delta: " + format_double(s.delta) + " s is not the control sample of " + ho.robot.name + ", " +
                        std::to_string(robot.steps_per_sample()) + " steps (steps_per_sample in " + ho.robot.file + ") of " +
                        format_double(robot.timestep()) + " s");
  model->mass_ = robot.mass();
  model->model_omega_ = s.omega();
  setup.plan.sole.half_length = robot.sole_half_size().x();
  setup.plan.sole.half_width = robot.sole_half_size().y();
  HumanoidWalkOptions& walk = model->walk;
  walk.com_height = spec.com_height > 0 ? spec.com_height : ho.robot.com_height;
  walk.fall_pelvis_height = ho.robot.fall_pelvis_height;
  if (!(walk.com_height > walk.fall_pelvis_height)) {
    throw ScenarioError("plant.com_height: " + format_double(walk.com_height) + " m is not above the fall height, the pelvis at " +
                        format_double(walk.fall_pelvis_height) + " m (the robot would count as fallen standing)");
  }
  walk.command_correction = spec.command_correction;
  walk.ramp_correction = spec.correction_ramp;
  walk.landing_from_stance = spec.landing_from_stance;
  walk.zmp_admittance_gain = spec.zmp_admittance_gain;
  walk.zmp_admittance_bandwidth = spec.zmp_admittance_bandwidth;
  if (spec.push) {
    const RobotPushSpec& p = *spec.push;
    PelvisPush push;
    push.duration = p.duration;
    try {
      push.t_start = push_time(setup.plan, parse_push_phase(p.phase, "plant.push.phase"), p.step);
    } catch (const InvalidValueError& e) {
      throw ScenarioError(std::string("plant.push.step: ") + e.what());
    }
    push.impulse = p.impulse * robot_push_unit(p.direction, "plant.push.direction");
    walk.pushes = {push};
  }
  // A plant that can fall is judged standing still after its last step (gait/balance.hpp).
  setup.stand_after = kStandAfterLastStep;
  setup.model = model;
  return setup;
}

std::string robot_identity(const GaitScenario& s) {
  const RobotPlantSpec& r = spec_of(s);
  std::ostringstream os;
  os.precision(17);
  os << "robot " << r.robot << " " << r.com_height << " " << r.command_correction << "\n";
  if (r.zmp_admittance_gain > 0) os << "robot stabiliser " << r.zmp_admittance_gain << " " << r.zmp_admittance_bandwidth << "\n";
  if (r.start_stand > 0) os << "robot start_stand " << r.start_stand << "\n";
  if (r.correction_ramp) os << "robot correction_ramp\n";
  if (r.landing_from_stance) os << "robot landing_from_stance\n";
  if (r.push)
    os << "robot push " << r.push->direction << " " << r.push->phase << " " << r.push->step << " " << r.push->duration << " "
       << r.push->impulse << "\n";
  else
    os << "robot push none\n";
  try {
    os << "robot fingerprint " << mujoco_model_fingerprint(scenario_robot_description(s)) << "\n";
  } catch (const IoError& e) {
    throw robot_files_error(e);
  }
  return os.str();
}

std::string robot_report_text(const GaitScenario& s) {
  std::ostringstream head;
  head << " On the robot (plant.kind: mujoco) balanced is what the robot did (gait/balance.hpp), not the clause above: no "
          "fall (pelvis above its stated height, no body but the feet on the floor) through the plan and a stand of "
       << kStandAfterLastStep << " s after its last step, ending at rest (CoM below " << kRestSpeed
       << " m/s) above its feet; the other columns are reported beside it. Then whether it fell, when and why (or the simulation diverged: the run "
          "stops there, docs/ROBOT.md), the feet landed against the plan's "
          "steps, and the worst landing's distance [cm] and yaw [deg] from its planned contact (measured at the first "
          "control sample 50 ms or more after the touchdown).";
  if (s.robot && s.robot->push) {
    const RobotPushSpec& p = *s.robot->push;
    head << " Every walk is pushed (plant.push): " << p.impulse << " N s " << p.direction << " over " << p.duration
         << " s on the pelvis, at the " << p.phase << " of step " << p.step << ".";
  }
  return head.str();
}

}  // namespace

PlantKind mujoco_plant_kind() {
  PlantKind k;
  k.key = "mujoco";
  k.description = "the multibody humanoid of a robot description (plant.robot) in MuJoCo, under the whole-body controller";
  k.own_disturbance = "the robot's disturbance and omega* are its own; a push is plant.push";
  k.identity = robot_identity;
  k.report_text = robot_report_text;
  k.make = make_robot_plant;
  return k;
}

}  // namespace tubempc
