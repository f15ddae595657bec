// rdsl runtime: the `moveit` executor (ROS 2 Jazzy, MoveIt 2).
//
// Per-component motion queues with the A9 rules: every motion is placed by the same
// ScheduleState as in the trace executor, which gives the motions it must wait for (the
// previous motion on overlapping joints, and the motions covered by the syncs before it).
// One worker thread per component takes its motions in program order; when every motion a
// motion waits for has finished, it plans it with the component's MoveGroupInterface
// (setJointValueTarget / setPoseTarget on the tool centre point / setNamedTarget, starting
// from the current state) and executes the planned trajectory itself, through the
// FollowJointTrajectory action of the controllers that drive its joints. Components therefore
// move at the same time: one move_group executes only one trajectory at a time (moveit#3637,
// moveit2#3037), so nothing is executed through move_group. A sync is the set of motions
// later motions wait for: it waits for the results of the motions it covers. The first
// failure (planning, a rejected or failed goal, a timeout, an exception of MoveIt or rclcpp)
// stops the program with a diagnostic and cancels every goal still active; so do Ctrl-C and
// the end of the program.
//
// Two arms: MoveIt's move_group serves planning requests on detached threads that share state
// without a lock, so plan() is called under one mutex. A motion is planned from the current
// state with the joints of motions that are planned and not yet finished set to their
// planned end (is_diff start state), so motions that start together are planned against each
// other's end states. Motions that start together (consecutive issued motions of different
// components with the same `after` list: after a sync, or at the start) are sent with one
// common future header.stamp, once all of them are planned. A component's next motion that
// waits only for its previous one is planned from that one's planned end while it executes.
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <exception>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <future>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <control_msgs/action/follow_joint_trajectory.hpp>
#include <geometry_msgs/msg/pose.hpp>
#include <control_msgs/action/gripper_command.hpp>
#include <moveit/move_group_interface/move_group_interface.hpp>
#include <moveit_msgs/msg/robot_state.hpp>
#include <rclcpp/rclcpp.hpp>
#include <rclcpp_action/rclcpp_action.hpp>
#include <trajectory_msgs/msg/joint_trajectory.hpp>

#include "rdsl_runtime/joints.hpp"
#include "rdsl_runtime/runtime.hpp"
#include "rdsl_runtime/schedule.hpp"

