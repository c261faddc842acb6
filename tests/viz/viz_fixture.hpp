// Test inputs of the visualisation tests, made by hand (no planner): two grasps of the DLR-HIT II
// around the procedural mug, with three-waypoint approach paths, and a one-view scan of the mug.
#pragma once
#include <memory>
#include <string>

#include "poegrasp/camera/depth_camera.hpp"
#include "poegrasp/hand/urdf_hand.hpp"
#include "poegrasp/inference/grasp_io.hpp"
#include "poegrasp/objects/object_model.hpp"

namespace poegrasp::viztest {

struct VizFixture {
  std::shared_ptr<UrdfHand> hand;
  GraspsFile grasps;
  ScanResult scan;
};

/// The hand from hands/dlr_hit2/dlr_hit2.urdf; grasps: #1 "wrap" from -x (palm facing +x,
/// fingers along +y), #2 "side" turned 90 deg about z (from -y).
VizFixture makeVizFixture();

/// Writes <dir>/grasps.json and <dir>/cloud.pcd (the grasps file's cloud_path points at it).
void writeVizFixture(const VizFixture& f, const std::string& dir);

}  // namespace poegrasp::viztest
