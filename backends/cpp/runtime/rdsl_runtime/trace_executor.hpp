// rdsl runtime: the `trace` executor. No ROS: every motion takes 1 s (the `unit` time model)
// and the program prints the trace JSON of docs/design.md to stdout.
//
// It mirrors rdsl.backends.trace (UnitPlanner and run_trace): JVector targets are converted
// to SI and checked against the joint limits, Cartesian targets give `target_pose` and the
// joint targets of the inverse kinematics (kinematics.hpp, a port of the Python solver:
// seeded where the previous motion of the joints ended, the redundancy of the joints on the
// path to the TCP pulled toward the run's start state; an unreachable pose is an
// `unreachable-pose` error with the Python message), named states give the SRDF values
// (joints a state omits keep their start value). Time limit (`--max-time S`; 60 s for a program with a `repeat` forever): a motion
// starting at or after it, or a sync releasing after it, is not run; a long `repeat` ends the
// run once a whole iteration ran nothing, and a `repeat` forever after 10,000 idle iterations.
#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <functional>
#include <iostream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "rdsl_runtime/joints.hpp"
#include "rdsl_runtime/kinematics.hpp"
#include "rdsl_runtime/runtime.hpp"
#include "rdsl_runtime/schedule.hpp"

namespace rdsl_rt {

constexpr double kDefaultForeverLimit = 60.0;
constexpr long kMaxIdleIterations = 10000;
constexpr double kLongLoop = 1000;

struct TraceMotion {
  long id;
  std::string component;
  std::string kind;
  Loc loc;
  std::vector<std::string> joints;
  std::optional<std::vector<double>> target_joints;
  std::optional<Pose6> target_pose;
  Placement placement;
};

struct TraceSync {
  int line;
  std::vector<std::string> components;
  double time;
};

struct TraceEvent {
  double time;
  std::string kind;
  int line;
  std::string message;
};

// --- JSON -------------------------------------------------------------------------------

inline std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (unsigned char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (c < 0x20) {
          char buffer[8];
          std::snprintf(buffer, sizeof buffer, "\\u%04x", c);
          out += buffer;
        } else {
          out += static_cast<char>(c);
        }
    }
  }
  return out + "\"";
}

inline std::string json_number(double x) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", x);
  return buffer;
}

template <typename T, typename F>
std::string json_list(const T& items, F each) {
  std::string out = "[";
  bool first = true;
  for (const auto& item : items) {
    out += (first ? "" : ", ") + each(item);
    first = false;
  }
  return out + "]";
}

// --- the `unit` planner -----------------------------------------------------------------

class TraceExecutor : public Executor {
 public:
  /// `start`: the SI joint values the run starts from (A9: a named SRDF state).
  TraceExecutor(const RobotDescription& robot, std::optional<double> max_time,
                const std::map<std::string, double>& start)
      : robot_(robot), limit_(max_time), start_(start) {
    if (!limit_ && robot.has_forever_repeat) limit_ = kDefaultForeverLimit;
    for (const auto& entry : start) joints_now_[entry.first] = entry.second;
  }

  void motion(const MotionEvent& m) override {
    TraceMotion t;
    t.component = m.component;
    t.kind = m.kind;
    t.loc = m.loc;
    t.joints = m.joints;
    plan(m, t);
    t.id = issued_++;
    t.placement = schedule_.place_motion(t.id, m.component, m.joints, 1.0);
    for (std::size_t i = 0; i < m.joints.size(); ++i) {
      if (t.target_joints) {
        joints_now_[m.joints[i]] = (*t.target_joints)[i];
      } else {
        joints_now_[m.joints[i]] = std::nullopt;
      }
    }
    if (!runs(t.placement.start)) {
      if (!stopped_by_limit_) {
        stopped_by_limit_ = true;
        stop("time-limit", m.loc,
             m.describe() + " and later motions start after the time limit and were not run");
      }
      return;
    }
    motions_.push_back(std::move(t));
  }

  void sync(Loc loc, const std::vector<std::string>& components) override {
    const double time = schedule_.place_sync(components);
    if (runs(time)) syncs_.push_back(TraceSync{loc.line, components, time});
  }

  void iteration(Loc loc, Int count, Int index) override {
    const double remaining = count < 0 ? std::numeric_limits<double>::infinity()
                                       : static_cast<double>(count - index - 1);
    if (!(remaining > kLongLoop)) return;
    LoopWatch& watch = loops_[std::make_pair(loc.line, loc.col)];
    const long issued = issued_;
    const long ran = static_cast<long>(motions_.size());
    bool stop_now = false;
    if (index == 0 || !watch.seen) {
      watch.idle = 0;
    } else {
      const long issued_in_body = issued - watch.issued_at_start;
      const long ran_in_body = ran - watch.ran_at_start;
      watch.idle = issued_in_body == 0 ? watch.idle + 1 : 0;
      if (issued_in_body && !ran_in_body) {
        stop_now = true;
      } else if (watch.idle >= kMaxIdleIterations && count < 0) {
        stop("idle-loop", loc,
             "stopped a repeat that issued no motion in " + std::to_string(kMaxIdleIterations) +
                 " iterations");
        stop_now = true;
      }
    }
    watch.issued_at_start = issued;
    watch.ran_at_start = ran;
    watch.seen = true;
    if (stop_now) throw StopRun{};
  }

