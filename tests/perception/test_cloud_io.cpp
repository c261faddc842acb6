// Point cloud files: PCD (ascii, binary, binary_compressed) and PLY round trips, NaN skipping,
// and clear errors for bad files.
#include <fstream>
#include <limits>

#include "poegrasp/cloud/cloud_io.hpp"
#include "poegrasp/core/io.hpp"
#include "poegrasp/math/random.hpp"
#include "test_util.hpp"

namespace poegrasp {
namespace {

PointCloud twoViewCloud() {
  PointCloud c;
  Rng rng(7, 0);
  for (int i = 0; i < 200; ++i) {
    c.points.emplace_back(rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1), rng.uniform(0, 0.2));
    c.normals.push_back(rng.unitVector());
    c.view.push_back(i % 2);
  }
  c.viewpoints = {Vec3(-0.7, 0, 0.4), Vec3(0, -0.7, 0.4)};
  return c;
}

void expectSame(const PointCloud& a, const PointCloud& b) {
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(b.normals.size(), a.size());
  ASSERT_EQ(b.view.size(), a.size());
  ASSERT_EQ(b.viewpoints.size(), a.viewpoints.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    // float32 in the file: 1e-7 relative of coordinates below 1 m.
    EXPECT_LT((a.points[i] - b.points[i]).norm(), 1e-6);
    EXPECT_LT((a.normals[i] - b.normals[i]).norm(), 1e-6);
    EXPECT_EQ(a.view[i], b.view[i]);
  }
  for (std::size_t v = 0; v < a.viewpoints.size(); ++v) EXPECT_LT((a.viewpoints[v] - b.viewpoints[v]).norm(), 1e-6);
}

TEST(CloudIo, PcdRoundTripsInEveryEncoding) {
  const std::string dir = test::tempDir("pcd");
  const PointCloud c = twoViewCloud();
  for (auto [enc, name] : {std::pair{PcdEncoding::Ascii, "a.pcd"}, std::pair{PcdEncoding::Binary, "b.pcd"},
                           std::pair{PcdEncoding::BinaryCompressed, "c.pcd"}}) {
    SCOPED_TRACE(name);
    savePointCloud(dir + "/" + name, c, enc);
    CloudReadInfo info;
    const PointCloud back = loadPointCloud(dir + "/" + name, &info);
    expectSame(c, back);
    EXPECT_EQ(info.skipped_nonfinite, 0u);
  }
}

TEST(CloudIo, PlyRoundTripsAsciiAndBinary) {
  const std::string dir = test::tempDir("ply");
  const PointCloud c = twoViewCloud();
  savePointCloud(dir + "/a.ply", c, PcdEncoding::Ascii);
  savePointCloud(dir + "/b.ply", c, PcdEncoding::Binary);
  expectSame(c, loadPointCloud(dir + "/a.ply"));
  expectSame(c, loadPointCloud(dir + "/b.ply"));
}

TEST(CloudIo, SingleViewpointTravelsInTheHeader) {
  const std::string dir = test::tempDir("vp");
  PointCloud c;
  for (int i = 0; i < 20; ++i) c.points.emplace_back(0.01 * i, 0, 0.1);
  c.viewpoints = {Vec3(-0.5, 0.1, 0.4)};
  savePointCloud(dir + "/c.pcd", c);
  savePointCloud(dir + "/c.ply", c);
  for (const char* f : {"/c.pcd", "/c.ply"}) {
    const PointCloud b = loadPointCloud(dir + f);
    ASSERT_EQ(b.viewpoints.size(), 1u);
    EXPECT_LT((b.viewpoints[0] - c.viewpoints[0]).norm(), 1e-6);
    EXPECT_TRUE(b.normals.empty());
  }
}

TEST(CloudIo, NanPointsAreSkippedAndCounted) {
  const std::string dir = test::tempDir("nan");
  writeFileAtomic(dir + "/o.pcd",
                  "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 3\nHEIGHT 2\n"
                  "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 6\nDATA ascii\n0 0 0.5\nnan nan nan\n0.1 0 0.5\n0 0.1 0.5\nnan nan nan\n0.1 0.1 0.5\n");
  CloudReadInfo info;
  const PointCloud c = loadPointCloud(dir + "/o.pcd", &info);
  EXPECT_EQ(c.size(), 4u);
  EXPECT_EQ(info.skipped_nonfinite, 2u);
  EXPECT_TRUE(info.organised());
  writeFileAtomic(dir + "/n.ply", "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\n"
                                  "end_header\nnan 0 0\n0 0 inf\n");
  test::expectInputError([&] { loadPointCloud(dir + "/n.ply"); }, {"n.ply", "NaN or Inf"});
}

// 64-bit integer fields ("I 8" / "U 8") are valid PCD, but PCL 1.13 loses their values: a clear
// error naming the field, never a cloud of NaNs.
TEST(CloudIo, SixtyFourBitIntegerFieldsAreRefusedByName) {
  const std::string dir = test::tempDir("int64");
  writeFileAtomic(dir + "/i.pcd",
                  "VERSION 0.7\nFIELDS x y z\nSIZE 4 8 4\nTYPE F U F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\nPOINTS 2\nDATA ascii\n"
                  "1 2 3\n-4 5 -6\n");
  test::expectInputError([&] { loadPointCloud(dir + "/i.pcd"); }, {"i.pcd", "'y'", "64-bit integer"});
}

TEST(CloudIo, BadFilesGiveClearErrors) {
  const std::string dir = test::tempDir("badcloud");
  writeFileAtomic(dir + "/empty.pcd", "");
  test::expectInputError([&] { loadPointCloud(dir + "/empty.pcd"); }, {"empty.pcd", "empty"});
  writeFileAtomic(dir + "/zero.pcd",
                  "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 0\nHEIGHT 1\nPOINTS 0\nDATA ascii\n");
  test::expectInputError([&] { loadPointCloud(dir + "/zero.pcd"); }, {"zero.pcd"});
  writeFileAtomic(dir + "/junk.pcd", "this is not a point cloud\n");
  test::expectInputError([&] { loadPointCloud(dir + "/junk.pcd"); }, {"junk.pcd", "not a readable PCD"});
  // A binary file cut short.
  savePointCloud(dir + "/full.pcd", twoViewCloud(), PcdEncoding::Binary);
  const std::string full = readFile(dir + "/full.pcd");
  // PCL pads binary files to a page: cut deep into the data, not only the padding.
  writeFileAtomic(dir + "/cut.pcd", full.substr(0, 2000));
  test::expectInputError([&] { loadPointCloud(dir + "/cut.pcd"); }, {"cut.pcd"});
  savePointCloud(dir + "/full.ply", twoViewCloud(), PcdEncoding::Binary);
  const std::string fp = readFile(dir + "/full.ply");
  writeFileAtomic(dir + "/cut.ply", fp.substr(0, fp.size() - 100));
  test::expectInputError([&] { loadPointCloud(dir + "/cut.ply"); }, {"cut.ply", "truncated"});
  test::expectInputError([&] { loadPointCloud(dir + "/nofile.pcd"); }, {"nofile.pcd", "no such file"});
  test::expectInputError([&] { loadPointCloud(dir + "/x.xyz"); }, {"x.xyz", "unknown point cloud extension"});
  writeFileAtomic(dir + "/noz.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n0 0\n");
  test::expectInputError([&] { loadPointCloud(dir + "/noz.ply"); }, {"noz.ply", "x, y or z"});
}

TEST(CloudIo, FeatureCloudRoundTrip) {
  const std::string dir = test::tempDir("feat");
  FeatureCloud f;
  Rng rng(3, 0);
  for (int i = 0; i < 50; ++i) {
    SurfaceFeature s;
    s.p = Vec3(rng.uniform(), rng.uniform(), rng.uniform()) * 0.1;
    s.q = rng.uniformRotation();
    s.r = Eigen::Vector2d(30 + i, -i);
    f.features.push_back(s);
  }
  saveFeatureCloud(dir + "/f.pcd", f);
  const FeatureCloud b = loadFeatureCloud(dir + "/f.pcd");
  ASSERT_EQ(b.size(), f.size());
  for (std::size_t i = 0; i < f.size(); ++i) {
    EXPECT_LT(quatAngle(b.features[i].q, f.features[i].q), 1e-5);
    EXPECT_NEAR(b.features[i].r[0], f.features[i].r[0], 1e-4);
  }
}

}  // namespace
}  // namespace poegrasp
