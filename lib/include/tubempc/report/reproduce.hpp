// `tubempc reproduce`: the paper's experiments on the embedded scenarios, their CSV, the
// figures (SVG and PDF through gnuplot) and report.md. Each section of the paper is one
// ReproductionSection; later sections (gait, IS-MPC) register themselves in the same list.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace tubempc {

class OutputDirectory;
class FormulationRegistry;

struct ReportBuilder {
  OutputDirectory* output = nullptr;  // the staging folder of the command's outputs
  std::string markdown;             // report.md body, appended by each section
  std::vector<std::string> files;   // written files, relative to dir
  bool figures = true;              // false: CSV and gnuplot scripts only (no gnuplot run)
  const FormulationRegistry* formulations = nullptr;  // the section "formulations" runs each (null: the built-in ones)
  // Writes `content` into the output folder and records it.
  void write(const std::string& name, const std::string& content);
  // Writes script `name`.gp and runs gnuplot on it (no shell) to make `name`.svg and
  // `name`.pdf. Throws IoError with gnuplot's first message line if it fails.
  void plot(const std::string& name, const std::string& gnuplot_body);
};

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
