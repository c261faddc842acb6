// Bad and unusual inputs at the library level: clouds with NaN/Inf, duplicate points, too few
// points, an enormous cloud, a cloud in millimetres or far from the origin, a model learned for
// another hand. Each either works (and the test says what "works" means) or is an InputError
// whose message names the file and the problem.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <csignal>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "poegrasp/cloud/cloud_checks.hpp"
#include "poegrasp/cloud/cloud_io.hpp"
#include "poegrasp/core/error.hpp"
#include "poegrasp/core/interrupt.hpp"
#include "poegrasp/features/surface_features.hpp"
#include "poegrasp/hand/urdf_hand.hpp"
#include "poegrasp/learning/grasp_model.hpp"
#include "robust_util.hpp"

using namespace poegrasp;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

namespace {

/// A sphere of radius 5 cm seen from +x: a smooth surface with known curvature 1/r = 20 1/m.
PointCloud sphereCloud(int n, const Vec3& centre = Vec3(0, 0, 0.05)) {
  PointCloud c;
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / n, r = std::sqrt(1 - z * z), phi = golden * i;
    const Vec3 d(r * std::cos(phi), r * std::sin(phi), z);
    if (d.x() < -0.2) continue;  // the half facing the camera, as a sensor sees it
    c.points.push_back(centre + 0.05 * d);
  }
  c.viewpoints.push_back(centre + Vec3(1.0, 0, 0));
  return c;
}

FeatureOptions fastOptions() {
  FeatureOptions o;
  o.threads = 1;
  return o;
}

void expectFinite(const FeatureCloud& f) {
  for (const auto& s : f.features) {
    ASSERT_TRUE(s.p.allFinite());
    ASSERT_TRUE(s.q.coeffs().allFinite());
    ASSERT_TRUE(s.r.allFinite());
  }
}

std::string tmpFile(const std::string& name) {
  static const std::string dir = robust::freshDir("inputs");  // removed when the test exits
  return (fs::path(dir) / name).string();
}

}  // namespace

TEST(CloudInput, NanAndInfPointsAreSkippedAndCounted) {
  const std::string path = tmpFile("nan.pcd");
  robust::writeText(path,
                    "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 5\nHEIGHT 1\n"
                    "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 5\nDATA ascii\n"
                    "0 0 0\nnan 0 0\n0.01 inf 0\n-inf 0 0\n0 0 0.01\n");
  CloudReadInfo info;
  const PointCloud c = loadPcd(path, &info);
  EXPECT_EQ(c.size(), 2u);
  EXPECT_EQ(info.skipped_nonfinite, 3u);
  for (const auto& p : c.points) EXPECT_TRUE(p.allFinite());
}

TEST(CloudInput, AllNanCloudIsAnInputErrorNamingTheFile) {
  const std::string path = tmpFile("allnan.ply");
  robust::writeText(path, "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                          "property float z\nend_header\nnan nan nan\nnan 0 0\n");
  try {
    loadPly(path);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(path));
    EXPECT_THAT(e.what(), HasSubstr("NaN"));
  }
}

TEST(CloudInput, NanPointsGivenDirectlyToFeaturesDoNotPoisonThem) {
  // A caller may build a PointCloud itself: NaN points must not turn into NaN features.
  PointCloud c = sphereCloud(3000);
  c.points.insert(c.points.begin() + 10, Vec3(std::nan(""), 0, 0));
  try {
    const FeatureCloud f = computeFeatures(c, fastOptions(), 1);
    expectFinite(f);
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("point cloud"));
  }
}

TEST(CloudInput, DuplicatePointsGiveFiniteFeaturesWithTheSameCurvature) {
  const PointCloud once = sphereCloud(3000);
  PointCloud twice = once;
  twice.points.insert(twice.points.end(), once.points.begin(), once.points.end());
  const FeatureCloud a = computeFeatures(once, fastOptions(), 1), b = computeFeatures(twice, fastOptions(), 1);
  expectFinite(b);
  ASSERT_GT(b.size(), a.size());
  // Every point counted twice weighs the neighbourhood fits evenly: the mean curvature of the
  // surface must stay what it was (within 5 %, the spread of the fit over a 1.5 cm radius).
  auto meanCurvature = [](const FeatureCloud& f) {
    double k = 0;
    for (const auto& s : f.features) k += 0.5 * (s.r[0] + s.r[1]);
    return k / static_cast<double>(f.size());
  };
  EXPECT_NEAR(meanCurvature(b), meanCurvature(a), 0.05 * std::abs(meanCurvature(a)));
}

TEST(CloudInput, AllPointsIdenticalIsAnInputErrorOrFinite) {
  PointCloud c;
  c.points.assign(50, Vec3(0.1, 0.2, 0.3));
  c.viewpoints.push_back(Vec3(1, 0, 0));
  try {
    expectFinite(computeFeatures(c, fastOptions(), 1));
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("point cloud"));
  }
}

TEST(CloudInput, TooFewPointsIsAnInputErrorSayingHowMany) {
  PointCloud c = sphereCloud(3000);
  c.points.resize(5);
  try {
    computeFeatures(c, fastOptions(), 1);
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("5 points"));
  }
}

