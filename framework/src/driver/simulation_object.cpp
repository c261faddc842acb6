#include "poegrasp/driver/simulation_object.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

#include "poegrasp/camera/depth_camera.hpp"
#include "poegrasp/core/error.hpp"

namespace poegrasp {

void SlabOptions::validate() const {
  auto bad = [](const char* key, const std::string& why) { throw InputError(std::string("slab options: ") + key + ": " + why); };
  if (!(patch_size > 0.001 && patch_size <= 0.2)) bad("patch_size", "must be in (0.001, 0.2] m");
  if (!(min_thickness > 0 && min_thickness <= max_thickness)) bad("min_thickness", "must be in (0, max_thickness]");
  if (!(max_thickness <= 0.1)) bad("max_thickness", "must be at most 0.1 m");
  if (!(thickness_fraction > 0 && thickness_fraction <= 1)) bad("thickness_fraction", "must be in (0, 1]");
}

const char* toString(PieceSource s) {
  switch (s) {
    case PieceSource::Supplied: return "supplied";
    case PieceSource::ConvexMesh: return "convex_mesh";
    case PieceSource::SurfaceSlabs: return "surface_slabs";
  }
  return "unknown";
}

bool isConvexMesh(const TriangleMesh& mesh, double tolerance) {
  if (mesh.triangles.empty()) return false;
  for (const auto& t : mesh.triangles) {
    const Vec3& a = mesh.vertices[t[0]];
    const Vec3 n = (mesh.vertices[t[1]] - a).cross(mesh.vertices[t[2]] - a);
    const double len = n.norm();
    if (len < 1e-14) continue;  // a degenerate triangle has no plane to test against
    const Vec3 u = n / len;
    for (const Vec3& v : mesh.vertices)
      if (u.dot(v - a) > tolerance) return false;  // early exit: concave meshes fail fast
  }
  return true;
}

std::vector<ConvexPiece> surfaceSlabDecomposition(const TriangleMesh& mesh, const SlabOptions& o) {
  o.validate();
  if (mesh.triangles.empty()) throw InputError("surface slab decomposition: empty mesh");
  const MeshRaycaster caster(mesh);
  // Key: grid cell of the centroid and the dominant signed axis of the normal. Splitting by normal
  // keeps the two sides of a thin wall (opposite normals, same cell) in different slabs.
  using Key = std::tuple<long, long, long, int>;
  struct Patch {
    std::vector<int> tris;
    Vec3 normal = Vec3::Zero();  // area-weighted
  };
  std::map<Key, Patch> patches;
  std::vector<Vec3> unit_normal(mesh.triangles.size());
  for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
    const auto& t = mesh.triangles[i];
    const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    const Vec3 n = (b - a).cross(c - a);  // 2 * area * unit normal
    if (n.norm() < 1e-14) continue;
    unit_normal[i] = n.normalized();
    const Vec3 centroid = (a + b + c) / 3.0;
    int axis = 0;
    unit_normal[i].cwiseAbs().maxCoeff(&axis);
    const int dir = 2 * axis + (unit_normal[i][axis] < 0 ? 1 : 0);
    const Key k{static_cast<long>(std::floor(centroid.x() / o.patch_size)),
                static_cast<long>(std::floor(centroid.y() / o.patch_size)),
                static_cast<long>(std::floor(centroid.z() / o.patch_size)), dir};
    Patch& p = patches[k];
    p.tris.push_back(static_cast<int>(i));
    p.normal += n;
  }
  std::vector<ConvexPiece> out;
  out.reserve(patches.size());
  for (auto& [key, p] : patches) {
    if (p.normal.norm() < 1e-14) continue;
    const Vec3 n = p.normal.normalized();
    // Local wall thickness: the shortest inward ray (against each triangle's own normal) from the
    // patch's triangle centroids to the opposite surface.
    double wall = o.max_thickness / o.thickness_fraction;
    std::vector<int> verts;
    for (int ti : p.tris) {
      const auto& t = mesh.triangles[ti];
      const Vec3 centroid = (mesh.vertices[t[0]] + mesh.vertices[t[1]] + mesh.vertices[t[2]]) / 3.0;
      const Vec3 dir = -unit_normal[ti];
      const double hit = caster.cast(centroid + dir * 1e-6, dir, wall);
      if (hit > 0) wall = std::min(wall, hit + 1e-6);
      for (int k = 0; k < 3; ++k) verts.push_back(t[k]);
    }
    std::sort(verts.begin(), verts.end());
    verts.erase(std::unique(verts.begin(), verts.end()), verts.end());
    const double thickness = std::clamp(o.thickness_fraction * wall, o.min_thickness, o.max_thickness);
    ConvexPiece piece;
    piece.reserve(2 * verts.size());
    for (int v : verts) piece.push_back(mesh.vertices[v]);
    for (int v : verts) piece.push_back(mesh.vertices[v] - thickness * n);
    out.push_back(std::move(piece));
  }
  return out;
}

std::vector<ConvexPiece> simulationPieces(const ObjectModel& object, const SlabOptions& options, PieceSource* source) {
  std::vector<ConvexPiece> out;
  if (!object.pieces.empty()) {
    for (const auto& piece : object.pieces)
      if (piece.vertices.size() >= 4) out.push_back(piece.vertices);
    if (!out.empty()) {
      if (source) *source = PieceSource::Supplied;
      return out;
    }
  }
  const double extent = object.mesh.bounds().diagonal().norm();
  if (isConvexMesh(object.mesh, 1e-4 * extent)) {
    if (source) *source = PieceSource::ConvexMesh;
    return {object.mesh.vertices};
  }
  if (source) *source = PieceSource::SurfaceSlabs;
  return surfaceSlabDecomposition(object.mesh, options);
}

MassProperties meshMassProperties(const TriangleMesh& mesh, double mass) {
  if (!(mass > 0) || !std::isfinite(mass)) throw InputError("mass properties: mass must be positive, got " + std::to_string(mass));
  MassProperties out;
  out.mass = mass;
  // Signed tetrahedra (origin, a, b, c): volume det/6, first moment det/24 (a+b+c), second moment
  // det/120 (a a' + b b' + c c' + s s') with s = a + b + c.
  double volume = 0;
  Vec3 first = Vec3::Zero();
  Mat3 second = Mat3::Zero();
  for (const auto& t : mesh.triangles) {
    const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    const double det = a.dot(b.cross(c));
    const Vec3 s = a + b + c;
    volume += det / 6.0;
    first += det / 24.0 * s;
    second += det / 120.0 * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
  }
  bool ok = volume > 1e-12;
  if (ok) {
    const double density = mass / volume;
    out.com = first / volume;
    const Mat3 cov = density * (second - volume * out.com * out.com.transpose());
    out.inertia = cov.trace() * Mat3::Identity() - cov;
    const Eigen::SelfAdjointEigenSolver<Mat3> eig(out.inertia);
    ok = eig.eigenvalues().minCoeff() > 0 && out.inertia.allFinite();
  }
  if (!ok) {
    const Eigen::AlignedBox3d box = mesh.bounds();
    const Vec3 e = box.sizes();
    out.com = box.center();
    out.inertia = Mat3::Zero();
    out.inertia(0, 0) = mass / 12.0 * (e.y() * e.y() + e.z() * e.z());
    out.inertia(1, 1) = mass / 12.0 * (e.x() * e.x() + e.z() * e.z());
    out.inertia(2, 2) = mass / 12.0 * (e.x() * e.x() + e.y() * e.y());
    out.from_mesh = false;
  }
  return out;
}

}  // namespace poegrasp
