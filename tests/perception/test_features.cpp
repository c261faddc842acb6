// Surface features (Sec. 3.2) on scanned shapes of known curvature.
#include <algorithm>

#include "poegrasp/camera/depth_camera.hpp"
#include "poegrasp/features/surface_features.hpp"
#include "poegrasp/objects/object_model.hpp"
#include "test_util.hpp"

namespace poegrasp {
namespace {

double median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

FeatureCloud scanFeatures(const TriangleMesh& mesh, int views, std::uint64_t seed, FeatureOptions fo = {}) {
  ScanOptions o;
  o.views = views;
  return computeFeatures(scanMesh(mesh, 0.0, o, seed).cloud, fo, seed);
}

// Tolerances. At 0.7 m the depth noise is sigma_z = 1.37 mm with 1.5 mm quantisation steps; a
// quadric over a 15 mm radius disc then has a per-point curvature error of several 1/m (about
// sigma_z / r^2 times a small factor), so single points are not compared: the median over a few
// hundred interior points is, within 15 % of 1/R for curved directions and 3 1/m for flat ones
// (measured errors are well inside: see docs/perception.md).

TEST(Features, SphereGivesOneOverRTwice) {
  const double R = 0.04;
  const FeatureCloud f = scanFeatures(makeSphereObject(R, 96).mesh, 7, 11);
  const Vec3 c(0, 0, R);
  std::vector<double> k1, k2;
  std::size_t outward = 0;
  for (const auto& s : f.features) {
    const Vec3 n_true = (s.p - c).normalized();
    outward += s.normal().dot(n_true) > 0.9;
    if (n_true.z() > -0.2 && n_true.z() < 0.8) {
      k1.push_back(s.r[0]);
      k2.push_back(s.r[1]);
    }
    EXPECT_GE(s.r[0], s.r[1]);
  }
  ASSERT_GT(k1.size(), 500u);
  EXPECT_GT(outward, 0.98 * f.size()) << "normals point out of the sphere";
  EXPECT_NEAR(median(k1), 1 / R, 0.15 / R);
  EXPECT_NEAR(median(k2), 1 / R, 0.15 / R);
}

TEST(Features, CylinderGivesOneOverRAndZero) {
  const double R = 0.04;
  const FeatureCloud f = scanFeatures(makeCylinderObject(R, 0.12).mesh, 7, 12);
  std::vector<double> k1, k2, pdz;
  for (const auto& s : f.features)
    if (s.p.z() > 0.03 && s.p.z() < 0.09 && std::hypot(s.p.x(), s.p.y()) > 0.9 * R) {
      k1.push_back(s.r[0]);
      k2.push_back(s.r[1]);
      pdz.push_back(std::abs(s.principalDirection().z()));
    }
  ASSERT_GT(k1.size(), 500u);
  EXPECT_NEAR(median(k1), 1 / R, 0.15 / R);
  EXPECT_NEAR(median(k2), 0.0, 3.0);
  // (k1 - k2) / k1 ~ 1: no random rotation, so the first principal direction stays horizontal.
  EXPECT_LT(median(pdz), 0.2);
}

TEST(Features, PlaneGivesZeroCurvature) {
  const FeatureCloud f = scanFeatures(makeProceduralObject("slab").mesh, 1, 13);
  std::vector<double> k1, k2;
  for (const auto& s : f.features)
    if (std::abs(s.p.x()) < 0.1 && std::abs(s.p.y()) < 0.1 && s.p.z() > 0.015) {
      k1.push_back(s.r[0]);
      k2.push_back(s.r[1]);
      EXPECT_GT(s.normal().z(), 0.9);
    }
  ASSERT_GT(k1.size(), 1000u);
  EXPECT_NEAR(median(k1), 0.0, 3.0);
  EXPECT_NEAR(median(k2), 0.0, 3.0);
}

TEST(Features, FramesAreOrthonormalRightHandedWithTheNormalAsZ) {
  const FeatureCloud f = scanFeatures(makeProceduralObject("mug").mesh, 1, 14);
  ASSERT_GT(f.size(), 1000u);
  for (const auto& s : f.features) {
    const Mat3 r = s.q.toRotationMatrix();
    EXPECT_LT((r.transpose() * r - Mat3::Identity()).norm(), 1e-9);
    EXPECT_NEAR(r.determinant(), 1.0, 1e-9);
    EXPECT_NEAR(std::abs(s.principalDirection().dot(s.normal())), 0.0, 1e-9);
    // One view: every normal faces its camera.
    EXPECT_GT(s.normal().dot(f.viewpoints[0] - s.p), 0.0);
  }
}

TEST(Features, AmbiguitySamplingOnASphereSpreadsTheFrameAboutTheNormal) {
  EXPECT_NEAR(ambiguityRotationSigma(25, 25), M_PI, 1e-12);
  EXPECT_NEAR(ambiguityRotationSigma(25, 0), M_PI * std::exp(-100.0), 1e-15);
  EXPECT_NEAR(ambiguityRotationSigma(0, 0), M_PI, 1e-12);
  const double R = 0.04;
  const FeatureCloud f = scanFeatures(makeSphereObject(R, 96).mesh, 7, 15);
  int bins[4] = {0, 0, 0, 0};
  int n = 0;
  for (const auto& s : f.features) {
    const Vec3 nn = s.normal();
    if (std::abs(nn.z()) > 0.8) continue;
    const Vec3 e1 = Vec3::UnitZ().cross(nn).normalized(), e2 = nn.cross(e1);
    const double a = std::atan2(s.principalDirection().dot(e2), s.principalDirection().dot(e1));
    ++bins[std::min(3, static_cast<int>((a + M_PI) / (M_PI / 2)))];
    ++n;
  }
  ASSERT_GT(n, 1000);
  // Near-uniform angle: each quarter holds 25 % (+- 8 %: the umbilic test is only near-umbilic
  // under noise, so the spread is wide but not exactly uniform).
  for (int b : bins) EXPECT_NEAR(static_cast<double>(b) / n, 0.25, 0.08);
}

TEST(Features, ResultsDoNotDependOnTheThreadCount) {
  ScanOptions o;
  const PointCloud c = scanMesh(makeProceduralObject("bowl").mesh, 0.0, o, 16).cloud;
  FeatureOptions a, b;
  a.threads = 1;
  b.threads = 2;
  const FeatureCloud fa = computeFeatures(c, a, 99), fb = computeFeatures(c, b, 99);
  ASSERT_EQ(fa.size(), fb.size());
  for (std::size_t i = 0; i < fa.size(); ++i) {
    ASSERT_EQ(fa.features[i].p, fb.features[i].p);
    ASSERT_EQ(fa.features[i].q.coeffs(), fb.features[i].q.coeffs());
    ASSERT_EQ(fa.features[i].r, fb.features[i].r);
  }
  const FeatureCloud fc = computeFeatures(c, a, 100);
  EXPECT_NE(fa.features[0].q.coeffs(), fc.features[0].q.coeffs()) << "another seed, another ambiguity draw";
}

TEST(Features, OptionsDownsamplingAndOutliers) {
  ScanOptions o;
  const PointCloud c = scanMesh(makeProceduralObject("box").mesh, 0.0, o, 17).cloud;
  FeatureOptions fo;
  fo.voxel_size = 0.003;
  fo.outlier_radius = 0.005;
  FeatureStats st;
  const FeatureCloud f = computeFeatures(c, fo, 1, &st);
  EXPECT_LT(st.after_downsampling, st.input_points);
  EXPECT_EQ(st.features, f.size());
  EXPECT_FALSE(st.brief().empty());
  FeatureOptions bad;
  bad.radius = -1;
  test::expectInputError([&] { bad.validate(); }, {"FeatureOptions.radius"});
  bad = {};
  bad.min_neighbours = 3;
  test::expectInputError([&] { bad.validate(); }, {"FeatureOptions.min_neighbours", ">= 6"});
}

TEST(Features, TooSmallCloudsAreInputErrors) {
  PointCloud empty;
  test::expectInputError([&] { computeFeatures(empty, {}, 1); }, {"empty"});
  PointCloud few;
  for (int i = 0; i < 5; ++i) few.points.emplace_back(0.001 * i, 0, 0);
  test::expectInputError([&] { computeFeatures(few, {}, 1); }, {"5 points", "fewer than the 10"});
  PointCloud sparse;  // enough points, but 1 m apart
  for (int i = 0; i < 50; ++i) sparse.points.emplace_back(1.0 * i, 0, 0);
  test::expectInputError([&] { computeFeatures(sparse, {}, 1); }, {"neighbours within"});
}

}  // namespace
}  // namespace poegrasp
