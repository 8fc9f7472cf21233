// What a report section writes into: the command's staging folder (OutputDirectory), the
// Markdown body, the list of files written, the headline numbers, and whether gnuplot runs.
#pragma once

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
  // The report's headline numbers (numbers.json, the history's "paper" numbers): each recorded
  // where the report computes it, under a dotted key ("section3.tube_balance_limit").
  std::vector<std::pair<std::string, double>> numbers;
  // Records a headline number; a key recorded twice is a logic_error (one computation per number).
  void number(const std::string& key, double value);
  // Writes `content` into the output folder and records it.
  void write(const std::string& name, const std::string& content);
  // Writes script `name`.gp and runs gnuplot on it (no shell) to make `name`.svg and
  // `name`.pdf. Throws IoError with gnuplot's first message line if it fails.
  // `height`: the figure's height as a multiple of the default 500 px (5 in), for stacked panels.
  void plot(const std::string& name, const std::string& gnuplot_body, double height = 1.0);
};

}  // namespace tubempc
