// The test driver of the C++ Part B geometry (tests/backends/cpp/test_cpp_geometry.py).
//
// Reads one case per line from stdin (whitespace-separated tokens; the grammar is
// geometry_cases.py's writers) and prints one answer line per case: numbers as %.17g, an
// error as `error CODE<TAB>MESSAGE`. `robots.hpp` (written by the test) defines
// `rdsl_rt::RobotDescription description_of(const std::string& robot)`.
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "rdsl_runtime/motions.hpp"
#include "robots.hpp"

namespace {

using namespace rdsl_rt;

struct Reader {
  std::istringstream in;
  explicit Reader(const std::string& line) : in(line) {}
  std::string word() {
    std::string w;
    in >> w;
    return w;
  }
  double number() { return std::strtod(word().c_str(), nullptr); }  // subnormals too
  std::size_t count() { return static_cast<std::size_t>(std::stoul(word())); }
  Matrix4 matrix() {
    Matrix4 m;
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 4; ++j) m(i, j) = number();
    }
    return m;
  }
  Eigen::Vector3d point() {
    const double x = number(), y = number(), z = number();
    return Eigen::Vector3d(x, y, z);
  }
  CVector cvector() {
    CVector v;
    for (double& x : v.values) x = number();
    return v;
  }
  std::optional<CVector> maybe_cvector() {
    const std::string w = word();
    if (w == "-") return std::nullopt;
    CVector v;
    v.values[0] = std::stod(w);
    for (std::size_t i = 1; i < 6; ++i) v.values[i] = number();
    return v;
  }
  std::optional<Matrix4> maybe_matrix() {
    const std::string w = word();
    if (w == "-") return std::nullopt;
    Matrix4 m;
    m(0, 0) = std::stod(w);
    for (int k = 1; k < 16; ++k) m(k / 4, k % 4) = number();
    return m;
  }
  JointValues values() {
    JointValues q(count());
    for (double& x : q) x = number();
    return q;
  }
  WorldObject object() {
    WorldObject o;
    o.name = word();
    o.cylinder = word() == "1";
    o.size.resize(count());
    for (double& x : o.size) x = number();
    o.fixed = word() == "1";
    o.pose = matrix();
    return o;
  }
  std::vector<WorldObject> objects() {
    std::vector<WorldObject> out(count());
    for (WorldObject& o : out) o = object();
    return out;
  }
  std::vector<HeldObject> held() {
    std::vector<HeldObject> out(count());
    for (HeldObject& h : out) {
      h.object = object();
      h.relative = matrix();
    }
    return out;
  }
  CartesianPath path() {
    const std::string kind = word();
    const Matrix4 start = matrix(), end = matrix();
    if (kind == "arc") return arc_path(start, point(), end);
    return straight_path(start, end);
  }
  PathRequest request(const RobotDescription& robot) {
    PathRequest r;
    r.component = word();
    r.kind = word();
    r.joints = robot.joints_of(r.component);
    r.start_joints.resize(count());
    for (auto& v : r.start_joints) {
      const std::string w = word();
      if (w != "none") v = std::stod(w);
    }
    r.target = maybe_cvector();
    r.vias.resize(count());
    for (CVector& v : r.vias) v = cvector();
    r.tool = maybe_cvector();
    if (word() == "T") {
      Transformation t;
      t.scale = number();
      for (int i = 0; i < 9; ++i) t.orthogonal(i / 3, i % 3) = number();
      for (int i = 0; i < 3; ++i) t.translation[i] = number();
      for (int i = 0; i < 9; ++i) t.right(i / 3, i % 3) = number();
      r.transformation = t;
    }
    r.obstacles = objects();
    r.held = held();
    r.master_path.resize(count());
    for (Matrix4& m : r.master_path) m = matrix();
    r.offset = maybe_matrix();
    return r;
  }
};

struct Writer {
  std::string text;
  void word(const std::string& w) { text += w + " "; }
  void number(double x) {
    char buffer[40];
    std::snprintf(buffer, sizeof buffer, "%.17g ", x);
    text += buffer;
  }
  void size(std::size_t n) { word(std::to_string(n)); }
  void values(const JointValues& q) {
    size(q.size());
    for (double x : q) number(x);
  }
  void matrix(const Matrix4& m) {
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 4; ++j) number(m(i, j));
    }
  }
  void matrices(const std::vector<Matrix4>& ms) {
    size(ms.size());
    for (const Matrix4& m : ms) matrix(m);
  }
  void hit(const std::optional<ContactHit>& h) {
    if (!h) {
      word("-");
      return;
    }
    number(h->fraction);
    for (int i = 0; i < 3; ++i) number(h->point[i]);
    word(h->object);
    word(h->by);
  }
};

