// rdsl runtime: Cartesian paths of the Part B motions and how a chain follows them (B3, B4).
//
// A port of rdsl.backends.planning.paths, function for function (the same names, the same
// constants, the same messages), so that the C++ trace executor samples the same paths and
// solves them to the same joints (tests/backends/cpp/test_cpp_geometry.py compares them):
// - CartesianPath: the TCP's path of moveLinear, moveRelative, contactMove (straight_path:
//   position linear, orientation by slerp) and moveArc (arc_path: the circle through three
//   positions, orientation by slerp start -> end), as pose_at(s) for s in [0, 1];
// - sample_fractions: samples at most 5 mm and 2 degrees apart (B3);
// - solve_path: IK at every sample, each from the previous solution; a sample is feasible
//   within 1 mm and 1 degree, a joint moving more than 10 degrees (10 mm) between samples is
//   a jump; `fraction` is MoveIt's computeCartesianPath fraction;
// - follower_poses (B4), joint_line (moveTo), via_joint_path (moveVia).
// Units: metres and radians; poses 4x4 in the base frame; joints SI in JVector order.
// A change to paths.py is a change here.
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "rdsl_runtime/kinematics.hpp"
#include "rdsl_runtime/poses.hpp"

namespace rdsl_rt {

constexpr double kMaxStepM = 0.005;                         // 5 mm between checked samples
constexpr double kMaxAngleRad = 2.0 * (kPi / 180.0);        // 2 degrees between samples
constexpr double kPathPositionToleranceM = 1e-3;            // a sample is feasible within 1 mm
constexpr double kPathOrientationToleranceRad = 1.0 * (kPi / 180.0);  // ... and 1 degree
constexpr double kJumpRevoluteRad = 10.0 * (kPi / 180.0);   // a revolute jump: > 10 degrees
constexpr double kJumpPrismaticM = 0.010;                   // a prismatic jump: > 10 mm
constexpr double kArcToleranceM = 1e-4;  // arc points this close coincide / are collinear

/// Python's float `x % m` (the sign of m, not of x as fmod).
inline double python_mod(double x, double m) {
  double r = std::fmod(x, m);
  if (r != 0.0) {
    if ((r < 0.0) != (m < 0.0)) r += m;
  } else {
    r = std::copysign(0.0, m);
  }
  return r;
}

/// A TCP path from `start` to `end` (4x4 poses, metres), straight or a circle arc. For an
/// arc, `centre`, `radius`, the unit vectors `u` (centre -> start) and `v` (in the plane, 90
/// degrees ahead) and `sweep` (rad, in (0, 2 pi)) place the circle: the position at s is
/// centre + radius (cos(s sweep) u + sin(s sweep) v). The orientation is the slerp from
/// start to end in both kinds.
struct CartesianPath {
  Matrix4 start = Matrix4::Identity();
  Matrix4 end = Matrix4::Identity();
  bool arc = false;  // Python's kind == "arc" (else "straight")
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double radius = 0.0;
  Eigen::Vector3d u = Eigen::Vector3d::Zero();
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  double sweep = 0.0;

  /// The TCP position (m) at path fraction s (clamped into [0, 1]).
  Eigen::Vector3d position_at(double s) const {
    s = std::min(1.0, std::max(0.0, s));
    if (arc) {
      const double angle = s * sweep;
      const Eigen::Vector3d turned = std::cos(angle) * u + std::sin(angle) * v;
      return centre + radius * turned;
    }
    const Eigen::Vector3d p0 = position_of(start), p1 = position_of(end);
    const Eigen::Vector3d delta = p1 - p0;
    return p0 + s * delta;
  }

  /// The TCP pose (4x4) at path fraction s in [0, 1]: s = 0 is `start`, 1 is `end`.
  Matrix4 pose_at(double s) const {
    s = std::min(1.0, std::max(0.0, s));
    Matrix4 pose = Matrix4::Identity();
    pose.block<3, 3>(0, 0) = slerp(start.block<3, 3>(0, 0), end.block<3, 3>(0, 0), s);
    pose.block<3, 1>(0, 3) = position_at(s);
    if (s == 1.0 && !arc) pose.block<3, 1>(0, 3) = position_of(end);  // exactly the target
    return pose;
  }

  /// The length of the TCP's path, metres.
  double length() const {
    if (arc) return radius * sweep;
    return (position_of(end) - position_of(start)).norm();
  }

  /// The angle the TCP turns along the path, radians (in [0, pi]).
  double rotation() const {
    return angular_distance(start.block<3, 3>(0, 0), end.block<3, 3>(0, 0));
  }

