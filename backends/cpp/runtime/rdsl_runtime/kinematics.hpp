// rdsl runtime: forward and inverse kinematics of a chain (the trace executor, with Eigen).
//
// A port of rdsl.robots.kinematics.ChainKinematics (fk, ik) and of the pinocchio functions it
// calls (forward kinematics, the frame Jacobian in LOCAL_WORLD_ALIGNED, log3), step for step,
// so that the joint targets agree with the Python back ends (tests: within 1e-6 rad; in
// practice to rounding). The inverse kinematics is a damped least-squares iteration on the
// 6-D error [position; orientation] with damping 1e-6 + damping_gain * |e|^2; a joint at a
// limit that the step pushes further out is taken out of the step; the redundancy is pulled
// toward `rest` in the task's null space; a step is at most max_step per joint; an attempt
// stops after 10 steps that do not reduce the error by 2 %. Attempts start from the seed,
// the rest (if different) and then the chain's fixed restart seeds; the first attempt within
// 0.1 mm and 0.1 degree wins, else the closest one (position error + 0.1 * angle).
// A change to the Python solver is a change here (backends/planning/cartesian.py says so).
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "rdsl_runtime/chain.hpp"
#include "rdsl_runtime/transformation.hpp"  // kPi

namespace rdsl_rt {

constexpr double kIkPositionTolerance = 1e-4;                      // 0.1 mm
constexpr double kIkOrientationTolerance = 0.1 * (3.141592653589793 / 180.0);  // 0.1 degree

struct IkResult {
  std::vector<double> q;  // JVector order, SI
  double position_error;  // metres
  double orientation_error;  // radians
  bool ok;
};

namespace kinematics_detail {

/// A 6 x n matrix as its n columns (a Jacobian; the right-hand sides of a solve): plain
/// loops, not Eigen's dynamic-size products, whose templates triple the compile time.
using Column6 = std::array<double, 6>;
using Columns = std::vector<Column6>;

inline Eigen::Matrix3d matrix3(const std::array<double, 9>& m) {
  Eigen::Matrix3d r;
  r << m[0], m[1], m[2], m[3], m[4], m[5], m[6], m[7], m[8];
  return r;
}

inline Eigen::Vector3d vector3(const std::array<double, 3>& v) {
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

/// A placement: rotation and translation (pinocchio's SE3).
struct Se3 {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
};

inline Se3 operator*(const Se3& a, const Se3& b) {
  Se3 out;
  out.rotation = a.rotation * b.rotation;
  out.translation = a.translation + a.rotation * b.translation;
  return out;
}

/// The motion of a joint by `q` (pinocchio's JointModelR{X,Y,Z}, RevoluteUnaligned,
/// P{X,Y,Z}, PrismaticUnaligned).
inline Se3 joint_motion(const ChainJoint& j, double q) {
  Se3 m;
  if (j.prismatic) {
    m.translation = q * vector3(j.axis);
    return m;
  }
  const double s = std::sin(q), c = std::cos(q);
  const double x = j.axis[0], y = j.axis[1], z = j.axis[2];
  if (x == 1.0 && y == 0.0 && z == 0.0) {
    m.rotation << 1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c;
  } else if (x == 0.0 && y == 1.0 && z == 0.0) {
    m.rotation << c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c;
  } else if (x == 0.0 && y == 0.0 && z == 1.0) {
    m.rotation << c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0;
  } else {  // pinocchio's toRotationMatrix(axis, cos, sin)
    const double c1 = 1.0 - c;
    const double xy = x * y * c1, xz = x * z * c1, yz = y * z * c1;
    m.rotation << c + x * x * c1, xy - s * z, xz + s * y,  //
        xy + s * z, c + y * y * c1, yz - s * x,            //
        xz - s * y, yz + s * x, c + z * z * c1;
  }
  return m;
}

/// pinocchio's renormalize_rotation_matrix.
inline Eigen::Matrix3d renormalized(const Eigen::Matrix3d& r) {
  Eigen::Matrix3d out;
  out.col(0) = r.col(0) / r.col(0).norm();
  out.col(1) = r.col(1) / r.col(1).norm();
  out.col(2) = out.col(0).cross(out.col(1));
  out.col(0) = out.col(1).cross(out.col(2));
  return out;
}

/// pinocchio's internal::compute_theta_axis<i0>.
inline void theta_axis(int i0, double val, const Eigen::Matrix3d& r, double& angle,
                       Eigen::Vector3d& axis) {
  const double eps = std::numeric_limits<double>::epsilon();
  const int i1 = (i0 + 1) % 3, i2 = (i0 + 2) % 3;
  const double s = std::sqrt(val + eps + eps * eps) * (r(i2, i1) >= r(i1, i2) ? 1.0 : -1.0);
  axis[i0] = s / 2.0;
  axis[i1] = 1.0 / (2.0 * s) * (r(i1, i0) + r(i0, i1));
  axis[i2] = 1.0 / (2.0 * s) * (r(i2, i0) + r(i0, i2));
  const double w = 1.0 / (2.0 * s) * (r(i2, i1) - r(i1, i2));
  const double axis_norm = axis.norm();
  angle = 2.0 * std::atan2(axis_norm, w);
  axis /= axis_norm;
}

/// pinocchio's log3: the rotation vector of a rotation matrix (radians).
inline Eigen::Vector3d log3(const Eigen::Matrix3d& r_in) {
  const double eps = std::numeric_limits<double>::epsilon();
  const double pi = 3.141592653589793;
  const Eigen::Matrix3d r = renormalized(r_in);
  const double tr = r.trace();
  const double cos_value = (tr - 1.0) / 2.0;
  const double prec = std::pow(eps, 1.0 / 3.0);  // TaylorSeriesExpansion::precision<2>
  Eigen::Vector3d val;
  val.array() = 2.0 * r.diagonal().array() - tr + 1.0;
  Eigen::Vector3d axis0, axis1, axis2;
  double theta0 = 0, theta1 = 0, theta2 = 0;
  theta_axis(0, val[0], r, theta0, axis0);
  theta_axis(1, val[1], r, theta1, axis1);
  theta_axis(2, val[2], r, theta2, axis2);
  const bool first = val[0] >= val[1];
  const double theta_singular = first ? (val[0] >= val[2] ? theta0 : theta2)
                                      : (val[1] >= val[2] ? theta1 : theta2);
  const Eigen::Vector3d axis_singular = first ? (val[0] >= val[2] ? axis0 : axis2)
                                              : (val[1] >= val[2] ? axis1 : axis2);
  const double acos_expansion = std::sqrt(2.0 * (1.0 - cos_value) + eps * eps);
  const double theta_nominal =
      tr <= 3.0 - prec ? (tr >= -1.0 + prec ? std::acos(cos_value) : pi - acos_expansion)
                       : acos_expansion;
  const Eigen::Vector3d antisymmetric(0.5 * (r(2, 1) - r(1, 2)), 0.5 * (r(0, 2) - r(2, 0)),
                                      0.5 * (r(1, 0) - r(0, 1)));
  const double n2 = antisymmetric.squaredNorm();
  const double t = theta_nominal >= prec ? theta_nominal / std::sin(theta_nominal)
                                         : 1.0 + n2 / 6.0 + n2 * n2 * 3.0 / 40.0;
  if (cos_value >= -1.0 + prec) return t * antisymmetric;
  return theta_singular * axis_singular;
}

/// Solve a x = b for a 6x6 `a` (row-major) and the columns `b`, in place, by Gaussian
/// elimination with partial pivoting: numpy's solve (LAPACK dgesv) is the same algorithm,
/// so the two agree to rounding.
inline void solve6(std::array<std::array<double, 6>, 6> a, Columns& b) {
  for (int k = 0; k < 6; ++k) {
    int pivot = k;
    for (int i = k + 1; i < 6; ++i) {
      if (std::abs(a[i][k]) > std::abs(a[pivot][k])) pivot = i;
    }
    if (pivot != k) {
      std::swap(a[k], a[pivot]);
      for (Column6& column : b) std::swap(column[k], column[pivot]);
    }
    const double inverse = 1.0 / a[k][k];
    for (int i = k + 1; i < 6; ++i) {
      const double factor = a[i][k] * inverse;
      for (int j = k + 1; j < 6; ++j) a[i][j] -= factor * a[k][j];
      for (Column6& column : b) column[i] -= factor * column[k];
    }
  }
  for (Column6& column : b) {
    for (int k = 5; k >= 0; --k) {
      for (int j = k + 1; j < 6; ++j) column[k] -= a[k][j] * column[j];
      column[k] /= a[k][k];
    }
  }
}

}  // namespace kinematics_detail

/// FK and IK of one chain's TCP (rdsl.robots.kinematics.ChainKinematics).
class ChainSolver {
 public:
  explicit ChainSolver(const Chain& chain) : chain_(chain) {
    const int n = static_cast<int>(chain.joints.size());
    for (int j = chain.tcp_joint; j >= 0; j = chain.joints[j].parent) support_.push_back(j);
    std::reverse(support_.begin(), support_.end());  // base to TCP, as pinocchio's supports
    placements_.resize(n);
    for (int j = 0; j < n; ++j) {
      placements_[j].rotation = kinematics_detail::matrix3(chain.joints[j].rotation);
      placements_[j].translation = kinematics_detail::vector3(chain.joints[j].translation);
    }
    tcp_.rotation = kinematics_detail::matrix3(chain.tcp_rotation);
    tcp_.translation = kinematics_detail::vector3(chain.tcp_translation);
    world_.resize(n);
    lo_ = to_model(chain.lower);
    hi_ = to_model(chain.upper);
  }

