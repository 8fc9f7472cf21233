// `tubempc sets GAIT.yaml`: the ZMP bounds of both axes along the horizon at sample k, before and
// after the formulation's restriction (horizon_bounds_table), then one line per axis on W and the
// restriction (GaitAxisController::describe_restriction, and the formulation's exact check where
// it has one), the omega bound when the tube has one, and where the restriction is empty (the
// columns are then the nominal counterpart's).
#pragma once

#include <string>

#include "tubempc/formulations/formulation.hpp"
#include "tubempc/io/gait_scenario.hpp"

namespace tubempc {

// Throws InvalidValueError for a sample outside the plan.
std::string gait_sets_report(const GaitScenario& scenario, long sample,
                             const FormulationRegistry& registry = default_formulations());

}  // namespace tubempc
