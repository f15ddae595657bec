// A test driver of the MoveIt executor's Part B entry points (rdsl_runtime/runtime.hpp:
// Executor), linked with a generated YuMi package's robot_description() and the simulated_ros
// double: it issues what a generated Part B program issues (until the code generator emits
// Part B, tests/backends/cpp/test_cpp_moveit_partb.py runs the executor through this).
// RDSL_SCENARIO picks the program; each line notes the rdsl statement it stands for.
#include <cstdlib>
#include <iostream>
#include <string>

#include "rdsl_runtime/kinematics.hpp"
#include "rdsl_runtime/moveit_executor.hpp"
#include "rdsl_runtime/program.hpp"

namespace {

using rdsl_rt::CVector;
using rdsl_rt::Loc;
using rdsl_rt::MotionEvent;

std::string scenario() {
  const char* s = std::getenv("RDSL_SCENARIO");
  return s ? s : "";
}

MotionEvent motion(const rdsl_rt::Runtime& rt, int line, const std::string& component,
                   const std::string& kind) {
  MotionEvent m;
  m.loc = Loc{line, 1};
  m.component = component;
  m.kind = kind;
  m.joints = rt.robot().joints_of(component);
  return m;
}

MotionEvent to(const rdsl_rt::Runtime& rt, int line, const std::string& component,
               const std::string& kind, const CVector& target) {
  MotionEvent m = motion(rt, line, component, kind);
  m.cartesian = target;
  m.written_cartesian = target;
  return m;
}

MotionEvent joints(const rdsl_rt::Runtime& rt, int line, const std::string& component,
                   const std::vector<double>& values) {
  MotionEvent m = motion(rt, line, component, "moveTo");
  m.joint_target = rdsl_rt::JVector{values};
  return m;
}

/// The left TCP with every joint at 0 (where the double's robot rests), base frame.
rdsl_rt::Pose left_tcp_at_rest(const rdsl_rt::RobotDescription& robot) {
  rdsl_rt::Pose p;
  rdsl_rt::ChainSolver(robot.chains.at("left_arm"))
      .fk(std::vector<double>(robot.joints_of("left_arm").size(), 0.0), p.position, p.rotation);
  return p;
}

void program(rdsl_rt::Runtime& rt) {
  rdsl_rt::Executor& ex = rt.executor();
  const std::string s = scenario();
  const CVector target{{0.35, 0.2, 0.3, 180, 0, 0}};
  if (s == "linear") {
    ex.setter(rdsl_rt::SetterEvent{Loc{1, 1}, "left_arm", "setSpeed", 0.5, std::nullopt});  // left_arm.setSpeed(0.5)
    ex.motion(to(rt, 2, "left_arm", "moveLinear", target));  // left_arm.moveLinear([0.35 0.2 0.3 180 0 0])
    MotionEvent relative = motion(rt, 3, "left_arm", "moveRelative");  // left_arm.moveRelative([0 0 0.05 0 0 0])
    relative.displacement = CVector{{0, 0, 0.05, 0, 0, 0}};
    relative.transformation = rdsl_rt::identity();
    ex.motion(relative);
  } else if (s == "arc") {
    MotionEvent arc = to(rt, 4, "left_arm", "moveArc", target);  // left_arm.moveArc(via, target)
    const rdsl_rt::Pose start = left_tcp_at_rest(rt.robot());
    const Eigen::Vector3d mid = 0.5 * (start.position + Eigen::Vector3d(0.35, 0.2, 0.3));
    const bool collinear = std::getenv("RDSL_COLLINEAR") != nullptr;
    arc.vias.push_back(CVector{{mid(0), mid(1), mid(2) + (collinear ? 0.0 : 0.1), 180, 0, 0}});
    ex.motion(arc);
  } else if (s == "contact") {
    MotionEvent c = to(rt, 5, "left_arm", "contactMove", target);  // left_arm.contactMove(target, 3)
    c.force = 3.0;
    ex.motion(c);
    ex.motion(to(rt, 6, "left_arm", "moveLinear", target));       // left_arm.moveLinear(target)
    ex.print(Loc{7, 1}, std::string("contact ") + (ex.contact(Loc{7, 7}, "left_arm") ? "true" : "false"));
  } else if (s == "locate") {
    const CVector where = ex.locate(Loc{8, 9}, "box1");  // CVector where = locate(box1)
    ex.print(Loc{9, 1}, "located " + rdsl_rt::describe(where));
  } else if (s == "grasp") {
    ex.motion(joints(rt, 10, "left_gripper", {0.0}));          // left_gripper.moveTo(<0 mm>)
    ex.print(Loc{11, 1}, std::string("holding ") + (ex.holding(Loc{11, 7}, "left_gripper") ? "true" : "false"));
    ex.motion(joints(rt, 12, "left_gripper", {0.025}));        // left_gripper.moveTo(<25 mm>)
    ex.print(Loc{13, 1}, std::string("holding ") + (ex.holding(Loc{13, 7}, "left_gripper") ? "true" : "false"));
  } else if (s == "follow") {
    ex.sync(Loc{14, 1}, {"right_arm", "left_arm"});             // right_arm follows left_arm {
    ex.follow_begin(Loc{14, 1}, "right_arm", "left_arm");
    ex.motion(to(rt, 15, "left_arm", "moveLinear", target));  //   left_arm.moveLinear(target)
    ex.follow_end(Loc{16, 1});                                 // }
    ex.sync(Loc{16, 1}, {"right_arm", "left_arm"});
  } else if (s == "together") {
    ex.sync(Loc{17, 1}, {"left_arm", "right_arm"});               // together [left_arm right_arm] {
    ex.together_begin(Loc{17, 1}, {"left_arm", "right_arm"});
    ex.motion(joints(rt, 18, "left_arm", {0, -130, 30, 0, 40, 0, 0}));  // a long joint motion
    MotionEvent arc = to(rt, 19, "right_arm", "moveArc", CVector{{0.35, -0.2, 0.3, 180, 0, 0}});
    arc.vias.push_back(CVector{{0.45, -0.1, 0.4, 180, 0, 0}});  // a long arc (many waypoints)
    ex.motion(arc);
    ex.motion(joints(rt, 20, "left_arm", {10, -120, 30, 0, 40, 0, 0}));  // step 2: both short
    ex.motion(joints(rt, 21, "right_arm", {10, -120, 30, 0, 40, 0, 0}));
    ex.together_end(Loc{20, 1});
    ex.sync(Loc{20, 1}, {"left_arm", "right_arm"});
  } else if (s == "oneway") {
    ex.motion(joints(rt, 22, "left_arm", {0, -130, 30, 0, 40, 0, 0}));   // left_arm.moveTo(a)
    ex.sync_after(Loc{23, 1}, {"right_arm"}, {"left_arm"});              // sync [right_arm] after [left_arm]
    ex.motion(joints(rt, 24, "right_arm", {0, -130, 30, 0, 40, 0, 0}));  // right_arm.moveTo(a)
    ex.motion(joints(rt, 25, "left_arm", {10, -120, 30, 0, 40, 0, 0}));  // left_arm.moveTo(b): not held
  }
}

}  // namespace

int main(int argc, char** argv) {
  rdsl_rt::RobotDescription robot = rdsl_generated::robot_description();
  if (scenario() == "grasp" || scenario() == "locate") {
    // box1 around the left TCP at rest (box1 = box([...], 0.04, 0.04, 0.04)), a fixed table
    const rdsl_rt::Pose tcp = left_tcp_at_rest(robot);
    robot.objects.push_back(rdsl_rt::ObjectSpec{"box1", "box", false,
                                                CVector{{tcp.position(0), tcp.position(1), tcp.position(2), 0, 0, 0}},
                                                {0.04, 0.04, 0.04}});
    robot.objects.push_back(rdsl_rt::ObjectSpec{"table", "cylinder", true, CVector{{0.4, 0, -0.05, 0, 0, 0}},
                                                {0.3, 0.1}});
  }
  return rdsl_rt::moveit_main(argc, argv, robot, program);
}
