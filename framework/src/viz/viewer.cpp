// Scene JSON and page assembly of the interactive viewer.
#include "poegrasp/viz/viewer.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <tuple>

#include "poegrasp/core/error.hpp"
#include "poegrasp/core/io.hpp"
#include "poegrasp/viz/scene_render.hpp"

namespace poegrasp::viz {

namespace {

using nlohmann::json;

// 10 micrometres: far below what a screen shows, and the JSON stays short.
double r5(double v) { return std::round(v * 1e5) / 1e5; }
double r4(double v) { return std::round(v * 1e4) / 1e4; }

json poseArray(const Pose& p) {
  const Quat q = quatCanonical(p.q);
  return json::array({r5(p.p.x()), r5(p.p.y()), r5(p.p.z()), r5(q.w()), r5(q.x()), r5(q.y()), r5(q.z())});
}

json linkPoses(const Hand& hand, const Pose& wrist, const Eigen::VectorXd& q) {
  json a = json::array();
  for (const auto& p : handLinkPoses(hand, wrist, q)) a.push_back(poseArray(p));
  return a;
}

double finiteOr(double v, double fallback) { return std::isfinite(v) ? v : fallback; }

json flatPoints(const std::vector<Vec3>& pts) {
  std::vector<double> f;
  f.reserve(pts.size() * 3);
  for (const auto& p : pts) f.insert(f.end(), {r5(p.x()), r5(p.y()), r5(p.z())});
  return f;
}

json meshJson(const TriangleMesh& m) {
  std::vector<int> t;
  t.reserve(m.triangles.size() * 3);
  for (const auto& tri : m.triangles) t.insert(t.end(), {tri[0], tri[1], tri[2]});
  return {{"vertices", flatPoints(m.vertices)}, {"triangles", t}};
}

}  // namespace

TriangleMesh capTriangles(const TriangleMesh& mesh, std::size_t max_triangles) {
  if (mesh.triangles.size() <= max_triangles || mesh.empty()) return mesh;
  const Eigen::AlignedBox3d box = mesh.bounds();
  double cell = box.diagonal().norm() / 400.0;
  for (int attempt = 0; attempt < 40; ++attempt, cell *= 1.3) {
    std::map<std::tuple<long, long, long>, int> cells;
    std::vector<Vec3> sum;
    std::vector<int> count, remap(mesh.vertices.size());
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
      const Vec3 c = (mesh.vertices[i] - box.min()) / cell;
      const auto key = std::make_tuple(std::lround(std::floor(c.x())), std::lround(std::floor(c.y())),
                                       std::lround(std::floor(c.z())));
      auto [it, inserted] = cells.emplace(key, static_cast<int>(sum.size()));
      if (inserted) sum.push_back(Vec3::Zero()), count.push_back(0);
      sum[it->second] += mesh.vertices[i];
      ++count[it->second];
      remap[i] = it->second;
    }
    TriangleMesh out;
    for (std::size_t k = 0; k < sum.size(); ++k) out.vertices.push_back(sum[k] / count[k]);
    for (const auto& t : mesh.triangles) {
      const Eigen::Vector3i n(remap[t[0]], remap[t[1]], remap[t[2]]);
      if (n[0] != n[1] && n[1] != n[2] && n[0] != n[2]) out.triangles.push_back(n);
    }
    if (out.triangles.size() <= max_triangles) return out;
  }
  throw InternalError("capTriangles: could not simplify the mesh");
}

