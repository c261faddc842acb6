// Convex link geometry (boxes, frusta, the palm): the same convex meshes serve contact-model
// learning (Eq. 11 distances to the link's triangles), the soft collision expert and drawing.
#pragma once
#include <Eigen/Core>
#include <vector>

#include "poegrasp/math/pose.hpp"

namespace poegrasp {

/// A convex polytope given by its vertices; faces and outward planes are derived (convex hull).
struct ConvexPolytope {
  std::vector<Vec3> vertices;
  std::vector<Eigen::Vector3i> triangles;  ///< outward-facing (counter-clockwise seen from outside)
  std::vector<Eigen::Vector4d> planes;     ///< n.x + d <= 0 inside; n unit, outward

  /// Builds the hull of `points` (at least 4 not coplanar); InputError if degenerate.
  static ConvexPolytope fromPoints(const std::vector<Vec3>& points);
  ConvexPolytope transformed(const Pose& pose) const;
};

/// Signed distance from a point to the polytope (negative inside: minus the penetration depth),
/// exact, with the closest point on the surface if `closest` is given.
double signedDistance(const ConvexPolytope& shape, const Vec3& point, Vec3* closest = nullptr);

}  // namespace poegrasp
