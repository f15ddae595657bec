// rdsl runtime: source locations, run-time errors, values and their arithmetic (docs/language.md A3).
//
// Mirrors rdsl.backends.trace.values: `int` is a 64-bit integer whose overflow is an error,
// `int / int` is a float, vectors add element-wise (equal lengths), and every error carries
// the diagnostic code the Python back end uses, so both report the same FILE:LINE:COL.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace rdsl_rt {

using Int = std::int64_t;

/// A position in the rdsl source (1-based), for traces and run-time errors.
struct Loc {
  int line = 1;
  int col = 1;
};

/// A run-time error of the program: printed as `FILE:LINE:COL: error: MESSAGE [CODE]`.
class RunError : public std::runtime_error {
 public:
  RunError(Loc loc, std::string code, const std::string& message)
      : std::runtime_error(message), loc_(loc), code_(std::move(code)) {}
  Loc loc() const { return loc_; }
  const std::string& code() const { return code_; }

 private:
  Loc loc_;
  std::string code_;
};

[[noreturn]] inline void fail(Loc loc, const std::string& code, const std::string& message) {
  throw RunError(loc, code, message);
}

/// A Cartesian pose [x y z roll pitch yaw]: metres and degrees (docs/language.md A4). The
/// fields `p.x` ... `p.yaw` of B2 are `p.x()` ... `p.yaw()`.
struct CVector {
  std::array<double, 6> values{};
  double x() const { return values[0]; }
  double y() const { return values[1]; }
  double z() const { return values[2]; }
  double roll() const { return values[3]; }
  double pitch() const { return values[4]; }
  double yaw() const { return values[5]; }
};

/// A component as a value (B2: a variable or parameter of a component type): its concrete
/// component's name; calls on it dispatch on the name (generated `if` chains).
struct Component {
  std::string name;
  bool is(const char* other) const { return name == other; }
  bool operator==(const Component& o) const { return name == o.name; }
  bool operator!=(const Component& o) const { return name != o.name; }
};

/// A world object as a value (B5): its name (the declaring variable's name).
struct Object {
  std::string name;
  bool operator==(const Object& o) const { return name == o.name; }
  bool operator!=(const Object& o) const { return name != o.name; }
};

/// One value per joint: degrees (revolute) or metres (prismatic).
struct JVector {
  std::vector<double> values;
};

/// A number as Python's `f"{x:g}"` writes it (the same as C's %g).
inline std::string format_g(double x) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%g", x);
  return buffer;
}

inline std::string describe(Int x) { return std::to_string(x); }
inline std::string describe(bool x) { return x ? "True" : "False"; }  // Python's repr
inline std::string describe(const Component& c) { return "ComponentValue(name='" + c.name + "')"; }
inline std::string describe(const Object& o) { return "ObjectValue(name='" + o.name + "')"; }
inline std::string describe(double x) { return format_g(x); }

inline std::string describe(const CVector& v) {
  std::string out = "[";
  for (std::size_t i = 0; i < v.values.size(); ++i) {
    out += (i ? " " : "") + format_g(v.values[i]);
  }
  return out + "]";
}

inline std::string describe(const JVector& v) {
  std::string out = "<";
  for (std::size_t i = 0; i < v.values.size(); ++i) {
    out += (i ? " " : "") + format_g(v.values[i]);
  }
  return out + ">";
}

// --- numbers ----------------------------------------------------------------------------

inline double widen(Int x) { return static_cast<double>(x); }
inline double widen(double x) { return x; }

/// The exact value of an overflowing operation, as the Python back end reports it.
inline std::string exact(__int128 x) {
  const bool negative = x < 0;
  unsigned __int128 u = negative ? -static_cast<unsigned __int128>(x) : static_cast<unsigned __int128>(x);
  std::string digits;
  do {
    digits.insert(digits.begin(), static_cast<char>('0' + static_cast<int>(u % 10)));
    u /= 10;
  } while (u != 0);
  return negative ? "-" + digits : digits;
}

