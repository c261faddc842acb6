// A small software rasteriser for headless pictures: a pinhole camera (OpenCV axes, as
// camera/depth_camera.hpp), a z-buffer, flat Lambert-shaded triangles, points drawn as small
// squares and depth-tested lines. No GPU, no window system: the same picture on every machine.
#pragma once
#include <Eigen/Core>
#include <vector>

#include "poegrasp/geometry/convex.hpp"
#include "poegrasp/math/pose.hpp"
#include "poegrasp/mesh/triangle_mesh.hpp"
#include "poegrasp/viz/image.hpp"

namespace poegrasp::viz {

/// A pinhole camera. `pose` is camera-to-world with OpenCV axes (x right, y down, z forward);
/// pixel centres are at integer coordinates: a point projects to (fx X/Z + cx, fy Y/Z + cy).
struct Camera {
  Pose pose;
  int width = 800, height = 600;
  double fx = 800, fy = 800, cx = 399.5, cy = 299.5;
  double near = 0.01;  ///< m: nothing nearer than this along the optical axis is drawn

  /// A camera at `eye` looking at `target`, with `up` appearing upwards; vertical field of view
  /// `fov_y` (rad). InputError if eye == target or up is parallel to the view direction.
  static Camera lookAt(const Vec3& eye, const Vec3& target, const Vec3& up, int width, int height, double fov_y);
  /// Camera coordinates of a world point.
  Vec3 toCamera(const Vec3& world) const { return pose.inverse().transform(world); }
  /// Pixel (x, y) and depth of a world point; false if it is behind the near plane.
  bool project(const Vec3& world, Eigen::Vector2d& pixel, double* depth = nullptr) const;
};

/// What a pixel shows (kept beside the colour so that tests and callers can ask).
enum class Layer : std::uint8_t { Background = 0, Table, Cloud, Mesh, Hand, GhostHand, Overlay };

/// An image with a z-buffer and a layer buffer, drawn through one camera.
class Canvas {
 public:
  Canvas(const Camera& camera, Color background = palette::kBackground);

  const Camera& camera() const { return camera_; }
  const Image& image() const { return image_; }
  Image& image() { return image_; }
  Layer layer(int x, int y) const;
  double depth(int x, int y) const;  ///< +inf where nothing was drawn

  /// Lambert shading with a light from the camera's upper left plus ambient light; off: every
  /// triangle in its flat base colour (exact colours, for tests and masks).
  bool lighting = true;

  /// One triangle in world coordinates, flat-shaded by its geometric normal (two-sided).
  void triangle(const Vec3& a, const Vec3& b, const Vec3& c, Color color, Layer layer);
  void mesh(const TriangleMesh& mesh, const Pose& pose, Color color, Layer layer);
  void convex(const ConvexPolytope& piece, const Pose& pose, Color color, Layer layer);
  /// A square of `size` pixels centred on the projection of `p`, depth-tested at p's depth less
  /// `depth_bias` (m; so that points lying on a drawn surface stay visible).
  void point(const Vec3& p, Color color, int size, Layer layer, double depth_bias = 0.0);
  /// A depth-tested line `width` pixels wide; `depth_bias` (m) pulls it towards the camera so
  /// that lines on a surface stay visible.
  void line(const Vec3& a, const Vec3& b, Color color, int width, Layer layer, double depth_bias = 0.0);
  /// The outline of a convex piece: edges between triangles of different face planes.
  void convexEdges(const ConvexPolytope& piece, const Pose& pose, Color color, int width, Layer layer);

 private:
  void plot(int x, int y, double z, Color c, Layer layer);
  Camera camera_;
  Pose world_to_camera_;
  Image image_;
  std::vector<double> zbuf_;
  std::vector<Layer> layers_;
};

}  // namespace poegrasp::viz
