#include "poegrasp/features/spatial_index.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace poegrasp {

RadiusIndex::RadiusIndex(const std::vector<Vec3>& points, double cell) : points_(&points), cell_(cell), inv_cell_(1.0 / cell) {
  std::vector<int> all(points.size());
  std::iota(all.begin(), all.end(), 0);
  build(all);
}

RadiusIndex::RadiusIndex(const std::vector<Vec3>& points, const std::vector<int>& subset, double cell)
    : points_(&points), cell_(cell), inv_cell_(1.0 / cell) {
  build(subset);
}

void RadiusIndex::build(const std::vector<int>& subset) {
  std::vector<std::pair<std::int64_t, int>> keyed;
  keyed.reserve(subset.size());
  for (int i : subset) {
    const Vec3& p = (*points_)[static_cast<std::size_t>(i)];
    keyed.emplace_back(key(static_cast<std::int64_t>(std::floor(p.x() * inv_cell_)),
                           static_cast<std::int64_t>(std::floor(p.y() * inv_cell_)),
                           static_cast<std::int64_t>(std::floor(p.z() * inv_cell_))),
                       i);
  }
  std::sort(keyed.begin(), keyed.end());
  order_.resize(keyed.size());
  sorted_.resize(keyed.size());
  cells_.reserve(keyed.size() / 4 + 1);
  for (std::size_t i = 0; i < keyed.size();) {
    std::size_t j = i;
    while (j < keyed.size() && keyed[j].first == keyed[i].first) {
      order_[j] = keyed[j].second;
      sorted_[j] = (*points_)[static_cast<std::size_t>(keyed[j].second)];
      ++j;
    }
    cells_[keyed[i].first] = {static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j)};
    i = j;
  }
}

namespace {
/// Squared distance from q to the cell [i, i + 1) * cell along each axis.
inline double cellDistance2(const Vec3& q, std::int64_t x, std::int64_t y, std::int64_t z, double cell) {
  double d2 = 0;
  const std::int64_t c[3] = {x, y, z};
  for (int k = 0; k < 3; ++k) {
    const double lo = static_cast<double>(c[k]) * cell, hi = lo + cell;
    const double d = q[k] < lo ? lo - q[k] : (q[k] > hi ? q[k] - hi : 0.0);
    d2 += d * d;
  }
  return d2;
}
}  // namespace

template <class Visit>
static inline void visitCells(const Vec3& q, double radius, double cell, double inv_cell, Visit&& visit) {
  const double r2 = radius * radius;
  const auto lo = [&](double v) { return static_cast<std::int64_t>(std::floor((v - radius) * inv_cell)); };
  const auto hi = [&](double v) { return static_cast<std::int64_t>(std::floor((v + radius) * inv_cell)); };
  for (std::int64_t z = lo(q.z()); z <= hi(q.z()); ++z)
    for (std::int64_t y = lo(q.y()); y <= hi(q.y()); ++y)
      for (std::int64_t x = lo(q.x()); x <= hi(q.x()); ++x)
        if (cellDistance2(q, x, y, z, cell) <= r2) visit(x, y, z);
}

void RadiusIndex::radiusSearch(const Vec3& q, double radius, std::vector<int>& out) const {
  out.clear();
  if (!points_ || order_.empty()) return;
  const double r2 = radius * radius;
  visitCells(q, radius, cell_, inv_cell_, [&](std::int64_t x, std::int64_t y, std::int64_t z) {
    const auto it = cells_.find(key(x, y, z));
    if (it == cells_.end()) return;
    for (std::uint32_t k = it->second.first; k < it->second.second; ++k)
      if ((sorted_[k] - q).squaredNorm() <= r2) out.push_back(order_[k]);
  });
}

int RadiusIndex::nearestWithin(const Vec3& q, double radius) const {
  if (!points_ || order_.empty()) return -1;
  double best = radius * radius;
  int arg = -1;
  visitCells(q, radius, cell_, inv_cell_, [&](std::int64_t x, std::int64_t y, std::int64_t z) {
    const auto it = cells_.find(key(x, y, z));
    if (it == cells_.end()) return;
    for (std::uint32_t k = it->second.first; k < it->second.second; ++k) {
      const double d = (sorted_[k] - q).squaredNorm();
      if (d <= best) {
        best = d;
        arg = order_[k];
      }
    }
  });
  return arg;
}

}  // namespace poegrasp
