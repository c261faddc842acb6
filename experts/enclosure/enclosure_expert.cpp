#include "enclosure_expert.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "poegrasp/core/error.hpp"
#include "poegrasp/core/parallel.hpp"
#include "poegrasp/inference/approach.hpp"

namespace poegrasp::experts {

void EnclosureExpertOptions::validate() const {
  if (!(weight >= 0 && weight <= 1e4)) throw InputError("enclosure expert 'weight': must be in [0, 1e4]");
  if (!(squeeze_factor >= 0 && squeeze_factor <= 10)) throw InputError("enclosure expert 'squeeze_factor': must be in [0, 10]");
  if (sweep_steps < 1 || sweep_steps > 100) throw InputError("enclosure expert 'sweep_steps': must be in [1, 100]");
  if (!(contact_distance >= 0 && contact_distance <= 0.05))
    throw InputError("enclosure expert 'contact_distance': must be in [0, 0.05] m");
  if (!(cell >= 1e-4 && cell <= 0.05)) throw InputError("enclosure expert 'cell': must be in [1e-4, 0.05] m");
  if (!(search_radius > 0 && search_radius <= 0.05)) throw InputError("enclosure expert 'search_radius': must be in (0, 0.05] m");
  if (!(required_weight >= 0 && required_weight <= 1e4)) throw InputError("enclosure expert 'required_weight': must be in [0, 1e4]");
}

EnclosureExpert::EnclosureExpert(EnclosureExpertOptions options) : options_(options) { options_.validate(); }

namespace {

// The feature nearest each cell's centre (within the search radius of it), or -1: one lookup per
// test point instead of a search. That is the nearest feature to within half a cell's diagonal,
// enough to tell on which side of the seen surface a point is at the cell's scale.
class CellNearest {
 public:
  CellNearest(const std::vector<SurfaceFeature>& f, double cell, double radius, int threads) {
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (const auto& x : f) lo = lo.cwiseMin(x.p), hi = hi.cwiseMax(x.p);
    if (f.empty()) lo = hi = Vec3::Zero();
    lo_ = lo - Vec3::Constant(radius);
    const Vec3 extent = (hi - lo) + Vec3::Constant(2.0 * radius);
    // At most ~8 million cells (32 MB of ids): a cloud larger than a table top gets coarser cells.
    cell = std::max(cell, std::cbrt(extent.prod() / 8.0e6));
    inv_ = 1.0 / cell;
    cell_ = cell;
    r2_ = radius * radius;
    for (int a = 0; a < 3; ++a) n_[a] = std::max<long>(1, static_cast<long>(std::ceil(extent[a] * inv_)));
    id_.assign(static_cast<std::size_t>(n_[0] * n_[1] * n_[2]), -1);
    std::vector<float> best(id_.size(), std::numeric_limits<float>::infinity());
    const long reach = static_cast<long>(std::ceil(radius * inv_));
    const double r2 = radius * radius;
    auto cellOf = [&](const Vec3& p, int a) { return std::clamp(static_cast<long>((p[a] - lo_[a]) * inv_), 0L, n_[a] - 1); };
    // The features by their cell's x index, in index order.
    std::vector<std::vector<std::int32_t>> by_x(static_cast<std::size_t>(n_[0]));
    for (std::size_t i = 0; i < f.size(); ++i) by_x[static_cast<std::size_t>(cellOf(f[i].p, 0))].push_back(static_cast<std::int32_t>(i));
    // Slabs of x cells in parallel: a slab takes the features within reach of it, in index
    // order, and writes its own cells only. Each cell sees its features in the same order as one
    // pass over all of them (strictly nearer wins), so the grid is the same for any thread count.
    parallelBlocks(static_cast<std::size_t>(std::max(1, threads)), static_cast<std::size_t>(n_[0]), 4, [&](std::size_t b0, std::size_t b1) {
      const long x0 = static_cast<long>(b0), x1 = static_cast<long>(b1) - 1;
      std::vector<std::int32_t> ids;
      for (long x = std::max(0L, x0 - reach); x <= std::min(n_[0] - 1, x1 + reach); ++x)
        ids.insert(ids.end(), by_x[static_cast<std::size_t>(x)].begin(), by_x[static_cast<std::size_t>(x)].end());
      std::sort(ids.begin(), ids.end());
      for (std::int32_t i : ids) {
        const Vec3& p = f[static_cast<std::size_t>(i)].p;
        const long ci = cellOf(p, 0), cj = cellOf(p, 1), ck = cellOf(p, 2);
        for (long x = std::max(x0, ci - reach); x <= std::min(x1, ci + reach); ++x) {
          const double dx = lo_.x() + cell * (static_cast<double>(x) + 0.5) - p.x();
          for (long y = std::max(0L, cj - reach); y <= std::min(n_[1] - 1, cj + reach); ++y) {
            const double dy = lo_.y() + cell * (static_cast<double>(y) + 0.5) - p.y();
            // Only the cells of this column whose centres can lie within the radius (the ball's
            // chord, widened by a cell at each end for rounding) instead of the cube's whole
            // column: the same grid, built 1.6 times faster (docs/performance.md, Update 22).
            const double rest = r2 - dx * dx - dy * dy;
            if (rest < -1e-9 * r2) continue;
            const double half = std::sqrt(std::max(rest, 0.0)) * inv_ + 1.0;
            const double zc = (p.z() - lo_.z()) * inv_ - 0.5;  // p's z in cell-centre units
            const long z_lo = std::max({0L, ck - reach, static_cast<long>(std::floor(zc - half))});
            const long z_hi = std::min({n_[2] - 1, ck + reach, static_cast<long>(std::ceil(zc + half))});
            for (long z = z_lo; z <= z_hi; ++z) {
              const Vec3 c = lo_ + cell * Vec3(static_cast<double>(x) + 0.5, static_cast<double>(y) + 0.5, static_cast<double>(z) + 0.5);
              const double d2 = (c - p).squaredNorm();
              if (d2 > r2) continue;
              const std::size_t k = static_cast<std::size_t>((x * n_[1] + y) * n_[2] + z);
              if (static_cast<float>(d2) < best[k]) best[k] = static_cast<float>(d2), id_[k] = i;
            }
          }
        }
      }
    });
  }
  /// The reference of at(): every feature scanned, in index order, by the same rule (a squared
  /// distance from the centre of x's cell within the radius, strictly nearer as a float wins).
  int atReference(const Vec3& x, const std::vector<SurfaceFeature>& f) const {
    const Vec3 u = (x - lo_) * inv_;
    if (!(u.x() >= 0 && u.y() >= 0 && u.z() >= 0)) return -1;
    const long i = static_cast<long>(u.x()), j = static_cast<long>(u.y()), k = static_cast<long>(u.z());
    if (i >= n_[0] || j >= n_[1] || k >= n_[2]) return -1;
    const Vec3 c = lo_ + cell_ * Vec3(static_cast<double>(i) + 0.5, static_cast<double>(j) + 0.5, static_cast<double>(k) + 0.5);
    float best = std::numeric_limits<float>::infinity();
    int id = -1;
    for (std::size_t t = 0; t < f.size(); ++t) {
      const double d2 = (c - f[t].p).squaredNorm();
      if (d2 > r2_) continue;
      if (static_cast<float>(d2) < best) best = static_cast<float>(d2), id = static_cast<int>(t);
    }
    return id;
  }
  /// The feature nearest x's cell, or -1 (none within the radius, or outside the grid).
  int at(const Vec3& x) const {
    const Vec3 u = (x - lo_) * inv_;
    if (!(u.x() >= 0 && u.y() >= 0 && u.z() >= 0)) return -1;
    const long i = static_cast<long>(u.x()), j = static_cast<long>(u.y()), k = static_cast<long>(u.z());
    if (i >= n_[0] || j >= n_[1] || k >= n_[2]) return -1;
    return id_[static_cast<std::size_t>((i * n_[1] + j) * n_[2] + k)];
  }

