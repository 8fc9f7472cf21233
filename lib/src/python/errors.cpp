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

namespace {

template <typename E>
void register_error(py::module_& m, const char* name, py::handle bases) {
  py::register_exception<E>(m, name, bases);
}

}  // namespace

void bind_errors(py::module_& m) {
  // Translators are tried newest first: the base class is registered before its subclasses.
  auto& base = py::register_exception<Error>(m, "Error", PyExc_RuntimeError);
  base.doc() = "Base of every error the tubempc library raises (C++ tubempc::Error).";
  auto with = [&](PyObject* also) { return py::make_tuple(base, py::handle(also)); };
  register_error<DimensionError>(m, "DimensionError", with(PyExc_ValueError));
  register_error<InvalidValueError>(m, "InvalidValueError", with(PyExc_ValueError));
  register_error<ScenarioError>(m, "ScenarioError", with(PyExc_ValueError));
  register_error<NotStabilizableError>(m, "NotStabilizableError", base);
  register_error<NotSchurError>(m, "NotSchurError", base);
  register_error<DegenerateSetError>(m, "DegenerateSetError", base);
  register_error<IllConditionedError>(m, "IllConditionedError", base);
  register_error<ConvergenceError>(m, "ConvergenceError", base);
  register_error<ResourceLimitError>(m, "ResourceLimitError", base);
  register_error<InputFileError>(m, "InputFileError", with(PyExc_OSError));
  register_error<IoError>(m, "IoError", with(PyExc_OSError));
}

}  // namespace tubempc::python
