#include "collision_expert.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "poegrasp/core/error.hpp"
#include "poegrasp/core/parallel.hpp"
#include "poegrasp/core/simd.hpp"
#include "poegrasp/inference/approach.hpp"

namespace poegrasp::experts {

void CollisionExpertOptions::validate() const {
  if (!(rate >= 0 && rate <= 1000)) throw InputError("collision expert 'rate': must be in [0, 1000] 1/m");
  if (!(search_radius > 0 && search_radius <= 0.1)) throw InputError("collision expert 'search_radius': must be in (0, 0.1] m");
  if (max_points < 100 || max_points > 10000000) throw InputError("collision expert 'max_points': must be in [100, 1e7]");
  if (approach_weights.size() != approach_points.size() || approach_inflation.size() != approach_points.size())
    throw InputError("collision expert 'approach_points', 'approach_weights', 'approach_inflation': need the same length (got " +
                     std::to_string(approach_points.size()) + ", " + std::to_string(approach_weights.size()) + ", " +
                     std::to_string(approach_inflation.size()) + ")");
  if (!(pregrasp_limit >= 0 && pregrasp_limit <= 0.05)) throw InputError("collision expert 'pregrasp_limit': must be in [0, 0.05] m (0: off)");
  for (std::size_t i = 0; i < approach_points.size(); ++i) {
    if (!(approach_points[i] > 0 && approach_points[i] <= 1))
      throw InputError("collision expert 'approach_points': each must be in (0, 1] (0 is the grasp itself, always checked)");
    if (!(approach_weights[i] >= 0 && approach_weights[i] <= 100)) throw InputError("collision expert 'approach_weights': each must be in [0, 100]");
    if (!(approach_inflation[i] >= 0 && approach_inflation[i] <= 0.05))
      throw InputError("collision expert 'approach_inflation': each must be in [0, 0.05] m");
  }
}

CollisionExpert::CollisionExpert(CollisionExpertOptions options) : options_(options) { options_.validate(); }

namespace {

inline double square(double x) { return x * x; }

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

// Nearest-feature lists on a fine grid (exact, CSR form). A point x has as nearest feature
// (within the search radius r) one of the features its cell lists: for a cell of centre c and
// half-diagonal e whose nearest feature is at distance d0 from c, the nearest feature f* of any x
// in the cell satisfies |f* - x| <= |f0 - x| <= d0 + e, hence |f* - c| <= d0 + 2e; and a feature
// within r of x is within r + e of c. So the list {f : |f - c| <= min(d0 + 2e, r + e)} holds every
// possible answer, and scanning it with the reference's rule (strictly nearer wins, ties to the
// smaller id, nothing at r or beyond) gives the reference's answer. Cells of
// r / 5 keep the lists short (a few tens of features on a scanned surface); points outside the
// grid (the features' box grown by r) have no feature within r. Each list is sorted by distance
// from its cell's centre (nearest() stops early), and a cell that no check can find deep enough
// to count (bound() + max_inflation < 0) keeps none: it is never searched.
class NearestGrid {
 public:
  NearestGrid(const std::vector<SurfaceFeature>& f, const std::vector<Vec3>& normals, double r, double max_inflation,
              int threads)
      : r_(r) {
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (const auto& x : f) {
      lo = lo.cwiseMin(x.p);
      hi = hi.cwiseMax(x.p);
    }
    if (f.empty()) lo = hi = Vec3::Zero();
    lo_ = lo - Vec3::Constant(r);
    const Vec3 extent = (hi - lo) + Vec3::Constant(2.0 * r);
    // At most ~2 million cells: an object larger than the table top gets coarser cells.
    double cell = r / 5.0;
    cell = std::max(cell, std::cbrt(extent.prod() / 2.0e6));
    inv_ = 1.0 / cell;
    for (int a = 0; a < 3; ++a) n_[a] = std::max<long>(1, static_cast<long>(std::ceil(extent[a] * inv_)));
    const double e = 0.5 * std::sqrt(3.0) * cell;
    // Coarse bins of side (r + e) / 3: the features within r + e of a cell centre lie in the bins
    // within 3 of its own, of which only those whose box comes within r + e are scanned.
    const double big = r + e, bin_side = big / 3.0, inv_bin = 1.0 / bin_side, big2 = big * big * (1.0 + 1e-12);
    long m[3];
    for (int a = 0; a < 3; ++a) m[a] = std::max<long>(1, static_cast<long>(std::ceil(extent[a] * inv_bin)));
    auto bin = [&](const Vec3& p, int a) {
      return std::clamp(static_cast<long>(std::floor((p[a] - lo_[a]) * inv_bin)), 0L, m[a] - 1);
    };
    std::vector<std::uint32_t> bstart(static_cast<std::size_t>(m[0] * m[1] * m[2]) + 1, 0), bids(f.size());
    std::vector<std::size_t> of(f.size());
    for (std::size_t i = 0; i < f.size(); ++i) {
      of[i] = static_cast<std::size_t>((bin(f[i].p, 0) * m[1] + bin(f[i].p, 1)) * m[2] + bin(f[i].p, 2));
      ++bstart[of[i] + 1];
    }
    for (std::size_t c = 0; c + 1 < bstart.size(); ++c) bstart[c + 1] += bstart[c];
    {
      std::vector<std::uint32_t> fill(bstart.begin(), bstart.end() - 1);
      for (std::size_t i = 0; i < f.size(); ++i) bids[fill[of[i]]++] = static_cast<std::uint32_t>(i);
    }
    // The positions by id: a few hundred kB that stay in cache (nearest() reads them too, where
    // a copy per list entry would be tens of MB written once per plan).
    pos_.resize(f.size());
    for (std::size_t i = 0; i < f.size(); ++i) pos_[i] = f[i].p;
    // The squared distance from coordinate v to bin b's interval along axis a (0 inside); a bin
    // clamped at the grid's edge holds features up to the edge only, so its interval is exact.
    auto gap2 = [&](double v, long b, int a) {
      const double b0 = lo_[a] + bin_side * static_cast<double>(b), b1 = b0 + bin_side;
      const double g = v < b0 ? b0 - v : v > b1 ? v - b1 : 0.0;
      return g * g;
    };
    // Calls visit(id, d2) for every feature of the bins within 3 of c's own (Chebyshev) whose
    // box comes within r + e of c: every feature within r + e, and a few more.
    auto scan = [&](const Vec3& c, auto&& visit) {
      constexpr long ring = 3;
      const double limit2 = big2;
      const long bi = bin(c, 0), bj = bin(c, 1), bk = bin(c, 2);
      for (long x = std::max(0L, bi - ring); x <= std::min(m[0] - 1, bi + ring); ++x) {
        const double gx = gap2(c.x(), x, 0);
        if (gx > limit2) continue;
        for (long y = std::max(0L, bj - ring); y <= std::min(m[1] - 1, bj + ring); ++y) {
          const double gxy = gx + gap2(c.y(), y, 1);
          if (gxy > limit2) continue;
          for (long z = std::max(0L, bk - ring); z <= std::min(m[2] - 1, bk + ring); ++z) {
            if (gxy + gap2(c.z(), z, 2) > limit2) continue;
            const std::size_t b = static_cast<std::size_t>((x * m[1] + y) * m[2] + z);
            for (std::uint32_t t = bstart[b]; t < bstart[b + 1]; ++t) visit(bids[t], (pos_[bids[t]] - c).squaredNorm());
          }
        }
      }
    };
    const std::size_t cells = static_cast<std::size_t>(n_[0] * n_[1] * n_[2]);
    start_.assign(cells + 1, 0);
    bound_.resize(cells);
    centres_.resize(cells);
    // Slabs of constant i on up to `threads` threads: each writes its own cells' counts, bounds
    // and centres, and its lists to its own vectors, joined in order below (the same grid for
    // any number of threads).
    const std::size_t slabs = static_cast<std::size_t>(n_[0]);
    std::vector<std::vector<std::uint32_t>> slab_ids(slabs);
    std::vector<std::vector<float>> slab_dc(slabs);
    parallelBlocks(static_cast<std::size_t>(std::max(1, threads)), slabs, 1, [&](std::size_t first, std::size_t last) {
      std::vector<std::pair<double, std::uint32_t>> near;
      for (long i = static_cast<long>(first); i < static_cast<long>(last); ++i) {
        std::vector<std::uint32_t>& ids = slab_ids[static_cast<std::size_t>(i)];
        std::vector<float>& dcs = slab_dc[static_cast<std::size_t>(i)];
        for (long j = 0; j < n_[1]; ++j)
          for (long k = 0; k < n_[2]; ++k) {
            const Vec3 c = lo_ + cell * Vec3(i + 0.5, j + 0.5, k + 0.5);
            near.clear();
            // The features within r + e (squared distances with a margin over the rounding of
            // big^2; the roots then decide exactly, as |f - c| <= big did), and d0 among them.
            scan(c, [&](std::uint32_t id, double d2) {
              if (d2 <= big2) near.emplace_back(d2, id);
            });
            double d0 = std::numeric_limits<double>::infinity();
            for (auto& [d, id] : near) d = std::sqrt(d), d0 = d <= big ? std::min(d0, d) : d0;
            const double keep = std::min(d0 + 2.0 * e, big);
            // The largest depth behind any listed feature's tangent plane over the cell; -inf for
            // an empty list. The depth (f - x).n is linear in x, so over the cell [x0, x0 + cell]^3
            // it peaks at the corner that is lowest along n: (f - x0).n + cell sum_a max(0, -n_a).
            // A bound only rules points out with a margin (1e-9 m) far above its rounding.
            const Vec3 x0 = lo_ + cell * Vec3(i, j, k);
            double bound = -std::numeric_limits<double>::infinity();
            std::size_t listed = 0;
            for (const auto& [d, id] : near)
              if (d <= keep) {
                const Vec3& n = normals[id];
                const double rise = cell * (std::max(0.0, -n.x()) + std::max(0.0, -n.y()) + std::max(0.0, -n.z()));
                bound = std::max(bound, depthBehind(f[id], n, x0) + rise);
                near[listed++] = {d, id};
              }
            // A cell that no check can find deep enough to count (its bound below minus the
            // largest inflation) is never searched (depth()): it keeps no list, which leaves out
            // most cells around the object and most of the memory.
            if (bound + max_inflation < -1e-9) listed = 0;
            // Nearest to the cell's centre first (ties by id), so that a search can stop once the
            // rest are provably farther than the best found (nearest()).
            std::sort(near.begin(), near.begin() + static_cast<std::ptrdiff_t>(listed));
            for (std::size_t t = 0; t < listed; ++t) {
              ids.push_back(near[t].second);
              // As a float no greater than the distance (a lower bound is all nearest() needs).
              float lower = static_cast<float>(near[t].first);
              if (static_cast<double>(lower) > near[t].first) lower = std::nextafter(lower, -std::numeric_limits<float>::infinity());
              dcs.push_back(lower);
            }
            const std::size_t cell_index = index(i, j, k);
            start_[cell_index + 1] = static_cast<std::uint32_t>(listed);
            bound_[cell_index] = bound;
            centres_[cell_index] = c;
          }
      }
    });
    for (std::size_t c = 0; c < cells; ++c) start_[c + 1] += start_[c];
    ids_.reserve(start_[cells]);
    dc_.reserve(start_[cells]);
    for (std::size_t i = 0; i < slab_ids.size(); ++i) {
      ids_.insert(ids_.end(), slab_ids[i].begin(), slab_ids[i].end());
      dc_.insert(dc_.end(), slab_dc[i].begin(), slab_dc[i].end());
    }
  }
  // The cell of x (index()), or -1 outside the grid (or NaN).
  long cellOf(const Vec3& x) const {
    long c[3];
    for (int a = 0; a < 3; ++a) {
      const double cf = std::floor((x[a] - lo_[a]) * inv_);
      if (!(cf >= 0.0 && cf < static_cast<double>(n_[a]))) return -1;  // outside the grid (or NaN)
      c[a] = static_cast<long>(cf);
    }
    return static_cast<long>(index(c[0], c[1], c[2]));
  }
  // The largest depth any point of the cell can have behind the tangent plane of its nearest
  // feature (the depth is linear in x, so the cell's 8 corners bound it, over every listed feature).
  double bound(long cell) const { return bound_[static_cast<std::size_t>(cell)]; }
  // Nearest feature strictly within r of x in x's cell (ties to the smaller id); -1 if none. The
  // list is sorted by distance from the cell's centre c, and |f - x| >= |f - c| - |x - c|, so
  // once that exceeds the best distance found (with a margin over rounding), no later feature
  // can be nearer or tie.
  long nearest(long cell, const Vec3& x) const {
    const std::size_t k = static_cast<std::size_t>(cell);
    const double ex = (x - centres_[k]).norm() + 1e-12;
    double best = r_ * r_, reach = r_ + ex;
    long arg = -1;
    for (std::uint32_t t = start_[k]; t < start_[k + 1]; ++t) {
      if (static_cast<double>(dc_[t]) > reach) break;
      const double d2 = (pos_[ids_[t]] - x).squaredNorm();
      if (d2 < best || (d2 == best && arg >= 0 && static_cast<long>(ids_[t]) < arg)) {
        best = d2;
        arg = ids_[t];
        reach = std::sqrt(best) * (1.0 + 1e-12) + ex;
      }
    }
    return arg;
  }

