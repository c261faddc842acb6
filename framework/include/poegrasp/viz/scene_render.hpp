// Pictures of grasps (the paper's Fig. 5, 10-13) and of query densities (Fig. 8), drawn by the
// software rasteriser: the point cloud, the object mesh, the hand from its link geometry (the
// same convex pieces the experts use) at the grasp, its approach path and a ghost hand at the
// pre-grasp. Several grasps are laid out as a grid of captioned panels.
#pragma once
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "poegrasp/hand/hand.hpp"
#include "poegrasp/inference/planner.hpp"
#include "poegrasp/viz/raster.hpp"

namespace poegrasp::viz {

/// Camera directions: front looks from -x towards +x (the robot's side, where the scan camera
/// is), side from -y, top from +z (with +x up in the image), iso from (-1, -1, 1).
enum class View { Front, Top, Side, Iso };
/// "front", "top", "side", "iso"; InputError listing them otherwise.
View parseView(const std::string& name);

/// What is drawn around the hand, in the world frame (table top z = 0).
struct SceneContent {
  std::vector<Vec3> cloud;
  TriangleMesh mesh;  ///< already placed in the world; empty: none
};

struct PictureOptions {
  int width = 800, height = 600;  ///< pixels per panel
  View view = View::Iso;
  double fov_y = 0.6;             ///< rad
  bool lighting = true;           ///< false: flat base colours (exact, for masks and tests)
  bool table = true;              ///< a light grey table plane at z = 0
  bool approach = true;           ///< the wrist positions of the approach waypoints as a polyline
  bool ghost = true;              ///< the hand at the pre-grasp (first waypoint), pale
  int point_size = 2;             ///< pixels
  void validate() const;          ///< InputError naming the bad field
};

/// World poses of the hand's links at a wrist pose and joint vector (forward kinematics).
std::vector<Pose> handLinkPoses(const Hand& hand, const Pose& wrist, const Eigen::VectorXd& joints);
/// Every convex piece of every link, placed by `link_poses`.
void drawHand(Canvas& canvas, const Hand& hand, const std::vector<Pose>& link_poses, Color color, Layer layer);

/// Bounds of the scene content and the hand at each grasp (and at its pre-grasp when `approach`).
Eigen::AlignedBox3d sceneBounds(const SceneContent& scene, const Hand& hand, const std::vector<PlannedGrasp>& grasps,
                                bool approach);
/// A camera looking at the centre of `bounds` from the view direction, far enough that the
/// bounding sphere fits the picture.
Camera viewCamera(const Eigen::AlignedBox3d& bounds, View view, int width, int height, double fov_y = 0.6);

/// Draws the scene (table, mesh, cloud) into a canvas.
void drawScene(Canvas& canvas, const SceneContent& scene, const PictureOptions& options);
/// One grasp through `camera`: the scene, the ghost hand, the approach polyline and the hand.
Canvas renderGrasp(const SceneContent& scene, const Hand& hand, const PlannedGrasp& grasp, const Camera& camera,
                   const PictureOptions& options);
/// "#rank type log||L|| value".
std::string graspCaption(const PlannedGrasp& grasp, int rank);
/// A grid of panels (one per grasp, `ranks` are the 1-based numbers shown in the captions), all
/// through the same camera (framing every grasp), `columns` per row (0: about square).
Image renderGraspGrid(const SceneContent& scene, const Hand& hand, const std::vector<PlannedGrasp>& grasps,
                      const std::vector<int>& ranks, const PictureOptions& options, int columns = 0);

/// The query density picture (Fig. 8): `samples` poses of link `link`, each drawn as the
/// outline of the link's convex pieces (a small frame for a link without geometry), over the
/// scene. `caption` is written at the top.
Image renderLinkPoses(const SceneContent& scene, const Hand& hand, int link, const std::vector<Pose>& samples,
                      const PictureOptions& options, const std::string& caption);

}  // namespace poegrasp::viz
