// The simulated depth camera and its rigs (evaluation.md "Cameras and point clouds").
#include "poegrasp/camera/depth_camera.hpp"

#include <cmath>

#include "../features/parallel.hpp"
#include "poegrasp/core/error.hpp"
#include "poegrasp/features/surface_features.hpp"

namespace poegrasp {

void ScanOptions::validate() const {
  auto bad = [](const std::string& f, const std::string& w) { throw InputError("ScanOptions." + f + ": " + w); };
  if (views < 1 || views > 360) bad("views", "must be in [1, 360], got " + std::to_string(views));
  if (!(distance > 0.1 && distance <= 5)) bad("distance", "must be in (0.1, 5] m");
  if (!(elevation > 0 && elevation < M_PI / 2)) bad("elevation", "must be in (0, pi/2) rad");
  if (!(arc >= 0 && arc <= 2 * M_PI)) bad("arc", "must be in [0, 2 pi] rad");
  if (intrinsics.width < 2 || intrinsics.height < 2 || intrinsics.width > 8192 || intrinsics.height > 8192)
    bad("intrinsics", "image size must be in [2, 8192] pixels");
  if (!(intrinsics.fx > 0 && intrinsics.fy > 0)) bad("intrinsics", "fx and fy must be > 0");
  if (!(max_range > 0)) bad("max_range", "must be > 0 m");
  if (!(noise.sigma_a >= 0 && noise.sigma_b >= 0)) bad("noise.sigma_a", "noise sigmas must be >= 0");
  if (!(noise.baseline > 0)) bad("noise.baseline", "must be > 0 m");
  if (!(noise.disparity_step >= 0)) bad("noise.disparity_step", "must be >= 0 px");
  if (!(noise.edge_dropout >= 0 && noise.edge_dropout <= 1)) bad("noise.edge_dropout", "must be in [0, 1]");
  if (noise.edge_dilation < 0 || noise.edge_dilation > 10) bad("noise.edge_dilation", "must be in [0, 10] px");
  if (!(normal_radius > 0)) bad("normal_radius", "must be > 0 m");
  if (normal_min_neighbours < 3) bad("normal_min_neighbours", "must be >= 3");
}

ObjectPlacement placeOnTable(const TriangleMesh& mesh, double yaw) {
  ObjectPlacement pl;
  pl.yaw = yaw;
  const TriangleMesh turned = mesh.transformed(Pose(Vec3::Zero(), Quat(Eigen::AngleAxisd(yaw, Vec3::UnitZ()))));
  pl.translation = Vec3(0, 0, -turned.bounds().min().z());
  return pl;
}

std::vector<Pose> rigCameraPoses(const Vec3& target, const ScanOptions& o) {
  std::vector<Pose> poses;
  for (int i = 0; i < o.views; ++i) {
    const double az = o.views == 1 ? o.front_azimuth : o.front_azimuth - o.arc / 2 + o.arc * i / (o.views - 1);
    const Vec3 dir(std::cos(o.elevation) * std::cos(az), std::cos(o.elevation) * std::sin(az), std::sin(o.elevation));
    const Vec3 c = target + o.distance * dir;
    const Vec3 fwd = (target - c).normalized();
    const Vec3 right = fwd.cross(Vec3::UnitZ()).normalized();
    Mat3 r;
    r.col(0) = right;
    r.col(1) = fwd.cross(right);  // down in the image
    r.col(2) = fwd;
    poses.emplace_back(c, Quat(r).normalized());
  }
  return poses;
}

DepthImage renderDepth(const MeshRaycaster& scene, const Pose& cam, const CameraIntrinsics& k, bool table, double max_range) {
  DepthImage img;
  img.width = k.width;
  img.height = k.height;
  img.depth.assign(static_cast<std::size_t>(k.width) * k.height, 0.0f);
  const Mat3 r = cam.rotation();
  detail::parallelChunks(static_cast<std::size_t>(k.height), 0, [&](std::size_t b, std::size_t e) {
    for (std::size_t v = b; v < e; ++v)
      for (int u = 0; u < k.width; ++u) {
        const Vec3 dc((u - k.cx) / k.fx, (static_cast<double>(v) - k.cy) / k.fy, 1.0);
        const double len = dc.norm();
        const Vec3 d = r * (dc / len);
        const double t_max = max_range * len;  // depth max_range along this ray
        double t = scene.cast(cam.p, d, t_max);
        if (table && d.z() < -1e-12) {
          const double tt = -cam.p.z() / d.z();
          if (tt > 0 && tt < t_max && (t < 0 || tt < t)) t = tt;
        }
        if (t > 0) img.depth[v * k.width + u] = static_cast<float>(t / len);
      }
  });
  return img;
}

void applyDepthNoise(DepthImage& img, const DepthNoise& nz, double fx, Rng& rng) {
  if (!nz.enabled) return;
  const int w = img.width, h = img.height;
  auto idx = [w](int u, int v) { return static_cast<std::size_t>(v) * w + u; };
  // Depth edges on the noise-free image, dilated: a stereo/structured-light sensor loses these.
  std::vector<char> edge(img.depth.size(), 0), band(img.depth.size(), 0);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const float z = img.depth[idx(u, v)];
      if (z <= 0) continue;
      const int du[4] = {1, -1, 0, 0}, dv[4] = {0, 0, 1, -1};
      for (int k = 0; k < 4; ++k) {
        const int uu = u + du[k], vv = v + dv[k];
        if (uu < 0 || vv < 0 || uu >= w || vv >= h) continue;
        const float zn = img.depth[idx(uu, vv)];
        if (zn <= 0 || std::abs(zn - z) > nz.edge_threshold) edge[idx(u, v)] = 1;
      }
    }
  const int dl = nz.edge_dilation;
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      if (!edge[idx(u, v)]) continue;
      for (int dv = -dl; dv <= dl; ++dv)
        for (int du = -dl; du <= dl; ++du) {
          const int uu = u + du, vv = v + dv;
          if (uu >= 0 && vv >= 0 && uu < w && vv < h) band[idx(uu, vv)] = 1;
        }
    }
  const double fb = fx * nz.baseline;
  for (std::size_t i = 0; i < img.depth.size(); ++i) {
    double z = img.depth[i];
    if (z <= 0) continue;
    if (band[i] && rng.uniform() < nz.edge_dropout) {
      img.depth[i] = 0;
      continue;
    }
    const double sigma = nz.sigma_a + nz.sigma_b * (z - nz.sigma_z0) * (z - nz.sigma_z0);
    z += sigma * rng.normal();
    if (nz.disparity_step > 0 && z > 0) {
      // Disparity d = f b / z is measured in steps of disparity_step pixels: dz ~ z^2 / (f b) * step.
      const double d = std::round(fb / z / nz.disparity_step) * nz.disparity_step;
      z = d > 0 ? fb / d : 0;
    }
    img.depth[i] = static_cast<float>(std::max(0.0, z));
  }
}

