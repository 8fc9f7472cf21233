// The library's errors as Python exceptions of matching types, with the same messages:
//   tubempc.Error(RuntimeError)                       every library error (tubempc::Error)
//   DimensionError, InvalidValueError, ScenarioError  also ValueError (bad input)
//   NotStabilizableError, NotSchurError, DegenerateSetError, IllConditionedError,
//   ConvergenceError, ResourceLimitError              tubempc.Error
//   InputFileError                                    also OSError (a file that cannot be read)
//   IoError                                           also OSError (an output that cannot be written)
#include "bindings.hpp"
#include "tubempc/common/errors.hpp"

namespace tubempc::python {

void bind_errors(py::module_& m) {
  // Translators are tried newest first: the base class is registered before its subclasses.
  auto& base = py::register_exception<Error>(m, "Error", PyExc_RuntimeError);
  base.doc() = "Base of every error the tubempc library raises (C++ tubempc::Error).";
  auto with = [&](PyObject* also) { return py::make_tuple(base, py::handle(also)); };
  py::register_exception<DimensionError>(m, "DimensionError", with(PyExc_ValueError));
  py::register_exception<InvalidValueError>(m, "InvalidValueError", with(PyExc_ValueError));
  py::register_exception<ScenarioError>(m, "ScenarioError", with(PyExc_ValueError));
  py::register_exception<NotStabilizableError>(m, "NotStabilizableError", base);
  py::register_exception<NotSchurError>(m, "NotSchurError", base);
  py::register_exception<DegenerateSetError>(m, "DegenerateSetError", base);
  py::register_exception<IllConditionedError>(m, "IllConditionedError", base);
  py::register_exception<ConvergenceError>(m, "ConvergenceError", base);
  py::register_exception<ResourceLimitError>(m, "ResourceLimitError", base);
  py::register_exception<InputFileError>(m, "InputFileError", with(PyExc_OSError));
  py::register_exception<IoError>(m, "IoError", with(PyExc_OSError));
}

}  // namespace tubempc::python