 private:
  Vec3 lo_;
  double inv_ = 1.0, cell_ = 1.0, r2_ = 0.0;
  long n_[3] = {1, 1, 1};
  std::vector<std::int32_t> id_;
};

class PreparedEnclosure : public PreparedExpert {
 public:
  PreparedEnclosure(const PlanningScene& scene, const EnclosureExpertOptions& o)
      : scene_(scene), o_(o), grid_(scene.features.features, o.cell, o.search_radius, scene.threads) {
    const HandDescription& hd = scene.hand->description();
    const std::size_t links = static_cast<std::size_t>(hd.numLinks());
    points_.resize(links);
    path_joints_.resize(links);
    for (std::size_t l = 0; l < links; ++l) {
      // Test points: vertices and face centroids (a face pressed flat on the surface touches
      // between its corners).
      for (const auto& piece : hd.links[l].collision) {
        for (const Vec3& v : piece.vertices) points_[l].push_back(v);
        for (const auto& t : piece.triangles)
          points_[l].push_back((piece.vertices[static_cast<std::size_t>(t[0])] + piece.vertices[static_cast<std::size_t>(t[1])] +
                                piece.vertices[static_cast<std::size_t>(t[2])]) /
                               3.0);
      }
      // The joints between the link and the root: the squeeze moves the link if it moves one.
      for (int c = static_cast<int>(l); c >= 0; c = hd.links[static_cast<std::size_t>(c)].parent_link)
        if (hd.links[static_cast<std::size_t>(c)].parent_joint >= 0) path_joints_[l].push_back(hd.links[static_cast<std::size_t>(c)].parent_joint);
    }
    for (const std::string& name : o.required_links) {
      int found = -1;
      for (std::size_t l = 0; l < links; ++l)
        if (hd.links[l].name == name) found = static_cast<int>(l);
      if (found < 0) throw InputError("enclosure expert 'required_links': hand '" + hd.name + "' has no link '" + name + "'");
      if (points_[static_cast<std::size_t>(found)].empty())
        throw InputError("enclosure expert 'required_links': link '" + name + "' has no collision geometry, so it never touches");
      required_.push_back(found);
    }
    for (const auto& type : scene.model->types) {
      pregrasp_.push_back(waypointOffset(type, 0));
      std::vector<int> want;
      for (const auto& cm : type.contacts)
        if (cm.link() >= 0 && static_cast<std::size_t>(cm.link()) < links && !points_[static_cast<std::size_t>(cm.link())].empty())
          want.push_back(cm.link());
      // A type without contact models: every link with geometry.
      if (want.empty())
        for (std::size_t l = 0; l < links; ++l)
          if (!points_[l].empty()) want.push_back(static_cast<int>(l));
      type_links_.push_back(std::move(want));
    }
  }

