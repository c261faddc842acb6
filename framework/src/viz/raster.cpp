// The software rasteriser: perspective-correct depth by interpolating 1/z over screen space,
// top-left-style coverage by pixel-centre sampling, Lambert shading per face.
#include "poegrasp/viz/raster.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <utility>

#include "poegrasp/core/error.hpp"

namespace poegrasp::viz {

Camera Camera::lookAt(const Vec3& eye, const Vec3& target, const Vec3& up, int width, int height, double fov_y) {
  const Vec3 forward = target - eye;
  if (forward.norm() < 1e-9) throw InputError("camera: eye and target coincide");
  const Vec3 z = forward.normalized();
  Vec3 x = z.cross(up);  // OpenCV: x right = forward x up, y down = forward x right
  if (x.norm() < 1e-9) throw InputError("camera: the up direction is parallel to the view direction");
  x.normalize();
  const Vec3 y = z.cross(x);
  Mat3 r;
  r.col(0) = x;
  r.col(1) = y;
  r.col(2) = z;
  Camera c;
  c.pose = Pose(eye, Quat(r).normalized());
  c.width = width;
  c.height = height;
  c.fy = 0.5 * height / std::tan(0.5 * fov_y);
  c.fx = c.fy;
  c.cx = 0.5 * (width - 1);
  c.cy = 0.5 * (height - 1);
  return c;
}

bool Camera::project(const Vec3& world, Eigen::Vector2d& pixel, double* depth) const {
  const Vec3 c = toCamera(world);
  if (c.z() < near) return false;
  pixel = {fx * c.x() / c.z() + cx, fy * c.y() / c.z() + cy};
  if (depth) *depth = c.z();
  return true;
}

Canvas::Canvas(const Camera& camera, Color background)
    : camera_(camera),
      world_to_camera_(camera.pose.inverse()),
      image_(camera.width, camera.height, background),
      zbuf_(static_cast<std::size_t>(camera.width) * camera.height, std::numeric_limits<double>::infinity()),
      layers_(zbuf_.size(), Layer::Background) {}

Layer Canvas::layer(int x, int y) const {
  if (!image_.inside(x, y)) return Layer::Background;
  return layers_[static_cast<std::size_t>(y) * image_.width() + x];
}

double Canvas::depth(int x, int y) const {
  if (!image_.inside(x, y)) return std::numeric_limits<double>::infinity();
  return zbuf_[static_cast<std::size_t>(y) * image_.width() + x];
}

void Canvas::plot(int x, int y, double z, Color c, Layer layer) {
  if (!image_.inside(x, y)) return;
  const std::size_t i = static_cast<std::size_t>(y) * image_.width() + x;
  if (z >= zbuf_[i]) return;
  zbuf_[i] = z;
  layers_[i] = layer;
  image_.set(x, y, c);
}

void Canvas::triangle(const Vec3& a, const Vec3& b, const Vec3& c, Color color, Layer layer) {
  const Vec3 pa = world_to_camera_.transform(a), pb = world_to_camera_.transform(b), pc = world_to_camera_.transform(c);
  // Triangles crossing the near plane are dropped rather than clipped: the scenes are framed so
  // that everything is well in front of the camera.
  if (pa.z() < camera_.near || pb.z() < camera_.near || pc.z() < camera_.near) return;
  Color shaded = color;
  if (lighting) {
    Vec3 n = (pb - pa).cross(pc - pa);
    if (n.norm() < 1e-30) return;
    n.normalize();
    const Vec3 view = -(pa + pb + pc).normalized();  // towards the camera
    if (n.dot(view) < 0) n = -n;                       // two-sided
    const Vec3 light = Vec3(-0.4, -0.6, -1.0).normalized();  // from the upper left, behind the camera
    const double diffuse = std::max(0.0, n.dot(light));
    shaded = color.scaled(0.35 + 0.65 * diffuse);
  }
  const auto proj = [&](const Vec3& p) {
    return Eigen::Vector3d(camera_.fx * p.x() / p.z() + camera_.cx, camera_.fy * p.y() / p.z() + camera_.cy, 1.0 / p.z());
  };
  const Eigen::Vector3d s0 = proj(pa), s1 = proj(pb), s2 = proj(pc);
  const double area = (s1.x() - s0.x()) * (s2.y() - s0.y()) - (s2.x() - s0.x()) * (s1.y() - s0.y());
  if (std::abs(area) < 1e-12) return;
  const int x0 = std::max(0, static_cast<int>(std::floor(std::min({s0.x(), s1.x(), s2.x()}))));
  const int x1 = std::min(image_.width() - 1, static_cast<int>(std::ceil(std::max({s0.x(), s1.x(), s2.x()}))));
  const int y0 = std::max(0, static_cast<int>(std::floor(std::min({s0.y(), s1.y(), s2.y()}))));
  const int y1 = std::min(image_.height() - 1, static_cast<int>(std::ceil(std::max({s0.y(), s1.y(), s2.y()}))));
  const double inv = 1.0 / area;
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const double px = x, py = y;
      const double w0 = ((s1.x() - px) * (s2.y() - py) - (s2.x() - px) * (s1.y() - py)) * inv;
      const double w1 = ((s2.x() - px) * (s0.y() - py) - (s0.x() - px) * (s2.y() - py)) * inv;
      const double w2 = 1.0 - w0 - w1;
      if (w0 < -1e-9 || w1 < -1e-9 || w2 < -1e-9) continue;
      const double inv_z = w0 * s0.z() + w1 * s1.z() + w2 * s2.z();  // 1/z is affine in screen space
      plot(x, y, 1.0 / inv_z, shaded, layer);
    }
  }
}

