// Convex hull (incremental, farthest point first) and exact point-polytope distances.
#include "poegrasp/geometry/convex.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

#include "poegrasp/core/error.hpp"

namespace poegrasp {
namespace {

struct Face {
  int a, b, c;
  Vec3 n;
  double d;
  bool alive = true;
};

Face makeFace(const std::vector<Vec3>& p, int a, int b, int c) {
  Face f{a, b, c, (p[b] - p[a]).cross(p[c] - p[a]), 0.0};
  f.n.normalize();
  f.d = -f.n.dot(p[a]);
  return f;
}

// Ericson, Real-Time Collision Detection, 5.1.5: closest point of triangle abc to p.
Vec3 closestOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

}  // namespace

ConvexPolytope ConvexPolytope::fromPoints(const std::vector<Vec3>& input) {
  if (input.size() < 4)
    throw InputError("convex hull: need at least 4 points, got " + std::to_string(input.size()));
  for (const auto& x : input)
    if (!x.allFinite()) throw InputError("convex hull: a point has a non-finite coordinate");
  Vec3 lo = input[0], hi = input[0];
  for (const auto& x : input) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  const double extent = (hi - lo).maxCoeff();
  if (!(extent > 0)) throw InputError("convex hull: degenerate, all points coincide");
  // Points within eps of a plane count as on it: avoids slivers from rounded coordinates.
  const double eps = 1e-9 * extent;
  const std::vector<Vec3>& p = input;
  const int n = static_cast<int>(p.size());

  // Initial tetrahedron from extreme points.
  int i0 = 0;
  for (int i = 1; i < n; ++i)
    if (p[i].x() < p[i0].x()) i0 = i;
  int i1 = -1;
  double best = 0;
  for (int i = 0; i < n; ++i)
    if (double v = (p[i] - p[i0]).norm(); v > best) best = v, i1 = i;
  if (i1 < 0 || best <= eps) throw InputError("convex hull: degenerate, all points coincide");
  int i2 = -1;
  best = 0;
  const Vec3 dir = (p[i1] - p[i0]).normalized();
  for (int i = 0; i < n; ++i)
    if (double v = (p[i] - p[i0]).cross(dir).norm(); v > best) best = v, i2 = i;
  if (i2 < 0 || best <= eps) throw InputError("convex hull: degenerate, the points are collinear");
  const Vec3 nrm = (p[i1] - p[i0]).cross(p[i2] - p[i0]).normalized();
  int i3 = -1;
  best = 0;
  for (int i = 0; i < n; ++i)
    if (double v = std::abs(nrm.dot(p[i] - p[i0])); v > best) best = v, i3 = i;
  if (i3 < 0 || best <= eps) throw InputError("convex hull: degenerate, the points are coplanar (a flat mesh has no volume)");

  std::vector<Face> faces;
  const Vec3 inner = (p[i0] + p[i1] + p[i2] + p[i3]) / 4.0;
  auto addOriented = [&](int a, int b, int c) {
    Face f = makeFace(p, a, b, c);
    if (f.n.dot(inner) + f.d > 0) f = makeFace(p, a, c, b);
    faces.push_back(f);
  };
  addOriented(i0, i1, i2);
  addOriented(i0, i1, i3);
  addOriented(i0, i2, i3);
  addOriented(i1, i2, i3);

  // Farthest points first: fewer faces are made and removed, and near-coplanar points come last.
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return (p[a] - inner).squaredNorm() > (p[b] - inner).squaredNorm(); });
  std::vector<std::pair<int, int>> edges, horizon;
  std::vector<int> visible;
  for (int idx : order) {
    if (idx == i0 || idx == i1 || idx == i2 || idx == i3) continue;
    visible.clear();
    for (int f = 0; f < static_cast<int>(faces.size()); ++f)
      if (faces[f].alive && faces[f].n.dot(p[idx]) + faces[f].d > eps) visible.push_back(f);
    if (visible.empty()) continue;
    edges.clear();
    for (int f : visible) {
      const Face& F = faces[f];
      edges.emplace_back(F.a, F.b);
      edges.emplace_back(F.b, F.c);
      edges.emplace_back(F.c, F.a);
    }
    // A directed edge of the visible region is on the horizon if its reverse is not in the region.
    horizon.clear();
    for (const auto& e : edges)
      if (std::find(edges.begin(), edges.end(), std::make_pair(e.second, e.first)) == edges.end())
        horizon.push_back(e);
    for (int f : visible) faces[f].alive = false;
    for (const auto& e : horizon) faces.push_back(makeFace(p, e.first, e.second, idx));
  }

  // Keep the used vertices, reindexed.
  ConvexPolytope out;
  std::vector<int> remap(n, -1);
  for (const Face& f : faces) {
    if (!f.alive) continue;
    for (int v : {f.a, f.b, f.c})
      if (remap[v] < 0) {
        remap[v] = static_cast<int>(out.vertices.size());
        out.vertices.push_back(p[v]);
      }
    out.triangles.emplace_back(remap[f.a], remap[f.b], remap[f.c]);
    // Merge coplanar triangles into one plane (boxes: 6 planes, not 12).
    const Eigen::Vector4d pl(f.n.x(), f.n.y(), f.n.z(), f.d);
    int found = -1;
    for (int k = 0; k < static_cast<int>(out.planes.size()); ++k)
      if (out.planes[k].head<3>().dot(f.n) > 1.0 - 1e-9 && std::abs(out.planes[k][3] - f.d) <= eps) {
        found = k;
        break;
      }
    if (found < 0) {
      found = static_cast<int>(out.planes.size());
      out.planes.push_back(pl);
    }
    out.triangle_plane.push_back(found);
  }
  // Robustness check: every input point must be inside every plane (up to the tolerance).
  for (const auto& x : p)
    for (const auto& pl : out.planes)
      if (pl.head<3>().dot(x) + pl[3] > 1e3 * eps)
        throw InputError("convex hull: numerically unstable point set (a point lies outside the computed hull)");
  return out;
}

