// rdsl runtime: the `trace` executor. No ROS: every motion takes 1 s (the `unit` time model)
// and the program prints the trace JSON of docs/design.md to stdout.
//
// It is a second implementation of the Python trace model (rdsl.backends.trace: the
// recorder, runner and UnitPlanner) and keeps its rules:
// - planning (motions.hpp, a port of planning/motions.py and cartesian.py): JVector targets
//   in SI within the joint limits, Cartesian targets by inverse kinematics seeded where the
//   previous motion of the joints ended (an unreachable pose is an `unreachable-pose` error
//   with the Python message), named states from the SRDF, the paths of moveLinear, moveArc,
//   moveRelative, contactMove, moveVia and of a follower (B3, B4);
// - placing (schedule.hpp): A9 and B4 (one-way syncs, `together` steps placed when the block
//   ends, a follower's motion with its master's), B6 (the program clock: a getter or `locate`
//   sets it to when what it waits for has ended; a motion issued at clock c starts no
//   earlier than c);
// - the world (world.hpp, B5): a closing gripper grasps at its end, an opening one releases
//   at its start, held objects follow their chain, contactMove records contact or none;
// - `print` writes `[clock] text` to stderr (stdout carries the trace) and a print event.
// Time limit (`--max-time S`; 60 s for a program with a `repeat` forever or a `while`): a
// motion starting at or after it, or a sync releasing after it, is not run; a long loop ends
// the run once a whole iteration ran nothing, a loop without end after 10,000 idle
// iterations.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <functional>
#include <iostream>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "rdsl_runtime/joints.hpp"
#include "rdsl_runtime/kinematics.hpp"
#include "rdsl_runtime/motions.hpp"
#include "rdsl_runtime/runtime.hpp"
#include "rdsl_runtime/schedule.hpp"
#include "rdsl_runtime/world.hpp"

namespace rdsl_rt {

constexpr double kDefaultForeverLimit = 60.0;
constexpr long kMaxIdleIterations = 10000;
constexpr double kLongLoop = 1000;
constexpr double kUnitDuration = 1.0;

struct TraceMotion {
  long id;
  std::string component;
  std::string kind;
  Loc loc;
  std::vector<std::string> joints;
  std::optional<std::vector<double>> target_joints;
  std::optional<Pose6> target_pose;
  Placement placement;
  std::vector<int> calls;
  std::optional<long> master;
  std::optional<int> step;
  std::vector<Pose6> via_poses;
};

struct TraceSync {
  int line;
  std::vector<std::string> components;
  double time;
  std::optional<std::vector<std::string>> after;  // a one-way sync
};

struct TraceEvent {
  double time;
  std::string kind;
  int line;
  std::optional<std::string> message;
  std::string component;  // Part B events ("" where none)
  std::string object;
  std::optional<std::string> text;    // print
  std::optional<Eigen::Vector3d> point;  // contact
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

inline std::string json_names(const std::vector<std::string>& names) {
  return json_list(names, json_string);
}

inline std::string json_pose(const Pose6& pose) { return json_list(pose, json_number); }

// --- the executor -----------------------------------------------------------------------

class TraceExecutor : public Executor {
 public:
  /// `start`: the SI joint values the run starts from (A9: a named SRDF state).
  TraceExecutor(const RobotDescription& robot, std::optional<double> max_time,
                const std::map<std::string, double>& start)
      : robot_(robot), limit_(max_time), solver_(robot, start),
        grippers_(gripper_chains(robot)) {
    if (!limit_ && robot.has_forever_repeat) limit_ = kDefaultForeverLimit;
    for (const auto& entry : start) joints_now_[entry.first] = entry.second;
  }

  // --- motions -------------------------------------------------------------------------

  void motion(const MotionEvent& m) override {
    for (const Follows& f : follows_) {
      for (const std::string& joint : robot_.joints_of(f.follower)) {
        if (std::find(m.joints.begin(), m.joints.end(), joint) != m.joints.end()) {
          fail(m.loc, "follower-moved",
               m.describe() + " moves " + f.follower + ", which follows " + f.master +
                   " in the block at line " + std::to_string(f.loc.line));
        }
      }
    }
    PathRequest request;
    try {
      request = make_request(m);
    } catch (const PlanningError& err) {
      motion_error(m, err.code, err.message);
    }
    Pending pending = issue(m, m.kind, request, plan(m, request));
    for (const Follows& f : follows_) {
      if (f.master == m.component) pending.companions.push_back(follower(f, m, pending));
    }
    if (!together_.empty()) {
      Together& block = together_.back();
      auto queue = block.queued.find(m.component);
      if (queue != block.queued.end()) {
        queue->second.push_back(std::move(pending));
        return;
      }
    }
    place({std::move(pending)}, std::nullopt);
  }

