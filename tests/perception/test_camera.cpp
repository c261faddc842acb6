// The simulated depth camera: geometry of the rigs, visibility, noise, coverage, determinism.
#include <set>

#include "poegrasp/camera/depth_camera.hpp"
#include "poegrasp/features/surface_features.hpp"
#include "poegrasp/objects/object_model.hpp"
#include "test_util.hpp"

namespace poegrasp {
namespace {

TEST(Rig, CamerasAreAtDistanceAndElevationLookingAtTheTarget) {
  ScanOptions o;
  o.views = 7;
  const Vec3 target(0.01, 0.02, 0.05);
  const auto poses = rigCameraPoses(target, o);
  ASSERT_EQ(poses.size(), 7u);
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const Vec3 d = poses[i].p - target;
    EXPECT_NEAR(d.norm(), 0.7, 1e-12);
    EXPECT_NEAR(std::asin(d.z() / d.norm()), 35.0 * M_PI / 180, 1e-12);
    EXPECT_LT((poses[i].q * Vec3::UnitZ() - (-d.normalized())).norm(), 1e-12) << "optical axis towards the target";
    EXPECT_LT((poses[i].q * Vec3::UnitY()).z(), 0) << "image y points down";
  }
  // Azimuths span 200 deg centred on the front (-x): the middle camera is the front one.
  EXPECT_LT((poses[3].p - target).normalized().y(), 1e-12);
  EXPECT_LT((poses[3].p - target).x(), 0);
  const double a0 = std::atan2((poses[0].p - target).y(), (poses[0].p - target).x());
  const double a6 = std::atan2((poses[6].p - target).y(), (poses[6].p - target).x());
  EXPECT_NEAR(std::remainder(a6 - a0, 2 * M_PI), -160.0 * M_PI / 180, 1e-9) << "200 deg the long way round = -160 the short";
  o.views = 1;
  const auto one = rigCameraPoses(target, o);
  EXPECT_LT((one[0].p - target).x(), -0.5) << "the single view is on the -x side";
}

TEST(Scan, PlacementTurnsAndLowersOntoTheTable) {
  ObjectModel box = makeBoxObject(0.1, 0.05, 0.15);
  const TriangleMesh raised = box.mesh.transformed(Pose(Vec3(0.01, 0.02, 0.3), Quat::Identity()));
  const ObjectPlacement pl = placeOnTable(raised, M_PI / 2);
  const auto b = raised.transformed(pl.pose()).bounds();
  EXPECT_NEAR(b.min().z(), 0.0, 1e-12);
  EXPECT_NEAR(b.diagonal().x(), 0.05, 1e-12) << "turned by 90 deg: x and y extents swap";
  EXPECT_NEAR(pl.translation.x(), 0.0, 1e-15) << "x, y otherwise unchanged";
}

TEST(Scan, NoiseFreePointsLieOnTheSurfaceAndNormalsFaceTheCamera) {
  const ObjectModel sphere = makeSphereObject(0.04, 96);
  ScanOptions o;
  o.noise.enabled = false;
  const ScanResult s = scanMesh(sphere.mesh, 0.0, o, 1);
  ASSERT_GT(s.cloud.size(), 1000u);
  const Vec3 c(0, 0, 0.04);
  for (std::size_t i = 0; i < s.cloud.size(); ++i) {
    // Facets of a 96 x 48 UV sphere: the sag across a quad diagonal is about
    // R (1 - cos(sqrt(2) pi / 96)) = 43 um.
    EXPECT_LT(std::abs((s.cloud.points[i] - c).norm() - 0.04), 6e-5);
    EXPECT_GT(s.cloud.normals[i].dot(s.cloud.viewpointOf(i) - s.cloud.points[i]), 0.0);
    EXPECT_GE(s.cloud.points[i].z(), o.table_threshold);
  }
}

TEST(Scan, NoisyScanIsDeterministicAndPlausiblyNoisy) {
  const ObjectModel slab = makeProceduralObject("slab");
  ScanOptions o;
  const ScanResult a = scanMesh(slab.mesh, 0.0, o, 5), b = scanMesh(slab.mesh, 0.0, o, 5), c = scanMesh(slab.mesh, 0.0, o, 6);
  ASSERT_EQ(a.cloud.size(), b.cloud.size());
  for (std::size_t i = 0; i < a.cloud.size(); ++i) ASSERT_EQ(a.cloud.points[i], b.cloud.points[i]);
  EXPECT_NE(a.cloud.size() == c.cloud.size() && a.cloud.points == c.cloud.points, true) << "another seed, another cloud";
  // Height of top-face points: noise along rays 35 deg below the horizon at ~0.7 m,
  // sigma_z = 1.37 mm plus quantisation steps of 1.5 mm, projected on z by about sin(35 deg).
  double s2 = 0;
  std::size_t n = 0;
  for (const auto& p : a.cloud.points)
    if (std::abs(p.x()) < 0.1 && std::abs(p.y()) < 0.1 && p.z() > 0.015) {
      s2 += (p.z() - 0.02) * (p.z() - 0.02);
      ++n;
    }
  ASSERT_GT(n, 1000u);
  const double rms = std::sqrt(s2 / n);
  EXPECT_GT(rms, 0.0003);
  EXPECT_LT(rms, 0.0025);
}

TEST(Scan, OneViewOfABoxSeesOnlyTheFacesFacingTheCamera) {
  const ObjectModel box = makeBoxObject(0.1, 0.05, 0.15);
  ScanOptions o;  // front camera on -x, 35 deg up: sees the -x face and the top
  const ScanResult s = scanMesh(box.mesh, 0.0, o, 2);
  ASSERT_GT(s.cloud.size(), 1000u);
  std::size_t near = 0, front = 0, top = 0;
  for (const auto& p : s.cloud.points) {
    const double d_front = std::abs(p.x() + 0.05), d_top = std::abs(p.z() - 0.15);
    // Noise along the ray is ~1.4 mm (1 sigma) plus 0.75 mm quantisation: 1 cm is > 5 sigma.
    EXPECT_LT(std::min(d_front, d_top), 0.01) << "point " << p.transpose() << " is on a hidden face";
    near += std::min(d_front, d_top) < 0.005;
    front += d_front < 0.005;
    top += d_top < 0.005;
  }
  EXPECT_GT(near, 0.99 * s.cloud.size());
  EXPECT_GT(front, 100u);
  EXPECT_GT(top, 100u);
}

TEST(Scan, SevenViewsCoverMoreThanOne) {
  const ObjectModel mug = makeProceduralObject("mug");
  ScanOptions o1, o7;
  o7.views = 7;
  const ScanResult s1 = scanMesh(mug.mesh, 0.3, o1, 3), s7 = scanMesh(mug.mesh, 0.3, o7, 3);
  EXPECT_EQ(s7.cloud.viewpoints.size(), 7u);
  const double c1 = surfaceCoverage(s1.world_mesh, s1.cloud), c7 = surfaceCoverage(s7.world_mesh, s7.cloud);
  EXPECT_GT(c7, c1 + 0.1);
  EXPECT_GT(c1, 0.1);
  std::set<int> views(s7.cloud.view.begin(), s7.cloud.view.end());
  EXPECT_EQ(views.size(), 7u);
}

TEST(Scan, BadOptionsAndUnseenObjectsAreInputErrors) {
  ScanOptions o;
  o.views = 0;
  test::expectInputError([&] { o.validate(); }, {"ScanOptions.views"});
  const ObjectModel box = makeBoxObject(0.1, 0.05, 0.003);  // lower than the table threshold
  test::expectInputError([&] { scanMesh(box.mesh, 0, ScanOptions{}, 1); }, {"see no point"});
}

}  // namespace
}  // namespace poegrasp
