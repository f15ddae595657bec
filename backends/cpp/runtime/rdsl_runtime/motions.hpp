// rdsl runtime: the geometry of every motion kind (docs/language.md B3, B4) for the trace
// executor: joint targets, sampled joint and TCP paths, contact, followers.
//
// Ports of rdsl.backends.planning.cartesian (CartesianSolver: the IK of Cartesian targets,
// seeded with the request's start joints, the redundancy pulled toward the run's start state
// along the path to the TCP, the `setTool` offset), rdsl.backends.planning.motions
// (plan_path: moveLinear, moveArc, moveRelative, contactMove, moveVia, follow; joint_motion:
// the sampled joint line of moveTo and state motions) and of the geometric questions of
// rdsl.backends.trace.robot_state (flange and TCP from joint values, grippers and their
// chains, whether a gripper motion closes). Errors are PlanningError with Python's code and
// message; the caller prefixes `motion.describe() + ": "` (a follower: "S cannot follow
// M.describe(): " and code follow-infeasible), as the Python recorder does.
// The unit time model: every motion takes 1 s, so no durations here.
//
// How the trace executor uses it (the Python recorder's steps, trace/recorder.py):
// - per run: `CartesianSolver solver(robot, start_state)` and `Scene scene(objects)` (each
//   object `object_from_decl(...)` at its declared pose);
// - moveTo(CVector): q = solver.solve(r, target, solver.start_of(r)); the samples are
//   solver.joint_motion(r, start, q); moveTo(JVector) and states: joint_motion(r, start, end);
// - moveLinear, moveArc, moveRelative, contactMove, moveVia, follow: plan = solver.plan_path(r):
//   target_joints plan.joints, target_pose matrix_to_si(plan.pose), plan.via_poses, plan.contact;
// - contactMove: scene.obstacles_and_held(gripper_of(robot, chain), tcp or none) fills
//   r.obstacles and r.held (the TCP only when the gripper holds something);
// - follows: on entry X = rigid_inverse(tcp(M)) * tcp(S) (solver.tcp); for each motion of M,
//   a "follow" request with r.master_path = M's tcp_path and r.offset = X;
// - grasp / release / carry: solver.tcp(chain, joints, tool), scene.grasp_target(position_of
//   (tcp), gripper), scene.grasp, scene.release, scene.carry; closes(robot, ...) decides;
// - getPosition, locate: matrix_to_cvector(apply_pose(inverse(E), pose)).
#pragma once

#include <Eigen/Dense>
#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "rdsl_runtime/kinematics.hpp"
#include "rdsl_runtime/paths.hpp"
#include "rdsl_runtime/poses.hpp"
#include "rdsl_runtime/runtime.hpp"
#include "rdsl_runtime/world.hpp"