namespace rdsl_rt {

using FollowJointTrajectory = control_msgs::action::FollowJointTrajectory;
using TrajectoryClient = rclcpp_action::Client<FollowJointTrajectory>;
using GripperCommand = control_msgs::action::GripperCommand;
using GripperClient = rclcpp_action::Client<GripperCommand>;
using moveit::planning_interface::MoveGroupInterface;

/// At most this many motions are queued and not finished; issuing more waits (a `repeat`
/// forever must not queue without bound). Issuing order and the A9 rules are unchanged.
constexpr long kMaxQueued = 64;

/// A ROS parameter of the node, declared with `fallback` unless given (params file).
inline std::string string_parameter(rclcpp::Node& node, const std::string& name,
                                    const std::string& fallback) {
  if (!node.has_parameter(name)) node.declare_parameter(name, rclcpp::ParameterValue(fallback));
  std::string value = fallback;
  node.get_parameter(name, value);
  return value;
}

inline std::vector<std::string> strings_parameter(rclcpp::Node& node, const std::string& name,
                                                  const std::vector<std::string>& fallback) {
  if (!node.has_parameter(name)) node.declare_parameter(name, rclcpp::ParameterValue(fallback));
  std::vector<std::string> value = fallback;
  node.get_parameter(name, value);
  return value;
}

/// The controllers of `config/controllers.yaml` (ROS parameters), the generated ones by default.
inline std::vector<ControllerSpec> controllers_from_parameters(rclcpp::Node& node,
                                                               const RobotDescription& robot) {
  std::vector<std::string> defaults;
  for (const auto& c : robot.controllers) defaults.push_back(c.name);
  std::vector<ControllerSpec> result;
  for (const auto& name : strings_parameter(node, "controller_names", defaults)) {
    ControllerSpec spec{name, name + "/follow_joint_trajectory", {}, "follow_joint_trajectory"};
    for (const auto& c : robot.controllers) {
      if (c.name == name) spec = c;
    }
    spec.action = string_parameter(node, name + ".action", spec.action);
    spec.kind = string_parameter(node, name + ".kind", spec.kind);
    spec.joints = strings_parameter(node, name + ".joints", spec.joints);
    result.push_back(spec);
  }
  return result;
}

/// The columns of `whole` for `joints` (the part of a trajectory one controller executes).
inline trajectory_msgs::msg::JointTrajectory part_of(
    const trajectory_msgs::msg::JointTrajectory& whole, const std::vector<std::string>& joints) {
  std::vector<std::size_t> columns;
  trajectory_msgs::msg::JointTrajectory part;
  part.header = whole.header;
  for (std::size_t i = 0; i < whole.joint_names.size(); ++i) {
    for (const auto& joint : joints) {
      if (whole.joint_names[i] == joint) {
        columns.push_back(i);
        part.joint_names.push_back(joint);
      }
    }
  }
  if (columns.empty()) return part;
  for (const auto& point : whole.points) {
    trajectory_msgs::msg::JointTrajectoryPoint p;
    p.time_from_start = point.time_from_start;
    for (std::size_t c : columns) {
      if (c < point.positions.size()) p.positions.push_back(point.positions[c]);
      if (c < point.velocities.size()) p.velocities.push_back(point.velocities[c]);
      if (c < point.accelerations.size()) p.accelerations.push_back(point.accelerations[c]);
      if (c < point.effort.size()) p.effort.push_back(point.effort[c]);
    }
    part.points.push_back(p);
  }
  return part;
}

/// Set by SIGINT / SIGTERM (the executor installs no rclcpp signal handler, so the ROS
/// context stays valid long enough to cancel the active goals).
inline std::atomic<bool>& interrupted() {
  static std::atomic<bool> flag{false};
  return flag;
}

extern "C" inline void rdsl_on_signal(int) { interrupted().store(true); }

/// The program must stop: Ctrl-C, or the ROS context shut down.
inline bool stopping() { return interrupted().load() || !rclcpp::ok(); }

/// A CVector target (metres, degrees; already transformed) as a geometry_msgs Pose of the link
/// the MoveIt configuration sets pose targets on: `offset` (x y z roll pitch yaw, rdsl's TCP in
/// that link's frame; empty: the link is the TCP) is taken off, link = tcp * offset^-1.
inline geometry_msgs::msg::Pose to_pose(const CVector& target,
                                        const std::vector<double>& offset = {}) {
  Pose p = cvector_to_pose(target);
  if (offset.size() == 6) {
    const Eigen::Matrix3d r = (Eigen::AngleAxisd(offset[5], Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(offset[4], Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(offset[3], Eigen::Vector3d::UnitX()))
                                  .toRotationMatrix();
    const Eigen::Vector3d t(offset[0], offset[1], offset[2]);
    const Eigen::Matrix3d rotation = p.rotation * r.transpose();
    p.position = p.position - rotation * t;
    p.rotation = rotation;
  }
  const Eigen::Quaterniond q(p.rotation);
  geometry_msgs::msg::Pose pose;
  pose.position.x = p.position(0);
  pose.position.y = p.position(1);
  pose.position.z = p.position(2);
  pose.orientation.x = q.x();
  pose.orientation.y = q.y();
  pose.orientation.z = q.z();
  pose.orientation.w = q.w();
  return pose;
}

class MoveItExecutor : public Executor {
 public:
  MoveItExecutor(rclcpp::Node::SharedPtr node, const RobotDescription& robot)
      : node_(std::move(node)), robot_(robot), controllers_(controllers_from_parameters(*node_, robot)) {
    for (const auto& c : controllers_) {
      if (c.kind == "gripper_command") {
        grippers_[c.name] = rclcpp_action::create_client<GripperCommand>(node_, c.action);
      } else {
        clients_[c.name] = rclcpp_action::create_client<FollowJointTrajectory>(node_, c.action);
      }
    }
    server_timeout_ = double_parameter(*node_, "server_timeout", 10.0);
    result_margin_ = double_parameter(*node_, "result_timeout_margin", 10.0);
    start_lead_ = double_parameter(*node_, "start_lead", 0.3);
    velocity_scaling_ = double_parameter(*node_, "velocity_scaling", 1.0);
    acceleration_scaling_ = double_parameter(*node_, "acceleration_scaling", 1.0);
  }

  ~MoveItExecutor() override { close(); }
  MoveItExecutor(const MoveItExecutor&) = delete;
  MoveItExecutor& operator=(const MoveItExecutor&) = delete;

  void motion(const MotionEvent& m) override {
    // the checks of the trace executor, when the motion is issued
    if (m.joint_target) jvector_to_si(robot_, m, *m.joint_target);
    if (m.cartesian && !all_finite(*m.cartesian)) {
      motion_error(m, "unreachable-pose", "the pose " + pose_list(*m.cartesian) + " is not finite");
    }
    refuse_uncovered(m);
    const long id = issued_++;
    const Placement placement = schedule_.place_motion(id, m.component, m.joints, 0.0);
    const std::string key = start_key(placement.after);
    std::unique_lock<std::mutex> lock(mutex_);
    if (open_group_ < 0 || key != open_key_) {
      close_open_group();
      open_group_ = next_group_++;
      open_key_ = key;
    }
    const long group = open_group_;
    starts_[group].expected.insert(m.component);
    if (issued_ - 1 - static_cast<long>(done_.size()) >= kMaxQueued) close_open_group();
    wait(lock, [this] {
      return failure_ || stopping() || issued_ - 1 - static_cast<long>(done_.size()) < kMaxQueued;
    });
    if (failure_) throw *failure_;
    if (stopping()) throw StopRun{};
    queues_[m.component].push_back(Job{id, m, placement.after, group});
    if (!workers_.count(m.component)) {
      workers_[m.component] = std::thread([this, component = m.component] { work(component); });
    }
    changed_.notify_all();
  }

  void sync(Loc, const std::vector<std::string>& components) override {
    schedule_.place_sync(components);  // later motions wait for the motions it covers
  }

  void iteration(Loc, Int, Int) override {
    if (stopping()) throw StopRun{};
  }

  /// Wait until every queued motion has finished; rethrow the first failure.
  void finish() {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      close_open_group();
      wait(lock, [this] {
        return failure_ || stopping() || static_cast<long>(done_.size()) == issued_;
      });
    }
    close();
    if (failure_) throw *failure_;
  }

  /// Start no further motion, cancel the goals still active, and join the workers.
  void close() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      closing_ = true;
    }
    changed_.notify_all();
    if (failure_ || stopping()) cancel_active();
    for (auto& entry : workers_) {
      if (entry.second.joinable()) entry.second.join();
    }
    workers_.clear();
  }

