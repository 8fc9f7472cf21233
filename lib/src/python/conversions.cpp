#include "bindings.hpp"

namespace tubempc::python {

py::dict columns(const CsvTable& table) {
  py::dict d;
  const py::ssize_t n = py::ssize_t(table.rows.size());
  for (size_t c = 0; c < table.header.size(); ++c) {
    py::array_t<double> a(n);
    auto v = a.mutable_unchecked<1>();
    for (py::ssize_t r = 0; r < n; ++r) v(r) = table.rows[size_t(r)][c];
    d[py::str(table.header[c])] = a;
  }
  return d;
}

py::object json_value(const std::string& text) { return py::module_::import("json").attr("loads")(text); }

py::array view(const double* data, py::ssize_t rows, py::ssize_t cols, py::handle owner) {
  py::array a(py::dtype::of<double>(), {rows, cols},
              {py::ssize_t(sizeof(double)) * cols, py::ssize_t(sizeof(double))}, data, owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

}  // namespace tubempc::python