  /// The trace JSON of docs/design.md (the keys in the documented order).
  std::string json() const {
    double makespan = 0.0;
    for (const auto& m : motions_) makespan = std::max(makespan, m.placement.end);
    std::ostringstream out;
    out << "{\n  \"robot\": " << json_string(robot_.robot) << ",\n  \"time_model\": \"unit\","
        << "\n  \"makespan\": " << json_number(makespan) << ",\n  \"motions\": [";
    for (std::size_t i = 0; i < motions_.size(); ++i) {
      const TraceMotion& m = motions_[i];
      out << (i ? ",\n" : "\n") << "    {\"id\": " << m.id
          << ", \"component\": " << json_string(m.component)
          << ", \"kind\": " << json_string(m.kind) << ", \"line\": " << m.loc.line
          << ", \"col\": " << m.loc.col << ",\n     \"joints\": " << json_list(m.joints, json_string)
          << ",\n     \"target_joints\": "
          << (m.target_joints ? json_list(*m.target_joints, json_number) : "null")
          << ",\n     \"target_pose\": "
          << (m.target_pose ? json_list(*m.target_pose, json_number) : "null")
          << ", \"reached_pose\": null, \"start\": " << json_number(m.placement.start)
          << ", \"end\": " << json_number(m.placement.end)
          << ", \"after\": " << json_list(m.placement.after, [](long a) { return std::to_string(a); })
          << ", \"planned_start\": " << json_number(m.placement.start)
          << ", \"planned_end\": " << json_number(m.placement.end) << "}";
    }
    out << (motions_.empty() ? "" : "\n  ") << "],\n  \"syncs\": [";
    for (std::size_t i = 0; i < syncs_.size(); ++i) {
      const TraceSync& s = syncs_[i];
      out << (i ? ",\n" : "\n") << "    {\"line\": " << s.line
          << ", \"components\": " << json_list(s.components, json_string)
          << ", \"time\": " << json_number(s.time) << "}";
    }
    out << (syncs_.empty() ? "" : "\n  ") << "],\n  \"events\": [";
    for (std::size_t i = 0; i < events_.size(); ++i) {
      const TraceEvent& e = events_[i];
      out << (i ? ",\n" : "\n") << "    {\"time\": " << json_number(e.time)
          << ", \"kind\": " << json_string(e.kind) << ", \"line\": " << e.line
          << ", \"message\": " << json_string(e.message) << "}";
    }
    out << (events_.empty() ? "" : "\n  ") << "]\n}\n";
    return out.str();
  }

 private:
  struct LoopWatch {
    long issued_at_start = 0;
    long ran_at_start = 0;
    long idle = 0;
    bool seen = false;
  };

  bool runs(double time) const { return !limit_ || time < *limit_; }

  void stop(const std::string& kind, Loc loc, const std::string& message) {
    double time = 0.0;
    if (limit_) {
      time = *limit_;
    } else {
      for (const auto& m : motions_) time = std::max(time, m.placement.end);
    }
    events_.push_back(TraceEvent{time, kind, loc.line, message});
  }

  void plan(const MotionEvent& m, TraceMotion& t) {
    if (m.joint_target) {
      t.target_joints = jvector_to_si(robot_, m, *m.joint_target);
    } else if (m.cartesian) {
      if (!all_finite(*m.cartesian)) {
        motion_error(m, "unreachable-pose", "the pose " + pose_list(*m.cartesian) + " is not finite");
      }
      t.target_pose = pose_to_si(cvector_to_pose(*m.cartesian));
      t.target_joints = solve(m, *m.cartesian);
    } else {
      t.target_joints = state_joints(m);
    }
  }

  /// `[x, y, z, roll, pitch, yaw]` as Python's describe_pose writes it (`.4g`).
  static std::string describe_pose(const CVector& v) {
    std::string out = "[";
    for (std::size_t i = 0; i < 6; ++i) {
      char buffer[40];
      std::snprintf(buffer, sizeof buffer, "%.4g", v.values[i]);
      out += (i ? ", " : "") + std::string(buffer);
    }
    return out + "]";
  }

  /// A tuple of names as Python's repr writes it: `('a', 'b')`, `('a',)`.
  static std::string python_tuple(const std::vector<std::string>& names) {
    std::string out = "(";
    for (std::size_t i = 0; i < names.size(); ++i) out += (i ? ", '" : "'") + names[i] + "'";
    return out + (names.size() == 1 ? ",)" : ")");
  }