  void sync(Loc loc, const std::vector<std::string>& components) override {
    place_sync(loc, components, nullptr);
  }

  void sync_after(Loc loc, const std::vector<std::string>& components,
                  const std::vector<std::string>& after) override {
    place_sync(loc, components, &after);
  }

  void iteration(Loc loc, Int count, Int index) override { watch(loc, count, index, "repeat"); }
  void while_iteration(Loc loc, Int index) override { watch(loc, -1, index, "while"); }

  // --- settings, blocks, print, getters ------------------------------------------------

  void set_number(Loc, const std::string& component, const std::string& kind,
                  double value) override {
    (kind == "setSpeed" ? speed_ : max_force_)[component] = value;
  }

  void set_tool(Loc, const std::string& component, const CVector& tool) override {
    tools_[tool_key(component)] = tool;
  }

  void block(Loc loc, const std::string& kind, const std::vector<std::string>& components,
             bool entering) override {
    if (kind == "together" && !entering) {
      close_together();
      return;
    }
    if (kind == "follows" && !entering) follows_.pop_back();
    place_sync(loc, components, nullptr);
    if (!entering) return;
    if (kind == "together") {
      Together block{components, loc, {}};
      for (const std::string& c : components) block.queued[c];
      together_.push_back(std::move(block));
      return;
    }
    const std::string& follower = components[0];
    const std::string& master = components[1];
    try {
      const Matrix4 offset = tcp(master).inverse() * tcp(follower);
      follows_.push_back(Follows{follower, master, offset, loc});
    } catch (const PlanningError& err) {
      fail(loc, "follow-infeasible", follower + " follows " + master + ": " + err.message);
    }
  }

  void print(Loc loc, const std::string& text) override {
    std::cerr << clock_prefix(clock_) << text << "\n";
    TraceEvent e{clock_, "print", loc.line, std::nullopt, "", "", text, std::nullopt};
    events_.push_back(std::move(e));
  }

  CVector get_position(Loc loc, const std::string& component,
                       const Transformation& current) override {
    wait_for(loc, component, "getPosition");
    try {
      return matrix_to_cvector(apply_pose(inverse(current), tcp(component)));
    } catch (const PlanningError& err) {
      fail(loc, err.code, component + ".getPosition(): " + err.message);
    }
  }

  JVector get_joints(Loc loc, const std::string& component) override {
    wait_for(loc, component, "getJoints");
    JVector out;
    for (const std::string& joint : robot_.joints_of(component)) {
      auto now = joints_now_.find(joint);
      if (now == joints_now_.end() || !now->second) {
        fail(loc, "internal", component + ".getJoints(): the value of joint " + joint +
                                  " is not known");
      }
      auto spec = robot_.joints.find(joint);
      const bool linear = spec != robot_.joints.end() && spec->second.kind == "prismatic";
      out.values.push_back(linear ? *now->second : *now->second * kRadToDeg);
    }
    return out;
  }

  bool get_flag(Loc loc, const std::string& component, const std::string& kind) override {
    wait_for(loc, component, kind);
    if (kind == "contact") {
      auto found = contact_.find(component);
      return found != contact_.end() && found->second;
    }
    return !scene_.held_by(component).empty();
  }

  CVector locate(Loc loc, const std::string& object, const Transformation& current) override {
    no_getter_in_together("locate(" + object + ")", loc);
    clock_ = std::max(clock_, schedule_.all_finished());
    const std::optional<Matrix4> pose = scene_.pose(object);
    if (!pose) fail(loc, "internal", "no object " + object);
    TraceEvent e{clock_, "locate", loc.line, std::nullopt, "", object, std::nullopt,
                 std::nullopt};
    events_.push_back(std::move(e));
    return matrix_to_cvector(apply_pose(inverse(current), *pose));
  }

