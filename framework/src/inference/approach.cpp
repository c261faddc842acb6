#include "poegrasp/inference/approach.hpp"

#include <algorithm>

#include "poegrasp/core/error.hpp"

namespace poegrasp {

Waypoint transferredWaypoint(const Hand& hand, const GraspTypeModel& type, const Grasp& g, std::size_t k) {
  if (type.path.empty() || k + 1 >= type.path.size()) return Waypoint{g.wrist, g.joints};
  const Waypoint& demo_grasp = type.path.back();
  const Waypoint& w = type.path[k];
  return Waypoint{g.wrist * (demo_grasp.wrist.inverse() * w.wrist), hand.clampAndCouple(g.joints + (w.joints - demo_grasp.joints))};
}

std::vector<Waypoint> transferredApproach(const Hand& hand, const GraspTypeModel& type, const Grasp& g) {
  if (type.path.empty()) return {Waypoint{g.wrist, g.joints}};
  std::vector<Waypoint> path;
  path.reserve(type.path.size());
  for (std::size_t k = 0; k < type.path.size(); ++k) path.push_back(transferredWaypoint(hand, type, g, k));
  return path;
}

}  // namespace poegrasp

namespace poegrasp {

Waypoint transferredPathPoint(const Hand& hand, const GraspTypeModel& type, const Grasp& g, double fraction) {
  if (type.path.size() < 2 || !(fraction > 0)) return Waypoint{g.wrist, g.joints};
  const double t = (1.0 - std::min(1.0, fraction)) * static_cast<double>(type.path.size() - 1);
  const std::size_t k = std::min(type.path.size() - 2, static_cast<std::size_t>(t));
  const double a = t - static_cast<double>(k);
  const Waypoint& w0 = type.path[k];
  const Waypoint& w1 = type.path[k + 1];
  const Waypoint& demo_grasp = type.path.back();
  const Pose w(w0.wrist.p + a * (w1.wrist.p - w0.wrist.p), w0.wrist.q.slerp(a, w1.wrist.q));
  const Eigen::VectorXd joints = w0.joints + a * (w1.joints - w0.joints);
  return Waypoint{g.wrist * (demo_grasp.wrist.inverse() * w), hand.clampAndCouple(g.joints + (joints - demo_grasp.joints))};
}

}  // namespace poegrasp
