// ffsm-study: see study.h.

#include "agents/common/agent_main.h"
#include "agents/ffsm_study/study.h"
#include "src/common/error.h"

namespace proofline::agents::study {
namespace {

Study parse_study(const Job& job) {
  const std::string name = job.string_param("study");
  if (name == "neutral") return Study::kNeutral;
  if (name == "determinant") return Study::kDeterminant;
  if (name == "elbow") return Study::kElbow;
  if (name == "overfold") return Study::kOverfold;
  if (name == "haircut" || name == "jvbar" || name == "free-floating") return Study::kGrid;
  if (name == "neutral-cause") return Study::kNeutralCause;
  if (name == "elbow-constant") return Study::kElbowConstant;
  job.fail_param("study",
                 "expected \"neutral\", \"determinant\", \"elbow\", "
                 "\"overfold\", \"haircut\", \"jvbar\", \"free-floating\", \"neutral-cause\" or "
                 "\"elbow-constant\", found \"" +
                     name + "\"");
}

Measurement measure(const Job& job) {
  const Study study = parse_study(job);
  const std::string engine = job.string_param("engine", "ffsm");
  Measurement out;
  if (engine == "ffsm") {
    out = measure_ffsm(job, study);
  } else if (engine == "mujoco") {
    out = measure_mujoco(job, study);
  } else {
    job.fail_param("engine", "expected \"ffsm\" or \"mujoco\", found \"" + engine + "\"");
  }
  out.notes["study"] = job.string_param("study");
  out.notes["engine"] = engine;
  return out;
}

}  // namespace
}  // namespace proofline::agents::study

int main(int argc, char** argv) {
  using namespace proofline::agents;
  return run_agent(
      argc, argv, {"ffsm-study", kAgentVersion},
      "ffsm-study: the neutral, determinant, elbow, overfold, haircut, jvbar, free-floating, "
      "neutral-cause and elbow-constant studies (params.study) on "
      "src/ffsm or on MuJoCo's own Jacobians (params.engine = ffsm | mujoco).",
      study::measure);
}
