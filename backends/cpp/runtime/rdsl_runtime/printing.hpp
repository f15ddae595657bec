// rdsl runtime: `print` formatting (docs/language.md B7), as rdsl.backends.trace.printing.
//
// A line is the arguments concatenated with no separator: strings as they are, ints in full,
// floats as C's %g (-0 as 0), bools true/false, components and objects by name, CVectors
// `[x, y, z, roll, pitch, yaw]` with every angle normalised into (-180, 180] (within 1e-9
// degrees of -180 counts as 180; a %g text of -180 prints as 180), JVectors `<a, b, ...>`
// as they are, Transformations as Python's repr. The clock prefix is `[12.000 s] `.
#pragma once

#include <cmath>
#include <cstdio>
#include <string>

#include "rdsl_runtime/transformation.hpp"
#include "rdsl_runtime/values.hpp"

namespace rdsl_rt {

constexpr double kAngleTolerance = 1e-9;  // degrees: this close to -180 prints as 180

/// `%g` as Python's f"{x:g}" writes it: -0 as 0, any NaN as `nan`.
inline std::string format_float(double x) {
  if (std::isnan(x)) return "nan";
  const std::string text = format_g(x);
  return text == "-0" ? "0" : text;
}

inline double normalise_angle(double degrees) {
  if (!std::isfinite(degrees)) return degrees;
  double wrapped = std::fmod(degrees, 360.0);
  if (wrapped > 180.0) {
    wrapped -= 360.0;
  } else if (wrapped <= -180.0) {
    wrapped += 360.0;
  }
  if (wrapped <= -180.0 + kAngleTolerance) wrapped = 180.0;
  return wrapped;
}

inline std::string format_angle(double degrees) {
  const std::string text = format_float(normalise_angle(degrees));
  return text == "-180" ? "180" : text;
}

/// One `print` argument as B7 writes it.
inline std::string print_text(const char* s) { return s; }
inline std::string print_text(const std::string& s) { return s; }
inline std::string print_text(bool b) { return b ? "true" : "false"; }
inline std::string print_text(Int n) { return std::to_string(n); }
inline std::string print_text(double x) { return format_float(x); }
inline std::string print_text(const Component& c) { return c.name; }
inline std::string print_text(const Object& o) { return o.name; }

inline std::string print_text(const CVector& v) {
  std::string out = "[";
  for (std::size_t i = 0; i < 6; ++i) {
    out += (i ? ", " : "") + (i < 3 ? format_float(v.values[i]) : format_angle(v.values[i]));
  }
  return out + "]";
}

inline std::string print_text(const JVector& v) {
  std::string out = "<";
  for (std::size_t i = 0; i < v.values.size(); ++i) {
    out += (i ? ", " : "") + format_float(v.values[i]);
  }
  return out + ">";
}

/// Python's `f"{x:.6g}"`, -0 as 0 (the repr of a Transformation).
inline std::string format_6g(double x) {
  if (std::isnan(x)) return "nan";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.6g", x);
  const std::string text = buffer;
  return text == "-0" ? "0" : text;
}

inline std::string print_text(const Transformation& t) {
  const auto matrix = [](const Eigen::Matrix3d& m) {
    std::string out = "[";
    for (int i = 0; i < 3; ++i) {
      out += i ? ", [" : "[";
      for (int j = 0; j < 3; ++j) out += (j ? ", " : "") + format_6g(m(i, j));
      out += "]";
    }
    return out + "]";
  };
  return "Transformation(scale=" + format_6g(t.scale) + ", orthogonal=" + matrix(t.orthogonal) +
         ", translation=[" + format_6g(t.translation(0)) + ", " + format_6g(t.translation(1)) +
         ", " + format_6g(t.translation(2)) + "], right=" + matrix(t.right) + ")";
}

/// The text of a `print`: its arguments' texts concatenated.
template <typename... Args>
std::string print_line(const Args&... args) {
  std::string out;
  ((out += print_text(args)), ...);
  return out;
}

/// `[12.000 s] `: the program clock in front of a printed line.
inline std::string clock_prefix(double seconds) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "[%.3f s] ", seconds);
  return buffer;
}

}  // namespace rdsl_rt
