// Point cloud files: conversion between PointCloud and the column table, and PLY in and out.
#include <array>
#include <cmath>
#include <cstring>
#include <map>
#include <sstream>

#include "../mesh/ply_format.hpp"
#include "cloud_table.hpp"
#include "poegrasp/cloud/cloud_io.hpp"
#include "poegrasp/core/error.hpp"
#include "poegrasp/core/io.hpp"

namespace poegrasp {

namespace {

using detail::CloudTable;

CloudTable toTable(const PointCloud& c) {
  CloudTable t;
  const std::size_t n = c.size();
  if (!c.normals.empty() && c.normals.size() != n) throw InternalError("PointCloud: normals.size() != points.size()");
  if (!c.view.empty() && c.view.size() != n) throw InternalError("PointCloud: view.size() != points.size()");
  auto col = [&](auto f) {
    std::vector<double> v(n);
    for (std::size_t i = 0; i < n; ++i) v[i] = f(i);
    return v;
  };
  for (int k = 0; k < 3; ++k) t.add(std::string(1, "xyz"[k]), false, col([&](std::size_t i) { return c.points[i][k]; }));
  if (!c.normals.empty())
    for (int k = 0; k < 3; ++k)
      t.add(std::string("normal_") + "xyz"[k], false, col([&](std::size_t i) { return c.normals[i][k]; }));
  if (c.viewpoints.size() == 1 && c.view.empty()) {
    t.has_viewpoint = true;
    t.viewpoint = c.viewpoints[0];
  } else if (!c.viewpoints.empty()) {
    // Per-point viewpoints (PCL's PointWithViewpoint names) and the view index: self-contained.
    for (int k = 0; k < 3; ++k)
      t.add(std::string("vp_") + "xyz"[k], false, col([&](std::size_t i) { return c.viewpointOf(i)[k]; }));
    t.add("view", true, col([&](std::size_t i) { return c.view.empty() ? 0.0 : static_cast<double>(c.view[i]); }));
  }
  t.width = n;
  return t;
}

PointCloud fromTable(const CloudTable& t, const std::string& path, CloudReadInfo* info) {
  const int ix = t.find("x"), iy = t.find("y"), iz = t.find("z");
  if (ix < 0 || iy < 0 || iz < 0) throw InputError(path + ": point cloud lacks an x, y or z field");
  const int inx = t.find("normal_x"), iny = t.find("normal_y"), inz = t.find("normal_z");
  const bool has_n = inx >= 0 && iny >= 0 && inz >= 0;
  const int ivx = t.find("vp_x"), ivy = t.find("vp_y"), ivz = t.find("vp_z"), iv = t.find("view");
  const bool has_vp = ivx >= 0 && ivy >= 0 && ivz >= 0;
  const std::size_t n = t.rows();
  if (n == 0) throw InputError(path + ": point cloud is empty (0 points)");
  PointCloud c;
  CloudReadInfo ri;
  ri.width = t.width;
  ri.height = t.height;
  std::map<std::array<double, 3>, int> vp_index;  // distinct viewpoints -> view index
  std::map<int, Vec3> view_vp;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 p(t.columns[ix][i], t.columns[iy][i], t.columns[iz][i]);
    if (!p.allFinite()) {
      ++ri.skipped_nonfinite;
      continue;
    }
    c.points.push_back(p);
    if (has_n) {
      Vec3 nn(t.columns[inx][i], t.columns[iny][i], t.columns[inz][i]);
      if (!nn.allFinite()) nn = Vec3::Zero();
      c.normals.push_back(nn);
    }
    if (has_vp) {
      const Vec3 vp(t.columns[ivx][i], t.columns[ivy][i], t.columns[ivz][i]);
      int v;
      if (iv >= 0) {
        // Range check before the cast: a NaN or huge value cast to int is undefined behaviour.
        const double dv = t.columns[iv][i];
        if (!(dv >= 0 && dv <= 1000000))
          throw InputError(path + ": bad view index " + std::to_string(dv) + " at point " + std::to_string(i));
        v = static_cast<int>(dv);
        view_vp.emplace(v, vp);
      } else {
        auto [it, ins] = vp_index.emplace(std::array<double, 3>{vp.x(), vp.y(), vp.z()}, static_cast<int>(vp_index.size()));
        v = it->second;
        if (ins) view_vp.emplace(v, vp);
      }
      c.view.push_back(v);
    }
  }
  if (c.points.empty())
    throw InputError(path + ": every point (" + std::to_string(n) + ") has a NaN or Inf coordinate");
  if (has_vp) {
    const int nv = view_vp.rbegin()->first + 1;
    c.viewpoints.assign(static_cast<std::size_t>(nv), Vec3::Zero());
    for (const auto& [v, vp] : view_vp) c.viewpoints[static_cast<std::size_t>(v)] = vp;
  } else {
    c.viewpoints = {t.viewpoint};  // PCD VIEWPOINT header, the origin by default
  }
  if (info) *info = ri;
  return c;
}

CloudTable readPlyTable(const std::string& path) {
  const detail::PlyFile ply = detail::parsePly(path);
  const auto* ve = ply.find("vertex");
  if (!ve) throw InputError(path + ": PLY has no vertex element");
  CloudTable t;
  const std::size_t ns = ve->scalarCount();
  std::size_t k = 0;
  for (const auto& p : ve->properties) {
    if (p.is_list) continue;
    std::vector<double> col(ve->count);
    for (std::size_t r = 0; r < ve->count; ++r) col[r] = ve->values[r * ns + k];
    std::string name = p.name;
    if (name == "nx" || name == "ny" || name == "nz") name = std::string("normal_") + name[1];
    t.add(name, p.type != "float" && p.type != "double" && p.type != "float32" && p.type != "float64", std::move(col));
    ++k;
  }
  t.width = ve->count;
  return t;
}

void writePlyTable(const std::string& path, const CloudTable& t, bool binary) {
  writeFileAtomic(path, [&](std::ostream& o) {
    o << "ply\nformat " << (binary ? "binary_little_endian" : "ascii") << " 1.0\ncomment poegrasp point cloud, metres\n";
    if (t.has_viewpoint)
      o << "comment viewpoint " << t.viewpoint.x() << " " << t.viewpoint.y() << " " << t.viewpoint.z() << "\n";
    o << "element vertex " << t.rows() << "\n";
    for (std::size_t k = 0; k < t.names.size(); ++k) o << "property " << (t.is_int[k] ? "int" : "float") << " " << t.names[k] << "\n";
    o << "end_header\n";
    o.precision(9);
    for (std::size_t i = 0; i < t.rows(); ++i) {
      for (std::size_t k = 0; k < t.names.size(); ++k) {
        if (binary) {
          if (t.is_int[k]) {
            const std::int32_t v = static_cast<std::int32_t>(t.columns[k][i]);
            o.write(reinterpret_cast<const char*>(&v), 4);
          } else {
            const float v = static_cast<float>(t.columns[k][i]);
            o.write(reinterpret_cast<const char*>(&v), 4);
          }
        } else {
          o << (k ? " " : "") << static_cast<float>(t.columns[k][i]);
        }
      }
      if (!binary) o << "\n";
    }
  });
}

}  // namespace