  void objects(const std::vector<ObjectSpec>& declared) override {
    std::vector<WorldObject> world;
    for (const ObjectSpec& o : declared) {
      world.push_back(object_from_decl(o.name, o.shape == "cylinder", o.size, o.fixed, o.pose));
      shapes_[o.name] = o.shape;
    }
    scene_ = Scene(world);
  }

  void finish() override {
    while (!together_.empty()) close_together();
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
          << ", \"col\": " << m.loc.col << ",\n     \"joints\": " << json_names(m.joints)
          << ",\n     \"target_joints\": "
          << (m.target_joints ? json_list(*m.target_joints, json_number) : "null")
          << ",\n     \"target_pose\": " << (m.target_pose ? json_pose(*m.target_pose) : "null")
          << ", \"reached_pose\": null, \"start\": " << json_number(m.placement.start)
          << ", \"end\": " << json_number(m.placement.end)
          << ", \"after\": " << json_list(m.placement.after, [](long a) { return std::to_string(a); })
          << ", \"planned_start\": " << json_number(m.placement.start)
          << ", \"planned_end\": " << json_number(m.placement.end);
      if (!m.calls.empty()) {
        out << ", \"calls\": " << json_list(m.calls, [](int c) { return std::to_string(c); });
      }
      if (m.master) out << ", \"master\": " << *m.master;
      if (m.step) out << ", \"step\": " << *m.step;
      if (!m.via_poses.empty()) out << ", \"via_poses\": " << json_list(m.via_poses, json_pose);
      out << "}";
    }
    out << (motions_.empty() ? "" : "\n  ") << "],\n  \"syncs\": [";
    for (std::size_t i = 0; i < syncs_.size(); ++i) {
      const TraceSync& s = syncs_[i];
      out << (i ? ",\n" : "\n") << "    {\"line\": " << s.line
          << ", \"components\": " << json_names(s.components)
          << ", \"time\": " << json_number(s.time);
      if (s.after) out << ", \"after\": " << json_names(*s.after);
      out << "}";
    }
    out << (syncs_.empty() ? "" : "\n  ") << "],";
    if (!scene_.empty()) {
      out << "\n  \"objects\": [";
      bool first = true;
      for (const SceneObject& o : scene_.objects()) {
        out << (first ? "\n" : ",\n") << "    {\"name\": " << json_string(o.object.name)
            << ", \"shape\": " << json_string(shapes_.at(o.object.name))
            << ", \"size\": " << json_list(o.object.size, json_number)
            << ", \"fixed\": " << (o.object.fixed ? "true" : "false")
            << ", \"initial_pose\": " << json_pose(matrix_to_si(o.initial))
            << ", \"final_pose\": " << json_pose(matrix_to_si(o.object.pose)) << "}";
        first = false;
      }
      out << "\n  ],";
    }
    out << "\n  \"events\": [";
    for (std::size_t i = 0; i < events_.size(); ++i) {
      const TraceEvent& e = events_[i];
      out << (i ? ",\n" : "\n") << "    {\"time\": " << json_number(e.time)
          << ", \"kind\": " << json_string(e.kind) << ", \"line\": " << e.line;
      if (e.message) out << ", \"message\": " << json_string(*e.message);
      if (!e.component.empty()) out << ", \"component\": " << json_string(e.component);
      if (!e.object.empty()) out << ", \"object\": " << json_string(e.object);
      if (e.text) out << ", \"text\": " << json_string(*e.text);
      if (e.point) {
        out << ", \"point\": [" << json_number((*e.point)(0)) << ", "
            << json_number((*e.point)(1)) << ", " << json_number((*e.point)(2)) << "]";
      }
      if (e.kind == "contact") out << ", \"force\": null";
      out << "}";
    }
    out << (events_.empty() ? "" : "\n  ") << "]\n}\n";
    return out.str();
  }

 private:
  using Joints = std::map<std::string, std::optional<double>>;

  /// A planned motion waiting to be placed (recorder.py Pending).
  struct Pending {
    long id = 0;
    MotionEvent event;
    std::string kind;
    std::optional<JointValues> target_joints;
    std::optional<Pose6> target_pose;
    std::vector<JointValues> joint_path;
    std::optional<std::vector<Matrix4>> tcp_path;
    std::optional<ContactHit> contact;
    std::vector<Pose6> via_poses;
    std::vector<std::optional<double>> start_joints;
    Joints joints_after;
    double not_before = 0.0;
    std::optional<long> master;
    std::vector<Pending> companions;
  };

