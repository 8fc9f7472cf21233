// Footstep plan files (YAML; documented in datasets/README.md). The format reads the HRP-4 plans
// of shared/external/lwc-plans/ as they are (their provenance keys are accepted and ignored,
// their derived num_contacts, num_steps, total_duration, omega and phases are checked against
// this library's computation), and the plans of datasets/plans/. Errors are ScenarioErrors
// naming the key path, e.g. "footsteps[3].yaw: must be finite".
#pragma once

#include <filesystem>
#include <string>

#include "tubempc/gait/plane_plan.hpp"
#include "tubempc/io/files.hpp"

namespace tubempc {

PlanePlan parse_plan(const std::string& yaml_text, const PlanLimits& limits = {});
PlanePlan load_plan(const std::filesystem::path& path, const PlanLimits& limits = {},
                    std::uintmax_t max_input_bytes = kDefaultMaxInputBytes);
// The plan in the same format (numbers with 17 significant digits; reads back equal).
std::string plan_to_yaml(const PlanePlan& plan);

}  // namespace tubempc
