// Mesh readers (STL binary/ASCII, OBJ, PLY) and writers (binary STL, OBJ).
#include <cstdint>
#include <cstring>
#include <sstream>

#include "ply_format.hpp"
#include "poegrasp/core/error.hpp"
#include "poegrasp/core/io.hpp"
#include "poegrasp/mesh/triangle_mesh.hpp"

namespace poegrasp {

namespace {

TriangleMesh parseStl(const std::string& path, const std::string& data) {
  TriangleMesh m;
  const bool binary_size_ok = [&] {
    if (data.size() < 84) return false;
    std::uint32_t n;
    std::memcpy(&n, data.data() + 80, 4);
    return data.size() == 84 + 50ull * n;
  }();
  const bool looks_ascii = data.compare(0, 5, "solid") == 0 && !binary_size_ok;
  if (!looks_ascii) {
    if (data.size() < 84) throw InputError(path + ": STL file too short (" + std::to_string(data.size()) + " bytes)");
    std::uint32_t n;
    std::memcpy(&n, data.data() + 80, 4);
    if (data.size() < 84 + 50ull * n)
      throw InputError(path + ": binary STL truncated: header says " + std::to_string(n) + " triangles, file holds " +
                       std::to_string((data.size() - 84) / 50));
    m.vertices.reserve(3ull * n);
    m.triangles.reserve(n);
    for (std::uint32_t i = 0; i < n; ++i) {
      const char* p = data.data() + 84 + 50ull * i + 12;
      for (int k = 0; k < 3; ++k) {
        float f[3];
        std::memcpy(f, p + 12 * k, 12);
        m.vertices.emplace_back(f[0], f[1], f[2]);
      }
      const int b = static_cast<int>(3 * i);
      m.triangles.emplace_back(b, b + 1, b + 2);
    }
  } else {
    std::istringstream in(data);
    std::string tok;
    std::vector<Vec3> corners;
    while (in >> tok) {
      if (tok == "vertex") {
        Vec3 v;
        if (!(in >> v.x() >> v.y() >> v.z())) throw InputError(path + ": ASCII STL: bad vertex line");
        corners.push_back(v);
      } else if (tok == "endfacet") {
        if (corners.size() != 3) throw InputError(path + ": ASCII STL: a facet without exactly 3 vertices");
        const int b = static_cast<int>(m.vertices.size());
        for (const auto& c : corners) m.vertices.push_back(c);
        m.triangles.emplace_back(b, b + 1, b + 2);
        corners.clear();
      }
    }
  }
  weldVertices(m);
  return m;
}

struct ObjGroups {
  std::vector<Vec3> vertices;
  std::vector<std::string> names;
  std::vector<std::vector<Eigen::Vector3i>> faces;  // global vertex indices per group
};

ObjGroups parseObj(const std::string& path) {
  const std::string data = readFile(path);
  ObjGroups g;
  std::istringstream in(data);
  std::string line;
  int line_no = 0;
  auto current = [&]() -> std::vector<Eigen::Vector3i>& {
    if (g.faces.empty()) {
      g.names.push_back("");
      g.faces.emplace_back();
    }
    return g.faces.back();
  };
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream ls(line);
    std::string kw;
    if (!(ls >> kw) || kw[0] == '#') continue;
    const std::string where = path + ":" + std::to_string(line_no);
    if (kw == "v") {
      // strtod, unlike operator>>, reads "nan" and "inf": those are reported by validateMesh.
      Vec3 v;
      std::string tok[3];
      if (!(ls >> tok[0] >> tok[1] >> tok[2])) throw InputError(where + ": bad vertex line");
      for (int k = 0; k < 3; ++k) {
        char* end = nullptr;
        v[k] = std::strtod(tok[k].c_str(), &end);
        if (end == tok[k].c_str()) throw InputError(where + ": bad vertex coordinate '" + tok[k] + "'");
      }
      g.vertices.push_back(v);
    } else if (kw == "o" || kw == "g") {
      std::string name;
      std::getline(ls, name);
      const auto b = name.find_first_not_of(" \t");
      name = b == std::string::npos ? "" : name.substr(b);
      // A group with no faces yet (e.g. "o" then "g" of the same piece) is renamed, not doubled.
      if (!g.faces.empty() && g.faces.back().empty()) {
        g.names.back() = name;
      } else {
        g.names.push_back(name);
        g.faces.emplace_back();
      }
    } else if (kw == "f") {
      std::vector<int> idx;
      std::string tok;
      while (ls >> tok) {
        const long v = std::strtol(tok.c_str(), nullptr, 10);
        if (v == 0) throw InputError(where + ": bad face index '" + tok + "'");
        const long n = static_cast<long>(g.vertices.size());
        const long i = v > 0 ? v - 1 : n + v;  // negative indices count back from the last vertex
        if (i < 0 || i >= n) throw InputError(where + ": face index " + tok + " out of range (" + std::to_string(n) + " vertices so far)");
        idx.push_back(static_cast<int>(i));
      }
      if (idx.size() < 3) throw InputError(where + ": face with fewer than 3 vertices");
      for (std::size_t k = 1; k + 1 < idx.size(); ++k) current().emplace_back(idx[0], idx[k], idx[k + 1]);
    }
  }
  return g;
}

void putU32(std::ostream& o, std::uint32_t v) { o.write(reinterpret_cast<const char*>(&v), 4); }
void putF32(std::ostream& o, double v) {
  const float f = static_cast<float>(v);
  o.write(reinterpret_cast<const char*>(&f), 4);
}

}  // namespace

