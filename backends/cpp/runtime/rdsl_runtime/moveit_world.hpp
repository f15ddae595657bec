// rdsl runtime: the world of the MoveIt executor (B5, B3 contactMove).
//
// - Objects go into MoveIt's planning scene (PlanningSceneInterface::applyCollisionObjects,
//   in the base frame, boxes and cylinders as shape_msgs/SolidPrimitive), so plans avoid them.
// - Grasping is geometric as in every back end (B5): when a closing motion of a gripper ends
//   with its chain's TCP inside a movable object's bounding box, the object is attached to the
//   chain's TCP link (AttachedCollisionObject, the gripper's links allowed to touch it); when a
//   holder's opening motion starts it is detached (operation REMOVE: MoveIt puts it back into
//   the world where it is) and attached to the remaining holder, if any. The executor keeps
//   the objects' poses (a held object keeps its pose relative to its holder's TCP).
// - `locate(o)` looks up the TF frame named after o in the base frame (tf2_ros::Buffer, fed by
//   a TransformListener: a camera or a static_transform_publisher must publish it), with a
//   timeout (`locate_timeout`, seconds) and a run-time error naming frame and timeout.
// - Contact: every chain has a geometry_msgs/WrenchStamped topic (`<component>.wrench_topic`,
//   default `<component>/wrench`), force in the message's frame, rotated into the base frame
//   through TF. During a contactMove the force along the motion is compared with the
//   threshold; reaching it stops the motion (the executor cancels the trajectory).
#pragma once

#include <Eigen/Geometry>
#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <geometry_msgs/msg/pose.hpp>
#include <geometry_msgs/msg/wrench_stamped.hpp>
#include <moveit/planning_scene_interface/planning_scene_interface.hpp>
#include <moveit_msgs/msg/attached_collision_object.hpp>
#include <moveit_msgs/msg/collision_object.hpp>
#include <rclcpp/rclcpp.hpp>
#include <shape_msgs/msg/solid_primitive.hpp>
#include <tf2/exceptions.h>
#include <tf2/time.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "rdsl_runtime/moveit_controllers.hpp"
#include "rdsl_runtime/moveit_paths.hpp"
#include "rdsl_runtime/runtime.hpp"

namespace rdsl_rt {

inline Pose pose_of(const geometry_msgs::msg::Vector3& t, const geometry_msgs::msg::Quaternion& r) {
  Pose p;
  p.position = Eigen::Vector3d(t.x, t.y, t.z);
  p.rotation = Eigen::Quaterniond(r.w, r.x, r.y, r.z).normalized().toRotationMatrix();
  return p;
}

/// The bounding box of an object: full extents along its axes (a cylinder: 2r 2r h).
inline Eigen::Vector3d extents_of(const ObjectSpec& o) {
  if (o.shape == "cylinder" && o.size.size() == 2) {
    return Eigen::Vector3d(2 * o.size[0], 2 * o.size[0], o.size[1]);
  }
  if (o.size.size() == 3) return Eigen::Vector3d(o.size[0], o.size[1], o.size[2]);
  return Eigen::Vector3d::Zero();
}

/// The planning-scene message of an object (operation ADD, in `frame`).
inline moveit_msgs::msg::CollisionObject collision_object(const ObjectSpec& o, const Pose& pose,
                                                          const std::string& frame) {
  moveit_msgs::msg::CollisionObject c;
  c.header.frame_id = frame;
  c.id = o.name;
  c.pose = pose_msg(pose);
  shape_msgs::msg::SolidPrimitive shape;
  if (o.shape == "cylinder") {
    shape.type = shape_msgs::msg::SolidPrimitive::CYLINDER;
    shape.dimensions.resize(2);
    shape.dimensions[shape_msgs::msg::SolidPrimitive::CYLINDER_HEIGHT] = o.size.size() > 1 ? o.size[1] : 0.0;
    shape.dimensions[shape_msgs::msg::SolidPrimitive::CYLINDER_RADIUS] = o.size.empty() ? 0.0 : o.size[0];
  } else {
    shape.type = shape_msgs::msg::SolidPrimitive::BOX;
    shape.dimensions.resize(3);
    for (std::size_t i = 0; i < 3 && i < o.size.size(); ++i) shape.dimensions[i] = o.size[i];
  }
  c.primitives.push_back(shape);
  c.primitive_poses.push_back(geometry_msgs::msg::Pose());  // the shape at the object's pose
  c.operation = moveit_msgs::msg::CollisionObject::ADD;
  return c;
}

/// The objects of the program in MoveIt's planning scene, who holds them, and where they are.
class MoveItWorld {
 public:
  MoveItWorld(rclcpp::Node::SharedPtr node, const RobotDescription& robot, double locate_timeout)
      : node_(std::move(node)), robot_(robot), locate_timeout_(locate_timeout) {
    tf_ = std::make_shared<tf2_ros::Buffer>(node_->get_clock());
    listener_ = std::make_shared<tf2_ros::TransformListener>(*tf_);
  }

