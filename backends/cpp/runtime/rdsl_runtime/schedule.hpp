// rdsl runtime: the scheduling rules of docs/language.md A9 (as rdsl.backends.trace.schedule).
//
// A motion of component C on joints J waits for
// - the last earlier motion on each joint of J (components sharing joints never move at the
//   same time; a component without joints waits for its own previous motion), and
// - per `sync` naming C issued since C's previous motion, the latest motion issued before
//   the sync of each component it names.
// Those motions are its `after` list. Both executors use these rules: the trace executor to
// compute start and end times, the MoveIt executor to know what a motion must wait for.
#pragma once

#include <algorithm>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace rdsl_rt {

/// A scheduled motion as the rules need it: its id and its end time (trace executor).
struct Done {
  long id = 0;
  double end = 0.0;
  bool operator<(const Done& other) const {
    return id < other.id || (id == other.id && end < other.end);
  }
};

struct Placement {
  long id = 0;
  double start = 0.0;
  double end = 0.0;
  std::vector<long> after;  // sorted ids
};

/// What later motions wait for; one per run.
class ScheduleState {
 public:
  /// Every motion a new motion of `component` on `joints` must wait for (its `after`).
  std::set<Done> waits_for(const std::string& component,
                           const std::vector<std::string>& joints) const {
    std::set<Done> after;
    for (const auto& joint : joints) {
      auto found = last_on_joint_.find(joint);
      if (found != last_on_joint_.end()) after.insert(found->second);
    }
    if (joints.empty()) {
      auto found = last_of_component_.find(component);
      if (found != last_of_component_.end()) after.insert(found->second);
    }
    auto held = barrier_.find(component);
    if (held != barrier_.end()) {
      for (const auto& entry : held->second) after.insert(entry.second);
    }
    return after;
  }

  /// When a motion of `component` on `joints` issued now could start at the earliest
  /// (`not_before`: the program clock when it is issued, B6).
  double earliest_start(const std::string& component, const std::vector<std::string>& joints,
                        double not_before = 0.0) const {
    double start = not_before;
    for (const auto& done : waits_for(component, joints)) start = std::max(start, done.end);
    return start;
  }

  /// Schedule one motion (issued in program order) lasting `duration` seconds, starting no
  /// earlier than `not_before`.
  Placement place_motion(long id, const std::string& component,
                         const std::vector<std::string>& joints, double duration,
                         double not_before = 0.0) {
    const std::set<Done> after = waits_for(component, joints);
    Placement placement;
    placement.id = id;
    placement.start = not_before;
    for (const auto& done : after) {
      placement.start = std::max(placement.start, done.end);
      placement.after.push_back(done.id);
    }
    std::sort(placement.after.begin(), placement.after.end());
    placement.after.erase(std::unique(placement.after.begin(), placement.after.end()),
                          placement.after.end());
    placement.end = placement.start + duration;
    const Done done{id, placement.end};
    for (const auto& joint : joints) last_on_joint_[joint] = done;
    last_of_component_[component] = done;
    barrier_.erase(component);
    return placement;
  }

  /// When every motion queued so far on `component` or on its joints has ended (what a
  /// getter waits for, B6; what a sync makes its next motion wait for does not count).
  double finished(const std::string& component, const std::vector<std::string>& joints) const {
    double end = 0.0;
    for (const auto& joint : joints) {
      auto found = last_on_joint_.find(joint);
      if (found != last_on_joint_.end()) end = std::max(end, found->second.end);
    }
    auto own = last_of_component_.find(component);
    if (own != last_of_component_.end()) end = std::max(end, own->second.end);
    return end;
  }

  /// When every motion queued so far has ended (what `locate` waits for, B5).
  double all_finished() const {
    double end = 0.0;
    for (const auto& entry : last_of_component_) end = std::max(end, entry.second.end);
    for (const auto& entry : last_on_joint_) end = std::max(end, entry.second.end);
    return end;
  }

  /// A `sync` over `components`: its release time (the latest end it covers, at least
  /// `not_before`). `after` (B4, `sync [A B] after [C D]`) names the components whose earlier
  /// motions the later motions of `components` wait for; null: `components` themselves.
  double place_sync(const std::vector<std::string>& components, double not_before = 0.0,
                    const std::vector<std::string>* after = nullptr) {
    const std::vector<std::string>& waited = after ? *after : components;
    std::map<std::string, Done> covered;
    double release = not_before;
    for (const auto& c : waited) {
      auto found = last_of_component_.find(c);
      if (found != last_of_component_.end()) {
        covered[c] = found->second;
        release = std::max(release, found->second.end);
      }
    }
    for (const auto& c : components) {
      auto& held = barrier_[c];
      for (const auto& entry : covered) held[entry.first] = entry.second;
    }
    return release;
  }

 private:
  std::map<std::string, Done> last_on_joint_;
  std::map<std::string, Done> last_of_component_;
  std::map<std::string, std::map<std::string, Done>> barrier_;
};

}  // namespace rdsl_rt
