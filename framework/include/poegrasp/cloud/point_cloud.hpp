// Point clouds and surface features (Sec. 3.2). A PointCloud is what a sensor gives (points with
// the viewpoint they were seen from); a FeatureCloud is what the method uses: one SE(3) x R^2
// feature per point, x = (v, r), v = (p, q), r = (k1, k2).
#pragma once
#include <Eigen/Core>
#include <vector>

#include "poegrasp/math/pose.hpp"

namespace poegrasp {

/// Raw points in the world frame (metres). `view` indexes `viewpoints`, the sensor origin each
/// point was seen from; normals are optional (empty, or one per point, facing the viewpoint).
struct PointCloud {
  std::vector<Vec3> points;
  std::vector<Vec3> normals;     ///< empty or points.size()
  std::vector<int> view;         ///< empty (all view 0) or points.size()
  std::vector<Vec3> viewpoints;  ///< at least one when view is non-empty
  std::size_t size() const { return points.size(); }
  bool empty() const { return points.empty(); }
  Vec3 viewpointOf(std::size_t i) const {
    if (viewpoints.empty()) return Vec3::Zero();
    return viewpoints[view.empty() ? 0 : static_cast<std::size_t>(view[i])];
  }
};

/// One surface feature: position p, frame q (z = outward normal, x = first principal direction,
/// y = z cross x), principal curvatures r = (k1, k2) in 1/m with k1 >= k2, and the direction of k1.
struct SurfaceFeature {
  Vec3 p = Vec3::Zero();
  Quat q = Quat::Identity();
  Eigen::Vector2d r = Eigen::Vector2d::Zero();
  Vec3 normal() const { return q * Vec3::UnitZ(); }
  Vec3 principalDirection() const { return q * Vec3::UnitX(); }
  Pose pose() const { return Pose(p, q); }
};

struct FeatureCloud {
  std::vector<SurfaceFeature> features;
  std::vector<Vec3> viewpoints;  ///< carried over from the PointCloud, for drawing and sidecars
  std::size_t size() const { return features.size(); }
  bool empty() const { return features.empty(); }
};

}  // namespace poegrasp
