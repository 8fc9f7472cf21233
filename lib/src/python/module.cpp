// tubempc._tubempc: the C++ library from Python (issue 22). Every call that runs for more than
// microseconds releases the GIL, so that Python threads run closed loops on all cores.
#include "bindings.hpp"

PYBIND11_MODULE(_tubempc, m) {
  using namespace tubempc::python;
  m.doc() = "tubempc: robust MPC by constraint restriction (tube MPC) for humanoid gait, from Python.";
  m.attr("__version__") = TUBEMPC_VERSION;
  bind_errors(m);
  bind_scenarios(m);
  bind_runs(m);
  bind_sets(m);
  bind_qp(m);
  bind_studies(m);
  bind_fit(m);
}
