// Sanity checks of a user's cloud before planning or feature extraction: a cloud that is most
// likely in millimetres (extent above 5 m), or far from the origin, gets a warning; an enormous
// cloud is voxel-downsampled to a clear limit, with a log line saying so (docs/robustness.md).
#pragma once
#include <string>
#include <vector>

#include "poegrasp/cloud/point_cloud.hpp"

namespace poegrasp {

struct CloudLimits {
  /// m: a grasped object is well under a metre; above this the cloud is probably in millimetres.
  double max_extent = 5.0;
  /// m: the table is at z = 0 and the robot near the origin; a centroid further away is suspicious.
  double max_origin_distance = 10.0;
  /// Points above which clouds are voxel-downsampled (a 640x480 depth image has 307200 points, the
  /// seven views of Table 1 about 2 million before the paper's 1.5 mm voxel grid).
  std::size_t max_points = 2'000'000;
};

/// Warning lines about `cloud` (also written with log::warn, each starting with `source`): extent
/// above limits.max_extent ("millimetres?"), centroid further than limits.max_origin_distance.
std::vector<std::string> checkCloud(const PointCloud& cloud, const std::string& source, const CloudLimits& limits = {});

/// `cloud` unchanged if it has at most max_points points; otherwise voxel-downsampled (centroid
/// per voxel and view, normals averaged) with the smallest voxel edge of 1.5 mm * 2^k that gets it
/// at or below max_points, and a log::info line naming the source, the counts and the voxel size.
PointCloud limitCloudSize(PointCloud cloud, const std::string& source, std::size_t max_points = CloudLimits{}.max_points);

}  // namespace poegrasp
