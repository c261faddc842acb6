// Objects: a surface mesh, its convex decomposition (for the physics simulator, which needs convex
// pieces for concave objects) and a mass. Loaded from an object directory
//   <dir>/mesh.stl       required, metres, z up
//   <dir>/collision.obj  optional, one convex piece per `o`/`g` group
//   <dir>/object.yaml    optional manifest: {name: str, mass: kg}; mass defaults to 0.1 kg
// or made in code (the training objects of the paper's Fig. 1 and 9 and simple test shapes).
#pragma once
#include <string>
#include <vector>

#include "poegrasp/mesh/triangle_mesh.hpp"

namespace poegrasp {

struct ObjectModel {
  std::string name;
  std::string source;                 ///< the directory, or "procedural:<name>"
  TriangleMesh mesh;                  ///< closed surface (render and measure penetration on this)
  std::vector<TriangleMesh> pieces;   ///< convex decomposition; empty if none supplied
  double mass = 0.1;                  ///< kg, (0, inf)
};

/// Loads an object directory; InputError naming the file and the problem.
ObjectModel loadObjectDir(const std::string& dir);
/// Writes mesh.stl, collision.obj (if pieces) and object.yaml into `dir` (created if missing).
void saveObjectDir(const std::string& dir, const ObjectModel& object);

/// Names accepted by makeProceduralObject, sorted.
std::vector<std::string> proceduralObjectNames();
/// Procedural objects (closed, outward meshes in metres, z up, base at z = 0, centred on the z axis):
///   mug          cup r 0.04 h 0.095, 4 mm wall, inner bottom at 6 mm, torus handle on +x (2.5 cm gap)
///   bowl         shell r 0.08 at the rim, 0.051 deep, about 4 mm wall, 6 mm flat rim, flat base r 0.03
///   box          0.10 x 0.05 x 0.15 (x, y, z)
///   tube         cylinder r 0.035 h 0.20
///   vitamin_tube cylinder r 0.015 h 0.10
///   sphere       r 0.04 (resting on its lowest point)
///   cylinder     r 0.04 h 0.12
///   slab         0.30 x 0.30 x 0.02 plate (a near-plane for tests)
/// The mug is the union of two closed shells (cup and handle, overlapping inside the wall): each
/// is watertight and outward, which is what ray casting and signed volume need.
/// Unknown name: InputError listing the known ones.
ObjectModel makeProceduralObject(const std::string& name);

/// Shapes with explicit sizes (metres), same conventions. `segments` is the count around z.
ObjectModel makeSphereObject(double radius, int segments = 64);
ObjectModel makeCylinderObject(double radius, double height, int segments = 64);
ObjectModel makeBoxObject(double sx, double sy, double sz);

}  // namespace poegrasp
