// A test driver of the MoveIt executor's Part B entry points, linked with a generated YuMi
// package's robot_description() and the simulated_ros double: small programs written as the
// code generator writes them (calls of rdsl_rt::Runtime; each line notes the rdsl statement it
// stands for), so each test steers one path of the executor exactly (the double's fractions,
// wrenches, TF frames and delays). RDSL_SCENARIO picks the program.
#include <cstdlib>
#include <iostream>
#include <string>

#include "rdsl_runtime/kinematics.hpp"
#include "rdsl_runtime/moveit_executor.hpp"
#include "rdsl_runtime/program.hpp"

namespace {

using rdsl_rt::CVector;
using rdsl_rt::Loc;

std::string scenario() {
  const char* s = std::getenv("RDSL_SCENARIO");
  return s ? s : "";
}

rdsl_rt::JVector jv(std::vector<double> values) { return rdsl_rt::JVector{std::move(values)}; }

/// The left TCP with every joint at 0 (where the double's robot rests), base frame.
rdsl_rt::Pose left_tcp_at_rest(const rdsl_rt::RobotDescription& robot) {
  rdsl_rt::Pose p;
  rdsl_rt::ChainSolver(robot.chains.at("left_arm"))
      .fk(std::vector<double>(robot.joints_of("left_arm").size(), 0.0), p.position, p.rotation);
  return p;
}

void program(rdsl_rt::Runtime& rt) {
  const std::string s = scenario();
  const CVector target{{0.35, 0.2, 0.3, 180, 0, 0}};
  if (s == "grasp" || s == "locate") {
    // Object box1 = box([the left TCP at rest], 0.04, 0.04, 0.04); a fixed table
    const rdsl_rt::Pose tcp = left_tcp_at_rest(rt.robot());
    rt.objects({rdsl_rt::ObjectSpec{"box1", "box", false,
                                    CVector{{tcp.position(0), tcp.position(1), tcp.position(2), 0, 0, 0}},
                                    {0.04, 0.04, 0.04}, Loc{1, 1}},
                rdsl_rt::ObjectSpec{"table", "cylinder", true, CVector{{0.4, 0, -0.05, 0, 0, 0}},
                                    {0.3, 0.1}, Loc{2, 1}}});
  }
  if (s == "linear") {
    rt.set_speed(Loc{1, 18}, "left_arm", 0.5);                  // left_arm.setSpeed(0.5)
    rt.move_linear(Loc{2, 1}, "left_arm", target);              // left_arm.moveLinear([0.35 0.2 0.3 180 0 0])
    rt.move_relative(Loc{3, 1}, "left_arm", CVector{{0, 0, 0.05, 0, 0, 0}});  // left_arm.moveRelative([0 0 0.05 0 0 0])
  } else if (s == "arc") {
    const rdsl_rt::Pose start = left_tcp_at_rest(rt.robot());
    const Eigen::Vector3d mid = 0.5 * (start.position + Eigen::Vector3d(0.35, 0.2, 0.3));
    const bool collinear = std::getenv("RDSL_COLLINEAR") != nullptr;
    rt.move_arc(Loc{4, 1}, "left_arm", CVector{{mid(0), mid(1), mid(2) + (collinear ? 0.0 : 0.1), 180, 0, 0}},
                target);                                         // left_arm.moveArc(via, target)
  } else if (s == "via") {
    rt.set_speed(Loc{30, 1}, "left_arm", 0.5);  // left_arm.setSpeed(0.5)
    rt.move_via(Loc{31, 1}, "left_arm", {CVector{{0.3, 0.1, 0.4, 180, 0, 0}}, CVector{{0.4, 0.1, 0.35, 180, 0, 0}}},
                target);                       // left_arm.moveVia([[via1] [via2]], target)
  } else if (s == "contact") {
    rt.contact_move(Loc{5, 1}, "left_arm", target, Loc{5, 40}, 3.0);  // left_arm.contactMove(target, 3)
    rt.move_linear(Loc{6, 1}, "left_arm", target);                    // left_arm.moveLinear(target)
    rt.print(Loc{7, 1}, std::string("contact ") + (rt.contact(Loc{7, 7}, "left_arm") ? "true" : "false"));
  } else if (s == "locate") {
    const CVector where = rt.locate(Loc{8, 9}, rdsl_rt::Object{"box1"});  // CVector where = locate(box1)
    rt.print(Loc{9, 1}, "located " + rdsl_rt::describe(where));
  } else if (s == "grasp") {
    rt.move_to(Loc{10, 1}, "left_gripper", jv({0.0}));     // left_gripper.moveTo(<0 mm>)
    rt.print(Loc{11, 1}, std::string("holding ") + (rt.holding(Loc{11, 7}, "left_gripper") ? "true" : "false"));
    rt.move_to(Loc{12, 1}, "left_gripper", jv({0.025}));   // left_gripper.moveTo(<25 mm>)
    rt.print(Loc{13, 1}, std::string("holding ") + (rt.holding(Loc{13, 7}, "left_gripper") ? "true" : "false"));
  } else if (s == "follow") {
    rdsl_rt::BlockScope follows(rt, Loc{14, 1}, "follows", {"right_arm", "left_arm"});  // right_arm follows left_arm {
    rt.move_linear(Loc{15, 1}, "left_arm", target);        //   left_arm.moveLinear(target)
  } else if (s == "together") {
    rdsl_rt::BlockScope together(rt, Loc{17, 1}, "together", {"left_arm", "right_arm"});  // together [left_arm right_arm] {
    rt.move_to(Loc{18, 1}, "left_arm", jv({0, -130, 30, 0, 40, 0, 0}));  // a short joint motion
    rt.move_arc(Loc{19, 1}, "right_arm", CVector{{0.45, -0.1, 0.4, 180, 0, 0}},
                CVector{{0.35, -0.2, 0.3, 180, 0, 0}});                   // a long arc (many waypoints)
    rt.move_to(Loc{20, 1}, "left_arm", jv({10, -120, 30, 0, 40, 0, 0}));  // step 2: both short
    rt.move_to(Loc{21, 1}, "right_arm", jv({10, -120, 30, 0, 40, 0, 0}));
  } else if (s == "uneven") {
    rdsl_rt::BlockScope together(rt, Loc{26, 1}, "together", {"left_arm", "right_arm"});  // together [left_arm right_arm] {
    rt.move_to(Loc{27, 1}, "left_arm", jv({0, -130, 30, 0, 40, 0, 0}));
    rt.move_to(Loc{28, 1}, "left_arm", jv({10, -120, 30, 0, 40, 0, 0}));
    rt.move_to(Loc{29, 1}, "right_arm", jv({0, -130, 30, 0, 40, 0, 0}));
  } else if (s == "oneway") {
    rt.move_to(Loc{22, 1}, "left_arm", jv({0, -130, 30, 0, 40, 0, 0}));   // left_arm.moveTo(a)
    rt.sync(Loc{23, 1}, {"right_arm"}, {"left_arm"});                     // sync [right_arm] after [left_arm]
    rt.move_to(Loc{24, 1}, "right_arm", jv({0, -130, 30, 0, 40, 0, 0}));  // right_arm.moveTo(a)
    rt.move_to(Loc{25, 1}, "left_arm", jv({10, -120, 30, 0, 40, 0, 0}));  // left_arm.moveTo(b): not held
  }
}

}  // namespace

int main(int argc, char** argv) {
  const rdsl_rt::RobotDescription robot = rdsl_generated::robot_description();
  return rdsl_rt::moveit_main(argc, argv, robot, program);
}
