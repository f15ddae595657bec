// rdsl runtime: Transformations as values (docs/language.md A5) and pose conversions (A4), with Eigen.
//
// The same numerics as rdsl.robots.transformation and rdsl.robots.poses, so target poses agree
// with the Python back ends within 1e-9: a Transformation is (s, Q, t, F) and maps a pose
// (p, R) to (s*Q*p + t, Q*R*F); `outer << inner` is (sA*sB, QA*QB, sA*QA*tB + tA, FB*FA);
// rotations by multiples of 90 degrees are exact; rpy angles are canonical (roll and yaw in
// (-pi, pi], pitch in [-pi/2, pi/2], roll 0 at gimbal lock).
#pragma once

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <string>

#include "rdsl_runtime/values.hpp"

namespace rdsl_rt {

constexpr double kPi = 3.141592653589793;
constexpr double kDegToRad = kPi / 180.0;  // Python's math.radians: x * (pi / 180)
constexpr double kRadToDeg = 180.0 / kPi;  // Python's math.degrees: x * (180 / pi)
constexpr double kGimbalEps = 1e-9;

using Pose6 = std::array<double, 6>;

struct Transformation {
  double scale = 1.0;
  Eigen::Matrix3d orthogonal = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Matrix3d right = Eigen::Matrix3d::Identity();

  static Transformation from_parts(double s, const std::array<double, 9>& q,
                                   const std::array<double, 3>& t,
                                   const std::array<double, 9>& f) {
    Transformation r;
    r.scale = s;
    for (int i = 0; i < 3; ++i) {
      r.translation(i) = t[static_cast<std::size_t>(i)];
      for (int j = 0; j < 3; ++j) {
        r.orthogonal(i, j) = q[static_cast<std::size_t>(3 * i + j)];
        r.right(i, j) = f[static_cast<std::size_t>(3 * i + j)];
      }
    }
    return r;
  }

  // The constructors of A5 and B5 as generated code writes constant transformations
  // (`Transformation::mirror_y()`), defined below with the functions they name.
  static Transformation mirror_x();
  static Transformation mirror_y();
  static Transformation mirror_z();
  static Transformation rotate_x(double degrees);
  static Transformation rotate_y(double degrees);
  static Transformation rotate_z(double degrees);
  static Transformation scaled(double factor);
  static Transformation translation_by(double x, double y, double z);
};

inline Transformation identity() { return Transformation{}; }

inline std::string describe(const Transformation& t) {
  return "Transformation(scale=" + format_g(t.scale) + ")";
}

/// `outer << inner`: inner first, then outer; a non-finite result is an error (as in Python).
inline Transformation compose(Loc loc, const Transformation& outer, const Transformation& inner) {
  Transformation r;
  r.scale = outer.scale * inner.scale;
  r.orthogonal = outer.orthogonal * inner.orthogonal;
  r.translation = outer.scale * (outer.orthogonal * inner.translation) + outer.translation;
  r.right = inner.right * outer.right;
  if (!(std::isfinite(r.scale) && r.scale > 0)) {
    fail(loc, "bad-transformation",
         "the composed Transformation is not valid: the scale of a Transformation must be > 0, "
         "got " + format_g(r.scale));
  }
  if (!r.translation.allFinite()) {
    fail(loc, "bad-transformation",
         "the composed Transformation is not valid: the translation must be finite");
  }
  return r;
}

// --- constructors -----------------------------------------------------------------------

inline Transformation translate(const CVector& v) {
  Transformation r;
  r.translation = Eigen::Vector3d(v.values[0], v.values[1], v.values[2]);
  return r;
}

inline bool translate_has_angles(const CVector& v) {
  return v.values[3] != 0.0 || v.values[4] != 0.0 || v.values[5] != 0.0;
}

inline Transformation scale(Loc loc, double s) {
  if (!(std::isfinite(s) && s > 0)) {
    fail(loc, "scale-not-positive",
         "Scale needs a factor greater than 0, found " + (s == 0 ? std::string("0") : format_g(s)));
  }
  Transformation r;
  r.scale = s;
  return r;
}

/// cos and sin of an angle in degrees, exact at multiples of 90 (Python's divmod by 90).
inline std::pair<double, double> cos_sin_degrees(Loc loc, double angle) {
  if (!std::isfinite(angle)) {
    fail(loc, "bad-transformation", "a rotation angle must be finite, got " + format_g(angle));
  }
  if (std::fmod(angle, 90.0) == 0.0) {
    double quarter = std::fmod(angle / 90.0, 4.0);
    if (quarter < 0) quarter += 4.0;
    switch (static_cast<int>(quarter)) {
      case 0: return {1.0, 0.0};
      case 1: return {0.0, 1.0};
      case 2: return {-1.0, 0.0};
      default: return {0.0, -1.0};
    }
  }
  const double radians = angle * kDegToRad;
  return {std::cos(radians), std::sin(radians)};
}

/// RotateX/Y/Z (axis 0, 1, 2) by `degrees`: a right-handed rotation about that axis.
inline Transformation rotate(Loc loc, int axis, double degrees) {
  const auto [c, s] = cos_sin_degrees(loc, degrees);
  int i = axis == 0 ? 1 : 0;
  int j = axis == 2 ? 1 : 2;
  if (axis == 1) std::swap(i, j);  // about Y the cyclic order is (z, x)
  Transformation r;
  r.orthogonal(i, i) = c;
  r.orthogonal(i, j) = -s;
  r.orthogonal(j, i) = s;
  r.orthogonal(j, j) = c;
  return r;
}

inline Transformation rotate(Loc loc, int axis, Int degrees) {
  return rotate(loc, axis, widen(degrees));
}
inline Transformation scale(Loc loc, Int s) { return scale(loc, widen(s)); }

/// MirrorX/Y/Z: the reflection in the plane orthogonal to that axis.
inline Transformation mirror(int axis) {
  Transformation r;
  r.orthogonal(axis, axis) = -1.0;
  r.right(axis, axis) = -1.0;
  return r;
}

// --- poses ------------------------------------------------------------------------------

inline Eigen::Matrix3d rot_x(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d m;
  m << 1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c;
  return m;
}
inline Eigen::Matrix3d rot_y(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d m;
  m << c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c;
  return m;
}
inline Eigen::Matrix3d rot_z(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d m;
  m << c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0;
  return m;
}

/// URDF rpy (radians) to a rotation: Rz(yaw) * Ry(pitch) * Rx(roll).
inline Eigen::Matrix3d rpy_to_matrix(double roll, double pitch, double yaw) {
  const Eigen::Matrix3d zy = rot_z(yaw) * rot_y(pitch);
  return zy * rot_x(roll);
}

inline double canonical_angle(double angle) { return angle <= -kPi + 1e-12 ? kPi : angle; }

/// A rotation to canonical URDF rpy (radians).
inline std::array<double, 3> matrix_to_rpy(const Eigen::Matrix3d& r) {
  const double cos_pitch = std::hypot(r(0, 0), r(1, 0));
  const double pitch = std::atan2(-r(2, 0), cos_pitch);
  if (cos_pitch < kGimbalEps) {
    return {0.0, pitch, canonical_angle(std::atan2(-r(0, 1), r(1, 1)))};
  }
  const double roll = std::atan2(r(2, 1), r(2, 2));
  const double yaw = std::atan2(r(1, 0), r(0, 0));
  return {canonical_angle(roll), pitch, canonical_angle(yaw)};
}

/// A pose as position and rotation (metres, a rotation matrix).
struct Pose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
};