namespace rdsl_rt {

constexpr int kMaxRefinements = 4;  // joint_motion doubles its samples at most this often

/// One motion to plan (Python's PlanRequest). `kind`: "moveTo", "state", "moveLinear",
/// "moveArc", "moveRelative", "contactMove", "moveVia" or "follow" (a follower's derived
/// motion). `start_joints`: SI, none where unknown (after an unsolved motion). `target`: the
/// CVector mapped by the current Transformation E; for moveRelative the tool-frame
/// displacement d, not mapped. `vias`: moveVia's v1..vn or moveArc's via, mapped by E.
/// `tool`: the chain's setTool offset. `transformation`: E, for moveRelative (none: the
/// identity). contactMove: `obstacles` and `held` (Scene::obstacles_and_held). follow:
/// `master_path`, the master's TCP poses at its samples, and `offset` X = pose(M)^-1 pose(S).
struct PathRequest {
  std::string component;
  std::string kind;
  std::vector<std::string> joints;
  std::vector<std::optional<double>> start_joints;
  std::optional<CVector> target;
  std::vector<CVector> vias;
  std::optional<CVector> tool;
  std::optional<Transformation> transformation;
  std::vector<WorldObject> obstacles;
  std::vector<HeldObject> held;
  std::vector<Matrix4> master_path;
  std::optional<Matrix4> offset;
};

/// A motion's geometry (motions.py PathPlan): the end (`joints`, SI; `pose`, the TCP), the
/// samples (`joint_path`, `tcp_path`), the TCP's travel `length` (m), a contactMove's
/// `contact` (none: it travelled to its target), a moveVia's `via_poses` (SI), and whether
/// the path is travelled at the approach speed (`approach`: a contactMove).
struct PathPlan {
  JointValues joints;
  Matrix4 pose = Matrix4::Identity();
  std::vector<JointValues> joint_path;
  std::vector<Matrix4> tcp_path;
  double length = 0.0;
  std::optional<ContactHit> contact;
  std::vector<Pose6> via_poses;
  bool approach = false;
};

/// A joint-space motion's samples: the joint line and, for a chain, the TCP there.
struct JointMotionPath {
  std::vector<JointValues> joint_path;
  std::optional<std::vector<Matrix4>> tcp_path;
};

/// `[x, y, z, roll, pitch, yaw]` with `.4g` (cartesian.py describe_pose).
inline std::string describe_cvector(const CVector& v) {
  std::string out = "[";
  for (std::size_t i = 0; i < 6; ++i) out += (i ? ", " : "") + g4(v.values[i]);
  return out + "]";
}

/// A Python tuple of names: `('a', 'b')`, `('a',)`.
inline std::string python_names(const std::vector<std::string>& names) {
  std::string out = "(";
  for (std::size_t i = 0; i < names.size(); ++i) out += (i ? ", '" : "'") + names[i] + "'";
  return out + (names.size() == 1 ? ",)" : ")");
}

/// A fraction as a percentage that never rounds a failure up to 100% or down to 0%.
inline std::string percent(double fraction) {
  const double value = 100.0 * fraction;
  if (0.0 < value && value < 1.0) return "less than 1%";
  if (value < 100.0) {
    return std::to_string(static_cast<long>(std::min(std::floor(value), 99.0))) + "%";
  }
  return "100%";
}

/// The length of the TCP's polyline through the poses, metres.
inline double travel(const std::vector<Matrix4>& poses) {
  double total = 0.0;
  for (std::size_t k = 0; k + 1 < poses.size(); ++k) {
    total += (position_of(poses[k + 1]) - position_of(poses[k])).norm();
  }
  return total;
}

/// The end of moveRelative(d) from the TCP pose T under E (B3): E(E^-1(T) d).
inline Matrix4 relative_end(const Matrix4& start, const CVector& displacement,
                            const std::optional<Transformation>& transformation) {
  const Transformation e = transformation ? *transformation : identity();
  const Matrix4 unmapped = apply_pose(inverse(e), start);
  const Matrix4 moved = unmapped * cvector_to_matrix(displacement);
  return apply_pose(e, moved);
}

/// The IK and the path geometry of one robot's motions (cartesian.py CartesianSolver and
/// motions.py). `start` is the run's start configuration (every actuated joint, SI): the
/// null-space rest of the IK and the value of a joint a request does not know.
class CartesianSolver {
 public:
  CartesianSolver(const RobotDescription& robot, std::map<std::string, double> start)
      : robot_(robot), start_(std::move(start)) {}

  const RobotDescription& robot() const { return robot_; }
  const std::map<std::string, double>& start() const { return start_; }

  /// Whether `component` is a chain with a TCP whose kinematics the program carries.
  bool has_tcp(const std::string& component) const {
    return robot_.chains.count(component) > 0;
  }

  /// The FK/IK of a chain's TCP, built on first use; PlanningError for one without.
  ChainSolver& kinematics(const std::string& component) {
    auto found = solvers_.find(component);
    if (found != solvers_.end()) return found->second;
    auto chain = robot_.chains.find(component);
    if (chain == robot_.chains.end()) {
      throw PlanningError("no kinematics for " + component + ": it is not a chain with a "
                          "tool centre point");
    }
    return solvers_.try_emplace(component, chain->second).first->second;
  }

  /// The request's start joints, a joint it does not know at the run's start value (or 0).
  JointValues start_of(const PathRequest& request) const {
    JointValues out;
    for (std::size_t k = 0; k < request.joints.size(); ++k) {
      const auto& v = request.start_joints[k];
      if (v) {
        out.push_back(*v);
      } else {
        auto s = start_.find(request.joints[k]);
        out.push_back(s == start_.end() ? 0.0 : s->second);
      }
    }
    return out;
  }

  /// Where the IK pulls the redundancy: the run's start state along the path to the TCP; a
  /// joint that does not move the TCP keeps its value `start`.
  JointValues rest(const std::string& component, const std::vector<std::string>& joints,
                   const JointValues& start) const {
    const Chain& chain = robot_.chains.at(component);
    JointValues out;
    for (std::size_t k = 0; k < joints.size(); ++k) {
      auto s = start_.find(joints[k]);
      const bool on_path = k < chain.rest_on_path.size() && chain.rest_on_path[k];
      out.push_back(on_path && s != start_.end() ? s->second : start[k]);
    }
    return out;
  }