ConvexPolytope ConvexPolytope::box(const Vec3& h) {
  if (!(h.minCoeff() > 0)) throw InputError("box: half extents must be > 0");
  std::vector<Vec3> c;
  for (int i = 0; i < 8; ++i)
    c.emplace_back((i & 1 ? 1 : -1) * h.x(), (i & 2 ? 1 : -1) * h.y(), (i & 4 ? 1 : -1) * h.z());
  return fromPoints(c);
}

ConvexPolytope ConvexPolytope::transformed(const Pose& pose) const {
  ConvexPolytope out = *this;
  const Mat3 r = pose.rotation();
  for (auto& v : out.vertices) v = r * v + pose.p;
  for (auto& pl : out.planes) {
    const Vec3 nn = r * pl.head<3>();
    pl.head<3>() = nn;
    pl[3] = pl[3] - nn.dot(pose.p);
  }
  return out;
}

double ConvexPolytope::volume() const {
  double v = 0;
  for (const auto& t : triangles) v += vertices[t[0]].dot(vertices[t[1]].cross(vertices[t[2]]));
  return v / 6.0;
}

Vec3 ConvexPolytope::centroid() const {
  Vec3 c = Vec3::Zero();
  double v = 0;
  for (const auto& t : triangles) {
    const double w = vertices[t[0]].dot(vertices[t[1]].cross(vertices[t[2]]));
    c += w * (vertices[t[0]] + vertices[t[1]] + vertices[t[2]]) / 4.0;
    v += w;
  }
  return v != 0 ? Vec3(c / v) : Vec3::Zero();
}

double ConvexPolytope::maxPlaneValue(const Vec3& x) const {
  double m = -std::numeric_limits<double>::infinity();
  for (const auto& pl : planes) m = std::max(m, pl.head<3>().dot(x) + pl[3]);
  return m;
}

double signedDistance(const ConvexPolytope& s, const Vec3& x, Vec3* closest) {
  double m = -std::numeric_limits<double>::infinity();
  int mi = -1;
  for (int k = 0; k < static_cast<int>(s.planes.size()); ++k) {
    const double v = s.planes[k].head<3>().dot(x) + s.planes[k][3];
    if (v > m) m = v, mi = k;
  }
  if (mi < 0) throw InputError("signedDistance: empty polytope");
  if (m <= 0) {
    // Inside: for a convex polytope the projection onto the nearest face plane lies on that face.
    if (closest) *closest = x - m * s.planes[mi].head<3>();
    return m;
  }
  // Outside: the closest point lies on a triangle whose plane the point is in front of (the
  // direction to it is in the normal cone of the closest point), so the others are skipped.
  double best = std::numeric_limits<double>::infinity();
  Vec3 bp = x;
  for (size_t t = 0; t < s.triangles.size(); ++t) {
    const auto& pl = s.planes[s.triangle_plane[t]];
    if (pl.head<3>().dot(x) + pl[3] <= 0) continue;
    const auto& tri = s.triangles[t];
    const Vec3 c = closestOnTriangle(x, s.vertices[tri[0]], s.vertices[tri[1]], s.vertices[tri[2]]);
    const double d2 = (c - x).squaredNorm();
    if (d2 < best) best = d2, bp = c;
  }
  if (closest) *closest = bp;
  return std::sqrt(best);
}

double penetrationDepth(const ConvexPolytope& shape, const Vec3& point) {
  return std::max(0.0, -signedDistance(shape, point));
}

void signedDistances(const std::vector<ConvexPolytope>& pieces, const Pose& link_pose,
                     const std::vector<Vec3>& points, std::vector<double>& out, std::vector<Vec3>* closest) {
  if (pieces.empty()) throw InputError("signedDistances: the link has no convex pieces");
  out.resize(points.size());
  if (closest) closest->resize(points.size());
  // Points go into the link frame (one transform per point) instead of moving every piece.
  const Pose inv = link_pose.inverse();
  const Mat3 ri = inv.rotation();
  const Mat3 r = link_pose.rotation();
  for (size_t i = 0; i < points.size(); ++i) {
    const Vec3 x = ri * points[i] + inv.p;
    double best = std::numeric_limits<double>::infinity();
    Vec3 bc = x, c;
    for (const auto& piece : pieces) {
      const double d = signedDistance(piece, x, closest ? &c : nullptr);
      if (d < best) {
        best = d;
        if (closest) bc = c;
      }
    }
    out[i] = best;
    if (closest) (*closest)[i] = r * bc + link_pose.p;
  }
}

double maxPenetrationDepth(const std::vector<ConvexPolytope>& pieces, const Pose& link_pose,
                           const std::vector<Vec3>& points) {
  if (pieces.empty()) throw InputError("maxPenetrationDepth: the link has no convex pieces");
  const Pose inv = link_pose.inverse();
  const Mat3 ri = inv.rotation();
  double deepest = 0;
  for (const auto& x0 : points) {
    const Vec3 x = ri * x0 + inv.p;
    for (const auto& piece : pieces) deepest = std::max(deepest, -piece.maxPlaneValue(x));
  }
  return deepest;
}

}  // namespace poegrasp
