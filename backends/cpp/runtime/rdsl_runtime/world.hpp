// rdsl runtime: the trace model's world (docs/language.md B5): objects, grasping, contact.
//
// Ports of rdsl.backends.world.objects (every object is its bounding box: contains_point,
// grasp_target with its tie rule), rdsl.backends.world.contact (first_contact: where a TCP
// path first touches an object, by the slab method / the separating-axis theorem over time
// where that is exact, else by samples and bisection) and rdsl.backends.trace.scene (who holds
// what, carried poses). The same names, constants and decisions, so grasp decisions and
// contact points agree with the Python trace model (tests/backends/cpp/test_cpp_geometry.py).
// Units: metres; poses 4x4 in the robot's base frame. A change there is a change here.
#pragma once

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "rdsl_runtime/paths.hpp"
#include "rdsl_runtime/poses.hpp"

namespace rdsl_rt {

constexpr double kTieM = 1e-9;                  // centres this much equally near: a tie
constexpr double kContactToleranceM = 1e-5;     // contact found within 0.01 mm (B5)
constexpr double kBisectionPrecisionM = 1e-6;   // the sampled test bisects to this travel
constexpr double kAtStartM = 1e-9;              // a touch this near a path's start: at it
constexpr double kSampledStepM = 1e-3;          // the sampled test's samples: 1 mm ...
constexpr double kSampledAngleRad = 0.5 * (kPi / 180.0);  // ... and 0.5 degree apart
constexpr double kParallel = 1e-9;  // a cross axis shorter than this: parallel edges, skipped

/// One object of the world: `name` (its variable's), `cylinder` (else a box), `size`
/// ((sx, sy, sz) full extents of a box, (radius, height) of a cylinder; metres), `fixed` (a
/// part of the scene that never moves), `pose` (4x4: centre and axes).
struct WorldObject {
  std::string name;
  bool cylinder = false;
  std::vector<double> size;
  bool fixed = false;
  Matrix4 pose = Matrix4::Identity();
};

/// An object as declared: `pose` is the declared CVector (metres, degrees).
inline WorldObject object_from_decl(const std::string& name, bool cylinder,
                                    const std::vector<double>& size, bool fixed,
                                    const CVector& pose) {
  return WorldObject{name, cylinder, size, fixed, cvector_to_matrix(pose)};
}

/// Half the extents of the object's bounding box along its own axes: a cylinder of radius r
/// and height h (axis z) has the box 2r x 2r x h.
inline Eigen::Vector3d half_extents(const WorldObject& obj) {
  if (obj.cylinder) return Eigen::Vector3d(obj.size[0], obj.size[0], 0.5 * obj.size[1]);
  return Eigen::Vector3d(0.5 * obj.size[0], 0.5 * obj.size[1], 0.5 * obj.size[2]);
}

/// A base-frame point (m) in the object's frame (centre at the origin).
inline Eigen::Vector3d local_point(const WorldObject& obj, const Eigen::Vector3d& point) {
  const Eigen::Vector3d delta = point - position_of(obj.pose);
  return obj.pose.block<3, 3>(0, 0).transpose() * delta;
}

/// Whether the point (m) lies in the object's box grown by `tolerance`; the surface is inside.
inline bool contains_point(const WorldObject& obj, const Eigen::Vector3d& point,
                           double tolerance = 0.0) {
  const Eigen::Vector3d local = local_point(obj, point), half = half_extents(obj);
  for (int i = 0; i < 3; ++i) {
    if (!(std::abs(local[i]) <= half[i] + tolerance)) return false;
  }
  return true;
}

/// The name of the movable object a closing gripper with its TCP at `tcp_point` grasps, or
/// none (B5: the TCP inside the object's box). Ties: the nearest centre; of centres equally
/// near (within kTieM), the first in `objects` (declaration order).
inline std::optional<std::string> grasp_target(const std::vector<WorldObject>& objects,
                                               const Eigen::Vector3d& tcp_point) {
  std::vector<std::pair<double, const std::string*>> candidates;
  for (const WorldObject& obj : objects) {
    if (!obj.fixed && contains_point(obj, tcp_point)) {
      candidates.emplace_back((position_of(obj.pose) - tcp_point).norm(), &obj.name);
    }
  }
  if (candidates.empty()) return std::nullopt;
  double nearest = candidates[0].first;
  for (const auto& c : candidates) nearest = std::min(nearest, c.first);
  for (const auto& c : candidates) {
    if (c.first <= nearest + kTieM) return *c.second;
  }
  return std::nullopt;  // not reached
}

/// An object the chain holds and its pose relative to the TCP (4x4).
struct HeldObject {
  WorldObject object;
  Matrix4 relative = Matrix4::Identity();
};

/// The first touch along a path: its path `fraction`, the contact `point` (on the obstacle's
/// surface, metres), the `object` touched and what touched it (`by`: "tcp" or the held
/// object's name).
struct ContactHit {
  double fraction = 0.0;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  std::string object;
  std::string by;
};

/// How first_contact tests (Python's `method`): exact where it can be, else sampled; always
/// sampled; exact or std::invalid_argument.
enum class ContactMethod { Auto, Exact, Sampled };

namespace world_detail {

/// What moves with the TCP: the TCP point (`point`) or a held box at `relative` (TCP frame).
struct Body {
  std::string name;
  bool point = true;
  Matrix4 relative = Matrix4::Identity();
  Eigen::Vector3d half = Eigen::Vector3d::Zero();
};

/// The separating axes, one per row (contact.py _axes).
using Axes = std::vector<Eigen::Vector3d>;

inline void box_at(const Body& body, const Matrix4& tcp, Eigen::Matrix3d& rotation,
                   Eigen::Vector3d& centre) {
  if (body.point) {
    rotation = Eigen::Matrix3d::Identity();
    centre = position_of(tcp);
    return;
  }
  const Matrix4 pose = tcp * body.relative;
  rotation = pose.block<3, 3>(0, 0);
  centre = position_of(pose);
}

inline Axes axes_of(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b, bool point) {
  Axes axes;
  for (int j = 0; j < 3; ++j) axes.push_back(b.col(j));
  if (point) return axes;
  for (int j = 0; j < 3; ++j) axes.push_back(a.col(j));
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const Eigen::Vector3d c = a.col(i).cross(b.col(j));
      const double norm = c.norm();
      if (norm > kParallel) axes.push_back(c / norm);
    }
  }
  return axes;
}

