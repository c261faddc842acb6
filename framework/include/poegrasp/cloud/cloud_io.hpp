// Point cloud files: PCD (ascii, binary, binary_compressed) and PLY (ascii, binary_little_endian),
// organised or not. Fields x y z are required; normal_x normal_y normal_z, a per-point `view`
// index and per-point viewpoints vp_x vp_y vp_z are optional. Without either, the PCD VIEWPOINT
// header (PCD) is the viewpoint of every point. Points with a NaN/Inf coordinate are skipped and
// counted (organised clouds mark missing pixels that way).
#pragma once
#include <string>

#include "poegrasp/cloud/point_cloud.hpp"

namespace poegrasp {

enum class PcdEncoding { Ascii, Binary, BinaryCompressed };

struct CloudReadInfo {
  std::size_t skipped_nonfinite = 0;  ///< points dropped for a NaN/Inf coordinate
  std::size_t width = 0, height = 1;  ///< as stored; height > 1 means organised
  bool organised() const { return height > 1; }
};

/// Dispatch by extension (.pcd, .ply). InputError naming the file for a missing, unreadable,
/// truncated or empty file, or one whose points are all NaN.
PointCloud loadPointCloud(const std::string& path, CloudReadInfo* info = nullptr);
/// Dispatch by extension; PCD in `encoding`, PLY binary unless encoding is Ascii. Atomic.
void savePointCloud(const std::string& path, const PointCloud& cloud, PcdEncoding encoding = PcdEncoding::Binary);

PointCloud loadPcd(const std::string& path, CloudReadInfo* info = nullptr);
void savePcd(const std::string& path, const PointCloud& cloud, PcdEncoding encoding = PcdEncoding::Binary);
PointCloud loadPly(const std::string& path, CloudReadInfo* info = nullptr);
void savePly(const std::string& path, const PointCloud& cloud, bool binary = true);

/// Surface features as PCD: x y z normal_x normal_y normal_z pd_x pd_y pd_z k1 k2 (pd = first
/// principal direction, k in 1/m). Atomic.
void saveFeatureCloud(const std::string& path, const FeatureCloud& features, PcdEncoding encoding = PcdEncoding::Binary);
/// Reads what saveFeatureCloud writes (frames rebuilt from normal and pd).
FeatureCloud loadFeatureCloud(const std::string& path);

}  // namespace poegrasp