TEST(CloudInput, EnormousCloudIsVoxelDownsampledBelowTheLimitWithALogLine) {
  const PointCloud big = sphereCloud(60000);
  ::testing::internal::CaptureStderr();
  const PointCloud small = limitCloudSize(big, "big.pcd", 5000);
  const std::string log = ::testing::internal::GetCapturedStderr();
  EXPECT_LE(small.size(), 5000u);
  EXPECT_GT(small.size(), 500u);  // the smallest voxel that fits, not a wasteful one
  EXPECT_THAT(log, HasSubstr("big.pcd"));
  EXPECT_THAT(log, HasSubstr("voxel-downsampled"));
  // Centroids of voxels stay on the object: within a voxel diagonal of the sphere surface.
  for (const auto& p : small.points) EXPECT_NEAR((p - Vec3(0, 0, 0.05)).norm(), 0.05, 0.02);
  // Under the limit: unchanged, silently.
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(limitCloudSize(small, "small.pcd", 5000).size(), small.size());
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
}

TEST(CloudInput, WildCoordinatesDoNotOverflowTheVoxelGrid) {
  PointCloud c = sphereCloud(2000);
  c.points[0] = Vec3(1e30, -1e30, 3e38);
  const PointCloud d = limitCloudSize(c, "wild.pcd", 100);
  EXPECT_LE(d.size(), 100u);
}

TEST(CloudInput, CloudInMillimetresIsWarnedAbout) {
  PointCloud mm = sphereCloud(2000);
  for (auto& p : mm.points) p *= 1000.0;
  ::testing::internal::CaptureStderr();
  const auto w = checkCloud(mm, "mm.pcd");
  const std::string log = ::testing::internal::GetCapturedStderr();
  ASSERT_EQ(w.size(), 2u);  // 100 m wide, and its centroid 50 m up
  EXPECT_THAT(w[0], HasSubstr("mm.pcd"));
  EXPECT_THAT(w[0], HasSubstr("millimetres"));
  EXPECT_THAT(log, HasSubstr("millimetres"));
  EXPECT_TRUE(checkCloud(sphereCloud(2000), "m.pcd").empty());
}

TEST(CloudInput, ObjectFarFromTheOriginIsWarnedAboutAndHasTheSameFeatures) {
  const Vec3 offset(100.0, -50.0, 0.0);
  const PointCloud near = sphereCloud(3000);
  PointCloud far = near;
  for (auto& p : far.points) p += offset;
  for (auto& v : far.viewpoints) v += offset;
  const auto w = checkCloud(far, "far.pcd");
  ASSERT_EQ(w.size(), 1u);
  EXPECT_THAT(w[0], HasSubstr("from the origin"));
  const FeatureCloud a = computeFeatures(near, fastOptions(), 7), b = computeFeatures(far, fastOptions(), 7);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    // 100 m offsets cost about 1e-14 m of double precision per coordinate; 1e-9 m and 1e-6 in
    // normals and 1e-3 1/m in curvature are far below anything that changes a grasp.
    EXPECT_NEAR((b.features[i].p - a.features[i].p - offset).norm(), 0.0, 1e-9);
    EXPECT_NEAR((b.features[i].normal() - a.features[i].normal()).norm(), 0.0, 1e-6);
    EXPECT_NEAR((b.features[i].r - a.features[i].r).norm(), 0.0, 1e-3);
  }
}

TEST(ModelInput, ModelLearnedForAnotherHandIsRefusedNamingBothHands) {
  const auto hand = loadUrdfHand(std::string(POEGRASP_SOURCE_DIR) + "/hands/dlr_hit2/hand.yaml");
  ModelFile m;
  m.hand_name = "gripper";
  m.hand_joints = {"finger_joint"};
  try {
    checkModelHand(m, *hand, "gripper_model.json");
    FAIL() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("gripper_model.json"));
    EXPECT_THAT(e.what(), HasSubstr("'gripper'"));
    EXPECT_THAT(e.what(), HasSubstr("'" + hand->description().name + "'"));
  }
}

TEST(Interrupt, FlagIsSetByRequestAndThrowsInterrupted) {
  interrupt::reset();
  EXPECT_FALSE(interrupt::requested());
  EXPECT_NO_THROW(interrupt::throwIfRequested());
  interrupt::request();
  EXPECT_TRUE(interrupt::requested());
  try {
    interrupt::throwIfRequested();
    FAIL() << "no Interrupted";
  } catch (const Interrupted& e) {
    EXPECT_STREQ(e.what(), "interrupted");
    // Interrupted is a poegrasp::Error but not an InputError: it must not exit 2.
    EXPECT_EQ(dynamic_cast<const InputError*>(static_cast<const Error*>(&e)), nullptr);
  }
  interrupt::reset();
}

TEST(Interrupt, FirstSignalOnlySetsTheFlag) {
  interrupt::reset();
  interrupt::install();
  raise(SIGINT);  // handled: the process goes on
  EXPECT_TRUE(interrupt::requested());
  interrupt::reset();
  signal(SIGINT, SIG_DFL);
  signal(SIGTERM, SIG_DFL);
}
