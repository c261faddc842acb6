// Loading the hand, the cloud and the object for the pictures and the viewer.
#include "poegrasp/viz/scene_input.hpp"

#include <filesystem>

#include "poegrasp/camera/depth_camera.hpp"
#include "poegrasp/cloud/cloud_io.hpp"
#include "poegrasp/core/error.hpp"
#include "poegrasp/hand/urdf_hand.hpp"
#include "poegrasp/objects/object_model.hpp"

namespace poegrasp::viz {

std::shared_ptr<const Hand> loadHandForGrasps(const GraspsFile& grasps, const std::string& hand_path,
                                              const std::string& grasps_path) {
  const std::string path = hand_path.empty() ? defaultHandUrdfPath() : hand_path;
  std::shared_ptr<const Hand> hand = loadUrdfHand(path);
  const HandDescription& d = hand->description();
  if (!grasps.hand.empty() && grasps.hand != d.name)
    throw InputError(grasps_path + ": planned for hand '" + grasps.hand + "', but " + path + " is hand '" + d.name +
                     "' (give the right one with --hand)");
  for (const auto& g : grasps.grasps)
    if (g.grasp.joints.size() != d.numJoints())
      throw InputError(grasps_path + ": a grasp has " + std::to_string(g.grasp.joints.size()) + " joint values, hand '" +
                       d.name + "' has " + std::to_string(d.numJoints()));
  return hand;
}

TriangleMesh placeMesh(const TriangleMesh& mesh, const std::optional<Pose>& object_pose) {
  return mesh.transformed(object_pose ? *object_pose : placeOnTable(mesh, 0.0).pose());
}

SceneContent loadSceneContent(const GraspsFile& grasps, const SceneSources& s, std::string* cloud_used) {
  if (!s.object_dir.empty() && !s.procedural.empty())
    throw InputError("give at most one of --object DIR and --procedural NAME");
  SceneContent out;
  std::string cloud_path;
  if (!s.no_cloud) {
    cloud_path = s.cloud;
    if (cloud_path.empty() && !grasps.cloud_path.empty() && std::filesystem::exists(grasps.cloud_path))
      cloud_path = grasps.cloud_path;
    if (!cloud_path.empty()) out.cloud = loadPointCloud(cloud_path).points;
  }
  if (cloud_used) *cloud_used = cloud_path;
  if (!s.object_dir.empty()) out.mesh = placeMesh(loadObjectDir(s.object_dir).mesh, grasps.object_pose);
  if (!s.procedural.empty()) out.mesh = placeMesh(makeProceduralObject(s.procedural).mesh, grasps.object_pose);
  return out;
}

}  // namespace poegrasp::viz