  /// Cancel every goal that is sent and not finished (a failure, Ctrl-C, the end).
  void cancel_active() {
    std::vector<std::function<void()>> cancels;
    {
      std::lock_guard<std::mutex> lock(active_mutex_);
      for (auto& entry : active_) cancels.push_back(entry.second);
      active_.clear();
    }
    for (auto& cancel : cancels) {
      try {
        cancel();
      } catch (const std::exception& err) {
        std::cerr << "rdsl: cancelling a goal failed: " << err.what() << "\n";
      }
    }
  }

 private:
  struct Job {
    long id;
    MotionEvent motion;
    std::vector<long> after;
    long start_group;  // the motions that start together with this one (starts_)
  };

  /// Motions that start together: consecutive issued motions of different components with the
  /// same `after` list (at the start, after a sync). The group is closed when the program
  /// issues a motion with another list (or finishes, or waits for queue space); the common
  /// stamp is set when it is closed and all its motions are planned.
  struct Start {
    std::set<std::string> expected;
    std::set<std::string> planned;
    std::size_t taken = 0;
    bool closed = false;
    std::optional<rclcpp::Time> stamp;
  };

  static double double_parameter(rclcpp::Node& node, const std::string& name, double fallback) {
    if (!node.has_parameter(name)) node.declare_parameter(name, rclcpp::ParameterValue(fallback));
    double value = fallback;
    node.get_parameter(name, value);
    return value;
  }