  void evaluate(const ExpertBatch& b, double* out) const override { run(b, out, false); }
  // The same squeeze with every nearest-feature lookup a scan of the whole cloud.
  void evaluateReference(const ExpertBatch& b, double* out) const override { run(b, out, true); }
  double upperBound(int) const override { return 0.0; }
  std::size_t lookupMismatches(const std::vector<Vec3>& points, std::size_t* found) const {
    std::size_t bad = 0, hit = 0;
    for (const Vec3& x : points) {
      const int a = grid_.at(x);
      bad += a != grid_.atReference(x, scene_.features.features);
      hit += a >= 0;
    }
    if (found) *found = hit;
    return bad;
  }

  struct Scratch {
    std::vector<Pose> poses;
    std::vector<char> touched, moved;
  };

  // log value = -weight c, less required_weight where none of required_links touches.
  void run(const ExpertBatch& b, double* out, bool reference) const {
    Scratch s;
    EnclosureDetail d;
    for (std::size_t k = 0; k < b.size; ++k) {
      const double c = squeeze(b.grasps[k], b.link_poses + k * points_.size(), s, &d, reference);
      out[k] = -o_.weight * c - (d.required_touching ? 0.0 : o_.required_weight);
    }
  }

  // The cost c of one candidate (the header's); `d`, if given, receives what touched.
  double squeeze(const Grasp& g, const Pose* grasp_poses, Scratch& s, EnclosureDetail* d, bool reference = false) const {
    const Hand& hand = *scene_.hand;
    const std::size_t links = points_.size();
    s.touched.assign(links, 0);
    s.moved.assign(links, 0);
    // The squeeze target of evaluation.md, as hands/mujoco_driver computes it from the
    // transferred approach's start.
    const Eigen::VectorXd q_pre = applyPathOffset(hand, g, pregrasp_[static_cast<std::size_t>(g.type)]).joints;
    const Eigen::VectorXd dq = hand.clampAndCouple(g.joints + o_.squeeze_factor * (g.joints - q_pre)) - g.joints;
    for (std::size_t l = 0; l < links; ++l)
      for (int j : path_joints_[l]) s.moved[l] |= std::abs(dq[j]) > 1e-9;
    // A link touches if a test point is within `limit` above the seen surface or behind it.
    auto touches = [&](const Pose& pose, std::size_t l, double limit) {
      for (const Vec3& local : points_[l]) {
        const Vec3 x = pose.transform(local);
        const int f = reference ? grid_.atReference(x, scene_.features.features) : grid_.at(x);
        if (f < 0) continue;
        const SurfaceFeature& sf = scene_.features.features[static_cast<std::size_t>(f)];
        if ((x - sf.p).dot(sf.normal()) <= limit) return true;
      }
      return false;
    };
    bool open = false;
    for (std::size_t l = 0; l < links; ++l) {
      if (points_[l].empty()) continue;
      s.touched[l] = touches(grasp_poses[l], l, o_.contact_distance);
      open |= s.moved[l] && !s.touched[l];
    }
    // The sweep: a link that crosses the surface stops there (it touches); the others go on.
    for (int step = 1; open && step <= o_.sweep_steps; ++step) {
      const double t = static_cast<double>(step) / o_.sweep_steps;
      hand.forwardKinematics(g.wrist, hand.clampAndCouple(g.joints + t * dq), s.poses);
      open = false;
      for (std::size_t l = 0; l < links; ++l) {
        if (points_[l].empty() || !s.moved[l] || s.touched[l]) continue;
        s.touched[l] = touches(s.poses[l], l, 0.0);
        open |= !s.touched[l];
      }
    }
    const std::vector<int>& want = type_links_[static_cast<std::size_t>(g.type)];
    int hit = 0;
    for (int l : want) hit += s.touched[static_cast<std::size_t>(l)];
    const double c = 1.0 - static_cast<double>(hit) / static_cast<double>(std::max<std::size_t>(1, want.size()));
    if (d) {
      d->required_touching = required_.empty();
      for (int l : required_) d->required_touching = d->required_touching || s.touched[static_cast<std::size_t>(l)];
      d->cost = c;
      d->wanted = static_cast<int>(want.size());
      d->wanted_touching = hit;
      d->touching.clear();
      for (std::size_t l = 0; l < links; ++l)
        if (s.touched[l]) d->touching.push_back(static_cast<int>(l));
    }
    return c;
  }

