// ConvexPolytope: hull, signed distance (exact) against analytic boxes, dense surface sampling
// (an exact upper bound, a lower bound within the sampling step) and FCL's GJK distance.
#include <gtest/gtest.h>

#include <random>

#include "poegrasp/core/error.hpp"
#include "poegrasp/geometry/convex.hpp"

#ifdef POEGRASP_HAVE_FCL
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/distance.h>
#endif

using namespace poegrasp;

namespace {

// The DLR-HIT II proximal frustum (docs/dlr-hit2.md): x +-0.01, y 0..0.055, z +-0.012 -> +-0.010.
ConvexPolytope proximal() {
  std::vector<Vec3> c;
  for (double sx : {-1, 1})
    for (double sz : {-1, 1}) {
      c.emplace_back(0.01 * sx, 0.0, 0.012 * sz);
      c.emplace_back(0.01 * sx, 0.055, 0.010 * sz);
    }
  return ConvexPolytope::fromPoints(c);
}

// The palm's thumb wedge: an irregular hull of six points.
ConvexPolytope wedge() {
  return ConvexPolytope::fromPoints({{0.08, 0.08, -0.04}, {0.03, 0.03, -0.04}, {0.08, 0.08, -0.06},
                                     {0.02, 0.10, 0.02}, {0.02, 0.10, -0.05}, {0.03, 0.03, 0.02}});
}

// Distance to a dense barycentric sampling of every triangle: >= the true unsigned distance to the
// surface, and within the sampling step of it.
double sampledSurfaceDistance(const ConvexPolytope& s, const Vec3& x, int k) {
  double best = 1e300;
  for (const auto& t : s.triangles) {
    const Vec3 a = s.vertices[t[0]], b = s.vertices[t[1]], c = s.vertices[t[2]];
    for (int i = 0; i <= k; ++i)
      for (int j = 0; i + j <= k; ++j) {
        const Vec3 p = a + (b - a) * (double(i) / k) + (c - a) * (double(j) / k);
        best = std::min(best, (p - x).squaredNorm());
      }
  }
  return std::sqrt(best);
}

double maxEdge(const ConvexPolytope& s) {
  double m = 0;
  for (const auto& t : s.triangles)
    for (int e = 0; e < 3; ++e) m = std::max(m, (s.vertices[t[e]] - s.vertices[t[(e + 1) % 3]]).norm());
  return m;
}

}  // namespace

TEST(ConvexHull, CubeWithInteriorAndFacePoints) {
  std::vector<Vec3> pts;
  for (int i = 0; i < 8; ++i) pts.emplace_back(i & 1 ? 1 : -1, i & 2 ? 1 : -1, i & 4 ? 1 : -1);
  std::mt19937 gen(1);
  std::uniform_real_distribution<double> u(-0.9, 0.9);
  for (int i = 0; i < 50; ++i) pts.emplace_back(u(gen), u(gen), u(gen));
  pts.emplace_back(1, 0.2, 0.3);  // on a face: not a vertex
  const ConvexPolytope c = ConvexPolytope::fromPoints(pts);
  EXPECT_EQ(c.vertices.size(), 8u);
  EXPECT_EQ(c.triangles.size(), 12u);
  EXPECT_EQ(c.planes.size(), 6u);  // coplanar triangles share a plane
  EXPECT_NEAR(c.volume(), 8.0, 1e-12);
  EXPECT_LT(c.centroid().norm(), 1e-12);
}