PointCloud loadPcd(const std::string& path, CloudReadInfo* info) {
  return fromTable(detail::readPcdTable(path), path, info);
}

void savePcd(const std::string& path, const PointCloud& cloud, PcdEncoding encoding) {
  detail::writePcdTable(path, toTable(cloud), encoding);
}

PointCloud loadPly(const std::string& path, CloudReadInfo* info) {
  CloudTable t = readPlyTable(path);
  // Our writer records a single viewpoint as a comment; PLY has no standard for it.
  const std::string head = readFile(path).substr(0, 4096);
  const auto pos = head.find("comment viewpoint ");
  if (pos != std::string::npos) {
    std::istringstream s(head.substr(pos + 18));
    Vec3 v;
    if (s >> v.x() >> v.y() >> v.z()) {
      t.has_viewpoint = true;
      t.viewpoint = v;
    }
  }
  return fromTable(t, path, info);
}

void savePly(const std::string& path, const PointCloud& cloud, bool binary) { writePlyTable(path, toTable(cloud), binary); }

PointCloud loadPointCloud(const std::string& path, CloudReadInfo* info) {
  const std::string ext = fileExtension(path);
  if (ext == "pcd") return loadPcd(path, info);
  if (ext == "ply") return loadPly(path, info);
  throw InputError(path + ": unknown point cloud extension '." + ext + "' (expected .pcd or .ply)");
}