  std::size_t dof() const { return chain_.jvector_to_model.size(); }

  /// The chain this solver computes with (its joints, limits, TCP).
  const Chain& chain() const { return chain_; }

  /// The name and kind of JVector joint k.
  const ChainJoint& joint(std::size_t k) const { return chain_.joints[chain_.jvector_to_model[k]]; }

  /// The TCP position (metres) and rotation in the base frame for JVector `q` (SI).
  void fk(const std::vector<double>& q, Eigen::Vector3d& position,
          Eigen::Matrix3d& rotation) {
    const kinematics_detail::Se3 frame = forward(to_model(q));
    position = frame.translation;
    rotation = frame.rotation;
  }

  /// Joint values (JVector order, SI) putting the TCP at (p_target, r_target), from `seed`,
  /// the redundancy pulled toward `rest`. Deterministic.
  IkResult ik(const Eigen::Vector3d& p_target, const Eigen::Matrix3d& r_target,
              const std::vector<double>& seed, const std::vector<double>& rest) {
    const std::vector<double> seed_q = clamp(seed), rest_q = clamp(rest);
    std::vector<std::vector<double>> starts{seed_q};
    if (seed_q != rest_q) starts.push_back(rest_q);
    for (const auto& s : chain_.restart_seeds) starts.push_back(s);
    bool have = false;
    IkResult best;
    for (const auto& start : starts) {
      IkResult result = solve(p_target, r_target, start, rest_q);
      if (!have || better(result, best)) {
        best = result;
        have = true;
      }
      if (result.ok) break;
    }
    // A continuous joint's answer is the turn nearest the seed's (as ChainKinematics.ik:
    // numpy's round is to the nearest even integer on ties, as nearbyint by default).
    for (std::size_t k = 0; k < best.q.size() && k < chain_.continuous.size(); ++k) {
      if (chain_.continuous[k]) {
        const double turns = std::nearbyint((best.q[k] - seed_q[k]) / (2.0 * kPi));
        best.q[k] -= 2.0 * kPi * turns;
      }
    }
    return best;
  }