TEST(ConvexHull, RandomCloudIsClosedAndContainsEveryPoint) {
  std::mt19937 gen(2);
  std::normal_distribution<double> g(0.0, 1.0);
  std::vector<Vec3> pts;
  for (int i = 0; i < 300; ++i) pts.emplace_back(g(gen), g(gen), g(gen));
  const ConvexPolytope c = ConvexPolytope::fromPoints(pts);
  for (const auto& p : pts) EXPECT_LE(c.maxPlaneValue(p), 1e-12);
  for (const auto& v : c.vertices) EXPECT_GT(c.maxPlaneValue(v), -1e-12);  // vertices are on the surface
  // Closed 2-manifold of triangles: every directed edge has its reverse exactly once; Euler V-E+F=2.
  std::map<std::pair<int, int>, int> edges;
  for (const auto& t : c.triangles)
    for (int e = 0; e < 3; ++e) ++edges[{t[e], t[(e + 1) % 3]}];
  for (const auto& [e, n] : edges) {
    EXPECT_EQ(n, 1);
    EXPECT_EQ(edges.count({e.second, e.first}), 1u);
  }
  EXPECT_EQ(int(c.vertices.size()) - int(edges.size() / 2) + int(c.triangles.size()), 2);
  EXPECT_GT(c.volume(), 0);  // outward orientation
}

TEST(ConvexHull, DegenerateInputsAreInputErrors) {
  auto msg = [](const std::vector<Vec3>& p) {
    try {
      ConvexPolytope::fromPoints(p);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("NO ERROR");
  };
  EXPECT_EQ(msg({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}), "convex hull: need at least 4 points, got 3");
  EXPECT_EQ(msg({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0.5, 0.5, 0}}),
            "convex hull: degenerate, the points are coplanar (a flat mesh has no volume)");
  EXPECT_EQ(msg({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}}), "convex hull: degenerate, the points are collinear");
  EXPECT_EQ(msg({{1, 1, 1}, {1, 1, 1}, {1, 1, 1}, {1, 1, 1}}), "convex hull: degenerate, all points coincide");
  EXPECT_EQ(msg({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, std::nan("")}}), "convex hull: a point has a non-finite coordinate");
}

TEST(SignedDistance, BoxIsAnalytic) {
  const Vec3 h(0.02, 0.03, 0.05);
  const ConvexPolytope b = ConvexPolytope::box(h);
  std::mt19937 gen(4);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  for (int i = 0; i < 2000; ++i) {
    const Vec3 x(u(gen), u(gen), u(gen));
    const Vec3 q = x.cwiseAbs() - h;
    const double expected = q.maxCoeff() > 0 ? q.cwiseMax(0.0).norm() : q.maxCoeff();
    Vec3 c;
    const double d = signedDistance(b, x, &c);
    EXPECT_NEAR(d, expected, 1e-14) << x.transpose();
    EXPECT_NEAR((c - x).norm(), std::abs(d), 1e-14);
    EXPECT_NEAR(b.maxPlaneValue(c), 0.0, 1e-14);  // the closest point is on the surface
    EXPECT_EQ(penetrationDepth(b, x), std::max(0.0, -expected));
  }
}

TEST(SignedDistance, FrustumAndWedgeAgainstSurfaceSampling) {
  std::mt19937 gen(5);
  for (const ConvexPolytope& s : {proximal(), wedge()}) {
    const int k = 60;
    const double step = maxEdge(s) / k;  // a surface point is within one step of a sample
    const Vec3 cen = s.centroid();
    std::uniform_real_distribution<double> u(-0.06, 0.06);
    for (int i = 0; i < 60; ++i) {
      const Vec3 x = cen + Vec3(u(gen), u(gen), u(gen)) * (i % 2 ? 1.0 : 0.2);  // half near/inside
      Vec3 c;
      const double d = signedDistance(s, x, &c);
      const double sampled = sampledSurfaceDistance(s, x, k);
      // |d| is the distance to the surface in both cases (convex: the nearest plane's projection is
      // on the face), so samples can only be farther, and by at most one step.
      EXPECT_LE(std::abs(d), sampled + 1e-15);
      EXPECT_GE(std::abs(d), sampled - step);
      EXPECT_EQ(d < 0, s.maxPlaneValue(x) < 0);
      EXPECT_NEAR((c - x).norm(), std::abs(d), 1e-15);
      EXPECT_LT(std::abs(s.maxPlaneValue(c)), 1e-15);
    }
  }
}

