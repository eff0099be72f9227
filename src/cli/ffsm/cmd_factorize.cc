// ffsm factorize: the determinant factorization det J = c·[c2 + b1·c23 + b2·s234]·s3·s5,
// fitted on the actual det J at random configurations, per α.
#include <CLI/CLI.hpp>
#include <cmath>
#include <iostream>
#include <stdexcept>

#include "src/cli/command_registry.h"
#include "src/cli/ffsm/study_cli.h"
#include "src/cli/ffsm/unsigned_zero.h"
#include "src/common/error.h"
#include "src/ffsm/studies.h"

namespace proofline::cli {
namespace {

namespace ff = proofline::ffsm;

struct FactorizeArgs {
  ffsm_study::FamilyArgs family;
  int samples = 200;
  unsigned seed = 1;
  double tolerance = 1e-6;
  bool json = false;
};

int run_factorize(const FactorizeArgs& args) {
  ffsm_study::check_alphas(args.family.alphas);
  ff::DeterminantParameters p;
  p.alphas = args.family.alphas;
  p.family = {ffsm_study::law_arg(args.family.law), ffsm_study::scale_options_arg(args.family)};
  p.samples = args.samples;
  p.seed = args.seed;
  const ff::Model model = ffsm_study::load_model_arg(args.family);
  if (model.joints() != 6) {
    throw InputError(
        "factorize: expected a 6-joint arm (det J is defined only for a square J), "
        "found " +
        std::to_string(model.joints()) + " joints in " + model.source);
  }
  ff::DeterminantFactors f;
  try {
    f = ff::determinant_factors(model, p);
  } catch (const std::invalid_argument& error) {
    throw InputError(std::string("factorize: ") + error.what());
  }
  const bool holds = f.max_coefficient_error <= args.tolerance;
  if (args.json) {
    nlohmann::json rows = nlohmann::json::array();
    for (std::size_t i = 0; i < f.alpha.size(); ++i) {
      rows.push_back({{"alpha", f.alpha[i]},
                      {"constant", f.constant[i]},
                      {"coefficients", {1.0, f.coefficient_c23[i], f.coefficient_s234[i]}},
                      {"link_length_ratios", {1.0, f.expected_c23[i], f.expected_s234[i]}},
                      {"expected_constant", f.expected_constant[i]},
                      {"relative_residual", f.relative_residual[i]},
                      {"samples_used", f.samples_used[i]}});
    }
    std::cout << json_text(nlohmann::json{{"rows", rows},
                                          {"max_coefficient_error", f.max_coefficient_error},
                                          {"holds", holds}})
              << "\n";
  } else {
    for (std::size_t i = 0; i < f.alpha.size(); ++i) {
      // "c2 + 0.875200*c23 - 0.296862*s234": the sign goes into the operator.
      std::printf(
          "alpha %.4g: det J = %.6g * [c2 %c %.6f*c23 %c %.6f*s234] * s3 * s5   "
          "(A2^2*A3 = %.6g, A3/A2 = %.6f, D5/A2 = %.6f; residual %.2g over %d samples)\n",
          f.alpha[i], unsigned_zero(f.constant[i]), f.coefficient_c23[i] < 0 ? '-' : '+',
          std::abs(f.coefficient_c23[i]), f.coefficient_s234[i] < 0 ? '-' : '+',
          std::abs(f.coefficient_s234[i]), f.expected_constant[i], f.expected_c23[i],
          f.expected_s234[i], f.relative_residual[i], f.samples_used[i]);
    }
    std::printf("coefficients %s the link-length ratios (max error %.3g, tolerance %.3g)\n",
                holds ? "equal" : "DIFFER FROM", f.max_coefficient_error, args.tolerance);
  }
  return holds ? 0 : kExitNegative;
}

void add_factorize(CLI::App& app) {
  auto args = std::make_shared<FactorizeArgs>();
  CLI::App* command = app.add_subcommand(
      "factorize", "Fit det J/(s3*s5) onto (c2, c23, s234) and compare with the link lengths");
  ffsm_study::add_family_options(*command, &args->family);
  command->add_option("--samples", args->samples, "Random configurations per α")
      ->capture_default_str();
  command->add_option("--seed", args->seed, "Random seed")->capture_default_str();
  command
      ->add_option("--tolerance", args->tolerance, "Largest coefficient error that counts as equal")
      ->capture_default_str();
  command->add_flag("--json", args->json, "Print one JSON document");
  set_run(*command, [args] { return run_factorize(*args); });
}

const CommandRegistration kRegistration("ffsm", 50, add_factorize);

}  // namespace
}  // namespace proofline::cli
