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
// failure (planning, a rejected or failed goal) stops the program with a diagnostic.
#pragma once

#include <Eigen/Geometry>
#include <chrono>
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
#include <moveit/move_group_interface/move_group_interface.h>
#include <rclcpp/rclcpp.hpp>
#include <rclcpp_action/rclcpp_action.hpp>
#include <trajectory_msgs/msg/joint_trajectory.hpp>

#include "rdsl_runtime/joints.hpp"
#include "rdsl_runtime/runtime.hpp"
#include "rdsl_runtime/schedule.hpp"

namespace rdsl_rt {

using FollowJointTrajectory = control_msgs::action::FollowJointTrajectory;
using TrajectoryClient = rclcpp_action::Client<FollowJointTrajectory>;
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
    ControllerSpec spec{name, name + "/follow_joint_trajectory", {}};
    for (const auto& c : robot.controllers) {
      if (c.name == name) spec = c;
    }
    spec.action = string_parameter(node, name + ".action", spec.action);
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

/// A CVector target (metres, degrees; already transformed) as a geometry_msgs Pose.
inline geometry_msgs::msg::Pose to_pose(const CVector& target) {
  const Pose p = cvector_to_pose(target);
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
      clients_[c.name] = rclcpp_action::create_client<FollowJointTrajectory>(node_, c.action);
    }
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
    const long id = issued_++;
    const Placement placement = schedule_.place_motion(id, m.component, m.joints, 0.0);
    std::unique_lock<std::mutex> lock(mutex_);
    wait(lock, [this] {
      return failure_ || !rclcpp::ok() || issued_ - 1 - static_cast<long>(done_.size()) < kMaxQueued;
    });
    if (failure_) throw *failure_;
    if (!rclcpp::ok()) throw StopRun{};
    queues_[m.component].push_back(Job{id, m, placement.after});
    if (!workers_.count(m.component)) {
      workers_[m.component] = std::thread([this, component = m.component] { work(component); });
    }
    changed_.notify_all();
  }

  void sync(Loc, const std::vector<std::string>& components) override {
    schedule_.place_sync(components);  // later motions wait for the motions it covers
  }

  void iteration(Loc, Int, Int) override {
    if (!rclcpp::ok()) throw StopRun{};
  }

  /// Wait until every queued motion has finished; rethrow the first failure.
  void finish() {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wait(lock, [this] {
        return failure_ || !rclcpp::ok() || static_cast<long>(done_.size()) == issued_;
      });
    }
    close();
    if (failure_) throw *failure_;
  }

  /// Start no further motion, let running ones end, and join the workers.
  void close() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      closing_ = true;
    }
    changed_.notify_all();
    for (auto& entry : workers_) {
      if (entry.second.joinable()) entry.second.join();
    }
  }

 private:
  struct Job {
    long id;
    MotionEvent motion;
    std::vector<long> after;
  };

  /// Wait until `done()` holds, waking at least every 100 ms: Ctrl-C (rclcpp::ok() turning
  /// false) notifies no condition variable.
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

  void work(const std::string& component) {
    for (;;) {
      Job job{};
      {
        std::unique_lock<std::mutex> lock(mutex_);
        wait(lock, [&] {
          auto& queue = queues_[component];
          return failure_ || !rclcpp::ok() || (closing_ && queue.empty()) ||
                 (!queue.empty() && ready(queue.front()));
        });
        auto& queue = queues_[component];
        if (failure_ || !rclcpp::ok() || queue.empty()) return;
        job = queue.front();
        queue.pop_front();
      }
      try {
        execute(job.motion);
      } catch (const RunError& err) {
        std::lock_guard<std::mutex> lock(mutex_);
        if (!failure_) failure_ = err;
      }
      {
        std::lock_guard<std::mutex> lock(mutex_);
        done_.insert(job.id);
      }
      changed_.notify_all();
    }
  }

  MoveGroupInterface& group(const std::string& component) {
    std::lock_guard<std::mutex> lock(groups_mutex_);
    auto found = groups_.find(component);
    if (found == groups_.end()) {
      found = groups_.emplace(component, std::make_unique<MoveGroupInterface>(node_, component)).first;
    }
    return *found->second;
  }

  /// Plan one motion from the current state and execute it on its controllers.
  void execute(const MotionEvent& m) {
    MoveGroupInterface& planner = group(m.component);
    planner.setStartStateToCurrentState();
    bool accepted = false;
    if (m.joint_target) {
      const std::vector<double> si = jvector_to_si(robot_, m, *m.joint_target);
      std::map<std::string, double> target;
      for (std::size_t i = 0; i < m.joints.size(); ++i) target[m.joints[i]] = si[i];
      accepted = planner.setJointValueTarget(target);
    } else if (m.cartesian) {
      auto tcp = robot_.tcp_links.find(m.component);
      if (tcp == robot_.tcp_links.end()) {
        motion_error(m, "planning-failed", m.component + " has no tool centre point");
      }
      planner.setPoseReferenceFrame(robot_.base_link);
      accepted = planner.setPoseTarget(to_pose(*m.cartesian), tcp->second);
    } else {
      accepted = planner.setNamedTarget(m.state);
    }
    if (!accepted) motion_error(m, "planning-failed", "MoveIt refused the target");
    MoveGroupInterface::Plan plan;
    const moveit::core::MoveItErrorCode code = planner.plan(plan);
    if (!code) {
      motion_error(m, "planning-failed",
                   "MoveIt found no plan (error code " + std::to_string(code.val) + ")");
    }
    run_trajectory(m, plan.trajectory.joint_trajectory);
  }

  /// Send each controller its part of the trajectory at once; wait for all their results.
  void run_trajectory(const MotionEvent& m, const trajectory_msgs::msg::JointTrajectory& whole) {
    std::vector<std::pair<std::string, std::shared_future<TrajectoryClient::GoalHandle::SharedPtr>>> sent;
    for (const auto& c : controllers_) {
      const auto part = part_of(whole, c.joints);
      if (part.joint_names.empty() || part.points.empty()) continue;
      auto client = clients_.at(c.name);
      if (!client->wait_for_action_server(std::chrono::seconds(10))) {
        motion_error(m, "planning-failed", "the controller action '" + c.action + "' is not available");
      }
      FollowJointTrajectory::Goal goal;
      goal.trajectory = part;
      sent.emplace_back(c.name, client->async_send_goal(goal));
    }
    std::vector<std::pair<std::string, std::shared_future<TrajectoryClient::WrappedResult>>> results;
    for (auto& [name, future] : sent) {
      if (future.wait_for(std::chrono::seconds(10)) != std::future_status::ready || !future.get()) {
        motion_error(m, "planning-failed", "the controller '" + name + "' rejected the trajectory");
      }
      results.emplace_back(name, clients_.at(name)->async_get_result(future.get()));
    }
    for (auto& [name, future] : results) {
      future.wait();
      const TrajectoryClient::WrappedResult result = future.get();
      if (result.code != rclcpp_action::ResultCode::SUCCEEDED || !result.result ||
          result.result->error_code != FollowJointTrajectory::Result::SUCCESSFUL) {
        const std::string why = result.result ? result.result->error_string : std::string("no result");
        motion_error(m, "planning-failed", "the controller '" + name + "' did not complete the motion: " + why);
      }
    }
  }

  rclcpp::Node::SharedPtr node_;
  const RobotDescription& robot_;
  std::vector<ControllerSpec> controllers_;
  std::map<std::string, TrajectoryClient::SharedPtr> clients_;
  std::mutex groups_mutex_;
  std::map<std::string, std::unique_ptr<MoveGroupInterface>> groups_;

  ScheduleState schedule_;  // the program thread only
  long issued_ = 0;

  std::mutex mutex_;  // guards everything below
  std::condition_variable changed_;
  std::map<std::string, std::deque<Job>> queues_;
  std::set<long> done_;
  std::optional<RunError> failure_;
  bool closing_ = false;
  std::map<std::string, std::thread> workers_;
};

/// The `main` of a MoveIt-executor program: `ros2 run PKG rdsl_program --ros-args ...`.
inline int moveit_main(int argc, char** argv, const RobotDescription& robot,
                       const std::function<void(Runtime&)>& program) {
  rclcpp::init(argc, argv);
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
