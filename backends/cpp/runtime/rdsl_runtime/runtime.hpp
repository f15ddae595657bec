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

/// A world object (B5): `pose` places its centre and axes in the base frame (metres,
/// degrees); `size` is sx sy sz (box) or radius height (cylinder), metres.
struct ObjectSpec {
  std::string name;
  std::string shape;  // "box" | "cylinder"
  bool fixed = false;
  CVector pose;
  std::vector<double> size;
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
  // Part B (B5): the program's world objects, and the chain carrying each gripper (the SRDF
  // end_effector's parent_group; a gripper closes toward states[gripper]["close"]).
  std::vector<ObjectSpec> objects;
  std::map<std::string, std::string> gripper_chains;
  std::map<std::string, std::vector<std::string>> gripper_links;  // may touch what it holds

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
  // "moveTo" | "state" | "moveLinear" | "moveVia" | "moveArc" | "moveRelative" | "contactMove"
  std::string kind;
  std::vector<std::string> joints;
  std::optional<CVector> cartesian;  // mapped target of moveTo(CVector) and the Part B kinds
  std::optional<CVector> written_cartesian;
  std::optional<JVector> joint_target;  // moveTo(JVector), unchanged by transformations
  std::string state;                    // kind "state"
  // Part B (B3). moveVia: v1..vn, moveArc: the via point; mapped like `cartesian`.
  std::vector<CVector> vias;
  // moveRelative: `cartesian` is unset; `displacement` is d as written (tool frame) and
  // `transformation` the current E, so the executor computes E(E^-1(T) * d) from the TCP
  // pose T where the component's previous motion ended (which only it knows).
  std::optional<CVector> displacement;
  std::optional<Transformation> transformation;
  std::optional<double> force;  // contactMove(p, force); unset: the setMaxForce value

  /// The motion as the program wrote it, for messages: `left_arm.moveTo([0.4 ...])`.
  std::string describe() const {
    if (kind == "state") return component + "." + state + "()";
    if (joint_target) return component + ".moveTo(" + rdsl_rt::describe(*joint_target) + ")";
    if (displacement) return component + "." + kind + "(" + rdsl_rt::describe(*displacement) + ")";
    std::string args;
    for (const auto& v : vias) args += rdsl_rt::describe(v) + ", ";
    if (written_cartesian) args += rdsl_rt::describe(*written_cartesian);
    if (force && kind == "contactMove") args += ", " + format_g(*force);
    return component + "." + kind + "(" + (args.empty() ? "?" : args) + ")";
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

/// A setter (B6), queued in order like a motion: "setSpeed" (`number`, 0 < f <= 1),
/// "setMaxForce" (`number`, newtons), "setTool" (`tool`, the CVector as written, user units).
struct SetterEvent {
  Loc loc;
  std::string component;
  std::string kind;
  double number = 0.0;
  std::optional<CVector> tool;
};

/// Where motions go: the trace executor or the MoveIt executor.
///
/// Part B entry points (the MoveIt executor implements them in moveit_executor.hpp; the
/// defaults refuse, so an executor without them fails at run time with a clear message).
/// The Runtime does what the language defines around them: the syncs on entry and exit of
/// `follows` and `together`, the mapping of getPosition/locate by E^-1 (the executor answers
/// in the base frame), print's formatting of its arguments.
class Executor {
 public:
  virtual ~Executor() = default;
  virtual void motion(const MotionEvent& motion) = 0;
  virtual void sync(Loc loc, const std::vector<std::string>& components) = 0;
  /// Iteration `index` of the `repeat` at `loc` begins; `count` < 0: a repeat forever.
  virtual void iteration(Loc loc, Int count, Int index) = 0;

  /// `sync [components] after [after]` (B4 one-way sync); `sync [A B]` is after == components.
  virtual void sync_after(Loc loc, const std::vector<std::string>& components,
                          const std::vector<std::string>& after) {
    if (components != after) unsupported(loc, "a one-way sync");
    sync(loc, components);
  }
  virtual void setter(const SetterEvent& s) { unsupported(s.loc, s.kind); }
  /// `follower follows master` + block: between begin and end every motion of `master`
  /// also moves `follower` (B4). The Runtime syncs both before begin and after end.
  virtual void follow_begin(Loc loc, const std::string& /*follower*/, const std::string& /*master*/) {
    unsupported(loc, "follows");
  }
  virtual void follow_end(Loc loc) { unsupported(loc, "follows"); }
  /// `together [components]` + block: the k-th motions of the components form step k.
  virtual void together_begin(Loc loc, const std::vector<std::string>& /*components*/) {
    unsupported(loc, "together");
  }
  virtual void together_end(Loc loc) { unsupported(loc, "together"); }
  /// Getters (B6): each waits for the component's queued motions, then reads.
  virtual std::vector<double> get_joints(Loc loc, const std::string& /*component*/) {
    unsupported(loc, "getJoints");
  }
  /// The TCP pose (setTool included) in the base frame; the Runtime maps it by E^-1.
  virtual CVector get_position(Loc loc, const std::string& /*component*/) {
    unsupported(loc, "getPosition");
  }
  virtual bool contact(Loc loc, const std::string& /*component*/) { unsupported(loc, "contact"); }
  virtual bool holding(Loc loc, const std::string& /*gripper*/) { unsupported(loc, "holding"); }
  /// `locate(o)` (B5): waits for every queued motion; o's pose in the base frame.
  virtual CVector locate(Loc loc, const std::string& /*object*/) { unsupported(loc, "locate"); }
  /// `print(...)` (B7): `text` is the formatted line; the executor adds its clock.
  virtual void print(Loc loc, const std::string& /*text*/) { unsupported(loc, "print"); }

 protected:
  [[noreturn]] static void unsupported(Loc loc, const std::string& what) {
    fail(loc, "backend-unsupported", what + " is not supported by this executor");
  }
};

class Runtime {
 public:
  Runtime(const RobotDescription& robot, Executor& executor)
      : robot_(robot), executor_(executor) {}

  const RobotDescription& robot() const { return robot_; }
  Executor& executor() const { return executor_; }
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