void savePointCloud(const std::string& path, const PointCloud& cloud, PcdEncoding encoding) {
  const std::string ext = fileExtension(path);
  if (ext == "pcd") return savePcd(path, cloud, encoding);
  if (ext == "ply") return savePly(path, cloud, encoding != PcdEncoding::Ascii);
  throw InputError(path + ": unknown point cloud extension '." + ext + "' (expected .pcd or .ply)");
}

void saveFeatureCloud(const std::string& path, const FeatureCloud& f, PcdEncoding encoding) {
  CloudTable t;
  const std::size_t n = f.size();
  auto col = [&](auto g) {
    std::vector<double> v(n);
    for (std::size_t i = 0; i < n; ++i) v[i] = g(f.features[i]);
    return v;
  };
  for (int k = 0; k < 3; ++k) t.add(std::string(1, "xyz"[k]), false, col([k](const SurfaceFeature& s) { return s.p[k]; }));
  for (int k = 0; k < 3; ++k)
    t.add(std::string("normal_") + "xyz"[k], false, col([k](const SurfaceFeature& s) { return s.normal()[k]; }));
  for (int k = 0; k < 3; ++k)
    t.add(std::string("pd_") + "xyz"[k], false, col([k](const SurfaceFeature& s) { return s.principalDirection()[k]; }));
  t.add("k1", false, col([](const SurfaceFeature& s) { return s.r[0]; }));
  t.add("k2", false, col([](const SurfaceFeature& s) { return s.r[1]; }));
  t.width = n;
  if (f.viewpoints.size() == 1) {
    t.has_viewpoint = true;
    t.viewpoint = f.viewpoints[0];
  }
  if (fileExtension(path) == "ply") return writePlyTable(path, t, encoding != PcdEncoding::Ascii);
  detail::writePcdTable(path, t, encoding);
}

FeatureCloud loadFeatureCloud(const std::string& path) {
  const CloudTable t = fileExtension(path) == "ply" ? readPlyTable(path) : detail::readPcdTable(path);
  const char* need[] = {"x", "y", "z", "normal_x", "normal_y", "normal_z", "pd_x", "pd_y", "pd_z", "k1", "k2"};
  int idx[11];
  for (int k = 0; k < 11; ++k) {
    idx[k] = t.find(need[k]);
    if (idx[k] < 0) throw InputError(path + ": feature cloud lacks the field '" + need[k] + "'");
  }
  FeatureCloud f;
  for (std::size_t i = 0; i < t.rows(); ++i) {
    double v[11];
    for (int k = 0; k < 11; ++k) v[k] = t.columns[idx[k]][i];
    SurfaceFeature s;
    s.p = Vec3(v[0], v[1], v[2]);
    const Vec3 n(v[3], v[4], v[5]), pd(v[6], v[7], v[8]);
    if (!s.p.allFinite() || !n.allFinite() || !pd.allFinite() || n.norm() < 0.5) continue;
    s.q = Quat(frameFromZX(n, pd)).normalized();
    s.r = Eigen::Vector2d(v[9], v[10]);
    f.features.push_back(s);
  }
  if (f.empty()) throw InputError(path + ": feature cloud has no valid features");
  if (t.has_viewpoint) f.viewpoints = {t.viewpoint};
  return f;
}

}  // namespace poegrasp
