// rdsl runtime: the geometry of the MoveIt executor's Cartesian motions (B3, B4), with Eigen.
//
// MoveIt's computeCartesianPath interpolates straight segments between the waypoints it is
// given (at most eef_step metres apart) and solves IK along them, returning the fraction of
// the path it could follow. What rdsl must give it is the waypoints: the target of a
// moveLinear or contactMove (one segment), points along the circle of a moveArc (the same
// circle and slerp as rdsl.backends.planning.paths.arc_path), the end of a moveRelative
// (E(E^-1(T) d), T the TCP pose where the previous motion ended), and, for a follower, the
// master's waypoints carried by the fixed relative pose X. Poses here are rdsl's TCP in the
// base frame; `link_pose` turns one into the pose of the link MoveIt sets targets on.
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "rdsl_runtime/transformation.hpp"
#include "rdsl_runtime/values.hpp"

namespace rdsl_rt {

constexpr double kArcToleranceM = 1e-4;     // paths.py ARC_TOLERANCE_M
constexpr double kPathMaxStepM = 0.005;     // B3: samples at most 5 mm ...
constexpr double kPathMaxAngleRad = 2.0 * (3.141592653589793 / 180.0);  // ... and 2 degrees

inline Pose compose(const Pose& a, const Pose& b) {
  Pose out;
  out.rotation = a.rotation * b.rotation;
  out.position = a.position + a.rotation * b.position;
  return out;
}

inline Pose inverse(const Pose& a) {
  Pose out;
  out.rotation = a.rotation.transpose();
  out.position = -(out.rotation * a.position);
  return out;
}

/// The rotation a fraction s of the way from r0 to r1 along the shortest great arc.
inline Eigen::Matrix3d slerp(const Eigen::Matrix3d& r0, const Eigen::Matrix3d& r1, double s) {
  const Eigen::Quaterniond q0(r0), q1(r1);
  return q0.slerp(s, q1).toRotationMatrix();
}

inline double rotation_angle(const Eigen::Matrix3d& r0, const Eigen::Matrix3d& r1) {
  return Eigen::AngleAxisd(r0.transpose() * r1).angle();
}

/// A pose from x y z (metres) roll pitch yaw (radians): a TCP offset or a setTool value in SI.
inline Pose pose_from_xyzrpy(const std::vector<double>& v) {
  Pose p;
  if (v.size() != 6) return p;
  p.position = Eigen::Vector3d(v[0], v[1], v[2]);
  p.rotation = (Eigen::AngleAxisd(v[5], Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(v[4], Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(v[3], Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  return p;
}

/// The pose of the link MoveIt sets targets on for a TCP pose `tcp`, where the TCP lies at
/// `tcp_in_link` in that link's frame (the configuration's offset composed with setTool).
inline Pose link_pose(const Pose& tcp, const Pose& tcp_in_link) {
  return compose(tcp, inverse(tcp_in_link));
}

/// B3 moveRelative: E(E^-1(T) * d), with T the TCP pose where the previous motion ended and
/// d the tool-frame displacement as written (metres, degrees).
/// E^-1 of a pose: position Q^T (x - t) / s, orientation Q^T X F^T (A5's map undone).
inline Pose unmapped(const Transformation& e, const Pose& p) {
  Pose out;
  out.position = e.orthogonal.transpose() * (p.position - e.translation) / e.scale;
  out.rotation = e.orthogonal.transpose() * p.rotation * e.right.transpose();
  return out;
}

inline Pose relative_target(Loc loc, const Pose& t, const Transformation& e, const CVector& d) {
  const Pose end = compose(unmapped(e, t), cvector_to_pose(d));
  return cvector_to_pose(apply(loc, e, pose_to_cvector(end)));
}

/// A fraction as a percentage that never rounds a failure up to 100% or down to 0%
/// (motions.py _percent).
inline std::string percent(double fraction) {
  double p = std::floor(fraction * 1000.0) / 10.0;
  if (fraction < 1.0 && p >= 100.0) p = 99.9;
  if (fraction > 0.0 && p <= 0.0) p = 0.1;
  char text[32];
  std::snprintf(text, sizeof text, "%g%%", p);
  return text;
}

inline std::string metres(const Eigen::Vector3d& p) {
  char text[96];
  std::snprintf(text, sizeof text, "[%.4g, %.4g, %.4g]", p(0), p(1), p(2));
  return text;
}

/// Waypoints of the circle arc from `start` through `via`'s position to `end` (paths.py
/// arc_path): positions on the circle, orientation by slerp start -> end; one waypoint per at
/// most 5 mm and 2 degrees, the last exactly `end`. Throws arc-collinear where no circle
/// passes through the three positions.
inline std::vector<Pose> arc_waypoints(Loc loc, const std::string& what, const Pose& start,
                                       const Eigen::Vector3d& via, const Pose& end) {
  const Eigen::Vector3d p0 = start.position, p1 = end.position;
  const Eigen::Vector3d a = via - p0, b = p1 - p0;
  const Eigen::Vector3d normal = a.cross(b);
  const double area = normal.norm();
  const double longest = std::max({a.norm(), b.norm(), (p1 - via).norm()});
  const double shortest = std::min({a.norm(), b.norm(), (p1 - via).norm()});
  if (shortest < kArcToleranceM || area / longest < kArcToleranceM) {
    fail(loc, "arc-collinear",
         what + ": no circle arc passes through the start " + metres(p0) + ", the via " +
             metres(via) + " and the end " + metres(p1) +
             " (metres): the points are collinear or two of them coincide");
  }
  const Eigen::Vector3d offset =
      (a.dot(a) * b - b.dot(b) * a).cross(normal) / (2.0 * area * area);
  const Eigen::Vector3d centre = p0 + offset;
  const double radius = offset.norm();
  const Eigen::Vector3d u = -offset / radius;
  const Eigen::Vector3d v = (normal / area).cross(u);
  double sweep = std::atan2((p1 - centre).dot(v), (p1 - centre).dot(u));
  if (sweep < 0) sweep += 2.0 * 3.141592653589793;
  const int n = std::max({1, static_cast<int>(std::ceil(radius * sweep / kPathMaxStepM - 1e-9)),
                          static_cast<int>(std::ceil(rotation_angle(start.rotation, end.rotation) /
                                                     kPathMaxAngleRad - 1e-9))});
  std::vector<Pose> out;
  for (int i = 1; i <= n; ++i) {
    const double s = static_cast<double>(i) / n;
    Pose p;
    p.rotation = slerp(start.rotation, end.rotation, s);
    p.position = centre + radius * (std::cos(s * sweep) * u + std::sin(s * sweep) * v);
    out.push_back(i == n ? end : p);
  }
  return out;
}

/// The straight path from `start` to `end` sampled at most 5 mm and 2 degrees apart (the
/// master's path a follower is carried along; one computeCartesianPath waypoint each, so the
/// two trajectories have corresponding points).
inline std::vector<Pose> straight_waypoints(const Pose& start, const Pose& end) {
  const int n = std::max({1, static_cast<int>(std::ceil((end.position - start.position).norm() /
                                                        kPathMaxStepM - 1e-9)),
                          static_cast<int>(std::ceil(rotation_angle(start.rotation, end.rotation) /
                                                     kPathMaxAngleRad - 1e-9))});
  std::vector<Pose> out;
  for (int i = 1; i <= n; ++i) {
    const double s = static_cast<double>(i) / n;
    Pose p;
    p.rotation = slerp(start.rotation, end.rotation, s);
    p.position = start.position + s * (end.position - start.position);
    out.push_back(i == n ? end : p);
  }
  return out;
}

/// The force along the motion: the component of the measured force (base frame) against the
/// direction of travel, so a contact pushing back on the tool counts (newtons, >= 0).
inline double force_along(const Eigen::Vector3d& force, const Eigen::Vector3d& direction) {
  const double length = direction.norm();
  if (length <= 0.0) return force.norm();
  return std::abs(force.dot(direction / length));
}

/// Whether `point` (base frame) lies inside the bounding box of an object at `pose` with full
/// extents `extents` (B5: the trace model treats every object as its bounding box).
inline bool inside_box(const Pose& pose, const Eigen::Vector3d& extents, const Eigen::Vector3d& point) {
  const Eigen::Vector3d local = pose.rotation.transpose() * (point - pose.position);
  for (int i = 0; i < 3; ++i) {
    if (std::abs(local(i)) > 0.5 * extents(i) + 1e-12) return false;
  }
  return true;
}

}  // namespace rdsl_rt