PointCloud depthToCloud(const DepthImage& img, const Pose& cam, const CameraIntrinsics& k, double table_threshold, int view) {
  PointCloud c;
  // Every index up to `view` names this camera, so that the cloud is valid on its own (the points
  // carry index `view`; ASan found viewpointOf() reading past a one-entry list here).
  c.viewpoints.assign(static_cast<std::size_t>(std::max(0, view)) + 1, cam.p);
  const Mat3 r = cam.rotation();
  for (int v = 0; v < img.height; ++v)
    for (int u = 0; u < img.width; ++u) {
      const double z = img.at(u, v);
      if (z <= 0) continue;
      const Vec3 pc((u - k.cx) / k.fx * z, (v - k.cy) / k.fy * z, z);
      const Vec3 pw = r * pc + cam.p;
      if (pw.z() < table_threshold) continue;
      c.points.push_back(pw);
      c.view.push_back(view);
    }
  return c;
}

ScanResult scanMesh(const TriangleMesh& mesh, double yaw, const ScanOptions& o, std::uint64_t seed) {
  o.validate();
  if (!std::isfinite(yaw)) throw InputError("scan: yaw is not finite");
  ScanResult res;
  res.placement = placeOnTable(mesh, yaw);
  res.world_mesh = mesh.transformed(res.placement.pose());
  res.target = res.world_mesh.bounds().center();
  res.cameras = rigCameraPoses(res.target, o);
  const MeshRaycaster scene(res.world_mesh);
  res.cloud.viewpoints.clear();
  for (int v = 0; v < o.views; ++v) {
    const Pose& cam = res.cameras[static_cast<std::size_t>(v)];
    res.cloud.viewpoints.push_back(cam.p);
    DepthImage img = renderDepth(scene, cam, o.intrinsics, o.table, o.max_range);
    Rng rng(seed, static_cast<std::uint64_t>(v));
    applyDepthNoise(img, o.noise, o.intrinsics.fx, rng);
    PointCloud part = depthToCloud(img, cam, o.intrinsics, o.table_threshold, v);
    if (part.size() < static_cast<std::size_t>(o.normal_min_neighbours)) {
      res.dropped_sparse += part.size();
      continue;
    }
    // Normals within the view, before merging (reference-parameters.md), oriented towards this
    // view's camera; the view index is restored for the points that remain.
    part.view.clear();
    part.viewpoints = {cam.p};
    try {
      res.dropped_sparse += estimateNormals(part, o.normal_radius, o.normal_min_neighbours, false);
    } catch (const InputError&) {
      res.dropped_sparse += part.size();
      continue;
    }
    part.view.assign(part.points.size(), v);
    res.cloud.points.insert(res.cloud.points.end(), part.points.begin(), part.points.end());
    res.cloud.normals.insert(res.cloud.normals.end(), part.normals.begin(), part.normals.end());
    res.cloud.view.insert(res.cloud.view.end(), part.view.begin(), part.view.end());
  }
  if (res.cloud.empty())
    throw InputError("scan: the cameras see no point of the object above the table (is the mesh in metres?)");
  return res;
}

}  // namespace poegrasp
