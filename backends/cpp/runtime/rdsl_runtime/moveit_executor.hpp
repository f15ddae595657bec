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
//
// Part B (docs/cpp_backend.md): moveLinear, moveArc, moveRelative, contactMove and a
// follower's derived motion are planned with computeCartesianPath through rdsl's waypoints
// (moveit_paths.hpp); a fraction below 1 is a run-time error naming it. Setters apply to
// later motions (setSpeed: velocity scaling). Objects, grasping, locate and the contact force
// are in moveit_world.hpp; together steps start with one stamp and are stretched to their
// slowest motion (moveit_trajectory.hpp); getters wait for their component's motions.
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
#include <moveit/robot_state/robot_state.hpp>
#include <moveit/robot_trajectory/robot_trajectory.hpp>
#include <moveit/trajectory_processing/time_optimal_trajectory_generation.hpp>
#include <moveit_msgs/msg/robot_state.hpp>
#include <rclcpp/rclcpp.hpp>
#include <rclcpp_action/rclcpp_action.hpp>
#include <trajectory_msgs/msg/joint_trajectory.hpp>

#include "rdsl_runtime/joints.hpp"
#include "rdsl_runtime/kinematics.hpp"
#include "rdsl_runtime/moveit_controllers.hpp"
#include "rdsl_runtime/moveit_paths.hpp"
#include "rdsl_runtime/moveit_trajectory.hpp"
#include "rdsl_runtime/moveit_world.hpp"
#include "rdsl_runtime/runtime.hpp"
#include "rdsl_runtime/schedule.hpp"

namespace rdsl_rt {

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
    eef_step_ = double_parameter(*node_, "eef_step", kPathMaxStepM);
    via_path_tolerance_ = double_parameter(*node_, "via_path_tolerance", kViaPathTolerance);
    world_ = std::make_unique<MoveItWorld>(node_, robot_, double_parameter(*node_, "locate_timeout", 2.0));
    started_at_ = std::chrono::steady_clock::now();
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
    if (m.kind == "moveArc" && m.vias.size() != 1) motion_error(m, "internal", "moveArc needs one via point");
    if (m.kind == "moveVia" && m.vias.empty()) motion_error(m, "internal", "moveVia needs a via point");
    if (m.kind == "contactMove" && !monitors_.count(m.component)) {
      const std::string topic = string_parameter(*node_, m.component + ".wrench_topic", m.component + "/wrench");
      auto monitor = std::make_unique<ContactMonitor>(node_, topic, *world_);
      std::lock_guard<std::mutex> lock(mutex_);
      monitors_[m.component] = std::move(monitor);
    }
    Job job{0, m, {}, 0, settings_[m.component], "", false};
    std::vector<std::string> joints = m.joints;
    if (follow_ && m.component == follow_->second) {
      job.follower = follow_->first;  // every motion of the master also moves the follower
      const auto& more = robot_.joints_of(job.follower);
      joints.insert(joints.end(), more.begin(), more.end());
    } else if (follow_ && m.component == follow_->first) {
      motion_error(m, "follower-moved", m.component + " follows " + follow_->second +
                                            ": it cannot move on its own inside the block");
    }
    job.together = together_.count(m.component) > 0;
    const long id = issued_++;
    job.id = id;
    last_issued_[m.component] = id;
    if (!job.follower.empty()) last_issued_[job.follower] = id;
    const Placement placement = schedule_.place_motion(id, m.component, joints, 0.0);
    job.after = placement.after;
    auto one_way = one_way_after_.find(m.component);  // `sync [..] after [..]` before it
    if (one_way != one_way_after_.end()) {
      job.after.insert(job.after.end(), one_way->second.begin(), one_way->second.end());
      one_way_after_.erase(one_way);
    }
    std::unique_lock<std::mutex> lock(mutex_);
    long group = 0;
    if (job.together) {
      // step k of a together block: the k-th motions of its components start together
      const std::string step = std::to_string(together_block_) + ":" +
                               std::to_string(together_steps_[m.component]++);
      auto found = together_groups_.find(step);
      if (found == together_groups_.end()) {
        found = together_groups_.emplace(step, next_group_++).first;
        starts_[found->second].together = true;
      }
      group = found->second;
    } else {
      const std::string key = start_key(job.after);
      if (open_group_ < 0 || key != open_key_) {
        close_open_group();
        open_group_ = next_group_++;
        open_key_ = key;
      }
      group = open_group_;
    }
    starts_[group].expected.insert(m.component);
    if (issued_ - 1 - static_cast<long>(done_.size()) >= kMaxQueued) close_open_group();
    wait(lock, [this] {
      return failure_ || stopping() || issued_ - 1 - static_cast<long>(done_.size()) < kMaxQueued;
    });
    if (failure_) throw *failure_;
    if (stopping()) throw StopRun{};
    job.start_group = group;
    queues_[m.component].push_back(job);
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