 private:
  std::size_t index(long i, long j, long k) const { return static_cast<std::size_t>((i * n_[1] + j) * n_[2] + k); }
  double r_, inv_;
  Vec3 lo_;
  long n_[3] = {1, 1, 1};
  std::vector<std::uint32_t> start_, ids_;
  std::vector<Vec3> pos_;     // per feature id: its position
  std::vector<float> dc_;     // per list entry: a lower bound of its feature's distance from the cell's centre
  std::vector<Vec3> centres_;  // per cell: its centre
  std::vector<double> bound_;  // per cell (index()): the largest depth any point of it can have
};

// The cloud's points in uniform cells (CSR), for the points-inside-a-link test: the cells that
// overlap a link piece's bounding sphere hold every point that can be inside it.
class PointGrid {
 public:
  PointGrid(const std::vector<SurfaceFeature>& f, double cell) : inv_(1.0 / cell) {
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (const auto& x : f) {
      lo = lo.cwiseMin(x.p);
      hi = hi.cwiseMax(x.p);
    }
    if (f.empty()) lo = hi = Vec3::Zero();
    lo_ = lo;
    hi_ = hi;
    for (int a = 0; a < 3; ++a) n_[a] = std::max<long>(1, static_cast<long>(std::floor((hi[a] - lo[a]) * inv_)) + 1);
    start_.assign(static_cast<std::size_t>(n_[0] * n_[1] * n_[2]) + 1, 0);
    std::vector<std::size_t> of(f.size());
    for (std::size_t i = 0; i < f.size(); ++i) {
      of[i] = index(cellOf(f[i].p, 0), cellOf(f[i].p, 1), cellOf(f[i].p, 2));
      ++start_[of[i] + 1];
    }
    for (std::size_t c = 0; c + 1 < start_.size(); ++c) start_[c + 1] += start_[c];
    std::vector<std::uint32_t> fill(start_.begin(), start_.end() - 1);
    pts_.resize(f.size());
    for (std::size_t i = 0; i < f.size(); ++i) pts_[fill[of[i]]++] = f[i].p;  // ascending ids per cell
    for (int a = 0; a < 3; ++a) {
      soa_[a].resize(pts_.size());
      for (std::size_t i = 0; i < pts_.size(); ++i) soa_[a][i] = pts_[i][a];
    }
    cell_ = cell;
  }
  /// Calls visit(lo, begin, end) for every non-empty cell overlapping the ball's bounding cube:
  /// lo its lower corner (its side is cell()), [begin, end) its points in x(), y(), z().
  template <class F>
  void forEachCellNear(const Vec3& centre, double radius, F&& visit) const {
    long a0[3], a1[3];
    for (int a = 0; a < 3; ++a) {
      if (!(centre[a] + radius >= lo_[a] && centre[a] - radius <= hi_[a])) return;  // also NaN
      a0[a] = cellOf(centre - Vec3::Constant(radius), a);
      a1[a] = cellOf(centre + Vec3::Constant(radius), a);
    }
    for (long i = a0[0]; i <= a1[0]; ++i)
      for (long j = a0[1]; j <= a1[1]; ++j)
        for (long k = a0[2]; k <= a1[2]; ++k) {
          const std::size_t c = index(i, j, k);
          if (start_[c] == start_[c + 1]) continue;
          visit(Vec3(lo_[0] + static_cast<double>(i) * cell_, lo_[1] + static_cast<double>(j) * cell_,
                     lo_[2] + static_cast<double>(k) * cell_),
                start_[c], start_[c + 1]);
        }
  }
  double cell() const { return cell_; }
  const double* x() const { return soa_[0].data(); }
  const double* y() const { return soa_[1].data(); }
  const double* z() const { return soa_[2].data(); }
  /// Calls visit(p) for every point in the cells overlapping the ball (centre, radius).
  template <class F>
  void forEachNear(const Vec3& centre, double radius, F&& visit) const {
    forEachCellNear(centre, radius, [&](const Vec3&, std::uint32_t b, std::uint32_t e) {
      for (std::uint32_t t = b; t < e; ++t) visit(pts_[t]);
    });
  }