  /// A motion whose joints no controller drives would be planned and never executed.
  void refuse_uncovered(const MotionEvent& m) const {
    std::vector<std::string> missing;
    for (const auto& joint : m.joints) {
      bool found = false;
      for (const auto& c : controllers_) {
        for (const auto& j : c.joints) found = found || j == joint;
      }
      if (!found) missing.push_back(joint);
    }
    if (missing.empty()) return;
    std::string names;
    for (const auto& j : missing) names += (names.empty() ? "" : ", ") + j;
    motion_error(m, "planning-failed",
                 "no controller drives " + names + " (config/controllers.yaml: controller_names)");
  }

  /// Wait until `done()` holds, waking at least every 100 ms: Ctrl-C notifies no condition
  /// variable.
  template <typename Predicate>
  void wait(std::unique_lock<std::mutex>& lock, Predicate done) {
    while (!done()) changed_.wait_for(lock, std::chrono::milliseconds(100));
  }

  bool ready(const Job& job) const {
    for (long id : job.after) {
      if (!done_.count(id)) return false;
    }
    return true;
  }

  static std::string start_key(std::vector<long> after) {
    std::sort(after.begin(), after.end());
    std::string key;
    for (long id : after) key += std::to_string(id) + ",";
    return key;
  }

  /// Under mutex_: no more motions join the open group of motions that start together.
  void close_open_group() {
    if (open_group_ < 0) return;
    starts_[open_group_].closed = true;
    set_stamp_if_complete(starts_[open_group_]);
    open_group_ = -1;
    changed_.notify_all();
  }

  void set_stamp_if_complete(Start& start) {
    if (!start.stamp && start.closed && start.planned.size() >= start.expected.size()) {
      start.stamp = node_->now() + rclcpp::Duration::from_seconds(start_lead_);
    }
  }

