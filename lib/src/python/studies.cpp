// The studies from Python: robustness margins (one cell or the table), the formulation comparison,
// and sweep grids cell by cell or whole (the rows `tubempc sweep` writes).
#include <pybind11/stl/filesystem.h>

#include <sstream>

#include "bindings.hpp"
#include "tubempc/report/compare.hpp"
#include "tubempc/report/margins.hpp"
#include "tubempc/report/sweep.hpp"

namespace tubempc::python {

namespace {

MarginOptions margin_options(double precision, int seeds, int threads) {
  MarginOptions o;
  o.relative_precision = precision;
  o.random_seeds = seeds;
  o.threads = threads;
  std::string why;
  if (!o.IsValid(&why)) throw InvalidValueError("margin options: " + why);
  return o;
}

// The cells as margins.json has them (one text for the CLI and Python; -1 is null).
py::object cells_of(const MarginTable& t) {
  const py::object table = json_value(t.to_json());
  return table["cells"];
}

py::object summary_dict(const GaitSummary& s) { return json_value(s.to_json()); }

py::dict row_dict(const ComparisonRow& r) {
  py::dict d;
  d["formulation"] = r.formulation;
  d["label"] = r.label;
  d["source"] = r.source;
  d["built"] = r.built;
  d["why_not"] = r.why_not;
  d["run"] = r.built ? summary_dict(r.run) : py::object(py::none());
  d["balanced"] = r.built && comparison_balanced_cell(r.run) == "yes";
  d["max_com_deviation"] = r.max_com_deviation;
  d["mean_width"] = py::make_tuple(r.mean_width[0], r.mean_width[1]);
  d["feasible_area"] = r.feasible_area;
  d["area_is_grid"] = r.area_is_grid;
  d["margin"] = r.margin;
  return d;
}

// A sweep row "v1,v2,..." under its header as {name: value}: numbers as float, the rest as text.
py::dict row_fields(const std::string& header, const std::string& row) {
  py::dict d;
  std::stringstream hs(header), rs(row.substr(0, row.find('\n')));
  std::string name, value;
  while (std::getline(hs, name, ',') && std::getline(rs, value, ',')) {
    char* end = nullptr;
    const double v = std::strtod(value.c_str(), &end);
    if (!value.empty() && end && *end == '\0') d[py::str(name)] = v;
    else d[py::str(name)] = value;
  }
  return d;
}

}  // namespace

void bind_studies(py::module_& m) {
  m.def(
      "margin_cell",
      [](const GaitScenario& s, const std::string& formulation, const std::string& direction, const std::string& generator,
         double precision, int seeds, int threads) {
        const MarginOptions o = margin_options(precision, seeds, threads);
        MarginCell c;
        {
          py::gil_scoped_release release;
          c = margin_cell(s, formulation, direction, generator, o);
        }
        MarginTable one;
        one.cells.push_back(c);
        const py::object cells = cells_of(one);
        return py::object(cells[py::int_(0)]);
      },
      py::arg("scenario"), py::arg("formulation"), py::arg("direction"), py::arg("generator"), py::arg("precision") = 0.01,
      py::arg("seeds") = 20, py::arg("threads") = 0,
      R"(The robustness margin (DESIGN §7) of one formulation under one push: the largest amplitude wbar
for which the closed loop stays balanced (the true ZMP in the true polygon at every sample, no
infeasible QP, the DCM within its limit), by doubling, bisection to `precision` and a grid re-check
below it. direction eq17 | eq18 | eq19 | omega+ | omega-; generator constant+ | constant- | flip |
random | adversarial (random: every one of `seeds` seeds must pass).)");
  m.def(
      "margins",
      [](const GaitScenario& s, double precision, int seeds, int threads) {
        const MarginOptions o = margin_options(precision, seeds, threads);
        MarginTable t;
        {
          py::gil_scoped_release release;
          t = robustness_margins(s, o);
        }
        py::dict d;
        d["cells"] = cells_of(t);
        d["markdown"] = t.to_markdown();
        d["csv"] = t.to_csv().to_string();
        d["seconds"] = t.seconds;
        d["threads"] = t.threads;
        return d;
      },
      py::arg("scenario"), py::arg("precision") = 0.01, py::arg("seeds") = 20, py::arg("threads") = 0,
      "Every registered formulation x direction x generator, and the omega margins: `tubempc margins`.");
  m.def(
      "compare",
      [](const GaitScenario& s, bool with_margins) {
        CompareOptions o;
        o.margins = with_margins;
        ComparisonReport r;
        {
          py::gil_scoped_release release;
          r = compare_formulations(s, o);
        }
        py::dict d;
        py::list rows;
        for (const ComparisonRow& row : r.rows) rows.append(row_dict(row));
        d["plan"] = r.plan;
        d["rows"] = rows;
        d["markdown"] = r.to_markdown();
        d["csv"] = comparison_csv({r}).to_string();
        return d;
      },
      py::arg("scenario"), py::arg("margins") = false,
      R"(Every registered formulation on the scenario's plan and disturbance (`tubempc compare`): the
closed loop (balanced, min true-polygon margin, CoM deviation, infeasible QPs), conservatism (mean
restricted ZMP width, the feasible initial-state area) and optionally the constant-push margin.)");

  py::class_<SweepGrid>(m, "SweepGrid", R"(A sweep grid (YAML, datasets/README.md): the base scenario and the lists of plans,
formulations, directions, generators, wbar, omega errors, horizons and deltas (or, for
measure: robot-push-margin, push directions and phases); the cells are their product.)")
      .def_property_readonly("size", &SweepGrid::size)
      .def("__len__", &SweepGrid::size)
      .def_readonly("identity", &SweepGrid::identity)
      .def_readonly("notes", &SweepGrid::notes)
      .def_readonly("base", &SweepGrid::base)
      .def_property_readonly("header", [](const SweepGrid& g) { return sweep_header(g.measure); }, "sweep.csv's header")
      .def_property_readonly("estimated_work", &SweepGrid::estimated_work)
      .def("cell_scenario", &sweep_cell_scenario, py::arg("index"), "The scenario of cell `index`.")
      .def(
          "cell_row",
          [](const SweepGrid& g, std::size_t index) {
            py::gil_scoped_release release;
            return sweep_cell_row(g, index);
          },
          py::arg("index"), "Cell `index` computed now: its row of sweep.csv, the text `tubempc sweep` writes.")
      .def(
          "cell",
          [](const SweepGrid& g, std::size_t index) {
            std::string row;
            {
              py::gil_scoped_release release;
              row = sweep_cell_row(g, index);
            }
            return row_fields(sweep_header(g.measure), row);
          },
          py::arg("index"), "Cell `index` computed now, as {column: value} (numbers as float).");
  m.def("load_sweep_grid", [](const std::filesystem::path& p) { return load_sweep_grid(p); }, py::arg("path"));
  m.def(
      "run_sweep",
      [](const SweepGrid& g, const std::filesystem::path& dir, int shard, int shards, int threads) {
        SweepOptions o;
        o.shard = shard;
        o.shards = shards;
        o.threads = threads;
        std::string why;
        if (!o.IsValid(&why)) throw InvalidValueError("sweep options: " + why);
        SweepRun r;
        {
          py::gil_scoped_release release;
          r = run_sweep(g, dir, o);
        }
        py::dict d;
        d["cells_total"] = r.cells_total;
        d["cells_in_shard"] = r.cells_in_shard;
        d["cells_run"] = r.cells_run;
        d["cells_skipped"] = r.cells_skipped;
        d["redone"] = r.redone;
        d["seconds"] = r.seconds;
        d["threads"] = r.threads;
        return d;
      },
      py::arg("grid"), py::arg("dir"), py::arg("shard") = 0, py::arg("shards") = 1, py::arg("threads") = 0,
      "`tubempc sweep GRID -o DIR [--shard i/n]`: runs the shard's cells not yet done and writes its CSV.");
}

}  // namespace tubempc::python
