// Procedural objects like the paper's training objects (Fig. 1, 9), built as lofts of vertex
// rings closed by pole vertices: closed and consistently oriented by construction. Each comes with
// a convex decomposition for the physics simulator.
#include <algorithm>
#include <cmath>
#include <functional>
#include <map>

#include "poegrasp/core/error.hpp"
#include "poegrasp/objects/object_model.hpp"

namespace poegrasp {

namespace {

using Ring = std::vector<Vec3>;

/// Rings connected in sequence (each the same size, same winding), closed by a fan to `start`
/// before the first ring and to `end` after the last. Outward orientation is fixed afterwards.
TriangleMesh loft(const std::vector<Ring>& rings, const Vec3& start, const Vec3& end) {
  TriangleMesh m;
  const int k = static_cast<int>(rings.front().size());
  m.vertices.push_back(start);
  for (const auto& r : rings) m.vertices.insert(m.vertices.end(), r.begin(), r.end());
  m.vertices.push_back(end);
  const int last = static_cast<int>(m.vertices.size()) - 1;
  auto at = [k](int ring, int i) { return 1 + ring * k + (i % k); };
  for (int i = 0; i < k; ++i) m.triangles.emplace_back(0, at(0, i + 1), at(0, i));
  for (int r = 0; r + 1 < static_cast<int>(rings.size()); ++r)
    for (int i = 0; i < k; ++i) {
      m.triangles.emplace_back(at(r, i), at(r, i + 1), at(r + 1, i + 1));
      m.triangles.emplace_back(at(r, i), at(r + 1, i + 1), at(r + 1, i));
    }
  const int lr = static_cast<int>(rings.size()) - 1;
  for (int i = 0; i < k; ++i) m.triangles.emplace_back(last, at(lr, i), at(lr, i + 1));
  if (signedVolume(m) < 0)
    for (auto& t : m.triangles) std::swap(t[1], t[2]);
  return m;
}

/// Surface of revolution about z of a profile (r, z) that starts and ends on the axis (r = 0).
TriangleMesh revolve(const std::vector<Eigen::Vector2d>& profile, int segments) {
  std::vector<Ring> rings;
  for (std::size_t i = 1; i + 1 < profile.size(); ++i) {
    Ring ring;
    for (int s = 0; s < segments; ++s) {
      const double a = 2.0 * M_PI * s / segments;
      ring.emplace_back(profile[i].x() * std::cos(a), profile[i].x() * std::sin(a), profile[i].y());
    }
    rings.push_back(ring);
  }
  return loft(rings, Vec3(0, 0, profile.front().y()), Vec3(0, 0, profile.back().y()));
}

Vec3 cyl(double r, double a, double z) { return Vec3(r * std::cos(a), r * std::sin(a), z); }

/// A torus segment in the xz plane about `centre`: major radius a, tube radius t, angles phi0..phi1
/// (from +x towards +z), closed by flat end caps.
struct TorusArc {
  Vec3 centre;
  double a, t, phi0, phi1;
  Ring ring(double phi, int k) const {
    const Vec3 er(std::cos(phi), 0, std::sin(phi)), ey(0, 1, 0);
    const Vec3 c = centre + a * er;
    Ring r;
    for (int i = 0; i < k; ++i) {
      const double psi = 2.0 * M_PI * i / k;
      r.push_back(c + t * (std::cos(psi) * er + std::sin(psi) * ey));
    }
    return r;
  }
  Vec3 axisPoint(double phi) const { return centre + a * Vec3(std::cos(phi), 0, std::sin(phi)); }
};

TriangleMesh torusArcMesh(const TorusArc& arc, int steps, int k) {
  std::vector<Ring> rings;
  for (int s = 0; s <= steps; ++s) rings.push_back(arc.ring(arc.phi0 + (arc.phi1 - arc.phi0) * s / steps, k));
  return loft(rings, arc.axisPoint(arc.phi0), arc.axisPoint(arc.phi1));
}

ObjectModel makeMug() {
  const double R = 0.04, H = 0.095, w = 0.004, b = 0.006;
  ObjectModel o;
  o.name = "mug";
  o.mass = 0.3;
  o.mesh = revolve({{0, 0}, {R, 0}, {R, H}, {R - w, H}, {R - w, b}, {0, b}}, 96);
  // Handle: the tube's inner side is 2.5 cm from the wall at mid-height, its ends sunk 2 mm into
  // the 4 mm wall (phi where the tube axis crosses x = R - 2 mm).
  const double t = 0.006, a = 0.036, xc = R - 0.005, zc = H / 2;
  const double phi_end = std::acos((R - 0.002 - xc) / a);
  const TorusArc arc{Vec3(xc, 0, zc), a, t, -phi_end, phi_end};
  o.mesh.append(torusArcMesh(arc, 32, 16));
  // Decomposition: 16 wall wedges (outer arc sampled 3 times: convex; inner edge a chord), the
  // inner bottom disc, and the handle in 8 segments (hulls of consecutive tube rings).
  const int wedges = 16;
  for (int j = 0; j < wedges; ++j) {
    const double a0 = 2 * M_PI * j / wedges, a1 = 2 * M_PI * (j + 1) / wedges, am = 0.5 * (a0 + a1);
    std::vector<Vec3> p;
    for (double z : {0.0, H}) {
      for (double an : {a0, am, a1}) p.push_back(cyl(R, an, z));
      for (double an : {a0, a1}) p.push_back(cyl(R - w, an, z));
    }
    o.pieces.push_back(convexHullMesh(p));
  }
  std::vector<Vec3> disc;
  for (int j = 0; j < wedges; ++j)
    for (double z : {0.0, b}) disc.push_back(cyl(R - w, 2 * M_PI * j / wedges, z));
  o.pieces.push_back(convexHullMesh(disc));
  const int hs = 8;
  for (int s = 0; s < hs; ++s) {
    std::vector<Vec3> p;
    for (int e : {s, s + 1}) {
      const Ring r = arc.ring(arc.phi0 + (arc.phi1 - arc.phi0) * e / hs, 8);
      p.insert(p.end(), r.begin(), r.end());
    }
    o.pieces.push_back(convexHullMesh(p));
  }
  return o;
}

ObjectModel makeBowl() {
  // Outer: ellipse r = 0.08 sin t, z = 0.055 (1 - cos t) - 0.004, clamped at z = 0 (a flat base of
  // radius about 0.03); inner: r = 0.074 sin t, z = 0.051 - 0.045 cos t (6 mm bottom); 6 mm rim.
  const double ro = 0.08, rz = 0.055, drop = 0.004, ri = 0.074, top = 0.051, iz = 0.045;
  auto outer = [&](double t) { return Eigen::Vector2d(ro * std::sin(t), std::max(0.0, rz * (1 - std::cos(t)) - drop)); };
  auto inner = [&](double t) { return Eigen::Vector2d(ri * std::sin(t), top - iz * std::cos(t)); };
  ObjectModel o;
  o.name = "bowl";
  o.mass = 0.2;
  std::vector<Eigen::Vector2d> prof;
  const int n = 32;
  for (int i = 0; i <= n; ++i) prof.push_back(outer(0.5 * M_PI * i / n));
  prof.back().y() = top;
  for (int i = n; i >= 0; --i) prof.push_back(inner(0.5 * M_PI * i / n));
  // Consecutive duplicate points (the clamped flat base) make zero-area triangles: remove them.
  std::vector<Eigen::Vector2d> clean;
  for (const auto& p : prof)
    if (clean.empty() || (p - clean.back()).norm() > 1e-9) clean.push_back(p);
  // Points of the flat base except its rim are collinear on z = 0: keep only the extremes.
  std::vector<Eigen::Vector2d> prof2;
  for (std::size_t i = 0; i < clean.size(); ++i) {
    const bool inner_flat = i > 0 && i + 1 < clean.size() && clean[i].y() == 0 && clean[i - 1].y() == 0 && clean[i + 1].y() == 0;
    if (!inner_flat) prof2.push_back(clean[i]);
  }
  o.mesh = revolve(prof2, 96);
  const int wedges = 12, layers = 6;
  for (int j = 0; j < wedges; ++j) {
    const double a0 = 2 * M_PI * j / wedges, a1 = 2 * M_PI * (j + 1) / wedges;
    for (int l = 0; l < layers; ++l) {
      std::vector<Vec3> p;
      for (int e : {l, l + 1}) {
        const double t = 0.5 * M_PI * e / layers;
        Eigen::Vector2d po = outer(t), pi = inner(t);
        if (e == layers) po.y() = top;
        for (double an : {a0, a1}) {
          p.push_back(cyl(po.x(), an, po.y()));
          p.push_back(cyl(pi.x(), an, pi.y()));
        }
      }
      o.pieces.push_back(convexHullMesh(p));
    }
  }
  return o;
}

ObjectModel named(ObjectModel o, const std::string& name, double mass) {
  o.name = name;
  o.mass = mass;
  return o;
}

}  // namespace

ObjectModel makeSphereObject(double radius, int segments) {
  std::vector<Eigen::Vector2d> prof;
  const int n = std::max(4, segments / 2);
  for (int i = 0; i <= n; ++i) {
    const double t = M_PI * i / n;
    prof.emplace_back(radius * std::sin(t), radius - radius * std::cos(t));
  }
  ObjectModel o;
  o.name = "sphere";
  o.mesh = revolve(prof, segments);
  o.pieces = {o.mesh};
  return o;
}

ObjectModel makeCylinderObject(double radius, double height, int segments) {
  ObjectModel o;
  o.name = "cylinder";
  // Intermediate rings along the side keep triangles from being needle-thin.
  std::vector<Eigen::Vector2d> prof{{0, 0}};
  const int rings = std::max(1, static_cast<int>(std::ceil(height / (2 * M_PI * radius / segments) / 4)));
  for (int i = 0; i <= rings; ++i) prof.emplace_back(radius, height * i / rings);
  prof.emplace_back(0, height);
  o.mesh = revolve(prof, segments);
  o.pieces = {o.mesh};
  return o;
}

ObjectModel makeBoxObject(double sx, double sy, double sz) {
  ObjectModel o;
  o.name = "box";
  auto rect = [&](double z) {
    return Ring{Vec3(-sx / 2, -sy / 2, z), Vec3(sx / 2, -sy / 2, z), Vec3(sx / 2, sy / 2, z), Vec3(-sx / 2, sy / 2, z)};
  };
  o.mesh = loft({rect(0), rect(sz)}, Vec3(0, 0, 0), Vec3(0, 0, sz));
  o.pieces = {o.mesh};
  return o;
}

std::vector<std::string> proceduralObjectNames() {
  return {"bowl", "box", "cylinder", "mug", "slab", "sphere", "tube", "vitamin_tube"};
}

ObjectModel makeProceduralObject(const std::string& name) {
  ObjectModel o;
  if (name == "mug") o = makeMug();
  else if (name == "bowl") o = makeBowl();
  else if (name == "box") o = named(makeBoxObject(0.10, 0.05, 0.15), "box", 0.2);
  else if (name == "tube") o = named(makeCylinderObject(0.035, 0.20), "tube", 0.25);
  else if (name == "vitamin_tube") o = named(makeCylinderObject(0.015, 0.10), "vitamin_tube", 0.05);
  else if (name == "sphere") o = named(makeSphereObject(0.04), "sphere", 0.1);
  else if (name == "cylinder") o = named(makeCylinderObject(0.04, 0.12), "cylinder", 0.15);
  else if (name == "slab") o = named(makeBoxObject(0.30, 0.30, 0.02), "slab", 0.5);
  else {
    std::string known;
    for (const auto& n : proceduralObjectNames()) known += (known.empty() ? "" : ", ") + n;
    throw InputError("unknown procedural object '" + name + "' (known: " + known + ")");
  }
  o.source = "procedural:" + name;
  return o;
}

}  // namespace poegrasp