/// Per axis: the sum of the two boxes' half widths along it (contact.py _reaches).
inline std::vector<double> reaches(const Body& body, const Eigen::Matrix3d& a,
                                   const Eigen::Matrix3d& b, const Eigen::Vector3d& hb,
                                   const Axes& axes) {
  std::vector<double> out;
  for (const Eigen::Vector3d& axis : axes) {
    double r = 0.0;
    for (int j = 0; j < 3; ++j) r += std::abs(axis.dot(b.col(j))) * hb[j];
    if (!body.point) {
      double s = 0.0;
      for (int j = 0; j < 3; ++j) s += std::abs(axis.dot(a.col(j))) * body.half[j];
      r = r + s;
    }
    out.push_back(r);
  }
  return out;
}

inline bool overlaps(const Body& body, const Matrix4& tcp, const WorldObject& obstacle) {
  Eigen::Matrix3d a;
  Eigen::Vector3d ca;
  box_at(body, tcp, a, ca);
  const Eigen::Matrix3d b = obstacle.pose.block<3, 3>(0, 0);
  const Eigen::Vector3d cb = position_of(obstacle.pose), hb = half_extents(obstacle);
  const Eigen::Vector3d delta = ca - cb;
  if (delta.norm() > hb.norm() + body.half.norm()) return false;  // bounding spheres apart
  const Axes axes = axes_of(a, b, body.point);
  const std::vector<double> reach = reaches(body, a, b, hb, axes);
  for (std::size_t k = 0; k < axes.size(); ++k) {
    if (!(std::abs(axes[k].dot(delta)) <= reach[k])) return false;
  }
  return true;
}

