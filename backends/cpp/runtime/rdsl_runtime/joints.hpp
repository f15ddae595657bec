// rdsl runtime: JVector targets in SI, checked against the joint limits (both executors).
//
// As rdsl.backends.trace.planner.jvector_to_si: degrees for revolute joints and metres for
// prismatic ones become radians and metres; a length mismatch, an unknown joint, a non-finite
// value or a value outside its limits (with 1e-9 of slack) is a run-time error that names the
// motion as the program wrote it.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "rdsl_runtime/runtime.hpp"

namespace rdsl_rt {

constexpr double kLimitTol = 1e-9;

[[noreturn]] inline void motion_error(const MotionEvent& m, const std::string& code,
                                      const std::string& message) {
  fail(m.loc, code, m.describe() + ": " + message);
}

inline std::string plural(std::size_t n, const char* word) {
  return std::to_string(n) + " " + word + (n == 1 ? "" : "s");
}

/// A JVector (degrees / metres) in SI; the codes and wording of the static check.
inline std::vector<double> jvector_to_si(const RobotDescription& robot, const MotionEvent& m,
                                         const JVector& value) {
  if (value.values.size() != m.joints.size()) {
    std::string names;
    for (std::size_t i = 0; i < m.joints.size(); ++i) names += (i ? ", " : "") + m.joints[i];
    motion_error(m, "jvector-length",
                 m.component + " has " + plural(m.joints.size(), "joint") +
                     ", but the JVector has " + plural(value.values.size(), "value") +
                     " (joints: " + names + ")");
  }
  std::vector<double> result;
  for (std::size_t i = 0; i < m.joints.size(); ++i) {
    const std::string& joint = m.joints[i];
    const double user = value.values[i];
    auto found = robot.joints.find(joint);
    if (found == robot.joints.end()) {
      motion_error(m, "unknown-joint", "no joint type is known for joint '" + joint + "'");
    }
    const JointSpec& spec = found->second;
    const bool prismatic = spec.kind == "prismatic";
    const std::string unit = prismatic ? "m" : "deg";
    const std::string where =
        "joint " + std::to_string(i + 1) + " of " + m.component + " (" + joint + ")";
    if (!std::isfinite(user)) {
      motion_error(m, "joint-limit", where + " is " + format_g(user) + ", not a finite value");
    }
    const double si = prismatic ? user : user * kDegToRad;
    const bool has_lower = !std::isnan(spec.lower), has_upper = !std::isnan(spec.upper);
    if (spec.kind != "continuous" && ((has_lower && si < spec.lower - kLimitTol) ||
                                      (has_upper && si > spec.upper + kLimitTol))) {
      const auto user_units = [prismatic](double x) { return prismatic ? x : x * kRadToDeg; };
      const std::string low = has_lower ? format_g(user_units(spec.lower)) : "-inf";
      const std::string high = has_upper ? format_g(user_units(spec.upper)) : "inf";
      motion_error(m, "joint-limit",
                   where + " is " + format_g(user) + " " + unit + ", outside its limits [" + low +
                       ", " + high + "] " + unit);
    }
    result.push_back(si);
  }
  return result;
}

}  // namespace rdsl_rt
