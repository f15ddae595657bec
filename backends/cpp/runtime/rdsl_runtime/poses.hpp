// rdsl runtime: poses as 4x4 matrices, the Part B geometry's common ground (trace executor).
//
// Ports of rdsl.ir.poses (cvector_to_matrix, matrix_to_si, matrix_to_cvector,
// angular_distance), of rdsl.ir.transformation (apply_pose, inverse), of pinocchio's exp3 (the
// log3 is kinematics.hpp's) and of the `setTool` offsets of backends/planning/cartesian.py
// (tool_matrix, tool_inverse). Units: metres and radians; a pose is a 4x4 homogeneous matrix
// in the robot's base frame, as in the Python trace model, so the ports read line by line.
#pragma once

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "rdsl_runtime/kinematics.hpp"
#include "rdsl_runtime/transformation.hpp"

namespace rdsl_rt {

using Matrix4 = Eigen::Matrix4d;
using JointValues = std::vector<double>;  // one chain's joints, JVector order, SI

/// A motion that cannot be planned (Python's PlanningError): `code` is the diagnostic code;
/// the message names the offending value, not the motion (the caller prefixes
/// `motion.describe() + ": "`, as the Python recorder does).
struct PlanningError : std::exception {
  std::string message;
  std::string code;
  PlanningError(std::string m, std::string c = "planning-failed")
      : message(std::move(m)), code(std::move(c)) {}
  const char* what() const noexcept override { return message.c_str(); }
};

/// A CVector (metres, degrees) as a 4x4 pose (rdsl.ir.poses.cvector_to_matrix).
inline Matrix4 cvector_to_matrix(const CVector& v) {
  const Pose p = cvector_to_pose(v);
  Matrix4 m = Matrix4::Identity();
  m.block<3, 3>(0, 0) = p.rotation;
  m.block<3, 1>(0, 3) = p.position;
  return m;
}

/// A 4x4 pose as an SI pose (metres, canonical radians), as traces write it.
inline Pose6 matrix_to_si(const Matrix4& m) {
  const auto rpy = matrix_to_rpy(m.block<3, 3>(0, 0));
  return {m(0, 3), m(1, 3), m(2, 3), rpy[0], rpy[1], rpy[2]};
}

/// A 4x4 pose as a CVector (metres, canonical degrees).
inline CVector matrix_to_cvector(const Matrix4& m) {
  const auto rpy = matrix_to_rpy(m.block<3, 3>(0, 0));
  return CVector{{m(0, 3), m(1, 3), m(2, 3), rpy[0] * kRadToDeg, rpy[1] * kRadToDeg,
                  rpy[2] * kRadToDeg}};
}

/// The position (metres) of a 4x4 pose.
inline Eigen::Vector3d position_of(const Matrix4& m) { return m.block<3, 1>(0, 3); }

/// The angle (radians, in [0, pi]) of the rotation taking `a` to `b` (rdsl.ir.poses).
inline double angular_distance(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  const Eigen::Matrix3d r = a.transpose() * b;
  const double sin_part = 0.5 * std::hypot(r(2, 1) - r(1, 2), r(0, 2) - r(2, 0),
                                           r(1, 0) - r(0, 1));
  const double cos_part = 0.5 * (r.trace() - 1.0);
  return std::atan2(sin_part, cos_part);
}

/// pinocchio's exp3: the rotation of a rotation vector (radians).
inline Eigen::Matrix3d exp3(const Eigen::Vector3d& v) {
  const double eps = std::numeric_limits<double>::epsilon();
  const double t2 = v.squaredNorm() + eps * eps;
  const double t = std::sqrt(t2);
  double ct = std::cos(t);
  const double st = std::sin(t);
  const double precision = std::pow(eps, 1.0 / 4.0);  // TaylorSeriesExpansion::precision<3>
  const double alpha_vxvx = t > precision ? (1 - ct) / t2 : 0.5 - t2 / 24;
  const double alpha_vx = t > precision ? st / t : 1.0 - t2 / 6;
  Eigen::Matrix3d res = alpha_vxvx * v * v.transpose();
  res(0, 1) -= alpha_vx * v[2];
  res(1, 0) += alpha_vx * v[2];
  res(0, 2) += alpha_vx * v[1];
  res(2, 0) -= alpha_vx * v[1];
  res(1, 2) -= alpha_vx * v[0];
  res(2, 1) += alpha_vx * v[0];
  ct = t > precision ? ct : 1.0 - t2 / 2;
  res.diagonal().array() += ct;
  return res;
}

/// The rotation a fraction s of the way from r0 to r1 on the shortest great arc (paths.py).
inline Eigen::Matrix3d slerp(const Eigen::Matrix3d& r0, const Eigen::Matrix3d& r1, double s) {
  const Eigen::Matrix3d relative = r0.transpose() * r1;
  const Eigen::Vector3d omega = kinematics_detail::log3(relative);
  const Eigen::Vector3d scaled = s * omega;
  return r0 * exp3(scaled);
}

/// Map a 4x4 pose by a Transformation: position s*Q*p + t, orientation Q*R*F
/// (rdsl.ir.transformation.apply_pose).
inline Matrix4 apply_pose(const Transformation& t, const Matrix4& pose) {
  Matrix4 out = Matrix4::Identity();
  const Eigen::Matrix3d qr = t.orthogonal * pose.block<3, 3>(0, 0);
  out.block<3, 3>(0, 0) = qr * t.right;
  const Eigen::Vector3d q_p = t.orthogonal * pose.block<3, 1>(0, 3);
  for (int i = 0; i < 3; ++i) out(i, 3) = t.scale * q_p[i] + t.translation[i];
  return out;
}

/// The Transformation that undoes `t` (rdsl.ir.transformation.Transformation.inverse).
inline Transformation inverse(const Transformation& t) {
  Transformation r;
  r.scale = 1.0 / t.scale;
  r.orthogonal = t.orthogonal.transpose();
  const Eigen::Vector3d x = r.orthogonal * t.translation;
  r.translation = Eigen::Vector3d(-x[0] / t.scale, -x[1] / t.scale, -x[2] / t.scale);
  r.right = t.right.transpose();
  return r;
}

/// The inverse of a rigid 4x4 pose (R^T, -R^T p): where Python writes np.linalg.inv(pose)
/// of a pose (they agree to rounding).
inline Matrix4 rigid_inverse(const Matrix4& pose) {
  Matrix4 out = Matrix4::Identity();
  const Eigen::Matrix3d rt = pose.block<3, 3>(0, 0).transpose();
  out.block<3, 3>(0, 0) = rt;
  out.block<3, 1>(0, 3) = -(rt * pose.block<3, 1>(0, 3));
  return out;
}

/// The `setTool` offset t as a 4x4 pose: TCP = end-effector link frame * t (cartesian.py).
inline Matrix4 tool_matrix(const std::optional<CVector>& tool) {
  return tool ? cvector_to_matrix(*tool) : Matrix4(Matrix4::Identity());
}

/// t^-1: the link frame of a TCP pose P is P * t^-1 (cartesian.py tool_inverse).
inline Matrix4 tool_inverse(const std::optional<CVector>& tool) {
  if (!tool) return Matrix4::Identity();
  return rigid_inverse(cvector_to_matrix(*tool));
}

/// The pose (4x4) of the chain's TCP link at JVector `q` (SI): ChainKinematics.fk.
inline Matrix4 fk_pose(ChainSolver& kin, const JointValues& q) {
  Eigen::Vector3d position;
  Eigen::Matrix3d rotation;
  kin.fk(q, position, rotation);
  Matrix4 m = Matrix4::Identity();
  m.block<3, 3>(0, 0) = rotation;
  m.block<3, 1>(0, 3) = position;
  return m;
}

/// Python's `f"{x:.{digits}f}"` (printf's %.*f rounds the same way: exactly).
inline std::string fixed(double x, int digits) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, x);
  return buffer;
}

