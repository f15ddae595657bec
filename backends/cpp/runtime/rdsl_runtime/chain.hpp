// rdsl runtime: the kinematic chain of a component, as data (written by the generator).
//
// It is rdsl.robots.kinematics.KinematicChain, the pinocchio model that Python's
// ChainKinematics builds for the group: the group's joints in model order (fixed joints merged
// into the placements, every joint outside the group locked at its start value), each with
// its parent, kind, axis and placement in the parent joint's frame; the TCP frame; the limits,
// the restart seeds and the tuning of the inverse kinematics; and which joints the IK pulls
// toward the run's start state (those on the path to the TCP). kinematics.hpp computes with it.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace rdsl_rt {

struct ChainJoint {
  std::string name;
  int parent;                         // index of the parent joint in Chain::joints, -1: base
  bool prismatic;                     // else revolute
  std::array<double, 3> axis;         // unit, in the joint's own frame
  std::array<double, 9> rotation;     // placement in the parent joint's frame, row-major
  std::array<double, 3> translation;  // metres
};

struct Chain {
  std::vector<ChainJoint> joints;     // model order
  std::vector<int> jvector_to_model;  // JVector joint k is joints[jvector_to_model[k]]
  std::string tcp_link;
  int tcp_joint = -1;                 // the joint whose frame carries the TCP
  std::array<double, 9> tcp_rotation{};
  std::array<double, 3> tcp_translation{};
  std::vector<double> lower;          // JVector order, SI (+-infinity: unbounded)
  std::vector<double> upper;
  std::vector<std::vector<double>> restart_seeds;  // JVector order, tried in this order
  std::vector<bool> continuous;       // JVector order: unbounded revolute (no wrapping)
  std::vector<bool> rest_on_path;     // JVector order: pulled toward the start state
  int max_iterations = 80;
  double pull_gain = 0.02;
  double damping_gain = 0.01;
  double max_step = 1.0;
};

/// An SRDF end_effector: the gripper `group` and the chain carrying it (`parent_group`, ""
/// when the SRDF names none). B5: the first end effector naming a gripper gives its chain.
struct EndEffector {
  std::string group;
  std::string parent_group;
};

/// `rows` rows of `cols` numbers from a flat row-major array (the restart seeds are written
/// as one static array: data, not code, so the program compiles fast).
inline std::vector<std::vector<double>> rows_of(const double* data, std::size_t rows,
                                                std::size_t cols) {
  std::vector<std::vector<double>> out;
  for (std::size_t r = 0; r < rows; ++r) out.emplace_back(data + r * cols, data + (r + 1) * cols);
  return out;
}

}  // namespace rdsl_rt
