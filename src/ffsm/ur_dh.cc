#include "src/ffsm/ur_dh.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace proofline::ffsm {
namespace {

constexpr double kTolerance = 1e-9;

std::string vector_text(const Vector3& v) {
  std::ostringstream out;
  out.precision(17);
  out << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return out.str();
}

// Splits Tz(d)·Tx(a)·Rx(α) into (d, a, α); `what` names the placement in errors.
void split_dh_row(const Pose& placement, const std::string& what, double& d, double& a,
                  double& alpha) {
  const Vector3& t = placement.translation;
  if (std::abs(t.y()) > kTolerance) {
    throw std::invalid_argument("DH form: expected " + what + " translation (a, 0, d), got " +
                                vector_text(t));
  }
  const Matrix3& r = placement.rotation;
  alpha = std::atan2(r(2, 1), r(1, 1));
  const Matrix3 rx = Eigen::AngleAxisd(alpha, Vector3::UnitX()).toRotationMatrix();
  if (!((r - rx).cwiseAbs().maxCoeff() <= kTolerance)) {
    throw std::invalid_argument("DH form: expected " + what +
                                " rotation about x only, got a rotation with x axis " +
                                vector_text(r.col(0)));
  }
  d = t.z();
  a = t.x();
}

}  // namespace

DhTable dh_table_from_model(const Model& model) {
  if (model.joints() != 6) {
    throw std::invalid_argument("expected 6 joints, got " + std::to_string(model.joints()));
  }
  DhTable table;
  table.mount = model.joint_placement[0];
  for (int i = 0; i < 6; ++i) {
    if ((model.joint_axis[i] - Vector3::UnitZ()).norm() > kTolerance) {
      throw std::invalid_argument("DH form: expected joint '" + model.joint_names[i] +
                                  "' axis (0, 0, 1), got " + vector_text(model.joint_axis[i]));
    }
  }
  for (int i = 0; i < 6; ++i) {
    const bool last = i == 5;
    const Pose& placement = last ? model.frame_placement : model.joint_placement[i + 1];
    const std::string what =
        last ? "frame '" + model.frame_name + "'" : "joint '" + model.joint_names[i + 1] + "'";
    split_dh_row(placement, what, table.d[i], table.a[i], table.alpha[i]);
  }
  return table;
}

}  // namespace proofline::ffsm