  /// Where a placed motion's joints are between its start and end (for joints_at).
  struct Placed {
    std::vector<std::string> joints;
    double start;
    double end;
    std::vector<std::optional<double>> start_joints;
    std::vector<JointValues> path;  // SI samples from start to end, evenly in time

    std::optional<JointValues> at(double t) const {
      if (path.empty()) return std::nullopt;
      if (end <= start || path.size() == 1) return path.back();
      const double x = std::min(std::max((t - start) / (end - start), 0.0), 1.0) *
                       static_cast<double>(path.size() - 1);
      const std::size_t i = std::min(static_cast<std::size_t>(x), path.size() - 2);
      const double f = x - static_cast<double>(i);
      JointValues out;
      for (std::size_t k = 0; k < path[i].size(); ++k) {
        out.push_back(path[i][k] + (path[i + 1][k] - path[i][k]) * f);
      }
      return out;
    }
  };

  struct Follows {
    std::string follower;
    std::string master;
    Matrix4 offset;  // X = pose(M)^-1 pose(S)
    Loc loc;
  };

  struct Together {
    std::vector<std::string> components;
    Loc loc;
    std::map<std::string, std::vector<Pending>> queued;
  };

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
    events_.push_back(TraceEvent{time, kind, loc.line, message, "", "", std::nullopt,
                                 std::nullopt});
  }

  void watch(Loc loc, Int count, Int index, const char* loop) {
    const double remaining = count < 0 ? std::numeric_limits<double>::infinity()
                                       : static_cast<double>(count - index - 1);
    if (!(remaining > kLongLoop)) return;
    LoopWatch& w = loops_[std::make_pair(loc.line, loc.col)];
    const long issued = issued_;
    const long ran = static_cast<long>(motions_.size());
    bool stop_now = false;
    if (index == 0 || !w.seen) {
      w.idle = 0;
    } else {
      const long issued_in_body = issued - w.issued_at_start;
      const long ran_in_body = ran - w.ran_at_start;
      w.idle = issued_in_body == 0 ? w.idle + 1 : 0;
      if (issued_in_body && !ran_in_body) {
        stop_now = true;
      } else if (w.idle >= kMaxIdleIterations && count < 0) {
        stop("idle-loop", loc,
             std::string("stopped a ") + loop + " that issued no motion in " +
                 std::to_string(kMaxIdleIterations) + " iterations");
        stop_now = true;
      }
    }
    w.issued_at_start = issued;
    w.ran_at_start = ran;
    w.seen = true;
    if (stop_now) throw StopRun{};
  }

  // --- planning ------------------------------------------------------------------------

  std::string tool_key(const std::string& component) const {
    auto found = robot_.tcp_links.find(component);
    return found == robot_.tcp_links.end() ? component : found->second;
  }

  std::optional<CVector> tool(const std::string& component) const {
    auto found = tools_.find(tool_key(component));
    if (found == tools_.end()) return std::nullopt;
    return found->second;
  }

  Matrix4 tcp(const std::string& component) { return tcp(component, joints_now_); }
  Matrix4 tcp(const std::string& component, const Joints& joints) {
    return solver_.tcp(component, joints, tool(component));
  }

  PathRequest make_request(const MotionEvent& m) {
    PathRequest r;
    r.component = m.component;
    r.kind = m.kind;
    r.joints = m.joints;
    for (const std::string& joint : m.joints) {
      auto now = joints_now_.find(joint);
      r.start_joints.push_back(now == joints_now_.end() ? std::nullopt : now->second);
    }
    if (m.joint_target) {
      // a JVector target: planned by jvector_to_si
    } else {
      r.target = m.cartesian;
    }
    r.vias = m.vias;
    r.tool = tool(m.component);
    if (m.kind == "moveRelative") r.transformation = m.transformation;
    if (m.kind == "contactMove") {
      const std::string gripper = gripper_of(robot_, m.component);
      std::optional<Matrix4> here;
      if (!gripper.empty() && !scene_.held_by(gripper).empty()) here = tcp(m.component);
      scene_.obstacles_and_held(gripper, here, r.obstacles, r.held);
    }
    return r;
  }

