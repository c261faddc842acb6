#include "poegrasp/learning/learner.hpp"

#include <algorithm>
#include <filesystem>

#include "poegrasp/cloud/cloud_io.hpp"
#include "poegrasp/core/error.hpp"
#include "poegrasp/core/log.hpp"

namespace poegrasp {

namespace fs = std::filesystem;

static std::string relativeTo(const std::string& file, const std::string& path) {
  if (path.empty() || fs::path(path).is_absolute() || file.empty()) return path;
  return (fs::path(file).parent_path() / path).string();
}

ObjectModel demonstrationObject(const Demonstration& demo) {
  if (!demo.object_procedural.empty()) return makeProceduralObject(demo.object_procedural);
  return loadObjectDir(relativeTo(demo.source, demo.object_dir));
}

TrainingScene prepareTraining(const Demonstration& demo, const FeatureOptions& fo) {
  TrainingScene t;
  t.object = demonstrationObject(demo);
  t.placement = placeOnTable(t.object.mesh, demo.object_yaw);
  t.world_mesh = t.object.mesh.transformed(t.placement.pose());
  if (!demo.cloud_file.empty()) {
    t.cloud = loadPointCloud(relativeTo(demo.source, demo.cloud_file));
  } else {
    ScanOptions so;
    so.views = demo.cloud_views;
    t.cloud = scanMesh(t.object.mesh, demo.object_yaw, so, demo.cloud_seed).cloud;
  }
  t.features = computeFeatures(t.cloud, fo, demo.cloud_seed);
  return t;
}

ModelFile learnModel(const Hand& hand, const std::vector<Demonstration>& demos, const LearningOptions& options,
                     const FeatureOptions& fo) {
  if (demos.empty()) throw InputError("learn: no demonstrations given");
  const HandDescription& d = hand.description();
  ModelFile m;
  m.hand_name = d.name;
  for (const auto& j : d.joints) m.hand_joints.push_back(j.name);
  for (const auto& l : d.links) m.hand_links.push_back(l.name);
  m.options = options;
  for (const Demonstration& demo : demos) {
    if (demo.hand != d.name)
      throw InputError(demo.source + ": demonstration is for hand '" + demo.hand + "', not '" + d.name + "'");
    for (const auto& t : m.types)
      if (t.name == demo.grasp_type) throw InputError(demo.source + ": grasp type '" + demo.grasp_type + "' is demonstrated twice");
    const TrainingScene scene = prepareTraining(demo, fo);
    GraspTypeModel type = learnGraspType(hand, demo, scene.features, options);
    log::info("learned '" + type.name + "': " + std::to_string(type.contacts.size()) + " contact models from " +
              std::to_string(scene.features.size()) + " features");
    if (type.contacts.empty())
      log::warn(demo.source + ": no link is within the cut-off of " + std::to_string(options.contact.min_features) +
                " features: grasp type '" + type.name + "' has no contact model and will never be planned");
    m.types.push_back(std::move(type));
  }
  return m;
}

std::vector<std::string> shippedDemonstrationPaths() {
  const fs::path dir = fs::path(POEGRASP_SOURCE_DIR) / "hands" / "dlr_hit2" / "demonstrations";
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().extension() == ".yaml") out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  if (out.empty()) throw InputError("no shipped demonstrations found in " + dir.string());
  return out;
}

}  // namespace poegrasp
