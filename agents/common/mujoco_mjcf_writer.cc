#include "agents/common/mujoco_mjcf_writer.h"

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <cstring>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "src/common/error.h"

namespace proofline::agents::mujoco_path {
namespace {

// DH rows whose translation α multiplies (rows 2 and 3), i.e. links 2 and 3.
constexpr std::array<bool, 6> kScaledRow = {false, true, true, false, false, false};

std::string numbers(std::initializer_list<double> values) {
  std::ostringstream text;
  text << std::setprecision(17);
  bool first = true;
  for (double v : values) {
    if (!first) text << ' ';
    text << v;
    first = false;
  }
  return text.str();
}

std::string vector_text(const Eigen::Vector3d& v) { return numbers({v[0], v[1], v[2]}); }
std::string quat_text(const Eigen::Vector4d& q) { return numbers({q[0], q[1], q[2], q[3]}); }
std::string rotation_x_quat(double angle) {
  return numbers({std::cos(angle / 2.0), std::sin(angle / 2.0), 0.0, 0.0});
}

std::string inertial_text(const Inertial& inertial) {
  return "<inertial pos=\"" + vector_text(inertial.com) + "\" quat=\"" +
         quat_text(inertial.principal_quat) + "\" mass=\"" + numbers({inertial.mass}) +
         "\" diaginertia=\"" + vector_text(inertial.principal_inertia) + "\"/>";
}

// A scaled link: mass m·α^k, CoM α·com, a solid cylinder along the scaled segment.
std::string scaled_inertial_text(const Inertial& inertial, const Eigen::Vector3d& segment,
                                 double alpha, const ScaledArmOptions& options) {
  const double length = segment.norm();
  if (!(length > 0.0)) throw std::invalid_argument("expected a scaled link with a segment");
  const Eigen::Vector3d u = segment / length;
  const double mass = inertial.mass * std::pow(alpha, options.law.mass_exponent);
  const double radius = options.link_radius * std::pow(alpha, options.law.radius_exponent);
  const double cylinder_length = std::max(alpha * length, options.min_segment_length);
  const double axial = mass * radius * radius / 2.0;
  const double transverse =
      mass * (3.0 * radius * radius + cylinder_length * cylinder_length) / 12.0;
  const Eigen::Matrix3d inertia =
      axial * u * u.transpose() + transverse * (Eigen::Matrix3d::Identity() - u * u.transpose());
  return "<inertial pos=\"" + vector_text(alpha * inertial.com) + "\" mass=\"" + numbers({mass}) +
         "\" fullinertia=\"" +
         numbers({inertia(0, 0), inertia(1, 1), inertia(2, 2), inertia(0, 1), inertia(0, 2),
                  inertia(1, 2)}) +
         "\"/>";
}

}  // namespace

MassLawExponents mass_law_exponents(const std::string& name) {
  if (name == "fixed") return {0, 0};
  if (name == "linear") return {1, 0};
  if (name == "cubic") return {3, 1};
  throw InputError("expected a mass law (\"fixed\", \"linear\" or \"cubic\"), found \"" + name +
                   "\"");
}

std::string scaled_mjcf(const ArmDescription& arm, double alpha, const ScaledArmOptions& options) {
  if (!(alpha > 0.0) || !std::isfinite(alpha)) {
    throw std::invalid_argument("expected α > 0 and finite, got " + std::to_string(alpha));
  }
  Inertial base = arm.base;
  if (options.base_mass) {
    if (!(*options.base_mass > 0.0) || !std::isfinite(*options.base_mass)) {
      throw std::invalid_argument("expected a base mass > 0 and finite, got " +
                                  std::to_string(*options.base_mass));
    }
    base.principal_inertia *= *options.base_mass / base.mass;
    base.mass = *options.base_mass;
  }

  std::ostringstream xml;
  xml << "<mujoco model=\"scaled_arm\">\n"
      << "  <!-- written by the agents' MuJoCo path from " << arm.source << ", alpha "
      << numbers({alpha}) << " -->\n"
      << "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n"
      << "  <option gravity=\"0 0 0\"/>\n"
      // No geoms, contacts or constraints: MuJoCo's default sizes (a 10 MB stack, a
      // 500² constraint matrix) would cost more page faults than the whole computation.
      << "  <size nstack=\"10000\" njmax=\"1\" nconmax=\"1\"/>\n"
      << "  <worldbody>\n"
      << "    <body name=\"base\" pos=\"0 0 0\">\n"
      << "      <freejoint name=\"base_free\"/>\n"
      << "      " << inertial_text(base) << "\n";
  std::string indent = "      ";
  for (int i = 0; i < 6; ++i) {
    xml << indent << "<body name=\"link" << i + 1 << "\" pos=\"";
    if (i == 0) {
      xml << vector_text(arm.mount_position) << "\" quat=\"" << quat_text(arm.mount_quat);
    } else {
      const DhRow& row = arm.dh[i - 1];
      const double scale = kScaledRow[i - 1] ? alpha : 1.0;
      xml << numbers({scale * row.a, 0.0, scale * row.d}) << "\" quat=\""
          << rotation_x_quat(row.alpha);
    }
    xml << "\">\n";
    indent += "  ";
    xml << indent << "<joint name=\"joint" << i + 1 << "\" type=\"hinge\" axis=\"0 0 1\"/>\n";
    const DhRow& own_row = arm.dh[i];  // link i+1's segment is row i+1's translation
    if (kScaledRow[i]) {
      xml << indent
          << scaled_inertial_text(arm.links[i], Eigen::Vector3d(own_row.a, 0.0, own_row.d), alpha,
                                  options)
          << "\n";
    } else {
      xml << indent << inertial_text(arm.links[i]) << "\n";
    }
  }
  const DhRow& tip = arm.dh[5];
  xml << indent << "<site name=\"" << kCameraSite << "\" pos=\""
      << numbers({kScaledRow[5] ? alpha * tip.a : tip.a, 0.0, tip.d}) << "\" quat=\""
      << rotation_x_quat(tip.alpha) << "\"/>\n";
  for (int i = 5; i >= 0; --i) {
    indent.resize(indent.size() - 2);
    xml << indent << "</body>\n";
  }
  xml << "    </body>\n  </worldbody>\n</mujoco>\n";
  return xml.str();
}

}  // namespace proofline::agents::mujoco_path
