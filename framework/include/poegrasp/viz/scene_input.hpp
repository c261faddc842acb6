// What `poegrasp render` and `poegrasp view` draw around the grasps: the hand the grasps file
// was planned with, the point cloud and the object mesh placed in the world.
#pragma once
#include <memory>
#include <optional>
#include <string>

#include "poegrasp/cloud/point_cloud.hpp"
#include "poegrasp/hand/hand.hpp"
#include "poegrasp/inference/grasp_io.hpp"
#include "poegrasp/viz/scene_render.hpp"

namespace poegrasp::viz {

struct SceneSources {
  std::string cloud;       ///< point cloud file; empty: the grasps file's cloud_path if that file exists
  bool no_cloud = false;   ///< draw no cloud at all
  std::string object_dir;  ///< object directory (mesh.stl), or
  std::string procedural;  ///< a procedural object name; both empty: no mesh
};

/// The hand (URDF or hand.yaml; empty: the DLR-HIT II of the source tree), checked against the
/// grasps file: InputError naming both if the hand name or the joint count differs.
std::shared_ptr<const Hand> loadHandForGrasps(const GraspsFile& grasps, const std::string& hand_path,
                                              const std::string& grasps_path);

/// The mesh placed in the world: by `object_pose` when the grasps file has one (the scan's
/// sidecar), else as `poegrasp scan` places it with yaw 0 (placeOnTable).
TriangleMesh placeMesh(const TriangleMesh& mesh, const std::optional<Pose>& object_pose);

/// Cloud and mesh for the pictures and the viewer. `cloud_used` receives the cloud path read
/// ("" if none).
SceneContent loadSceneContent(const GraspsFile& grasps, const SceneSources& sources, std::string* cloud_used = nullptr);

}  // namespace poegrasp::viz
