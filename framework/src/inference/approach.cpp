#include "poegrasp/inference/approach.hpp"

#include <algorithm>

namespace poegrasp {

PathOffset waypointOffset(const GraspTypeModel& type, std::size_t k) {
  if (type.path.empty() || k + 1 >= type.path.size()) return {};
  const Waypoint& demo_grasp = type.path.back();
  const Waypoint& w = type.path[k];
  return PathOffset{false, demo_grasp.wrist.inverse() * w.wrist, w.joints - demo_grasp.joints};
}

PathOffset pathOffset(const GraspTypeModel& type, double fraction) {
  if (type.path.size() < 2 || !(fraction > 0)) return {};
  const double t = (1.0 - std::min(1.0, fraction)) * static_cast<double>(type.path.size() - 1);
  const std::size_t k = std::min(type.path.size() - 2, static_cast<std::size_t>(t));
  const double a = t - static_cast<double>(k);
  const Waypoint& w0 = type.path[k];
  const Waypoint& w1 = type.path[k + 1];
  const Waypoint& demo_grasp = type.path.back();
  const Pose w(w0.wrist.p + a * (w1.wrist.p - w0.wrist.p), w0.wrist.q.slerp(a, w1.wrist.q));
  return PathOffset{false, demo_grasp.wrist.inverse() * w, (w0.joints + a * (w1.joints - w0.joints)) - demo_grasp.joints};
}

Waypoint applyPathOffset(const Hand& hand, const Grasp& g, const PathOffset& offset) {
  if (offset.at_grasp) return Waypoint{g.wrist, g.joints};
  return Waypoint{g.wrist * offset.wrist, hand.clampAndCouple(g.joints + offset.joints)};
}

Waypoint transferredWaypoint(const Hand& hand, const GraspTypeModel& type, const Grasp& g, std::size_t k) {
  return applyPathOffset(hand, g, waypointOffset(type, k));
}

std::vector<Waypoint> transferredApproach(const Hand& hand, const GraspTypeModel& type, const Grasp& g) {
  if (type.path.empty()) return {Waypoint{g.wrist, g.joints}};
  std::vector<Waypoint> path;
  path.reserve(type.path.size());
  for (std::size_t k = 0; k < type.path.size(); ++k) path.push_back(transferredWaypoint(hand, type, g, k));
  return path;
}

Waypoint transferredPathPoint(const Hand& hand, const GraspTypeModel& type, const Grasp& g, double fraction) {
  return applyPathOffset(hand, g, pathOffset(type, fraction));
}

}  // namespace poegrasp