 private:
  long cellOf(const Vec3& p, int a) const {
    return std::clamp(static_cast<long>(std::floor((p[a] - lo_[a]) * inv_)), 0L, n_[a] - 1);
  }
  std::size_t index(long i, long j, long k) const { return static_cast<std::size_t>((i * n_[1] + j) * n_[2] + k); }
  double inv_;
  Vec3 lo_, hi_;
  long n_[3] = {1, 1, 1};
  std::vector<std::uint32_t> start_;
  std::vector<Vec3> pts_;
  std::vector<double> soa_[3];  // pts_ as three arrays (the point_sum kernel's)
  double cell_ = 0.0;
};

// point_sum's kernel: for n points (x, y, z arrays), d[i] = max(d[i], inflation - max_f (n_f.p_i +
// d_f)) over one piece's planes (world frame): the depth inside that piece inflated by
// `inflation` where positive. Plain loops over the points, which the compiler vectorises (and
// clones for AVX2 / AVX-512, with the same values: no contraction, no reassociation).
POEGRASP_HOT_CLONES void depthInPiece(const double* __restrict x, const double* __restrict y, const double* __restrict z,
                                      std::size_t n, const Eigen::Vector4d* planes, std::size_t np, double inflation,
                                      double* __restrict m, double* __restrict d) {
  for (std::size_t i = 0; i < n; ++i) m[i] = -INFINITY;
  for (std::size_t f = 0; f < np; ++f) {
    const double a = planes[f][0], b = planes[f][1], c = planes[f][2], e = planes[f][3];
    for (std::size_t i = 0; i < n; ++i) {
      const double v = a * x[i] + b * y[i] + c * z[i] + e;
      m[i] = m[i] < v ? v : m[i];
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    const double v = inflation - m[i];
    d[i] = d[i] < v ? v : d[i];
  }
}

/// A link's convex piece for the inside test: its planes (link frame) and bounding sphere.
struct PieceBound {
  const ConvexPolytope* piece;
  Vec3 centre;
  double radius;
};

class PreparedCollision : public PreparedExpert {
 public:
  PreparedCollision(const PlanningScene& scene, const CollisionExpertOptions& o) : scene_(scene), o_(o) {
    const auto& all = scene.features.features;
    const std::size_t step = std::max<std::size_t>(1, (all.size() + static_cast<std::size_t>(o.max_points) - 1) /
                                                          static_cast<std::size_t>(o.max_points));
    for (std::size_t i = 0; i < all.size(); i += step) features_.push_back(all[i]);
    for (const auto& f : features_) normals_.push_back(f.normal());
    const double max_inflation = std::accumulate(o.approach_inflation.begin(), o.approach_inflation.end(), 0.0,
                                                 [](double x, double y) { return std::max(x, y); });
    grid_ = std::make_unique<NearestGrid>(features_, normals_, o.search_radius, max_inflation, scene.threads);
    points_ = linkTestPoints(scene.hand->description());
    // The approach checks use the pieces' vertices only: the inflation they apply covers the
    // faces between them, and the path is checked four times per candidate.
    const HandDescription& hd = scene.hand->description();
    vertices_.resize(static_cast<std::size_t>(hd.numLinks()));
    for (int l = 0; l < hd.numLinks(); ++l)
      for (const auto& piece : hd.links[static_cast<std::size_t>(l)].collision)
        for (const Vec3& v : piece.vertices) vertices_[static_cast<std::size_t>(l)].push_back(v);
    links_ = static_cast<std::size_t>(scene.hand->description().numLinks());
    const bool sum = o.penetration == CollisionExpertOptions::Penetration::PointSum;
    if (o.points_in_links || sum) {
      point_grid_ = std::make_unique<PointGrid>(features_, 0.015);
      pieces_.resize(links_);
      link_balls_.assign(links_, {Vec3::Zero(), -1.0});
      for (std::size_t l = 0; l < links_; ++l) {
        Eigen::AlignedBox3d box;
        for (const auto& piece : hd.links[l].collision) {
          Vec3 c = Vec3::Zero();
          for (const Vec3& v : piece.vertices) c += v, box.extend(v);
          c /= static_cast<double>(piece.vertices.size());
          double r = 0.0;
          for (const Vec3& v : piece.vertices) r = std::max(r, (v - c).norm());
          pieces_[l].push_back({&piece, c, r});
        }
        // One ball around all of a link's pieces: point_sum visits each cloud point near the
        // link once and takes its deepest over the pieces (a point can be inside two of them).
        if (box.isEmpty()) continue;
        const Vec3 c = box.center();
        double r = 0.0;
        for (const auto& piece : hd.links[l].collision)
          for (const Vec3& v : piece.vertices) r = std::max(r, (v - c).norm());
        link_balls_[l] = {c, r};
      }
    }
    // The approach checks' path points depend on the type only: computed once here, moved with
    // each candidate in run().
    for (const auto& type : scene.model->types) {
      std::vector<PathOffset> offsets;
      for (double f : o.approach_points) offsets.push_back(pathOffset(type, f));
      pregrasp_offsets_.push_back(pathOffset(type, 1.0));
      path_offsets_.push_back(std::move(offsets));
    }
  }
  void evaluate(const ExpertBatch& b, double* out) const override { run(b, out, false); }
  void evaluateReference(const ExpertBatch& b, double* out) const override { run(b, out, true); }
  // Stops once log W is below the floor: its terms only add up (point_sum also within a check).
  void evaluateAbove(const ExpertBatch& b, const double* floors, double* out) const override { run(b, out, false, floors); }

 private:
  // The deepest penetration (>= 0) of the links, inflated by `inflation` (a point counts as
  // depth + inflation behind the tangent plane of its nearest feature within the search radius).
  // With `table`, a point below the table top counts as deep as it is below it (the grasp pose
  // itself is checked against the table by the planner, which drops such grasps).
  double depth(const Pose* poses, const std::vector<std::vector<Vec3>>& points, double inflation, bool reference,
               bool table = false) const {
    double deepest = 0.0;
    for (std::size_t l = 0; l < links_; ++l)
      for (const Vec3& local : points[l]) {
        const Vec3 x = poses[l].transform(local);
        if (table) deepest = std::max(deepest, inflation + scene_.table_height - x.z());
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
          // Nothing in x's cell can raise the deepest so far (>= 0; the margin covers the
          // rounding of the depth against the cell's bound), or x is outside the grid.
          const long cell = grid_->cellOf(x);
          if (cell < 0 || grid_->bound(cell) + inflation < deepest - 1e-9) continue;
          id = grid_->nearest(cell, x);
        }
        if (id >= 0)
          deepest = std::max(deepest, inflation + depthBehind(features_[static_cast<std::size_t>(id)],
                                                              normals_[static_cast<std::size_t>(id)], x));
      }
    if (o_.points_in_links) deepest = std::max(deepest, pointsInside(poses, inflation, reference));
    return deepest;
  }
  // The deepest cloud point inside a link inflated by `inflation` (its face planes moved out by
  // it): inflation minus the point's largest plane value, the distance to the nearest face of
  // the inflated piece. The reference tests every point against every piece.
  double pointsInside(const Pose* poses, double inflation, bool reference) const {
    double deepest = 0.0;
    for (std::size_t l = 0; l < links_; ++l) {
      const Pose inv = poses[l].inverse();
      for (const PieceBound& pb : pieces_[l]) {
        auto test = [&](const Vec3& p) {
          const double v = pb.piece->maxPlaneValue(inv.transform(p)) - inflation;
          if (v < 0.0) deepest = std::max(deepest, -v);
        };
        if (reference) {
          for (const auto& f : features_) test(f.p);
        } else {
          const Vec3 c = poses[l].transform(pb.centre);
          const double r = pb.radius + inflation;
          point_grid_->forEachNear(c, r, [&](const Vec3& p) {
            if ((p - c).squaredNorm() <= r * r) test(p);
          });
        }
      }
    }
    return deepest;
  }
  // point_sum's cost of one check: the sum over cloud points p inside a link inflated by
  // `inflation` of e^{rate d_p} - 1, d_p = inflation - (the point's largest plane value), the
  // deepest over the link's pieces; the sum stops once it exceeds `limit`. The reference visits
  // every point of the cloud in index order, in the link's frame; the fast path only the cells
  // that a piece's ball reaches, in the world frame, so the two differ by rounding alone.
  // The fast path's working storage, kept by run() across its candidates and checks.
  struct SumScratch {
    std::vector<Eigen::Vector4d> planes;               // one link's pieces' planes, world frame
    std::vector<std::pair<std::size_t, std::size_t>> runs;  // [begin, end) of each piece's planes
    std::vector<std::pair<Vec3, double>> balls;        // each piece's ball, world frame
    std::vector<double> depths, plane_max;             // per point of a cell: its depth, its largest plane value
  };
  double pointSumCost(const Pose* poses, double inflation, bool reference, double limit, SumScratch& scratch) const {
    double cost = 0.0;
    // Moving a piece's planes out by `inflation` moves its corners out by up to sqrt(3) times
    // that for the boxes and frusta of a hand's links: balls of radius r + 2 inflation hold the
    // inflated pieces, so the fast path skips only points outside them.
    const double grow = 2.0 * inflation;
    auto& planes = scratch.planes;
    auto& runs = scratch.runs;
    auto& balls = scratch.balls;
    auto& depths = scratch.depths;
    auto& plane_max = scratch.plane_max;
    for (std::size_t l = 0; l < links_ && !(cost > limit); ++l) {
      if (link_balls_[l].second < 0) continue;
      // The reference's depth of a point inside a piece inflated by `inflation`: inflation less its
      // largest plane value (the scan may stop at the first plane it is outside of).
      auto depthIn = [&](const Eigen::Vector4d* pl, std::size_t count, const Vec3& x) {
        double m = -INFINITY;
        for (std::size_t f = 0; f < count; ++f) {
          m = std::max(m, pl[f].head<3>().dot(x) + pl[f][3]);
          if (m >= inflation) break;
        }
        return inflation - m;
      };
      if (reference) {
        const Pose inv = poses[l].inverse();
        for (const auto& f : features_) {
          const Vec3 local = inv.transform(f.p);
          double d = 0.0;
          for (const PieceBound& pb : pieces_[l]) d = std::max(d, depthIn(pb.piece->planes.data(), pb.piece->planes.size(), local));
          if (d > 0.0) cost += std::expm1(o_.rate * d);
        }
        continue;
      }
      // The planes moved to the world frame once per link (n' = R n, d' = d - n'.t), so that the
      // cloud's points are tested as they are stored: cell by cell, each piece whose ball reaches
      // the cell over all of the cell's points at once (depthInPiece).
      const Eigen::Matrix3d R = poses[l].q.toRotationMatrix();
      const Vec3& t = poses[l].p;
      planes.clear();
      runs.clear();
      balls.clear();
      for (const PieceBound& pb : pieces_[l]) {
        const std::size_t b = planes.size();
        for (const auto& pl : pb.piece->planes) {
          const Vec3 n = R * pl.head<3>();
          planes.emplace_back(n.x(), n.y(), n.z(), pl[3] - n.dot(t));
        }
        runs.emplace_back(b, planes.size());
        balls.emplace_back(poses[l].transform(pb.centre), square(pb.radius + grow));
      }
      const double h = point_grid_->cell();
      point_grid_->forEachCellNear(poses[l].transform(link_balls_[l].first), link_balls_[l].second + grow,
                                   [&](const Vec3& lo, std::uint32_t b, std::uint32_t e) {
        const std::size_t n = e - b;
        if (depths.size() < n) depths.resize(n), plane_max.resize(n);
        bool any = false;
        for (std::size_t k = 0; k < runs.size(); ++k) {
          // The piece's ball misses the cell's box: none of its points can be inside the piece.
          double g2 = 0.0;
          for (int a = 0; a < 3; ++a) g2 += square(std::max({0.0, lo[a] - balls[k].first[a], balls[k].first[a] - lo[a] - h}));
          if (g2 > balls[k].second) continue;
          if (!any) std::fill(depths.begin(), depths.begin() + static_cast<std::ptrdiff_t>(n), 0.0);
          any = true;
          depthInPiece(point_grid_->x() + b, point_grid_->y() + b, point_grid_->z() + b, n, planes.data() + runs[k].first,
                       runs[k].second - runs[k].first, inflation, plane_max.data(), depths.data());
        }
        if (!any) return;
        for (std::size_t i = 0; i < n; ++i)
          if (depths[i] > 0.0) cost += std::expm1(o_.rate * depths[i]);
      });
    }
    return cost;
  }
  // The deepest point of the links below the table top (0 if none): point_sum's table term.
  double tableDepth(const Pose* poses, const std::vector<std::vector<Vec3>>& points, double inflation) const {
    double deepest = 0.0;
    for (std::size_t l = 0; l < links_; ++l)
      for (const Vec3& local : points[l]) deepest = std::max(deepest, inflation + scene_.table_height - poses[l].transform(local).z());
    return deepest;
  }
  // One check's cost: the deepest penetration's e^{rate d} - 1 (of `deepest_points`, the table
  // counted with `table`), or point_sum's sum (which may stop once above `limit`), plus the
  // table's own term on a path check.
  double checkCost(const Pose* poses, const std::vector<std::vector<Vec3>>& deepest_points, double inflation, bool table,
                   bool reference, double limit, SumScratch& scratch) const {
    if (o_.penetration == CollisionExpertOptions::Penetration::Deepest)
      return std::expm1(o_.rate * depth(poses, deepest_points, inflation, reference, table));
    double cost = pointSumCost(poses, inflation, reference, limit, scratch);
    if (table) {
      const double t = tableDepth(poses, vertices_, inflation);
      if (t > 0) cost += std::expm1(o_.rate * t);
    }
    return cost;
  }
  // Eq. 24-25 at the grasp (log W = -cost, 0 without penetration), the same along the approach
  // path, weighted, with inflated links (the original's checks) and against the table (a
  // pre-grasp through the table cannot be executed either), and the pre-grasp limit.
  // With floors (evaluateAbove): every term only lowers log W, so once it is below floors[k]
  // the candidate stops with -inf; the others get evaluate()'s value, bit for bit (the same
  // terms in the same order).
  void run(const ExpertBatch& b, double* out, bool reference, const double* floors = nullptr) const {
    const std::vector<PathOffset>& offsets = path_offsets_[static_cast<std::size_t>(b.type)];
    const Hand& hand = *scene_.hand;
    std::vector<Pose> path_poses;
    SumScratch scratch;
    for (std::size_t k = 0; k < b.size; ++k) {
      const double floor = floors ? floors[k] : -INFINITY;
      // Each check is told how much cost would put log W below the floor (its `limit`).
      auto below = [&](double log_w) { return log_w < floor; };
      double log_w = -checkCost(b.link_poses + k * links_, points_, 0.0, false, reference, -floor, scratch);
      for (std::size_t c = 0; c < o_.approach_points.size() && !below(log_w); ++c) {
        if (o_.approach_weights[c] == 0.0) continue;
        const Waypoint w = applyPathOffset(hand, b.grasps[k], offsets[c]);
        hand.forwardKinematics(w.wrist, w.joints, path_poses);
        log_w -= o_.approach_weights[c] * checkCost(path_poses.data(), vertices_, o_.approach_inflation[c], true, reference,
                                                    (log_w - floor) / o_.approach_weights[c], scratch);
      }
      if (below(log_w)) {
        out[k] = -INFINITY;
        continue;
      }
      if (o_.pregrasp_limit > 0) {
        const Waypoint w = applyPathOffset(hand, b.grasps[k], pregrasp_offsets_[static_cast<std::size_t>(b.type)]);
        hand.forwardKinematics(w.wrist, w.joints, path_poses);
        if (depth(path_poses.data(), points_, 0.0, reference, true) > o_.pregrasp_limit)
          log_w -= CollisionExpertOptions::kUnreachablePenalty;
      }
      out[k] = log_w;
    }
  }
  const PlanningScene& scene_;
  CollisionExpertOptions o_;
  std::vector<SurfaceFeature> features_;
  std::vector<Vec3> normals_;
  std::unique_ptr<NearestGrid> grid_;
  std::vector<std::vector<Vec3>> points_, vertices_;
  std::vector<std::vector<PathOffset>> path_offsets_;  // [type][approach point]
  std::vector<PathOffset> pregrasp_offsets_;            // [type]: the approach's start
  std::unique_ptr<PointGrid> point_grid_;              // with points_in_links or point_sum
  std::vector<std::vector<PieceBound>> pieces_;        // [link]
  std::vector<std::pair<Vec3, double>> link_balls_;    // [link]: centre (link frame), radius (< 0: no geometry)
  std::size_t links_ = 0;
};

}  // namespace

std::shared_ptr<const PreparedExpert> CollisionExpert::prepare(const PlanningScene& scene) const {
  if (scene.features.empty()) throw InputError("collision expert: the object cloud has no features");
  return std::make_shared<PreparedCollision>(scene, options_);
}

}  // namespace poegrasp::experts
