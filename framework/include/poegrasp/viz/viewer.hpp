// The scene data and the page of the interactive viewer (`poegrasp view`): one self-contained
// HTML file with the three.js bundle (viewer/, built by scripts/build-viewer) and the scene as
// JSON inlined, so that it opens offline in any browser. Metres; link poses as
// [x, y, z, qw, qx, qy, qz] (quaternion w, x, y, z).
#pragma once
#include <string>
#include <vector>

#include "poegrasp/hand/hand.hpp"
#include "poegrasp/inference/grasp_io.hpp"
#include "poegrasp/mesh/triangle_mesh.hpp"

namespace poegrasp::viz {

/// Sampled poses of one link from one query density (Fig. 8), for the density toggle.
struct DensitySamples {
  std::string type;  ///< grasp type name
  std::string link;  ///< link name
  std::vector<Pose> poses;
};

struct ViewerInput {
  std::string title;
  std::vector<Vec3> cloud;  ///< world frame
  TriangleMesh mesh;        ///< world frame; empty: none
  std::vector<DensitySamples> densities;
};

struct ViewerLimits {
  std::size_t max_points = 50000;     ///< the cloud is thinned evenly beyond this
  std::size_t max_triangles = 60000;  ///< the mesh is simplified (vertex clustering) beyond this
  std::size_t max_grasps = 100;       ///< the first (best) ones
};

/// The scene JSON: the hand's link pieces once (local vertices and triangles), per grasp its
/// rank, type, terms, joints and the link poses at the grasp and at every approach waypoint
/// (forward kinematics), the cloud, the mesh and the density samples.
std::string viewerSceneJson(const GraspsFile& grasps, const Hand& hand, const ViewerInput& input,
                            const ViewerLimits& limits = {});

/// The page: `bundle_js` (the built viewer) and `scene_json` inlined, made safe for <script>.
std::string viewerHtml(const std::string& scene_json, const std::string& bundle_js, const std::string& title);

/// viewer/dist/poegrasp-viewer.min.js of the source tree (POEGRASP_SOURCE_DIR).
std::string defaultViewerBundlePath();
/// Reads the bundle; InputError saying how to build it (scripts/build-viewer) if it is missing.
std::string loadViewerBundle(const std::string& path);

/// A mesh simplified by vertex clustering until it has at most `max_triangles` triangles
/// (unchanged if it already has); degenerate triangles are dropped.
TriangleMesh capTriangles(const TriangleMesh& mesh, std::size_t max_triangles);

}  // namespace poegrasp::viz
