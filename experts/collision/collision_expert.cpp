#include "collision_expert.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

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

class Grid {
 public:
  Grid(const std::vector<SurfaceFeature>& f, double cell) : f_(f), inv_(1.0 / cell) {
    for (std::size_t i = 0; i < f.size(); ++i) cells_[key(f[i].p)].push_back(static_cast<std::uint32_t>(i));
  }
  // Nearest feature within r of x; -1 if none.
  long nearest(const Vec3& x, double r) const {
    const long cx = cell(x.x()), cy = cell(x.y()), cz = cell(x.z());
    const long reach = static_cast<long>(std::ceil(r * inv_));
    double best = r * r;
    long arg = -1;
    for (long i = cx - reach; i <= cx + reach; ++i)
      for (long j = cy - reach; j <= cy + reach; ++j)
        for (long k = cz - reach; k <= cz + reach; ++k) {
          auto it = cells_.find(pack(i, j, k));
          if (it == cells_.end()) continue;
          for (std::uint32_t id : it->second) {
            const double d2 = (f_[id].p - x).squaredNorm();
            if (d2 < best || (d2 == best && static_cast<long>(id) < arg)) {
              best = d2;
              arg = id;
            }
          }
        }
    return arg;
  }

 private:
  long cell(double v) const { return static_cast<long>(std::floor(v * inv_)); }
  static std::uint64_t pack(long i, long j, long k) {
    return (static_cast<std::uint64_t>(i & 0x1FFFFF) << 42) | (static_cast<std::uint64_t>(j & 0x1FFFFF) << 21) |
           static_cast<std::uint64_t>(k & 0x1FFFFF);
  }
  std::uint64_t key(const Vec3& p) const { return pack(cell(p.x()), cell(p.y()), cell(p.z())); }
  const std::vector<SurfaceFeature>& f_;
  double inv_;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> cells_;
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