  void fail_with(const RunError& err) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!failure_) failure_ = err;
    }
    changed_.notify_all();
    cancel_active();
  }

  /// The next motion of `component` if it waits only for `id` (and finished motions): it can
  /// be planned from `id`'s planned end while `id` executes (pipelining). Under mutex_.
  std::optional<Job> take_follower(const std::string& component, long id) {
    auto& queue = queues_[component];
    if (queue.empty()) return std::nullopt;
    for (long other : queue.front().after) {
      if (other != id && !done_.count(other)) return std::nullopt;
    }
    Job next = queue.front();
    queue.pop_front();
    return next;
  }

  void work(const std::string& component) {
    std::optional<std::pair<Job, MoveGroupInterface::Plan>> pipelined;
    for (;;) {
      Job job{};
      std::optional<MoveGroupInterface::Plan> plan;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        if (pipelined) {
          job = pipelined->first;
          plan = pipelined->second;
          pipelined.reset();
          if (failure_ || stopping()) return;
        } else {
          wait(lock, [&] {
            auto& queue = queues_[component];
            return failure_ || stopping() || (closing_ && queue.empty()) ||
                   (!queue.empty() && ready(queue.front()));
          });
          auto& queue = queues_[component];
          if (failure_ || stopping() || queue.empty()) return;
          job = queue.front();
          queue.pop_front();
        }
      }
      try {
        if (!plan) plan = plan_motion(job, false);
        const rclcpp::Time stamp = common_start(component, job.start_group);
        std::vector<Sent> sent = send_trajectory(job.motion, plan->trajectory.joint_trajectory, stamp);
        std::optional<Job> follower;
        {
          std::lock_guard<std::mutex> lock(mutex_);
          follower = take_follower(component, job.id);
        }
        if (follower) pipelined.emplace(*follower, plan_motion(*follower, true));
        wait_results(job.motion, sent, duration_of(plan->trajectory.joint_trajectory));
      } catch (const StopRun&) {  // Ctrl-C or another worker's failure: nothing more to start
      } catch (const RunError& err) {
        fail_with(err);
      } catch (const std::exception& err) {  // MoveIt or rclcpp threw (a group it lacks, ...)
        fail_with(RunError(job.motion.loc, "planning-failed",
                           job.motion.describe() + ": " + err.what()));
      }
      {
        std::lock_guard<std::mutex> lock(mutex_);
        done_.insert(job.id);
        for (const auto& joint : job.motion.joints) {
          auto found = planned_end_.find(joint);
          if (found != planned_end_.end() && found->second.second == job.id) planned_end_.erase(found);
        }
      }
      changed_.notify_all();
    }
  }

  MoveGroupInterface& group(const MotionEvent& m) {
    std::lock_guard<std::mutex> lock(groups_mutex_);
    auto found = groups_.find(m.component);
    if (found == groups_.end()) {
      // throws std::runtime_error for a group the SRDF lacks (caught by the worker)
      auto made = std::make_unique<MoveGroupInterface>(
          node_, robot_.planning_group(m.component), std::shared_ptr<tf2_ros::Buffer>(),
          rclcpp::Duration::from_seconds(server_timeout_));
      // explicit scaling: MoveIt's default (0.1, without planning limits) is not rdsl's speed
      made->setMaxVelocityScalingFactor(velocity_scaling_);
      made->setMaxAccelerationScalingFactor(acceleration_scaling_);
      found = groups_.emplace(m.component, std::move(made)).first;
    }
    return *found->second;
  }

  /// The start state: the current one, with the joints of planned, unfinished motions at their
  /// planned end (is_diff: every other joint from the current state). The motion's own joints
  /// only when `pipelined` (planned from its predecessor's end while that one executes).
  moveit_msgs::msg::RobotState start_state(const MotionEvent& m, bool pipelined) {
    moveit_msgs::msg::RobotState state;
    state.is_diff = true;
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& [joint, end] : planned_end_) {
      const bool own = std::find(m.joints.begin(), m.joints.end(), joint) != m.joints.end();
      if (own && !pipelined) continue;
      state.joint_state.name.push_back(joint);
      state.joint_state.position.push_back(end.first);
    }
    return state;
  }

  /// Plan one motion under the planning mutex; its end state is recorded for later plans.
  MoveGroupInterface::Plan plan_motion(const Job& job, bool pipelined) {
    const MotionEvent& m = job.motion;
    MoveGroupInterface& planner = group(m);
    MoveGroupInterface::Plan plan;
    std::lock_guard<std::mutex> planning(plan_mutex_);  // move_group is not thread-safe
    if (stopping()) throw StopRun{};
    const moveit_msgs::msg::RobotState start = start_state(m, pipelined);
    if (start.joint_state.name.empty()) {
      planner.setStartStateToCurrentState();
    } else {
      planner.setStartState(start);
    }
    bool accepted = false;
    if (m.joint_target) {
      const std::vector<double> si = jvector_to_si(robot_, m, *m.joint_target);
      std::map<std::string, double> target;
      for (std::size_t i = 0; i < m.joints.size(); ++i) target[m.joints[i]] = si[i];
      accepted = planner.setJointValueTarget(target);
    } else if (m.cartesian) {
      auto tcp = robot_.tcp_links.find(m.component);
      auto mapped = robot_.moveit_tcp_links.find(m.component);
      if (tcp == robot_.tcp_links.end() && mapped == robot_.moveit_tcp_links.end()) {
        motion_error(m, "planning-failed", m.component + " has no tool centre point");
      }
      const std::string link = mapped != robot_.moveit_tcp_links.end() ? mapped->second : tcp->second;
      auto offset = robot_.tcp_offsets.find(m.component);
      planner.setPoseReferenceFrame(robot_.base_link);
      accepted = planner.setPoseTarget(
          to_pose(*m.cartesian, offset == robot_.tcp_offsets.end() ? std::vector<double>{} : offset->second),
          link);
    } else if (robot_.joint_value_states.count(m.component) &&
               robot_.joint_value_states.at(m.component).count(m.state)) {
      // the configuration's group lacks this state: rdsl's SRDF values as a joint target
      accepted = planner.setJointValueTarget(robot_.states.at(m.component).at(m.state));
    } else {
      accepted = planner.setNamedTarget(m.state);
    }
    if (!accepted) motion_error(m, "planning-failed", "MoveIt refused the target");
    const moveit::core::MoveItErrorCode code = planner.plan(plan);
    if (!code) {
      motion_error(m, "planning-failed",
                   "MoveIt found no plan (error code " + std::to_string(code.val) + ")");
    }
    const auto& trajectory = plan.trajectory.joint_trajectory;
    if (!trajectory.points.empty()) {
      std::lock_guard<std::mutex> lock(mutex_);
      const auto& last = trajectory.points.back();
      for (std::size_t i = 0; i < trajectory.joint_names.size() && i < last.positions.size(); ++i) {
        planned_end_[trajectory.joint_names[i]] = {last.positions[i], job.id};
      }
    }
    return plan;
  }

  /// The stamp shared by the motions that start together: set when the last of them is
  /// planned (now + start_lead); each waits for it (or for a failure, or Ctrl-C).
  rclcpp::Time common_start(const std::string& component, long group) {
    std::unique_lock<std::mutex> lock(mutex_);
    starts_[group].planned.insert(component);
    set_stamp_if_complete(starts_[group]);
    changed_.notify_all();
    const auto deadline = std::chrono::steady_clock::now() +
                          std::chrono::duration<double>(result_margin_);
    wait(lock, [&] {
      return failure_ || stopping() || starts_[group].stamp.has_value() ||
             std::chrono::steady_clock::now() > deadline;
    });
    if (failure_) throw *failure_;
    if (stopping()) throw StopRun{};
    Start& start = starts_[group];
    if (!start.stamp) start.stamp = node_->now() + rclcpp::Duration::from_seconds(start_lead_);
    const rclcpp::Time stamp = *start.stamp;
    if (++start.taken >= start.expected.size()) starts_.erase(group);
    return stamp;
  }

  /// Wait for `future` in 100 ms slices until `seconds`, Ctrl-C or another worker's failure.
  template <typename Future>
  bool wait_for(const Future& future, double seconds) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (future.wait_for(std::chrono::milliseconds(100)) != std::future_status::ready) {
      if (stopping() || has_failed() || std::chrono::steady_clock::now() > deadline) return false;
    }
    return true;
  }

  bool has_failed() {
    std::lock_guard<std::mutex> lock(mutex_);
    return failure_.has_value();
  }

  [[noreturn]] void stop_or_fail(const MotionEvent& m, const std::string& why) {
    if (stopping()) throw StopRun{};
    if (has_failed()) {
      std::lock_guard<std::mutex> lock(mutex_);
      throw *failure_;
    }
    motion_error(m, "planning-failed", why);
  }

  template <typename ActionT>
  void remember(long goal, std::shared_ptr<rclcpp_action::Client<ActionT>> client,
                typename rclcpp_action::ClientGoalHandle<ActionT>::SharedPtr handle) {
    std::lock_guard<std::mutex> lock(active_mutex_);
    active_[goal] = [client, handle] { client->async_cancel_goal(handle); };
  }

  void forget(long goal) {
    std::lock_guard<std::mutex> lock(active_mutex_);
    active_.erase(goal);
  }

  struct Sent {
    std::string name;
    long goal;
    std::function<bool(double)> wait_result;  // true: the controller completed the motion
  };

  static double duration_of(const trajectory_msgs::msg::JointTrajectory& whole) {
    if (whole.points.empty()) return 0.0;
    const auto& t = whole.points.back().time_from_start;
    return static_cast<double>(t.sec) + 1e-9 * static_cast<double>(t.nanosec);
  }

  /// Send each controller its part of the trajectory, starting at `stamp`.
  std::vector<Sent> send_trajectory(const MotionEvent& m,
                                    const trajectory_msgs::msg::JointTrajectory& whole,
                                    const rclcpp::Time& stamp) {
    std::vector<std::string> uncovered = whole.joint_names;
    std::vector<Sent> sent;
    for (const auto& c : controllers_) {
      auto part = part_of(whole, c.joints);
      if (part.joint_names.empty() || part.points.empty()) continue;
      for (const auto& j : part.joint_names) {
        uncovered.erase(std::remove(uncovered.begin(), uncovered.end(), j), uncovered.end());
      }
      part.header.stamp = stamp;
      const long goal = next_goal_++;
      if (c.kind == "gripper_command") {
        sent.push_back(Sent{c.name, goal, send_gripper(m, c, part, stamp, goal)});
      } else {
        sent.push_back(Sent{c.name, goal, send_joint_trajectory(m, c, part, goal)});
      }
    }
    if (!uncovered.empty()) {
      std::string names;
      for (const auto& j : uncovered) names += (names.empty() ? "" : ", ") + j;
      cancel_active();
      motion_error(m, "planning-failed", "no controller drives " + names);
    }
    return sent;
  }

  /// Wait for every controller's result: at most the trajectory's duration + start_lead +
  /// result_timeout_margin; on a failure or a timeout every active goal is cancelled.
  void wait_results(const MotionEvent& m, const std::vector<Sent>& sent, double duration) {
    const double until = duration + start_lead_ + result_margin_;
    for (const auto& s : sent) {
      if (!s.wait_result(until)) {
        cancel_active();  // this motion's goals and every other component's
        stop_or_fail(m, "the controller '" + s.name + "' did not complete the motion");
      }
      forget(s.goal);
    }
  }

  std::function<bool(double)> send_joint_trajectory(const MotionEvent& m, const ControllerSpec& c,
                                                    const trajectory_msgs::msg::JointTrajectory& part,
                                                    long goal_id) {
    auto client = clients_.at(c.name);
    if (!client->wait_for_action_server(std::chrono::duration<double>(server_timeout_))) {
      stop_or_fail(m, "the controller action '" + c.action + "' is not available");
    }
    FollowJointTrajectory::Goal goal;
    goal.trajectory = part;
    auto accepted = client->async_send_goal(goal);
    if (!wait_for(accepted, server_timeout_) || !accepted.get()) {
      stop_or_fail(m, "the controller '" + c.name + "' rejected the trajectory");
    }
    auto handle = accepted.get();
    remember<FollowJointTrajectory>(goal_id, client, handle);
    auto result = client->async_get_result(handle);
    return [this, result, c](double seconds) {
      if (!wait_for(result, seconds)) return false;
      const TrajectoryClient::WrappedResult r = result.get();
      if (r.code != rclcpp_action::ResultCode::SUCCEEDED || !r.result ||
          r.result->error_code != FollowJointTrajectory::Result::SUCCESSFUL) {
        std::cerr << "rdsl: " << c.name << ": "
                  << (r.result ? r.result->error_string : std::string("no result")) << "\n";
        return false;
      }
      return true;
    };
  }

  /// A GripperActionController takes one position: the trajectory's last, sent at `stamp`.
  std::function<bool(double)> send_gripper(const MotionEvent& m, const ControllerSpec& c,
                                           const trajectory_msgs::msg::JointTrajectory& part,
                                           const rclcpp::Time& stamp, long goal_id) {
    auto client = grippers_.at(c.name);
    if (!client->wait_for_action_server(std::chrono::duration<double>(server_timeout_))) {
      stop_or_fail(m, "the gripper action '" + c.action + "' is not available");
    }
    while (node_->now() < stamp) {
      if (stopping() || has_failed()) stop_or_fail(m, "stopped");
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    GripperCommand::Goal goal;
    goal.command.position = part.points.back().positions.empty() ? 0.0 : part.points.back().positions[0];
    goal.command.max_effort = double_parameter(*node_, c.name + ".max_effort", 0.0);
    auto accepted = client->async_send_goal(goal);
    if (!wait_for(accepted, server_timeout_) || !accepted.get()) {
      stop_or_fail(m, "the gripper controller '" + c.name + "' rejected the goal");
    }
    auto handle = accepted.get();
    remember<GripperCommand>(goal_id, client, handle);
    auto result = client->async_get_result(handle);
    return [this, result](double seconds) {
      if (!wait_for(result, seconds)) return false;
      const GripperClient::WrappedResult r = result.get();
      // a gripper that closes on an object stalls short of its goal: that is a success
      return r.code == rclcpp_action::ResultCode::SUCCEEDED && r.result &&
             (r.result->reached_goal || r.result->stalled);
    };
  }

  rclcpp::Node::SharedPtr node_;
  const RobotDescription& robot_;
  std::vector<ControllerSpec> controllers_;
  std::map<std::string, TrajectoryClient::SharedPtr> clients_;
  std::map<std::string, GripperClient::SharedPtr> grippers_;
  double server_timeout_ = 10.0;
  double result_margin_ = 10.0;
  double start_lead_ = 0.3;
  double velocity_scaling_ = 1.0;
  double acceleration_scaling_ = 1.0;
  std::mutex groups_mutex_;
  std::map<std::string, std::unique_ptr<MoveGroupInterface>> groups_;
  std::mutex plan_mutex_;  // one plan() at a time

  ScheduleState schedule_;  // the program thread only
  long issued_ = 0;

  std::mutex active_mutex_;  // guards active_ and next_goal_
  std::map<long, std::function<void()>> active_;
  std::atomic<long> next_goal_{0};

  std::mutex mutex_;  // guards everything below
  std::condition_variable changed_;
  std::map<std::string, std::deque<Job>> queues_;
  std::set<long> done_;
  // joint -> (planned end position, the motion that planned it): planned, unfinished motions
  std::map<std::string, std::pair<double, long>> planned_end_;
  std::map<long, Start> starts_;
  long open_group_ = -1;  // the group issued motions join (the program thread sets it)
  std::string open_key_;
  long next_group_ = 0;
  std::optional<RunError> failure_;
  bool closing_ = false;
  std::map<std::string, std::thread> workers_;
};

