// The study on any robot (issue 14): every shipped claim runs decisively on a model
// file it has never seen, the default scaled_links reproduces the shipped numbers,
// the MuJoCo path's in-place scaling equals its DH writer, and the free-floating
// simulation check of J* can fail.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "agents/common/mujoco_arm.h"
#include "agents/common/mujoco_free_floating.h"
#include "src/claims/claim.h"
#include "src/claims/plan.h"
#include "tests/agents/agent_runner.h"
#include "tests/support/build_paths.h"
#include "tests/support/scratch_directory.h"

namespace proofline::agents::testing {
namespace {

namespace fs = std::filesystem;
using test_support::ScratchDirectory;

const char* const kSecondModel = "offset_arm_6r.xml";

std::string second_model_path() {
  return std::string(proofline::test_paths::source_dir()) + "/tests/ffsm/testdata/" + kSecondModel;
}

nlohmann::json read_json(const fs::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

// The claim with the second model named in its study, as a user would write it.
nlohmann::json on_second_model(nlohmann::json claim, const std::string& model = kSecondModel) {
  claim["study"]["model"] = model;
  claim["study"]["frame"] = "tool";
  claim["study"]["scaled_links"] = {"upper_arm", "forearm"};
  return claim;
}

double max_difference(const std::vector<double>& a, const std::vector<double>& b) {
  EXPECT_EQ(a.size(), b.size());
  double d = 0.0;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

TEST(SecondModel, EveryShippedClaimRunsDecisivelyWithNoError) {
  const ScratchDirectory scratch("any-model");
  const fs::path claims = fs::path(scratch.path()) / "claims";
  fs::create_directories(claims / "amendments");
  fs::copy_file(second_model_path(), claims / kSecondModel);
  int count = 0;
  const fs::path shipped = fs::path(proofline::test_paths::source_dir()) / "claims";
  for (const fs::directory_entry& entry : fs::directory_iterator(shipped)) {
    if (entry.path().extension() != ".json" || entry.path().stem() == "toy-growth") continue;
    std::ofstream(claims / entry.path().filename()) << on_second_model(read_json(entry.path()));
    ++count;
  }
  for (const fs::directory_entry& entry : fs::directory_iterator(shipped / "amendments")) {
    if (entry.path().extension() == ".json") {
      std::ofstream(claims / "amendments" / entry.path().filename())
          << on_second_model(read_json(entry.path()), std::string("../") + kSecondModel);
    } else {
      fs::copy_file(entry.path(), claims / "amendments" / entry.path().filename());
    }
  }
  ASSERT_GE(count, 12);

  const std::string out = (fs::path(scratch.path()) / "out").string();
  const AgentRun run = run_agent_args(
      "proofline", {"demo", "--claims", claims.string(), "--dir", out, "--jobs", "2"});
  ASSERT_EQ(run.exit_status, 0) << run.out << run.err;
  // The determinant study is the UR family's and refuses this arm: exactly the two
  // rebuilds of determinant-factorization are ERROR, with that reason (checked below).
  EXPECT_NE(run.out.find(" (2 ERROR)"), std::string::npos) << run.out;
  // Every job of the latest version of every claim measured what the rule needs: a
  // rebuild is CONFIRMED or BROKEN, or INCONCLUSIVE only because its (defined) numbers
  // fall between the frozen rule's two branches — never because a metric is missing or
  // undefined, and nothing is ERROR.
  // One more honest INCONCLUSIVE: where |sin θ3| has no interior peak on this arm,
  // nothing lies "beyond the peak", so ffsm-study reports the beyond_peak_ series as
  // null and the rule is undefined (agents/README.md, overfold).
  int decisive = 0, rebuilds = 0, no_peak = 0;
  for (const fs::directory_entry& entry : fs::directory_iterator(claims)) {
    if (entry.path().extension() != ".json") continue;
    const nlohmann::json document = read_json(entry.path());
    const std::string id = document.at("id");
    const bool ur_only = document.at("study").value("study", "") == "determinant";
    const AgentRun show =
        run_agent_args("proofline", {"show", id, "--ledger", out + "/proofline.db", "--json"});
    ASSERT_EQ(show.exit_status, 0) << show.err;
    const nlohmann::json& claim = show.document;
    int jobs = 0;
    for (const nlohmann::json& verdict : claim.at("verdicts")) {
      if (verdict.at("claim_version") != claim.at("version")) continue;
      ++jobs;
      const std::string v = verdict.at("verdict"), reason = verdict.at("reason");
      if (ur_only) {
        EXPECT_EQ(v, "ERROR") << id << ": " << reason;
        EXPECT_NE(reason.find("expected a six-joint UR-family arm"), std::string::npos) << reason;
        continue;
      }
      EXPECT_NE(v, "ERROR") << id << ": " << reason;
      if (verdict.at("role") != "rebuild") continue;
      ++rebuilds;
      if (v == "CONFIRMED" || v == "BROKEN") {
        ++decisive;
      } else if (reason.rfind("undefined: metric beyond_peak_", 0) == 0) {
        ++no_peak;
      } else {
        EXPECT_EQ(reason.rfind("neither branch holds", 0), 0u) << id << ": " << v << ": " << reason;
      }
    }
    EXPECT_GT(jobs, 0) << id << ": no verdict of version " << claim.at("version");
  }
  EXPECT_GE(rebuilds, 2 * (count - 1));
  RecordProperty("rebuilds", rebuilds);
  RecordProperty("decisive", decisive);
  RecordProperty("no_interior_peak", no_peak);
  EXPECT_LE(no_peak, 4);  // the two beyond-peak claims' two rebuilds
  // The frozen rules' gaps on this arm (README, "The study on your robot"): three
  // CoM-cancellation jobs, and elbow-parks-near-zero's MuJoCo run, whose median elbow
  // is still moving at t = 30 s (not "settled").
  EXPECT_GE(decisive, rebuilds - 4 - no_peak) << run.out;
}

// The determinant study is the UR family's: an arm outside it (the second model, not
// in DH form; the seven-joint iiwa 14) is refused by both engines in one line naming
// the model, exit status 2, nothing on stdout.
TEST(SecondModel, TheDeterminantStudyRefusesAnArmOutsideTheUrFamily) {
  const std::string iiwa =
      std::string(proofline::test_paths::source_dir()) + "/tests/arms/iiwa14_free_flyer.xml";
  for (const std::string& model : {second_model_path(), iiwa}) {
    for (const char* engine : {"ffsm", "mujoco"}) {
      nlohmann::json params = {
          {"study", "determinant"}, {"engine", engine}, {"alpha", {1.0, 1.2}}, {"samples", 50}};
      if (model != iiwa) params["frame"] = "tool";
      nlohmann::json job = job_with(params);
      job["model_path"] = model;
      const AgentRun run = run_agent_on("ffsm-study", job);
      EXPECT_EQ(run.exit_status, 2) << model << " " << engine << ": " << run.err;
      EXPECT_NE(run.err.find(model + ": expected a six-joint UR-family arm"), std::string::npos)
          << run.err;
      EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
      EXPECT_TRUE(run.out.empty()) << run.out;
    }
  }
}

// neutral-cause and elbow-constant read θ3 and θ5 as joints 3 and 5 of a six-joint
// arm: the iiwa 14 (seven joints) is refused in one line saying so, on both engines.
TEST(SecondModel, TheSixJointJournalStudiesRefuseASevenJointArm) {
  const std::string iiwa =
      std::string(proofline::test_paths::source_dir()) + "/tests/arms/iiwa14_free_flyer.xml";
  for (const char* study : {"neutral-cause", "elbow-constant"}) {
    for (const char* engine : {"ffsm", "mujoco"}) {
      const nlohmann::json params = {{"study", study},
                                     {"engine", engine},
                                     {"samples", 20},
                                     {"escape_deg", 20.0},
                                     {"walks", 5},
                                     {"walk_steps", 5},
                                     {"walk_step_rad", 0.05},
                                     {"posture", {0.0, -1.0, 0.3, -1.0, 1.2, 0.0, 0.3}},
                                     {"theta3_deg_min", -30},
                                     {"theta3_deg_max", 30},
                                     {"theta3_deg_step", 10},
                                     {"floor", 0.025}};
      nlohmann::json job = job_with(params);
      job["model_path"] = iiwa;
      const AgentRun run = run_agent_on("ffsm-study", job);
      EXPECT_EQ(run.exit_status, 2) << study << " " << engine << ": " << run.err;
      EXPECT_NE(run.err.find(iiwa + ": expected a six-joint arm"), std::string::npos) << run.err;
      EXPECT_NE(run.err.find("found 7 joints"), std::string::npos) << run.err;
      EXPECT_TRUE(run.out.empty()) << run.out;
    }
  }
}

TEST(SecondModel, TheFfsmAndMujocoEnginesAgreeOnItsGrid) {
  nlohmann::json params =
      on_second_model(read_json(std::string(proofline::test_paths::source_dir()) +
                                "/claims/free-floating-lengthening.json"))
          .at("study");
  params.erase("model");
  params["engine"] = "ffsm";
  nlohmann::json job = job_with(params);
  job["model_path"] = second_model_path();
  const AgentRun ffsm = run_agent_on("ffsm-study", job);
  job["params"]["engine"] = "mujoco";
  const AgentRun mujoco = run_agent_on("ffsm-study", job);
  ASSERT_EQ(ffsm.exit_status, 0) << ffsm.err;
  ASSERT_EQ(mujoco.exit_status, 0) << mujoco.err;
  for (const char* name : {"haircut_low", "haircut_high", "jv_bar_ratio", "sigma_star_low"}) {
    EXPECT_LT(max_difference(series_y(ffsm.document["metrics"], name),
                             series_y(mujoco.document["metrics"], name)),
              1e-9)
        << name;
  }
  for (const nlohmann::json& check : ffsm.document["checks"]) EXPECT_TRUE(check["passed"]) << check;
  for (const nlohmann::json& check : mujoco.document["checks"]) {
    EXPECT_TRUE(check["passed"]) << check;
  }
}

TEST(DefaultScaledLinks, ReproduceTheShippedNumbersExactly) {
  nlohmann::json params = shipped_params("com-cancellation", "rebuilds", 0);
  const AgentRun shipped = run_agent_on("rebuild-linear", job_with(params));
  params["scaled_links"] = {"link2", "link3"};
  const AgentRun named = run_agent_on("rebuild-linear", job_with(params));
  ASSERT_EQ(shipped.exit_status, 0) << shipped.err;
  ASSERT_EQ(named.exit_status, 0) << named.err;
  EXPECT_EQ(shipped.document["metrics"], named.document["metrics"]);
  params["scaled_links"] = {"link2"};
  const AgentRun other = run_agent_on("rebuild-linear", job_with(params));
  ASSERT_EQ(other.exit_status, 0) << other.err;
  EXPECT_NE(shipped.document["metrics"]["sigma_arm"], other.document["metrics"]["sigma_arm"]);
}

TEST(MujocoPath, InPlaceScalingEqualsTheDhWriterOnTheDefaultModel) {
  nlohmann::json params = shipped_params("haircut-band", "rebuilds", 1);
  const AgentRun writer = run_agent_on("ffsm-study", job_with(params));
  params["frame"] = "cam";  // naming the frame selects the in-place scaling
  const AgentRun in_place = run_agent_on("ffsm-study", job_with(params));
  ASSERT_EQ(writer.exit_status, 0) << writer.err;
  ASSERT_EQ(in_place.exit_status, 0) << in_place.err;
  for (const char* name : {"haircut_low", "haircut_high", "jv_bar_ratio"}) {
    EXPECT_LT(max_difference(series_y(writer.document["metrics"], name),
                             series_y(in_place.document["metrics"], name)),
              1e-13)
        << name;
  }
  // J* involves the rotational inertia: the writer recomputes the cylinder from
  // scratch, the in-place edit adds its change to the file's (rounded) inertia.
  EXPECT_LT(max_difference(series_y(writer.document["metrics"], "sigma_star_low"),
                           series_y(in_place.document["metrics"], "sigma_star_low")),
            1e-9);
}

TEST(MujocoPath, AnUnknownScaledLinkIsAnInputErrorNamingThePath) {
  nlohmann::json params = shipped_params("haircut-band", "rebuilds", 1);
  params["scaled_links"] = {"link2", "no_such_body"};
  const AgentRun run = run_agent_on("ffsm-study", job_with(params));
  EXPECT_EQ(run.exit_status, 2);
  EXPECT_NE(run.err.find("$.params.scaled_links[1]"), std::string::npos) << run.err;
}

TEST(FreeFloatingSimulation, AgreesWithJStarAndNotWithTheBareArmJacobian) {
  using namespace mujoco_path;
  const MujocoArm arm(compile_mjcf_file(default_model_path()), default_model_path());
  const JointAngles q{0.3, -1.1, 0.7, -0.6, 1.2, 0.2};
  const JointAngles qdot{0.2, -0.3, 0.4, 0.1, -0.2, 0.3};
  const FreeFloatingSimulation run = free_floating_simulation(arm, q, qdot);
  EXPECT_LT(run.relative_error, 1e-6);
  EXPECT_LT(run.momentum, 1e-9);
  EXPECT_GT(run.joint_speed, 0.1);
  // The same simulation judged against the bare-arm J (a fixed base) must disagree:
  // the check can fail. The base moves, so J·q̇ misses the base's share of the twist.
  MujocoArm probe(compile_mjcf_file(default_model_path()), default_model_path());
  CameraPose camera;
  Matrix6 J;
  probe.camera_and_jacobian(q, camera, J);
  const Matrix6 J_star = probe.generalized_jacobian(q);
  Eigen::Matrix<double, 6, 1> rates;
  for (int i = 0; i < 6; ++i) rates[i] = qdot[i];
  EXPECT_GT((J * rates - J_star * rates).norm() / (J_star * rates).norm(), 1e-3);
}

// lengthening-never-helps on the published KUKA iiwa 14 (seven joints), the arm copied
// into `dir` beside the claim; its rebuilds' standoffs still have the shipped six angles.
nlohmann::json iiwa_lengthening_claim(const fs::path& dir) {
  fs::copy_file(
      std::string(proofline::test_paths::source_dir()) + "/tests/arms/iiwa14_free_flyer.xml",
      dir / "iiwa14.xml");
  nlohmann::json claim = read_json(std::string(proofline::test_paths::source_dir()) +
                                   "/claims/lengthening-never-helps.json");
  claim["id"] = "iiwa-lengthening";
  claim["study"]["model"] = "iiwa14.xml";
  claim["study"]["scaled_links"] = {"link3", "link5"};
  claim["study"]["elbow_joint"] = "joint4";
  return claim;
}

// Registration checks the claim against its robot (src/claims/model_check.h): an
// impossible claim on a published seven-joint arm exits 2 with one line naming the
// JSON path, and nothing is appended (the ledger file is not even created).
struct Impossible {
  const char* what;
  const char* key;    // study key set to `value`
  const char* value;  // JSON
  const char* path;   // expected in the message
  const char* found;  // expected in the message
};

TEST(RegisterChecksTheModel, ImpossibleClaimsOnASevenJointArmAreRefused) {
  const ScratchDirectory scratch("register-model-check");
  const fs::path dir = scratch.path();
  nlohmann::json claim = iiwa_lengthening_claim(dir);
  const Impossible cases[] = {
      {"no such site", "frame", "\"tool\"", "$.study.frame", "'tool'"},
      {"no such body", "scaled_links", "[\"link3\", \"wing\"]", "$.study.scaled_links[1]",
       "'wing'"},
      {"a body off the chain", "scaled_links", "[\"base\"]", "$.study.scaled_links[0]", "'base'"},
      {"no such joint", "elbow_joint", "\"joint9\"", "$.study.elbow_joint", "joint9"},
      {"a six-angle posture", "standoffs", "[{\"q_ref\": [0, -1, 0.3, -1, 1.2, 0]}]",
       "$.study.standoffs[0].q_ref", "found 6"},
      {"a model that does not parse", "model", "\"broken.xml\"", "$.study.model", "broken.xml"},
  };
  std::ofstream(dir / "broken.xml") << "<mujoco><worldbody><body></mujoco>";
  for (const Impossible& c : cases) {
    nlohmann::json bad = claim;
    bad["study"][c.key] = nlohmann::json::parse(c.value);
    const fs::path file = dir / "claim.json";
    std::ofstream(file) << bad.dump(2);
    const std::string ledger = (dir / "ledger.db").string();
    const AgentRun run =
        run_agent_args("proofline", {"register", file.string(), "--ledger", ledger});
    EXPECT_EQ(run.exit_status, 2) << c.what << ": " << run.out << run.err;
    EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << c.what << ": " << run.err;
    EXPECT_NE(run.err.find(std::string(c.path) + ":"), std::string::npos)
        << c.what << ": " << run.err;
    EXPECT_NE(run.err.find(c.found), std::string::npos) << c.what << ": " << run.err;
    EXPECT_FALSE(fs::exists(ledger)) << c.what << ": a ledger was written";
  }
  // The possible claim registers.
  const std::vector<double> q_ref = {0.1, -0.8, 0.2, 1.2, -0.3, 0.9, 0.1};
  // Its shipped six-angle standoffs are refused too, at the agent's params.
  {
    const fs::path file = dir / "claim.json";
    std::ofstream(file) << claim.dump(2);
    const AgentRun run = run_agent_args(
        "proofline", {"register", file.string(), "--ledger", (dir / "ledger.db").string()});
    EXPECT_EQ(run.exit_status, 2) << run.err;
    EXPECT_NE(run.err.find("$.rebuilds[0].params.standoff.q_ref: expected 7 joint angles"),
              std::string::npos)
        << run.err;
  }
  for (nlohmann::json& rebuild : claim["rebuilds"]) rebuild["params"]["standoff"]["q_ref"] = q_ref;
  const fs::path file = dir / "claim.json";
  std::ofstream(file) << claim.dump(2);
  const AgentRun ok = run_agent_args(
      "proofline", {"register", file.string(), "--ledger", (dir / "ledger.db").string()});
  EXPECT_EQ(ok.exit_status, 0) << ok.out << ok.err;
}

// The new user's case: a scaling claim on a seven-joint arm (the published KUKA iiwa 14
// on a free-flying base), registered, run by every agent of its roster, reported —
// with no ERROR anywhere.
TEST(SevenJointArm, RegisterRunReportWithNoError) {
  const ScratchDirectory scratch("seven-joint");
  const fs::path dir = scratch.path();
  nlohmann::json claim = iiwa_lengthening_claim(dir);
  const std::vector<std::vector<double>> standoffs = {{0.1, -0.8, 0.2, 1.2, -0.3, 0.9, 0.1},
                                                      {0.4, -0.6, 0.5, 1.0, 0.2, 0.7, -0.3},
                                                      {-0.3, -1.0, -0.2, 1.4, 0.4, 1.1, 0.2}};
  for (std::size_t i = 0; i < claim["rebuilds"].size(); ++i) {
    claim["rebuilds"][i]["params"]["standoff"]["q_ref"] = standoffs[i % standoffs.size()];
  }
  const fs::path file = dir / "iiwa-lengthening.json";
  std::ofstream(file) << claim.dump(2);
  const std::string ledger = (dir / "proofline.db").string();

  const AgentRun reg = run_agent_args("proofline", {"register", file.string(), "--ledger", ledger});
  ASSERT_EQ(reg.exit_status, 0) << reg.out << reg.err;
  const AgentRun run =
      run_agent_args("proofline", {"run", "--all", "--jobs", "2", "--ledger", ledger});
  EXPECT_EQ(run.exit_status, 0) << run.out << run.err;
  const AgentRun show =
      run_agent_args("proofline", {"show", "iiwa-lengthening", "--ledger", ledger, "--json"});
  ASSERT_EQ(show.exit_status, 0) << show.err;
  int verdicts = 0;
  for (const nlohmann::json& verdict : show.document.at("verdicts")) {
    ++verdicts;
    EXPECT_NE(verdict.at("verdict"), "ERROR") << verdict.at("reason");
  }
  EXPECT_EQ(verdicts, static_cast<int>(claim["rebuilds"].size()));
  const std::string report = (dir / "CLAIMS.md").string();
  const AgentRun written =
      run_agent_args("proofline", {"report", "--ledger", ledger, "--output", report});
  ASSERT_EQ(written.exit_status, 0) << written.out << written.err;
  std::ifstream in(report);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find("iiwa-lengthening"), std::string::npos);
  EXPECT_EQ(text.str().find("ERROR"), std::string::npos) << text.str();
}

// Every q_ref in `value` cut or continued with 0.3 rad to `n` angles.
nlohmann::json with_postures_of_length(nlohmann::json value, std::size_t n) {
  if (value.is_object()) {
    for (auto& item : value.items()) {
      if (item.key() == "q_ref" && item.value().is_array()) {
        std::vector<double> q = item.value().get<std::vector<double>>();
        q.resize(n, 0.3);
        item.value() = q;
      } else {
        item.value() = with_postures_of_length(item.value(), n);
      }
    }
  } else if (value.is_array()) {
    for (auto& element : value) element = with_postures_of_length(element, n);
  }
  return value;
}

// One scaling claim per published arm (com-cancellation: three rebuilds and three
// skeptics, on src/ffsm and on MuJoCo) through every agent of its roster: no ERROR.
TEST(PublishedArms, EveryAgentRunsAScalingClaimOnEachArm) {
  struct Arm {
    const char* file;
    std::size_t joints;
    std::vector<std::string> scaled_links;
  };
  const Arm arms[] = {{"ur5e_free_flyer.xml", 6, {"upper_arm_link", "forearm_link"}},
                      {"iiwa14_free_flyer.xml", 7, {"link3", "link5"}},
                      {"gen3_free_flyer.xml", 7, {"half_arm_2_link", "spherical_wrist_1_link"}},
                      {"xarm7_free_flyer.xml", 7, {"link3", "link5"}}};
  const ScratchDirectory scratch("published-arms");
  const fs::path dir = scratch.path();
  const nlohmann::json shipped =
      read_json(std::string(proofline::test_paths::source_dir()) + "/claims/com-cancellation.json");
  const std::string ledger = (dir / "proofline.db").string();
  std::vector<std::string> ids;
  for (const Arm& arm : arms) {
    fs::copy_file(std::string(proofline::test_paths::source_dir()) + "/tests/arms/" + arm.file,
                  dir / arm.file);
    nlohmann::json claim = with_postures_of_length(shipped, arm.joints);
    const std::string name(arm.file);
    claim["id"] = "com-" + name.substr(0, name.find('_'));
    claim["study"]["model"] = arm.file;
    claim["study"]["scaled_links"] = arm.scaled_links;
    const fs::path file = dir / (claim["id"].get<std::string>() + ".json");
    std::ofstream(file) << claim.dump(2);
    const AgentRun reg =
        run_agent_args("proofline", {"register", file.string(), "--ledger", ledger});
    ASSERT_EQ(reg.exit_status, 0) << arm.file << ": " << reg.err;
    ids.push_back(claim["id"]);
  }
  const AgentRun run =
      run_agent_args("proofline", {"run", "--all", "--jobs", "2", "--ledger", ledger});
  EXPECT_EQ(run.exit_status, 0) << run.out << run.err;
  EXPECT_NE(run.out.find(" (0 ERROR)"), std::string::npos) << run.out;
  const std::size_t roster = shipped["rebuilds"].size() + shipped["skeptics"].size();
  for (const std::string& id : ids) {
    const AgentRun show = run_agent_args("proofline", {"show", id, "--ledger", ledger, "--json"});
    ASSERT_EQ(show.exit_status, 0) << show.err;
    std::size_t jobs = 0;
    for (const nlohmann::json& verdict : show.document.at("verdicts")) {
      ++jobs;
      EXPECT_NE(verdict.at("verdict"), "ERROR") << id << ": " << verdict.at("reason");
    }
    EXPECT_EQ(jobs, roster) << id;
  }
}

// No robot where none is asked: a claim with no study and no model plans jobs without a
// model file; a study alone means the default model.
TEST(NoRobot, AClaimWithoutStudyOrModelGetsNoModel) {
  nlohmann::json document = {{"id", "no-robot"},
                             {"title", "t"},
                             {"statement", "s"},
                             {"metrics", {{"y", "scalar"}}},
                             {"rule", {{"confirmed", "y > 1"}, {"broken", "y < 1"}}},
                             {"rebuilds", {{{"agent", "rebuild-linear"}}}},
                             {"skeptics", nlohmann::json::array()},
                             {"quorum", 1}};
  const std::string base = std::string(proofline::test_paths::source_dir()) + "/claims";
  claims::PlanOptions options = claims::embedded_model_options();
  options.tolerate_missing = true;  // the agent's location is not what is tested
  const claims::Claim bare = claims::claim_from_document(document, base + "/no-robot.json", base);
  const std::vector<claims::Job> jobs = claims::plan_jobs(bare, 1, options);
  ASSERT_EQ(jobs.size(), 1u);
  EXPECT_EQ(jobs[0].model_path, "");
  EXPECT_EQ(jobs[0].model_sha256, "");
  document["study"] = {{"alpha", {1.0, 2.0}}};
  const claims::Claim studied =
      claims::claim_from_document(document, base + "/no-robot.json", base);
  EXPECT_EQ(claims::plan_jobs(studied, 1, options)[0].model_sha256,
            claims::embedded_model_sha256());
}

}  // namespace
}  // namespace proofline::agents::testing
