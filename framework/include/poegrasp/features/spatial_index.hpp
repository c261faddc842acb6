// A uniform grid over points for radius neighbourhoods. Points are copied in cell order (a query
// scans contiguous memory) and cells farther than the radius from the query are skipped, so a
// cell of about half the radius is a good choice. Built once, queried from many threads.
#pragma once
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "poegrasp/math/pose.hpp"

namespace poegrasp {

class RadiusIndex {
 public:
  RadiusIndex() = default;
  /// Indexes `points` (kept by reference: they must outlive the index) with cells of `cell` m.
  RadiusIndex(const std::vector<Vec3>& points, double cell);
  /// Indexes only the points listed in `subset`; queries return indices into `points`.
  RadiusIndex(const std::vector<Vec3>& points, const std::vector<int>& subset, double cell);

  /// Fills `out` (cleared first) with the indices of the points within `radius` of `q` (any radius).
  void radiusSearch(const Vec3& q, double radius, std::vector<int>& out) const;
  /// The index of the nearest point within `radius`, or -1.
  int nearestWithin(const Vec3& q, double radius) const;
  std::size_t size() const { return order_.size(); }

 private:
  std::int64_t key(std::int64_t x, std::int64_t y, std::int64_t z) const {
    return (x & 0x1FFFFF) | ((y & 0x1FFFFF) << 21) | ((z & 0x1FFFFF) << 42);
  }
  void build(const std::vector<int>& subset);
  const std::vector<Vec3>* points_ = nullptr;
  double cell_ = 1.0, inv_cell_ = 1.0;
  std::vector<int> order_;      // point indices sorted by cell
  std::vector<Vec3> sorted_;    // the points in that order
  std::unordered_map<std::int64_t, std::pair<std::uint32_t, std::uint32_t>> cells_;  // key -> [begin, end)
};

}  // namespace poegrasp