  /// The program's objects, before its first statement.
  void declare(const std::vector<ObjectSpec>& declared) {
    std::lock_guard<std::mutex> lock(mutex_);
    declared_ = declared;
    for (const auto& o : declared) objects_[o.name] = Tracked{o, cvector_to_pose(o.pose), {}, Pose()};
  }

  /// Put every object into the planning scene (a program without objects needs no planning
  /// scene services).
  void start(Loc loc) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (started_ || objects_.empty()) return;
    started_ = true;
    scene_ = std::make_unique<moveit::planning_interface::PlanningSceneInterface>();
    std::vector<moveit_msgs::msg::CollisionObject> all;
    for (const auto& [name, t] : objects_) all.push_back(collision_object(t.spec, t.pose, robot_.base_link));
    if (!scene_->applyCollisionObjects(all)) {
      fail(loc, "planning-failed", "MoveIt's planning scene did not accept the program's objects");
    }
  }

  /// A closing motion of `gripper` ended with its chain's TCP at `tcp`: the movable object
  /// the TCP lies inside (the first declared), now held; nullopt: none.
  std::optional<std::string> closed(const std::string& gripper, const std::string& link, const Pose& tcp) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& o : declared_) {
      Tracked& t = objects_.at(o.name);
      if (o.fixed || !inside_box(t.pose, extents_of(o), tcp.position)) continue;
      if (std::find(t.holders.begin(), t.holders.end(), gripper) != t.holders.end()) return std::nullopt;
      t.holders.push_back(gripper);
      if (t.holders.size() == 1) attach(t, gripper, link, tcp);
      return o.name;
    }
    return std::nullopt;
  }

  /// An opening motion of `gripper` starts with its chain's TCP at `tcp`: it lets go of what
  /// it holds (the names), which stays where it is or goes to the remaining holder.
  std::vector<std::string> opening(const std::string& gripper, const Pose& tcp,
                                   const std::function<std::pair<std::string, Pose>(const std::string&)>& holder_tcp) {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<std::string> released;
    for (auto& [name, t] : objects_) {
      auto found = std::find(t.holders.begin(), t.holders.end(), gripper);
      if (found == t.holders.end()) continue;
      const bool attached_here = found == t.holders.begin();
      t.holders.erase(found);
      released.push_back(name);
      if (!attached_here) continue;
      t.pose = compose(tcp, t.relative);
      detach(t);
      if (!t.holders.empty()) {
        const auto [link, other] = holder_tcp(t.holders.front());
        attach(t, t.holders.front(), link, other);
      }
    }
    return released;
  }

  bool holding(const std::string& gripper) const {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& [name, t] : objects_) {
      if (std::find(t.holders.begin(), t.holders.end(), gripper) != t.holders.end()) return true;
    }
    return false;
  }

  /// B5 locate: the TF frame named after the object, in the base frame.
  CVector locate(Loc loc, const std::string& object) const {
    try {
      const auto t = tf_->lookupTransform(robot_.base_link, object, tf2::TimePointZero,
                                          tf2::durationFromSec(locate_timeout_));
      return pose_to_cvector(pose_of(t.transform.translation, t.transform.rotation));
    } catch (const tf2::TransformException& err) {
      fail(loc, "locate-failed",
           "locate(" + object + "): no TF frame '" + object + "' in '" + robot_.base_link +
               "' within " + format_g(locate_timeout_) + " s (" + err.what() +
               "); a camera or a static_transform_publisher must publish it");
    }
  }

  /// The rotation of `frame` in the base frame (identity for the base frame or ""), for a
  /// wrench; nullopt when TF does not know it yet.
  std::optional<Eigen::Matrix3d> rotation_of(const std::string& frame) const {
    if (frame.empty() || frame == robot_.base_link) return Eigen::Matrix3d::Identity();
    try {
      const auto t = tf_->lookupTransform(robot_.base_link, frame, tf2::TimePointZero,
                                          tf2::durationFromSec(0.0));
      return pose_of(t.transform.translation, t.transform.rotation).rotation;
    } catch (const tf2::TransformException&) {
      return std::nullopt;
    }
  }

 private:
  struct Tracked {
    ObjectSpec spec;
    Pose pose;                         // where it is (while held: where it was grasped)
    std::vector<std::string> holders;  // grippers, in the order they grasped it
    Pose relative;                     // its pose in the first holder's TCP frame
  };

  void attach(Tracked& t, const std::string& gripper, const std::string& link, const Pose& tcp) {
    t.relative = compose(inverse(tcp), t.pose);
    if (!scene_) return;
    moveit_msgs::msg::AttachedCollisionObject a;
    a.link_name = link;
    a.object = collision_object(t.spec, t.pose, robot_.base_link);
    auto links = robot_.gripper_links.find(gripper);
    if (links != robot_.gripper_links.end()) a.touch_links = links->second;
    scene_->applyAttachedCollisionObject(a);
    attached_link_[t.spec.name] = link;
  }

  void detach(Tracked& t) {
    if (!scene_) return;
    moveit_msgs::msg::AttachedCollisionObject a;
    a.link_name = attached_link_[t.spec.name];
    a.object.id = t.spec.name;
    a.object.operation = moveit_msgs::msg::CollisionObject::REMOVE;
    scene_->applyAttachedCollisionObject(a);
  }

  rclcpp::Node::SharedPtr node_;
  const RobotDescription& robot_;
  double locate_timeout_;
  std::shared_ptr<tf2_ros::Buffer> tf_;
  std::shared_ptr<tf2_ros::TransformListener> listener_;
  mutable std::mutex mutex_;
  bool started_ = false;
  std::unique_ptr<moveit::planning_interface::PlanningSceneInterface> scene_;
  std::vector<ObjectSpec> declared_;  // in declaration order (the first one inside wins)
  std::map<std::string, Tracked> objects_;
  std::map<std::string, std::string> attached_link_;
};