  /// The TCP pose (4x4) of a chain at its joints (SI, JVector order): the link frame times
  /// the setTool offset; none for a component without a TCP.
  std::optional<Matrix4> tcp_pose(const std::string& component, const JointValues& q,
                                  const std::optional<CVector>& tool = std::nullopt) {
    if (!has_tcp(component)) return std::nullopt;
    return Matrix4(fk_pose(kinematics(component), q) * tool_matrix(tool));
  }

  /// The kinematics of the request's chain, checked against the request's joints.
  ChainSolver& chain(const PathRequest& request) {
    if (!has_tcp(request.component)) {
      throw PlanningError(request.component + " has no tool centre point to move",
                          "unreachable-pose");
    }
    ChainSolver& kin = kinematics(request.component);
    std::vector<std::string> names;
    for (std::size_t k = 0; k < kin.dof(); ++k) names.push_back(kin.joint(k).name);
    if (names != request.joints) {
      throw PlanningError("the joints of " + request.component + " are " + python_names(names) +
                          ", the motion names " + python_names(request.joints));
    }
    return kin;
  }

  /// The SI joint targets of moveTo(CVector): the TCP (setTool offset included) at `target`,
  /// from `start` (start_of(request)).
  JointValues solve(const PathRequest& request, const CVector& target, const JointValues& start) {
    if (!has_tcp(request.component)) {
      throw PlanningError(request.component + " has no tool centre point to place at " +
                              describe_cvector(target),
                          "unreachable-pose");
    }
    ChainSolver& kin = chain(request);
    const JointValues pull = rest(request.component, request.joints, start);
    const Matrix4 link_target = cvector_to_matrix(target) * tool_inverse(request.tool);
    const IkResult result =
        kin.ik(position_of(link_target), link_target.block<3, 3>(0, 0), start, pull);
    if (!result.ok) {
      throw PlanningError("the pose " + describe_cvector(target) +
                              " (metres, degrees) is not reachable by " + request.component +
                              ": the closest configuration found is " +
                              fixed(result.position_error * 1000, 1) + " mm and " +
                              fixed(result.orientation_error * kRadToDeg, 1) + " degrees away",
                          "unreachable-pose");
    }
    return result.q;
  }

  /// The geometry of a path motion (moveLinear, moveArc, moveRelative, contactMove, moveVia,
  /// follow), or PlanningError (motions.py plan_path).
  PathPlan plan_path(const PathRequest& request) {
    ChainSolver& kin = chain(request);
    const JointValues start = start_of(request);
    const Matrix4 tool = tool_matrix(request.tool);
    const Matrix4 here = fk_pose(kin, start) * tool;
    const std::string what = request.kind + " of " + request.component;
    if (request.kind == "moveLinear") {
      return follow_cartesian(kin, request, start, straight_path(here, target_of(request)), what,
                              "path-infeasible");
    }
    if (request.kind == "moveArc") {
      if (request.vias.size() != 1) {
        throw PlanningError(what + " needs one via point, got " +
                                std::to_string(request.vias.size()),
                            "missing-target");
      }
      const CVector& via = request.vias[0];
      const Matrix4 end = target_of(request);
      CartesianPath arc;
      try {
        arc = arc_path(here, Eigen::Vector3d(via.values[0], via.values[1], via.values[2]), end);
      } catch (const PlanningError& err) {
        throw PlanningError(what + ": " + err.message, err.code);
      }
      return follow_cartesian(kin, request, start, arc, what, "path-infeasible");
    }
    if (request.kind == "moveRelative") {
      if (!request.target) throw PlanningError(what + " needs a CVector displacement",
                                               "missing-target");
      const Matrix4 end = relative_end(here, *request.target, request.transformation);
      return follow_cartesian(kin, request, start, straight_path(here, end),
                              what + " leaves the workspace", "outside-workspace");
    }
    if (request.kind == "contactMove") {
      const CartesianPath full = straight_path(here, target_of(request));
      const std::optional<ContactHit> hit =
          first_contact(full, request.obstacles, request.held);
      const CartesianPath path = hit ? straight_path(here, full.pose_at(hit->fraction)) : full;
      PathPlan plan = follow_cartesian(kin, request, start, path,
                                       what + " leaves the workspace", "outside-workspace");
      plan.contact = hit;
      plan.approach = true;
      return plan;
    }
    if (request.kind == "moveVia") return via(kin, request, start, tool, what);
    if (request.kind == "follow") return follow(kin, request, start, tool);
    throw PlanningError(request.kind + " is not a path motion", "internal");
  }

