// Meshes, readers, procedural objects, object directories.
#include <fstream>

#include "poegrasp/core/io.hpp"
#include "poegrasp/mesh/triangle_mesh.hpp"
#include "poegrasp/objects/object_model.hpp"
#include "test_util.hpp"

namespace poegrasp {
namespace {

TEST(Procedural, EveryObjectIsClosedAndOutward) {
  for (const auto& name : proceduralObjectNames()) {
    SCOPED_TRACE(name);
    const ObjectModel o = makeProceduralObject(name);
    EXPECT_EQ(countNonManifoldEdges(o.mesh), 0u) << "every edge must be shared by exactly two triangles";
    EXPECT_GT(signedVolume(o.mesh), 0.0) << "outward normals give a positive signed volume";
    const auto b = o.mesh.bounds();
    EXPECT_NEAR(b.min().z(), 0.0, 1e-9) << "base at z = 0";
    EXPECT_GT(b.diagonal().minCoeff(), 0.01);
    EXPECT_LT(b.diagonal().maxCoeff(), 0.35);
    ASSERT_FALSE(o.pieces.empty());
    for (const auto& p : o.pieces) {
      EXPECT_EQ(countNonManifoldEdges(p), 0u);
      EXPECT_GT(signedVolume(p), 0.0);
    }
  }
}

TEST(Procedural, MugHasAHollowCupAndAHandleFingersFit) {
  const ObjectModel mug = makeProceduralObject("mug");
  const auto b = mug.mesh.bounds();
  EXPECT_NEAR(b.max().z(), 0.095, 1e-6);
  EXPECT_NEAR(b.min().x(), -0.04, 1e-4);
  // The handle reaches x = R - 5 mm + 36 mm + 6 mm: its inner side 25 mm from the wall.
  EXPECT_NEAR(b.max().x(), 0.04 - 0.005 + 0.036 + 0.006, 1e-4);
  // Hollow: the cup's solid volume is the wall and bottom, far below the full cylinder's.
  const double full = M_PI * 0.04 * 0.04 * 0.095;
  EXPECT_LT(signedVolume(mug.mesh), 0.35 * full);
  EXPECT_GT(mug.pieces.size(), 16u);
}

TEST(Procedural, UnknownNameListsTheKnownOnes) {
  test::expectInputError([] { makeProceduralObject("teapot"); }, {"teapot", "mug", "vitamin_tube"});
}

TEST(ConvexHull, CubeHullHasSixFacesWorthOfTriangles) {
  std::vector<Vec3> pts;
  for (int i = 0; i < 8; ++i) pts.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  pts.emplace_back(0.5, 0.5, 0.5);  // interior point: not a hull vertex of any face
  const TriangleMesh h = convexHullMesh(pts);
  EXPECT_EQ(h.triangles.size(), 12u);
  EXPECT_NEAR(signedVolume(h), 1.0, 1e-12);
  EXPECT_EQ(countNonManifoldEdges(h), 0u);
}

TEST(MeshIo, StlBinaryAsciiAndObjRoundTrip) {
  const std::string dir = test::tempDir("meshio");
  const ObjectModel box = makeBoxObject(0.1, 0.05, 0.15);
  writeStl(dir + "/box.stl", box.mesh);
  writeObj(dir + "/box.obj", box.mesh);
  const TriangleMesh a = readMesh(dir + "/box.stl");
  const TriangleMesh b = readMesh(dir + "/box.obj");
  EXPECT_EQ(a.triangles.size(), box.mesh.triangles.size());
  EXPECT_EQ(a.vertices.size(), box.mesh.vertices.size()) << "binary STL corners are welded back";
  EXPECT_NEAR(signedVolume(a), 0.1 * 0.05 * 0.15, 1e-9);  // float32 storage: 1e-7 relative
  EXPECT_NEAR(signedVolume(b), 0.1 * 0.05 * 0.15, 1e-12);
  // ASCII STL of one tetrahedron.
  std::ofstream(dir + "/tet.stl") << "solid t\n"
                                     "facet normal 0 0 0\nouter loop\nvertex 0 0 0\nvertex 0 0.1 0\nvertex 0.1 0 0\nendloop\nendfacet\n"
                                     "facet normal 0 0 0\nouter loop\nvertex 0 0 0\nvertex 0.1 0 0\nvertex 0 0 0.1\nendloop\nendfacet\n"
                                     "facet normal 0 0 0\nouter loop\nvertex 0 0 0\nvertex 0 0 0.1\nvertex 0 0.1 0\nendloop\nendfacet\n"
                                     "facet normal 0 0 0\nouter loop\nvertex 0.1 0 0\nvertex 0 0.1 0\nvertex 0 0 0.1\nendloop\nendfacet\n"
                                     "endsolid t\n";
  const TriangleMesh t = readMesh(dir + "/tet.stl");
  EXPECT_EQ(t.vertices.size(), 4u);
  EXPECT_EQ(countNonManifoldEdges(t), 0u);
  EXPECT_NEAR(signedVolume(t), 0.1 * 0.1 * 0.1 / 6, 1e-12);
}

TEST(MeshIo, PlyAsciiAndBinary) {
  const std::string dir = test::tempDir("meshply");
  std::ofstream(dir + "/t.ply") << "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                                   "element face 4\nproperty list uchar int vertex_indices\nend_header\n"
                                   "0 0 0\n0.1 0 0\n0 0.1 0\n0 0 0.1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  const TriangleMesh a = readMesh(dir + "/t.ply");
  EXPECT_NEAR(signedVolume(a), 0.1 * 0.1 * 0.1 / 6, 1e-9);
  {
    std::ofstream o(dir + "/b.ply", std::ios::binary);
    o << "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty double x\nproperty double y\nproperty double z\n"
         "element face 4\nproperty list uchar uint vertex_indices\nend_header\n";
    const double v[12] = {0, 0, 0, 0.1, 0, 0, 0, 0.1, 0, 0, 0, 0.1};
    o.write(reinterpret_cast<const char*>(v), sizeof(v));
    const std::uint32_t f[4][3] = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
    for (const auto& t : f) {
      const std::uint8_t n = 3;
      o.write(reinterpret_cast<const char*>(&n), 1);
      o.write(reinterpret_cast<const char*>(t), 12);
    }
  }
  const TriangleMesh b = readMesh(dir + "/b.ply");
  EXPECT_NEAR(signedVolume(b), 0.1 * 0.1 * 0.1 / 6, 1e-15);
}

TEST(MeshIo, MillimetreMeshIsDetected) {
  const std::string dir = test::tempDir("meshmm");
  ObjectModel box = makeBoxObject(100, 50, 152);  // millimetres by mistake
  writeStl(dir + "/mesh.stl", box.mesh);
  test::expectInputError([&] { readMesh(dir + "/mesh.stl"); },
                         {"mesh.stl", "extent 152 m", "looks like millimetres", "scale by 0.001"});
  const ObjectModel tiny = makeBoxObject(0.0001, 0.0001, 0.0001);
  writeStl(dir + "/tiny.stl", tiny.mesh);
  test::expectInputError([&] { readMesh(dir + "/tiny.stl"); }, {"tiny.stl", "below 1 mm"});
}

TEST(MeshIo, BadMeshesAreRejectedClearly) {
  const std::string dir = test::tempDir("meshbad");
  std::ofstream(dir + "/empty.obj") << "# nothing\n";
  test::expectInputError([&] { readMesh(dir + "/empty.obj"); }, {"empty.obj", "no triangles"});
  std::ofstream(dir + "/nan.obj") << "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n";
  test::expectInputError([&] { readMesh(dir + "/nan.obj"); }, {"nan.obj", "not finite"});
  std::ofstream(dir + "/flat.obj") << "v 0 0 0\nv 0.1 0 0\nv 0.2 0 0\nf 1 2 3\n";
  test::expectInputError([&] { readMesh(dir + "/flat.obj"); }, {"flat.obj", "degenerate"});
  std::ofstream(dir + "/idx.obj") << "v 0 0 0\nv 0.1 0 0\nv 0.2 0 0\nf 1 2 7\n";
  test::expectInputError([&] { readMesh(dir + "/idx.obj"); }, {"idx.obj:4", "out of range"});
  std::ofstream(dir + "/short.stl") << std::string(90, 'x');
  test::expectInputError([&] { readMesh(dir + "/short.stl"); }, {"short.stl", "truncated"});
  test::expectInputError([&] { readMesh(dir + "/missing.stl"); }, {"missing.stl", "no such file"});
  test::expectInputError([&] { readMesh(dir + "/x.dae"); }, {"x.dae", "unknown mesh extension"});
}

TEST(Objects, ObjectDirectoryRoundTripWithPieces) {
  const std::string dir = test::tempDir("objdir") + "/mug";
  ObjectModel mug = makeProceduralObject("mug");
  saveObjectDir(dir, mug);
  const ObjectModel back = loadObjectDir(dir);
  EXPECT_EQ(back.name, "mug");
  EXPECT_DOUBLE_EQ(back.mass, mug.mass);
  EXPECT_EQ(back.pieces.size(), mug.pieces.size()) << "one o group per convex piece";
  EXPECT_NEAR(signedVolume(back.mesh), signedVolume(mug.mesh), 1e-8);
}

TEST(Objects, ManifestErrorsNameFileAndKey) {
  const std::string dir = test::tempDir("objbad");
  writeStl(dir + "/mesh.stl", makeBoxObject(0.1, 0.1, 0.1).mesh);
  writeFileAtomic(dir + "/object.yaml", "mass: -1\n");
  test::expectInputError([&] { loadObjectDir(dir); }, {"object.yaml:1", "mass", "> 0"});
  writeFileAtomic(dir + "/object.yaml", "mas: 0.2\n");
  test::expectInputError([&] { loadObjectDir(dir); }, {"object.yaml:1", "unknown key 'mas'"});
  std::filesystem::remove(dir + "/object.yaml");
  EXPECT_DOUBLE_EQ(loadObjectDir(dir).mass, 0.1) << "default mass";
  test::expectInputError([&] { loadObjectDir(dir + "/nope"); }, {"nope", "not an object directory"});
}

TEST(Objects, YcbMugLoadsWithItsDecomposition) {
  const std::string dir = test::sharedDir() + "/data/objects/ycb/025_mug";
  if (!std::filesystem::exists(dir)) GTEST_SKIP() << "shared data not present";
  const ObjectModel mug = loadObjectDir(dir);
  EXPECT_GT(mug.mesh.triangles.size(), 10000u);
  EXPECT_GT(mug.pieces.size(), 5u);
  const double extent = mug.mesh.bounds().diagonal().maxCoeff();
  EXPECT_GT(extent, 0.08);
  EXPECT_LT(extent, 0.15);
}

}  // namespace
}  // namespace poegrasp