std::string answer(const std::string& line, std::unique_ptr<RobotDescription>& robot,
                   std::unique_ptr<CartesianSolver>& solver) {
  Reader in(line);
  Writer out;
  const std::string command = in.word();
  if (command == "robot") {
    solver.reset();
    robot = std::make_unique<RobotDescription>(description_of(in.word()));
    solver = std::make_unique<CartesianSolver>(*robot, robot->start_joints);
    return "ok";
  }
  if (command == "fk") {
    const std::string component = in.word();
    const JointValues q = in.values();
    const std::optional<CVector> tool = in.maybe_cvector();
    out.matrix(*solver->tcp_pose(component, q, tool));
  } else if (command == "ik") {
    const std::string component = in.word();
    const Matrix4 target = in.matrix();
    const JointValues seed = in.values();
    const JointValues rest = in.values();
    const IkResult result = solver->kinematics(component).ik(
        position_of(target), target.block<3, 3>(0, 0), seed, rest);
    out.values(result.q);
    out.number(result.position_error);
    out.number(result.orientation_error);
    out.word(result.ok ? "1" : "0");
  } else if (command == "solve") {
    const PathRequest request = in.request(*robot);
    const JointValues start = solver->start_of(request);
    const JointValues q = solver->solve(request, *request.target, start);
    out.values(q);
    const JointMotionPath path = solver->joint_motion(request, start, q);
    out.size(path.joint_path.size());
    for (const JointValues& q : path.joint_path) out.values(q);
    out.matrices(path.tcp_path ? *path.tcp_path : std::vector<Matrix4>{});
  } else if (command == "jointmotion") {
    const PathRequest request = in.request(*robot);
    const JointValues end = in.values();
    const JointMotionPath path = solver->joint_motion(request, solver->start_of(request), end);
    out.size(path.joint_path.size());
    for (const JointValues& q : path.joint_path) out.values(q);
    out.word(path.tcp_path ? "tcp" : "notcp");
    out.matrices(path.tcp_path ? *path.tcp_path : std::vector<Matrix4>{});
  } else if (command == "plan") {
    const PathPlan plan = solver->plan_path(in.request(*robot));
    out.values(plan.joints);
    out.matrix(plan.pose);
    out.size(plan.joint_path.size());
    for (const JointValues& q : plan.joint_path) out.values(q);
    out.matrices(plan.tcp_path);
    out.number(plan.length);
    out.hit(plan.contact);
    out.size(plan.via_poses.size());
    for (const Pose6& p : plan.via_poses) {
      for (double x : p) out.number(x);
    }
    out.word(plan.approach ? "1" : "0");
  } else if (command == "path") {
    const CartesianPath path = in.path();
    const std::vector<double> fractions = sample_fractions(path);
    out.size(fractions.size());
    for (double s : fractions) {
      out.number(s);
      out.matrix(path.pose_at(s));
    }
    out.number(path.length());
    out.number(path.rotation());
  } else if (command == "contact") {
    const CartesianPath path = in.path();
    const std::vector<WorldObject> obstacles = in.objects();
    const std::vector<HeldObject> held = in.held();
    const std::string method = in.word();
    out.hit(first_contact(path, obstacles, held, {},
                          method == "sampled" ? ContactMethod::Sampled : ContactMethod::Auto));
  } else if (command == "grasp") {
    const std::vector<WorldObject> objects = in.objects();
    const Eigen::Vector3d point = in.point();
    const auto name = grasp_target(objects, point);
    out.word(name ? *name : "-");
    for (const WorldObject& o : objects) out.word(contains_point(o, point) ? "1" : "0");
  } else if (command == "repr") {
    for (std::size_t k = in.count(); k > 0; --k) out.word(python_repr(in.number()));
  } else if (command == "scene") {
    // objects, then operations until "end"; after each: every object's pose and holders
    Scene scene(in.objects());
    for (std::string op = in.word(); op != "end"; op = in.word()) {
      const std::string gripper = in.word();
      if (op == "grasp") {
        const Matrix4 tcp = in.matrix();
        const auto name = scene.grasp_target(position_of(tcp), gripper);
        out.word(name ? *name : "-");
        if (name) scene.grasp(gripper, *name, tcp);
      } else if (op == "carry") {
        out.size(scene.carry(gripper, in.matrix()).size());
      } else if (op == "release") {
        std::map<std::string, Matrix4> tcps;
        for (std::size_t k = in.count(); k > 0; --k) {
          const std::string holder = in.word();
          tcps[holder] = in.matrix();
        }
        for (const auto& [name, now] : scene.release(
                 gripper, [&tcps](const std::string& h) { return tcps.at(h); })) {
          out.word(name + "->" + (now.empty() ? "-" : now));
        }
      } else if (op == "world") {  // a contactMove's obstacles and held objects
        const std::optional<Matrix4> tcp = in.maybe_matrix();
        std::vector<WorldObject> obstacles;
        std::vector<HeldObject> held;
        scene.obstacles_and_held(gripper == "-" ? "" : gripper, tcp, obstacles, held);
        out.size(obstacles.size());
        for (const WorldObject& o : obstacles) out.word(o.name);
        out.size(held.size());
        for (const HeldObject& h : held) {
          out.word(h.object.name);
          out.matrix(h.relative);
        }
      }
      out.word("|");
      for (const SceneObject& o : scene.objects()) {
        out.matrix(o.object.pose);
        out.size(o.holders.size());
        for (const std::string& h : o.holders) out.word(h);
      }
      out.word("|");
    }
  } else {
    return "error internal\tunknown command " + command;
  }
  return out.text;
}

}  // namespace

int main() {
  std::unique_ptr<RobotDescription> robot;
  std::unique_ptr<CartesianSolver> solver;
  std::string line;
  while (std::getline(std::cin, line)) {
    if (line.empty()) continue;
    try {
      std::cout << answer(line, robot, solver) << "\n";
    } catch (const PlanningError& err) {
      std::cout << "error " << err.code << "\t" << err.message << "\n";
    }
  }
  return 0;
}