  /// Whether the TCP keeps its orientation along the path (within 1e-12 rad).
  bool constant_orientation() const { return rotation() < 1e-12; }
};

/// The straight path from `start` to `end` (4x4): position linear, orientation slerp.
inline CartesianPath straight_path(const Matrix4& start, const Matrix4& end) {
  CartesianPath path;
  path.start = start;
  path.end = end;
  return path;
}

/// `[x, y, z]` with `.4g` (paths.py _describe).
inline std::string describe_point(const Eigen::Vector3d& p) {
  return "[" + g4(p[0]) + ", " + g4(p[1]) + ", " + g4(p[2]) + "]";
}

/// The circle arc from `start` through `via` (m) to `end` (4x4 poses); PlanningError
/// `arc-collinear` when the three positions are collinear or two of them coincide.
inline CartesianPath arc_path(const Matrix4& start, const Eigen::Vector3d& via,
                              const Matrix4& end) {
  const Eigen::Vector3d p0 = position_of(start), p1 = position_of(end);
  const Eigen::Vector3d a = via - p0, b = p1 - p0;
  const Eigen::Vector3d normal = a.cross(b);
  const double area = normal.norm();  // twice the triangle's area, m^2
  const double sides[3] = {a.norm(), b.norm(), (p1 - via).norm()};
  const double shortest = std::min({sides[0], sides[1], sides[2]});
  const double longest = std::max({sides[0], sides[1], sides[2]});
  if (shortest < kArcToleranceM || area / longest < kArcToleranceM) {
    throw PlanningError("no circle arc passes through the start " + describe_point(p0) +
                            ", the via " + describe_point(via) + " and the end " +
                            describe_point(p1) +
                            " (metres): the points are collinear or two of them coincide",
                        "arc-collinear");
  }
  const double aa = a.dot(a), bb = b.dot(b);
  const Eigen::Vector3d lever = aa * b - bb * a;
  const Eigen::Vector3d offset = lever.cross(normal) / (2.0 * area * area);
  CartesianPath path;
  path.start = start;
  path.end = end;
  path.arc = true;
  path.centre = p0 + offset;
  path.radius = offset.norm();
  path.u = -offset / path.radius;
  const Eigen::Vector3d w = normal / area;
  path.v = w.cross(path.u);
  const Eigen::Vector3d to_end = p1 - path.centre;
  path.sweep = python_mod(std::atan2(to_end.dot(path.v), to_end.dot(path.u)), 2 * kPi);
  return path;
}

/// Path fractions from 0 to 1 (both included), evenly spaced so that consecutive samples are
/// at most `max_step` metres (along the path) and `max_angle` radians apart.
inline std::vector<double> sample_fractions(const CartesianPath& path, double max_step = kMaxStepM,
                                            double max_angle = kMaxAngleRad) {
  const double by_length = std::ceil(path.length() / max_step - 1e-9);
  const double by_angle = std::ceil(path.rotation() / max_angle - 1e-9);
  const long n = static_cast<long>(std::max({1.0, by_length, by_angle}));
  std::vector<double> out;
  out.reserve(static_cast<std::size_t>(n) + 1);
  for (long i = 0; i < n; ++i) out.push_back(static_cast<double>(i) / static_cast<double>(n));
  out.push_back(1.0);
  return out;
}

/// Joint values along a path: `joints`, the solution at each feasible sample from the start
/// (SI, JVector order); `fraction`, the path fraction feasible before the first failure (1
/// when ok); `reason`, why it stopped ("" when ok).
struct PathSolution {
  std::vector<JointValues> joints;
  double fraction = 1.0;
  bool ok = true;
  std::string reason;
};

/// The description of the first joint that jumps from a to b, or "" (paths.py _jump).
inline std::string joint_jump(const ChainSolver& kin, const JointValues& a, const JointValues& b) {
  for (std::size_t k = 0; k < a.size(); ++k) {
    const ChainJoint& joint = kin.joint(k);
    const double delta = std::abs(b[k] - a[k]);
    if (joint.prismatic && delta > kJumpPrismaticM) {
      return "joint " + joint.name + " jumps " + fixed(delta * 1000, 1) + " mm";
    }
    if (!joint.prismatic && delta > kJumpRevoluteRad) {
      return "joint " + joint.name + " jumps " + fixed(delta * kRadToDeg, 1) + " degrees";
    }
  }
  return "";
}

/// Inverse kinematics of `kin` at every pose (4x4, of the chain's TCP link), in order, each
/// solved from the previous solution (the first from `seed`). `fractions`: the poses' path
/// fractions (empty: evenly spaced from 0 to 1); `rest`: where the redundancy is pulled
/// (nullptr: the previous solution). Stops at the first sample solved worse than 1 mm / 1
/// degree or reached by a jump; `fraction` is then that of the last feasible sample.
inline PathSolution solve_path(ChainSolver& kin, const std::vector<Matrix4>& poses,
                               const JointValues& seed, std::vector<double> fractions = {},
                               const JointValues* rest = nullptr) {
  const std::size_t count = poses.size();
  PathSolution out;
  if (count == 0) return out;
  if (fractions.empty()) {
    if (count == 1) {
      fractions = {0.0};
    } else {
      for (std::size_t i = 0; i < count; ++i) {
        fractions.push_back(static_cast<double>(i) / static_cast<double>(count - 1));
      }
    }
  }
  JointValues previous = seed;
  double fraction = 0.0;
  for (std::size_t index = 0; index < count; ++index) {
    const Matrix4& pose = poses[index];
    const IkResult result = kin.ik(position_of(pose), pose.block<3, 3>(0, 0), previous,
                                   rest == nullptr ? previous : *rest);
    const std::string where = fixed(100 * fractions[index], 0) + "% of the path";
    if (result.position_error > kPathPositionToleranceM ||
        result.orientation_error > kPathOrientationToleranceRad) {
      out.fraction = fraction;
      out.ok = false;
      out.reason = "at " + where + " the closest configuration found is " +
                   fixed(result.position_error * 1000, 1) + " mm and " +
                   fixed(result.orientation_error * kRadToDeg, 1) + " degrees away";
      return out;
    }
    const std::string jump = joint_jump(kin, previous, result.q);
    if (!jump.empty()) {
      out.fraction = fraction;
      out.ok = false;
      out.reason = jump + " at " + where;
      return out;
    }
    previous = result.q;
    out.joints.push_back(result.q);
    fraction = fractions[index];
  }
  out.fraction = 1.0;
  return out;
}

/// The follower's TCP poses along the master's (B4): pose(S) = pose(M) * X, X = `offset`.
inline std::vector<Matrix4> follower_poses(const std::vector<Matrix4>& master_poses,
                                           const Matrix4& offset) {
  std::vector<Matrix4> out;
  out.reserve(master_poses.size());
  for (const Matrix4& m : master_poses) out.push_back(m * offset);
  return out;
}

/// The joint-space straight line from start to end, sampled so that no joint moves more than
/// `max_step` (rad or m) between samples; both ends included.
inline std::vector<JointValues> joint_line(const JointValues& start, const JointValues& end,
                                           double max_step = kMaxAngleRad) {
  double span = 0.0;
  for (std::size_t k = 0; k < start.size(); ++k) span = std::max(span, std::abs(end[k] - start[k]));
  const long n = static_cast<long>(std::max(1.0, std::ceil(span / max_step - 1e-9)));
  std::vector<JointValues> out;
  out.reserve(static_cast<std::size_t>(n) + 1);
  for (long i = 0; i < n; ++i) {
    const double f = static_cast<double>(i) / static_cast<double>(n);
    JointValues q(start.size());
    for (std::size_t k = 0; k < start.size(); ++k) q[k] = start[k] + (end[k] - start[k]) * f;
    out.push_back(std::move(q));
  }
  out.push_back(end);
  return out;
}

/// `moveVia` (B3): the joint-space path from `seed` through the IK solution of each via (4x4
/// poses of the TCP link) to that of `end_pose`, each solved from the previous; `joints` are
/// the joint lines between consecutive solutions; `fraction` counts the targets reached.
inline PathSolution via_joint_path(ChainSolver& kin, const std::vector<Matrix4>& via_poses,
                                   const Matrix4& end_pose, const JointValues& seed,
                                   const JointValues* rest = nullptr) {
  std::vector<Matrix4> targets = via_poses;
  targets.push_back(end_pose);
  JointValues previous = seed;
  PathSolution out;
  out.joints.push_back(previous);
  for (std::size_t index = 0; index < targets.size(); ++index) {
    const Matrix4& pose = targets[index];
    const IkResult result = kin.ik(position_of(pose), pose.block<3, 3>(0, 0), previous,
                                   rest == nullptr ? previous : *rest);
    if (!result.ok) {
      const std::string what =
          index == targets.size() - 1 ? "the end" : "via " + std::to_string(index + 1);
      out.fraction = static_cast<double>(index) / static_cast<double>(targets.size());
      out.ok = false;
      out.reason = what + " is not reachable: the closest configuration found is " +
                   fixed(result.position_error * 1000, 1) + " mm and " +
                   fixed(result.orientation_error * kRadToDeg, 1) + " degrees away";
      return out;
    }
    const std::vector<JointValues> line = joint_line(previous, result.q);
    out.joints.insert(out.joints.end(), line.begin() + 1, line.end());
    previous = result.q;
  }
  return out;
}

}  // namespace rdsl_rt
