// Grasp and query-density pictures drawn with the software rasteriser.
#include "poegrasp/viz/scene_render.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "poegrasp/core/error.hpp"

namespace poegrasp::viz {

View parseView(const std::string& name) {
  if (name == "front") return View::Front;
  if (name == "top") return View::Top;
  if (name == "side") return View::Side;
  if (name == "iso") return View::Iso;
  throw InputError("--view: '" + name + "' is not one of front, top, side, iso");
}

void PictureOptions::validate() const {
  if (width < 16 || width > 8192) throw InputError("--width: " + std::to_string(width) + " is not in [16, 8192]");
  if (height < 16 || height > 8192) throw InputError("--height: " + std::to_string(height) + " is not in [16, 8192]");
  if (!(fov_y > 0.05 && fov_y < 3.0)) throw InputError("fov_y: must be in (0.05, 3) rad");
  if (point_size < 1 || point_size > 32) throw InputError("point_size: must be in [1, 32]");
}

std::vector<Pose> handLinkPoses(const Hand& hand, const Pose& wrist, const Eigen::VectorXd& joints) {
  if (joints.size() != hand.description().numJoints())
    throw InputError("grasp has " + std::to_string(joints.size()) + " joint values, the hand '" +
                     hand.description().name + "' has " + std::to_string(hand.description().numJoints()) + " joints");
  std::vector<Pose> poses;
  hand.forwardKinematics(wrist, joints, poses);
  return poses;
}

void drawHand(Canvas& canvas, const Hand& hand, const std::vector<Pose>& link_poses, Color color, Layer layer) {
  const auto& links = hand.description().links;
  for (std::size_t i = 0; i < links.size() && i < link_poses.size(); ++i)
    for (const auto& piece : links[i].collision) canvas.convex(piece, link_poses[i], color, layer);
}

namespace {
void extendByHand(Eigen::AlignedBox3d& box, const Hand& hand, const std::vector<Pose>& poses) {
  const auto& links = hand.description().links;
  for (std::size_t i = 0; i < links.size(); ++i) {
    box.extend(poses[i].p);
    for (const auto& piece : links[i].collision)
      for (const auto& v : piece.vertices) box.extend(poses[i].transform(v));
  }
}
}  // namespace

Eigen::AlignedBox3d sceneBounds(const SceneContent& scene, const Hand& hand, const std::vector<PlannedGrasp>& grasps,
                                bool approach) {
  Eigen::AlignedBox3d box;
  for (const auto& p : scene.cloud) box.extend(p);
  for (const auto& v : scene.mesh.vertices) box.extend(v);
  for (const auto& g : grasps) {
    extendByHand(box, hand, handLinkPoses(hand, g.grasp.wrist, g.grasp.joints));
    if (approach && !g.approach.empty())
      extendByHand(box, hand, handLinkPoses(hand, g.approach.front().wrist, g.approach.front().joints));
  }
  if (box.isEmpty()) box.extend(Vec3::Zero());
  return box;
}

Camera viewCamera(const Eigen::AlignedBox3d& bounds, View view, int width, int height, double fov_y) {
  const Vec3 centre = bounds.center();
  const double radius = std::max(0.5 * bounds.diagonal().norm(), 0.02);
  Vec3 dir, up = Vec3::UnitZ();
  switch (view) {
    case View::Front: dir = Vec3(-1, 0, 0.15); break;
    case View::Side: dir = Vec3(0, -1, 0.15); break;
    case View::Top: dir = Vec3(0, 0, 1); up = Vec3::UnitX(); break;
    case View::Iso: dir = Vec3(-1, -1, 0.9); break;
  }
  // The bounding sphere fits the narrower of the two fields of view.
  const double fov = std::min(fov_y, 2.0 * std::atan(std::tan(0.5 * fov_y) * width / height));
  const double distance = radius / std::sin(0.5 * fov) * 1.02;
  return Camera::lookAt(centre + distance * dir.normalized(), centre, up, width, height, fov_y);
}

void drawScene(Canvas& canvas, const SceneContent& scene, const PictureOptions& options) {
  canvas.lighting = options.lighting;
  if (options.table) {
    // A square of table around the object (and the points), a little below z = 0 so that
    // points and mesh faces on the table plane win the depth test.
    Eigen::AlignedBox3d box;
    for (const auto& p : scene.cloud) box.extend(p);
    for (const auto& v : scene.mesh.vertices) box.extend(v);
    if (!box.isEmpty()) {
      const double r = std::max(0.1, 0.75 * (box.max() - box.min()).head<2>().maxCoeff());
      const Vec3 c(box.center().x(), box.center().y(), -0.0005);
      const Vec3 a = c + Vec3(-r, -r, 0), b = c + Vec3(r, -r, 0), d = c + Vec3(r, r, 0), e = c + Vec3(-r, r, 0);
      const bool lit = canvas.lighting;
      canvas.lighting = false;  // flat grey: the table is context, not content
      canvas.triangle(a, b, d, palette::kTable, Layer::Table);
      canvas.triangle(a, d, e, palette::kTable, Layer::Table);
      canvas.lighting = lit;
    }
  }
  if (!scene.mesh.empty()) canvas.mesh(scene.mesh, Pose(), palette::kMesh, Layer::Mesh);
  // 2 mm towards the camera: the scan's points lie on the mesh (within the sensor noise).
  for (const auto& p : scene.cloud) canvas.point(p, palette::kCloud, options.point_size, Layer::Cloud, 0.002);
}

Canvas renderGrasp(const SceneContent& scene, const Hand& hand, const PlannedGrasp& grasp, const Camera& camera,
                   const PictureOptions& options) {
  options.validate();
  Canvas canvas(camera);
  drawScene(canvas, scene, options);
  if (options.ghost && grasp.approach.size() > 1) {
    const Waypoint& pre = grasp.approach.front();
    drawHand(canvas, hand, handLinkPoses(hand, pre.wrist, pre.joints), palette::kGhostHand, Layer::GhostHand);
  }
  if (options.approach && grasp.approach.size() > 1) {
    for (std::size_t i = 0; i + 1 < grasp.approach.size(); ++i)
      canvas.line(grasp.approach[i].wrist.p, grasp.approach[i + 1].wrist.p, palette::kPath, 2, Layer::Overlay, 0.001);
    for (const auto& w : grasp.approach) canvas.point(w.wrist.p, palette::kPath, 5, Layer::Overlay);
  }
  drawHand(canvas, hand, handLinkPoses(hand, grasp.grasp.wrist, grasp.grasp.joints), palette::kHand, Layer::Hand);
  return canvas;
}

std::string graspCaption(const PlannedGrasp& grasp, int rank) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "#%d %s  log||L|| %.2f", rank, grasp.type_name.c_str(), grasp.grasp.log_normalised);
  return buf;
}

