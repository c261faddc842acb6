// Triangle meshes of objects (metres, z up): readers for STL (binary and ASCII), OBJ and PLY,
// writers for STL and OBJ, and the few geometric measures the rest of the framework needs
// (area, signed volume, closedness, area-weighted surface samples, small convex hulls).
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "poegrasp/math/pose.hpp"
#include "poegrasp/math/random.hpp"

namespace poegrasp {

/// An indexed triangle mesh. Triangles are counter-clockwise seen from outside (outward normals).
struct TriangleMesh {
  std::vector<Vec3> vertices;
  std::vector<Eigen::Vector3i> triangles;
  bool empty() const { return triangles.empty(); }
  Eigen::AlignedBox3d bounds() const;
  /// The mesh with every vertex mapped by `pose`.
  TriangleMesh transformed(const Pose& pose) const;
  /// Appends another mesh (its indices shifted).
  void append(const TriangleMesh& other);
};

/// Surface area (m^2).
double surfaceArea(const TriangleMesh& mesh);
/// Signed volume (m^3) by the divergence theorem: positive for a closed mesh with outward normals.
double signedVolume(const TriangleMesh& mesh);
/// Number of undirected edges not shared by exactly two triangles (0 for a closed manifold mesh).
std::size_t countNonManifoldEdges(const TriangleMesh& mesh);
/// Merges vertices with identical coordinates (STL stores each triangle's corners separately).
void weldVertices(TriangleMesh& mesh);

/// `n` points drawn uniformly over the surface (area-weighted triangles, uniform inside each).
std::vector<Vec3> sampleSurface(const TriangleMesh& mesh, std::size_t n, Rng& rng);

/// The convex hull of a small point set (up to a few hundred points; O(n^4) worst case), as a
/// closed outward mesh. InputError if the points are coplanar or fewer than 4.
TriangleMesh convexHullMesh(const std::vector<Vec3>& points);

/// Throws InputError naming `source` if the mesh is empty, has non-finite vertices or bad indices,
/// only degenerate triangles, or an implausible size (extent > 5 m: millimetres; < 1 mm).
/// Zero-area triangles are removed first (they carry no surface).
void validateMesh(TriangleMesh& mesh, const std::string& source);

/// Reads STL (binary or ASCII), OBJ (all groups merged) or PLY (ascii, binary_little_endian) by
/// extension, validated (validateMesh). Vertices are welded.
TriangleMesh readMesh(const std::string& path);
TriangleMesh readStl(const std::string& path);
TriangleMesh readObj(const std::string& path);
TriangleMesh readPly(const std::string& path);

/// One mesh per `o`/`g` group of an OBJ file (a convex decomposition such as collision.obj);
/// faces before any group form a piece of their own. Each piece is validated for finiteness and
/// indices, not for closedness. `names`, if given, receives the group names.
std::vector<TriangleMesh> readObjPieces(const std::string& path, std::vector<std::string>* names = nullptr);

/// Binary STL, written atomically.
void writeStl(const std::string& path, const TriangleMesh& mesh);
/// OBJ with one object group.
void writeObj(const std::string& path, const TriangleMesh& mesh);
/// OBJ with one `o piece_<i>` group per piece (the collision.obj format), written atomically.
void writeObjPieces(const std::string& path, const std::vector<TriangleMesh>& pieces);

}  // namespace poegrasp