/// Python's `f"{x:.4g}"`.
inline std::string g4(double x) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.4g", x);
  return buffer;
}

/// Python's `repr(x)` of a float: the shortest digits that read back as x, in fixed
/// notation when the decimal point falls within 16 digits (`0.0001`, `180.0`), else with an
/// exponent of at least two digits (`1e-05`, `1e+16`); `inf`, `-inf`, `nan`.
inline std::string python_repr(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  if (x == 0.0) return std::signbit(x) ? "-0.0" : "0.0";
  char buffer[64];
  for (int precision = 0; precision <= 17; ++precision) {
    std::snprintf(buffer, sizeof buffer, "%.*e", precision, x);
    if (std::strtod(buffer, nullptr) == x) break;
  }
  // buffer: [-]d[.ddd]e[+-]XX
  std::string text(buffer);
  const std::size_t e = text.find('e');
  const int exponent = std::atoi(text.c_str() + e + 1);
  std::string sign, digits;
  for (std::size_t i = 0; i < e; ++i) {
    if (text[i] == '-') {
      sign = "-";
    } else if (text[i] != '.') {
      digits += text[i];
    }
  }
  while (digits.size() > 1 && digits.back() == '0') digits.pop_back();
  const int point = exponent + 1;  // the decimal point after this many digits
  if (point > -4 && point <= 16) {
    if (point <= 0) return sign + "0." + std::string(static_cast<std::size_t>(-point), '0') + digits;
    if (static_cast<std::size_t>(point) >= digits.size()) {
      return sign + digits + std::string(static_cast<std::size_t>(point) - digits.size(), '0') +
             ".0";
    }
    return sign + digits.substr(0, static_cast<std::size_t>(point)) + "." +
           digits.substr(static_cast<std::size_t>(point));
  }
  std::string mantissa = digits.substr(0, 1);
  if (digits.size() > 1) mantissa += "." + digits.substr(1);
  char power[16];
  std::snprintf(power, sizeof power, "e%c%02d", exponent < 0 ? '-' : '+', std::abs(exponent));
  return sign + mantissa + power;
}

}  // namespace rdsl_rt
