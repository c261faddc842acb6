// Geometric measures on triangle meshes and a small exact convex hull for decomposition pieces.
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <sstream>
#include <unordered_map>

#include "poegrasp/core/error.hpp"
#include "poegrasp/mesh/triangle_mesh.hpp"

namespace poegrasp {

Eigen::AlignedBox3d TriangleMesh::bounds() const {
  Eigen::AlignedBox3d b;
  for (const auto& v : vertices) b.extend(v);
  return b;
}

TriangleMesh TriangleMesh::transformed(const Pose& pose) const {
  TriangleMesh m = *this;
  const Mat3 r = pose.rotation();
  for (auto& v : m.vertices) v = r * v + pose.p;
  return m;
}

void TriangleMesh::append(const TriangleMesh& other) {
  const int off = static_cast<int>(vertices.size());
  vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
  for (const auto& t : other.triangles) triangles.push_back(t + Eigen::Vector3i::Constant(off));
}

double surfaceArea(const TriangleMesh& m) {
  double a = 0;
  for (const auto& t : m.triangles)
    a += 0.5 * (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]).norm();
  return a;
}

double signedVolume(const TriangleMesh& m) {
  double v = 0;
  for (const auto& t : m.triangles) v += m.vertices[t[0]].dot(m.vertices[t[1]].cross(m.vertices[t[2]]));
  return v / 6.0;
}

std::size_t countNonManifoldEdges(const TriangleMesh& m) {
  std::unordered_map<std::uint64_t, int> count;
  count.reserve(m.triangles.size() * 2);
  for (const auto& t : m.triangles)
    for (int k = 0; k < 3; ++k) {
      const std::uint64_t a = static_cast<std::uint32_t>(std::min(t[k], t[(k + 1) % 3]));
      const std::uint64_t b = static_cast<std::uint32_t>(std::max(t[k], t[(k + 1) % 3]));
      ++count[(a << 32) | b];
    }
  std::size_t bad = 0;
  for (const auto& [e, c] : count) bad += c != 2;
  return bad;
}

void weldVertices(TriangleMesh& m) {
  std::map<std::array<double, 3>, int> index;
  std::vector<Vec3> out;
  std::vector<int> remap(m.vertices.size());
  for (std::size_t i = 0; i < m.vertices.size(); ++i) {
    const auto& v = m.vertices[i];
    const std::array<double, 3> key{v.x(), v.y(), v.z()};
    auto [it, inserted] = index.emplace(key, static_cast<int>(out.size()));
    if (inserted) out.push_back(v);
    remap[i] = it->second;
  }
  for (auto& t : m.triangles)
    for (int k = 0; k < 3; ++k) t[k] = remap[static_cast<std::size_t>(t[k])];
  m.vertices = std::move(out);
}

std::vector<Vec3> sampleSurface(const TriangleMesh& m, std::size_t n, Rng& rng) {
  std::vector<double> cum(m.triangles.size());
  double total = 0;
  for (std::size_t i = 0; i < m.triangles.size(); ++i) {
    const auto& t = m.triangles[i];
    total += 0.5 * (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]).norm();
    cum[i] = total;
  }
  std::vector<Vec3> out;
  if (total <= 0) return out;
  out.reserve(n);
  for (std::size_t s = 0; s < n; ++s) {
    const double u = rng.uniform() * total;
    const std::size_t i = std::min<std::size_t>(std::upper_bound(cum.begin(), cum.end(), u) - cum.begin(), cum.size() - 1);
    const auto& t = m.triangles[i];
    double a = rng.uniform(), b = rng.uniform();
    if (a + b > 1) {
      a = 1 - a;
      b = 1 - b;
    }
    out.push_back(m.vertices[t[0]] + a * (m.vertices[t[1]] - m.vertices[t[0]]) + b * (m.vertices[t[2]] - m.vertices[t[0]]));
  }
  return out;
}