inline Pose cvector_to_pose(const CVector& v) {
  Pose p;
  p.position = Eigen::Vector3d(v.values[0], v.values[1], v.values[2]);
  p.rotation = rpy_to_matrix(v.values[3] * kDegToRad, v.values[4] * kDegToRad,
                             v.values[5] * kDegToRad);
  return p;
}

inline CVector pose_to_cvector(const Pose& p) {
  const auto rpy = matrix_to_rpy(p.rotation);
  return CVector{{p.position(0), p.position(1), p.position(2), rpy[0] * kRadToDeg,
                  rpy[1] * kRadToDeg, rpy[2] * kRadToDeg}};
}

/// An SI pose (metres, canonical radians) as traces write it.
inline Pose6 pose_to_si(const Pose& p) {
  const auto rpy = matrix_to_rpy(p.rotation);
  return {p.position(0), p.position(1), p.position(2), rpy[0], rpy[1], rpy[2]};
}

inline bool all_finite(const CVector& v) {
  for (double x : v.values) {
    if (!std::isfinite(x)) return false;
  }
  return true;
}

inline std::string pose_list(const CVector& v) {
  std::string out = "[";
  for (std::size_t i = 0; i < 6; ++i) out += (i ? ", " : "") + format_g(v.values[i]);
  return out + "]";
}

/// Map a CVector by a Transformation: position s*Q*p + t, orientation Q*R*F (canonical rpy).
inline CVector apply(Loc loc, const Transformation& t, const CVector& v) {
  if (!all_finite(v)) {
    fail(loc, "unreachable-pose", "the pose " + pose_list(v) + " is not finite");
  }
  const Pose p = cvector_to_pose(v);
  Pose mapped;
  mapped.rotation = (t.orthogonal * p.rotation) * t.right;
  mapped.position = t.scale * (t.orthogonal * p.position) + t.translation;
  return pose_to_cvector(mapped);
}

// --- named constructors (constant transformations in generated code) --------------------

inline Transformation Transformation::mirror_x() { return rdsl_rt::mirror(0); }
inline Transformation Transformation::mirror_y() { return rdsl_rt::mirror(1); }
inline Transformation Transformation::mirror_z() { return rdsl_rt::mirror(2); }
inline Transformation Transformation::rotate_x(double degrees) { return rdsl_rt::rotate(Loc{}, 0, degrees); }
inline Transformation Transformation::rotate_y(double degrees) { return rdsl_rt::rotate(Loc{}, 1, degrees); }
inline Transformation Transformation::rotate_z(double degrees) { return rdsl_rt::rotate(Loc{}, 2, degrees); }
inline Transformation Transformation::scaled(double factor) { return rdsl_rt::scale(Loc{}, factor); }
inline Transformation Transformation::translation_by(double x, double y, double z) {
  return rdsl_rt::translate(CVector{{x, y, z, 0.0, 0.0, 0.0}});
}

/// `Pose p` (B5): the rigid map of the base frame onto the frame at p (metres, degrees).
inline Transformation pose_frame(Loc loc, const CVector& p) {
  if (!all_finite(p)) fail(loc, "bad-transformation", "Pose needs a finite CVector, got " + describe(p));
  const Pose frame = cvector_to_pose(p);
  Transformation r;
  r.orthogonal = frame.rotation;
  r.translation = frame.position;
  return r;
}

}  // namespace rdsl_rt
