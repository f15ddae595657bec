// rdsl runtime: what the generated program talks to while it runs (docs/language.md A5, A9).
//
// The generated program is direct-style C++: it evaluates expressions and, per motion, calls
// `Runtime::move_to` or `Runtime::state`. Issuing never waits (A9): the Runtime maps a
// Cartesian target by the current Transformation and hands the motion to an `Executor`
// (trace: unit time model and a JSON trace; moveit: per-component queues on real
// controllers). The current Transformation is dynamic (A5): `TransformScope` composes a block's
// transformation inside it for the block's extent, so called functions run under it too.
#pragma once

#include <map>
#include <optional>
#include <set>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "rdsl_runtime/chain.hpp"
#include "rdsl_runtime/transformation.hpp"
#include "rdsl_runtime/values.hpp"

namespace rdsl_rt {

constexpr int kMaxCallDepth = 100;

/// A joint as the planners need it: its kind and SI limits (NaN where there is none).
struct JointSpec {
  std::string kind;  // "revolute" | "continuous" | "prismatic"
  double lower;
  double upper;
};

/// A controller (MoveIt executor; overridable by ROS parameters). `kind` is the action it
/// takes: "follow_joint_trajectory" (a JointTrajectoryController) or "gripper_command" (a
/// GripperActionController, control_msgs/action/GripperCommand).
struct ControllerSpec {
  std::string name;
  std::string action;
  std::vector<std::string> joints;
  std::string kind = "follow_joint_trajectory";
};

/// The robot model the program was generated for (from its URDF and SRDF).
struct RobotDescription {
  std::string file;   // the rdsl source, for diagnostics
  std::string robot;  // the robot's name, written to the trace
  std::string base_link;
  std::vector<std::string> components;                            // SRDF order
  std::map<std::string, std::vector<std::string>> component_joints;  // JVector order
  std::map<std::string, std::string> tcp_links;                   // chains only
  std::map<std::string, Chain> chains;  // chains only: their kinematics (kinematics.hpp)
  std::vector<EndEffector> end_effectors;  // SRDF order (grippers and their chains, B5)
  std::map<std::string, JointSpec> joints;
  std::map<std::string, std::map<std::string, std::map<std::string, double>>> states;
  std::map<std::string, double> start_joints;  // the default start state, SI
  std::map<std::string, std::map<std::string, double>> start_states;  // --start-state NAME
  std::vector<ControllerSpec> controllers;
  // --moveit-config: the configuration's planning group of each component, the link its pose
  // targets are set on and rdsl's TCP in that link's frame (x y z roll pitch yaw).
  std::map<std::string, std::string> planning_groups;
  std::map<std::string, std::string> moveit_tcp_links;
  std::map<std::string, std::vector<double>> tcp_offsets;
  std::map<std::string, std::set<std::string>> joint_value_states;  // states the config lacks
  bool has_forever_repeat = false;

  /// The MoveIt planning group of `component` (its own name unless mapped).
  const std::string& planning_group(const std::string& component) const {
    auto found = planning_groups.find(component);
    return found == planning_groups.end() ? component : found->second;
  }

  const std::vector<std::string>& joints_of(const std::string& component) const {
    static const std::vector<std::string> none;
    auto found = component_joints.find(component);
    return found == component_joints.end() ? none : found->second;
  }
};

/// One queued motion. `target` is what the robot must reach (a CVector already mapped by
/// the current Transformation); `written` is the CVector or JVector as the program wrote it.
struct MotionEvent {
  Loc loc;
  std::string component;
  std::string kind;  // "moveTo" | "state"
  std::vector<std::string> joints;
  std::optional<CVector> cartesian;  // mapped target of moveTo(CVector)
  std::optional<CVector> written_cartesian;
  std::optional<JVector> joint_target;  // moveTo(JVector), unchanged by transformations
  std::string state;                    // kind "state"

