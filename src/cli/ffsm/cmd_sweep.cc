// ffsm sweep --study NAME: the studies of src/ffsm/studies.h as tables and plots.
#include <CLI/CLI.hpp>
#include <cmath>
#include <iostream>
#include <stdexcept>

#include "src/cli/command_registry.h"
#include "src/cli/ffsm/progress.h"
#include "src/cli/ffsm/study_cli.h"
#include "src/common/angles.h"
#include "src/common/error.h"
#include "src/ffsm/studies.h"
#include "src/plot/svg_plot.h"

namespace proofline::cli {
namespace {

namespace ff = proofline::ffsm;
using ffsm_study::number;
using ffsm_study::Table;
using nlohmann::json;

const char* const kStudies[] = {"fixed-bend", "fixed-standoff", "elbow",
                                "neutral",    "determinant",    "com-bound"};

struct SweepArgs {
  std::string study;
  ffsm_study::FamilyArgs family;
  std::vector<std::string> laws = {"fixed", "linear", "cubic"};
  std::vector<double> q;
  std::vector<double> standoff;  // x y z qw qx qy qz
  std::string method = "auto";
  double floor = 0.025;
  std::vector<double> theta3_range = {-kPi / 6, kPi / 6};
  int elbow_joint = 3;  // 1-based
  bool quiet = false;
  int points = 241;
  int samples = 200;
  unsigned seed = 1;
  bool json = false;
  bool csv = false;
  std::string plot;
};

ff::IkMethod method_arg(const std::string& text) {
  if (text == "auto") return ff::IkMethod::kAuto;
  if (text == "closed-form") return ff::IkMethod::kClosedForm;
  if (text == "numerical") return ff::IkMethod::kNumerical;
  throw InputError("--method: expected auto, closed-form or numerical, got '" + text + "'");
}

std::vector<ff::MassLaw> laws_arg(const std::vector<std::string>& names) {
  std::vector<ff::MassLaw> laws;
  for (const std::string& name : names) laws.push_back(ffsm_study::law_arg(name, "--laws"));
  if (laws.empty()) throw InputError("--laws: expected at least one mass law, got none");
  return laws;
}

ff::Pose pose_arg(const std::vector<double>& v) {
  if (v.size() != 7) {
    throw InputError("--standoff: expected 7 numbers x,y,z,qw,qx,qy,qz, got " +
                     std::to_string(v.size()));
  }
  const Eigen::Quaterniond quaternion(v[3], v[4], v[5], v[6]);
  const double norm = quaternion.norm();
  for (double x : v) {
    if (!std::isfinite(x)) throw InputError("--standoff: expected finite numbers");
  }
  if (!(norm > 1e-9)) throw InputError("--standoff: expected a non-zero quaternion");
  ff::Pose pose;
  pose.rotation = quaternion.normalized().toRotationMatrix();
  pose.translation << v[0], v[1], v[2];
  return pose;
}

json q_cell(const ff::JointVector& q) {
  json cell = json::array();
  for (int j = 0; j < q.size(); ++j) cell.push_back(q[j]);
  return cell.dump();
}

Table leg_table(const ff::LegSeries& leg, json summary) {
  Table table;
  table.columns = {"alpha",
                   "ok",
                   "abs_sin_theta3",
                   "sigma_min_J",
                   "sigma_min_J_plus",
                   "sigma_min_gamma",
                   "gamma_over_arm",
                   "total_mass",
                   "q",
                   "note"};
  for (std::size_t i = 0; i < leg.alpha.size(); ++i) {
    table.rows.push_back({leg.alpha[i], static_cast<bool>(leg.ok[i]), number(leg.abs_sin_theta3[i]),
                          number(leg.sigma_min_J[i]), number(leg.sigma_min_J_plus[i]),
                          number(leg.sigma_min_gamma[i]), number(leg.gamma_over_arm[i]),
                          leg.total_mass[i], q_cell(leg.q[i]), leg.note[i]});
  }
  table.summary = std::move(summary);
  return table;
}

plot::Figure leg_figure(const std::string& title, const ff::LegSeries& leg) {
  plot::Figure figure;
  figure.title = title;
  figure.x_axis = {"length scale α", ""};
  figure.y_axis = {"σ_min", "m/rad"};
  figure.series.emplace_back("σ_min(J)", leg.alpha, leg.sigma_min_J);
  figure.series.emplace_back("σ_min(J⊕)", leg.alpha, leg.sigma_min_J_plus);
  figure.series.emplace_back("σ_min(Γ)", leg.alpha, leg.sigma_min_gamma);
  return figure;
}

void run_sweep(const SweepArgs& args) {
  bool known = false;
  for (const char* name : kStudies) known = known || args.study == name;
  if (!known) {
    throw InputError(
        "--study: expected fixed-bend, fixed-standoff, elbow, neutral, "
        "determinant or com-bound, got '" +
        args.study + "'");
  }
  if (args.json && args.csv) throw InputError("--json and --csv: expected at most one of them");
  ffsm_study::check_alphas(args.family.alphas);
  const ff::MassLaw law = ffsm_study::law_arg(args.family.law);
  const ff::ScaleOptions options = ffsm_study::scale_options_arg(args.family);
  const ff::IkMethod method = method_arg(args.method);
  const ff::Model model = ffsm_study::load_model_arg(args.family);
  const ff::JointVector q = args.q.empty() ? ff::default_posture(model.joints())
                                           : ffsm_study::joints_arg(args.q, "--q", model.joints());
  if (args.elbow_joint < 1 || args.elbow_joint > model.joints()) {
    throw InputError("--elbow-joint: expected a joint number 1.." + std::to_string(model.joints()) +
                     ", got " + std::to_string(args.elbow_joint));
  }
  const int elbow = args.elbow_joint - 1;
  Progress progress("ffsm sweep " + args.study, 1, args.quiet);
  progress.advance(0);  // the studies report no steps: the line says the sweep is running
  const ffsm_study::Format format = args.json  ? ffsm_study::Format::kJson
                                    : args.csv ? ffsm_study::Format::kCsv
                                               : ffsm_study::Format::kText;
  Table table;
  plot::Figure figure;
  try {
    if (args.study == "fixed-bend") {
      ff::FixedBendParameters p;
      p.family = {law, options};
      p.alphas = args.family.alphas;
      p.q = q;
      p.elbow_joint = elbow;
      const ff::LegSeries leg = ff::fixed_bend_leg(model, p);
      table = leg_table(leg, {{"law", args.family.law}});
      figure = leg_figure("Fixed-bend leg (" + args.family.law + " mass law)", leg);
    } else if (args.study == "fixed-standoff") {
      ff::FixedStandoffParameters p;
      p.family = {law, options};
      p.alphas = args.family.alphas;
      p.reference = q;
      p.elbow_joint = elbow;
      p.standoff = args.standoff.empty() ? ff::standoff_of(model, q) : pose_arg(args.standoff);
      p.method = method;
      const ff::LegSeries leg = ff::fixed_standoff_leg(model, p);
      table = leg_table(leg, {{"law", args.family.law}});
      figure = leg_figure("Fixed-standoff leg (" + args.family.law + " mass law)", leg);
      figure.series.emplace_back("|sin θ3| × 0.1", leg.alpha, [&] {
        std::vector<double> scaled;
        for (double s : leg.abs_sin_theta3) scaled.push_back(0.1 * s);
        return scaled;
      }());
    } else if (args.study == "elbow") {
      if (args.theta3_range.size() != 2 || !(args.theta3_range[0] < args.theta3_range[1]) ||
          args.points < 2) {
        throw InputError(
            "--theta3-range/--points: expected MIN,MAX with MIN < MAX and >= 2 points");
      }
      ff::ElbowStudyParameters p;
      p.q = q;
      p.elbow_joint = elbow;
      p.sigma_floor = args.floor;
      for (int i = 0; i < args.points; ++i) {
        p.theta3.push_back(args.theta3_range[0] +
                           (args.theta3_range[1] - args.theta3_range[0]) * i / (args.points - 1));
      }
      const ff::ElbowStudy sweep = ff::elbow_study(model, p);
      table.columns = {"theta3", "sigma_min_J", "ratio"};
      std::vector<double> degrees, law_line;
      for (std::size_t i = 0; i < sweep.theta3.size(); ++i) {
        table.rows.push_back(
            {sweep.theta3[i], number(sweep.sigma_min_J[i]), number(sweep.ratio[i])});
        degrees.push_back(sweep.theta3[i] * 180.0 / kPi);
        law_line.push_back(sweep.k * std::abs(std::sin(sweep.theta3[i])));
      }
      table.summary = {{"k", number(sweep.k)},
                       {"k_min", number(sweep.k_min)},
                       {"k_max", number(sweep.k_max)},
                       {"spread", number(sweep.spread)},
                       {"sigma_floor", args.floor},
                       {"theta3_floor_positive", number(sweep.theta3_floor_positive)},
                       {"theta3_floor_negative", number(sweep.theta3_floor_negative)},
                       {"abs_theta3_floor", number(sweep.abs_theta3_floor)},
                       {"abs_theta3_floor_deg", number(sweep.abs_theta3_floor * 180.0 / kPi)},
                       {"abs_theta3_floor_from_k", number(sweep.abs_theta3_floor_from_k)}};
      figure.title = "Elbow sweep: σ_min(J) ≈ k·|sin θ3|";
      figure.x_axis = {"θ3", "deg"};
      figure.y_axis = {"σ_min(J)", "m/rad"};
      figure.series.emplace_back("σ_min(J)", degrees, sweep.sigma_min_J, plot::Marks::kLine);
      figure.series.emplace_back("k·|sin θ3|", degrees, law_line, plot::Marks::kLine);
      figure.reference_lines.emplace_back(args.floor, "σ floor");
    } else if (args.study == "neutral") {
      ff::NeutralStudyParameters p;
      p.alphas = args.family.alphas;
      p.laws = laws_arg(args.laws);
      p.options = options;
      const ff::NeutralStudy scan = ff::neutral_study(model, p);
      table.columns = {
          "law", "alpha", "det_J", "sigma_min_J", "sigma_min_J_plus", "sigma_min_gamma"};
      double worst = 0.0;
      for (std::size_t i = 0; i < scan.alpha.size(); ++i) {
        table.rows.push_back({ff::mass_law_name(scan.law[i]), scan.alpha[i], scan.det_J[i],
                              scan.sigma_min_J[i], scan.sigma_min_J_plus[i],
                              scan.sigma_min_gamma[i]});
        worst = std::max(worst, scan.sigma_min_gamma[i]);
      }
      table.summary = {{"max_sigma_min_gamma", worst}};
      figure.title = "Neutral configuration (q = 0)";
      figure.x_axis = {"length scale α", ""};
      figure.y_axis = {"σ_min(Γ)", "", true};
      for (ff::MassLaw l : p.laws) {
        std::vector<double> x, y;
        for (std::size_t i = 0; i < scan.alpha.size(); ++i) {
          if (scan.law[i] != l) continue;
          x.push_back(scan.alpha[i]);
          y.push_back(std::max(scan.sigma_min_gamma[i], 1e-300));
        }
        figure.series.emplace_back(ff::mass_law_name(l), x, y);
      }
    } else if (args.study == "determinant") {
      ff::DeterminantParameters p;
      p.alphas = args.family.alphas;
      p.family = {law, options};
      p.samples = args.samples;
      p.seed = args.seed;
      const ff::DeterminantFactors f = ff::determinant_factors(model, p);
      table.columns = {"alpha",
                       "constant",
                       "coefficient_c23",
                       "coefficient_s234",
                       "expected_constant",
                       "expected_c23",
                       "expected_s234",
                       "relative_residual",
                       "samples_used"};
      for (std::size_t i = 0; i < f.alpha.size(); ++i) {
        table.rows.push_back({f.alpha[i], f.constant[i], f.coefficient_c23[i],
                              f.coefficient_s234[i], f.expected_constant[i], f.expected_c23[i],
                              f.expected_s234[i], f.relative_residual[i], f.samples_used[i]});
      }
      table.summary = {{"max_coefficient_error", f.max_coefficient_error}};
      figure.title = "det J / (s3·s5) reach coefficients";
      figure.x_axis = {"length scale α", ""};
      figure.y_axis = {"coefficient", ""};
      figure.series.emplace_back("fitted c23 coefficient", f.alpha, f.coefficient_c23,
                                 plot::Marks::kMarkers);
      figure.series.emplace_back("A3/A2", f.alpha, f.expected_c23, plot::Marks::kLine);
      figure.series.emplace_back("fitted s234 coefficient", f.alpha, f.coefficient_s234,
                                 plot::Marks::kMarkers);
      figure.series.emplace_back("D5/A2", f.alpha, f.expected_s234, plot::Marks::kLine);
    } else {  // com-bound
      ff::ComBoundParameters p;
      p.alphas = args.family.alphas;
      p.laws = laws_arg(args.laws);
      p.options = options;
      p.method = method;
      if (!args.q.empty()) p.standoff_postures = {q};
      const ff::ComBound b = ff::com_bound(model, p);
      table.columns = {"standoff", "law", "alpha", "ok", "com_ratio", "gamma_ratio"};
      for (std::size_t i = 0; i < b.alpha.size(); ++i) {
        table.rows.push_back({b.standoff[i], ff::mass_law_name(b.law[i]), b.alpha[i],
                              static_cast<bool>(b.ok[i]), number(b.com_ratio[i]),
                              number(b.gamma_ratio[i])});
      }
      table.summary = {{"max_com_ratio", number(b.max_com_ratio)},
                       {"min_gamma_ratio", number(b.min_gamma_ratio)},
                       {"max_gamma_ratio", number(b.max_gamma_ratio)}};
      figure.title = "CoM coupling: σ_min(Γ)/σ_min(J)";
      figure.x_axis = {"length scale α", ""};
      figure.y_axis = {"σ_min(Γ)/σ_min(J)", ""};
      const int standoffs = b.standoff.empty() ? 0 : b.standoff.back() + 1;
      for (int s = 0; s < standoffs; ++s) {
        for (ff::MassLaw l : p.laws) {
          std::vector<double> x, y;
          for (std::size_t i = 0; i < b.alpha.size(); ++i) {
            if (b.standoff[i] != s || b.law[i] != l) continue;
            x.push_back(b.alpha[i]);
            y.push_back(b.gamma_ratio[i]);
          }
          figure.series.emplace_back("standoff " + std::to_string(s) + ", " + ff::mass_law_name(l),
                                     x, y);
        }
      }
    }
  } catch (const std::invalid_argument& error) {
    throw InputError(args.study + ": " + error.what());
  }
  if (!args.plot.empty()) plot::write_svg(args.plot, figure);
  progress.finish();
  ffsm_study::print_table(args.study, table, format);
}

void add_sweep(CLI::App& app) {
  auto args = std::make_shared<SweepArgs>();
  CLI::App* command = app.add_subcommand(
      "sweep", "Run a study: fixed-bend, fixed-standoff, elbow, neutral, determinant, com-bound");
  command->add_option("--study", args->study, "Study name")->required();
  ffsm_study::add_family_options(*command, &args->family);
  command->add_option("--laws", args->laws, "Mass laws of the grid studies (neutral, com-bound)")
      ->delimiter(',');
  command
      ->add_option("--q", args->q,
                   "Joint angles q1..qn (rad), one per joint: held posture, or the standoff's")
      ->delimiter(',');
  command
      ->add_option("--standoff", args->standoff,
                   "Camera pose target x,y,z,qw,qx,qy,qz in the base frame (fixed-standoff)")
      ->delimiter(',');
  command->add_option("--method", args->method, "IK: auto, closed-form or numerical")
      ->capture_default_str();
  command->add_option("--floor", args->floor, "σ floor of the elbow study")->capture_default_str();
  command->add_option("--theta3-range", args->theta3_range, "Elbow sweep range MIN,MAX (rad)")
      ->delimiter(',');
  command->add_option("--points", args->points, "Elbow sweep points")->capture_default_str();
  command->add_option("--samples", args->samples, "Random configurations per α (determinant)")
      ->capture_default_str();
  command->add_option("--seed", args->seed, "Random seed (determinant)")->capture_default_str();
  command->add_flag("--json", args->json, "Print one JSON document");
  command->add_flag("--csv", args->csv, "Print CSV");
  command->add_option("--plot", args->plot, "Also write an SVG plot to this file");
  command
      ->add_option("--elbow-joint", args->elbow_joint,
                   "The elbow joint (1-based): swept by elbow, |sin| recorded by the legs")
      ->capture_default_str();
  command->add_flag("--quiet", args->quiet, "No progress line on a terminal's stderr");
  set_run(*command, [args] {
    run_sweep(*args);
    return 0;
  });
}

const CommandRegistration kRegistration("ffsm", 30, add_sweep);

}  // namespace
}  // namespace proofline::cli