std::string viewerSceneJson(const GraspsFile& file, const Hand& hand, const ViewerInput& input,
                            const ViewerLimits& limits) {
  const HandDescription& d = hand.description();
  json j;
  j["format"] = "poegrasp-viewer-scene";
  j["version"] = 1;
  j["units"] = "metres; poses [x, y, z, qw, qx, qy, qz]";
  j["title"] = input.title;
  j["hand"]["name"] = d.name;
  json links = json::array();
  for (const auto& l : d.links) {
    json pieces = json::array();
    for (const auto& piece : l.collision) {
      std::vector<int> t;
      for (const auto& tri : piece.triangles) t.insert(t.end(), {tri[0], tri[1], tri[2]});
      pieces.push_back({{"vertices", flatPoints(piece.vertices)}, {"triangles", t}});
    }
    links.push_back({{"name", l.name}, {"pieces", pieces}});
  }
  j["hand"]["links"] = links;
  json grasps = json::array();
  const std::size_t ng = std::min(file.grasps.size(), limits.max_grasps);
  for (std::size_t i = 0; i < ng; ++i) {
    const PlannedGrasp& p = file.grasps[i];
    const Grasp& g = p.grasp;
    json e;
    e["rank"] = i + 1;
    e["type"] = p.type_name;
    // -inf (not evaluated) is not JSON: null.
    auto term = [](double v) { return std::isfinite(v) ? json(r4(v)) : json(nullptr); };
    e["terms"] = {{"log_normalised", term(g.log_normalised)},
                  {"log_likelihood", term(g.log_likelihood)},
                  {"log_contact", term(g.log_contact)},
                  {"log_configuration", term(g.log_configuration)},
                  {"log_collision", term(g.log_collision)}};
    e["table_collision"] = g.table_collision;
    e["seed_link"] = g.seed_link >= 0 && g.seed_link < d.numLinks() ? json(d.links[g.seed_link].name) : json(nullptr);
    std::vector<double> q(g.joints.data(), g.joints.data() + g.joints.size());
    for (auto& v : q) v = r5(finiteOr(v, 0.0));
    e["joints"] = q;
    e["wrist"] = poseArray(g.wrist);
    e["links"] = linkPoses(hand, g.wrist, g.joints);
    json approach = json::array();
    for (const auto& w : p.approach) approach.push_back({{"wrist", poseArray(w.wrist)}, {"links", linkPoses(hand, w.wrist, w.joints)}});
    e["approach"] = approach;
    grasps.push_back(std::move(e));
  }
  j["grasps"] = grasps;
  j["joint_names"] = file.joint_names;
  // The cloud thinned evenly (every k-th point): keeps its look, bounds the page size.
  std::vector<Vec3> pts;
  const std::size_t step = input.cloud.size() > limits.max_points
                               ? (input.cloud.size() + limits.max_points - 1) / limits.max_points
                               : 1;
  for (std::size_t i = 0; i < input.cloud.size(); i += step) pts.push_back(input.cloud[i]);
  j["cloud"] = {{"points", flatPoints(pts)}, {"original_size", input.cloud.size()}};
  if (!input.mesh.empty()) {
    j["mesh"] = meshJson(capTriangles(input.mesh, limits.max_triangles));
  } else {
    j["mesh"] = nullptr;
  }
  json dens = json::array();
  for (const auto& ds : input.densities) {
    json poses = json::array();
    for (const auto& p : ds.poses) poses.push_back(poseArray(p));
    dens.push_back({{"type", ds.type}, {"link", ds.link}, {"poses", poses}});
  }
  j["densities"] = dens;
  return j.dump();
}

std::string viewerHtml(const std::string& scene_json, const std::string& bundle_js, const std::string& title) {
  // '<' only occurs inside JSON strings, where \u003c means the same: nothing can close the tag.
  std::string safe_json;
  safe_json.reserve(scene_json.size());
  for (char c : scene_json) {
    if (c == '<') safe_json += "\\u003c";
    else safe_json += c;
  }
  // In JS, "<\/script" inside a string or regex means the same as "</script".
  std::string safe_js = bundle_js;
  for (std::size_t pos = 0; (pos = safe_js.find("</script", pos)) != std::string::npos; pos += 2) safe_js.replace(pos, 2, "<\\/");
  std::string safe_title;
  for (char c : title) {
    if (c == '<') safe_title += "&lt;";
    else if (c == '>') safe_title += "&gt;";
    else if (c == '&') safe_title += "&amp;";
    else safe_title += c;
  }
  std::string html;
  html.reserve(safe_json.size() + safe_js.size() + 2048);
  html += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  html += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  html += "<title>" + safe_title + "</title>\n";
  html += "<style>html,body{margin:0;height:100%;overflow:hidden;font:13px/1.4 system-ui,sans-serif;background:#fff}"
          "#poegrasp-view{position:absolute;inset:0}</style>\n</head>\n<body>\n<div id=\"poegrasp-view\"></div>\n";
  html += "<script type=\"application/json\" id=\"poegrasp-scene\">" + safe_json + "</script>\n";
  html += "<script>" + safe_js + "</script>\n</body>\n</html>\n";
  return html;
}

std::string defaultViewerBundlePath() { return std::string(POEGRASP_SOURCE_DIR) + "/viewer/dist/poegrasp-viewer.min.js"; }

std::string loadViewerBundle(const std::string& path) {
  if (!std::filesystem::exists(path))
    throw InputError("viewer bundle '" + path +
                     "' is missing: build it with scripts/build-viewer (needs node and npm), or give --bundle FILE");
  return readFile(path);
}

}  // namespace poegrasp::viz
