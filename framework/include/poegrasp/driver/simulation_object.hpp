// What a physics simulator needs of an object (docs/simulation.md): convex collision pieces that
// keep a concave object concave, and mass properties from the closed mesh. No simulator types.
#pragma once
#include <string>
#include <vector>

#include "poegrasp/math/pose.hpp"
#include "poegrasp/mesh/triangle_mesh.hpp"
#include "poegrasp/objects/object_model.hpp"

namespace poegrasp {

/// A convex collision piece: the convex hull of these points (object mesh frame).
using ConvexPiece = std::vector<Vec3>;

/// The surface-slab decomposition of a concave mesh without supplied pieces: the surface is cut
/// into small patches (triangles grouped by a grid cell of `patch_size` on their centroids and by
/// the dominant axis of their normal), and each patch becomes one convex slab: its vertices and
/// the same vertices moved inwards along the patch's mean normal by the local wall thickness
/// (`thickness_fraction` of the shortest inward ray from the patch's triangles to the opposite
/// surface, clamped to [min_thickness, max_thickness]). The union of the slabs is a shell inside
/// the surface: cavities stay open (a bowl stays hollow, a funnel's spout stays a tube).
struct SlabOptions {
  double patch_size = 0.012;       ///< m, (0.001, 0.2]
  double max_thickness = 0.012;    ///< m: solid objects become a shell this thick
  double min_thickness = 0.001;    ///< m
  double thickness_fraction = 0.9;  ///< of the measured wall thickness, (0, 1]
  void validate() const;           ///< InputError naming the bad field
};

/// True if every vertex lies within `tolerance` (m) behind every triangle's plane (a closed
/// outward convex mesh).
bool isConvexMesh(const TriangleMesh& mesh, double tolerance = 1e-5);

/// Slabs of a closed outward mesh (see SlabOptions). Deterministic.
std::vector<ConvexPiece> surfaceSlabDecomposition(const TriangleMesh& mesh, const SlabOptions& options = {});

/// How simulationPieces() made the pieces.
enum class PieceSource { Supplied, ConvexMesh, SurfaceSlabs };
const char* toString(PieceSource source);  ///< "supplied", "convex_mesh", "surface_slabs"

/// The pieces a simulator should use: object.pieces if given (one per collision.obj group); else
/// the mesh itself if it is convex; else surfaceSlabDecomposition(mesh).
std::vector<ConvexPiece> simulationPieces(const ObjectModel& object, const SlabOptions& options = {},
                                          PieceSource* source = nullptr);

/// Mass properties of a rigid body of uniform density.
struct MassProperties {
  double mass = 0;                   ///< kg
  Vec3 com = Vec3::Zero();           ///< centre of mass, mesh frame
  Mat3 inertia = Mat3::Identity();   ///< kg m^2 about the centre of mass, mesh axes
  bool from_mesh = true;             ///< false: the mesh was not a usable closed solid (bounding box used)
};

/// The mesh's solid (divergence theorem over signed tetrahedra) scaled to `mass`. Falls back to the
/// solid bounding box when the mesh's signed volume is not positive or the tensor not positive
/// definite (an open scan).
MassProperties meshMassProperties(const TriangleMesh& mesh, double mass);

}  // namespace poegrasp