 private:
  using Vector = std::vector<double>;  // model order
  using Columns = kinematics_detail::Columns;
  using Column6 = kinematics_detail::Column6;

  static bool better(const IkResult& a, const IkResult& b) {  // Python's _score(a) < _score(b)
    const bool a_fail = !a.ok, b_fail = !b.ok;
    if (a_fail != b_fail) return a_fail < b_fail;
    return a.position_error + 0.1 * a.orientation_error <
           b.position_error + 0.1 * b.orientation_error;
  }

  std::vector<double> clamp(const std::vector<double>& q) const {
    std::vector<double> out(q.size());
    for (std::size_t k = 0; k < q.size(); ++k) {
      out[k] = std::min(std::max(q[k], chain_.lower[k]), chain_.upper[k]);  // np.clip
    }
    return out;
  }

  Vector to_model(const std::vector<double>& q) const {
    Vector out(q.size());
    for (std::size_t k = 0; k < q.size(); ++k) out[chain_.jvector_to_model[k]] = q[k];
    return out;
  }

  std::vector<double> to_jvector(const Vector& q) const {
    std::vector<double> out(dof());
    for (std::size_t k = 0; k < dof(); ++k) out[k] = q[chain_.jvector_to_model[k]];
    return out;
  }

  /// Forward kinematics along the TCP's support (pinocchio's ForwardKinematicZeroStep); the
  /// world placement of every support joint is kept in world_ for the Jacobian.
  kinematics_detail::Se3 forward(const Vector& q) {
    for (int j : support_) {
      const kinematics_detail::Se3 local =
          placements_[j] * kinematics_detail::joint_motion(chain_.joints[j], q[j]);
      const int parent = chain_.joints[j].parent;
      world_[j] = parent >= 0 ? world_[parent] * local : local;
    }
    return world_[chain_.tcp_joint] * tcp_;
  }

