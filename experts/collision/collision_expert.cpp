#include "collision_expert.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "poegrasp/core/error.hpp"

namespace poegrasp::experts {

void CollisionExpertOptions::validate() const {
  if (!(rate >= 0 && rate <= 1000)) throw InputError("collision expert 'rate': must be in [0, 1000] 1/m");
  if (!(search_radius > 0 && search_radius <= 0.1)) throw InputError("collision expert 'search_radius': must be in (0, 0.1] m");
  if (max_points < 100 || max_points > 10000000) throw InputError("collision expert 'max_points': must be in [100, 1e7]");
}

CollisionExpert::CollisionExpert(CollisionExpertOptions options) : options_(options) { options_.validate(); }

namespace {

// The test points of each link: vertices, edge midpoints and face centroids of its convex
// pieces, in the link frame, so that a penetrating face or edge is seen, not only corners.
std::vector<std::vector<Vec3>> linkTestPoints(const HandDescription& d) {
  std::vector<std::vector<Vec3>> out(static_cast<std::size_t>(d.numLinks()));
  for (int l = 0; l < d.numLinks(); ++l) {
    auto& pts = out[static_cast<std::size_t>(l)];
    for (const auto& piece : d.links[static_cast<std::size_t>(l)].collision) {
      for (const Vec3& v : piece.vertices) pts.push_back(v);
      for (const auto& t : piece.triangles) {
        const Vec3 &a = piece.vertices[static_cast<std::size_t>(t[0])], &b = piece.vertices[static_cast<std::size_t>(t[1])],
                   &c = piece.vertices[static_cast<std::size_t>(t[2])];
        pts.push_back((a + b + c) / 3.0);
        pts.push_back(0.5 * (a + b));
      }
    }
  }
  return out;
}

// Depth of x behind the tangent plane of feature f (> 0 inside).
inline double depthBehind(const SurfaceFeature& f, const Vec3& n, const Vec3& x) { return (f.p - x).dot(n); }

// A dense uniform grid (cell = search radius) in CSR form over the features' bounding box: a
// query scans the 3 x 3 x 3 cells around it clipped to the box, with no hashing. Ties on the
// distance go to the smaller index, exactly as the brute-force reference does.
class Grid {
 public:
  Grid(const std::vector<SurfaceFeature>& f, double cell) : inv_(1.0 / cell) {
    lo_ = Vec3::Constant(std::numeric_limits<double>::infinity());
    Vec3 hi = -lo_;
    for (const auto& x : f) {
      lo_ = lo_.cwiseMin(x.p);
      hi = hi.cwiseMax(x.p);
    }
    if (f.empty()) lo_ = hi = Vec3::Zero();
    for (int a = 0; a < 3; ++a) n_[a] = std::max<long>(1, static_cast<long>(std::floor((hi[a] - lo_[a]) * inv_)) + 1);
    const std::size_t cells = static_cast<std::size_t>(n_[0] * n_[1] * n_[2]);
    start_.assign(cells + 1, 0);
    std::vector<std::size_t> of(f.size());
    for (std::size_t i = 0; i < f.size(); ++i) {
      of[i] = index(clampCell(f[i].p, 0), clampCell(f[i].p, 1), clampCell(f[i].p, 2));
      ++start_[of[i] + 1];
    }
    for (std::size_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
    ids_.resize(f.size());
    pts_.resize(f.size());
    std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
    for (std::size_t i = 0; i < f.size(); ++i) {  // ascending ids within each cell
      const std::uint32_t at = fill[of[i]]++;
      ids_[at] = static_cast<std::uint32_t>(i);
      pts_[at] = f[i].p;
    }
  }
  // Nearest feature within r (r <= cell) of x; -1 if none.
  long nearest(const Vec3& x, double r) const {
    long c0[3], c1[3];
    for (int a = 0; a < 3; ++a) {
      const double cf = std::floor((x[a] - lo_[a]) * inv_);
      if (!(cf >= -2.0 && cf <= static_cast<double>(n_[a]) + 1.0)) return -1;  // far outside (or NaN)
      const long c = static_cast<long>(cf);
      c0[a] = std::max(0L, c - 1);
      c1[a] = std::min(n_[a] - 1, c + 1);
      if (c0[a] > c1[a]) return -1;  // more than one cell outside the box: nothing within r
    }
    double best = r * r;
    long arg = -1;
    for (long i = c0[0]; i <= c1[0]; ++i)
      for (long j = c0[1]; j <= c1[1]; ++j) {
        const std::size_t row = index(i, j, 0);
        const std::uint32_t b = start_[row + static_cast<std::size_t>(c0[2])], e = start_[row + static_cast<std::size_t>(c1[2]) + 1];
        for (std::uint32_t k = b; k < e; ++k) {
          const double d2 = (pts_[k] - x).squaredNorm();
          const long id = ids_[k];
          if (d2 < best || (d2 == best && id < arg)) {
            best = d2;
            arg = id;
          }
        }
      }
    return arg;
  }

 private:
  long clampCell(const Vec3& p, int a) const {
    return std::clamp(static_cast<long>(std::floor((p[a] - lo_[a]) * inv_)), 0L, n_[a] - 1);
  }
  std::size_t index(long i, long j, long k) const { return static_cast<std::size_t>((i * n_[1] + j) * n_[2] + k); }
  double inv_;
  Vec3 lo_;
  long n_[3] = {1, 1, 1};
  std::vector<std::uint32_t> start_, ids_;
  std::vector<Vec3> pts_;
};

class PreparedCollision : public PreparedExpert {
 public:
  PreparedCollision(const PlanningScene& scene, const CollisionExpertOptions& o) : scene_(scene), o_(o) {
    const auto& all = scene.features.features;
    const std::size_t step = std::max<std::size_t>(1, (all.size() + static_cast<std::size_t>(o.max_points) - 1) /
                                                          static_cast<std::size_t>(o.max_points));
    for (std::size_t i = 0; i < all.size(); i += step) features_.push_back(all[i]);
    for (const auto& f : features_) normals_.push_back(f.normal());
    grid_ = std::make_unique<Grid>(features_, o.search_radius);
    points_ = linkTestPoints(scene.hand->description());
    links_ = static_cast<std::size_t>(scene.hand->description().numLinks());
  }
  void evaluate(const ExpertBatch& b, double* out) const override { run(b, out, false); }
  void evaluateReference(const ExpertBatch& b, double* out) const override { run(b, out, true); }

