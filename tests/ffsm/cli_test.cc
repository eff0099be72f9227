// The `ffsm conditioning` and `ffsm map` commands, run as processes: the documented
// JSON keys, values equal to an independent library computation (Jacobi SVD), and
// bad input refused with one line, exit status 2 and no output file.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "src/common/angles.h"
#include "src/ffsm/conditioning.h"
#include "src/ffsm/mjcf_loader.h"
#include "tests/ffsm/mujoco_reference.h"
#include "tests/support/build_paths.h"

namespace proofline::ffsm {
namespace {

struct Result {
  int status = -1;
  std::string out;
  std::string err;
};

std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("ffsm_cli_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  Result run(const std::string& args) {
    const std::string command = std::string(proofline::test_paths::bin_dir()) + "/ffsm " + args +
                                " > " + (dir_ / "out").string() + " 2> " + (dir_ / "err").string();
    const int raw = std::system(command.c_str());
    Result r;
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    r.out = slurp(dir_ / "out");
    r.err = slurp(dir_ / "err");
    return r;
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  std::filesystem::path dir_;
};

const char* kQ = "0.3,-1.2,0.8,-0.9,1.1,0.2";

JointVector q_value() {
  JointVector q(6);
  q << 0.3, -1.2, 0.8, -0.9, 1.1, 0.2;
  return q;
}

bool one_line(const std::string& text) {
  return !text.empty() && text.find('\n') == text.size() - 1;
}

TEST_F(Cli, ConditioningJsonHasTheDocumentedKeysAndValues) {
  const Result r = run(std::string("conditioning --json --q ") + kQ);
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  std::vector<std::string> keys;
  for (const auto& item : j.items()) keys.push_back(item.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"det_J", "joints", "manipulability", "norm", "sigma",
                                            "sigma_min", "total_mass"}));
  EXPECT_EQ(j["joints"].get<int>(), 6);
  EXPECT_EQ(j["sigma"]["J"].size(), 6u);
  EXPECT_EQ(j["sigma"]["J_plus"].size(), 6u);
  EXPECT_EQ(j["sigma"]["Gamma"].size(), 12u);
  // Independent: Eigen's JacobiSVD on the library's matrices.
  const Model model = load_default_model();
  Data data;
  const Conditioning c = evaluate_conditioning(model, data, Pose::identity(), q_value());
  EXPECT_NEAR(j["det_J"].get<double>(), Matrix6(data.J).determinant(), 1e-15);
  EXPECT_NEAR(j["sigma_min"]["Gamma"].get<double>(),
              Eigen::JacobiSVD<Matrix12>(Matrix12(data.gamma)).singularValues()(11), 1e-15);
  EXPECT_NEAR(j["total_mass"].get<double>(), 18.63, 1e-12);
  EXPECT_NEAR(j["norm"]["J"].get<double>(), c.sigma_J(0), 1e-15);
  EXPECT_NEAR(j["manipulability"].get<double>(), std::abs(Matrix6(data.J).determinant()), 1e-12);
}

TEST_F(Cli, ConditioningTextNamesTheModelAndPrintsEveryQuantity) {
  const Result r = run(std::string("conditioning --q ") + kQ);
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* word :
       {"free_flyer_ur3_x118", "det J", "sigma(J+)", "sigma(Gamma)", "sigma_min", "total mass"}) {
    EXPECT_NE(r.out.find(word), std::string::npos) << word;
  }
}

TEST_F(Cli, ConditioningOnAnotherModelAndFrame) {
  const Result r = run("conditioning --json --model " + testing::testdata("dh_site_named.xml") +
                       " --frame tool_camera --q " + kQ);
  ASSERT_EQ(r.status, 0) << r.err;
  const Model model = load_model(testing::testdata("dh_site_named.xml"), "tool_camera");
  EXPECT_NEAR(nlohmann::json::parse(r.out)["total_mass"].get<double>(), model.total_mass(), 1e-12);
}

