// `poegrasp features`: surface features (Sec. 3.2) of a point cloud, written as PCD with fields
// x y z normal_x normal_y normal_z pd_x pd_y pd_z k1 k2 (k in 1/m, pd the first principal direction).
#include <cstdio>

#include "command.hpp"
#include "plugin_host_cli.hpp"
#include "poegrasp/cloud/cloud_checks.hpp"
#include "poegrasp/cloud/cloud_io.hpp"
#include "poegrasp/core/interrupt.hpp"
#include "poegrasp/core/log.hpp"
#include "poegrasp/features/surface_features.hpp"

namespace {

struct FeaturesArgs {
  std::string in, out;
  std::uint64_t seed = 1;
  poegrasp::FeatureOptions options;
  bool no_ambiguity = false;
};

void setupFeatures(CLI::App& root) {
  auto a = std::make_shared<FeaturesArgs>();
  auto* c = root.add_subcommand("features", "Surface features of a point cloud: normals, principal curvatures, frames");
  c->add_option("--cloud", a->in, "Input cloud (.pcd or .ply)")->required();
  c->add_option("--out", a->out, "Output feature cloud (.pcd)")->required();
  c->add_option("--seed", a->seed, "Seed of the ambiguity sampling");
  c->add_option("--radius", a->options.radius, "Neighbourhood radius (m)");
  c->add_option("--min-neighbours", a->options.min_neighbours, "Fewer neighbours and a point is dropped");
  c->add_option("--voxel", a->options.voxel_size, "Voxel downsampling size (m), 0 = off");
  c->add_option("--outlier-radius", a->options.outlier_radius, "Radius outlier removal (m), 0 = off");
  c->add_option("--threads", a->options.threads, "Threads, 0 = all cores (results do not depend on it)");
  c->add_flag("--no-ambiguity", a->no_ambiguity, "Skip the ambiguity sampling of Sec. 3.2");
  c->callback([a] {
    using namespace poegrasp;
    a->options.ambiguity_sampling = !a->no_ambiguity;
    app::checkOutputWritable(a->out);
    CloudReadInfo info;
    PointCloud cloud = loadPointCloud(a->in, &info);
    if (info.skipped_nonfinite) log::info(a->in + ": skipped " + std::to_string(info.skipped_nonfinite) + " NaN/Inf points");
    checkCloud(cloud, a->in);
    cloud = limitCloudSize(std::move(cloud), a->in);
    FeatureStats st;
    const FeatureCloud f = computeFeatures(cloud, a->options, a->seed, &st);
    interrupt::throwIfRequested();
    saveFeatureCloud(a->out, f);
    std::fprintf(stderr, "features: %s -> %s\n", st.brief().c_str(), a->out.c_str());
  });
}

}  // namespace

POEGRASP_COMMAND(setupFeatures);
