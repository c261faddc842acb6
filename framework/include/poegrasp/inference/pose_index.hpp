// A static k-d tree over weighted pose kernels in a 7-D embedding where the kernel's log value is
// minus half a squared Euclidean distance:
//   |dp|^2 / (2 sigma_p^2) + kappa (1 - q.q') = |(dp / (sigma_p sqrt 2), sqrt(kappa/2) dq)|^2
// (for unit q, q' in the same hemisphere, |q - q'|^2 = 2 - 2 q.q'). Each kernel is stored with
// both signs of its quaternion, so a radius search finds every kernel whose value is above the
// cut-off, whatever the query's sign. This indexes orientation as well as position (issue 7).
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "poegrasp/math/pose.hpp"

namespace poegrasp {

class PoseIndex {
 public:
  PoseIndex() = default;
  /// sigma_p in m, kappa the vMF concentration; poses are the kernel centres.
  PoseIndex(const std::vector<Pose>& poses, double sigma_p, double kappa);

  /// Calls visit(kernel_index, squared_embedded_distance) for every kernel within
  /// `radius2` (squared, embedded units; the kernel's log value relative to its peak is -d2).
  /// Each kernel is reported once (the nearer of its two signs). Returns the number visited.
  template <class Visit>
  std::size_t radiusSearch(const Pose& query, double radius2, Visit&& visit) const;

  std::size_t size() const { return num_kernels_; }

 private:
  using Point = std::array<double, 7>;
  struct Node {
    std::array<double, 7> lo, hi;  // bounding box
    std::uint32_t begin, end;      // range in points_ (leaf) or children
    std::int32_t left = -1, right = -1;
  };
  Point embed(const Vec3& p, const Quat& q) const;
  int build(std::uint32_t begin, std::uint32_t end);

  double sp_ = 1.0, sq_ = 1.0;  // embedding scales
  std::size_t num_kernels_ = 0;
  std::vector<Point> points_;
  std::vector<std::uint32_t> ids_;  // kernel index of each point (two points per kernel)
  std::vector<Node> nodes_;
  static constexpr std::uint32_t kLeafSize = 8;
};

template <class Visit>
std::size_t PoseIndex::radiusSearch(const Pose& query, double radius2, Visit&& visit) const {
  if (nodes_.empty()) return 0;
  const Point x = embed(query.p, query.q);
  std::size_t visited = 0;
  // Explicit stack: no recursion and no allocation in the hot loop.
  std::int32_t stack[64];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& n = nodes_[static_cast<std::size_t>(stack[--top])];
    double d2 = 0.0;
    for (int k = 0; k < 7; ++k) {
      const double e = x[k] < n.lo[k] ? n.lo[k] - x[k] : (x[k] > n.hi[k] ? x[k] - n.hi[k] : 0.0);
      d2 += e * e;
    }
    if (d2 > radius2) continue;
    if (n.left < 0) {
      for (std::uint32_t i = n.begin; i < n.end; ++i) {
        const Point& p = points_[i];
        double s = 0.0;
        for (int k = 0; k < 7; ++k) {
          const double e = p[k] - x[k];
          s += e * e;
        }
        // The two signs of one kernel are at least 2 sqrt(kappa/2) sqrt(2) apart; with a cut-off
        // radius below that only one of them can be inside, so no kernel is reported twice.
        if (s <= radius2) {
          visit(ids_[i], s);
          ++visited;
        }
      }
    } else {
      stack[top++] = n.left;
      stack[top++] = n.right;
    }
  }
  return visited;
}

}  // namespace poegrasp