TriangleMesh convexHullMesh(const std::vector<Vec3>& input) {
  // Deduplicate (pieces built from profiles repeat axis points), then find every supporting plane
  // through three points, and triangulate each plane's points as a convex polygon. Small inputs
  // only: exact and simple beats fast here.
  std::vector<Vec3> pts;
  Eigen::AlignedBox3d box;
  for (const auto& p : input) box.extend(p);
  const double scale = std::max(box.diagonal().norm(), 1e-12);
  const double eps = 1e-9 * scale;
  for (const auto& p : input) {
    bool dup = false;
    for (const auto& q : pts) dup |= (p - q).norm() < 1e3 * eps;
    if (!dup) pts.push_back(p);
  }
  const std::size_t n = pts.size();
  if (n < 4) throw InputError("convex hull: fewer than 4 distinct points");
  struct Plane {
    Vec3 n;
    double d;
  };
  std::vector<Plane> planes;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      for (std::size_t k = j + 1; k < n; ++k) {
        Vec3 nn = (pts[j] - pts[i]).cross(pts[k] - pts[i]);
        if (nn.norm() < 1e-9 * scale * scale) continue;
        nn.normalize();
        double d = -nn.dot(pts[i]);
        int pos = 0, neg = 0;
        for (std::size_t m = 0; m < n; ++m) {
          const double s = nn.dot(pts[m]) + d;
          pos += s > 1e3 * eps;
          neg += s < -1e3 * eps;
        }
        if (pos && neg) continue;
        if (pos) {
          nn = -nn;
          d = -d;
        }
        bool known = false;
        for (const auto& p : planes) known |= p.n.dot(nn) > 1 - 1e-9 && std::abs(p.d - d) < 1e3 * eps;
        if (!known) planes.push_back({nn, d});
      }
  if (planes.size() < 4) throw InputError("convex hull: points are coplanar");
  TriangleMesh mesh;
  mesh.vertices = pts;
  for (const auto& pl : planes) {
    std::vector<int> on;
    Vec3 c = Vec3::Zero();
    for (std::size_t m = 0; m < n; ++m)
      if (std::abs(pl.n.dot(pts[m]) + pl.d) <= 1e3 * eps) {
        on.push_back(static_cast<int>(m));
        c += pts[m];
      }
    c /= static_cast<double>(on.size());
    const Mat3 f = frameFromZX(pl.n, pl.n.unitOrthogonal());
    std::sort(on.begin(), on.end(), [&](int a, int b) {
      const Vec3 da = pts[a] - c, db = pts[b] - c;
      return std::atan2(da.dot(f.col(1)), da.dot(f.col(0))) < std::atan2(db.dot(f.col(1)), db.dot(f.col(0)));
    });
    // Counter-clockwise about the outward normal: outward-facing fan.
    for (std::size_t m = 1; m + 1 < on.size(); ++m) mesh.triangles.emplace_back(on[0], on[m], on[m + 1]);
  }
  return mesh;
}

void validateMesh(TriangleMesh& m, const std::string& source) {
  if (m.vertices.empty() || m.triangles.empty()) throw InputError(source + ": mesh has no triangles");
  for (std::size_t i = 0; i < m.vertices.size(); ++i)
    if (!m.vertices[i].allFinite())
      throw InputError(source + ": vertex " + std::to_string(i) + " is not finite (NaN or Inf)");
  const int nv = static_cast<int>(m.vertices.size());
  std::vector<Eigen::Vector3i> kept;
  kept.reserve(m.triangles.size());
  for (std::size_t i = 0; i < m.triangles.size(); ++i) {
    const auto& t = m.triangles[i];
    for (int k = 0; k < 3; ++k)
      if (t[k] < 0 || t[k] >= nv)
        throw InputError(source + ": triangle " + std::to_string(i) + " refers to vertex " + std::to_string(t[k]) +
                         ", but there are " + std::to_string(nv) + " vertices");
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;
    const double a2 = (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]).squaredNorm();
    if (a2 > 0) kept.push_back(t);
  }
  if (kept.empty()) throw InputError(source + ": mesh is degenerate (every triangle has zero area)");
  m.triangles = std::move(kept);
  const double extent = m.bounds().diagonal().maxCoeff();
  std::ostringstream e;
  e.precision(3);
  e << extent;
  if (extent > 5.0)
    throw InputError(source + ": extent " + e.str() + " m: looks like millimetres; poegrasp expects metres (scale by 0.001)");
  if (extent < 0.001)
    throw InputError(source + ": extent " + e.str() + " m is below 1 mm: wrong units or a degenerate mesh");
}

}  // namespace poegrasp