  /// (joint_path, tcp_path) of a joint-space motion (moveTo, state) from start to end: the
  /// joint line sampled so that no joint moves more than 2 degrees and, for a chain, the TCP
  /// no more than 5 mm and 2 degrees between samples; no tcp_path for a group without a TCP.
  JointMotionPath joint_motion(const PathRequest& request, const JointValues& start,
                               const JointValues& end) {
    if (!has_tcp(request.component)) return {joint_line(start, end), std::nullopt};
    ChainSolver* kin = nullptr;
    try {
      kin = &chain(request);
    } catch (const PlanningError&) {
      return {joint_line(start, end), std::nullopt};
    }
    const Matrix4 tool = tool_matrix(request.tool);
    double step = kMaxAngleRad;
    JointMotionPath out;
    for (int refinement = 0; refinement < kMaxRefinements; ++refinement) {
      out.joint_path = joint_line(start, end, step);
      std::vector<Matrix4> tcp;
      for (const JointValues& q : out.joint_path) tcp.push_back(fk_pose(*kin, q) * tool);
      double worst = 0.0;
      for (std::size_t k = 0; k + 1 < tcp.size(); ++k) {
        const double moved = (position_of(tcp[k + 1]) - position_of(tcp[k])).norm() / kMaxStepM;
        const double turned = angular_distance(tcp[k].block<3, 3>(0, 0),
                                               tcp[k + 1].block<3, 3>(0, 0)) / kMaxAngleRad;
        worst = std::max(worst, std::max(moved, turned));
      }
      out.tcp_path = std::move(tcp);
      if (worst <= 1.0) break;
      step /= std::ceil(worst * 1.05);
    }
    return out;
  }

  // --- robot_state.py: TCP poses from joint values, grippers ---------------------------

  /// The pose of the component's end-effector link (4x4) at `joints` (name -> SI; a joint
  /// missing or unknown takes the robot's default start value); PlanningError `internal`
  /// when a value is not known at all.
  Matrix4 flange(const std::string& component,
                 const std::map<std::string, std::optional<double>>& joints) {
    ChainSolver& kin = kinematics(component);
    JointValues values;
    for (std::size_t k = 0; k < kin.dof(); ++k) {
      const std::string& name = kin.joint(k).name;
      auto given = joints.find(name);
      std::optional<double> value;
      if (given != joints.end()) value = given->second;
      if (!value) {
        auto s = robot_.start_joints.find(name);
        if (s != robot_.start_joints.end()) value = s->second;
      }
      if (!value) throw PlanningError("the value of joint " + name + " is not known", "internal");
      values.push_back(*value);
    }
    return fk_pose(kin, values);
  }

  /// The TCP pose: the end-effector link's frame times the tool offset (B6).
  Matrix4 tcp(const std::string& component,
              const std::map<std::string, std::optional<double>>& joints,
              const std::optional<CVector>& tool = std::nullopt) {
    const Matrix4 link = flange(component, joints);
    return tool ? Matrix4(link * tool_matrix(tool)) : link;
  }

 private:
  static Matrix4 target_of(const PathRequest& request) {
    if (!request.target) {
      throw PlanningError(request.kind + " of " + request.component + " needs a CVector target",
                          "missing-target");
    }
    const CVector& v = *request.target;
    for (double x : v.values) {
      if (!std::isfinite(x)) {
        std::string listed = "[";
        for (std::size_t i = 0; i < 6; ++i) listed += (i ? ", " : "") + python_repr(v.values[i]);
        throw PlanningError("the pose " + listed + "] is not finite", "unreachable-pose");
      }
    }
    return cvector_to_matrix(v);
  }

  /// Solve a straight or arc TCP path from `start`; where it fails, PlanningError `code`
  /// with `message` (what moves) and how much of the path was feasible.
  static PathPlan follow_cartesian(ChainSolver& kin, const PathRequest& request,
                                   const JointValues& start, const CartesianPath& path,
                                   const std::string& message, const std::string& code) {
    const std::vector<double> fractions = sample_fractions(path);
    std::vector<Matrix4> tcp, link;
    const Matrix4 inverse_tool = tool_inverse(request.tool);
    for (double s : fractions) {
      tcp.push_back(path.pose_at(s));
      link.push_back(tcp.back() * inverse_tool);
    }
    const PathSolution solution = solve_path(kin, link, start, fractions);
    if (!solution.ok) {
      throw PlanningError(message + ": inverse kinematics follows only " +
                              percent(solution.fraction) + " of the " +
                              (path.arc ? "circle arc" : "straight path") + " (" +
                              solution.reason + ")",
                          code);
    }
    PathPlan plan;
    plan.joints = solution.joints.back();
    plan.pose = tcp.back();
    plan.joint_path = solution.joints;
    plan.tcp_path = std::move(tcp);
    plan.length = path.length();
    return plan;
  }