  /// The joint targets of a Cartesian motion (rdsl.backends.planning.cartesian).
  std::vector<double> solve(const MotionEvent& m, const CVector& target) {
    auto found = robot_.chains.find(m.component);
    if (found == robot_.chains.end()) {
      motion_error(m, "unreachable-pose", m.component + " has no tool centre point to place at " +
                                              describe_pose(target));
    }
    const Chain& chain = found->second;
    std::vector<std::string> names;
    for (int k : chain.jvector_to_model) names.push_back(chain.joints[k].name);
    if (names != m.joints) {
      motion_error(m, "planning-failed", "the joints of " + m.component + " are " +
                                             python_tuple(names) + ", the motion names " +
                                             python_tuple(m.joints));
    }
    std::vector<double> start, rest;
    for (std::size_t k = 0; k < names.size(); ++k) {
      auto now = joints_now_.find(names[k]);
      auto initial = start_.find(names[k]);
      const double s = now != joints_now_.end() && now->second ? *now->second
                       : initial != start_.end()              ? initial->second
                                                              : 0.0;
      start.push_back(s);
      rest.push_back(chain.rest_on_path[k] && initial != start_.end() ? initial->second : s);
    }
    ChainSolver& solver = solvers_.try_emplace(m.component, chain).first->second;
    const Pose pose = cvector_to_pose(target);
    const IkResult result = solver.ik(pose.position, pose.rotation, start, rest);
    if (!result.ok) {
      char figures[96];
      std::snprintf(figures, sizeof figures, "%.1f mm and %.1f degrees away",
                    result.position_error * 1000, result.orientation_error * kRadToDeg);
      motion_error(m, "unreachable-pose",
                   "the pose " + describe_pose(target) + " (metres, degrees) is not reachable by " +
                       m.component + ": the closest configuration found is " + figures);
    }
    return result.q;
  }

  std::optional<std::vector<double>> state_joints(const MotionEvent& m) const {
    auto group = robot_.states.find(m.component);
    if (group == robot_.states.end()) return std::nullopt;
    auto state = group->second.find(m.state);
    if (state == group->second.end()) return std::nullopt;
    std::vector<double> values;
    for (const auto& joint : m.joints) {
      auto given = state->second.find(joint);
      if (given != state->second.end()) {
        values.push_back(given->second);
        continue;
      }
      auto now = joints_now_.find(joint);
      if (now == joints_now_.end() || !now->second) return std::nullopt;
      values.push_back(*now->second);
    }
    return values;
  }

  const RobotDescription& robot_;
  std::optional<double> limit_;
  std::map<std::string, double> start_;  // the run's start state: the IK's rest
  std::map<std::string, ChainSolver> solvers_;
  std::map<std::string, std::optional<double>> joints_now_;
  ScheduleState schedule_;
  long issued_ = 0;
  bool stopped_by_limit_ = false;
  std::vector<TraceMotion> motions_;
  std::vector<TraceSync> syncs_;
  std::vector<TraceEvent> events_;
  std::map<std::pair<int, int>, LoopWatch> loops_;
};

/// Print a diagnostic as the Python back ends do: `FILE:LINE:COL: severity: message [code]`.
inline void print_diagnostic(const std::string& file, Loc loc, const char* severity,
                             const std::string& message, const std::string& code) {
  std::cerr << file << ":" << loc.line << ":" << loc.col << ": " << severity << ": " << message
            << " [" << code << "]\n";
}

/// The `main` of a trace-executor program:
/// `rdsl_program [--max-time SECONDS] [--start-state NAME]`.
/// Prints the trace (so far, on an error) to stdout; exit 0, 1 on a run-time error, 2 on usage.
inline int trace_main(int argc, char** argv, const RobotDescription& robot,
                      const std::function<void(Runtime&)>& program) {
  std::optional<double> max_time;
  const std::map<std::string, double>* start = &robot.start_joints;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--max-time" && i + 1 < argc) {
      char* end = nullptr;
      const double value = std::strtod(argv[++i], &end);
      if (end == argv[i] || *end != '\0' || !(value >= 0) || !std::isfinite(value)) {
        std::cerr << "rdsl_program: --max-time needs a number of seconds >= 0\n";
        return 2;
      }
      max_time = value;
    } else if (arg == "--start-state" && i + 1 < argc) {
      auto found = robot.start_states.find(argv[++i]);
      if (found == robot.start_states.end()) {
        std::cerr << "rdsl_program: unknown start state '" << argv[i] << "'\n";
        return 2;
      }
      start = &found->second;
    } else {
      std::cerr << "usage: " << argv[0] << " [--max-time SECONDS] [--start-state NAME]\n";
      return 2;
    }
  }
  TraceExecutor executor(robot, max_time, *start);
  Runtime runtime(robot, executor);
  int status = 0;
  try {
    program(runtime);
  } catch (const StopRun&) {
  } catch (const RunError& err) {
    print_diagnostic(robot.file, err.loc(), "error", err.what(), err.code());
    status = 1;
  }
  if (status == 0) {  // as the Python back end: a run that failed reports only its error
    for (const Warning& w : runtime.warnings()) {
      print_diagnostic(robot.file, w.loc, "warning", w.message, w.code);
    }
  }
  std::cout << executor.json();
  return status;
}

}  // namespace rdsl_rt