  /// The motion as the program wrote it, for messages: `left_arm.moveTo([0.4 ...])`.
  std::string describe() const {
    if (kind == "state") return component + "." + state + "()";
    if (joint_target) return component + ".moveTo(" + rdsl_rt::describe(*joint_target) + ")";
    if (written_cartesian) {
      return component + ".moveTo(" + rdsl_rt::describe(*written_cartesian) + ")";
    }
    return component + ".moveTo(?)";
  }
};

/// A run-time warning (A10), e.g. a Translate vector with angles known only at run time.
struct Warning {
  Loc loc;
  std::string code;
  std::string message;
  bool operator<(const Warning& o) const {
    return std::tie(loc.line, loc.col, code, message) <
           std::tie(o.loc.line, o.loc.col, o.code, o.message);
  }
};

/// Thrown by an executor to end the run early (a time limit reached): not an error.
struct StopRun {};

/// Where motions go: the trace executor or the MoveIt executor.
class Executor {
 public:
  virtual ~Executor() = default;
  virtual void motion(const MotionEvent& motion) = 0;
  virtual void sync(Loc loc, const std::vector<std::string>& components) = 0;
  /// Iteration `index` of the `repeat` at `loc` begins; `count` < 0: a repeat forever.
  virtual void iteration(Loc loc, Int count, Int index) = 0;
};

class Runtime {
 public:
  Runtime(const RobotDescription& robot, Executor& executor)
      : robot_(robot), executor_(executor) {}

  const RobotDescription& robot() const { return robot_; }
  const std::set<Warning>& warnings() const { return warnings_; }

  void move_to(Loc loc, const std::string& component, const CVector& target) {
    MotionEvent m = event(loc, component, "moveTo");
    m.written_cartesian = target;
    m.cartesian = transformed_ ? apply(loc, current_, target) : target;
    executor_.motion(m);
  }

  void move_to(Loc loc, const std::string& component, const JVector& target) {
    MotionEvent m = event(loc, component, "moveTo");
    m.joint_target = target;  // joint targets are not transformed (A5)
    executor_.motion(m);
  }

  void state(Loc loc, const std::string& component, const std::string& state) {
    MotionEvent m = event(loc, component, "state");
    m.state = state;
    executor_.motion(m);
  }

  void sync(Loc loc, const std::vector<std::string>& components) {
    executor_.sync(loc, components);
  }

  void iteration(Loc loc, Int count, Int index) { executor_.iteration(loc, count, index); }

  void warn(Loc loc, const std::string& code, const std::string& message) {
    warnings_.insert(Warning{loc, code, message});
  }

  /// `Translate v`: warns (at run time) when v has angles, which are ignored (A5).
  Transformation translate_checked(Loc loc, const CVector& v) {
    if (translate_has_angles(v)) {
      warn(loc, "translate-angles",
           "the angles of a Translate vector are ignored (they should be 0): " + describe(v));
    }
    return translate(v);
  }

 private:
  friend class TransformScope;
  friend class CallGuard;

  MotionEvent event(Loc loc, const std::string& component, const char* kind) const {
    MotionEvent m;
    m.loc = loc;
    m.component = component;
    m.kind = kind;
    m.joints = robot_.joints_of(component);
    return m;
  }

  const RobotDescription& robot_;
  Executor& executor_;
  Transformation current_ = identity();
  bool transformed_ = false;  // false: the identity of the top level (targets unmapped)
  int depth_ = 0;
  std::set<Warning> warnings_;
};

/// Runs a block under `outer << inner` (A5), restoring the outer transformation after it.
class TransformScope {
 public:
  TransformScope(Runtime& rt, Loc loc, const Transformation& inner)
      : rt_(rt), saved_(rt.current_), saved_transformed_(rt.transformed_) {
    rt.current_ = compose(loc, rt.current_, inner);
    rt.transformed_ = true;
  }
  ~TransformScope() {
    rt_.current_ = saved_;
    rt_.transformed_ = saved_transformed_;
  }
  TransformScope(const TransformScope&) = delete;
  TransformScope& operator=(const TransformScope&) = delete;

 private:
  Runtime& rt_;
  Transformation saved_;
  bool saved_transformed_;
};

/// One call of a user function: at most kMaxCallDepth nested calls (Part A has no `if`, so
/// deeper is unbounded recursion).
class CallGuard {
 public:
  CallGuard(Runtime& rt, Loc call, const char* name) : rt_(rt) {
    if (rt.depth_ >= kMaxCallDepth) {
      fail(call, "call-depth",
           std::string("calls of '") + name + "' nest deeper than " +
               std::to_string(kMaxCallDepth) + " (unbounded recursion)");
    }
    ++rt.depth_;
  }
  ~CallGuard() { --rt_.depth_; }
  CallGuard(const CallGuard&) = delete;
  CallGuard& operator=(const CallGuard&) = delete;

 private:
  Runtime& rt_;
};

[[noreturn]] inline void missing_return(Loc call, const char* name) {
  fail(call, "missing-return", std::string("'") + name + "' ended without returning a value");
}

}  // namespace rdsl_rt
