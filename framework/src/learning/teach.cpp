#include "poegrasp/learning/teach.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "poegrasp/core/error.hpp"
#include "poegrasp/features/spatial_index.hpp"

namespace poegrasp {

void TeachOptions::validate() const {
  auto bad = [](const char* f, const std::string& why) { throw InputError(std::string("teach option '") + f + "': " + why); };
  if (!(approach_distance >= 0 && approach_distance <= 1)) bad("approach_distance", "must be in [0, 1] m");
  if (!(approach_direction.norm() > 1e-9)) bad("approach_direction", "must not be zero");
  if (!(contact_distance > 0 && contact_distance <= 0.02)) bad("contact_distance", "must be in (0, 0.02] m");
  if (!(position_step > 0 && position_step <= 0.01)) bad("position_step", "must be in (0, 0.01] m");
  if (!(joint_step > 0 && joint_step <= 0.1)) bad("joint_step", "must be in (0, 0.1] rad");
  if (waypoints < 2 || waypoints > 100) bad("waypoints", "must be in [2, 100]");
  if (!(surface_spacing > 0 && surface_spacing <= 0.01)) bad("surface_spacing", "must be in (0, 0.01] m");
}

struct LinkSurfaceDistance::Impl {
  RadiusIndex index;
};

LinkSurfaceDistance::LinkSurfaceDistance(const TriangleMesh& object, double spacing) {
  // Deterministic dense samples: about one per spacing^2 of surface.
  Rng rng(0x7EAC4);
  const double area = surfaceArea(object);
  const std::size_t n = std::clamp<std::size_t>(static_cast<std::size_t>(area / (spacing * spacing)), 1000, 2000000);
  samples_ = sampleSurface(object, n, rng);
  auto impl = std::make_shared<Impl>();
  impl->index = RadiusIndex(samples_, 0.01);
  impl_ = impl;
}

double LinkSurfaceDistance::distance(const HandLink& link, const Pose& pose) const {
  if (!link.hasGeometry()) return std::numeric_limits<double>::infinity();
  double best = std::numeric_limits<double>::infinity();
  std::vector<int> near;
  const Pose inv = pose.inverse();
  for (const ConvexPolytope& piece : link.collision) {
    Vec3 centre = Vec3::Zero();
    for (const Vec3& v : piece.vertices) centre += v;
    centre /= static_cast<double>(piece.vertices.size());
    double radius = 0.0;
    for (const Vec3& v : piece.vertices) radius = std::max(radius, (v - centre).norm());
    impl_->index.radiusSearch(pose.transform(centre), radius + 0.02, near);
    for (int i : near) best = std::min(best, signedDistance(piece, inv.transform(samples_[static_cast<std::size_t>(i)])));
  }
  return best;
}

double LinkSurfaceDistance::penetration(const Hand& hand, const std::vector<Pose>& poses) const {
  const auto& links = hand.description().links;
  double deepest = 0.0;
  for (std::size_t l = 0; l < links.size(); ++l) deepest = std::max(deepest, -distance(links[l], poses[l]));
  return deepest;
}

TeachResult teachGrasp(const Hand& hand, const TriangleMesh& object, const Pose& pregrasp_wrist, const Eigen::VectorXd& preshape,
                       const TeachOptions& o) {
  o.validate();
  const HandDescription& d = hand.description();
  if (preshape.size() != d.numJoints())
    throw InputError("teach: the preshape has " + std::to_string(preshape.size()) + " joints, the hand has " +
                     std::to_string(d.numJoints()));
  const LinkSurfaceDistance dist(object, o.surface_spacing);
  const Eigen::VectorXd q0 = hand.clampAndCouple(preshape);
  std::vector<Pose> poses;
  // The table is an obstacle like the object, but never a contact: it only limits motion.
  auto tableGap = [&](const std::vector<Pose>& p, const std::set<int>* only) {
    double m = std::numeric_limits<double>::infinity();
    for (int l = 0; l < d.numLinks(); ++l)
      if (!only || only->count(l))
        for (const auto& piece : d.links[static_cast<std::size_t>(l)].collision)
          for (const Vec3& v : piece.vertices) m = std::min(m, p[static_cast<std::size_t>(l)].transform(v).z() - o.table_height);
    return m;
  };
  auto minDistance = [&](const std::vector<Pose>& p, const std::set<int>* only) {
    double m = std::numeric_limits<double>::infinity();
    for (int l = 0; l < d.numLinks(); ++l)
      if (!only || only->count(l)) m = std::min(m, dist.distance(d.links[static_cast<std::size_t>(l)], p[static_cast<std::size_t>(l)]));
    if (o.table && tableGap(p, only) < 0.0) m = std::min(m, -1.0);  // below the table: blocked
    return m;
  };
  hand.forwardKinematics(pregrasp_wrist, q0, poses);
  if (minDistance(poses, nullptr) < -0.005)
    throw InputError("teach: the hand penetrates the object (or the table) by more than 5 mm at the pre-grasp; start farther away");

  // 1. Approach along the direction (in the hand frame) until a link touches.
  Pose wrist = pregrasp_wrist;
  const Vec3 dir = (pregrasp_wrist.q * o.approach_direction.normalized());
  double travel = 0.0;
  while (travel + o.position_step <= o.approach_distance + 1e-12) {
    Pose next = wrist;
    next.p += dir * o.position_step;
    hand.forwardKinematics(next, q0, poses);
    const double m = minDistance(poses, nullptr);
    if (m < 0.0) break;  // the next step would penetrate
    wrist = next;
    travel += o.position_step;
    if (m < o.contact_distance) break;
  }

  // 2. Close: each closing joint advances until a link it moves touches or would penetrate.
  std::vector<int> closing;
  if (o.closing_joints.empty()) {
    for (int j = 0; j < d.numJoints(); ++j)
      if (d.joints[static_cast<std::size_t>(j)].independent() && d.joints[static_cast<std::size_t>(j)].lower == 0.0 &&
          d.joints[static_cast<std::size_t>(j)].upper > 0.0)
        closing.push_back(j);
  } else {
    for (const auto& name : o.closing_joints) {
      const int j = d.jointIndex(name);
      if (j < 0) throw InputError("teach: unknown closing joint '" + name + "'");
      if (!d.joints[static_cast<std::size_t>(j)].independent())
        throw InputError("teach: closing joint '" + name + "' is coupled to another joint; name the joint it copies");
      closing.push_back(j);
    }
  }
  // The links each joint moves: those whose pose changes when it changes (couplings included).
  std::vector<std::set<int>> moved(closing.size());
  {
    std::vector<Pose> a, b;
    hand.forwardKinematics(wrist, q0, a);
    for (std::size_t k = 0; k < closing.size(); ++k) {
      Eigen::VectorXd q = q0;
      q[closing[k]] += 1e-3;
      hand.forwardKinematics(wrist, hand.clampAndCouple(q), b);
      for (int l = 0; l < d.numLinks(); ++l)
        if ((a[static_cast<std::size_t>(l)].p - b[static_cast<std::size_t>(l)].p).norm() > 1e-9 ||
            quatAngle(a[static_cast<std::size_t>(l)].q, b[static_cast<std::size_t>(l)].q) > 1e-9)
          moved[k].insert(l);
    }
  }
  Eigen::VectorXd q = q0;
  std::vector<bool> active(closing.size(), true);
  for (int iteration = 0; iteration < 100000; ++iteration) {
    bool any = false;
    for (std::size_t k = 0; k < closing.size(); ++k) {
      if (!active[k]) continue;
      const int j = closing[k];
      const double upper = d.joints[static_cast<std::size_t>(j)].upper;
      if (q[j] >= upper - 1e-12) {
        active[k] = false;
        continue;
      }
      Eigen::VectorXd next = q;
      next[j] = std::min(upper, q[j] + o.joint_step);
      next = hand.clampAndCouple(next);
      hand.forwardKinematics(wrist, next, poses);
      const double m = minDistance(poses, &moved[k]);
      if (m < 0.0) {
        active[k] = false;  // would penetrate: stay where it touched
        continue;
      }
      q = next;
      any = true;
      if (m < o.contact_distance) active[k] = false;
    }
    if (!any) break;
  }

  TeachResult result;
  result.approach_travel = travel;
  hand.forwardKinematics(wrist, q, poses);
  for (int l = 0; l < d.numLinks(); ++l)
    if (dist.distance(d.links[static_cast<std::size_t>(l)], poses[static_cast<std::size_t>(l)]) < o.contact_distance)
      result.touching.push_back(d.links[static_cast<std::size_t>(l)].name);
  result.max_penetration = dist.penetration(hand, poses);
  result.table_clearance = tableGap(poses, nullptr);
  // 3. Waypoints from the pre-grasp to the grasp (wrist and joints interpolated together).
  for (int k = 0; k < o.waypoints; ++k) {
    const double t = static_cast<double>(k) / (o.waypoints - 1);
    Waypoint w;
    w.wrist = Pose(pregrasp_wrist.p + t * (wrist.p - pregrasp_wrist.p), pregrasp_wrist.q.slerp(t, wrist.q).normalized());
    w.joints = hand.clampAndCouple(q0 + t * (q - q0));
    result.demo.path.push_back(w);
  }
  result.demo.hand = d.name;
  return result;
}

}  // namespace poegrasp
