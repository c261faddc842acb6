// Cloud sanity checks: warnings for unit and placement mistakes, a size limit by voxel grid.
#include "poegrasp/cloud/cloud_checks.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <unordered_map>

#include "poegrasp/core/log.hpp"

namespace poegrasp {

namespace {

std::string metres(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.3g m", v);
  return b;
}

struct KeyHash {
  std::size_t operator()(const std::array<std::int64_t, 4>& k) const {
    std::size_t h = 1469598103934665603ull;
    for (std::int64_t v : k) h = (h ^ static_cast<std::size_t>(v)) * 1099511628211ull;
    return h;
  }
};

// Voxel coordinate, clamped so that a wild point (1e30 m) cannot overflow the integer (UB).
std::int64_t cell(double x, double voxel) {
  const double f = std::floor(x / voxel);
  return static_cast<std::int64_t>(std::clamp(f, -1e18, 1e18));
}

PointCloud voxelGrid(const PointCloud& c, double voxel) {
  // Centroid per (view, voxel), views kept apart so that per-view normals keep their meaning;
  // voxels in first-seen order so that the result does not depend on hashing.
  std::unordered_map<std::array<std::int64_t, 4>, std::size_t, KeyHash> index;
  PointCloud out;
  out.viewpoints = c.viewpoints;
  std::vector<std::size_t> count;
  const bool has_normals = c.normals.size() == c.size(), has_view = c.view.size() == c.size();
  for (std::size_t i = 0; i < c.size(); ++i) {
    const Vec3& p = c.points[i];
    const std::array<std::int64_t, 4> k{has_view ? c.view[i] : 0, cell(p.x(), voxel), cell(p.y(), voxel),
                                        cell(p.z(), voxel)};
    auto [it, fresh] = index.emplace(k, out.points.size());
    if (fresh) {
      out.points.push_back(p);
      if (has_normals) out.normals.push_back(c.normals[i]);
      if (has_view) out.view.push_back(c.view[i]);
      count.push_back(1);
    } else {
      out.points[it->second] += p;
      if (has_normals) out.normals[it->second] += c.normals[i];
      ++count[it->second];
    }
  }
  for (std::size_t j = 0; j < out.points.size(); ++j) {
    out.points[j] /= static_cast<double>(count[j]);
    if (has_normals) {
      const double n = out.normals[j].norm();
      out.normals[j] = n > 0 ? Vec3(out.normals[j] / n) : Vec3::UnitZ();
    }
  }
  return out;
}

}  // namespace

std::vector<std::string> checkCloud(const PointCloud& c, const std::string& source, const CloudLimits& limits) {
  std::vector<std::string> warnings;
  if (c.empty()) return warnings;
  Vec3 lo = c.points[0], hi = c.points[0], sum = Vec3::Zero();
  for (const Vec3& p : c.points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
    sum += p;
  }
  const double extent = (hi - lo).maxCoeff();
  if (extent > limits.max_extent)
    warnings.push_back(source + ": the cloud spans " + metres(extent) + ", more than " + metres(limits.max_extent) +
                       ": is it in millimetres? poegrasp expects metres");
  const Vec3 centroid = sum / static_cast<double>(c.size());
  if (centroid.norm() > limits.max_origin_distance)
    warnings.push_back(source + ": the cloud's centroid is " + metres(centroid.norm()) +
                       " from the origin: poegrasp expects the object near the origin, on the table at z = 0");
  for (const auto& w : warnings) log::warn(w);
  return warnings;
}

PointCloud limitCloudSize(PointCloud c, const std::string& source, std::size_t max_points) {
  if (max_points == 0 || c.size() <= max_points) return c;
  const std::size_t n = c.size();
  double voxel = 0.0015;  // the paper's voxel grid (reference-parameters.md)
  PointCloud d = voxelGrid(c, voxel);
  while (d.size() > max_points && voxel < 1e3) {
    voxel *= 2;
    d = voxelGrid(c, voxel);
  }
  char b[64];
  std::snprintf(b, sizeof b, "%.1f mm", voxel * 1e3);
  log::info(source + ": " + std::to_string(n) + " points, more than the limit of " + std::to_string(max_points) +
            ": voxel-downsampled (" + b + " voxels) to " + std::to_string(d.size()) + " points");
  return d;
}

}  // namespace poegrasp