  /// moveVia: joint space through the IK solution of every via, without stopping.
  PathPlan via(ChainSolver& kin, const PathRequest& request, const JointValues& start,
               const Matrix4& tool, const std::string& what) {
    if (request.vias.empty()) {
      throw PlanningError(what + " needs at least one via point", "missing-target");
    }
    std::vector<Matrix4> vias, link_vias;
    const Matrix4 inverse_tool = tool_inverse(request.tool);
    for (const CVector& v : request.vias) {
      vias.push_back(cvector_to_matrix(v));
      link_vias.push_back(vias.back() * inverse_tool);
    }
    const JointValues pull = rest(request.component, request.joints, start);
    const Matrix4 end = target_of(request) * inverse_tool;
    const PathSolution solution = via_joint_path(kin, link_vias, end, start, &pull);
    if (!solution.ok) throw PlanningError(what + ": " + solution.reason, "unreachable-pose");
    PathPlan plan;
    for (const JointValues& q : solution.joints) plan.tcp_path.push_back(fk_pose(kin, q) * tool);
    plan.joints = solution.joints.back();
    plan.pose = plan.tcp_path.back();
    plan.joint_path = solution.joints;
    plan.length = travel(plan.tcp_path);
    for (const Matrix4& v : vias) plan.via_poses.push_back(matrix_to_si(v));
    return plan;
  }

  /// The derived motion of a follower (B4): pose(S) = pose(M) X at every master sample.
  static PathPlan follow(ChainSolver& kin, const PathRequest& request, const JointValues& start,
                         const Matrix4& /*tool*/) {
    if (request.master_path.empty() || !request.offset) {
      throw PlanningError("the follow motion of " + request.component + " has no master path",
                          "internal");
    }
    const std::vector<Matrix4> tcp = follower_poses(request.master_path, *request.offset);
    const Matrix4 inverse_tool = tool_inverse(request.tool);
    std::vector<Matrix4> link;
    for (const Matrix4& p : tcp) link.push_back(p * inverse_tool);
    const PathSolution solution = solve_path(kin, link, start);
    if (!solution.ok) {
      throw PlanningError("inverse kinematics follows only " + percent(solution.fraction) +
                              " of the master's path (" + solution.reason + ")",
                          "follow-infeasible");
    }
    PathPlan plan;
    plan.joints = solution.joints.back();
    plan.pose = tcp.back();
    plan.joint_path = solution.joints;
    plan.tcp_path = tcp;
    plan.length = travel(tcp);
    return plan;
  }

  const RobotDescription& robot_;
  std::map<std::string, double> start_;
  std::map<std::string, ChainSolver> solvers_;
};

/// The gripper an end effector puts on `chain` (B5), or "" (robot_state.py gripper_of).
inline std::string gripper_of(const RobotDescription& robot, const std::string& chain) {
  for (const EndEffector& e : robot.end_effectors) {
    if (e.parent_group == chain) return e.group;
  }
  return "";
}

/// Gripper -> the chain carrying it: the first end effector naming the gripper.
inline std::map<std::string, std::string> gripper_chains(const RobotDescription& robot) {
  std::map<std::string, std::string> out;
  for (const EndEffector& e : robot.end_effectors) {
    if (!e.parent_group.empty()) out.emplace(e.group, e.parent_group);
  }
  return out;
}

/// Whether a motion of `gripper` from `start` to `target` closes it (B5: every joint moves
/// toward, or stays at, its `close` value: true), opens it (false), or none when that is
/// not known (no `close` state, an unknown value).
inline std::optional<bool> closes(const RobotDescription& robot, const std::string& gripper,
                                  const std::vector<std::string>& joints,
                                  const std::vector<std::optional<double>>& start,
                                  const std::optional<JointValues>& target) {
  auto group = robot.states.find(gripper);
  if (group == robot.states.end() || !target) return std::nullopt;
  auto close = group->second.find("close");
  if (close == group->second.end()) return std::nullopt;
  for (std::size_t k = 0; k < joints.size(); ++k) {
    auto goal = close->second.find(joints[k]);
    if (goal == close->second.end()) continue;
    if (!start[k]) return std::nullopt;
    if (std::abs((*target)[k] - goal->second) > std::abs(*start[k] - goal->second) + 1e-12) {
      return false;
    }
  }
  return true;
}

}  // namespace rdsl_rt
