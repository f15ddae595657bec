// rdsl runtime: what the generated program talks to while it runs (docs/language.md A5, A9).
//
// The generated program is direct-style C++: it evaluates expressions and, per motion, calls
// `Runtime::move_to` or `Runtime::state`. Issuing never waits (A9): the Runtime maps a
// Cartesian target by the current Transformation and hands the motion to an `Executor`
// (trace: unit time model and a JSON trace; moveit: per-component queues on real
// controllers). The current Transformation is dynamic (A5): `TransformScope` composes a block's
// transformation inside it for the block's extent, so called functions run under it too.
#pragma once

#include <cmath>
#include <exception>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "rdsl_runtime/chain.hpp"
#include "rdsl_runtime/printing.hpp"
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
  // the MoveIt executor: each gripper's links (and the link it hangs on), MoveIt's touch_links
  // of an object it holds
  std::map<std::string, std::vector<std::string>> gripper_links;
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

/// One queued motion (A9, B3). `cartesian` is the CVector target already mapped by the
/// current Transformation (for "moveRelative": the tool-frame displacement d, not mapped;
/// B3 maps the end pose, which the executor computes under `transformation`);
/// `written_cartesian` is the CVector as the program wrote it; `joint_target` a JVector
/// (moveTo, unchanged by transformations). `vias` are the mapped via points of moveVia and
/// moveArc, `force` the newtons of a contactMove (none: the component's setMaxForce value).
struct MotionEvent {
  Loc loc;
  std::string component;
  std::string kind;  // "moveTo" | "state" | "moveLinear" | "moveVia" | "moveArc" |
                     // "moveRelative" | "contactMove" | "follow" (derived, B4)
  std::vector<std::string> joints;
  std::optional<CVector> cartesian;
  std::optional<CVector> written_cartesian;
  std::optional<JVector> joint_target;  // moveTo(JVector), unchanged by transformations
  std::string state;                    // kind "state"
  std::vector<CVector> vias;
  std::vector<CVector> written_vias;
  std::optional<double> force;
  Transformation transformation = identity();  // the current one when it was issued
  std::vector<int> calls;  // the lines of the calls it was issued in, innermost first