  struct Planned {
    std::optional<JointValues> target_joints;
    std::optional<Pose6> target_pose;
    std::vector<JointValues> joint_path;
    std::optional<std::vector<Matrix4>> tcp_path;
    std::optional<ContactHit> contact;
    std::vector<Pose6> via_poses;
  };

  static bool path_kind(const std::string& kind) {
    return kind == "moveLinear" || kind == "moveArc" || kind == "moveRelative" ||
           kind == "contactMove" || kind == "moveVia" || kind == "follow";
  }

  /// UnitPlanner.plan: the geometry of the motion (the duration is always 1 s).
  Planned plan_unit(const MotionEvent& m, const PathRequest& request) {
    Planned out;
    if (path_kind(request.kind)) {
      PathPlan plan = solver_.plan_path(request);
      out.target_joints = plan.joints;
      out.target_pose = matrix_to_si(plan.pose);
      out.joint_path = std::move(plan.joint_path);
      out.tcp_path = std::move(plan.tcp_path);
      out.contact = plan.contact;
      out.via_poses = std::move(plan.via_poses);
      return out;
    }
    if (m.joint_target) {
      out.target_joints = jvector_to_si(robot_, m, *m.joint_target);
    } else if (m.cartesian) {
      if (!all_finite(*m.cartesian)) {
        motion_error(m, "unreachable-pose", "the pose " + pose_list(*m.cartesian) + " is not finite");
      }
      out.target_pose = pose_to_si(cvector_to_pose(*m.cartesian));
      out.target_joints = solver_.solve(request, *m.cartesian, solver_.start_of(request));
    } else {
      out.target_joints = state_joints(m);
    }
    if (out.target_joints) {  // a joint-space motion's samples (for grasping, followers)
      JointMotionPath path =
          solver_.joint_motion(request, solver_.start_of(request), *out.target_joints);
      out.joint_path = std::move(path.joint_path);
      out.tcp_path = std::move(path.tcp_path);
    }
    return out;
  }

  Planned plan(const MotionEvent& m, const PathRequest& request) {
    try {
      return plan_unit(m, request);
    } catch (const PlanningError& err) {
      motion_error(m, err.code, err.message);
    }
  }

  Pending issue(const MotionEvent& m, const std::string& kind, const PathRequest& request,
                Planned planned, std::optional<long> master = std::nullopt) {
    Pending p;
    p.id = issued_++;
    p.event = m;
    p.kind = kind;
    p.start_joints = request.start_joints;
    for (std::size_t i = 0; i < m.joints.size(); ++i) {
      joints_now_[m.joints[i]] =
          planned.target_joints ? std::optional<double>((*planned.target_joints)[i]) : std::nullopt;
    }
    p.target_joints = std::move(planned.target_joints);
    p.target_pose = planned.target_pose;
    p.joint_path = std::move(planned.joint_path);
    p.tcp_path = std::move(planned.tcp_path);
    p.contact = planned.contact;
    p.via_poses = std::move(planned.via_poses);
    p.joints_after = joints_now_;
    p.not_before = clock_;
    p.master = master;
    return p;
  }

