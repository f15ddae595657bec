// A test double of ROS 2 and MoveIt for running the generated MoveIt executor here, where
// neither can be installed: definitions of the declaration-only fixture API
// (tests/backends/cpp/fixtures/ros2_api) that behave as upstream does in the cases the tests
// need, steered by environment variables:
//   RDSL_SIM_LOG            file the double appends events to ("plan-begin G", "goal C STAMP",
//                           "cancel C", "max-concurrent-plans N")
//   RDSL_SIM_MISSING_GROUP  MoveGroupInterface throws std::runtime_error for this group, as
//                           upstream's constructor does for a group the SRDF lacks
//   RDSL_SIM_HANG           this controller accepts goals and never returns a result
//   RDSL_SIM_RESULT_DELAY   seconds a controller takes to return its result ("result C")
//   RDSL_SIM_<parameter>    a double or comma-separated string-array ROS parameter of the node
//                           (RDSL_SIM_result_timeout_margin=0.5, RDSL_SIM_controller_names=a,b)
//   RDSL_SIM_GROUP_JOINTS   "group:j1,j2;group2:..." the active joints of each planning group
//   RDSL_SIM_FRACTION       the fraction computeCartesianPath reaches (default 1)
//   RDSL_SIM_TF             "frame=x,y,z,qx,qy,qz,qw;..." frames TF knows in the base frame;
//                           a lookup of another frame waits for its timeout and throws
//                           tf2::LookupException, as upstream's Buffer does
//   RDSL_SIM_WRENCH         "topic=fx,fy,fz@t": from t seconds after the subscription, the
//                           WrenchStamped publisher of `topic` sends this force (before: 0),
//                           every 20 ms, in the base frame (header.frame_id empty)
// Nothing of it is shipped: it only lets the tests run the executor's own logic (threads,
// waits, timeouts, cancelling, the planning mutex, the common start stamp).
#include <algorithm>
#include <atomic>
#include <cmath>
#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <fstream>
#include <mutex>
#include <stdexcept>
#include <thread>

#include <functional>
#include <map>
#include <sstream>

#include "control_msgs/action/follow_joint_trajectory.hpp"
#include "geometry_msgs/msg/wrench_stamped.hpp"
#include "moveit/planning_scene_interface/planning_scene_interface.hpp"
#include "tf2_ros/buffer.h"
#include "tf2_ros/transform_listener.h"
#include "control_msgs/action/gripper_command.hpp"
#include "moveit/move_group_interface/move_group_interface.hpp"
#include "moveit/trajectory_processing/time_optimal_trajectory_generation.hpp"
#include "rclcpp/rclcpp.hpp"
#include "rclcpp_action/rclcpp_action.hpp"

