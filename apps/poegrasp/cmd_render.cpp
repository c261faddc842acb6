// `poegrasp render`, `render-density` and `plot-model`: headless PNG pictures of planned grasps
// (Fig. 5, 10-13), of a link's query density (Fig. 8) and of the learned models (Fig. 6, 7),
// drawn by the built-in software rasteriser (docs/visualisation.md).
#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>

#include "command.hpp"
#include "poegrasp/cloud/cloud_io.hpp"
#include "poegrasp/core/error.hpp"
#include "poegrasp/core/log.hpp"
#include "poegrasp/features/surface_features.hpp"
#include "poegrasp/inference/plan_session.hpp"
#include "poegrasp/inference/query_density.hpp"
#include "poegrasp/learning/grasp_model.hpp"
#include "poegrasp/viz/plots.hpp"
#include "poegrasp/viz/scene_input.hpp"

namespace poegrasp::app {
namespace {

using namespace poegrasp::viz;

void addSceneOptions(CLI::App* c, SceneSources& s) {
  c->add_option("--cloud", s.cloud, "Point cloud to draw (default: the grasps file's cloud, if it exists)");
  c->add_flag("--no-cloud", s.no_cloud, "Draw no point cloud");
  auto* o = c->add_option("--object", s.object_dir, "Object directory whose mesh.stl is drawn");
  auto* p = c->add_option("--procedural", s.procedural, "Procedural object drawn (poegrasp object list)");
  o->excludes(p);
}

void addPictureOptions(CLI::App* c, PictureOptions& o, std::string& view) {
  c->add_option("--view", view, "Camera direction: front (from -x), top, side (from -y), iso");
  c->add_option("--width", o.width, "Panel width in pixels")->check(CLI::Range(16, 8192));
  c->add_option("--height", o.height, "Panel height in pixels")->check(CLI::Range(16, 8192));
}

void setupRender(CLI::App& root) {
  struct Args {
    std::string grasps, out, view = "iso", hand;
    int rank = 0, top = 0, columns = 0;
    bool no_approach = false, no_ghost = false, no_table = false;
    SceneSources sources;
    PictureOptions picture;
  };
  auto a = std::make_shared<Args>();
  auto* c = root.add_subcommand("render", "Draw planned grasps to a PNG (headless software renderer)");
  c->add_option("--grasps", a->grasps, "Grasps file (poegrasp plan)")->required();
  auto* r = c->add_option("--rank", a->rank, "Draw the grasp of this rank (1 = best; default 1)")->check(CLI::PositiveNumber);
  auto* t = c->add_option("--top", a->top, "Draw the K best grasps as a grid of panels")->check(CLI::Range(1, 100));
  r->excludes(t);
  c->add_option("--columns", a->columns, "Panels per row with --top (default: about square)")->check(CLI::Range(1, 100));
  c->add_option("--hand", a->hand, "Hand URDF or hand.yaml (default: hands/dlr_hit2)");
  addSceneOptions(c, a->sources);
  addPictureOptions(c, a->picture, a->view);
  c->add_flag("--no-approach", a->no_approach, "Do not draw the approach path");
  c->add_flag("--no-ghost", a->no_ghost, "Do not draw the hand at the pre-grasp");
  c->add_flag("--no-table", a->no_table, "Do not draw the table plane");
  c->add_option("--out", a->out, "PNG file to write")->required();
  c->callback([a] {
    const GraspsFile f = loadGrasps(a->grasps);
    if (f.grasps.empty()) throw InputError(a->grasps + ": has no grasps to draw");
    auto hand = loadHandForGrasps(f, a->hand, a->grasps);
    PictureOptions o = a->picture;
    o.view = parseView(a->view);
    o.approach = !a->no_approach;
    o.ghost = !a->no_ghost;
    o.table = !a->no_table;
    o.validate();
    std::string cloud_used;
    const SceneContent scene = loadSceneContent(f, a->sources, &cloud_used);
    std::vector<PlannedGrasp> chosen;
    std::vector<int> ranks;
    if (a->top > 0) {
      for (int i = 0; i < std::min<int>(a->top, static_cast<int>(f.grasps.size())); ++i)
        chosen.push_back(f.grasps[static_cast<std::size_t>(i)]), ranks.push_back(i + 1);
    } else {
      const int rank = a->rank > 0 ? a->rank : 1;
      if (rank > static_cast<int>(f.grasps.size()))
        throw InputError("--rank " + std::to_string(rank) + ": " + a->grasps + " has only " +
                         std::to_string(f.grasps.size()) + " grasps");
      chosen.push_back(f.grasps[static_cast<std::size_t>(rank - 1)]);
      ranks.push_back(rank);
    }
    const Image img = renderGraspGrid(scene, *hand, chosen, ranks, o, a->columns);
    savePng(a->out, img);
    log::info("render: " + std::to_string(chosen.size()) + " grasp(s), " + std::to_string(scene.cloud.size()) +
              " cloud points" + (cloud_used.empty() ? "" : " from " + cloud_used) + ", " +
              std::to_string(scene.mesh.triangles.size()) + " mesh triangles -> " + a->out);
  });
}
POEGRASP_COMMAND(setupRender);

const GraspTypeModel& findType(const ModelFile& m, const std::string& name, const std::string& model_path) {
  std::string known;
  for (const auto& t : m.types) {
    if (t.name == name) return t;
    known += (known.empty() ? "" : ", ") + t.name;
  }
  throw InputError("--type: " + model_path + " has no grasp type '" + name + "' (it has: " + known + ")");
}

void setupRenderDensity(CLI::App& root) {
  struct Args {
    std::string model, cloud, type, link, out, view = "iso", hand;
    int samples = 300, kernels = 0;
    std::uint64_t seed = 1;
    SceneSources sources;
    PictureOptions picture;
  };
  auto a = std::make_shared<Args>();
  auto* c = root.add_subcommand("render-density", "Draw poses sampled from one link's query density (Fig. 8) to a PNG");
  c->add_option("--model", a->model, "Model file (poegrasp learn)")->required();
  c->add_option("--cloud", a->cloud, "The object's point cloud")->required();
  c->add_option("--type", a->type, "Grasp type name")->required();
  c->add_option("--link", a->link, "Link name (one with a contact model in that type)")->required();
  c->add_option("--samples", a->samples, "Link poses drawn from the density")->check(CLI::Range(1, 100000));
  c->add_option("--kernels", a->kernels, "K_Q, kernels of the density (default: QueryDensityOptions, 5000)")
      ->check(CLI::Range(1, 1000000));
  c->add_option("--seed", a->seed, "Seed of the features, the density and the samples");
  c->add_option("--hand", a->hand, "Hand URDF or hand.yaml (default: hands/dlr_hit2)");
  auto* o = c->add_option("--object", a->sources.object_dir, "Object directory whose mesh.stl is drawn");
  auto* p = c->add_option("--procedural", a->sources.procedural, "Procedural object drawn");
  o->excludes(p);
  addPictureOptions(c, a->picture, a->view);
  c->add_option("--out", a->out, "PNG file to write")->required();
  c->callback([a] {
    const ModelFile model = loadModel(a->model);
    const GraspTypeModel& type = findType(model, a->type, a->model);
    const ContactModel* contact = nullptr;
    std::string known;
    for (const auto& cm : type.contacts) {
      if (cm.linkName() == a->link) contact = &cm;
      known += (known.empty() ? "" : ", ") + cm.linkName();
    }
    if (!contact)
      throw InputError("--link: grasp type '" + a->type + "' has no contact model for link '" + a->link +
                       "' (it has: " + known + ")");
    GraspsFile none;
    none.hand = model.hand_name;
    auto hand = loadHandForGrasps(none, a->hand, a->model);
    const int link = hand->description().linkIndex(a->link);
    if (link < 0) throw InputError("--link: the hand has no link '" + a->link + "'");
    const PointCloud cloud = loadPointCloud(a->cloud);
    const FeatureCloud features = computeFeatures(cloud, FeatureOptions{}, a->seed);
    QueryDensityOptions qo;
    if (a->kernels > 0) qo.num_kernels = a->kernels;
    const QueryDensity density = buildQueryDensity(*contact, features, qo, a->seed);
    Rng rng(a->seed, 0x51A3);
    std::vector<Pose> samples;
    for (int i = 0; i < a->samples; ++i) samples.push_back(density.sample(rng));
    PictureOptions po = a->picture;
    po.view = parseView(a->view);
    po.validate();
    SceneSources s = a->sources;
    s.cloud = a->cloud;
    GraspsFile placement;  // the object pose of the scan's sidecar, if any
    readScanSidecar(a->cloud, placement);
    const SceneContent scene = loadSceneContent(placement, s);
    const Image img = renderLinkPoses(scene, *hand, link, samples, po,
                                      a->type + " / " + a->link + ": " + std::to_string(samples.size()) +
                                          " poses from Q (K_Q " + std::to_string(density.size()) + ")");
    savePng(a->out, img);
    log::info("render-density: " + std::to_string(features.size()) + " features, " + std::to_string(density.size()) +
              " kernels -> " + a->out);
  });
}
POEGRASP_COMMAND(setupRenderDensity);

std::string safeName(const std::string& s) {
  std::string out;
  for (char ch : s) out += (std::isalnum(static_cast<unsigned char>(ch)) || ch == '-' || ch == '_') ? ch : '_';
  return out;
}

void setupPlotModel(CLI::App& root) {
  struct Args {
    std::string model, grasps, out_dir;
  };
  auto a = std::make_shared<Args>();
  auto* c = root.add_subcommand("plot-model", "Plot a model's curvature distributions (Fig. 6) and configuration models (Fig. 7)");
  c->add_option("--model", a->model, "Model file (poegrasp learn)")->required();
  c->add_option("--grasps", a->grasps, "Grasps file: its grasps are marked in the configuration plot");
  c->add_option("--out-dir", a->out_dir, "Folder for the PNG files (created)")->required();
  c->callback([a] {
    const ModelFile model = loadModel(a->model);
    std::optional<GraspsFile> planned;
    if (!a->grasps.empty()) planned = loadGrasps(a->grasps);
    std::error_code ec;
    std::filesystem::create_directories(a->out_dir, ec);
    if (ec) throw InputError("--out-dir: cannot create '" + a->out_dir + "': " + ec.message());
    int written = 0;
    for (const auto& t : model.types) {
      if (t.contacts.empty()) {
        log::warn("plot-model: grasp type '" + t.name + "' has no contact models; no curvature plot");
        continue;
      }
      const std::string path = a->out_dir + "/curvatures_" + safeName(t.name) + ".png";
      savePng(path, plotTypeCurvatures(t));
      ++written;
    }
    savePng(a->out_dir + "/configurations.png", plotConfigurations(model, planned ? &*planned : nullptr));
    ++written;
    log::info("plot-model: " + std::to_string(written) + " plot(s) in " + a->out_dir);
  });
}
POEGRASP_COMMAND(setupPlotModel);

}  // namespace
}  // namespace poegrasp::app