TEST_F(Cli, WrongCountOfJointValuesIsBadInput) {
  const Result r = run("conditioning --q 0.1,0.2,0.3");
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(one_line(r.err)) << r.err;
  EXPECT_NE(r.err.find("expected 6"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");
}

TEST_F(Cli, NonNumberIsBadInputNamingTheValue) {
  const Result r = run("conditioning --q 0.1,0.2,abc,0,0,0");
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(one_line(r.err)) << r.err;
  EXPECT_NE(r.err.find("--q value 3"), std::string::npos) << r.err;
}

TEST_F(Cli, NanIsBadInput) {
  const Result r = run("conditioning --q 0.1,nan,0,0,0,0");
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(one_line(r.err)) << r.err;
  EXPECT_NE(r.err.find("finite"), std::string::npos) << r.err;
}

TEST_F(Cli, InfinityIsBadInput) {
  const Result r = run("conditioning --q 0.1,0,0,0,0,-inf");
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(one_line(r.err)) << r.err;
}

TEST_F(Cli, MissingModelFileIsBadInput) {
  const Result r = run("conditioning --model " + path("absent.xml") + " --q " + kQ);
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(one_line(r.err)) << r.err;
  EXPECT_NE(r.err.find("absent.xml"), std::string::npos) << r.err;
}

TEST_F(Cli, ModelWithoutTheFrameIsBadInput) {
  const Result r =
      run("conditioning --model " + testing::testdata("dh_site_named.xml") + " --q " + kQ);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("expected a site named 'cam'"), std::string::npos) << r.err;
}

TEST_F(Cli, BadBasePoseIsBadInput) {
  const Result r = run(std::string("conditioning --q ") + kQ + " --base-pose 1,2,3,0,0,0,0");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("non-zero quaternion"), std::string::npos) << r.err;
}

TEST_F(Cli, MapSummaryEqualsAJacobiSvdSweepOfTheSameGrid) {
  constexpr int kN = 12;
  const Result r = run(std::string("map --json --axes 3,5 --resolution 12 --floor 0.05 --q ") + kQ);
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  std::vector<std::string> keys;
  for (const auto& item : j.items()) keys.push_back(item.key());
  EXPECT_EQ(keys, (std::vector<std::string>{"below_floor", "cells", "mean_sigma_gamma",
                                            "min_sigma_gamma"}));
  const Model model = load_default_model();
  Data data;
  double min = INFINITY, sum = 0;
  int below = 0;
  for (int a = 0; a < kN; ++a) {
    for (int b = 0; b < kN; ++b) {
      JointVector q = q_value();
      q[2] = -kPi + 2 * kPi * (a + 0.5) / kN;
      q[4] = -kPi + 2 * kPi * (b + 0.5) / kN;
      const double s = evaluate_conditioning(model, data, Pose::identity(), q).sigma_min_gamma;
      min = std::min(min, s);
      sum += s;
      below += s < 0.05;
    }
  }
  EXPECT_EQ(j["cells"].get<int>(), kN * kN);
  EXPECT_NEAR(j["min_sigma_gamma"].get<double>(), min, 1e-12);
  EXPECT_NEAR(j["mean_sigma_gamma"].get<double>(), sum / (kN * kN), 1e-12);
  EXPECT_EQ(j["below_floor"].get<int>(), below);
}

TEST_F(Cli, ConditioningReportsSigmaMinOfJStarAsMujocoComputesIt) {
  const Result r = run(std::string("conditioning --json --q ") + kQ);
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  testing::MujocoReference reference(testing::default_model_path(), "cam");
  reference.set_state(Pose::identity(), q_value());
  const double expected =
      Eigen::JacobiSVD<ArmJacobian>(reference.generalized_jacobian_mujoco()).singularValues()(5);
  EXPECT_NEAR(j["sigma_min"]["J_star"].get<double>(), expected, 1e-12);
  EXPECT_EQ(j["sigma"]["J_star"].size(), 6u);
  const Result text = run(std::string("conditioning --q ") + kQ);
  EXPECT_NE(text.out.find("sigma(J*)"), std::string::npos) << text.out;
}

