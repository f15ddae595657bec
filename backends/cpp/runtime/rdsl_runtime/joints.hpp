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

inline std::string joint_value(const JointSpec& spec, double si) {
  return spec.kind == "prismatic" ? format_g(si) + " m" : format_g(si * kRadToDeg) + " deg";
}

inline std::vector<double> jvector_to_si(const RobotDescription& robot, const MotionEvent& m,
                                         const JVector& value) {
  if (value.values.size() != m.joints.size()) {
    std::string names;
    for (std::size_t i = 0; i < m.joints.size(); ++i) names += (i ? ", " : "") + m.joints[i];
    motion_error(m, "jvector-length",
                 "the JVector has " + std::to_string(value.values.size()) +
                     " values but the component has " + std::to_string(m.joints.size()) +
                     " joints (" + names + ")");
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
    if (!std::isfinite(user)) {
      motion_error(m, "joint-out-of-limits",
                   "joint '" + joint + "' target " + format_g(user) + " is not finite");
    }
    const double si = spec.kind == "prismatic" ? user : user * kDegToRad;
    const bool has_lower = !std::isnan(spec.lower), has_upper = !std::isnan(spec.upper);
    if (spec.kind != "continuous" && ((has_lower && si < spec.lower - kLimitTol) ||
                                      (has_upper && si > spec.upper + kLimitTol))) {
      const std::string low = has_lower ? joint_value(spec, spec.lower) : "-inf";
      const std::string high = has_upper ? joint_value(spec, spec.upper) : "inf";
      motion_error(m, "joint-out-of-limits",
                   "joint '" + joint + "' target " + joint_value(spec, si) +
                       " is outside its limits [" + low + ", " + high + "]");
    }
    result.push_back(si);
  }
  return result;
}

}  // namespace rdsl_rt
