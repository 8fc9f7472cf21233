// The LIP plant kind (`plant.kind: lip`, the default): the exact discrete LIP with the scenario's
// omega* = omega * plant.omega_scale, its disturbance and generators (gait/lip_walking_plant.hpp);
// the plan as given, nothing held after it (a LIP cannot fall: it is judged by the DCM clause,
// DESIGN §7). Its fields (plant.omega_scale or plant.com_height) are parsed with the scenario and
// are GaitScenario::plant_omega_scale, in the identity's common line (experiment/plant_identity.hpp).
#include "tubempc/gait/lip_walking_plant.hpp"
#include "tubempc/plant/plant_kind.hpp"

namespace tubempc {

namespace {

class LipPlantRun final : public PlantRun {
 public:
  LipPlantRun(const SampledPlan& plan, const GaitPlant& lip) : plant_(plan, lip) {}
  WalkingPlant& plant() override { return plant_; }

 private:
  LipWalkingPlant plant_;
};

class LipPlantModel final : public PlantModel {
 public:
  explicit LipPlantModel(double omega) : omega_(omega) {}
  const std::string& kind() const override { return kind_; }
  bool can_fall() const override { return false; }
  double model_omega() const override { return omega_; }
  std::unique_ptr<PlantRun> start(const SampledPlan& plan, const PlanePlan&, const GaitPlant& lip) override {
    return std::make_unique<LipPlantRun>(plan, lip);
  }

 private:
  std::string kind_ = "lip";
  double omega_;
};

}  // namespace

PlantKind lip_plant_kind() {
  PlantKind k;
  k.key = "lip";
  k.description = "the exact discrete LIP with its own omega* (plant.omega_scale or plant.com_height)";
  k.identity = [](const GaitScenario&) { return std::string(); };
  k.make = [](const GaitScenario& s) {
    PlantSetup setup;
    setup.plan = s.plan;
    setup.model = std::make_shared<LipPlantModel>(s.omega());
    return setup;
  };
  return k;
}

}  // namespace tubempc