/// The interval of fractions in [0, 1] where the body touches the obstacle, for a straight
/// path with constant orientation (or the TCP point on any straight path); false: none.
inline bool exact_interval(const Body& body, const CartesianPath& path,
                           const WorldObject& obstacle, double& lo, double& hi) {
  Eigen::Matrix3d a, unused;
  Eigen::Vector3d c0, c1;
  box_at(body, path.pose_at(0.0), a, c0);
  box_at(body, path.pose_at(1.0), unused, c1);
  const Eigen::Matrix3d b = obstacle.pose.block<3, 3>(0, 0);
  const Eigen::Vector3d cb = position_of(obstacle.pose);
  const Axes axes = axes_of(a, b, body.point);
  const std::vector<double> reach = reaches(body, a, b, half_extents(obstacle), axes);
  const Eigen::Vector3d from = c0 - cb, along = c1 - c0;
  lo = 0.0;
  hi = 1.0;
  for (std::size_t k = 0; k < axes.size(); ++k) {
    const double r = reach[k], f = axes[k].dot(from), d = axes[k].dot(along);
    if (std::abs(d) < 1e-15) {
      if (std::abs(f) > r) return false;
      continue;
    }
    double t1 = (-r - f) / d, t2 = (r - f) / d;
    if (t2 < t1) std::swap(t1, t2);
    lo = std::max(lo, t1);
    hi = std::min(hi, t2);
    if (lo > hi) return false;
  }
  return true;
}

/// The point of a box nearest `point` (m).
inline Eigen::Vector3d project(const Eigen::Vector3d& point, const Eigen::Matrix3d& rotation,
                               const Eigen::Vector3d& centre, const Eigen::Vector3d& half) {
  const Eigen::Vector3d delta = point - centre;
  Eigen::Vector3d local = rotation.transpose() * delta;
  for (int i = 0; i < 3; ++i) local[i] = std::min(std::max(local[i], -half[i]), half[i]);
  const Eigen::Vector3d turned = rotation * local;
  return centre + turned;
}

/// A point where the body at `tcp` touches the obstacle: on the obstacle's box, and (as
/// nearly as alternating projections find) on the body.
inline Eigen::Vector3d contact_point(const Body& body, const Matrix4& tcp,
                                     const WorldObject& obstacle) {
  const Eigen::Matrix3d b = obstacle.pose.block<3, 3>(0, 0);
  const Eigen::Vector3d cb = position_of(obstacle.pose), hb = half_extents(obstacle);
  Eigen::Matrix3d a;
  Eigen::Vector3d ca;
  box_at(body, tcp, a, ca);
  if (body.point) return project(ca, b, cb, hb);
  Eigen::Vector3d x = ca;
  for (int i = 0; i < 64; ++i) x = project(project(x, b, cb, hb), a, ca, body.half);
  return project(x, b, cb, hb);
}

/// How far a point of the body lies from the TCP at most (m): its turning radius.
inline double turning_radius(const Body& body) {
  if (body.point) return 0.0;
  return position_of(body.relative).norm() + body.half.norm();
}

/// The first fraction where the body touches the obstacle, by samples and bisection; none
/// when it touches at the start (ignored) or at no sample.
inline std::optional<double> sampled(const Body& body, const CartesianPath& path,
                                     const WorldObject& obstacle,
                                     const std::vector<double>& fractions) {
  if (overlaps(body, path.pose_at(fractions[0]), obstacle)) return std::nullopt;
  const double travel = path.length() + path.rotation() * turning_radius(body);
  for (std::size_t k = 0; k + 1 < fractions.size(); ++k) {
    if (!overlaps(body, path.pose_at(fractions[k + 1]), obstacle)) continue;
    double lo = fractions[k], hi = fractions[k + 1];
    while ((hi - lo) * travel > kBisectionPrecisionM && hi - lo > 1e-15) {
      const double mid = 0.5 * (lo + hi);
      if (overlaps(body, path.pose_at(mid), obstacle)) {
        hi = mid;
      } else {
        lo = mid;
      }
    }
    return hi;
  }
  return std::nullopt;
}

