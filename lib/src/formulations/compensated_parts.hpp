// What the four compensated formulation files share (private to lib/src/formulations): the
// inner controller wrapped in the observer and its compensation (gait/compensated_axis.hpp).
#pragma once

#include <memory>

#include "tubempc/formulations/formulation.hpp"

namespace tubempc {

// The inner controller observed and compensated with the scenario's observer on the model's
// discrete LIP of the axis (the disturbance direction of in.disturbance).
std::unique_ptr<GaitAxisController> compensated(std::unique_ptr<GaitAxisController> inner, const FormulationInputs& in);

}  // namespace tubempc
