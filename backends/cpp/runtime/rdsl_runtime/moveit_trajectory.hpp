// rdsl runtime: operations on planned joint trajectories (the MoveIt executor): durations,
// stretching a together step to its slowest motion, velocities of a
// trajectory joined point by point (a follower's).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include <builtin_interfaces/msg/duration.hpp>
#include <trajectory_msgs/msg/joint_trajectory.hpp>

namespace rdsl_rt {

inline double duration_of(const trajectory_msgs::msg::JointTrajectory& whole) {
  if (whole.points.empty()) return 0.0;
  const auto& t = whole.points.back().time_from_start;
  return static_cast<double>(t.sec) + 1e-9 * static_cast<double>(t.nanosec);
}

inline double seconds_of(const builtin_interfaces::msg::Duration& t) {
  return static_cast<double>(t.sec) + 1e-9 * static_cast<double>(t.nanosec);
}

inline builtin_interfaces::msg::Duration duration_msg(double seconds) {
  const long long ns = std::llround(seconds * 1e9);
  builtin_interfaces::msg::Duration d;
  d.sec = static_cast<int32_t>(ns / 1000000000LL);
  d.nanosec = static_cast<uint32_t>(ns % 1000000000LL);
  return d;
}

/// Slow `t` down to last `seconds` (a together step ends with its slowest motion, B4):
/// times scaled by k, velocities by 1/k, accelerations by 1/k^2 (the same path).
inline void stretch(trajectory_msgs::msg::JointTrajectory& t, double seconds) {
  const double own = duration_of(t);
  if (own <= 0.0) return;
  const double k = seconds / own;
  for (auto& p : t.points) {
    p.time_from_start = duration_msg(seconds_of(p.time_from_start) * k);
    for (auto& v : p.velocities) v /= k;
    for (auto& a : p.accelerations) a /= k * k;
  }
}

/// Velocities by finite differences (a trajectory joined point by point: a follower's),
/// zero at both ends; accelerations left to the controller's interpolation.
inline void differentiate(trajectory_msgs::msg::JointTrajectory& t) {
  const std::size_t n = t.points.size();
  for (std::size_t i = 0; i < n; ++i) {
    auto& p = t.points[i];
    p.velocities.assign(p.positions.size(), 0.0);
    p.accelerations.clear();
    if (i == 0 || i + 1 == n) continue;
    const auto& a = t.points[i - 1];
    const auto& b = t.points[i + 1];
    const double dt = seconds_of(b.time_from_start) - seconds_of(a.time_from_start);
    if (dt <= 0.0) continue;
    for (std::size_t j = 0; j < p.positions.size() && j < a.positions.size() && j < b.positions.size(); ++j) {
      p.velocities[j] = (b.positions[j] - a.positions[j]) / dt;
    }
  }
}

}  // namespace rdsl_rt