inline Body held_body(const HeldObject& held) {
  return Body{held.object.name, false, held.relative, half_extents(held.object)};
}

}  // namespace world_detail

/// Whether, with the TCP at `tcp`, the TCP point (`held` nullptr) or the held object's box
/// touches the obstacle's box (touching surfaces included).
inline bool touches(const WorldObject& obstacle, const Matrix4& tcp,
                    const HeldObject* held = nullptr) {
  const world_detail::Body body =
      held == nullptr ? world_detail::Body{"tcp"} : world_detail::held_body(*held);
  return world_detail::overlaps(body, tcp, obstacle);
}

/// The first touch along the TCP `path` of the TCP point or a held object's box with an
/// obstacle's box, or none (contact.py first_contact). `held`: the chain's held objects with
/// their poses relative to the TCP (never obstacles); `fractions`: the sampled test's samples
/// (empty: 1 mm and 0.5 degree apart). Ties go to the first obstacle, the TCP point first.
inline std::optional<ContactHit> first_contact(const CartesianPath& path,
                                               const std::vector<WorldObject>& obstacles,
                                               const std::vector<HeldObject>& held = {},
                                               std::vector<double> fractions = {},
                                               ContactMethod method = ContactMethod::Auto) {
  std::vector<world_detail::Body> bodies{world_detail::Body{"tcp"}};
  for (const HeldObject& h : held) bodies.push_back(world_detail::held_body(h));
  const bool straight = !path.arc;
  if (fractions.empty()) fractions = sample_fractions(path, kSampledStepM, kSampledAngleRad);
  std::optional<ContactHit> best;
  for (const WorldObject& obstacle : obstacles) {
    bool is_held = false;
    for (const HeldObject& h : held) is_held = is_held || h.object.name == obstacle.name;
    if (is_held) continue;
    for (const world_detail::Body& body : bodies) {
      const bool exact = straight && (body.point || path.constant_orientation());
      if (method == ContactMethod::Exact && !exact) {
        throw std::invalid_argument(
            "the exact contact test needs a straight path whose orientation is constant (or "
            "the TCP point alone)");
      }
      std::optional<double> s;
      if (exact && method != ContactMethod::Sampled) {
        double lo = 0.0, hi = 0.0;
        if (world_detail::exact_interval(body, path, obstacle, lo, hi) &&
            lo * path.length() > kAtStartM) {
          s = lo;
        }
      } else {
        s = world_detail::sampled(body, path, obstacle, fractions);
      }
      if (s && (!best || *s < best->fraction)) {
        best = ContactHit{*s, world_detail::contact_point(body, path.pose_at(*s), obstacle),
                          obstacle.name, body.name};
      }
    }
  }
  return best;
}

// --- the scene of a run (rdsl.backends.trace.scene) --------------------------------------

/// An object during a run: as declared (`initial`), where it is now, its holders (the
/// attached one first) and its pose relative to the attached holder's TCP.
struct SceneObject {
  WorldObject object;  // `object.pose` is its current pose
  Matrix4 initial = Matrix4::Identity();
  std::vector<std::string> holders;
  std::optional<Matrix4> offset;
};

/// The trace model's world during a run (scene.py): object poses and who holds what. Objects
/// are kept in declaration order (the order of every answer and of the trace).
class Scene {
 public:
  Scene() = default;
  explicit Scene(const std::vector<WorldObject>& declared) {
    for (const WorldObject& o : declared) objects_.push_back(SceneObject{o, o.pose, {}, {}});
  }

  const std::vector<SceneObject>& objects() const { return objects_; }
  bool empty() const { return objects_.empty(); }

  /// The object's current pose; none for an unknown name.
  std::optional<Matrix4> pose(const std::string& name) const {
    const SceneObject* o = find(name);
    if (o == nullptr) return std::nullopt;
    return o->object.pose;
  }