[[noreturn]] inline void int_overflow(Loc loc, __int128 result) {
  fail(loc, "int-overflow", "int overflow: " + exact(result) + " does not fit in 64 bits");
}

inline Int add(Loc loc, Int a, Int b) {
  Int r = 0;
  if (__builtin_add_overflow(a, b, &r)) int_overflow(loc, static_cast<__int128>(a) + b);
  return r;
}
inline Int sub(Loc loc, Int a, Int b) {
  Int r = 0;
  if (__builtin_sub_overflow(a, b, &r)) int_overflow(loc, static_cast<__int128>(a) - b);
  return r;
}
inline Int mul(Loc loc, Int a, Int b) {
  Int r = 0;
  if (__builtin_mul_overflow(a, b, &r)) int_overflow(loc, static_cast<__int128>(a) * b);
  return r;
}
inline Int neg(Loc loc, Int a) {
  if (a == std::numeric_limits<Int>::min()) int_overflow(loc, -static_cast<__int128>(a));
  return -a;
}

inline double add(Loc, double a, double b) { return a + b; }
inline double sub(Loc, double a, double b) { return a - b; }
inline double mul(Loc, double a, double b) { return a * b; }
inline double neg(Loc, double a) { return -a; }

template <typename A, typename B>
[[noreturn]] void division_by_zero(Loc loc, const A& a, const B& b) {
  fail(loc, "division-by-zero", "division by zero: " + describe(a) + " / " + describe(b));
}

/// `/` on numbers is always a float division (A3: `int / int` is a float).
template <typename A, typename B>
double div(Loc loc, A a, B b) {
  if (b == 0) division_by_zero(loc, a, b);
  return widen(a) / widen(b);
}

// --- vectors ----------------------------------------------------------------------------

inline CVector add(Loc, const CVector& a, const CVector& b) {
  CVector r;
  for (std::size_t i = 0; i < 6; ++i) r.values[i] = a.values[i] + 1.0 * b.values[i];
  return r;
}
inline CVector sub(Loc, const CVector& a, const CVector& b) {
  CVector r;
  for (std::size_t i = 0; i < 6; ++i) r.values[i] = a.values[i] + -1.0 * b.values[i];
  return r;
}

inline JVector jvector_combine(Loc loc, const JVector& a, const JVector& b, double sign,
                               const char* op) {
  if (a.values.size() != b.values.size()) {
    fail(loc, "vector-length",
         "JVector lengths differ: " + describe(a) + " " + op + " " + describe(b));
  }
  JVector r;
  r.values.reserve(a.values.size());
  for (std::size_t i = 0; i < a.values.size(); ++i) {
    r.values.push_back(a.values[i] + sign * b.values[i]);
  }
  return r;
}
inline JVector add(Loc loc, const JVector& a, const JVector& b) {
  return jvector_combine(loc, a, b, 1.0, "+");
}
inline JVector sub(Loc loc, const JVector& a, const JVector& b) {
  return jvector_combine(loc, a, b, -1.0, "-");
}

template <typename F>
CVector map(const CVector& v, F f) {
  CVector r;
  for (std::size_t i = 0; i < 6; ++i) r.values[i] = f(v.values[i]);
  return r;
}
template <typename F>
JVector map(const JVector& v, F f) {
  JVector r;
  r.values.reserve(v.values.size());
  for (double x : v.values) r.values.push_back(f(x));
  return r;
}

template <typename V, typename N>
V scale_by(const V& v, N factor) {
  const double f = widen(factor);
  return map(v, [f](double x) { return x * f; });
}

