// The pieces the sections of `tubempc reproduce` share (private to lib/src/report).
#pragma once

#include "tubempc/report/claim_map.hpp"

#include <Eigen/Core>
#include <functional>
#include <string>
#include <utility>

#include "tubempc/gait/gait_loop.hpp"
#include "tubempc/io/gait_scenario.hpp"
#include "tubempc/io/report_builder.hpp"

namespace tubempc::reproduce_detail {

std::string fmt(double v, int prec = 6);
std::string matrix_text(const Eigen::MatrixXd& m);
// The scenario with its formulation's nominal counterpart (the registry's `nominal`).
GaitScenario nominal_of(const GaitScenario& s);
// One run of the scenario with |w| <= wbar on both axes (nominal: restriction false).
GaitSummary gait_run(const GaitScenario& s, bool restriction, double wbar, double omega_scale = 1.0);
// The largest passing amplitude in (0, hi] and the first grid point below it that fails (-1: none).
std::pair<double, double> largest_passing(const std::function<bool(double)>& ok, double hi);
// The two-panel gait figure (x, y): the ZMP box as a band, CoM and ZMP of runs a and b; the time
// axis ends at t_end (the data's last sample); with `tightening` (per axis, > 0) the box shrunk
// by it on each side, the restricted bound at the horizon's end (the tube's own constraint).
std::string gait_plots(const std::string& title, const std::string& a, const std::string& b, const std::string& la,
                       const std::string& lb, double t_end, const double* tightening = nullptr);
std::string summary_row(const std::string& label, const GaitSummary& m);
// Every contact's sole as a closed polygon (x,y; blocks separated by blank lines): the plane views.
std::string soles_csv(const PlanePlan& plan);
// A claim map (report/claim_map.hpp) of the scenario under (direction, generator): `name`.csv, the
// heat-map figure `name`, and its Markdown (the figure and one sentence per formulation pair).
void claim_map_section(ReportBuilder& rb, const GaitScenario& s, const std::string& name, const std::string& claim,
                       const std::string& direction, const std::string& generator, const ClaimParameter& parameter);

// The sections, one file each (section2.cpp, section3.cpp, section4.cpp, section_formulations.cpp,
// section_departures.cpp).
void section2(ReportBuilder& rb);
void section3(ReportBuilder& rb);
void section4(ReportBuilder& rb);
void formulations(ReportBuilder& rb);
void departures(ReportBuilder& rb);

}  // namespace tubempc::reproduce_detail