void Canvas::mesh(const TriangleMesh& m, const Pose& pose, Color color, Layer layer) {
  std::vector<Vec3> v(m.vertices.size());
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = pose.transform(m.vertices[i]);
  for (const auto& t : m.triangles) triangle(v[t[0]], v[t[1]], v[t[2]], color, layer);
}

void Canvas::convex(const ConvexPolytope& piece, const Pose& pose, Color color, Layer layer) {
  std::vector<Vec3> v(piece.vertices.size());
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = pose.transform(piece.vertices[i]);
  for (const auto& t : piece.triangles) triangle(v[t[0]], v[t[1]], v[t[2]], color, layer);
}

void Canvas::point(const Vec3& p, Color color, int size, Layer layer, double depth_bias) {
  Eigen::Vector2d px;
  double z = 0;
  if (!camera_.project(p, px, &z)) return;
  z -= depth_bias;
  const int half = size / 2;
  const int cx = static_cast<int>(std::lround(px.x())), cy = static_cast<int>(std::lround(px.y()));
  for (int y = cy - half; y < cy - half + size; ++y)
    for (int x = cx - half; x < cx - half + size; ++x) plot(x, y, z, color, layer);
}

void Canvas::line(const Vec3& a, const Vec3& b, Color color, int width, Layer layer, double depth_bias) {
  Vec3 ca = world_to_camera_.transform(a), cb = world_to_camera_.transform(b);
  // Clip against the near plane so that a line passing the camera still draws its visible part.
  if (ca.z() < camera_.near && cb.z() < camera_.near) return;
  if (ca.z() < camera_.near) ca = ca + (cb - ca) * ((camera_.near - ca.z()) / (cb.z() - ca.z()));
  if (cb.z() < camera_.near) cb = cb + (ca - cb) * ((camera_.near - cb.z()) / (ca.z() - cb.z()));
  const Eigen::Vector2d sa(camera_.fx * ca.x() / ca.z() + camera_.cx, camera_.fy * ca.y() / ca.z() + camera_.cy);
  const Eigen::Vector2d sb(camera_.fx * cb.x() / cb.z() + camera_.cx, camera_.fy * cb.y() / cb.z() + camera_.cy);
  const double len = (sb - sa).norm();
  const int steps = std::max(1, static_cast<int>(std::ceil(len * 2.0)));
  if (len > 1e5) return;  // wildly off screen
  const int half = width / 2;
  for (int k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) / steps;
    const Eigen::Vector2d s = sa + t * (sb - sa);
    // 1/z is affine along the screen-space segment.
    const double z = 1.0 / ((1 - t) / ca.z() + t / cb.z()) - depth_bias;
    const int x = static_cast<int>(std::lround(s.x())), y = static_cast<int>(std::lround(s.y()));
    for (int dy = -half; dy < width - half; ++dy)
      for (int dx = -half; dx < width - half; ++dx) plot(x + dx, y + dy, z, color, layer);
  }
}

void Canvas::convexEdges(const ConvexPolytope& piece, const Pose& pose, Color color, int width, Layer layer) {
  // An edge is drawn where it separates two different face planes (coplanar triangles share a plane).
  std::map<std::pair<int, int>, std::vector<int>> edges;
  for (std::size_t t = 0; t < piece.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      int i = piece.triangles[t][k], j = piece.triangles[t][(k + 1) % 3];
      if (i > j) std::swap(i, j);
      edges[{i, j}].push_back(t < piece.triangle_plane.size() ? piece.triangle_plane[t] : static_cast<int>(t));
    }
  for (const auto& [e, planes] : edges) {
    if (planes.size() == 2 && planes[0] == planes[1]) continue;
    line(pose.transform(piece.vertices[e.first]), pose.transform(piece.vertices[e.second]), color, width, layer, 0.0005);
  }
}

}  // namespace poegrasp::viz