  void while_iteration(Loc, Int) override {
    if (stopping()) throw StopRun{};
  }

  /// `setSpeed` / `setMaxForce` (checked by the Runtime), applied to later motions (B6).
  void set_number(Loc, const std::string& component, const std::string& kind, double value) override {
    std::lock_guard<std::mutex> lock(mutex_);  // workers read settings_ (settings_at_issue)
    (kind == "setSpeed" ? settings_[component].speed : settings_[component].max_force) = value;
  }

  void set_tool(Loc, const std::string& component, const CVector& tool) override {
    std::lock_guard<std::mutex> lock(mutex_);
    settings_[component].tool = cvector_to_pose(tool);
  }

  /// Entry and exit of `follows` (components: follower, master) and `together` (B4): a sync
  /// of the members on both sides.
  void block(Loc loc, const std::string& kind, const std::vector<std::string>& components,
             bool entering) override {
    if (!entering) {
      if (kind == "follows") {
        follow_.reset();
      } else {
        together_.clear();
        {
          std::lock_guard<std::mutex> lock(mutex_);
          close_together_groups();
          changed_.notify_all();
        }
        check_together_counts(loc, components);
      }
    }
    sync(loc, components);
    if (!entering) return;
    if (kind == "follows") {
      follow_ = std::make_pair(components.at(0), components.at(1));
    } else {
      together_ = std::set<std::string>(components.begin(), components.end());
      together_steps_.clear();
      ++together_block_;
    }
  }

  /// B4: every listed component issues the same number of motions in a together block (the
  /// trace executor's wording).
  void check_together_counts(Loc loc, const std::vector<std::string>& components) const {
    long most = 0;
    bool differ = false;
    std::string listed;
    for (const auto& c : components) {
      auto found = together_steps_.find(c);
      const long n = found == together_steps_.end() ? 0 : found->second;
      if (!listed.empty() && n != most) differ = true;
      most = std::max(most, n);
      listed += (listed.empty() ? "" : ", ") + c + " " + std::to_string(n);
    }
    if (differ) {
      fail(loc, "together-count",
           "the components of this together block issued different numbers of motions (" + listed +
               "); each must issue the same");
    }
  }

  /// `sync [components] after [after]`: later motions of `components` wait for the motions
  /// of `after` issued before it; `after` is not held (B4).
  void sync_after(Loc loc, const std::vector<std::string>& components,
                  const std::vector<std::string>& after) override {
    if (components == after) {
      sync(loc, components);
      return;
    }
    for (const auto& c : components) {
      for (const auto& a : after) {
        auto last = last_issued_.find(a);
        if (last != last_issued_.end()) one_way_after_[c].push_back(last->second);
      }
    }
  }

  /// The program's objects (B5): into the planning scene before its first motion.
  void objects(const std::vector<ObjectSpec>& declared) override {
    if (declared.empty()) return;
    world_->declare(declared);
    world_->start(declared.front().loc);
  }

  /// getJoints (B6): degrees and metres, where the component's queued motions left it.
  JVector get_joints(Loc loc, const std::string& component) override {
    wait_for_component(loc, component);
    JVector out;
    const auto known = current_joints(component);
    for (const auto& joint : robot_.joints_of(component)) {
      auto spec = robot_.joints.find(joint);
      const bool linear = spec != robot_.joints.end() && spec->second.kind == "prismatic";
      out.values.push_back(linear ? known.at(joint) : known.at(joint) * kRadToDeg);
    }
    return out;
  }

  /// getPosition (B6): E^-1 of the TCP pose, `current` being E.
  CVector get_position(Loc loc, const std::string& component, const Transformation& current) override {
    wait_for_component(loc, component);
    return pose_to_cvector(unmapped(current, tcp_pose(loc, component, current_joints(component))));
  }

  bool get_flag(Loc loc, const std::string& component, const std::string& kind) override {
    wait_for_component(loc, component);
    if (kind == "holding") return world_->holding(component);
    std::lock_guard<std::mutex> lock(mutex_);
    return contacts_[component];
  }

  CVector locate(Loc loc, const std::string& object, const Transformation& current) override {
    wait_for_all(loc);
    return pose_to_cvector(unmapped(current, cvector_to_pose(world_->locate(loc, object))));
  }

  void print(Loc, const std::string& text) override {
    const double clock = std::chrono::duration<double>(std::chrono::steady_clock::now() - started_at_).count();
    std::cout << clock_prefix(clock) << text << std::endl;
  }

