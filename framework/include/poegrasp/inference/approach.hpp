// The approach path of a transferred grasp (Sec. 4.2: the seed copies the demonstrated approach):
// each demonstrated waypoint moved rigidly with the grasp, the wrist kept at its pose relative to
// the demonstrated grasp wrist and the joints at their offset from the demonstrated grasp
// configuration. Shared by the planner's output and the collision expert's approach checks.
#pragma once
#include <vector>

#include "poegrasp/hand/hand.hpp"
#include "poegrasp/inference/grasp.hpp"
#include "poegrasp/learning/grasp_model.hpp"

namespace poegrasp {

/// A point of the demonstrated path relative to the demonstrated grasp. It depends on the type
/// only, so callers that move many grasps along the same point compute it once.
struct PathOffset {
  bool at_grasp = true;    ///< the grasp itself: applying it returns the grasp unchanged
  Pose wrist;              ///< the waypoint's wrist in the demonstrated grasp's wrist frame
  Eigen::VectorXd joints;  ///< the waypoint's joints minus the demonstrated grasp's
};

/// Waypoint k of the demonstrated path (0 = pre-grasp; the last one is the grasp).
PathOffset waypointOffset(const GraspTypeModel& type, std::size_t k);
/// The demonstrated path at a fraction of its length in waypoints: 0 is the grasp, 1 the
/// pre-grasp; between waypoints the wrist is interpolated (position linearly, orientation by
/// slerp) and the joints linearly.
PathOffset pathOffset(const GraspTypeModel& type, double fraction);
/// The offset moved with g: wrist g.wrist o offset, joints clamped and coupled.
Waypoint applyPathOffset(const Hand& hand, const Grasp& g, const PathOffset& offset);

/// Waypoint k (0 = pre-grasp) of the transferred path of g; the last one is g itself.
Waypoint transferredWaypoint(const Hand& hand, const GraspTypeModel& type, const Grasp& g, std::size_t k);
/// The whole transferred path, pre-grasp first, g last ({g} when the type has no path).
std::vector<Waypoint> transferredApproach(const Hand& hand, const GraspTypeModel& type, const Grasp& g);
/// The transferred path at a fraction of its length (pathOffset applied to g).
Waypoint transferredPathPoint(const Hand& hand, const GraspTypeModel& type, const Grasp& g, double fraction);

}  // namespace poegrasp