 private:
  const PlanningScene& scene_;
  EnclosureExpertOptions o_;
  CellNearest grid_;
  std::vector<std::vector<Vec3>> points_;      // [link] test points in the link frame
  std::vector<std::vector<int>> path_joints_;  // [link] joints between it and the root
  std::vector<PathOffset> pregrasp_;           // [type] the approach's start
  std::vector<std::vector<int>> type_links_;   // [type] T: the links with a contact model
  std::vector<int> required_;                  // required_links, as link indices
};

}  // namespace

EnclosureDetail enclosureDetail(const PreparedExpert& prepared, const Grasp& g, const Pose* link_poses) {
  const auto* p = dynamic_cast<const PreparedEnclosure*>(&prepared);
  if (!p) throw InputError("enclosureDetail: not a prepared enclosure expert");
  PreparedEnclosure::Scratch s;
  EnclosureDetail d;
  p->squeeze(g, link_poses, s, &d);
  return d;
}

std::size_t enclosureLookupMismatches(const PreparedExpert& prepared, const std::vector<Vec3>& points, std::size_t* found) {
  const auto* p = dynamic_cast<const PreparedEnclosure*>(&prepared);
  if (!p) throw InputError("enclosureLookupMismatches: not a prepared enclosure expert");
  return p->lookupMismatches(points, found);
}

std::shared_ptr<const PreparedExpert> EnclosureExpert::prepare(const PlanningScene& scene) const {
  if (!scene.hand || !scene.model) throw InputError("enclosure expert: the scene has no hand or model");
  if (static_cast<std::size_t>(scene.numTypes()) != scene.model->types.size())
    throw InputError("enclosure expert: the scene's query densities do not match the model's grasp types");
  return std::make_shared<PreparedEnclosure>(scene, options_);
}

}  // namespace poegrasp::experts
