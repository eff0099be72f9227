#pragma once
// Shared by the ffsm study commands (sweep, ik, factorize): the model and scaling
// options, argument checks that turn into one-line InputErrors, and a small table
// that prints as text, CSV or JSON.

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "src/ffsm/model.h"
#include "src/ffsm/scaling.h"
#include "src/ffsm/studies.h"

namespace proofline::cli::ffsm_study {

/// --model, --frame, --law, --alpha, --base-mass, --every-length.
struct FamilyArgs {
  std::string model_path;     ///< empty: the embedded default model
  std::string frame = "cam";  ///< the site at the end of the chain
  std::string law = "linear";
  std::vector<double> alphas = proofline::ffsm::default_alpha_grid();
  double base_mass = 0.0;  ///< 0: keep the model's
  bool every_length = false;
};

void add_family_options(CLI::App& command, FamilyArgs* args);

/// The model named by --model (InputError naming the file when it cannot be loaded).
proofline::ffsm::Model load_model_arg(const FamilyArgs& args);
/// --law parsed (InputError "--law: expected fixed, linear or cubic, got 'x'").
proofline::ffsm::MassLaw law_arg(const std::string& text, const std::string& option = "--law");
/// --alpha checked: every α finite and > 0 (InputError naming the option and index).
void check_alphas(const std::vector<double>& alphas, const std::string& option = "--alpha");
proofline::ffsm::ScaleOptions scale_options_arg(const FamilyArgs& args);
/// A joint vector from exactly `expected` numbers (InputError naming `option` and the
/// expected count otherwise).
proofline::ffsm::JointVector joints_arg(const std::vector<double>& values,
                                        const std::string& option, int expected);

/// Output format chosen by --json / --csv (text otherwise).
enum class Format { kText, kCsv, kJson };

/// Rows of named columns plus a summary object; cells are JSON scalars.
struct Table {
  std::vector<std::string> columns;
  std::vector<std::vector<nlohmann::json>> rows;
  nlohmann::json summary = nlohmann::json::object();
};

/// Prints `table` to stdout: text (aligned columns, then "name: value" summary
/// lines), CSV (header + rows; the summary as "# name,value" comment lines) or one
/// JSON document {"study", "columns", "rows", "summary"}.
void print_table(const std::string& study, const Table& table, Format format);

/// A double that JSON can hold: NaN and ±inf become null.
nlohmann::json number(double value);

}  // namespace proofline::cli::ffsm_study