  /// Wait until every queued motion has finished; rethrow the first failure.
  void finish() override {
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
  /// What the setters of a component set for its later motions (B6).
  struct Settings {
    double speed = 1.0;
    double max_force = 5.0;
    Pose tool;  // setTool: the TCP in the chain's TCP frame
  };

  struct Job {
    long id;
    MotionEvent motion;
    std::vector<long> after;
    long start_group;  // the motions that start together with this one (starts_)
    Settings settings;
    std::string follower;  // inside `follower follows master`: the derived motion's component
    bool together = false;  // a step of a together block: all end at the same time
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
    bool together = false;  // a together step: every trajectory is stretched to the longest
    double longest = 0.0;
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
    close_together_groups();
    if (open_group_ < 0) return;
    starts_[open_group_].closed = true;
    set_stamp_if_complete(starts_[open_group_]);
    open_group_ = -1;
    changed_.notify_all();
  }

  /// Under mutex_: the steps of the together block issued so far take no more motions.
  void close_together_groups() {
    for (const auto& [step, group] : together_groups_) {
      starts_[group].closed = true;
      set_stamp_if_complete(starts_[group]);
    }
    together_groups_.clear();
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
      std::optional<std::map<std::string, double>> measured;  // a contactMove stopped early
      try {
        const std::map<std::string, double> before = current_joints(component);
        if (!plan) plan = plan_motion(job, false);
        auto& trajectory = plan->trajectory.joint_trajectory;
        const bool closing = gripper_closes(component, before, trajectory);
        if (chain_of_gripper(component) && !closing) open_gripper(job, component);
        const auto [stamp, longest] = common_start(component, job.start_group, duration_of(trajectory));
        if (longest > duration_of(trajectory)) stretch(trajectory, longest);  // a together step
        std::unique_ptr<ContactGuard> guard;
        if (job.motion.kind == "contactMove") guard = arm_contact(job, trajectory);
        std::vector<Sent> sent = send_trajectory(job.motion, trajectory, stamp);
        std::optional<Job> follower;
        // not after a contactMove (it may stop short) or a gripper motion (grasping reads
        // where it ended), nor for a master (its follower is planned with it)
        if (job.motion.kind != "contactMove" && job.follower.empty() && !chain_of_gripper(component)) {
          std::lock_guard<std::mutex> lock(mutex_);
          follower = take_follower(component, job.id);
        }
        if (follower) pipelined.emplace(*follower, plan_motion(*follower, true));
        const bool touched = wait_results(job.motion, sent, duration_of(trajectory),
                                          guard ? guard->monitor : nullptr);
        if (guard) measured = finish_contact(job, touched);
        if (closing) close_gripper(job, component, trajectory);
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
        std::vector<std::string> joints = job.motion.joints;
        const auto& more = robot_.joints_of(job.follower);
        joints.insert(joints.end(), more.begin(), more.end());
        for (const auto& joint : joints) {
          auto found = planned_end_.find(joint);
          if (found != planned_end_.end() && found->second.second == job.id) {
            known_[joint] = found->second.first;  // where the motion ended
            planned_end_.erase(found);
          }
          if (measured && measured->count(joint)) known_[joint] = measured->at(joint);
        }
      }
      changed_.notify_all();
    }
  }

  MoveGroupInterface& group(const std::string& component) {
    std::lock_guard<std::mutex> lock(groups_mutex_);
    auto found = groups_.find(component);
    if (found == groups_.end()) {
      // throws std::runtime_error for a group the SRDF lacks (caught by the worker)
      auto made = std::make_unique<MoveGroupInterface>(
          node_, robot_.planning_group(component), std::shared_ptr<tf2_ros::Buffer>(),
          rclcpp::Duration::from_seconds(server_timeout_));
      found = groups_.emplace(component, std::move(made)).first;
    }
    return *found->second;
  }