  /// The motion as the program wrote it, for messages: `left_arm.moveTo([0.4 ...])`.
  std::string describe() const {
    if (kind == "state") return component + "." + state + "()";
    if (kind == "follow") return "the follow motion of " + component;
    std::string arguments;
    for (const CVector& via : written_vias) arguments += rdsl_rt::describe(via) + ", ";
    if (joint_target) {
      arguments += rdsl_rt::describe(*joint_target);
    } else if (written_cartesian) {
      arguments += rdsl_rt::describe(*written_cartesian);
    } else {
      arguments += "?";
    }
    if (force) arguments += ", " + format_g(*force);
    return component + "." + kind + "(" + arguments + ")";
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

/// A world object (B5) as the program declares it: metres and degrees; `loc` where.
struct ObjectSpec {
  std::string name;
  std::string shape;  // "box" | "cylinder"
  bool fixed;
  CVector pose;
  std::vector<double> size;  // box: sx sy sz; cylinder: radius height
  Loc loc;
};

/// The error of an executor that does not implement a construct (B: the MoveIt executor
/// until it does): `backend-unsupported`, naming the construct.
[[noreturn]] inline void unsupported(Loc loc, const std::string& construct) {
  fail(loc, "backend-unsupported", "this executor does not run " + construct + " yet");
}

/// Where motions go: the trace executor or the MoveIt executor. The Part B events have
/// defaults that refuse them, so an executor implements what it runs.
class Executor {
 public:
  virtual ~Executor() = default;
  virtual void motion(const MotionEvent& motion) = 0;
  virtual void sync(Loc loc, const std::vector<std::string>& components) = 0;
  /// Iteration `index` of the `repeat` at `loc` begins; `count` < 0: a repeat forever.
  virtual void iteration(Loc loc, Int count, Int index) = 0;

  // --- Part B (docs/language.md B4-B7) -------------------------------------------------
  /// `sync [components] after [after]` (B4): later motions of `components` wait for the
  /// motions of `after` issued before it.
  virtual void sync_after(Loc loc, const std::vector<std::string>&,
                          const std::vector<std::string>&) {
    unsupported(loc, "`sync ... after`");
  }
  /// Iteration `index` of the `while` at `loc` begins (watched like a repeat forever).
  virtual void while_iteration(Loc loc, Int) { unsupported(loc, "`while`"); }
  /// `setSpeed` / `setMaxForce` (`kind`), already checked to be in range (B6).
  virtual void set_number(Loc loc, const std::string&, const std::string& kind, double) {
    unsupported(loc, "`" + kind + "`");
  }
  virtual void set_tool(Loc loc, const std::string&, const CVector&) {
    unsupported(loc, "`setTool`");
  }
  /// Entry (`entering`) or exit of a `follows` (components: follower, master) or `together`
  /// block (B4).
  virtual void block(Loc loc, const std::string& kind, const std::vector<std::string>&, bool) {
    unsupported(loc, "`" + kind + "`");
  }
  /// `print`: the line without the clock prefix (B7).
  virtual void print(Loc loc, const std::string&) { unsupported(loc, "`print`"); }
  /// The getters (B6): wait for the component's queued motions, then read. getPosition is
  /// in the frame of `current` (E⁻¹ of the TCP pose).
  virtual CVector get_position(Loc loc, const std::string&, const Transformation&) {
    unsupported(loc, "`getPosition`");
  }
  virtual JVector get_joints(Loc loc, const std::string&) { unsupported(loc, "`getJoints`"); }
  /// `contact()` or `holding()` (`kind`).
  virtual bool get_flag(Loc loc, const std::string&, const std::string& kind) {
    unsupported(loc, "`" + kind + "`");
  }
  /// `locate(object)` (B5): wait for every queued motion, E⁻¹(the object's pose).
  virtual CVector locate(Loc loc, const std::string&, const Transformation&) {
    unsupported(loc, "`locate`");
  }
  /// The world objects of the program (B5), before its first statement.
  virtual void objects(const std::vector<ObjectSpec>& declared) {
    if (!declared.empty()) unsupported(declared.front().loc, "objects (`box`, `cylinder`, ...)");
  }
  /// The program ended (normally or at the time limit): close what is still open.
  virtual void finish() {}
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
    m.cartesian = map(loc, target);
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

  // --- the motions of B3 ---------------------------------------------------------------

  void move_linear(Loc loc, const std::string& component, const CVector& target) {
    path_motion(loc, component, "moveLinear", {}, target);
  }
  void move_arc(Loc loc, const std::string& component, const CVector& via, const CVector& target) {
    path_motion(loc, component, "moveArc", {via}, target);
  }
  void move_via(Loc loc, const std::string& component, const std::vector<CVector>& vias,
                const CVector& target) {
    path_motion(loc, component, "moveVia", vias, target);
  }
  /// `moveRelative(d)`: d is in the tool frame, not mapped (B3 maps the end pose).
  void move_relative(Loc loc, const std::string& component, const CVector& displacement) {
    MotionEvent m = event(loc, component, "moveRelative");
    m.written_cartesian = displacement;
    m.cartesian = displacement;
    executor_.motion(m);
  }
  /// `contactMove(target)`: the component's setMaxForce value is the threshold.
  void contact_move(Loc loc, const std::string& component, const CVector& target) {
    path_motion(loc, component, "contactMove", {}, target);
  }
  /// `contactMove(target, force)`: `force_at` is where the force is written.
  void contact_move(Loc loc, const std::string& component, const CVector& target, Loc force_at,
                    double force) {
    if (!(force > 0 && std::isfinite(force))) {
      fail(force_at, "setter-range",
           "the contact force " + format_g(force) + " must be a finite number of newtons > 0");
    }
    path_motion(loc, component, "contactMove", {}, target, force);
  }

  void sync(Loc loc, const std::vector<std::string>& components) {
    executor_.sync(loc, components);
  }
  /// `sync [components] after [after]` (B4).
  void sync(Loc loc, const std::vector<std::string>& components,
            const std::vector<std::string>& after) {
    executor_.sync_after(loc, components, after);
  }

  void iteration(Loc loc, Int count, Int index) { executor_.iteration(loc, count, index); }
  void while_iteration(Loc loc, Int index) { executor_.while_iteration(loc, index); }

  // --- settings, blocks, print and getters (B4-B7) -------------------------------------

  /// `C.setSpeed(f)`: 0 < f <= 1 (`at`: where f is written).
  void set_speed(Loc at, const std::string& component, double factor) {
    if (!(0.0 < factor && factor <= 1.0)) {
      fail(at, "setter-range", component + ".setSpeed(" + format_g(factor) +
                                   "): the speed factor must be in (0, 1]");
    }
    executor_.set_number(at, component, "setSpeed", factor);
  }
  /// `C.setMaxForce(n)`: a finite n > 0 (`at`: where n is written).
  void set_max_force(Loc at, const std::string& component, double newtons) {
    if (!(newtons > 0.0 && std::isfinite(newtons))) {
      fail(at, "setter-range", component + ".setMaxForce(" + format_g(newtons) +
                                   "): the force must be a finite number of newtons > 0");
    }
    executor_.set_number(at, component, "setMaxForce", newtons);
  }
  void set_tool(Loc at, const std::string& component, const CVector& tool) {
    executor_.set_tool(at, component, tool);
  }

  void print(Loc loc, const std::string& text) { executor_.print(loc, text); }

  /// The program's world objects (B5), before its first statement.
  void objects(const std::vector<ObjectSpec>& declared) { executor_.objects(declared); }

  CVector get_position(Loc loc, const std::string& component) {
    return executor_.get_position(loc, component, current_);
  }
  JVector get_joints(Loc loc, const std::string& component) {
    return executor_.get_joints(loc, component);
  }
  bool contact(Loc loc, const std::string& component) {
    return executor_.get_flag(loc, component, "contact");
  }
  bool holding(Loc loc, const std::string& component) {
    return executor_.get_flag(loc, component, "holding");
  }
  CVector locate(Loc loc, const Object& object) {
    return executor_.locate(loc, object.name, current_);
  }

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
  friend class BlockScope;

  MotionEvent event(Loc loc, const std::string& component, const char* kind) const {
    MotionEvent m;
    m.loc = loc;
    m.component = component;
    m.kind = kind;
    m.joints = robot_.joints_of(component);
    m.transformation = current_;
    m.calls.assign(calls_.rbegin(), calls_.rend());
    return m;
  }

  CVector map(Loc loc, const CVector& v) const { return transformed_ ? apply(loc, current_, v) : v; }

  /// A Cartesian motion of B3: the vias (first in the source) and the target mapped by the
  /// current Transformation.
  void path_motion(Loc loc, const std::string& component, const char* kind,
                   const std::vector<CVector>& vias, const CVector& target,
                   std::optional<double> force = std::nullopt) {
    MotionEvent m = event(loc, component, kind);
    for (const CVector& via : vias) {
      m.written_vias.push_back(via);
      m.vias.push_back(map(loc, via));
    }
    m.written_cartesian = target;
    m.cartesian = map(loc, target);
    m.force = force;
    executor_.motion(m);
  }

  const RobotDescription& robot_;
  Executor& executor_;
  Transformation current_ = identity();
  bool transformed_ = false;  // false: the identity of the top level (targets unmapped)
  int depth_ = 0;
  std::vector<int> calls_;  // the lines of the calls being run, outermost first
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
    rt.calls_.push_back(call.line);
  }
  ~CallGuard() {
    --rt_.depth_;
    rt_.calls_.pop_back();
  }
  CallGuard(const CallGuard&) = delete;
  CallGuard& operator=(const CallGuard&) = delete;

 private:
  Runtime& rt_;
};

/// A `follows` or `together` block (B4) between its entry and exit events. A `return` out
/// of the block still leaves it (the exit runs); an error or the time limit does not (the
/// executor's `finish` closes what is open at the end of a run).
class BlockScope {
 public:
  BlockScope(Runtime& rt, Loc loc, const char* kind, std::vector<std::string> components)
      : rt_(rt), loc_(loc), kind_(kind), components_(std::move(components)),
        exceptions_(std::uncaught_exceptions()) {
    rt.executor_.block(loc_, kind_, components_, true);
  }
  ~BlockScope() noexcept(false) {
    if (std::uncaught_exceptions() == exceptions_) rt_.executor_.block(loc_, kind_, components_, false);
  }
  BlockScope(const BlockScope&) = delete;
  BlockScope& operator=(const BlockScope&) = delete;

 private:
  Runtime& rt_;
  Loc loc_;
  std::string kind_;
  std::vector<std::string> components_;
  int exceptions_;
};

/// The case of a dispatch found no component: only a broken lowering gets here.
[[noreturn]] inline void no_case(Loc loc, const Component& c) {
  fail(loc, "internal", "no case for component " + c.name + " (a bug in lowering)");
}

[[noreturn]] inline void missing_return(Loc call, const char* name) {
  fail(call, "missing-return", std::string("'") + name + "' ended without returning a value");
}

}  // namespace rdsl_rt
