// Closest-hit ray casting with a bounding volume hierarchy (median split on the longest axis of the
// centroid bounds, leaves of up to 4 triangles) and Moller-Trumbore intersection.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "poegrasp/camera/depth_camera.hpp"
#include "poegrasp/core/error.hpp"

namespace poegrasp {

struct MeshRaycaster::Impl {
  struct Node {
    Eigen::Vector3f lo, hi;
    int left = -1, right = -1;  // children (internal) or -1
    int begin = 0, end = 0;     // triangle range (leaf)
  };
  struct Tri {
    Vec3 v0, e1, e2;
  };
  std::vector<Node> nodes;
  std::vector<Tri> tris;

  int build(std::vector<int>& idx, std::vector<Vec3>& centroids, const std::vector<Eigen::AlignedBox3d>& boxes, int b, int e) {
    Node node;
    Eigen::AlignedBox3d box, cbox;
    for (int i = b; i < e; ++i) {
      box.extend(boxes[static_cast<std::size_t>(idx[i])]);
      cbox.extend(centroids[static_cast<std::size_t>(idx[i])]);
    }
    node.lo = box.min().cast<float>() - Eigen::Vector3f::Constant(1e-6f);
    node.hi = box.max().cast<float>() + Eigen::Vector3f::Constant(1e-6f);
    const int id = static_cast<int>(nodes.size());
    nodes.push_back(node);
    if (e - b <= 4) {
      nodes[id].begin = b;
      nodes[id].end = e;
      return id;
    }
    int axis;
    cbox.diagonal().maxCoeff(&axis);
    const int mid = (b + e) / 2;
    std::nth_element(idx.begin() + b, idx.begin() + mid, idx.begin() + e,
                     [&](int x, int y) { return centroids[static_cast<std::size_t>(x)][axis] < centroids[static_cast<std::size_t>(y)][axis]; });
    const int l = build(idx, centroids, boxes, b, mid);
    const int r = build(idx, centroids, boxes, mid, e);
    nodes[id].left = l;
    nodes[id].right = r;
    return id;
  }

  static bool slab(const Node& n, const Eigen::Vector3f& o, const Eigen::Vector3f& inv, float tmax, float& tnear) {
    float t0 = 0, t1 = tmax;
    for (int k = 0; k < 3; ++k) {
      float a = (n.lo[k] - o[k]) * inv[k], b = (n.hi[k] - o[k]) * inv[k];
      if (a > b) std::swap(a, b);
      t0 = std::max(t0, a);
      t1 = std::min(t1, b);
      if (t0 > t1) return false;
    }
    tnear = t0;
    return true;
  }
};

MeshRaycaster::MeshRaycaster(const TriangleMesh& mesh) : impl_(std::make_unique<Impl>()) {
  const std::size_t n = mesh.triangles.size();
  std::vector<int> idx(n);
  std::iota(idx.begin(), idx.end(), 0);
  std::vector<Vec3> centroids(n);
  std::vector<Eigen::AlignedBox3d> boxes(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& t = mesh.triangles[i];
    const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    centroids[i] = (a + b + c) / 3.0;
    boxes[i].extend(a);
    boxes[i].extend(b);
    boxes[i].extend(c);
  }
  if (n > 0) impl_->build(idx, centroids, boxes, 0, static_cast<int>(n));
  impl_->tris.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& t = mesh.triangles[static_cast<std::size_t>(idx[i])];
    const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    impl_->tris[i] = {a, b - a, c - a};
  }
}

MeshRaycaster::~MeshRaycaster() = default;
MeshRaycaster::MeshRaycaster(MeshRaycaster&&) noexcept = default;
MeshRaycaster& MeshRaycaster::operator=(MeshRaycaster&&) noexcept = default;
std::size_t MeshRaycaster::triangleCount() const { return impl_->tris.size(); }

double MeshRaycaster::cast(const Vec3& origin, const Vec3& dir, double t_max) const {
  const auto& nodes = impl_->nodes;
  if (nodes.empty()) return -1;
  const Eigen::Vector3f o = origin.cast<float>();
  Eigen::Vector3f inv;
  for (int k = 0; k < 3; ++k) inv[k] = 1.0f / (std::abs(dir[k]) > 1e-12 ? static_cast<float>(dir[k]) : 1e-12f);
  double best = t_max;
  bool hit = false;
  int stack[128];
  int sp = 0;
  stack[sp++] = 0;
  while (sp > 0) {
    const auto& n = nodes[static_cast<std::size_t>(stack[--sp])];
    float tn;
    if (!Impl::slab(n, o, inv, static_cast<float>(best) * 1.0001f + 1e-6f, tn)) continue;
    if (n.left < 0) {
      for (int i = n.begin; i < n.end; ++i) {
        const auto& t = impl_->tris[static_cast<std::size_t>(i)];
        const Vec3 pv = dir.cross(t.e2);
        const double det = t.e1.dot(pv);
        if (std::abs(det) < 1e-18) continue;
        const double id = 1.0 / det;
        const Vec3 tv = origin - t.v0;
        const double u = tv.dot(pv) * id;
        if (u < 0 || u > 1) continue;
        const Vec3 qv = tv.cross(t.e1);
        const double v = dir.dot(qv) * id;
        if (v < 0 || u + v > 1) continue;
        const double tt = t.e2.dot(qv) * id;
        if (tt > 1e-9 && tt < best) {
          best = tt;
          hit = true;
        }
      }
    } else {
      // Visit the nearer child first (pushed last).
      float tl = 0, tr = 0;
      const bool hl = Impl::slab(nodes[static_cast<std::size_t>(n.left)], o, inv, static_cast<float>(best) * 1.0001f + 1e-6f, tl);
      const bool hr = Impl::slab(nodes[static_cast<std::size_t>(n.right)], o, inv, static_cast<float>(best) * 1.0001f + 1e-6f, tr);
      if (sp + 2 > 128) throw InternalError("MeshRaycaster: BVH deeper than the traversal stack");
      if (hl && hr) {
        if (tl < tr) {
          stack[sp++] = n.right;
          stack[sp++] = n.left;
        } else {
          stack[sp++] = n.left;
          stack[sp++] = n.right;
        }
      } else if (hl) {
        stack[sp++] = n.left;
      } else if (hr) {
        stack[sp++] = n.right;
      }
    }
  }
  return hit ? best : -1.0;
}

}  // namespace poegrasp