  /// The derived motion of the follower S for a motion of the master M (B4).
  Pending follower(const Follows& f, const MotionEvent& m, const Pending& master) {
    MotionEvent derived;
    derived.loc = m.loc;
    derived.component = f.follower;
    derived.kind = "follow";
    derived.joints = robot_.joints_of(f.follower);
    derived.calls = m.calls;
    PathRequest request;
    Planned planned;
    try {
      request = make_request(derived);
      if (master.tcp_path) request.master_path = *master.tcp_path;
      request.offset = f.offset;
      PathPlan plan = solver_.plan_path(request);
      planned.target_joints = plan.joints;
      planned.target_pose = matrix_to_si(plan.pose);
      planned.joint_path = std::move(plan.joint_path);
      planned.tcp_path = std::move(plan.tcp_path);
    } catch (const PlanningError& err) {
      fail(m.loc, "follow-infeasible",
           f.follower + " cannot follow " + m.describe() + ": " + err.message);
    }
    return issue(derived, "follow", request, std::move(planned), master.id);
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

  // --- placing -------------------------------------------------------------------------

  static void flatten(std::vector<Pending>& group, std::vector<Pending>& out) {
    for (Pending& p : group) {
      std::vector<Pending> companions = std::move(p.companions);
      out.push_back(std::move(p));
      flatten(companions, out);
    }
  }

  /// Place motions that start and end together (a `together` step, a master with its
  /// follower, one motion alone): the latest of their earliest starts, the longest duration.
  void place(std::vector<Pending> group, std::optional<int> step) {
    std::vector<Pending> members;
    flatten(group, members);
    std::sort(members.begin(), members.end(),
              [](const Pending& a, const Pending& b) { return a.id < b.id; });
    double start = 0.0;
    for (const Pending& m : members) {
      start = std::max(start, schedule_.earliest_start(m.event.component, m.event.joints,
                                                       m.not_before));
    }
    for (const Pending& m : members) {
      const Placement placement = schedule_.place_motion(m.id, m.event.component,
                                                         m.event.joints, kUnitDuration, start);
      if (!runs(placement.start)) {
        if (!stopped_by_limit_) {
          stopped_by_limit_ = true;
          stop("time-limit", m.event.loc,
               m.event.describe() + " and later motions start after the time limit and were "
                                    "not run");
        }
        continue;
      }
      TraceMotion t{m.id, m.event.component, m.kind, m.event.loc, m.event.joints,
                    m.target_joints, m.target_pose, placement, m.event.calls, m.master, step,
                    m.kind == "moveVia" ? m.via_poses : std::vector<Pose6>{}};
      motions_.push_back(std::move(t));
      placed_.push_back(Placed{m.event.joints, placement.start, placement.end, m.start_joints,
                               path_of(m)});
      world(m, placement.start, placement.end);
    }
  }

  static std::vector<JointValues> path_of(const Pending& m) {
    if (!m.joint_path.empty()) return m.joint_path;
    if (!m.target_joints) return {};
    JointValues start;
    for (const auto& v : m.start_joints) {
      if (!v) return {};
      start.push_back(*v);
    }
    return {start, *m.target_joints};
  }

  /// The B5 rules for one placed motion: release, grasp, carried objects, contact.
  void world(const Pending& m, double start, double end) {
    const std::string& component = m.event.component;
    const Loc loc = m.event.loc;
    auto chain = grippers_.find(component);
    if (chain != grippers_.end() && !scene_.empty()) {
      const std::optional<bool> closing =
          closes(robot_, component, m.event.joints, m.start_joints, m.target_joints);
      if (closing && !*closing) {
        release(component, start, loc, m.joints_after);
      } else if (closing && *closing) {
        grasp(component, chain->second, end, loc, joints_at(end, m.joints_after));
      }
    }
    for (const auto& entry : grippers_) {
      if (scene_.attached_to(entry.first).empty()) continue;
      const std::vector<std::string>& holder = robot_.joints_of(entry.second);
      const bool moved = std::any_of(m.event.joints.begin(), m.event.joints.end(),
                                     [&](const std::string& j) {
                                       return std::find(holder.begin(), holder.end(), j) !=
                                              holder.end();
                                     });
      if (moved) scene_.carry(entry.first, tcp(entry.second, m.joints_after));
    }
    if (m.kind == "contactMove") {
      contact_[component] = m.contact.has_value();
      if (!m.contact) {
        events_.push_back(TraceEvent{end, "no-contact", loc.line,
                                     m.event.describe() + " touched nothing", component, "",
                                     std::nullopt, std::nullopt});
      } else {
        const std::string by = m.contact->by == "tcp" ? "" : " (with the held " + m.contact->by + ")";
        events_.push_back(TraceEvent{end, "contact", loc.line,
                                     m.event.describe() + " touched " + m.contact->object + by,
                                     component, m.contact->object, std::nullopt,
                                     m.contact->point});
      }
    }
  }

  /// Every joint's value at time t (recorder.py joints_at).
  Joints joints_at(double t, const Joints& issued) const {
    Joints values = issued;
    std::vector<const Placed*> later;
    for (const Placed& p : placed_) {
      if (p.start >= t) later.push_back(&p);
    }
    std::stable_sort(later.begin(), later.end(),
                     [](const Placed* a, const Placed* b) { return a->start > b->start; });
    for (const Placed* p : later) {
      for (std::size_t k = 0; k < p->joints.size(); ++k) {
        if (p->start_joints[k]) values[p->joints[k]] = p->start_joints[k];
      }
    }
    for (const Placed& p : placed_) {
      if (p.start < t && t < p.end) {
        const std::optional<JointValues> now = p.at(t);
        if (now) {
          for (std::size_t k = 0; k < p.joints.size(); ++k) values[p.joints[k]] = (*now)[k];
        }
      }
    }
    return values;
  }

  void grasp(const std::string& gripper, const std::string& chain, double time, Loc loc,
             const Joints& joints) {
    Matrix4 at;
    try {
      at = tcp(chain, joints);
    } catch (const PlanningError&) {
      return;  // no kinematics: nothing to grasp with
    }
    const std::optional<std::string> name = scene_.grasp_target(position_of(at), gripper);
    if (name) {
      scene_.grasp(gripper, *name, at);
      events_.push_back(TraceEvent{time, "grasp", loc.line, std::nullopt, gripper, *name,
                                   std::nullopt, std::nullopt});
    }
  }

  void release(const std::string& gripper, double time, Loc loc, const Joints& joints) {
    if (scene_.held_by(gripper).empty()) return;
    const auto tcp_of = [&](const std::string& holder) {
      return tcp(grippers_.at(holder), joints);
    };
    for (const auto& released : scene_.release(gripper, tcp_of)) {
      std::optional<std::string> message;
      if (!released.second.empty()) message = "now held by " + released.second;
      events_.push_back(TraceEvent{time, "release", loc.line, message, gripper,
                                   released.first, std::nullopt, std::nullopt});
    }
  }

  void place_sync(Loc loc, const std::vector<std::string>& components,
                  const std::vector<std::string>* after) {
    const double time = schedule_.place_sync(components, clock_, after);
    if (!runs(time)) return;
    std::optional<std::vector<std::string>> one_way;
    if (after) {
      const std::set<std::string> a(after->begin(), after->end());
      const std::set<std::string> c(components.begin(), components.end());
      if (a != c) one_way = *after;
    }
    syncs_.push_back(TraceSync{loc.line, components, time, one_way});
  }

  void close_together() {
    Together block = std::move(together_.back());
    together_.pop_back();
    std::size_t most = 0;
    bool differ = false;
    std::string listed;
    for (const std::string& c : block.components) {
      const std::size_t n = block.queued[c].size();
      if (!listed.empty() && n != most) differ = true;
      most = std::max(most, n);
      listed += (listed.empty() ? "" : ", ") + c + " " + std::to_string(n);
    }
    if (differ) {
      fail(block.loc, "together-count",
           "the components of this together block issued different numbers of motions (" +
               listed + "); each must issue the same");
    }
    for (std::size_t k = 0; k < most; ++k) {
      std::vector<Pending> step;
      for (const std::string& c : block.components) step.push_back(std::move(block.queued[c][k]));
      place(std::move(step), static_cast<int>(k + 1));
    }
    place_sync(block.loc, block.components, nullptr);
  }

  void no_getter_in_together(const std::string& what, Loc loc) const {
    if (!together_.empty()) {
      fail(loc, "getter-in-together",
           what + " inside the together block at line " +
               std::to_string(together_.back().loc.line) +
               " would wait for a step that is not complete");
    }
  }

  /// A getter waits for the component's queued motions and sets the clock (B6).
  void wait_for(Loc loc, const std::string& component, const std::string& kind) {
    no_getter_in_together(component + "." + kind + "()", loc);
    clock_ = std::max(clock_, schedule_.finished(component, robot_.joints_of(component)));
  }

  const RobotDescription& robot_;
  std::optional<double> limit_;
  CartesianSolver solver_;
  std::map<std::string, std::string> grippers_;  // gripper -> the chain carrying it
  Joints joints_now_;
  ScheduleState schedule_;
  long issued_ = 0;
  double clock_ = 0.0;
  bool stopped_by_limit_ = false;
  std::map<std::string, double> speed_;
  std::map<std::string, double> max_force_;
  std::map<std::string, CVector> tools_;  // per TCP link (B6: shared by the groups)
  std::map<std::string, bool> contact_;
  std::vector<Follows> follows_;
  std::vector<Together> together_;
  std::vector<Placed> placed_;
  Scene scene_;
  std::map<std::string, std::string> shapes_;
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
    try {
      program(runtime);
    } catch (const StopRun&) {
    }
    executor.finish();  // a together block left open by the time limit is placed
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
