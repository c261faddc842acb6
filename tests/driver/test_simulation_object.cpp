// What the simulator is given of an object: convexity test, the surface-slab decomposition of
// concave meshes without pieces, mass properties, and the result helpers of the HandDriver interface.
#include <gtest/gtest.h>

#include "poegrasp/core/error.hpp"
#include "poegrasp/driver/hand_driver.hpp"
#include "poegrasp/driver/simulation_object.hpp"
#include "poegrasp/geometry/convex.hpp"
#include "poegrasp/math/random.hpp"

using namespace poegrasp;

namespace {
ObjectModel withoutPieces(const std::string& name) {
  ObjectModel o = makeProceduralObject(name);
  o.pieces.clear();
  return o;
}
// Smallest signed distance from p to any of the pieces (negative: inside one).
double distanceToPieces(const std::vector<ConvexPolytope>& hulls, const Vec3& p) {
  double best = 1e9;
  for (const auto& h : hulls) best = std::min(best, signedDistance(h, p));
  return best;
}
}  // namespace

TEST(SimulationObject, ConvexityTest) {
  EXPECT_TRUE(isConvexMesh(makeProceduralObject("cylinder").mesh));
  EXPECT_TRUE(isConvexMesh(makeProceduralObject("box").mesh));
  EXPECT_FALSE(isConvexMesh(makeProceduralObject("bowl").mesh));
  EXPECT_FALSE(isConvexMesh(makeProceduralObject("mug").mesh));
}

TEST(SimulationObject, PieceSources) {
  PieceSource src;
  const ObjectModel mug = makeProceduralObject("mug");
  EXPECT_EQ(simulationPieces(mug, {}, &src).size(), mug.pieces.size());
  EXPECT_EQ(src, PieceSource::Supplied);
  EXPECT_EQ(simulationPieces(withoutPieces("cylinder"), {}, &src).size(), 1u);
  EXPECT_EQ(src, PieceSource::ConvexMesh);
  EXPECT_GT(simulationPieces(withoutPieces("bowl"), {}, &src).size(), 20u);
  EXPECT_EQ(src, PieceSource::SurfaceSlabs);
  EXPECT_STREQ(toString(PieceSource::SurfaceSlabs), "surface_slabs");
}

// The bowl and the mug made into slabs stay hollow (the cavity's centre is well clear of every
// slab) and the slabs cover the surface (surface samples are on or inside a slab).
TEST(SimulationObject, SlabsKeepCavitiesAndCoverTheSurface) {
  struct Case {
    const char* name;
    Vec3 cavity;  // a point in the open cavity (procedural.cpp dimensions)
  };
  for (const Case& c : {Case{"bowl", Vec3(0, 0, 0.03)}, Case{"mug", Vec3(0, 0, 0.05)}}) {
    const ObjectModel o = withoutPieces(c.name);
    const std::vector<ConvexPiece> pieces = surfaceSlabDecomposition(o.mesh);
    std::vector<ConvexPolytope> hulls;
    for (const auto& p : pieces) hulls.push_back(ConvexPolytope::fromPoints(p));
    // The bowl's cavity is 0.05 deep and 0.15 wide: its centre is more than 2 cm from any wall.
    EXPECT_GT(distanceToPieces(hulls, c.cavity), 0.015) << c.name;
    Rng rng(3, 0);
    for (const Vec3& s : sampleSurface(o.mesh, 300, rng))
      EXPECT_LT(distanceToPieces(hulls, s), 1e-4) << c.name << " sample " << s.transpose();
    // The slabs have real thickness (a shell, not a skin): for these thin-walled shapes their
    // volumes add up to a good part of the solid's.
    double volume = 0;
    for (const auto& h : hulls) volume += h.volume();
    EXPECT_GT(volume, 0.5 * signedVolume(o.mesh)) << c.name;
  }
}

TEST(SimulationObject, SlabOptionsAreValidated) {
  SlabOptions o;
  o.patch_size = 0;
  try {
    o.validate();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("patch_size"), std::string::npos) << e.what();
  }
}

TEST(SimulationObject, MassPropertiesOfABox) {
  // A 0.10 x 0.05 x 0.15 box of 0.1 kg, base at z = 0: I_xx = m (b^2 + c^2) / 12 etc.
  const MassProperties mp = meshMassProperties(makeProceduralObject("box").mesh, 0.1);
  EXPECT_TRUE(mp.from_mesh);
  EXPECT_NEAR(mp.com.z(), 0.075, 1e-9);
  EXPECT_NEAR(mp.com.head<2>().norm(), 0.0, 1e-9);
  EXPECT_NEAR(mp.inertia(0, 0), 0.1 / 12 * (0.05 * 0.05 + 0.15 * 0.15), 1e-9);
  EXPECT_NEAR(mp.inertia(1, 1), 0.1 / 12 * (0.10 * 0.10 + 0.15 * 0.15), 1e-9);
  EXPECT_NEAR(mp.inertia(2, 2), 0.1 / 12 * (0.10 * 0.10 + 0.05 * 0.05), 1e-9);
  EXPECT_NEAR(mp.inertia(0, 1), 0.0, 1e-12);
  // An inside-out mesh has no usable solid: the bounding box stands in.
  TriangleMesh flipped = makeProceduralObject("box").mesh;
  for (auto& t : flipped.triangles) std::swap(t[1], t[2]);
  const MassProperties fb = meshMassProperties(flipped, 0.1);
  EXPECT_FALSE(fb.from_mesh);
  EXPECT_NEAR(fb.inertia(0, 0), mp.inertia(0, 0), 1e-9);
}

TEST(ExecutionResult, JsonAndSummary) {
  ExecutionResult r;
  r.outcome = ExecutionOutcome::NeverLifted;
  r.reason = "never rose";
  r.contacts = {"index_distal"};
  r.disturbance.run = true;
  r.disturbance.displacement[3] = 0.012;
  const std::string j = executionResultToJson(r);
  EXPECT_NE(j.find("\"outcome\": \"never_lifted\""), std::string::npos) << j;
  EXPECT_NE(j.find("\"direction\": \"-y\""), std::string::npos) << j;
  EXPECT_NE(j.find("index_distal"), std::string::npos) << j;
  const std::string s = executionResultSummary(r);
  EXPECT_NE(s.find("failure (never_lifted): never rose"), std::string::npos) << s;
  EXPECT_NE(s.find("-y: moved 12.0 mm"), std::string::npos) << s;
  EXPECT_STREQ(toString(ExecutionOutcome::Infeasible), "infeasible");
}