  /// The frame Jacobian in LOCAL_WORLD_ALIGNED (pinocchio's
  /// JointJacobianLocalWorldAlignedForwardStep), by columns: joints off the support give 0.
  Columns jacobian(const kinematics_detail::Se3& frame) const {
    Columns jac(chain_.joints.size(), Column6{});
    for (int j : support_) {
      const Eigen::Vector3d offset = world_[j].translation - frame.translation;
      const Eigen::Vector3d axis =
          world_[j].rotation * kinematics_detail::vector3(chain_.joints[j].axis);
      const Eigen::Vector3d linear = chain_.joints[j].prismatic ? axis : offset.cross(axis);
      for (int r = 0; r < 3; ++r) {
        jac[j][r] = linear[r];
        jac[j][r + 3] = chain_.joints[j].prismatic ? 0.0 : axis[r];
      }
    }
    return jac;
  }

  /// The damped least-squares step toward `e` plus `pull` in the null space (Python's _step):
  /// solved = (J J^T + damping I)^-1 [e J]; dq = J^T solved_e + pull - J^T (solved_J pull).
  static Vector step(const Columns& jac, const Column6& e, double damping, const Vector& pull) {
    const std::size_t n = jac.size();
    std::array<std::array<double, 6>, 6> a{};
    for (int r = 0; r < 6; ++r) {
      for (int c = 0; c < 6; ++c) {
        double sum = 0.0;
        for (std::size_t k = 0; k < n; ++k) sum += jac[k][r] * jac[k][c];
        a[r][c] = sum + (r == c ? damping : 0.0);
      }
    }
    Columns solved(n + 1);
    solved[0] = e;
    for (std::size_t k = 0; k < n; ++k) solved[k + 1] = jac[k];
    kinematics_detail::solve6(a, solved);
    Column6 projected{};  // solved_J pull
    for (std::size_t k = 0; k < n; ++k) {
      for (int r = 0; r < 6; ++r) projected[r] += solved[k + 1][r] * pull[k];
    }
    Vector dq(n);
    for (std::size_t k = 0; k < n; ++k) {
      double toward = 0.0, back = 0.0;
      for (int r = 0; r < 6; ++r) {
        toward += jac[k][r] * solved[0][r];
        back += jac[k][r] * projected[r];
      }
      dq[k] = toward + (pull[k] - back);
    }
    return dq;
  }

