// rdsl runtime: the MoveIt executor's ROS plumbing: node parameters, the controllers of
// config/controllers.yaml, a trajectory's part for one controller, Ctrl-C, and target poses.
#pragma once

#include <Eigen/Geometry>
#include <atomic>
#include <string>
#include <vector>

#include <control_msgs/action/follow_joint_trajectory.hpp>
#include <control_msgs/action/gripper_command.hpp>
#include <geometry_msgs/msg/pose.hpp>
#include <moveit/move_group_interface/move_group_interface.hpp>
#include <rclcpp/rclcpp.hpp>
#include <rclcpp_action/rclcpp_action.hpp>
#include <trajectory_msgs/msg/joint_trajectory.hpp>

#include "rdsl_runtime/runtime.hpp"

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

/// A pose (metres, rotation matrix) as a geometry_msgs Pose.
inline geometry_msgs::msg::Pose pose_msg(const Pose& p) {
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
  return pose_msg(p);
}

}  // namespace rdsl_rt