 private:
  double depth(const Pose* poses, bool reference) const {
    double deepest = 0.0;
    for (std::size_t l = 0; l < links_; ++l)
      for (const Vec3& local : points_[l]) {
        const Vec3 x = poses[l].transform(local);
        long id = -1;
        if (reference) {
          double best = o_.search_radius * o_.search_radius;
          for (std::size_t i = 0; i < features_.size(); ++i) {
            const double d2 = (features_[i].p - x).squaredNorm();
            if (d2 < best || (d2 == best && static_cast<long>(i) < id)) {
              best = d2;
              id = static_cast<long>(i);
            }
          }
        } else {
          id = grid_->nearest(x, o_.search_radius);
        }
        if (id >= 0)
          deepest = std::max(deepest, depthBehind(features_[static_cast<std::size_t>(id)], normals_[static_cast<std::size_t>(id)], x));
      }
    return deepest;
  }
  void run(const ExpertBatch& b, double* out, bool reference) const {
    for (std::size_t k = 0; k < b.size; ++k) {
      const double d = depth(b.link_poses + k * links_, reference);
      out[k] = -std::expm1(o_.rate * d);  // log W = -(e^{rate d} - 1): 0 without penetration
    }
  }
  const PlanningScene& scene_;
  CollisionExpertOptions o_;
  std::vector<SurfaceFeature> features_;
  std::vector<Vec3> normals_;
  std::unique_ptr<Grid> grid_;
  std::vector<std::vector<Vec3>> points_;
  std::size_t links_ = 0;
};

}  // namespace

std::shared_ptr<const PreparedExpert> CollisionExpert::prepare(const PlanningScene& scene) const {
  if (scene.features.empty()) throw InputError("collision expert: the object cloud has no features");
  return std::make_shared<PreparedCollision>(scene, options_);
}

}  // namespace poegrasp::experts