TEST_F(Cli, MapOfJStarSummarisesTheSigmaMinOfJStarOverTheGrid) {
  constexpr int kN = 8;
  const Result r = run(std::string("map --json --quantity J_star --axes 3,5 --resolution 8 --q ") +
                       kQ + " --out " + path("star.csv"));
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  testing::MujocoReference reference(testing::default_model_path(), "cam");
  double min = INFINITY;
  for (int a = 0; a < kN; ++a) {
    for (int b = 0; b < kN; ++b) {
      JointVector q = q_value();
      q[2] = -kPi + 2 * kPi * (a + 0.5) / kN;
      q[4] = -kPi + 2 * kPi * (b + 0.5) / kN;
      reference.set_state(Pose::identity(), q);
      min = std::min(min, Eigen::JacobiSVD<ArmJacobian>(reference.generalized_jacobian_mujoco())
                              .singularValues()(5));
    }
  }
  EXPECT_EQ(j["quantity"], "J_star");
  EXPECT_NEAR(j["min_sigma_J_star"].get<double>(), min, 1e-10);
  std::ifstream csv(path("star.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "theta3,theta5,sigma_min_J,sigma_min_J_plus,sigma_min_Gamma,sigma_min_J_star");
  EXPECT_EQ(run(std::string("map --quantity Jstar --axes 3,5 --resolution 4 --q ") + kQ).status, 2);
}

TEST_F(Cli, MapWritesCsvOfEveryCellAndALabelledSvg) {
  const Result r = run(std::string("map --axes 2,3 --resolution 5 --q ") + kQ + " --out " +
                       path("map.csv") + " --image " + path("map.svg"));
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream csv(path("map.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "theta2,theta3,sigma_min_J,sigma_min_J_plus,sigma_min_Gamma");
  int rows = 0;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 25);
  const std::string svg = slurp(path("map.svg"));
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("θ2 (rad)"), std::string::npos);
  EXPECT_NE(svg.find("σ_min(Γ)"), std::string::npos);
}

TEST_F(Cli, MapWritesAPngOfTheSameSizeAsItsSvg) {
  const std::string args = std::string("map --axes 3,5 --resolution 8 --q ") + kQ + " --image ";
  ASSERT_EQ(run(args + path("map.svg")).status, 0);
  const Result r = run(args + path("map.png"));
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string png = slurp(path("map.png"));
  ASSERT_GT(png.size(), 24u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(png.substr(12, 4), "IHDR");
  auto big_endian = [&](std::size_t at) {
    return (static_cast<unsigned char>(png[at]) << 24) |
           (static_cast<unsigned char>(png[at + 1]) << 16) |
           (static_cast<unsigned char>(png[at + 2]) << 8) | static_cast<unsigned char>(png[at + 3]);
  };
  // The raster is the SVG drawn at its own size: compare with the SVG's width and height.
  const std::string svg = slurp(path("map.svg"));
  auto attribute = [&](const std::string& name) {
    const std::size_t at = svg.find(" " + name + "=\"", svg.find("<svg"));
    return std::stod(svg.substr(at + name.size() + 3));
  };
  EXPECT_EQ(big_endian(16), static_cast<unsigned>(std::ceil(attribute("width"))));
  EXPECT_EQ(big_endian(20), static_cast<unsigned>(std::ceil(attribute("height"))));
}

TEST_F(Cli, MapRefusesAnImageFormatItCannotWrite) {
  const Result r =
      run(std::string("map --axes 3,5 --resolution 4 --q ") + kQ + " --image " + path("m.jpg"));
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(one_line(r.err)) << r.err;
  EXPECT_FALSE(std::filesystem::exists(path("m.jpg")));
}

TEST_F(Cli, MapWithBadInputWritesNoFile) {
  const Result r = run("map --axes 3,5 --resolution 10 --q 0,0,nan,0,0,0 --out " + path("m.csv") +
                       " --image " + path("m.svg"));
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(one_line(r.err)) << r.err;
  EXPECT_FALSE(std::filesystem::exists(path("m.csv")));
  EXPECT_FALSE(std::filesystem::exists(path("m.svg")));
}

TEST_F(Cli, MapRefusesTheSameAxisTwiceAndABadResolution) {
  EXPECT_EQ(run(std::string("map --axes 3,3 --resolution 10 --q ") + kQ).status, 2);
  EXPECT_EQ(run(std::string("map --axes 3,7 --resolution 10 --q ") + kQ).status, 2);
  const Result r = run(std::string("map --axes 3,5 --resolution 2.5 --q ") + kQ);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--resolution"), std::string::npos) << r.err;
}

// The published arms (tests/arms) through every ffsm command, as processes.

std::string joints_text(const JointVector& q) {
  std::string text;
  char buffer[40];
  for (int i = 0; i < q.size(); ++i) {
    std::snprintf(buffer, sizeof buffer, "%s%.17g", i ? "," : "", q[i]);
    text += buffer;
  }
  return text;
}

TEST_F(Cli, ConditioningOnEveryPublishedArmMatchesMujoco) {
  for (const char* arm : {"ur5e_free_flyer.xml", "iiwa14_free_flyer.xml", "gen3_free_flyer.xml",
                          "xarm7_free_flyer.xml"}) {
    testing::MujocoReference reference(testing::arm_path(arm), "cam");
    const int n = reference.model().joints();
    testing::RandomConfigurations random(5);
    const JointVector q = random.joints(n);
    const Result r =
        run("conditioning --json --model " + testing::arm_path(arm) + " --q " + joints_text(q));
    ASSERT_EQ(r.status, 0) << arm << ": " << r.err;
    const nlohmann::json j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["joints"].get<int>(), n) << arm;
    EXPECT_EQ(j["det_J"].is_null(), n != 6) << arm;
    // Independent: MuJoCo's mj_jacSite, rotated into the site frame, Jacobi SVD.
    reference.set_state(Pose::identity(), q);
    const Matrix3 r_et = reference.site_pose().rotation.transpose();
    const ArmJacobian world = reference.site_jacobian_world_aligned();
    Eigen::MatrixXd local(6, n);
    local.topRows(3) = r_et * world.topRows<3>();
    local.bottomRows(3) = r_et * world.bottomRows<3>();
    const Eigen::VectorXd s = Eigen::JacobiSVD<Eigen::MatrixXd>(local).singularValues();
    const double sigma_min = s(s.size() - 1);
    EXPECT_NEAR(j["sigma_min"]["J"].get<double>(), sigma_min, 1e-9 * sigma_min) << arm;
    EXPECT_EQ(j["sigma"]["J"].size(), static_cast<std::size_t>(std::min(6, n))) << arm;
    EXPECT_EQ(j["sigma"]["Gamma"].size(), 12u) << arm;
  }
}

TEST_F(Cli, WrongJointCountNamesTheExpectedCount) {
  const Result r =
      run("conditioning --model " + testing::arm_path("iiwa14_free_flyer.xml") + " --q " + kQ);
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(one_line(r.err)) << r.err;
  EXPECT_NE(r.err.find("--q: expected 7 comma-separated joint angles"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty());
}

TEST_F(Cli, MapOnASevenJointArmWritesNoMujocoLog) {
  const std::string csv = path("map.csv");
  const std::string args = "map --model " + testing::arm_path("gen3_free_flyer.xml") +
                           " --q 0.1,0.2,0.3,0.4,0.5,0.6,0.7 --joints 2,7 --resolution 8 --out " +
                           csv;
  const std::string before = std::filesystem::current_path().string();
  const Result r = run(args);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("theta2 x theta7"), std::string::npos) << r.out;
  EXPECT_FALSE(std::filesystem::exists(std::filesystem::path(before) / "MUJOCO_LOG.TXT"));
  // Not a terminal: --quiet changes nothing, on stdout or stderr.
  const Result quiet = run(args + " --quiet");
  EXPECT_EQ(quiet.out, r.out);
  EXPECT_EQ(quiet.err, r.err);
  EXPECT_TRUE(r.err.empty()) << r.err;
  // Row count: 8 × 8 cells plus the header.
  const std::string text = slurp(csv);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 65);
  const Result bad = run("map --model " + testing::arm_path("gen3_free_flyer.xml") +
                         " --q 0.1,0.2,0.3,0.4,0.5,0.6,0.7 --joints 2,8 --resolution 8");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("expected a joint number 1..7"), std::string::npos) << bad.err;
}

