// `tubempc reproduce`: the paper's experiments on the embedded scenarios, their CSV, the
// figures (SVG and PDF through gnuplot) and report.md. Each section of the paper is one
// ReproductionSection; later sections (gait, IS-MPC) register themselves in the same list.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "tubempc/io/report_builder.hpp"

namespace tubempc {

class FormulationRegistry;


struct ReproductionSection {
  std::string id;     // "section2"
  std::string title;
  std::function<void(ReportBuilder&)> run;
};

// The registered sections, in paper order.
const std::vector<ReproductionSection>& reproduction_sections();

// Runs every section (or only `only` if non-empty) into dir, then writes report.md; the files
// appear together (OutputDirectory) or not at all.
void reproduce(const std::filesystem::path& dir, const std::string& only = "", bool figures = true,
               const FormulationRegistry* formulations = nullptr);

}  // namespace tubempc
