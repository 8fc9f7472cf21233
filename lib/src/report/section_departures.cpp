// `tubempc reproduce`: where the implementation departs from the paper.
#include "reproduce_parts.hpp"

#include <cmath>
#include <functional>
#include <sstream>

#include "tubempc/common/errors.hpp"
#include "tubempc/embedded_scenarios.hpp"
#include "tubempc/exact/certificates.hpp"
#include "tubempc/formulations/is_mpc_certificate.hpp"
#include "tubempc/experiment/amplitude_search.hpp"
#include "tubempc/experiment/gait_experiment.hpp"
#include "tubempc/gait/balance.hpp"
#include "tubempc/report/compare.hpp"
#include "tubempc/io/files.hpp"
#include "tubempc/io/gait_scenario.hpp"
#include "tubempc/io/process.hpp"
#include "tubempc/io/scenario.hpp"
#include "tubempc/sets/reachable_sets.hpp"
#include "tubempc/sim/closed_loop.hpp"

namespace tubempc::reproduce_detail {

void departures(ReportBuilder& rb) {
  rb.markdown +=
      "## Where this implementation departs from the paper's printed equations\n\n"
      "Each point follows `DESIGN.md` (which corrects the paper) or states a choice the paper leaves open.\n\n"
      "- **Reachable sets** are R_j = (+)_{n<j} Phi^n D W (DESIGN §1); the restricted constraints are Y (-) C R_n, "
      "U (-) F R_n, X (-) R_n with R_0 = {0}. R_inf is the RKKM05 outer approximation, certified exactly.\n"
      "- **The LQR tube walks around a reference** (DESIGN §3.1): the paper's u = F x + c regulates to the origin; here "
      "u = F (x - x_ref) + u_ref + c with (x_ref, u_ref) the exact discrete LIP trajectory that follows the ZMP boxes' "
      "centres, so that the cost sum Psi c^2 is not spent cancelling F x. The error dynamics, hence R_n, are unchanged.\n"
      "- **Continuous-time disturbances** (eqs. 17-18) are discretised as D_d = int_0^delta e^{A tau} dtau D; eq. 19 is "
      "used as printed, in discrete time.\n"
      "- **The omega bound** (eq. 22) bounds |x_c - x_z|, not |x_c,max| - |x_z,max| (which is not a bound): "
      "wbar = max|omega*^2 - omega^2| max_t |x_c - x_z| over the nominal gait (DESIGN §5). A 10 % error in omega is "
      "about 20 % in h (exactly +23.5 % / -17.4 %), not the 4.6 % that the paper derives from its eq. 20.\n"
      "- **Support polygons**: the true polygon (rotated sole, hull of both soles) is checked at every sample; the "
      "per-axis MPCs constrain a box inside it (the largest axis-aligned box centred on the foot in single support, a "
      "box interpolated between the feet in double support).\n"
      "- **The hold rule of IS-MPC** (Sec. 4): h is computed per sample as the largest index that leaves every step of "
      "the horizon a non-empty box when the restriction of step h is held beyond it (the boxes move with the steps); "
      "the held restriction is applied to each step's own box. h is proved exactly (CGAL) on the tightest box.\n"
      "- **Parameters the paper does not state** (delta, N, Q, R, the sole, the start) are ours and written in each "
      "scenario; where a paper figure depends on them (Figure 5's destabilised nominal MPC) we report what our parameters "
      "give instead of tuning them.\n"
      "- **Balance** is judged by the DESIGN §7 criterion (one function for every table, `is_balanced`): the whole plan "
      "run, the true ZMP in the true polygon, no infeasible QP, and on each axis the true divergent component x_u = x_c "
      "+ xdot_c / omega* (the plant's omega*) within twice the sole's half-size on that axis of the reference's (with "
      "u = xdot_z the ZMP alone never shows a fall).\n"
      "- **The disturbance generators** (sim/disturbance_source.hpp), on W = [-wbar, wbar] per axis: *constant* the upper "
      "(+) or lower (-) vertex at every sample; *flip* the vertices in turn, a sign flip **every sample** (period "
      "2 delta = 20 ms: for a pendulum of omega = 3.5 1/s it nearly cancels over each pair of samples, the CoM velocity "
      "only jittering by wbar delta, so it is close to no disturbance, and tables where it passes say little; earlier "
      "versions called it *alternating*, a name now refused); *square* the vertices in turn with a period of 200 samples "
      "(2 s, two steps of these plans: the lateral sway's own period, each half pushing outward over the foot the CoM "
      "swings towards, the alternation a gait is most sensitive to); *random* "
      "uniform on W (seeded); *adversarial* the vertex that drives the divergent component furthest from the reference's "
      "one step ahead (plus the ZMP's excess over the next box); *pulse* a vertex for a stated window of samples, 0 "
      "otherwise (the LIP's counterpart of a push on the robot).\n\n";
}

}  // namespace tubempc::reproduce_detail