#ifdef POEGRASP_HAVE_FCL
TEST(SignedDistance, OutsideDistancesMatchFcl) {
  std::mt19937 gen(6);
  for (const ConvexPolytope& s : {proximal(), wedge()}) {
    auto verts = std::make_shared<std::vector<fcl::Vector3d>>();
    for (const auto& v : s.vertices) verts->push_back(v);
    auto faces = std::make_shared<std::vector<int>>();
    for (const auto& t : s.triangles) faces->insert(faces->end(), {3, t[0], t[1], t[2]});
    auto convex = std::make_shared<fcl::Convexd>(verts, static_cast<int>(s.triangles.size()), faces);
    const double r = 1e-3;
    auto sphere = std::make_shared<fcl::Sphered>(r);
    std::uniform_real_distribution<double> u(-0.1, 0.1);
    int checked = 0;
    while (checked < 100) {
      const Vec3 x = s.centroid() + Vec3(u(gen), u(gen), u(gen));
      const double d = signedDistance(s, x);
      if (d < 2 * r) continue;  // FCL gives no signed distance for penetrating pairs
      fcl::Transform3d tf = fcl::Transform3d::Identity();
      tf.translation() = x;
      fcl::DistanceRequestd req;
      req.gjk_solver_type = fcl::GST_INDEP;
      req.distance_tolerance = 1e-9;
      fcl::DistanceResultd res;
      fcl::distance(convex.get(), fcl::Transform3d::Identity(), sphere.get(), tf, req, res);
      // GJK stops at a point of the Minkowski difference, so its distance is an upper bound that
      // comes within about 1e-7 m here; ours is exact (see the sampling test): d <= FCL, within 1 um.
      EXPECT_LE(d, res.min_distance + r + 1e-12) << x.transpose();
      EXPECT_NEAR(res.min_distance + r, d, 1e-6) << x.transpose();
      ++checked;
    }
  }
}
#endif

TEST(SignedDistance, TransformedMovesTheShape) {
  const ConvexPolytope s = wedge();
  const Pose pose(Vec3(0.1, -0.2, 0.3), Quat(Eigen::AngleAxisd(0.7, Vec3(1, -1, 2).normalized())));
  const ConvexPolytope t = s.transformed(pose);
  std::mt19937 gen(8);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  for (int i = 0; i < 200; ++i) {
    const Vec3 x(u(gen), u(gen), u(gen));
    EXPECT_NEAR(signedDistance(t, pose.transform(x)), signedDistance(s, x), 1e-14);
  }
  EXPECT_NEAR(t.volume(), s.volume(), 1e-15);
}

TEST(SignedDistance, BatchIsMinOverPiecesInTheWorldFrame) {
  const std::vector<ConvexPolytope> pieces{proximal(), wedge()};
  const Pose link(Vec3(0.5, 0.1, -0.2), Quat(Eigen::AngleAxisd(-1.2, Vec3(0.3, 1, 0).normalized())));
  std::mt19937 gen(9);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  std::vector<Vec3> pts;
  for (int i = 0; i < 300; ++i) pts.push_back(link.transform(Vec3(u(gen), u(gen) + 0.05, u(gen))));
  std::vector<double> d;
  std::vector<Vec3> closest;
  signedDistances(pieces, link, pts, d, &closest);
  ASSERT_EQ(d.size(), pts.size());
  double deepest = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    const Vec3 local = link.inverse().transform(pts[i]);
    const double e = std::min(signedDistance(pieces[0], local), signedDistance(pieces[1], local));
    EXPECT_NEAR(d[i], e, 1e-14);
    EXPECT_NEAR((closest[i] - pts[i]).norm(), std::abs(d[i]), 1e-14);
    deepest = std::max(deepest, -e);
  }
  EXPECT_GT(deepest, 0);  // some points are inside
  EXPECT_NEAR(maxPenetrationDepth(pieces, link, pts), deepest, 1e-14);
  try {
    signedDistances({}, link, pts, d);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "signedDistances: the link has no convex pieces");
  }
}
