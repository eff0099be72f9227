// ffsm conditioning: det J, singular values of J_nu_e, J⊕ and Γ, their minima, norms
// and total mass at one configuration.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "src/cli/command_registry.h"
#include "src/cli/ffsm/ffsm_args.h"
#include "src/cli/ffsm/unsigned_zero.h"
#include "src/ffsm/conditioning.h"

namespace proofline::cli {
namespace {

struct Options {
  ffsm_args::ModelOptions model;
  std::vector<std::string> q;
  std::vector<std::string> base_pose;
  bool json = false;
};

template <typename Vector>
std::vector<double> to_vector(const Vector& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

template <typename Vector>
std::string row(const Vector& v) {
  std::string text;
  char buffer[32];
  for (int i = 0; i < v.size(); ++i) {
    std::snprintf(buffer, sizeof buffer, "%s%.6g", i > 0 ? "  " : "", unsigned_zero(v[i]));
    text += buffer;
  }
  return text;
}

void run(const Options& options) {
  const ffsm::Pose base = ffsm_args::parse_base_pose(options.base_pose, "--base-pose");
  const ffsm::Model model = ffsm_args::load(options.model);
  const ffsm::JointVector q = ffsm_args::parse_joints(options.q, "--q", model.joints());
  ffsm::Data data;
  const ffsm::Conditioning c = ffsm::evaluate_conditioning(model, data, base, q);
  if (options.json) {
    const nlohmann::json out = {{"joints", c.joints},
                                {"det_J", c.det_J ? nlohmann::json(*c.det_J) : nlohmann::json()},
                                {"manipulability", c.manipulability},
                                {"sigma",
                                 {{"J", to_vector(c.sigma_J)},
                                  {"J_plus", to_vector(c.sigma_J_plus)},
                                  {"Gamma", to_vector(c.sigma_gamma)},
                                  {"J_star", to_vector(c.sigma_J_star)}}},
                                {"sigma_min",
                                 {{"J", c.sigma_min_J},
                                  {"J_plus", c.sigma_min_J_plus},
                                  {"Gamma", c.sigma_min_gamma},
                                  {"J_star", c.sigma_min_J_star}}},
                                {"norm", {{"J", c.norm_J}, {"Jv_bar", c.norm_Jv_bar}}},
                                {"total_mass", c.total_mass}};
    std::cout << json_text(out) << "\n";
    return;
  }
  char line[160];
  std::cout << "model        " << ffsm_args::describe(model) << "\n";
  std::cout << "q (rad)      " << row(q) << "\n";
  if (c.det_J) {
    std::snprintf(line, sizeof line, "det J        %.6g m^3\n", unsigned_zero(*c.det_J));
  } else {
    std::snprintf(line, sizeof line, "det J        undefined (J is 6 x %d, not square)\n",
                  c.joints);
  }
  std::cout << line;
  std::snprintf(line, sizeof line, "manipulab.   %.6g   (Yoshikawa, product of sigma(J))\n",
                unsigned_zero(c.manipulability));
  std::cout << line;
  std::cout << "sigma(J)     " << row(c.sigma_J) << "\n";
  std::cout << "sigma(J+)    " << row(c.sigma_J_plus) << "\n";
  std::cout << "sigma(Gamma) " << row(c.sigma_gamma) << "\n";
  std::cout << "sigma(J*)    " << row(c.sigma_J_star) << "   (free floating)\n";
  std::snprintf(line, sizeof line, "sigma_min    J %.6g   J+ %.6g   Gamma %.6g   J* %.6g\n",
                unsigned_zero(c.sigma_min_J), unsigned_zero(c.sigma_min_J_plus),
                unsigned_zero(c.sigma_min_gamma), unsigned_zero(c.sigma_min_J_star));
  std::cout << line;
  std::snprintf(line, sizeof line, "norm         |J| %.6g   |Jv_bar| %.6g\n", c.norm_J,
                c.norm_Jv_bar);
  std::cout << line;
  std::snprintf(line, sizeof line, "total mass   %.6g kg\n", c.total_mass);
  std::cout << line;
}

void add_conditioning(CLI::App& app) {
  auto options = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "conditioning",
      "det J and the singular values of J, J+ (circumcentroidal), Gamma and the free-floating "
      "J* at one configuration");
  ffsm_args::add_model_options(*cmd, options->model);
  cmd->add_option("--q", options->q, "Joint angles q1,...,qn (rad), one per joint of the model")
      ->required()
      ->delimiter(',');
  cmd->add_option("--base-pose", options->base_pose,
                  "Base pose x,y,z,qw,qx,qy,qz in the target frame (default: identity)")
      ->delimiter(',');
  cmd->add_flag("--json", options->json,
                "Print JSON (joints, det_J (null unless 6 joints), manipulability, sigma, "
                "sigma_min, norm, total_mass)");
  set_run(*cmd, [options] {
    run(*options);
    return 0;
  });
}

const CommandRegistration kRegistration("ffsm", 10, add_conditioning);

}  // namespace
}  // namespace proofline::cli