/// The force-torque topic of a chain during its contactMoves: `reached()` turns true when a
/// message's force along the motion reaches the threshold while `arm` is active.
class ContactMonitor {
 public:
  ContactMonitor(rclcpp::Node::SharedPtr node, const std::string& topic, const MoveItWorld& world)
      : world_(world) {
    callback_ = [this](std::shared_ptr<const geometry_msgs::msg::WrenchStamped> msg) { receive(*msg); };
    subscription_ = node->create_subscription<geometry_msgs::msg::WrenchStamped>(
        topic, rclcpp::QoS(10), callback_);
  }

  void arm(const Eigen::Vector3d& direction, double threshold) {
    std::lock_guard<std::mutex> lock(mutex_);
    direction_ = direction;
    threshold_ = threshold;
    armed_ = true;
    reached_ = false;
    messages_ = 0;
  }

  void disarm() {
    std::lock_guard<std::mutex> lock(mutex_);
    armed_ = false;
  }

  bool reached() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return reached_;
  }

  long messages() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return messages_;
  }

 private:
  void receive(const geometry_msgs::msg::WrenchStamped& msg) {
    const auto rotation = world_.rotation_of(msg.header.frame_id);
    if (!rotation) return;  // the sensor's frame is not known yet
    const Eigen::Vector3d force =
        *rotation * Eigen::Vector3d(msg.wrench.force.x, msg.wrench.force.y, msg.wrench.force.z);
    std::lock_guard<std::mutex> lock(mutex_);
    if (!armed_) return;
    ++messages_;
    if (force_along(force, direction_) >= threshold_) reached_ = true;
  }

  const MoveItWorld& world_;
  std::function<void(std::shared_ptr<const geometry_msgs::msg::WrenchStamped>)> callback_;
  std::shared_ptr<rclcpp::Subscription<geometry_msgs::msg::WrenchStamped>> subscription_;
  mutable std::mutex mutex_;
  Eigen::Vector3d direction_ = Eigen::Vector3d::Zero();
  double threshold_ = 0.0;
  bool armed_ = false;
  bool reached_ = false;
  long messages_ = 0;
};

}  // namespace rdsl_rt