inline CVector mul(Loc, Int a, const CVector& v) {
  const double f = widen(a);
  return map(v, [f](double x) { return f * x; });
}
inline CVector mul(Loc, double a, const CVector& v) {
  return map(v, [a](double x) { return a * x; });
}
inline JVector mul(Loc, Int a, const JVector& v) {
  const double f = widen(a);
  return map(v, [f](double x) { return f * x; });
}
inline JVector mul(Loc, double a, const JVector& v) {
  return map(v, [a](double x) { return a * x; });
}
inline CVector mul(Loc, const CVector& v, Int b) { return scale_by(v, b); }
inline CVector mul(Loc, const CVector& v, double b) { return scale_by(v, b); }
inline JVector mul(Loc, const JVector& v, Int b) { return scale_by(v, b); }
inline JVector mul(Loc, const JVector& v, double b) { return scale_by(v, b); }

template <typename V, typename N>
V div_vector(Loc loc, const V& v, N b) {
  const double f = widen(b);
  if (f == 0) division_by_zero(loc, v, b);
  return map(v, [f](double x) { return x / f; });
}
inline CVector div(Loc loc, const CVector& v, Int b) { return div_vector(loc, v, b); }
inline CVector div(Loc loc, const CVector& v, double b) { return div_vector(loc, v, b); }
inline JVector div(Loc loc, const JVector& v, Int b) { return div_vector(loc, v, b); }
inline JVector div(Loc loc, const JVector& v, double b) { return div_vector(loc, v, b); }

inline CVector neg(Loc, const CVector& v) {
  return map(v, [](double x) { return -x; });
}
inline JVector neg(Loc, const JVector& v) {
  return map(v, [](double x) { return -x; });
}

/// `length(CVector)`: the norm of the position part, metres (Python's math.hypot).
inline double length(const CVector& v) {
  return std::hypot(std::hypot(v.values[0], v.values[1]), v.values[2]);
}

/// A `repeat (n)` count: n >= 0 (A9).
inline Int repeat_count(Loc loc, Int n) {
  if (n < 0) {
    fail(loc, "negative-repeat-count",
         "the repeat count is " + std::to_string(n) + "; it must be >= 0");
  }
  return n;
}

/// A variable that may not have a value yet (A8: reading it then is a run-time error).
/// A global (`Global<T>`) is readable only once its declaration has run, even if a function
/// assigned it before (as the Python trace model: A8).
template <typename T>
class Var {
 public:
  explicit Var(const char* name, bool global = false) : name_(name), declared_(!global) {}

  const T& get(Loc loc) const {
    if (!set_ || !declared_) {
      fail(loc, "read-before-assignment",
           std::string("variable '") + name_ + "' is read before it has a value");
    }
    return value_;
  }
  /// The value where the generator knows it has one (declared with a value earlier).
  const T& value() const { return value_; }
  void set(T value) {
    value_ = std::move(value);
    set_ = true;
  }
  void reset() {
    value_ = T{};
    set_ = false;
  }
  /// The declaration ran: with its initial value, or (`declare()`) without one.
  void declare(T value) {
    set(std::move(value));
    declared_ = true;
  }
  void declare() {
    reset();
    declared_ = true;
  }

 private:
  const char* name_;
  T value_{};
  bool set_ = false;
  bool declared_;
};

/// A global variable: readable once its declaration has run (`declare`), A8.
template <typename T>
class Global : public Var<T> {
 public:
  explicit Global(const char* name) : Var<T>(name, true) {}
};

// --- operations that cannot fail (no source position) ----------------------------------

inline CVector add(const CVector& a, const CVector& b) { return add(Loc{}, a, b); }
inline CVector sub(const CVector& a, const CVector& b) { return sub(Loc{}, a, b); }
template <typename N>
CVector mul(N a, const CVector& v) { return mul(Loc{}, a, v); }
template <typename N>
CVector mul(const CVector& v, N b) { return mul(Loc{}, v, b); }
template <typename N>
JVector mul(N a, const JVector& v) { return mul(Loc{}, a, v); }
template <typename N>
JVector mul(const JVector& v, N b) { return mul(Loc{}, v, b); }
inline CVector neg(const CVector& v) { return neg(Loc{}, v); }
inline JVector neg(const JVector& v) { return neg(Loc{}, v); }

}  // namespace rdsl_rt
