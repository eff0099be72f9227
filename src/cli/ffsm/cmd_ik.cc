// ffsm ik: the camera-pose inverse kinematics, closed form (UR family, 8 branches)
// and numerical (damped least squares), with the FK check of every answer.
#include <CLI/CLI.hpp>
#include <cmath>
#include <iostream>

#include "src/cli/command_registry.h"
#include "src/cli/ffsm/study_cli.h"
#include "src/common/error.h"
#include "src/ffsm/ik.h"
#include "src/ffsm/kinematics.h"
#include "src/ffsm/ur_ik.h"

namespace proofline::cli {
namespace {

namespace ff = proofline::ffsm;
using nlohmann::json;

struct IkArgs {
  ffsm_study::FamilyArgs family;
  std::vector<double> pose;    // x y z qw qx qy qz
  std::vector<double> from_q;  // or the pose of these joint angles
  std::vector<double> seed;
  std::string solver = "both";
  double alpha = 1.0;
  bool json = false;
};

json q_json(const ff::JointVector& q) {
  json out = json::array();
  for (int j = 0; j < q.size(); ++j) out.push_back(q[j]);
  return out;
}

double fk_error(const ff::Model& model, ff::Data& data, const ff::JointVector& q,
                const ff::Pose& target) {
  ff::forward_kinematics(model, data, ff::Pose::identity(), q);
  return std::max((data.frame_pose.translation - target.translation).norm(),
                  (data.frame_pose.rotation - target.rotation).norm());
}

int run_ik(const IkArgs& args) {
  if (args.solver != "both" && args.solver != "closed-form" && args.solver != "numerical") {
    throw InputError("--solver: expected closed-form, numerical or both, got '" + args.solver +
                     "'");
  }
  if (args.pose.empty() == args.from_q.empty()) {
    throw InputError("expected exactly one of --pose and --from-q");
  }
  ffsm_study::check_alphas({args.alpha});
  const ff::MassLaw law = ffsm_study::law_arg(args.family.law);
  const ff::Model model = ff::scale(ffsm_study::load_model_arg(args.family), args.alpha, law,
                                    ffsm_study::scale_options_arg(args.family));
  ff::Pose target;
  if (!args.from_q.empty()) {
    target =
        ff::standoff_of(model, ffsm_study::joints_arg(args.from_q, "--from-q", model.joints()));
  } else {
    if (args.pose.size() != 7) {
      throw InputError("--pose: expected 7 numbers x,y,z,qw,qx,qy,qz, got " +
                       std::to_string(args.pose.size()));
    }
    const Eigen::Quaterniond quaternion(args.pose[3], args.pose[4], args.pose[5], args.pose[6]);
    if (!(quaternion.norm() > 1e-9) || !std::isfinite(quaternion.norm())) {
      throw InputError("--pose: expected a finite non-zero quaternion");
    }
    target.rotation = quaternion.normalized().toRotationMatrix();
    target.translation << args.pose[0], args.pose[1], args.pose[2];
    if (!target.translation.allFinite()) throw InputError("--pose: expected finite numbers");
  }
  const ff::JointVector seed = args.seed.empty()
                                   ? ff::default_posture(model.joints())
                                   : ffsm_study::joints_arg(args.seed, "--seed-q", model.joints());

  ff::Data data;
  json out = {{"alpha", args.alpha}, {"law", args.family.law}};
  bool found = false;
  if (args.solver != "numerical") {
    const ff::UrGeometryRecovery recovery = ff::ur_geometry_from_model(model);
    if (!recovery.ok) {
      if (args.solver == "closed-form") throw InputError("closed-form IK: " + recovery.reason);
      out["closed_form"] = {{"refused", recovery.reason}};
    } else {
      json branches = json::array();
      for (const ff::UrIkSolution& s : ff::ur_inverse(recovery.geometry, target)) {
        json b = {{"branch", s.branch.index()}, {"name", s.branch.name()}, {"valid", s.valid}};
        if (s.valid) {
          b["q"] = q_json(s.q);
          b["fk_error"] = fk_error(model, data, s.q, target);
          found = true;
        } else {
          b["reason"] = s.reason;
        }
        branches.push_back(b);
      }
      out["closed_form"] = {{"branches", branches}};
    }
  }
  if (args.solver != "closed-form") {
    const ff::IkSummary summary = ff::solve_ik(model, data, target, seed);
    out["numerical"] = {
        {"converged", summary.converged}, {"iterations", summary.iterations},
        {"residual", summary.residual},   {"initial_residual", summary.initial_residual},
        {"reason", summary.reason},       {"q", q_json(summary.q)}};
    if (summary.converged) {
      out["numerical"]["fk_error"] = fk_error(model, data, summary.q, target);
      found = true;
    }
  }
  if (args.json) {
    std::cout << json_text(out) << "\n";
  } else {
    if (out.contains("closed_form")) {
      const json& cf = out["closed_form"];
      if (cf.contains("refused")) {
        std::cout << "closed form: refused: " << cf["refused"].get<std::string>() << "\n";
      } else {
        for (const json& b : cf["branches"]) {
          std::cout << "closed form " << b["branch"] << " " << b["name"].get<std::string>() << ": ";
          if (b["valid"].get<bool>()) {
            std::cout << "q = " << json_text(b["q"], -1) << ", FK error "
                      << json_text(b["fk_error"], -1) << "\n";
          } else {
            std::cout << b["reason"].get<std::string>() << "\n";
          }
        }
      }
    }
    if (out.contains("numerical")) {
      const json& n = out["numerical"];
      std::cout << "numerical: " << (n["converged"].get<bool>() ? "converged" : "failed") << " in "
                << n["iterations"] << " iterations, residual " << json_text(n["residual"], -1)
                << " (" << n["reason"].get<std::string>() << "), q = " << json_text(n["q"], -1)
                << "\n";
    }
  }
  return found ? 0 : kExitNegative;
}

void add_ik(CLI::App& app) {
  auto args = std::make_shared<IkArgs>();
  CLI::App* command = app.add_subcommand(
      "ik", "Inverse kinematics of the camera pose (closed form for UR arms, and numerical)");
  command->add_option("--model", args->family.model_path,
                      "MJCF model (default: the embedded default)");
  command->add_option("--frame", args->family.frame, "Camera site at the end of the arm")
      ->capture_default_str();
  command->add_option("--law", args->family.law, "Mass law of --alpha")->capture_default_str();
  command->add_option("--alpha", args->alpha, "Length scale α of the arm")->capture_default_str();
  command->add_flag("--every-length", args->family.every_length, "Scale every arm length");
  command->add_option("--pose", args->pose, "Camera pose x,y,z,qw,qx,qy,qz in the base frame")
      ->delimiter(',');
  command->add_option("--from-q", args->from_q, "Use the camera pose of these joint angles (rad)")
      ->delimiter(',');
  command->add_option("--seed-q", args->seed, "Seed of the numerical solver (rad)")->delimiter(',');
  command->add_option("--solver", args->solver, "closed-form, numerical or both")
      ->capture_default_str();
  command->add_flag("--json", args->json, "Print one JSON document");
  set_run(*command, [args] { return run_ik(*args); });
}

const CommandRegistration kRegistration("ffsm", 40, add_ik);

}  // namespace
}  // namespace proofline::cli