TEST_F(Cli, SweepIkAndFactorizeOnASevenJointArm) {
  const std::string model = " --model " + testing::arm_path("iiwa14_free_flyer.xml");
  const std::string q = " --q 0.1,-0.8,0.2,1.2,-0.3,0.9,0.1";
  const Result elbow = run("sweep --study elbow --json --elbow-joint 4 --points 21" + model + q);
  ASSERT_EQ(elbow.status, 0) << elbow.err;
  EXPECT_EQ(nlohmann::json::parse(elbow.out)["rows"].size(), 21u);
  const Result bend =
      run("sweep --study fixed-bend --json --elbow-joint 4" + model + q + " --every-length");
  ASSERT_EQ(bend.status, 0) << bend.err;

  const Result ik = run("ik --json --solver auto" + model +
                        " --from-q 0.1,-0.8,0.2,1.2,-0.3,0.9,0.1"
                        " --seed-q 0.2,-0.7,0.1,1.1,-0.2,1.0,0.0");
  // "auto" is not a solver name: refused with one line.
  EXPECT_EQ(ik.status, 2) << ik.err;
  const Result numerical =
      run("ik --json --solver numerical" + model +
          " --from-q 0.1,-0.8,0.2,1.2,-0.3,0.9,0.1 --seed-q 0.2,-0.7,0.1,1.1,-0.2,1.0,0.0");
  ASSERT_EQ(numerical.status, 0) << numerical.err;
  const nlohmann::json n = nlohmann::json::parse(numerical.out);
  EXPECT_TRUE(n["numerical"]["converged"].get<bool>()) << numerical.out;
  EXPECT_LT(n["numerical"]["fk_error"].get<double>(), 1e-9);
  EXPECT_EQ(n["numerical"]["q"].size(), 7u);
  const Result both = run("ik --json" + model + " --from-q 0.1,-0.8,0.2,1.2,-0.3,0.9,0.1");
  ASSERT_EQ(both.status, 0) << both.err;
  EXPECT_NE(nlohmann::json::parse(both.out)["closed_form"]["refused"].get<std::string>().find(
                "not a UR-family arm"),
            std::string::npos);

  const Result factorize = run("factorize" + model);
  EXPECT_EQ(factorize.status, 2);
  EXPECT_TRUE(one_line(factorize.err)) << factorize.err;
  EXPECT_NE(factorize.err.find("expected a 6-joint arm"), std::string::npos) << factorize.err;
}

}  // namespace
}  // namespace proofline::ffsm