TriangleMesh readStl(const std::string& path) {
  TriangleMesh m = parseStl(path, readFile(path));
  validateMesh(m, path);
  return m;
}

TriangleMesh readObj(const std::string& path) {
  const ObjGroups g = parseObj(path);
  TriangleMesh m;
  m.vertices = g.vertices;
  for (const auto& f : g.faces) m.triangles.insert(m.triangles.end(), f.begin(), f.end());
  validateMesh(m, path);
  return m;
}

TriangleMesh readPly(const std::string& path) {
  const detail::PlyFile ply = detail::parsePly(path);
  const auto* ve = ply.find("vertex");
  const auto* fe = ply.find("face");
  if (!ve) throw InputError(path + ": PLY has no vertex element");
  if (!fe || fe->lists.empty()) throw InputError(path + ": PLY has no faces (a point cloud? use loadPointCloud)");
  const int ix = ve->scalarIndex("x"), iy = ve->scalarIndex("y"), iz = ve->scalarIndex("z");
  if (ix < 0 || iy < 0 || iz < 0) throw InputError(path + ": PLY vertex element lacks x, y or z");
  TriangleMesh m;
  const std::size_t ns = ve->scalarCount();
  for (std::size_t r = 0; r < ve->count; ++r)
    m.vertices.emplace_back(ve->values[r * ns + ix], ve->values[r * ns + iy], ve->values[r * ns + iz]);
  for (const auto& f : fe->lists) {
    for (std::size_t k = 1; k + 1 < f.size(); ++k)
      m.triangles.emplace_back(static_cast<int>(f[0]), static_cast<int>(f[k]), static_cast<int>(f[k + 1]));
  }
  validateMesh(m, path);
  return m;
}

TriangleMesh readMesh(const std::string& path) {
  const std::string ext = fileExtension(path);
  if (ext == "stl") return readStl(path);
  if (ext == "obj") return readObj(path);
  if (ext == "ply") return readPly(path);
  throw InputError(path + ": unknown mesh extension '." + ext + "' (expected .stl, .obj or .ply)");
}

std::vector<TriangleMesh> readObjPieces(const std::string& path, std::vector<std::string>* names) {
  const ObjGroups g = parseObj(path);
  std::vector<TriangleMesh> pieces;
  if (names) names->clear();
  for (std::size_t k = 0; k < g.faces.size(); ++k) {
    if (g.faces[k].empty()) continue;
    // Each piece gets only the vertices it uses, renumbered.
    TriangleMesh m;
    std::vector<int> remap(g.vertices.size(), -1);
    for (const auto& f : g.faces[k]) {
      Eigen::Vector3i t;
      for (int c = 0; c < 3; ++c) {
        int& r = remap[static_cast<std::size_t>(f[c])];
        if (r < 0) {
          r = static_cast<int>(m.vertices.size());
          m.vertices.push_back(g.vertices[static_cast<std::size_t>(f[c])]);
        }
        t[c] = r;
      }
      m.triangles.push_back(t);
    }
    validateMesh(m, path + " (group '" + g.names[k] + "')");
    pieces.push_back(std::move(m));
    if (names) names->push_back(g.names[k]);
  }
  if (pieces.empty()) throw InputError(path + ": OBJ has no faces");
  return pieces;
}

void writeStl(const std::string& path, const TriangleMesh& m) {
  writeFileAtomic(path, [&](std::ostream& o) {
    char header[80] = {};
    std::strncpy(header, "poegrasp binary STL, metres", sizeof(header) - 1);
    o.write(header, 80);
    putU32(o, static_cast<std::uint32_t>(m.triangles.size()));
    for (const auto& t : m.triangles) {
      const Vec3 &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]];
      Vec3 n = (b - a).cross(c - a);
      if (n.norm() > 0) n.normalize();
      for (int k = 0; k < 3; ++k) putF32(o, n[k]);
      for (const Vec3* v : {&a, &b, &c})
        for (int k = 0; k < 3; ++k) putF32(o, (*v)[k]);
      const std::uint16_t attr = 0;
      o.write(reinterpret_cast<const char*>(&attr), 2);
    }
  });
}

namespace {
void writeObjGroup(std::ostream& o, const TriangleMesh& m, const std::string& name, std::size_t& base) {
  o << "o " << name << "\n";
  for (const auto& v : m.vertices) o << "v " << v.x() << " " << v.y() << " " << v.z() << "\n";
  for (const auto& t : m.triangles) o << "f " << base + t[0] + 1 << " " << base + t[1] + 1 << " " << base + t[2] + 1 << "\n";
  base += m.vertices.size();
}
}  // namespace

void writeObj(const std::string& path, const TriangleMesh& m) {
  writeFileAtomic(path, [&](std::ostream& o) {
    o.precision(9);
    o << "# poegrasp mesh, metres\n";
    std::size_t base = 0;
    writeObjGroup(o, m, "mesh", base);
  });
}

void writeObjPieces(const std::string& path, const std::vector<TriangleMesh>& pieces) {
  writeFileAtomic(path, [&](std::ostream& o) {
    o.precision(9);
    o << "# poegrasp convex decomposition, metres: one convex piece per o group\n";
    std::size_t base = 0;
    for (std::size_t i = 0; i < pieces.size(); ++i) writeObjGroup(o, pieces[i], "piece_" + std::to_string(i), base);
  });
}

}  // namespace poegrasp
