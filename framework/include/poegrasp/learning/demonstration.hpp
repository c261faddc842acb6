// A demonstrated grasp (Sec. 5.1): the grasp type's name, the training object and its pose, and
// the recorded approach path from the pre-grasp to the grasp (each waypoint a wrist pose and the
// full joint vector). File format: docs/demonstrations.md.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "poegrasp/math/pose.hpp"

namespace poegrasp {

struct Waypoint {
  Pose wrist;            ///< hand (wrist) frame in the world
  Eigen::VectorXd joints;  ///< one entry per hand joint, couplings respected
};

struct Demonstration {
  std::string grasp_type;      ///< e.g. "handle"
  std::string hand = "dlr_hit2";  ///< the hand's name (HandDescription::name)
  /// The training object: a built-in procedural object name, or an object directory.
  std::string object_procedural;
  std::string object_dir;
  /// The object's placement in the world: a yaw about z, then lowered onto the table (z = 0),
  /// the same convention as `poegrasp scan`.
  double object_yaw = 0.0;
  /// The training point cloud: a file, or made by the simulated camera with this many views.
  std::string cloud_file;
  int cloud_views = 7;
  std::uint64_t cloud_seed = 1;
  std::vector<Waypoint> path;  ///< pre-grasp first, grasp last; at least two
  std::string source;          ///< the file it was read from, for messages

  const Waypoint& pregrasp() const { return path.front(); }
  const Waypoint& grasp() const { return path.back(); }
};

/// Reads a demonstration (YAML or JSON by extension); InputError with file, line and key.
/// `num_joints` > 0 checks every waypoint's joint count.
Demonstration loadDemonstration(const std::string& path, int num_joints = 0);
void saveDemonstration(const std::string& path, const Demonstration& demo);
/// YAML text of a demonstration (what saveDemonstration writes).
std::string demonstrationToYaml(const Demonstration& demo);

}  // namespace poegrasp
