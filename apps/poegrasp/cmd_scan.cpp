// `poegrasp scan`: a simulated depth scan (1 or 7 views) of an object on the table, written as a
// point cloud with per-view normals and a JSON sidecar (<out>.json) recording how it was made.
#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>

#include "command.hpp"
#include "poegrasp/camera/depth_camera.hpp"
#include "poegrasp/cloud/cloud_io.hpp"
#include "poegrasp/core/error.hpp"
#include "poegrasp/core/io.hpp"
#include "poegrasp/objects/object_model.hpp"

namespace {

poegrasp::PcdEncoding parseEncoding(const std::string& s) {
  if (s == "ascii") return poegrasp::PcdEncoding::Ascii;
  if (s == "binary") return poegrasp::PcdEncoding::Binary;
  if (s == "binary_compressed") return poegrasp::PcdEncoding::BinaryCompressed;
  throw poegrasp::InputError("--encoding: '" + s + "' is not one of ascii, binary, binary_compressed");
}

nlohmann::json poseJson(const poegrasp::Pose& p) {
  const poegrasp::Quat q = poegrasp::quatCanonical(p.q);
  return {{"position", {p.p.x(), p.p.y(), p.p.z()}}, {"quaternion_wxyz", {q.w(), q.x(), q.y(), q.z()}}};
}

struct ScanArgs {
  std::string object_dir, mesh, procedural, out, encoding = "binary";
  int views = 1;
  std::uint64_t seed = 1;
  double yaw = 0;
};

void setupScan(CLI::App& root) {
  auto a = std::make_shared<ScanArgs>();
  auto* c = root.add_subcommand("scan", "Simulated depth-camera scan of an object on the table (evaluation.md cameras)");
  auto* o1 = c->add_option("--object", a->object_dir, "Object directory (mesh.stl ...)");
  auto* o2 = c->add_option("--mesh", a->mesh, "Mesh file (.stl, .obj, .ply; metres)");
  auto* o3 = c->add_option("--procedural", a->procedural, "Procedural object name (poegrasp object list)");
  o1->excludes(o2)->excludes(o3);
  o2->excludes(o3);
  c->add_option("--views", a->views, "Number of views: 1 (front, on -x) or 7 (over 200 deg)")->check(CLI::Range(1, 360));
  c->add_option("--seed", a->seed, "Noise seed");
  c->add_option("--yaw", a->yaw, "Object yaw about z before lowering onto the table (rad)");
  c->add_option("--out", a->out, "Output cloud (.pcd or .ply); a sidecar <out>.json is written next to it")->required();
  c->add_option("--encoding", a->encoding, "PCD encoding: ascii, binary, binary_compressed");
  c->callback([a] {
    using namespace poegrasp;
    const int sources = !a->object_dir.empty() + !a->mesh.empty() + !a->procedural.empty();
    if (sources != 1) throw InputError("scan: give exactly one of --object DIR, --mesh FILE, --procedural NAME");
    const PcdEncoding enc = parseEncoding(a->encoding);
    TriangleMesh mesh;
    std::string source;
    if (!a->object_dir.empty()) {
      mesh = loadObjectDir(a->object_dir).mesh;
      source = std::filesystem::absolute(a->object_dir).lexically_normal().string();
    } else if (!a->mesh.empty()) {
      mesh = readMesh(a->mesh);
      source = std::filesystem::absolute(a->mesh).lexically_normal().string();
    } else {
      mesh = makeProceduralObject(a->procedural).mesh;
      source = "procedural:" + a->procedural;
    }
    ScanOptions opt;
    opt.views = a->views;
    const ScanResult s = scanMesh(mesh, a->yaw, opt, a->seed);
    savePointCloud(a->out, s.cloud, enc);
    nlohmann::json j;
    j["object"] = source;
    j["yaw_rad"] = a->yaw;
    j["translation"] = {s.placement.translation.x(), s.placement.translation.y(), s.placement.translation.z()};
    j["object_pose"] = poseJson(s.placement.pose());
    j["object_pose"]["note"] = "x_world = R(q) x_mesh + position; quaternion as w, x, y, z";
    j["target"] = {s.target.x(), s.target.y(), s.target.z()};
    j["cameras"] = nlohmann::json::array();
    for (const auto& cam : s.cameras) j["cameras"].push_back(poseJson(cam));
    j["camera_convention"] = "camera-to-world; OpenCV axes (x right, y down, z optical axis)";
    j["seed"] = a->seed;
    j["views"] = a->views;
    j["points"] = s.cloud.size();
    j["dropped_sparse"] = s.dropped_sparse;
    const auto& k = opt.intrinsics;
    j["intrinsics"] = {{"width", k.width}, {"height", k.height}, {"fx", k.fx}, {"fy", k.fy}, {"cx", k.cx}, {"cy", k.cy}};
    const auto& n = opt.noise;
    j["noise"] = {{"enabled", n.enabled},          {"sigma_a_m", n.sigma_a},         {"sigma_b_per_m", n.sigma_b},
                  {"sigma_z0_m", n.sigma_z0},      {"baseline_m", n.baseline},       {"disparity_step_px", n.disparity_step},
                  {"edge_threshold_m", n.edge_threshold}, {"edge_dropout", n.edge_dropout}, {"edge_dilation_px", n.edge_dilation}};
    j["distance_m"] = opt.distance;
    j["elevation_rad"] = opt.elevation;
    j["arc_rad"] = opt.arc;
    j["table_threshold_m"] = opt.table_threshold;
    j["normal_radius_m"] = opt.normal_radius;
    j["version"] = POEGRASP_VERSION;
    writeFileAtomic(a->out + ".json", j.dump(2) + "\n");
    std::fprintf(stderr, "scan: %zu points from %d view(s) -> %s\n", s.cloud.size(), a->views, a->out.c_str());
  });
}

}  // namespace

POEGRASP_COMMAND(setupScan);