  /// The movable object a closing `gripper` with its TCP at `point` grasps, among those it
  /// does not hold yet (B5).
  std::optional<std::string> grasp_target(const Eigen::Vector3d& point,
                                          const std::string& gripper) const {
    std::vector<WorldObject> candidates;
    for (const SceneObject& o : objects_) {
      if (!holds(o, gripper)) candidates.push_back(o.object);
    }
    return rdsl_rt::grasp_target(candidates, point);
  }

  /// For a contactMove of the chain carrying `gripper` (empty: none) with its TCP at `tcp`
  /// (none: not known, only when it holds nothing): the objects it does not hold
  /// (obstacles) and those it holds with their poses relative to the TCP.
  void obstacles_and_held(const std::string& gripper, const std::optional<Matrix4>& tcp,
                          std::vector<WorldObject>& obstacles,
                          std::vector<HeldObject>& held) const {
    obstacles.clear();
    held.clear();
    const bool known = !gripper.empty() && tcp.has_value();
    for (const SceneObject& o : objects_) {
      if (known && holds(o, gripper)) {
        held.push_back(HeldObject{o.object, rigid_inverse(*tcp) * o.object.pose});
      } else {
        obstacles.push_back(o.object);
      }
    }
  }

  /// The objects `gripper` holds (declaration order).
  std::vector<std::string> held_by(const std::string& gripper) const {
    std::vector<std::string> out;
    for (const SceneObject& o : objects_) {
      if (holds(o, gripper)) out.push_back(o.object.name);
    }
    return out;
  }

  /// The objects attached to `gripper` (it grasped them first).
  std::vector<std::string> attached_to(const std::string& gripper) const {
    std::vector<std::string> out;
    for (const SceneObject& o : objects_) {
      if (!o.holders.empty() && o.holders[0] == gripper) out.push_back(o.object.name);
    }
    return out;
  }

  /// `gripper` grasps `name` with its TCP at `tcp`: attached to it if it is the first holder.
  void grasp(const std::string& gripper, const std::string& name, const Matrix4& tcp) {
    SceneObject& o = get(name);
    o.holders.push_back(gripper);
    if (o.holders.size() == 1) o.offset = rigid_inverse(tcp) * o.object.pose;
  }

  /// `gripper` lets go of everything it holds: (object, the holder it is attached to now or
  /// "" when free). `tcp_of(holder)` gives the TCP of a remaining holder.
  template <typename TcpOf>
  std::vector<std::pair<std::string, std::string>> release(const std::string& gripper,
                                                           TcpOf tcp_of) {
    std::vector<std::pair<std::string, std::string>> released;
    for (const std::string& name : held_by(gripper)) {
      SceneObject& o = get(name);
      o.holders.erase(std::find(o.holders.begin(), o.holders.end(), gripper));
      const std::string now = o.holders.empty() ? "" : o.holders[0];
      if (now.empty()) {
        o.offset.reset();
      } else {
        o.offset = rigid_inverse(tcp_of(now)) * o.object.pose;
      }
      released.emplace_back(name, now);
    }
    return released;
  }

  /// Move every object attached to `gripper` with its TCP; the names moved.
  std::vector<std::string> carry(const std::string& gripper, const Matrix4& tcp) {
    std::vector<std::string> moved;
    for (SceneObject& o : objects_) {
      if (!o.holders.empty() && o.holders[0] == gripper && o.offset) {
        o.object.pose = tcp * *o.offset;
        moved.push_back(o.object.name);
      }
    }
    return moved;
  }

 private:
  static bool holds(const SceneObject& o, const std::string& gripper) {
    return std::find(o.holders.begin(), o.holders.end(), gripper) != o.holders.end();
  }
  const SceneObject* find(const std::string& name) const {
    for (const SceneObject& o : objects_) {
      if (o.object.name == name) return &o;
    }
    return nullptr;
  }
  SceneObject& get(const std::string& name) {
    for (SceneObject& o : objects_) {
      if (o.object.name == name) return o;
    }
    throw std::out_of_range("no object " + name);
  }

  std::vector<SceneObject> objects_;
};

}  // namespace rdsl_rt
