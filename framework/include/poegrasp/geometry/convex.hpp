// Convex link geometry (boxes, frusta, the palm): the same convex meshes serve contact-model
// learning (Eq. 11 distances to the link's triangles), the soft collision expert and drawing.
#pragma once
#include <Eigen/Core>
#include <vector>

#include "poegrasp/math/pose.hpp"

namespace poegrasp {

/// A convex polytope given by its vertices; faces and outward planes are derived (convex hull).
struct ConvexPolytope {
  std::vector<Vec3> vertices;              ///< hull vertices only (interior points are dropped)
  std::vector<Eigen::Vector3i> triangles;  ///< outward-facing (counter-clockwise seen from outside)
  std::vector<Eigen::Vector4d> planes;     ///< n.x + d <= 0 inside; n unit, outward; coplanar triangles share one
  std::vector<int> triangle_plane;         ///< planes[triangle_plane[t]] is the plane of triangles[t]

  /// Builds the hull of `points` (at least 4 not coplanar; a few hundred at most is the intended use,
  /// the cost is O(n * faces)); InputError if degenerate (coincident, collinear or coplanar points,
  /// non-finite coordinates).
  static ConvexPolytope fromPoints(const std::vector<Vec3>& points);
  /// An axis-aligned box centred at the origin with half extents h (all > 0).
  static ConvexPolytope box(const Vec3& half_extents);
  /// The same polytope with every vertex x mapped to pose.transform(x).
  ConvexPolytope transformed(const Pose& pose) const;

  double volume() const;
  Vec3 centroid() const;  ///< of the solid
  /// Largest plane value max_f (n_f.x + d_f): <= 0 inside (minus the distance to the nearest face
  /// plane), > 0 outside (a lower bound of the distance).
  double maxPlaneValue(const Vec3& point) const;
};

/// Signed distance from a point to the polytope (negative inside: minus the penetration depth),
/// exact, with the closest point on the surface if `closest` is given. Outside: the distance to the
/// nearest point of the triangles; inside: minus the distance to the nearest face plane.
double signedDistance(const ConvexPolytope& shape, const Vec3& point, Vec3* closest = nullptr);

/// max(0, -signedDistance): how deep the point is inside the polytope (0 outside).
double penetrationDepth(const ConvexPolytope& shape, const Vec3& point);

/// Signed distances from many points (world frame) to a link made of convex pieces given in the
/// link frame, placed at `link_pose`: out[i] = min over pieces of signedDistance(piece, point i)
/// (the union of the pieces). `closest` (if given) receives the closest surface point of the
/// winning piece, in the world frame. Resizes the outputs only; no other allocation.
/// InputError if `pieces` is empty (a distance to nothing is not a neutral value).
void signedDistances(const std::vector<ConvexPolytope>& pieces, const Pose& link_pose,
                     const std::vector<Vec3>& points, std::vector<double>& out,
                     std::vector<Vec3>* closest = nullptr);

/// Deepest penetration of any of `points` into the link (0 if none is inside any piece).
double maxPenetrationDepth(const std::vector<ConvexPolytope>& pieces, const Pose& link_pose,
                           const std::vector<Vec3>& points);

}  // namespace poegrasp
