// Learning from demonstrations end to end (Sec. 3, 5.1): the training object is placed on the
// table as the demonstration says, seen by the simulated 7-view camera (or read from the
// demonstration's cloud file), turned into surface features, and every grasp type is learned.
#pragma once
#include <string>
#include <vector>

#include "poegrasp/camera/depth_camera.hpp"
#include "poegrasp/features/surface_features.hpp"
#include "poegrasp/learning/grasp_model.hpp"
#include "poegrasp/objects/object_model.hpp"

namespace poegrasp {

/// The training object of a demonstration, placed in the world, and its features.
struct TrainingScene {
  ObjectModel object;
  ObjectPlacement placement;
  TriangleMesh world_mesh;
  PointCloud cloud;
  FeatureCloud features;
};

/// The demonstration's object (procedural name, or directory relative to the demonstration file).
ObjectModel demonstrationObject(const Demonstration& demo);
/// Places the object, scans it (or reads demo.cloud_file) and computes features.
TrainingScene prepareTraining(const Demonstration& demo, const FeatureOptions& features);

/// Learns every demonstration into one model file for `hand`.
ModelFile learnModel(const Hand& hand, const std::vector<Demonstration>& demos, const LearningOptions& options,
                     const FeatureOptions& features);

/// The demonstrations shipped with the project for the DLR-HIT II (hands/dlr_hit2/demonstrations).
std::vector<std::string> shippedDemonstrationPaths();

}  // namespace poegrasp