  /// One attempt from `start` (Python's _solve).
  IkResult solve(const Eigen::Vector3d& p_target, const Eigen::Matrix3d& r_target,
                 const std::vector<double>& start, const std::vector<double>& rest) {
    Vector q = to_model(start);
    const Vector rest_p = to_model(rest);
    const std::size_t n = q.size();
    double best_err2 = std::numeric_limits<double>::infinity();
    double best_pos = best_err2, best_rot = best_err2;
    Vector best_q = q;
    int stalled = 0;
    for (int iteration = 1; iteration <= chain_.max_iterations; ++iteration) {
      const kinematics_detail::Se3 frame = forward(q);
      Columns jac = jacobian(frame);
      const Eigen::Matrix3d& rot = frame.rotation;
      const Eigen::Vector3d position_error = p_target - frame.translation;
      const Eigen::Matrix3d relative = rot.transpose() * r_target;
      const Eigen::Vector3d angle_error = rot * kinematics_detail::log3(relative);
      const Column6 e{position_error[0], position_error[1], position_error[2],
                      angle_error[0],    angle_error[1],    angle_error[2]};
      const double pos_err = std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
      const double rot_err = std::sqrt(e[3] * e[3] + e[4] * e[4] + e[5] * e[5]);
      if (pos_err < kIkPositionTolerance && rot_err < kIkOrientationTolerance) {
        return IkResult{to_jvector(q), pos_err, rot_err, true};
      }
      const double err2 = pos_err * pos_err + rot_err * rot_err;
      if (err2 > best_err2 * 0.98) {
        if (++stalled >= 10) break;
      } else {
        stalled = 0;
      }
      if (err2 < best_err2) {
        best_err2 = err2;
        best_pos = pos_err;
        best_rot = rot_err;
        best_q = q;
      }
      const double damping = 1e-6 + chain_.damping_gain * err2;
      Vector pull(n);
      for (std::size_t k = 0; k < n; ++k) pull[k] = chain_.pull_gain * (rest_p[k] - q[k]);
      Vector dq = step(jac, e, damping, pull);
      // Joints at a limit that the step pushes further out are taken out of the problem
      // (their Jacobian columns zeroed) and the step is solved again.
      std::vector<bool> blocked(n);
      bool any = false;
      for (std::size_t k = 0; k < n; ++k) {
        blocked[k] = (q[k] <= lo_[k] && dq[k] < 0.0) || (q[k] >= hi_[k] && dq[k] > 0.0);
        any = any || blocked[k];
      }
      if (any) {
        for (std::size_t k = 0; k < n; ++k) {
          if (blocked[k]) {
            jac[k] = Column6{};
            pull[k] = 0.0;
          }
        }
        dq = step(jac, e, damping, pull);
        for (std::size_t k = 0; k < n; ++k) {
          if (blocked[k]) dq[k] = 0.0;
        }
      }
      double largest = 0.0;
      for (double d : dq) largest = std::max(largest, std::abs(d));
      const double scale = largest > chain_.max_step ? chain_.max_step / largest : 1.0;
      for (std::size_t k = 0; k < n; ++k) {
        if (largest > chain_.max_step) dq[k] *= scale;
        q[k] = std::min(std::max(q[k] + dq[k], lo_[k]), hi_[k]);
      }
    }
    return IkResult{to_jvector(best_q), best_pos, best_rot, false};
  }

  const Chain& chain_;
  std::vector<int> support_;
  std::vector<kinematics_detail::Se3> placements_;
  kinematics_detail::Se3 tcp_;
  std::vector<kinematics_detail::Se3> world_;
  Vector lo_, hi_;
};

}  // namespace rdsl_rt