  /// The joint values of `component` where its queued motions leave it: the last finished
  /// motion's end, or (before any) the robot's current state as MoveIt reports it.
  std::map<std::string, double> current_joints(const std::string& component) {
    std::map<std::string, double> out;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      for (const auto& joint : robot_.joints_of(component)) {
        auto found = known_.find(joint);
        if (found != known_.end()) out[joint] = found->second;
      }
    }
    if (out.size() == robot_.joints_of(component).size()) return out;
    MoveGroupInterface& planner = group(component);
    const std::vector<double> values = planner.getCurrentJointValues();
    const std::vector<std::string>& names = planner.getActiveJoints();
    std::lock_guard<std::mutex> lock(mutex_);
    for (std::size_t i = 0; i < names.size() && i < values.size(); ++i) {
      if (!known_.count(names[i])) known_[names[i]] = values[i];
    }
    for (const auto& joint : robot_.joints_of(component)) {
      if (!known_.count(joint)) {
        auto start = robot_.start_joints.find(joint);
        known_[joint] = start == robot_.start_joints.end() ? 0.0 : start->second;
      }
      out[joint] = known_.at(joint);
    }
    return out;
  }

  /// The joints a motion starts from: `current_joints`, with planned, unfinished ends over
  /// them (the component's own only when pipelined).
  std::map<std::string, double> start_joints(const Job& job, bool pipelined) {
    std::map<std::string, double> out = current_joints(job.motion.component);
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto& [joint, value] : out) {
      auto found = planned_end_.find(joint);
      if (found != planned_end_.end() && (pipelined || found->second.second != job.id)) value = found->second.first;
    }
    return out;
  }

  /// rdsl's TCP (setTool `tool` included) of chain `component` at `joints`, base frame.
  Pose tcp_pose(Loc loc, const std::string& component, const std::map<std::string, double>& joints,
                const std::optional<Pose>& tool = std::nullopt) {
    auto chain = robot_.chains.find(component);
    if (chain == robot_.chains.end()) {
      fail(loc, "planning-failed", component + " has no kinematics in this package (not a moved chain)");
    }
    std::vector<double> q;
    for (const auto& joint : robot_.joints_of(component)) q.push_back(joints.at(joint));
    Pose p;
    ChainSolver(chain->second).fk(q, p.position, p.rotation);
    return compose(p, tool ? *tool : settings_[component].tool);
  }

  /// The link MoveIt sets pose targets on for `component`, and rdsl's TCP in its frame.
  std::pair<std::string, Pose> target_link(const MotionEvent& m, const Pose& tool) const {
    auto tcp = robot_.tcp_links.find(m.component);
    auto mapped = robot_.moveit_tcp_links.find(m.component);
    if (tcp == robot_.tcp_links.end() && mapped == robot_.moveit_tcp_links.end()) {
      motion_error(m, "planning-failed", m.component + " has no tool centre point");
    }
    auto offset = robot_.tcp_offsets.find(m.component);
    const Pose in_link = offset == robot_.tcp_offsets.end() ? Pose() : pose_from_xyzrpy(offset->second);
    return {mapped != robot_.moveit_tcp_links.end() ? mapped->second : tcp->second, compose(in_link, tool)};
  }

  static moveit_msgs::msg::RobotState state_of(const std::map<std::string, double>& joints) {
    moveit_msgs::msg::RobotState state;
    state.is_diff = true;
    for (const auto& [joint, value] : joints) {
      state.joint_state.name.push_back(joint);
      state.joint_state.position.push_back(value);
    }
    return state;
  }

  /// Plan one motion under the planning mutex; its end state is recorded for later plans.
  MoveGroupInterface::Plan plan_motion(const Job& job, bool pipelined) {
    const MotionEvent& m = job.motion;
    MoveGroupInterface& planner = group(m.component);
    const std::map<std::string, double> from = start_joints(job, pipelined);
    std::lock_guard<std::mutex> planning(plan_mutex_);  // move_group is not thread-safe
    if (stopping()) throw StopRun{};
    const moveit_msgs::msg::RobotState start = start_state(m, pipelined);
    if (start.joint_state.name.empty()) {
      planner.setStartStateToCurrentState();
    } else {
      planner.setStartState(start);
    }
    // explicit scaling: MoveIt's default (0.1, without planning limits) is not rdsl's speed;
    // setSpeed scales the velocity limits (B6), as in the Python `model` planner
    planner.setMaxVelocityScalingFactor(velocity_scaling_ * job.settings.speed);
    planner.setMaxAccelerationScalingFactor(acceleration_scaling_);
    MoveGroupInterface::Plan plan;
    if (m.kind == "moveTo" || m.kind == "state") {
      plan = joint_space(job, planner, [&] { return set_target(job, planner); });
    } else if (m.kind == "moveVia") {
      plan = via_path(job, planner, from);
    } else {
      plan = cartesian_motion(job, planner, from);
    }
    if (!job.follower.empty()) derive_follower(job, plan);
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

  bool set_target(const Job& job, MoveGroupInterface& planner) {
    const MotionEvent& m = job.motion;
    if (m.joint_target) {
      const std::vector<double> si = jvector_to_si(robot_, m, *m.joint_target);
      std::map<std::string, double> target;
      for (std::size_t i = 0; i < m.joints.size(); ++i) target[m.joints[i]] = si[i];
      return planner.setJointValueTarget(target);
    }
    if (m.cartesian) return set_pose_target(job, planner, cvector_to_pose(*m.cartesian));
    if (robot_.joint_value_states.count(m.component) &&
        robot_.joint_value_states.at(m.component).count(m.state)) {
      // the configuration's group lacks this state: rdsl's SRDF values as a joint target
      return planner.setJointValueTarget(robot_.states.at(m.component).at(m.state));
    }
    return planner.setNamedTarget(m.state);
  }

  bool set_pose_target(const Job& job, MoveGroupInterface& planner, const Pose& tcp) {
    const auto [link, in_link] = target_link(job.motion, job.settings.tool);
    planner.setPoseReferenceFrame(robot_.base_link);
    return planner.setPoseTarget(pose_msg(link_pose(tcp, in_link)), link);
  }

  template <typename SetTarget>
  MoveGroupInterface::Plan joint_space(const Job& job, MoveGroupInterface& planner, SetTarget set) {
    if (!set()) motion_error(job.motion, "planning-failed", "MoveIt refused the target");
    MoveGroupInterface::Plan plan;
    const moveit::core::MoveItErrorCode code = planner.plan(plan);
    if (!code) {
      motion_error(job.motion, "planning-failed",
                   "MoveIt found no plan (error code " + std::to_string(code.val) + ")");
    }
    return plan;
  }

  /// moveVia (B3): one joint-space plan per via and one to the end, each from the previous
  /// one's end (the planner's IK of each via, collision-checked); their joint waypoints are
  /// then one RobotTrajectory, time-parameterised as a whole by TOTG, whose path_tolerance
  /// blends the corners at the vias, so the arm passes them without stopping
  /// (docs/cpp_backend.md says how via_path_tolerance keeps the TCP within 1 mm of a via).
  MoveGroupInterface::Plan via_path(const Job& job, MoveGroupInterface& planner,
                                    std::map<std::string, double> from) {
    std::vector<CVector> targets = job.motion.vias;
    targets.push_back(*job.motion.cartesian);
    robot_trajectory::RobotTrajectory through(planner.getRobotModel(), robot_.planning_group(job.motion.component));
    moveit::core::RobotState state(planner.getRobotModel());
    state.setVariablePositions(from);
    through.addSuffixWayPoint(state, 0.0);
    for (std::size_t i = 0; i < targets.size(); ++i) {
      if (i > 0) planner.setStartState(state_of(from));
      MoveGroupInterface::Plan part = joint_space(job, planner, [&] {
        return set_pose_target(job, planner, cvector_to_pose(targets[i]));
      });
      const auto& t = part.trajectory.joint_trajectory;
      for (std::size_t k = 0; k < t.points.size(); ++k) {
        if (k == 0 && t.points.size() > 1) continue;  // the previous segment's end
        for (std::size_t j = 0; j < t.joint_names.size() && j < t.points[k].positions.size(); ++j) {
          from[t.joint_names[j]] = t.points[k].positions[j];
        }
        state.setVariablePositions(from);
        through.addSuffixWayPoint(state, 0.0);  // times come from TOTG below
      }
    }
    const trajectory_processing::TimeOptimalTrajectoryGeneration totg(via_path_tolerance_);
    if (!totg.computeTimeStamps(through, velocity_scaling_ * job.settings.speed, acceleration_scaling_)) {
      motion_error(job.motion, "planning-failed", 
                   "MoveIt's time-optimal parameterisation of the path through the vias failed");
    }
    MoveGroupInterface::Plan whole;
    through.getRobotTrajectoryMsg(whole.trajectory);
    return whole;
  }

  /// moveLinear, moveArc, moveRelative, contactMove: MoveIt's computeCartesianPath through
  /// rdsl's waypoints; a fraction below 1 is the B3 run-time error with the fraction.
  MoveGroupInterface::Plan cartesian_motion(const Job& job, MoveGroupInterface& planner,
                                            const std::map<std::string, double>& from) {
    const MotionEvent& m = job.motion;
    const Pose start = tcp_pose(m.loc, m.component, from, job.settings.tool);
    std::vector<Pose> waypoints;
    std::string path = "straight path";
    std::string code = "path-infeasible";
    if (m.kind == "moveRelative") {
      waypoints.push_back(relative_target(m.loc, start, m.transformation, *m.cartesian));
      code = "outside-workspace";
    } else if (m.kind == "moveArc") {
      waypoints = arc_waypoints(m.loc, m.describe(), start, cvector_to_pose(m.vias.front()).position,
                                cvector_to_pose(*m.cartesian));
      path = "arc";
    } else {
      waypoints.push_back(cvector_to_pose(*m.cartesian));
      if (m.kind == "contactMove") code = "outside-workspace";
    }
    // a contactMove is meant to touch: MoveIt's collision check would stop it short
    return cartesian_path(job, planner, waypoints, eef_step_, m.kind != "contactMove", code, path);
  }

  MoveGroupInterface::Plan cartesian_path(const Job& job, MoveGroupInterface& planner,
                                          const std::vector<Pose>& tcp_waypoints, double eef_step,
                                          bool avoid_collisions, const std::string& code,
                                          const std::string& path) {
    const auto [link, in_link] = target_link(job.motion, job.settings.tool);
    std::vector<geometry_msgs::msg::Pose> waypoints;
    for (const auto& p : tcp_waypoints) waypoints.push_back(pose_msg(link_pose(p, in_link)));
    planner.setPoseReferenceFrame(robot_.base_link);
    planner.setEndEffectorLink(link);
    MoveGroupInterface::Plan plan;
    moveit_msgs::msg::MoveItErrorCodes error;
    const double fraction =
        planner.computeCartesianPath(waypoints, eef_step, plan.trajectory, avoid_collisions, &error);
    if (fraction < 0.0) {
      motion_error(job.motion, "planning-failed",
                   "MoveIt could not compute the " + path + " (error code " + std::to_string(error.val) + ")");
    }
    if (fraction < 1.0) {
      motion_error(job.motion, code,
                   "MoveIt's computeCartesianPath follows only " + percent(fraction) + " of the " + path +
                       " (fraction " + format_g(fraction) + ")");
    }
    return plan;
  }

  /// `follower follows master` (B4): the follower's TCP is carried along the master's by
  /// the relative pose X fixed at the start; its waypoints are X applied to the master's TCP
  /// at every point of the master's trajectory (forward kinematics), one point per waypoint,
  /// and the two trajectories are joined point by point at the later of their two times.
  void derive_follower(const Job& job, MoveGroupInterface::Plan& plan) {
    const MotionEvent& m = job.motion;
    auto& master = plan.trajectory.joint_trajectory;
    std::map<std::string, double> master_joints = start_joints(job, true);
    Job derived = job;
    derived.motion.component = job.follower;
    derived.motion.joints = robot_.joints_of(job.follower);
    derived.follower.clear();
    derived.settings = settings_at_issue(job.follower);
    std::map<std::string, double> follower_joints = start_joints(derived, true);
    const Pose x = compose(inverse(tcp_pose(m.loc, m.component, master_joints, job.settings.tool)),
                           tcp_pose(m.loc, job.follower, follower_joints, derived.settings.tool));
    std::vector<Pose> waypoints;
    for (std::size_t i = 1; i < master.points.size(); ++i) {
      for (std::size_t j = 0; j < master.joint_names.size(); ++j) {
        if (master_joints.count(master.joint_names[j])) {
          master_joints[master.joint_names[j]] = master.points[i].positions[j];
        }
      }
      waypoints.push_back(compose(tcp_pose(m.loc, m.component, master_joints, job.settings.tool), x));
    }
    if (waypoints.empty()) return;
    MoveGroupInterface& planner = group(job.follower);
    planner.setStartState(state_of(follower_joints));
    planner.setMaxVelocityScalingFactor(velocity_scaling_ * derived.settings.speed);
    MoveGroupInterface::Plan follower;
    try {
      follower = cartesian_path(derived, planner, waypoints, 1e6, true, "follow-infeasible", "master's path");
    } catch (const RunError& err) {
      fail(m.loc, "follow-infeasible", m.describe() + ": " + job.follower + " cannot follow: " + err.what());
    }
    const auto& f = follower.trajectory.joint_trajectory;
    if (f.points.size() != master.points.size()) {
      motion_error(m, "follow-infeasible",
                   "MoveIt gave " + std::to_string(f.points.size()) + " points of " + job.follower +
                       " for the master's " + std::to_string(master.points.size()));
    }
    for (std::size_t i = 0; i < master.points.size(); ++i) {
      auto& p = master.points[i];
      if (seconds_of(f.points[i].time_from_start) > seconds_of(p.time_from_start)) {
        p.time_from_start = f.points[i].time_from_start;
      }
      p.positions.insert(p.positions.end(), f.points[i].positions.begin(), f.points[i].positions.end());
    }
    master.joint_names.insert(master.joint_names.end(), f.joint_names.begin(), f.joint_names.end());
    differentiate(master);
  }

  Settings settings_at_issue(const std::string& component) {
    std::lock_guard<std::mutex> lock(mutex_);
    return settings_[component];
  }

  /// The chain carrying `gripper` (its SRDF end effector's parent group), if it is one.
  std::optional<std::string> chain_of_gripper(const std::string& gripper) const {
    for (const auto& e : robot_.end_effectors) {
      if (e.group == gripper && !e.parent_group.empty()) return e.parent_group;
    }
    return std::nullopt;
  }

  /// B5: a gripper motion closes when it moves every joint toward (or keeps it at) the
  /// value of the gripper's `close` state.
  bool gripper_closes(const std::string& gripper, const std::map<std::string, double>& before,
                      const trajectory_msgs::msg::JointTrajectory& t) const {
    if (!chain_of_gripper(gripper) || t.points.empty()) return false;
    auto states = robot_.states.find(gripper);
    if (states == robot_.states.end() || !states->second.count("close")) return false;
    const auto& close = states->second.at("close");
    for (std::size_t i = 0; i < t.joint_names.size() && i < t.points.back().positions.size(); ++i) {
      auto value = close.find(t.joint_names[i]);
      auto start = before.find(t.joint_names[i]);
      if (value == close.end() || start == before.end()) continue;
      if (std::abs(t.points.back().positions[i] - value->second) > std::abs(start->second - value->second) + 1e-9) {
        return false;
      }
    }
    return true;
  }

  std::pair<std::string, Pose> holder_tcp(Loc loc, const std::string& gripper) {
    const std::string chain = *chain_of_gripper(gripper);
    MotionEvent m;
    m.loc = loc;
    m.component = chain;
    const Settings settings = settings_at_issue(chain);
    return {target_link(m, settings.tool).first, tcp_pose(loc, chain, current_joints(chain), settings.tool)};
  }

  void open_gripper(const Job& job, const std::string& gripper) {
    const auto [link, tcp] = holder_tcp(job.motion.loc, gripper);
    (void)link;
    world_->opening(gripper, tcp, [&](const std::string& other) { return holder_tcp(job.motion.loc, other); });
  }

  void close_gripper(const Job& job, const std::string& gripper,
                     const trajectory_msgs::msg::JointTrajectory&) {
    const auto [link, tcp] = holder_tcp(job.motion.loc, gripper);
    world_->closed(gripper, link, tcp);
  }

  /// A contactMove's force monitor, armed for the motion's direction and threshold.
  struct ContactGuard {
    ContactMonitor* monitor = nullptr;
    ~ContactGuard() {
      if (monitor) monitor->disarm();
    }
  };

  std::unique_ptr<ContactGuard> arm_contact(const Job& job, const trajectory_msgs::msg::JointTrajectory&) {
    const MotionEvent& m = job.motion;
    ContactMonitor* monitor = nullptr;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      monitor = monitors_.at(m.component).get();
    }
    const Pose start = tcp_pose(m.loc, m.component, start_joints(job, false), job.settings.tool);
    const double threshold = m.force ? *m.force : job.settings.max_force;
    monitor->arm(cvector_to_pose(*m.cartesian).position - start.position, threshold);
    auto guard = std::make_unique<ContactGuard>();
    guard->monitor = monitor;
    return guard;
  }

  /// After a contactMove: the joints where it stopped (measured) if it touched, else
  /// nullopt (it reached its target: a no-contact warning).
  std::optional<std::map<std::string, double>> finish_contact(const Job& job, bool touched) {
    const MotionEvent& m = job.motion;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      contacts_[m.component] = touched;
    }
    if (!touched) {
      std::cerr << robot_.file << ":" << m.loc.line << ":" << m.loc.col << ": warning: " << m.describe()
                << ": no contact: the force along the motion stayed below "
                << format_g(m.force ? *m.force : job.settings.max_force) << " N up to the target\n";
      return std::nullopt;
    }
    MoveGroupInterface& planner = group(m.component);
    const std::vector<double> values = planner.getCurrentJointValues();
    const std::vector<std::string>& names = planner.getActiveJoints();
    std::map<std::string, double> measured;
    for (std::size_t i = 0; i < names.size() && i < values.size(); ++i) measured[names[i]] = values[i];
    return measured;
  }

  /// Wait until every motion `component` has issued has finished (a getter, B6).
  void wait_for_component(Loc, const std::string& component) {
    std::unique_lock<std::mutex> lock(mutex_);
    close_open_group();
    auto last = last_issued_.find(component);
    if (last != last_issued_.end()) {
      const long id = last->second;
      wait(lock, [&] { return failure_ || stopping() || done_.count(id) > 0; });
    }
    if (failure_) throw *failure_;
    if (stopping()) throw StopRun{};
  }

  /// Wait until every queued motion has finished (locate, B5).
  void wait_for_all(Loc) {
    std::unique_lock<std::mutex> lock(mutex_);
    close_open_group();
    wait(lock, [this] { return failure_ || stopping() || static_cast<long>(done_.size()) == issued_; });
    if (failure_) throw *failure_;
    if (stopping()) throw StopRun{};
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

  /// The stamp shared by the motions that start together: set when the last of them is
  /// planned (now + start_lead); each waits for it (or for a failure, or Ctrl-C). The second
  /// value is the longest of their durations in a together step (else this one's).
  std::pair<rclcpp::Time, double> common_start(const std::string& component, long group, double duration) {
    std::unique_lock<std::mutex> lock(mutex_);
    starts_[group].planned.insert(component);
    starts_[group].longest = std::max(starts_[group].longest, duration);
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
    const double longest = start.together ? start.longest : duration;
    if (++start.taken >= start.expected.size()) starts_.erase(group);
    return {stamp, longest};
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
    std::function<bool()> finished;           // its result has arrived
  };

  template <typename Future>
  static std::function<bool()> arrived(const Future& future) {
    return [future] { return future.wait_for(std::chrono::seconds(0)) == std::future_status::ready; };
  }

  /// Cancel the goals of one motion (a contactMove that touched), not the others'.
  void cancel_goals(const std::vector<Sent>& sent) {
    std::vector<std::function<void()>> cancels;
    {
      std::lock_guard<std::mutex> lock(active_mutex_);
      for (const auto& s : sent) {
        auto found = active_.find(s.goal);
        if (found == active_.end()) continue;
        cancels.push_back(found->second);
        active_.erase(found);
      }
    }
    for (auto& cancel : cancels) cancel();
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
        sent.push_back(send_gripper(m, c, part, stamp, goal));
      } else {
        sent.push_back(send_joint_trajectory(m, c, part, goal));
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
  /// Wait for every controller's result: at most the trajectory's duration + start_lead +
  /// result_timeout_margin; on a failure or a timeout every active goal is cancelled. With a
  /// contact `monitor` (a contactMove): when the force reaches its threshold, this motion's
  /// goals are cancelled and the result is true (it touched); false: it reached its end.
  bool wait_results(const MotionEvent& m, const std::vector<Sent>& sent, double duration,
                    ContactMonitor* monitor = nullptr) {
    const double until = duration + start_lead_ + result_margin_;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(until);
    for (const auto& s : sent) {
      for (;;) {
        const double left = std::chrono::duration<double>(deadline - std::chrono::steady_clock::now()).count();
        if (monitor && monitor->reached()) {
          cancel_goals(sent);  // stop where it touched
          return true;
        }
        if (s.wait_result(monitor ? std::min(0.02, std::max(left, 0.0)) : std::max(left, 0.0))) break;
        if (monitor && left > 0.0 && !stopping() && !has_failed() && !s.finished()) continue;
        cancel_active();  // this motion's goals and every other component's
        stop_or_fail(m, "the controller '" + s.name + "' did not complete the motion");
      }
      forget(s.goal);
    }
    return monitor && monitor->reached();
  }

  Sent send_joint_trajectory(const MotionEvent& m, const ControllerSpec& c,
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
    return Sent{c.name, goal_id, [this, result, c](double seconds) {
      if (!wait_for(result, seconds)) return false;
      const TrajectoryClient::WrappedResult r = result.get();
      if (r.code != rclcpp_action::ResultCode::SUCCEEDED || !r.result ||
          r.result->error_code != FollowJointTrajectory::Result::SUCCESSFUL) {
        std::cerr << "rdsl: " << c.name << ": "
                  << (r.result ? r.result->error_string : std::string("no result")) << "\n";
        return false;
      }
      return true;
    }, arrived(result)};
  }

  /// A GripperActionController takes one position: the trajectory's last, sent at `stamp`.
  Sent send_gripper(const MotionEvent& m, const ControllerSpec& c,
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
    return Sent{c.name, goal_id, [this, result](double seconds) {
      if (!wait_for(result, seconds)) return false;
      const GripperClient::WrappedResult r = result.get();
      // a gripper that closes on an object stalls short of its goal: that is a success
      return r.code == rclcpp_action::ResultCode::SUCCEEDED && r.result &&
             (r.result->reached_goal || r.result->stalled);
    }, arrived(result)};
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
  double eef_step_ = kPathMaxStepM;
  // TOTG path_tolerance (rad, joint space) for moveVia: 1 mm / (sqrt(7) joints x 1 m reach)
  // bounds the TCP off a via by 1 mm for the library robots (docs/cpp_backend.md)
  static constexpr double kViaPathTolerance = 3e-4;
  double via_path_tolerance_ = kViaPathTolerance;
  std::chrono::steady_clock::time_point started_at_;
  std::unique_ptr<MoveItWorld> world_;
  std::mutex groups_mutex_;
  std::map<std::string, std::unique_ptr<MoveGroupInterface>> groups_;
  std::mutex plan_mutex_;  // one plan() at a time

  ScheduleState schedule_;  // the program thread only
  long issued_ = 0;
  std::map<std::string, Settings> settings_;  // the program thread writes, under mutex_
  std::optional<std::pair<std::string, std::string>> follow_;  // follower, master
  std::set<std::string> together_;
  long together_block_ = 0;
  std::map<std::string, long> together_steps_;  // component -> motions issued in the block
  std::map<std::string, long> together_groups_;  // "block:step" -> start group, under mutex_
  std::map<std::string, std::vector<long>> one_way_after_;  // component -> ids to wait for
  std::map<std::string, long> last_issued_;  // component -> its last motion (program thread)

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
  std::map<std::string, double> known_;  // joint -> where the finished motions left it
  std::map<std::string, bool> contacts_;  // C.contact(): did its last contactMove touch
  std::map<std::string, std::unique_ptr<ContactMonitor>> monitors_;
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
