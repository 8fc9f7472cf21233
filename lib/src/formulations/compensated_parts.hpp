// What the four compensated formulation files share (private to lib/src/formulations): a
// compensated formulation is an uncompensated one's controller wrapped in the observer and its
// compensation (gait/compensated_axis.hpp).
#pragma once

#include "tubempc/formulations/formulation.hpp"

namespace tubempc {

// The uncompensated formulations the compensated ones wrap (their own files).
Formulation nominal_mpc_formulation();
Formulation lqr_tube_formulation();
Formulation nominal_is_mpc_formulation();
Formulation restricted_is_mpc_formulation();

// `entry` (key, label, description, nominal filled in) made the compensated version of `base`:
// base's controller, built by base's own factory (given W~ in place of W when base is
// restricted), observed and compensated with the scenario's observer on the model's discrete LIP
// of the axis (the disturbance direction of the scenario's W).
Formulation compensated_formulation(const Formulation& base, Formulation entry);

}  // namespace tubempc
