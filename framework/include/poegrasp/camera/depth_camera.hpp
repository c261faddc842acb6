// A simulated depth camera (evaluation.md "Cameras and point clouds"): ray-cast depth images of a
// mesh on a table, a Kinect-like noise model, and the 1- and 7-view rigs of the paper.
//
// World frame: table top z = 0, z up. The object is its mesh as given, turned by `yaw` about z and
// lowered until its lowest point touches the table; x and y are otherwise unchanged.
// Camera frame (OpenCV): x right, y down, z along the optical axis; poses are camera-to-world.
// Rigs: the front camera (1 view) sits on the -x side of the object looking towards +x (the robot's
// side); 7 views spread their azimuths evenly over 200 deg centred on the front. Every camera is
// `distance` (0.7 m) from the object's centre (the centre of its world bounding box), `elevation`
// (35 deg) above the table plane, looking at the centre.
#pragma once
#include <cstdint>
#include <memory>
#include <vector>

#include "poegrasp/cloud/point_cloud.hpp"
#include "poegrasp/mesh/triangle_mesh.hpp"

namespace poegrasp {

struct CameraIntrinsics {
  int width = 640, height = 480;
  double fx = 525.0, fy = 525.0, cx = 319.5, cy = 239.5;  ///< pixels
};

/// Kinect-like depth noise. z is the depth (along the optical axis), noise is applied along the ray.
struct DepthNoise {
  bool enabled = true;
  double sigma_a = 0.0012;        ///< m: axial sigma_z = sigma_a + sigma_b (z - sigma_z0)^2
  double sigma_b = 0.0019;        ///< 1/m
  double sigma_z0 = 0.4;          ///< m
  double baseline = 0.075;        ///< m: disparity quantisation dz = z^2 / (fx b) * disparity_step
  double disparity_step = 0.125;  ///< px (1/8 px sub-pixel disparity); 0 = no quantisation
  double edge_threshold = 0.02;   ///< m: a pixel is at a depth edge if a 4-neighbour differs by more
  double edge_dropout = 0.5;      ///< [0, 1]: probability that a pixel near an edge returns nothing
  int edge_dilation = 1;          ///< px: the edge band is dilated by this much
};

struct ScanOptions {
  CameraIntrinsics intrinsics;
  DepthNoise noise;
  int views = 1;                      ///< 1 or more; the paper uses 1 and 7
  double distance = 0.7;              ///< m from the object centre, (0.1, 5]
  double elevation = 35.0 * M_PI / 180.0;  ///< rad above the table plane, (0, pi/2)
  double front_azimuth = M_PI;        ///< rad: the front camera's azimuth about the centre (pi: on -x)
  double arc = 200.0 * M_PI / 180.0;  ///< rad spanned by the views' azimuths (views > 1)
  bool table = true;                  ///< the z = 0 plane is in the scene
  double table_threshold = 0.005;     ///< m: points with z below are removed (tabletop segmentation)
  double max_range = 3.0;             ///< m: no return beyond
  double normal_radius = 0.015;       ///< m: per-view PCA normals of the output cloud
  int normal_min_neighbours = 10;
  void validate() const;  ///< InputError naming the bad field
};

/// How an object sits in the world: x_world = pose() * x_mesh.
struct ObjectPlacement {
  double yaw = 0;
  Vec3 translation = Vec3::Zero();
  Pose pose() const { return Pose(translation, Quat(Eigen::AngleAxisd(yaw, Vec3::UnitZ()))); }
};
/// Turns the mesh by yaw about z and lowers it onto z = 0.
ObjectPlacement placeOnTable(const TriangleMesh& mesh, double yaw);

/// Camera-to-world poses of the rig looking at `target` (OpenCV camera axes).
std::vector<Pose> rigCameraPoses(const Vec3& target, const ScanOptions& options);

/// Closest-hit ray casting against a mesh with a bounding volume hierarchy. Thread-safe queries.
class MeshRaycaster {
 public:
  explicit MeshRaycaster(const TriangleMesh& mesh);
  ~MeshRaycaster();
  MeshRaycaster(MeshRaycaster&&) noexcept;
  MeshRaycaster& operator=(MeshRaycaster&&) noexcept;
  /// Distance t along `dir` (unit) to the closest triangle within (0, t_max), or a negative value.
  double cast(const Vec3& origin, const Vec3& dir, double t_max) const;
  std::size_t triangleCount() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A depth image: depth along the optical axis (m) per pixel, row-major, 0 = no return.
struct DepthImage {
  int width = 0, height = 0;
  std::vector<float> depth;
  float at(int u, int v) const { return depth[static_cast<std::size_t>(v) * width + u]; }
};

/// Renders the mesh (and the table plane when `table`) from `camera` (camera-to-world), noise-free.
DepthImage renderDepth(const MeshRaycaster& scene, const Pose& camera, const CameraIntrinsics& k, bool table,
                       double max_range);
/// Applies DepthNoise in place: edge dropout (decided on the noise-free image), axial Gaussian
/// noise, then disparity quantisation.
void applyDepthNoise(DepthImage& image, const DepthNoise& noise, double fx, Rng& rng);
/// Back-projects into world points (view index `view`, viewpoint = camera position), dropping
/// points below `table_threshold`.
PointCloud depthToCloud(const DepthImage& image, const Pose& camera, const CameraIntrinsics& k, double table_threshold,
                        int view);

struct ScanResult {
  PointCloud cloud;             ///< merged world-frame cloud, per-view normals, view index per point
  ObjectPlacement placement;
  TriangleMesh world_mesh;      ///< the mesh as placed
  Vec3 target = Vec3::Zero();   ///< the point the cameras look at
  std::vector<Pose> cameras;    ///< camera-to-world
  std::size_t dropped_sparse = 0;  ///< points removed for too few neighbours for a normal
};

/// Scans a mesh with the rig of `options`: each view rendered, noised with Rng(seed, view),
/// back-projected, table points removed, normals estimated within the view, then merged.
/// InputError if the object is not seen at all.
ScanResult scanMesh(const TriangleMesh& mesh, double yaw, const ScanOptions& options, std::uint64_t seed);

}  // namespace poegrasp
