// `poegrasp view`: one self-contained HTML file (three.js bundle and scene data inlined) to
// orbit the scene, step through the ranked grasps, play approach paths and toggle the cloud,
// the mesh and query-density samples (docs/visualisation.md).
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "command.hpp"
#include "poegrasp/cloud/cloud_io.hpp"
#include "poegrasp/core/error.hpp"
#include "poegrasp/core/io.hpp"
#include "poegrasp/core/log.hpp"
#include "poegrasp/features/surface_features.hpp"
#include "poegrasp/inference/query_density.hpp"
#include "poegrasp/learning/grasp_model.hpp"
#include "poegrasp/viz/scene_input.hpp"
#include "poegrasp/viz/viewer.hpp"

namespace poegrasp::app {
namespace {

using namespace poegrasp::viz;

void setupView(CLI::App& root) {
  struct Args {
    std::string grasps, out, hand, bundle, model, title;
    int density_kernels = 1000, density_samples = 400;
    std::size_t max_points = 50000, max_triangles = 60000;
    std::uint64_t seed = 1;
    SceneSources sources;
  };
  auto a = std::make_shared<Args>();
  auto* c = root.add_subcommand("view", "Write a self-contained interactive HTML viewer of planned grasps (three.js)");
  c->add_option("--grasps", a->grasps, "Grasps file (poegrasp plan)")->required();
  c->add_option("--cloud", a->sources.cloud, "Point cloud (default: the grasps file's cloud, if it exists)");
  c->add_flag("--no-cloud", a->sources.no_cloud, "Include no point cloud");
  auto* o = c->add_option("--object", a->sources.object_dir, "Object directory whose mesh.stl is shown");
  auto* p = c->add_option("--procedural", a->sources.procedural, "Procedural object shown");
  o->excludes(p);
  c->add_option("--hand", a->hand, "Hand URDF or hand.yaml (default: hands/dlr_hit2)");
  c->add_option("--model", a->model,
                "Model file: adds query-density samples of every contact link of every type (toggle 'densities')");
  c->add_option("--density-kernels", a->density_kernels, "K_Q of those densities")->check(CLI::Range(1, 100000));
  c->add_option("--density-samples", a->density_samples, "Poses sampled per density")->check(CLI::Range(1, 10000));
  c->add_option("--seed", a->seed, "Seed of the features and densities");
  c->add_option("--max-points", a->max_points, "Cloud points kept (thinned evenly)")->check(CLI::Range(1, 1000000));
  c->add_option("--max-triangles", a->max_triangles, "Mesh triangles kept (simplified)")->check(CLI::Range(4, 1000000));
  c->add_option("--bundle", a->bundle,
                "Viewer bundle (default: $POEGRASP_VIEWER_BUNDLE or viewer/dist/poegrasp-viewer.min.js of the source tree)");
  c->add_option("--title", a->title, "Page title (default: the grasps file's name)");
  c->add_option("--out", a->out, "HTML file to write")->required();
  c->callback([a] {
    std::string bundle_path = a->bundle;
    if (bundle_path.empty()) {
      const char* env = std::getenv("POEGRASP_VIEWER_BUNDLE");
      bundle_path = env && *env ? env : defaultViewerBundlePath();
    }
    const std::string bundle = loadViewerBundle(bundle_path);  // first: fail before any heavy work
    const GraspsFile f = loadGrasps(a->grasps);
    auto hand = loadHandForGrasps(f, a->hand, a->grasps);
    std::string cloud_used;
    const SceneContent scene = loadSceneContent(f, a->sources, &cloud_used);
    ViewerInput in;
    in.title = a->title.empty() ? std::filesystem::path(a->grasps).filename().string() : a->title;
    in.cloud = scene.cloud;
    in.mesh = scene.mesh;
    if (!a->model.empty()) {
      if (cloud_used.empty()) throw InputError("--model: query densities need the cloud (--cloud FILE)");
      const ModelFile model = loadModel(a->model);
      const FeatureCloud features = computeFeatures(loadPointCloud(cloud_used), FeatureOptions{}, a->seed);
      QueryDensityOptions qo;
      qo.num_kernels = a->density_kernels;
      for (std::size_t t = 0; t < model.types.size(); ++t)
        for (std::size_t k = 0; k < model.types[t].contacts.size(); ++k) {
          const ContactModel& cm = model.types[t].contacts[k];
          const QueryDensity q = buildQueryDensity(cm, features, qo, a->seed + 1000 * t + k);
          DensitySamples ds;
          ds.type = model.types[t].name;
          ds.link = cm.linkName();
          Rng rng(a->seed, 0xD0000 + 1000 * t + k);
          for (int i = 0; i < a->density_samples; ++i) ds.poses.push_back(q.sample(rng));
          in.densities.push_back(std::move(ds));
        }
    }
    ViewerLimits lim;
    lim.max_points = a->max_points;
    lim.max_triangles = a->max_triangles;
    const std::string html = viewerHtml(viewerSceneJson(f, *hand, in, lim), bundle, in.title);
    writeFileAtomic(a->out, html);
    log::info("view: " + std::to_string(std::min(f.grasps.size(), lim.max_grasps)) + " grasp(s), " +
              std::to_string(std::min(scene.cloud.size(), lim.max_points)) + " points, " +
              std::to_string(in.densities.size()) + " densities -> " + a->out + " (" +
              std::to_string(html.size() / 1024) + " KiB)");
  });
}
POEGRASP_COMMAND(setupView);

}  // namespace
}  // namespace poegrasp::app
