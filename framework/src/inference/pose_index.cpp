#include "poegrasp/inference/pose_index.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace poegrasp {

PoseIndex::PoseIndex(const std::vector<Pose>& poses, double sigma_p, double kappa)
    : sp_(1.0 / (sigma_p * std::sqrt(2.0))), sq_(std::sqrt(kappa / 2.0)), num_kernels_(poses.size()) {
  points_.reserve(2 * poses.size());
  ids_.reserve(2 * poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const Quat& q = poses[i].q;
    points_.push_back(embed(poses[i].p, q));
    points_.push_back(embed(poses[i].p, Quat(-q.w(), -q.x(), -q.y(), -q.z())));
    ids_.push_back(static_cast<std::uint32_t>(i));
    ids_.push_back(static_cast<std::uint32_t>(i));
  }
  if (!points_.empty()) {
    nodes_.reserve(4 * points_.size() / kLeafSize + 4);
    build(0, static_cast<std::uint32_t>(points_.size()));
  }
}

PoseIndex::Point PoseIndex::embed(const Vec3& p, const Quat& q) const {
  return {p.x() * sp_, p.y() * sp_, p.z() * sp_, q.w() * sq_, q.x() * sq_, q.y() * sq_, q.z() * sq_};
}

int PoseIndex::build(std::uint32_t begin, std::uint32_t end) {
  const int id = static_cast<int>(nodes_.size());
  nodes_.push_back(Node{});
  Node n;
  n.lo.fill(1e300);
  n.hi.fill(-1e300);
  for (std::uint32_t i = begin; i < end; ++i)
    for (int k = 0; k < 7; ++k) {
      n.lo[k] = std::min(n.lo[k], points_[i][k]);
      n.hi[k] = std::max(n.hi[k], points_[i][k]);
    }
  n.begin = begin;
  n.end = end;
  if (end - begin > kLeafSize) {
    int axis = 0;
    for (int k = 1; k < 7; ++k)
      if (n.hi[k] - n.lo[k] > n.hi[axis] - n.lo[axis]) axis = k;
    const std::uint32_t mid = begin + (end - begin) / 2;
    // Sort a permutation so that points_ and ids_ move together.
    std::vector<std::uint32_t> perm(end - begin);
    std::iota(perm.begin(), perm.end(), begin);
    std::nth_element(perm.begin(), perm.begin() + (mid - begin), perm.end(),
                     [&](std::uint32_t a, std::uint32_t b) { return points_[a][axis] < points_[b][axis]; });
    std::vector<Point> pts(perm.size());
    std::vector<std::uint32_t> ids(perm.size());
    for (std::size_t i = 0; i < perm.size(); ++i) {
      pts[i] = points_[perm[i]];
      ids[i] = ids_[perm[i]];
    }
    std::copy(pts.begin(), pts.end(), points_.begin() + begin);
    std::copy(ids.begin(), ids.end(), ids_.begin() + begin);
    n.left = build(begin, mid);
    n.right = build(mid, end);
  }
  nodes_[static_cast<std::size_t>(id)] = n;
  return id;
}

}  // namespace poegrasp
