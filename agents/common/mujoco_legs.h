#pragma once
// The independent computing path, step 5: the two legs of the CoM-cancellation
// study on MuJoCo's quantities, one self-written MJCF per α (mujoco_mjcf_writer.h).
//
// Fixed-bend leg: the joint angles are held. Fixed-standoff leg: the camera pose
// (base frame) is held by this path's own DLS (mujoco_ik.h) with branch
// continuation: from α = 1 (seeded with the reference posture) outward to each grid
// point in steps of at most `max_alpha_step`, each solve seeded with the previous
// solution, so the arm stays on the branch of the reference posture.

#include <map>
#include <memory>
#include <vector>

#include "agents/common/leg_measurement.h"
#include "agents/common/mujoco_arm.h"
#include "agents/common/mujoco_ik.h"
#include "agents/common/mujoco_mjcf_writer.h"

namespace proofline::agents::mujoco_path {

/// The scaling family of one arm: its description and the mass law. The compiled
/// arm of each α is kept, so both legs share one compilation per grid point.
class MujocoFamily {
 public:
  /// The DH writer (mujoco_mjcf_writer.h): a DH-form model, links 2 and 3.
  MujocoFamily(ArmDescription arm, ScaledArmOptions options)
      : arm_(std::move(arm)), options_(std::move(options)) {}
  /// Any model: the live arm's compiled model edited in place (mujoco_scaled_model.h).
  MujocoFamily(const MujocoArm& live, ScaledArmOptions options)
      : live_(&live), options_(std::move(options)) {}
  /// The arm lengthened by α (once per α).
  MujocoArm& at(double alpha);
  const ScaledArmOptions& options() const { return options_; }
  /// "DH writer" or "in-place edit of the compiled model", for notes.
  const char* method() const;
  /// The joint whose |sin| the legs record (index; configurations.h elbow_joint_index).
  int elbow_joint() const { return elbow_joint_; }
  void set_elbow_joint(int joint) { elbow_joint_ = joint; }

 private:
  ArmDescription arm_;
  const MujocoArm* live_ = nullptr;  ///< set: in-place mode
  ScaledArmOptions options_;
  std::map<double, std::unique_ptr<MujocoArm>> compiled_;
  int elbow_joint_ = 2;
};

/// The family a job asks for: the DH writer when the model is DH form and the job
/// names neither `scaled_links` nor `frame` (the shipped numbers), else the in-place
/// edit of `live` with the job's scaled links.
MujocoFamily family_for_job(const Job& job, const MujocoArm& live, ScaledArmOptions options);

LegMeasurement fixed_bend_leg(MujocoFamily& family, const std::vector<double>& alphas,
                              const JointAngles& q);

struct StandoffOptions {
  double max_alpha_step = 0.25;
  DlsOptions dls;
};

/// \param target The camera pose held (base frame).
/// \param reference The posture that seeds the first solve at α = 1.
LegMeasurement fixed_standoff_leg(MujocoFamily& family, const std::vector<double>& alphas,
                                  const CameraPose& target, const JointAngles& reference,
                                  const StandoffOptions& options = {});

}  // namespace proofline::agents::mujoco_path
