#include "src/cli/ffsm/study_cli.h"

#include <cmath>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "src/cli/command_registry.h"
#include "src/cli/ffsm/unsigned_zero.h"
#include "src/common/error.h"
#include "src/ffsm/mjcf_loader.h"

namespace proofline::cli::ffsm_study {
namespace {

std::string cell_text(const nlohmann::json& cell) {
  if (cell.is_null()) return "nan";
  if (cell.is_string()) return cell.get<std::string>();
  if (cell.is_number_float()) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.6g", unsigned_zero(cell.get<double>()));
    return buffer;
  }
  return cell.dump();
}

std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

}  // namespace

void add_family_options(CLI::App& command, FamilyArgs* args) {
  command.add_option("--model", args->model_path, "MJCF model (default: the embedded default)");
  command.add_option("--frame", args->frame, "Camera site at the end of the arm")
      ->capture_default_str();
  command.add_option("--law", args->law, "Mass law: fixed, linear or cubic")->capture_default_str();
  command.add_option("--alpha", args->alphas, "Length scales α, comma-separated")
      ->delimiter(',')
      ->capture_default_str();
  command.add_option("--base-mass", args->base_mass, "Base mass override (kg)");
  command.add_flag("--every-length", args->every_length,
                   "Scale every arm length, not only A2 and A3");
}

proofline::ffsm::Model load_model_arg(const FamilyArgs& args) {
  return args.model_path.empty() ? proofline::ffsm::load_default_model(args.frame)
                                 : proofline::ffsm::load_model(args.model_path, args.frame);
}

proofline::ffsm::MassLaw law_arg(const std::string& text, const std::string& option) {
  const auto law = proofline::ffsm::parse_mass_law(text);
  if (!law) throw InputError(option + ": expected fixed, linear or cubic, got '" + text + "'");
  return *law;
}

void check_alphas(const std::vector<double>& alphas, const std::string& option) {
  try {
    proofline::ffsm::check_alpha_grid(alphas, "α");
  } catch (const std::invalid_argument& error) {
    throw InputError(option + ": " + error.what());
  }
}

proofline::ffsm::ScaleOptions scale_options_arg(const FamilyArgs& args) {
  proofline::ffsm::ScaleOptions options;
  options.every_length = args.every_length;
  if (args.base_mass != 0.0) {
    if (!(std::isfinite(args.base_mass) && args.base_mass > 0.0)) {
      throw InputError("--base-mass: expected a mass > 0 kg, got " +
                       std::to_string(args.base_mass));
    }
    options.base_mass = args.base_mass;
  }
  return options;
}

proofline::ffsm::JointVector joints_arg(const std::vector<double>& values,
                                        const std::string& option, int expected) {
  if (values.size() != static_cast<std::size_t>(expected)) {
    throw InputError(option + ": expected " + std::to_string(expected) +
                     " joint angles (rad), one per joint of the model, got " +
                     std::to_string(values.size()));
  }
  proofline::ffsm::JointVector q(expected);
  for (int j = 0; j < expected; ++j) {
    if (!std::isfinite(values[j])) {
      throw InputError(option + ": expected finite joint angles, got " + std::to_string(values[j]) +
                       " at index " + std::to_string(j));
    }
    q[j] = values[j];
  }
  return q;
}

nlohmann::json number(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

void print_table(const std::string& study, const Table& table, Format format) {
  if (format == Format::kJson) {
    nlohmann::json rows = nlohmann::json::array();
    for (const auto& row : table.rows) rows.push_back(row);
    std::cout << json_text(nlohmann::json{{"study", study},
                                          {"columns", table.columns},
                                          {"rows", rows},
                                          {"summary", table.summary}})
              << "\n";
    return;
  }
  if (format == Format::kCsv) {
    for (auto it = table.summary.begin(); it != table.summary.end(); ++it) {
      std::cout << "# " << it.key() << "," << csv_field(cell_text(it.value())) << "\n";
    }
    for (std::size_t c = 0; c < table.columns.size(); ++c) {
      std::cout << (c ? "," : "") << csv_field(table.columns[c]);
    }
    std::cout << "\n";
    for (const auto& row : table.rows) {
      for (std::size_t c = 0; c < row.size(); ++c) {
        std::cout << (c ? "," : "") << csv_field(cell_text(row[c]));
      }
      std::cout << "\n";
    }
    return;
  }
  std::vector<std::size_t> width(table.columns.size());
  for (std::size_t c = 0; c < table.columns.size(); ++c) width[c] = table.columns[c].size();
  for (const auto& row : table.rows) {
    for (std::size_t c = 0; c < row.size() && c < width.size(); ++c) {
      width[c] = std::max(width[c], cell_text(row[c]).size());
    }
  }
  std::cout << study << "\n";
  for (std::size_t c = 0; c < table.columns.size(); ++c) {
    std::cout << (c ? "  " : "") << std::left << std::setw(static_cast<int>(width[c]))
              << table.columns[c];
  }
  std::cout << "\n";
  for (const auto& row : table.rows) {
    for (std::size_t c = 0; c < row.size(); ++c) {
      std::cout << (c ? "  " : "") << std::left << std::setw(static_cast<int>(width[c]))
                << cell_text(row[c]);
    }
    std::cout << "\n";
  }
  for (auto it = table.summary.begin(); it != table.summary.end(); ++it) {
    std::cout << it.key() << ": " << cell_text(it.value()) << "\n";
  }
}

}  // namespace proofline::cli::ffsm_study