/// The `main` of a MoveIt-executor program: `ros2 launch PKG rdsl.launch.py`.
inline int moveit_main(int argc, char** argv, const RobotDescription& robot,
                       const std::function<void(Runtime&)>& program) {
  // rclcpp's own handler would shut the context down at once, and the goals could no longer be
  // cancelled: Ctrl-C sets a flag, the executor cancels, then rclcpp is shut down.
  rclcpp::init(argc, argv, rclcpp::InitOptions(), rclcpp::SignalHandlerOptions::None);
  std::signal(SIGINT, rdsl_on_signal);
  std::signal(SIGTERM, rdsl_on_signal);
  rclcpp::NodeOptions options;
  options.automatically_declare_parameters_from_overrides(true);
  auto node = std::make_shared<rclcpp::Node>("rdsl_program", options);
  rclcpp::executors::MultiThreadedExecutor spinner;
  spinner.add_node(node);
  std::thread spinning([&spinner] { spinner.spin(); });
  int status = 0;
  {
    MoveItExecutor executor(node, robot);
    Runtime runtime(robot, executor);
    try {
      try {
        program(runtime);
      } catch (const StopRun&) {
      }
      executor.finish();
    } catch (const RunError& err) {
      std::cerr << robot.file << ":" << err.loc().line << ":" << err.loc().col
                << ": error: " << err.what() << " [" << err.code() << "]\n";
      status = 1;
      executor.close();
    } catch (const std::exception& err) {  // rclcpp or MoveIt threw on the program thread
      std::cerr << robot.file << ":1:1: error: " << err.what() << " [planning-failed]\n";
      status = 1;
      executor.close();
    }
    if (interrupted().load()) {
      executor.cancel_active();
      std::cerr << "rdsl: interrupted; the active goals were cancelled\n";
      if (status == 0) status = 130;
    }
    for (const Warning& w : runtime.warnings()) {
      std::cerr << robot.file << ":" << w.loc.line << ":" << w.loc.col << ": warning: " << w.message
                << " [" << w.code << "]\n";
    }
  }
  spinner.cancel();
  spinning.join();
  rclcpp::shutdown();
  return status;
}

}  // namespace rdsl_rt