namespace {
std::mutex log_mutex;
void log(const std::string& line) {
  const char* path = std::getenv("RDSL_SIM_LOG");
  if (!path) return;
  std::lock_guard<std::mutex> lock(log_mutex);
  std::ofstream(path, std::ios::app) << line << "\n";
}
std::string env(const std::string& name) {
  const char* v = std::getenv(name.c_str());
  return v ? v : "";
}
std::atomic<bool> context_ok{false};
std::atomic<int> planning{0};
std::atomic<int> max_planning{0};
std::vector<std::string> split(const std::string& text, char by) {
  std::vector<std::string> out;
  std::stringstream in(text);
  for (std::string part; std::getline(in, part, by);) out.push_back(part);
  return out;
}
std::vector<double> numbers(const std::string& text) {
  std::vector<double> out;
  for (const auto& part : split(text, ',')) out.push_back(std::stod(part));
  return out;
}
/// "key=value;key2=value2" (or ':' instead of '=') as a map.
std::map<std::string, std::string> entries(const std::string& text, char equals) {
  std::map<std::string, std::string> out;
  for (const auto& entry : split(text, ';')) {
    const auto at = entry.find(equals);
    if (at != std::string::npos) out[entry.substr(0, at)] = entry.substr(at + 1);
  }
  return out;
}
std::string fixed(double x) {
  std::ostringstream out;
  out << x;
  return out.str();
}
int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

rcl_action_client_options_t rcl_action_client_get_default_options(void) { return {0}; }

namespace rclcpp {
InitOptions::InitOptions() {}
void init(int, char const* const*, const InitOptions&, SignalHandlerOptions) { context_ok = true; }
bool ok(Context::SharedPtr) { return context_ok.load(); }
bool shutdown(Context::SharedPtr, const std::string&) {
  context_ok = false;
  log("max-concurrent-plans " + std::to_string(max_planning.load()));
  return true;
}
Duration::Duration(int32_t seconds, uint32_t nanoseconds) : ns_(int64_t(seconds) * 1000000000 + nanoseconds) {}
Duration Duration::from_seconds(double seconds) {
  Duration d(0, 0);
  d.ns_ = static_cast<int64_t>(seconds * 1e9);
  return d;
}
double Duration::seconds() const { return ns_ * 1e-9; }
Time::Time(int32_t seconds, uint32_t nanoseconds) : ns_(int64_t(seconds) * 1000000000 + nanoseconds) {}
Time::Time(const builtin_interfaces::msg::Time& t) : ns_(int64_t(t.sec) * 1000000000 + t.nanosec) {}
Time::operator builtin_interfaces::msg::Time() const {
  builtin_interfaces::msg::Time t;
  t.sec = static_cast<int32_t>(ns_ / 1000000000);
  t.nanosec = static_cast<uint32_t>(ns_ % 1000000000);
  return t;
}
Time Time::operator+(const Duration& d) const {
  Time t(0, 0);
  t.ns_ = ns_ + static_cast<int64_t>(d.seconds() * 1e9);
  return t;
}
bool Time::operator<(const Time& o) const { return ns_ < o.ns_; }
double Time::seconds() const { return ns_ * 1e-9; }
QoS::QoS(size_t) {}
template <typename MessageT, typename AllocatorT>
Subscription<MessageT, AllocatorT>::~Subscription() {}
template class Subscription<geometry_msgs::msg::WrenchStamped>;

namespace {
/// A fake force-torque sensor: publishes to `callback` every 20 ms until the process ends.
struct WrenchPublisher : Subscription<geometry_msgs::msg::WrenchStamped> {
  std::shared_ptr<std::atomic<bool>> alive = std::make_shared<std::atomic<bool>>(true);
  ~WrenchPublisher() override { alive->store(false); }
};
}  // namespace

using WrenchCallback = std::function<void(std::shared_ptr<const geometry_msgs::msg::WrenchStamped>)>;
template <>
std::shared_ptr<Subscription<geometry_msgs::msg::WrenchStamped>>
Node::create_subscription<geometry_msgs::msg::WrenchStamped, WrenchCallback&>(
    const std::string& topic, const QoS&, WrenchCallback& callback) {
  log("subscribe " + topic);
  auto publisher = std::make_shared<WrenchPublisher>();
  const auto spec = entries(env("RDSL_SIM_WRENCH"), '=');
  auto found = spec.find(topic);
  if (found == spec.end()) return publisher;  // nobody publishes on this topic
  const auto parts = split(found->second, '@');
  const std::vector<double> force = numbers(parts[0]);
  const double after = parts.size() > 1 ? std::stod(parts[1]) : 0.0;
  WrenchCallback deliver = callback;
  auto alive = publisher->alive;
  std::thread([deliver, force, after, alive, topic] {
    const auto start = std::chrono::steady_clock::now();
    bool told = false;
    while (alive->load()) {
      auto msg = std::make_shared<geometry_msgs::msg::WrenchStamped>();
      if (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >= after) {
        msg->wrench.force.x = force[0];
        msg->wrench.force.y = force[1];
        msg->wrench.force.z = force[2];
        if (!told) log("wrench " + topic);
        told = true;
      }
      deliver(msg);
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }).detach();
  return publisher;
}

Time Clock::now() const {
  Time t(0, 0);
  return t + Duration::from_seconds(now_ns() * 1e-9);
}
ParameterValue::ParameterValue() {}
ParameterValue::ParameterValue(const std::string&) {}
ParameterValue::ParameterValue(const std::vector<std::string>&) {}
ParameterValue::ParameterValue(double) {}
ParameterValue::ParameterValue(bool) {}
NodeOptions::NodeOptions() {}
NodeOptions& NodeOptions::automatically_declare_parameters_from_overrides(bool) { return *this; }
Node::Node(const std::string&, const NodeOptions&) {}
Node::~Node() {}
const ParameterValue& Node::declare_parameter(const std::string&, const ParameterValue& v,
                                              const rcl_interfaces::msg::ParameterDescriptor&, bool) {
  return v;
}
bool Node::has_parameter(const std::string&) const { return false; }
Time Node::now() const { return Clock().now(); }
Clock::SharedPtr Node::get_clock() { return std::make_shared<Clock>(); }
template <>
bool Node::get_parameter<std::string>(const std::string&, std::string&) const { return false; }
template <>
bool Node::get_parameter<std::vector<std::string>>(const std::string& name,
                                                   std::vector<std::string>& value) const {
  const std::string v = env("RDSL_SIM_" + name);  // comma-separated
  if (v.empty()) return false;
  value.clear();
  std::size_t from = 0;
  for (std::size_t comma; (comma = v.find(',', from)) != std::string::npos; from = comma + 1) {
    value.push_back(v.substr(from, comma - from));
  }
  value.push_back(v.substr(from));
  return true;
}
template <>
bool Node::get_parameter<double>(const std::string& name, double& value) const {
  const std::string v = env("RDSL_SIM_" + name);
  if (v.empty()) return false;
  value = std::stod(v);
  return true;
}
ExecutorOptions::ExecutorOptions() {}
namespace {
std::mutex spin_mutex;
std::condition_variable spin_cv;
bool cancelled = false;
}  // namespace
Executor::Executor(const ExecutorOptions&) {}
Executor::~Executor() {}
void Executor::add_node(std::shared_ptr<rclcpp::Node>, bool) {}
void Executor::cancel() {
  std::lock_guard<std::mutex> lock(spin_mutex);
  cancelled = true;
  spin_cv.notify_all();
}
namespace executors {
MultiThreadedExecutor::MultiThreadedExecutor(const rclcpp::ExecutorOptions& o, size_t, bool,
                                             std::chrono::nanoseconds)
    : Executor(o) {}
void MultiThreadedExecutor::spin() {
  std::unique_lock<std::mutex> lock(spin_mutex);
  spin_cv.wait(lock, [] { return cancelled; });
}
}  // namespace executors
}  // namespace rclcpp

namespace rclcpp_action {
template <typename ActionT>
ClientGoalHandle<ActionT>::~ClientGoalHandle() {}
ClientBase::~ClientBase() {}
template <>
bool ClientBase::wait_for_action_server<double, std::ratio<1>>(std::chrono::duration<double>) {
  return true;
}

template <typename ActionT>
Client<ActionT>::SendGoalOptions::SendGoalOptions() {}

// The controller a client talks to: its name (the action's first part).
template <typename ActionT>
struct Simulated : Client<ActionT> {
  std::string controller;
  std::vector<std::shared_ptr<std::promise<typename Client<ActionT>::WrappedResult>>> hanging;
};

template <typename ActionT>
std::shared_future<typename ClientGoalHandle<ActionT>::SharedPtr> Client<ActionT>::async_send_goal(
    const Goal& goal, const SendGoalOptions&) {
  auto self = static_cast<Simulated<ActionT>*>(this);
  std::string stamp;
  if constexpr (std::is_same_v<ActionT, control_msgs::action::FollowJointTrajectory>) {
    const std::string ns = std::to_string(goal.trajectory.header.stamp.nanosec);
    stamp = std::to_string(goal.trajectory.header.stamp.sec) + "." +
            std::string(9 - ns.size(), '0') + ns;
    if (!goal.trajectory.points.empty()) {
      const auto& t = goal.trajectory.points.back().time_from_start;
      stamp += " duration " + fixed(t.sec + 1e-9 * t.nanosec);
    }
    std::size_t stops = 0;  // interior points at rest (all velocities zero or none)
    const auto& pts = goal.trajectory.points;
    for (std::size_t i = 1; i + 1 < pts.size(); ++i) {
      bool moving = false;
      for (double v : pts[i].velocities) moving = moving || v != 0.0;
      if (!moving) ++stops;
    }
    log("trajectory " + self->controller + " points " + std::to_string(pts.size()) + " stops " +
        std::to_string(stops));
  } else {
    stamp = "gripper " + std::to_string(goal.command.position);
  }
  log("goal " + self->controller + " " + stamp);
  std::promise<typename GoalHandle::SharedPtr> p;
  p.set_value(std::make_shared<GoalHandle>());
  return p.get_future().share();
}

template <typename ActionT>
std::shared_future<typename ClientGoalHandle<ActionT>::WrappedResult> Client<ActionT>::async_get_result(
    typename GoalHandle::SharedPtr, ResultCallback) {
  auto self = static_cast<Simulated<ActionT>*>(this);
  auto promise = std::make_shared<std::promise<WrappedResult>>();
  if (self->controller == env("RDSL_SIM_HANG")) {
    self->hanging.push_back(promise);  // never set: the controller does not answer
    return promise->get_future().share();
  }
  WrappedResult r;
  r.code = ResultCode::SUCCEEDED;
  r.result = std::make_shared<typename ActionT::Result>();
  if constexpr (std::is_same_v<ActionT, control_msgs::action::GripperCommand>) r.result->reached_goal = true;
  const std::string delay = env("RDSL_SIM_RESULT_DELAY");  // seconds until the result arrives
  const std::string controller = self->controller;
  std::thread([promise, r, delay, controller] {
    if (!delay.empty()) std::this_thread::sleep_for(std::chrono::duration<double>(std::stod(delay)));
    log("result " + controller);
    promise->set_value(r);
  }).detach();
  return promise->get_future().share();
}

template <typename ActionT>
std::shared_future<typename Client<ActionT>::CancelResponse::SharedPtr> Client<ActionT>::async_cancel_goal(
    typename GoalHandle::SharedPtr, CancelCallback) {
  log("cancel " + static_cast<Simulated<ActionT>*>(this)->controller);
  std::promise<typename CancelResponse::SharedPtr> p;
  p.set_value(std::make_shared<CancelResponse>());
  return p.get_future().share();
}

template <>
typename Client<control_msgs::action::FollowJointTrajectory>::SharedPtr
create_client<control_msgs::action::FollowJointTrajectory, std::shared_ptr<rclcpp::Node>>(
    std::shared_ptr<rclcpp::Node>, const std::string& name, rclcpp::CallbackGroup::SharedPtr,
    const rcl_action_client_options_t&) {
  auto c = std::make_shared<Simulated<control_msgs::action::FollowJointTrajectory>>();
  c->controller = name.substr(0, name.find('/'));
  return c;
}
template <>
typename Client<control_msgs::action::GripperCommand>::SharedPtr
create_client<control_msgs::action::GripperCommand, std::shared_ptr<rclcpp::Node>>(
    std::shared_ptr<rclcpp::Node>, const std::string& name, rclcpp::CallbackGroup::SharedPtr,
    const rcl_action_client_options_t&) {
  auto c = std::make_shared<Simulated<control_msgs::action::GripperCommand>>();
  c->controller = name.substr(0, name.find('/'));
  return c;
}
template class Client<control_msgs::action::FollowJointTrajectory>;
template class Client<control_msgs::action::GripperCommand>;
template class ClientGoalHandle<control_msgs::action::FollowJointTrajectory>;
template class ClientGoalHandle<control_msgs::action::GripperCommand>;
}  // namespace rclcpp_action

namespace moveit::core {
MoveItErrorCode::MoveItErrorCode(const int code, const std::string& m, const std::string& s)
    : message(m), source(s) {
  val = code;
}
MoveItErrorCode::operator bool() const { return val == moveit_msgs::msg::MoveItErrorCodes::SUCCESS; }
RobotState::RobotState(const RobotModelConstPtr&) {}
RobotState::~RobotState() {}
RobotState::RobotState(const RobotState& other) : positions_(other.positions_) {}
void RobotState::setVariablePositions(const std::map<std::string, double>& variable_map) {
  for (const auto& [name, value] : variable_map) positions_[name] = value;
}
struct RobotStateAccess {
  static const std::map<std::string, double>& positions(const RobotState& s) { return s.positions_; }
};
}  // namespace moveit::core

namespace robot_trajectory {
RobotTrajectory::RobotTrajectory(const moveit::core::RobotModelConstPtr&, const std::string& group)
    : group_(group) {}
std::size_t RobotTrajectory::getWayPointCount() const { return waypoints_.size(); }
RobotTrajectory& RobotTrajectory::addSuffixWayPoint(const moveit::core::RobotStatePtr& state, double dt) {
  waypoints_.push_back(state);
  duration_from_previous_.push_back(dt);
  return *this;
}
struct RobotTrajectoryAccess {
  static RobotTrajectory& of(RobotTrajectory& t) { return t; }
  static std::vector<double> q(const RobotTrajectory& t, std::size_t i) {
    std::vector<double> out;
    for (const auto& [n, v] : moveit::core::RobotStateAccess::positions(*t.waypoints_[i])) out.push_back(v);
    return out;
  }
  static std::deque<double>& dts(RobotTrajectory& t) { return t.duration_from_previous_; }
  static std::vector<std::vector<double>>& velocities(RobotTrajectory& t) { return t.velocities_; }
  static const std::string& group(const RobotTrajectory& t) { return t.group_; }
};
void RobotTrajectory::getRobotTrajectoryMsg(moveit_msgs::msg::RobotTrajectory& trajectory,
                                            const std::vector<std::string>&) const {
  auto& jt = trajectory.joint_trajectory;
  jt = trajectory_msgs::msg::JointTrajectory();
  if (waypoints_.empty()) return;
  for (const auto& [n, v] : moveit::core::RobotStateAccess::positions(*waypoints_[0])) jt.joint_names.push_back(n);
  double t = 0.0;
  for (std::size_t i = 0; i < waypoints_.size(); ++i) {
    t += duration_from_previous_[i];
    trajectory_msgs::msg::JointTrajectoryPoint p;
    p.positions = RobotTrajectoryAccess::q(*this, i);
    if (i < velocities_.size()) p.velocities = velocities_[i];
    const long long ns = static_cast<long long>(t * 1e9);
    p.time_from_start.sec = static_cast<int32_t>(ns / 1000000000LL);
    p.time_from_start.nanosec = static_cast<uint32_t>(ns % 1000000000LL);
    jt.points.push_back(p);
  }
}
}  // namespace robot_trajectory

namespace trajectory_processing {
TimeOptimalTrajectoryGeneration::TimeOptimalTrajectoryGeneration(const double path_tolerance,
                                                                 const double resample_dt,
                                                                 const double min_angle_change)
    : path_tolerance_(path_tolerance), resample_dt_(resample_dt), min_angle_change_(min_angle_change) {}
// not TOTG: each segment at 1 rad/s x velocity scaling along its largest joint step, velocities
// by central differences (zero at both ends), so a blended corner is a point in motion
bool TimeOptimalTrajectoryGeneration::computeTimeStamps(robot_trajectory::RobotTrajectory& trajectory,
                                                        const double max_velocity_scaling_factor,
                                                        const double max_acceleration_scaling_factor) const {
  using A = robot_trajectory::RobotTrajectoryAccess;
  const std::size_t n = trajectory.getWayPointCount();
  log("totg " + A::group(trajectory) + " waypoints " + std::to_string(n) + " tolerance " +
      std::to_string(path_tolerance_) + " scaling " + fixed(max_velocity_scaling_factor) + " " +
      fixed(max_acceleration_scaling_factor));
  auto& dts = A::dts(trajectory);
  std::vector<double> times(n, 0.0);
  for (std::size_t i = 1; i < n; ++i) {
    const auto a = A::q(trajectory, i - 1), b = A::q(trajectory, i);
    double step = 0.0;
    for (std::size_t j = 0; j < a.size() && j < b.size(); ++j) step = std::max(step, std::abs(b[j] - a[j]));
    dts[i] = std::max(step / max_velocity_scaling_factor, 0.01);
    times[i] = times[i - 1] + dts[i];
  }
  auto& vel = A::velocities(trajectory);
  vel.assign(n, {});
  for (std::size_t i = 0; i < n; ++i) {
    const auto q = A::q(trajectory, i);
    vel[i].assign(q.size(), 0.0);
    if (i == 0 || i + 1 == n) continue;
    const auto a = A::q(trajectory, i - 1), b = A::q(trajectory, i + 1);
    for (std::size_t j = 0; j < q.size(); ++j) vel[i][j] = (b[j] - a[j]) / (times[i + 1] - times[i - 1]);
  }
  return n >= 2;
}
}  // namespace trajectory_processing

namespace moveit::planning_interface {
namespace {
std::mutex targets_mutex;
std::map<const MoveGroupInterface*, std::map<std::string, double>> targets;
std::map<const MoveGroupInterface*, std::string> names;
}  // namespace
MoveGroupInterface::MoveGroupInterface(const rclcpp::Node::SharedPtr&, const std::string& group,
                                       const std::shared_ptr<tf2_ros::Buffer>&, const rclcpp::Duration&) {
  if (group == env("RDSL_SIM_MISSING_GROUP")) {
    throw std::runtime_error("Group '" + group + "' was not found.");  // as upstream
  }
  std::lock_guard<std::mutex> lock(targets_mutex);
  names[this] = group;
}
MoveGroupInterface::~MoveGroupInterface() {}
void MoveGroupInterface::setStartState(const moveit_msgs::msg::RobotState& s) {
  std::string joints;
  for (const auto& n : s.joint_state.name) joints += " " + n;
  log("start-state " + names[this] + joints);
}
void MoveGroupInterface::setStartStateToCurrentState() {}
void MoveGroupInterface::setMaxVelocityScalingFactor(double f) {
  log("velocity-scaling " + names[this] + " " + std::to_string(f));
}
void MoveGroupInterface::setMaxAccelerationScalingFactor(double f) {
  log("acceleration-scaling " + names[this] + " " + std::to_string(f));
}
void MoveGroupInterface::setPoseReferenceFrame(const std::string&) {}
bool MoveGroupInterface::setEndEffectorLink(const std::string& link) {
  log("end-effector " + names[this] + " " + link);
  return true;
}
const std::string& MoveGroupInterface::getPlanningFrame() const {
  static const std::string frame = "world";
  return frame;
}
const std::vector<std::string>& MoveGroupInterface::getActiveJoints() const {
  static std::mutex m;
  static std::map<std::string, std::vector<std::string>> joints;
  std::lock_guard<std::mutex> lock(m);
  std::string group;
  {
    std::lock_guard<std::mutex> names_lock(targets_mutex);
    group = names[this];
  }
  if (!joints.count(group)) {
    const auto spec = entries(env("RDSL_SIM_GROUP_JOINTS"), ':');
    auto found = spec.find(group);
    joints[group] = found == spec.end() ? std::vector<std::string>{} : split(found->second, ',');
  }
  return joints[group];
}
std::vector<double> MoveGroupInterface::getCurrentJointValues() const {
  return std::vector<double>(getActiveJoints().size(), 0.0);  // the robot at rest, all zero
}
double MoveGroupInterface::computeCartesianPath(const std::vector<geometry_msgs::msg::Pose>& waypoints,
                                                double eef_step, moveit_msgs::msg::RobotTrajectory& trajectory,
                                                bool avoid_collisions, moveit_msgs::msg::MoveItErrorCodes* error_code) {
  const std::string& group = names[this];
  std::string last;
  if (!waypoints.empty()) {
    const auto& p = waypoints.back().position;
    last = " " + fixed(p.x) + "," + fixed(p.y) + "," + fixed(p.z);
  }
  log("cartesian " + group + " " + std::to_string(waypoints.size()) + " " + fixed(eef_step) + " " +
      (avoid_collisions ? "avoid" : "touch") + last);
  // one point at the start and one per waypoint, 50 ms apart, every joint at 0
  auto& t = trajectory.joint_trajectory;
  t.joint_names = getActiveJoints();
  for (std::size_t i = 0; i <= waypoints.size(); ++i) {
    trajectory_msgs::msg::JointTrajectoryPoint point;
    point.positions.assign(t.joint_names.size(), 0.0);
    point.time_from_start.sec = static_cast<int32_t>(i / 20);
    point.time_from_start.nanosec = static_cast<uint32_t>(50000000 * (i % 20));
    t.points.push_back(point);
  }
  if (error_code) error_code->val = moveit_msgs::msg::MoveItErrorCodes::SUCCESS;
  const std::string fraction = env("RDSL_SIM_FRACTION");
  return fraction.empty() ? 1.0 : std::stod(fraction);
}

PlanningSceneInterface::PlanningSceneInterface(const std::string&, bool) {}
PlanningSceneInterface::~PlanningSceneInterface() {}
bool PlanningSceneInterface::applyCollisionObjects(const std::vector<moveit_msgs::msg::CollisionObject>& objects,
                                                   const std::vector<moveit_msgs::msg::ObjectColor>&) {
  for (const auto& o : objects) {
    std::string dims;
    for (double d : o.primitives.front().dimensions) dims += " " + fixed(d);
    log("scene-add " + o.id + " " + o.header.frame_id + " type " +
        std::to_string(static_cast<int>(o.primitives.front().type)) + dims);
  }
  return true;
}
bool PlanningSceneInterface::applyAttachedCollisionObject(const moveit_msgs::msg::AttachedCollisionObject& a) {
  std::string touch;
  for (const auto& link : a.touch_links) touch += " " + link;
  log(std::string(a.object.operation == moveit_msgs::msg::CollisionObject::REMOVE ? "detach " : "attach ") +
      a.object.id + " " + a.link_name + touch);
  return true;
}
bool MoveGroupInterface::setJointValueTarget(const std::map<std::string, double>& values) {
  std::lock_guard<std::mutex> lock(targets_mutex);
  targets[this] = values;
  return true;
}
bool MoveGroupInterface::setNamedTarget(const std::string&) { return true; }
// a stand-in IK: every active joint at the target's x + y + z (distinct per via), so a plan
// after a pose target ends somewhere the test can tell apart
bool MoveGroupInterface::setPoseTarget(const geometry_msgs::msg::Pose& pose, const std::string&) {
  const std::vector<std::string> joints = getActiveJoints();
  std::map<std::string, double> values;
  for (const auto& j : joints) values[j] = pose.position.x + pose.position.y + pose.position.z;
  std::lock_guard<std::mutex> lock(targets_mutex);
  targets[this] = values;
  return true;
}
moveit::core::RobotModelConstPtr MoveGroupInterface::getRobotModel() const {
  return std::make_shared<const moveit::core::RobotModel>();
}
moveit::core::MoveItErrorCode MoveGroupInterface::plan(Plan& plan) {
  const int inside = ++planning;
  int seen = max_planning.load();
  while (inside > seen && !max_planning.compare_exchange_weak(seen, inside)) {
  }
  log("plan-begin " + names[this]);
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  std::map<std::string, double> target;
  {
    std::lock_guard<std::mutex> lock(targets_mutex);
    target = targets[this];
  }
  auto& t = plan.trajectory.joint_trajectory;
  for (const auto& [joint, value] : target) t.joint_names.push_back(joint);
  trajectory_msgs::msg::JointTrajectoryPoint point;
  for (const auto& [joint, value] : target) point.positions.push_back(value);
  point.time_from_start.sec = 0;
  point.time_from_start.nanosec = 50000000;
  t.points.push_back(point);
  --planning;
  return moveit::core::MoveItErrorCode(moveit_msgs::msg::MoveItErrorCodes::SUCCESS);
}
}  // namespace moveit::planning_interface

namespace tf2 {
Duration durationFromSec(double t_sec) {
  return std::chrono::duration_cast<Duration>(std::chrono::duration<double>(t_sec));
}
BufferCore::BufferCore(tf2::Duration) {}
BufferCore::~BufferCore() {}
}  // namespace tf2

namespace tf2_ros {
template <>
Buffer::Buffer<rclcpp::Node::SharedPtr>(rclcpp::Clock::SharedPtr, tf2::Duration cache_time,
                                        rclcpp::Node::SharedPtr&&)
    : tf2::BufferCore(cache_time) {}
geometry_msgs::msg::TransformStamped Buffer::lookupTransform(const std::string& target,
                                                             const std::string& source,
                                                             const tf2::TimePoint&,
                                                             const tf2::Duration timeout) const {
  const auto frames = entries(env("RDSL_SIM_TF"), '=');
  auto found = frames.find(source);
  if (found == frames.end()) {
    log("tf-wait " + source + " " + fixed(std::chrono::duration<double>(timeout).count()));
    std::this_thread::sleep_for(timeout);
    // upstream's wording (tf2 BufferCore::lookupTransform)
    throw tf2::LookupException("\"" + source + "\" passed to lookupTransform argument source_frame does not exist. ");
  }
  const std::vector<double> v = numbers(found->second);
  geometry_msgs::msg::TransformStamped t;
  t.header.frame_id = target;
  t.child_frame_id = source;
  t.transform.translation.x = v[0];
  t.transform.translation.y = v[1];
  t.transform.translation.z = v[2];
  t.transform.rotation.x = v[3];
  t.transform.rotation.y = v[4];
  t.transform.rotation.z = v[5];
  t.transform.rotation.w = v[6];
  return t;
}
TransformListener::TransformListener(tf2::BufferCore&, bool) {}
TransformListener::~TransformListener() {}
}  // namespace tf2_ros