namespace {
constexpr int kCaptionHeight = 2 * kGlyphHeight + 8;  // scale-2 text and a margin

Image withCaption(const Image& panel, const std::string& caption) {
  Image out(panel.width(), panel.height() + kCaptionHeight);
  out.blit(panel, 0, kCaptionHeight);
  int scale = 2;
  if (textWidth(caption, scale) + 8 > panel.width()) scale = 1;
  drawText(out, 4, 4, caption, palette::kText, scale);
  return out;
}
}  // namespace

Image renderGraspGrid(const SceneContent& scene, const Hand& hand, const std::vector<PlannedGrasp>& grasps,
                      const std::vector<int>& ranks, const PictureOptions& options, int columns) {
  options.validate();
  if (grasps.empty()) throw InputError("no grasps to draw");
  if (ranks.size() != grasps.size()) throw InternalError("renderGraspGrid: one rank per grasp");
  const int n = static_cast<int>(grasps.size());
  const int cols = columns > 0 ? std::min(columns, n) : static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
  const int rows = (n + cols - 1) / cols;
  // One camera for every panel, so that grasps compare at a glance.
  const Camera camera =
      viewCamera(sceneBounds(scene, hand, grasps, options.approach || options.ghost), options.view, options.width,
                 options.height, options.fov_y);
  const int ph = options.height + kCaptionHeight;
  Image out(cols * options.width + (cols - 1) * 2, rows * ph + (rows - 1) * 2, Color{150, 150, 150});
  for (int i = 0; i < n; ++i) {
    const Canvas c = renderGrasp(scene, hand, grasps[static_cast<std::size_t>(i)], camera, options);
    out.blit(withCaption(c.image(), graspCaption(grasps[static_cast<std::size_t>(i)], ranks[static_cast<std::size_t>(i)])),
             (i % cols) * (options.width + 2), (i / cols) * (ph + 2));
  }
  return out;
}

Image renderLinkPoses(const SceneContent& scene, const Hand& hand, int link, const std::vector<Pose>& samples,
                      const PictureOptions& options, const std::string& caption) {
  options.validate();
  const auto& links = hand.description().links;
  if (link < 0 || link >= static_cast<int>(links.size())) throw InputError("link index out of range");
  Eigen::AlignedBox3d box;
  for (const auto& p : scene.cloud) box.extend(p);
  for (const auto& v : scene.mesh.vertices) box.extend(v);
  for (const auto& s : samples) box.extend(s.p);
  if (box.isEmpty()) box.extend(Vec3::Zero());
  const Camera camera = viewCamera(box, options.view, options.width, options.height, options.fov_y);
  Canvas canvas(camera);
  drawScene(canvas, scene, options);
  const HandLink& l = links[static_cast<std::size_t>(link)];
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const Color c = palette::kHand;
    if (l.collision.empty()) {
      const double a = 0.01;  // a 1 cm frame: x red, y green, z blue
      canvas.line(samples[i].p, samples[i].transform(Vec3(a, 0, 0)), {220, 40, 40}, 1, Layer::Overlay);
      canvas.line(samples[i].p, samples[i].transform(Vec3(0, a, 0)), {40, 160, 40}, 1, Layer::Overlay);
      canvas.line(samples[i].p, samples[i].transform(Vec3(0, 0, a)), {40, 40, 220}, 1, Layer::Overlay);
    } else {
      for (const auto& piece : l.collision) canvas.convexEdges(piece, samples[i], c, 1, Layer::Hand);
    }
  }
  return withCaption(canvas.image(), caption);
}

}  // namespace poegrasp::viz
