#include "contact_expert.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "poegrasp/core/error.hpp"
#include "poegrasp/inference/query_density.hpp"

namespace poegrasp::experts {

void ContactExpertOptions::validate() const {
  if (max_neighbours < 0 || max_neighbours > QueryDensity::kMaxNeighbours)
    throw InputError("contact expert 'max_neighbours': must be in [0, " + std::to_string(QueryDensity::kMaxNeighbours) + "]");
  if (max_leaves < 0) throw InputError("contact expert 'max_leaves': must be >= 0 (0: exact search)");
  if (!(neighbourhood_reach >= 0 && neighbourhood_reach <= 1))
    throw InputError("contact expert 'neighbourhood_reach': must be in [0, 1] m");
  if (!(neighbourhood_turn >= 0 && neighbourhood_turn <= M_PI))
    throw InputError("contact expert 'neighbourhood_turn': must be in [0, pi] rad");
  if (neighbourhood_budget < 0 || neighbourhood_budget > (std::int64_t(1) << 31))
    throw InputError("contact expert 'neighbourhood_budget': must be in [0, 2^31] kernel indices");
}

namespace {

// Per slot: the grasp type its lists belong to, and one neighbour list per query density of
// that type (lists of another type's densities would index the wrong kernels).
class ContactCache : public ExpertCache {
 public:
  // At most `budget` kernel indices in all (default 64 Mi, 256 MiB), an equal share per slot: a
  // new list that would take its slot over the share is not kept (its pose has the plain
  // search's value from the walk that made it; the next pose walks again), so the memory stays
  // bounded whatever K_Q and the number of slots. Per slot, so what is kept does not depend on
  // the threads.
  ContactCache(std::size_t slots, std::size_t per_slot, std::size_t budget)
      : per_slot_(per_slot), share_(budget / std::max<std::size_t>(1, slots)), types_(slots, -1), used_(slots, 0),
        full_(slots, 0), hoods_(slots * per_slot) {}
  // True once a list of the slot was dropped for want of room: from then on a pose its lists do
  // not cover gets the plain search (the same value), not a list that would be dropped again.
  bool full(std::size_t slot) const { return full_[slot] != 0; }
  // Call with the size h held before it was remade: drops h if its slot is now over its share.
  void bound(std::size_t slot, QueryDensity::Neighbourhood& h, std::size_t before) {
    used_[slot] += h.kernels.size() - before;
    if (used_[slot] <= share_) return;
    used_[slot] -= h.kernels.size();
    std::vector<std::uint32_t>().swap(h.kernels);
    h.radius2 = -1.0;
    full_[slot] = 1;
  }
  // The lists of `slot` for grasp type `type`, emptied if the slot last held another type.
  QueryDensity::Neighbourhood* slot(std::size_t slot, int type) {
    if (slot >= types_.size()) throw InternalError("contact expert: cache slot out of range");
    QueryDensity::Neighbourhood* h = &hoods_[slot * per_slot_];
    if (types_[slot] != type) {
      for (std::size_t i = 0; i < per_slot_; ++i) {
        h[i].radius2 = -1.0;
        std::vector<std::uint32_t>().swap(h[i].kernels);
      }
      used_[slot] = 0;
      full_[slot] = 0;
      types_[slot] = type;
    }
    return h;
  }

 private:
  std::size_t per_slot_, share_;
  std::vector<int> types_;
  std::vector<std::size_t> used_;  // per slot: kernel indices held by its lists
  std::vector<char> full_;         // per slot: a list was dropped (see full())
  std::vector<QueryDensity::Neighbourhood> hoods_;
};

class PreparedContact : public PreparedExpert {
 public:
  PreparedContact(const PlanningScene& scene, ContactExpertOptions o)
      : scene_(scene), cap_(o.max_neighbours), leaves_(o.max_leaves), reach_(o.neighbourhood_reach), turn_(o.neighbourhood_turn),
        budget_(static_cast<std::size_t>(o.neighbourhood_budget)) {
    for (const auto& type : scene.densities) {
      double mx = 0.0;
      for (const auto& q : type) mx = std::max(mx, q.rawWeightSum());
      std::vector<double> offsets;
      for (const auto& q : type) offsets.push_back(o.weight_by_match && mx > 0 ? std::log(q.rawWeightSum() / mx) : 0.0);
      // Upper bounds of the links still to come: rest[i] bounds the sum of terms i, i+1, ...
      std::vector<double> rest(type.size() + 1, 0.0);
      for (std::size_t i = type.size(); i-- > 0;) rest[i] = rest[i + 1] + offsets[i] + type[i].maxLog();
      offsets_.push_back(offsets);
      rest_.push_back(rest);
    }
    links_ = static_cast<std::size_t>(scene.hand->description().numLinks());
  }
  void evaluate(const ExpertBatch& b, double* out) const override { run(b, out, false, nullptr); }
  void evaluateReference(const ExpertBatch& b, double* out) const override { run(b, out, true, nullptr); }
  double upperBound(int type) const override { return rest_[static_cast<std::size_t>(type)][0]; }
  bool prunes() const override { return true; }
  void evaluateAbove(const ExpertBatch& b, const double* floors, double* out) const override { run(b, out, false, floors); }
  // The bounded search's value is an approximation whose gradient is not that of any sum the
  // search defines, so it is left out.
  bool differentiable() const override { return leaves_ == 0; }
  // The sum over links of offset_i + log Q_i (Eq. 21 per link): each link's gradient from its
  // density, over the kernels of the neighbour list the value was just computed with.
  void addGradient(const ExpertBatch& b, LinkGradient* link_grad, double*) const override {
    if (leaves_ != 0) throw InternalError("contact expert: no gradient with the bounded search (max_leaves > 0)");
    const auto& dens = scene_.densities[static_cast<std::size_t>(b.type)];
    ContactCache* cache = static_cast<ContactCache*>(b.cache);
    for (std::size_t i = 0; i < dens.size(); ++i) {
      const std::size_t link = static_cast<std::size_t>(dens[i].link());
      const QueryDensity::Neighbourhood* hood = cache ? &cache->slot(b.first_slot, b.type)[i] : nullptr;
      Vec3 dp, dw;
      dens[i].logDensityGradient(b.link_poses[link], cap_, hood, dp, dw);
      link_grad[link].position += dp;
      link_grad[link].rotation += dw;
    }
  }
  std::unique_ptr<ExpertCache> makeCache(std::size_t slots) const override {
    if (reach_ <= 0.0 || cap_ != 0 || leaves_ != 0) return nullptr;  // lists serve the exact, uncapped search
    return std::make_unique<ContactCache>(slots, static_cast<std::size_t>(scene_.maxDensities()), budget_);
  }

 private:
  // With floors: a candidate stops being evaluated once its partial sum plus the bound of the
  // links left is below its floor (log Q_i <= maxLog() for every link: the terms can only fall),
  // and gets -inf; the others add the same links in the same order, so their values are those
  // of evaluate(), bit for bit.
  void run(const ExpertBatch& b, double* out, bool reference, const double* floors) const {
    const auto& dens = scene_.densities[static_cast<std::size_t>(b.type)];
    const auto& off = offsets_[static_cast<std::size_t>(b.type)];
    const auto& rest = rest_[static_cast<std::size_t>(b.type)];
    const double ninf = -std::numeric_limits<double>::infinity();
    auto below = [&](std::size_t k, std::size_t i) {
      // The partial sum and the bound are each rounded (a few ulps of sums of ~100); the slack
      // keeps the test conservative.
      return floors && out[k] + rest[i] + 1e-9 * (1.0 + std::abs(out[k]) + std::abs(rest[i])) < floors[k];
    };
    // Link-major: one query density's kernels (a few hundred kB) stay in cache across the whole
    // batch instead of all of a type's densities being streamed for every candidate. Each
    // candidate still adds its links in ascending order, so the sums are the same as
    // candidate-major ones, bit for bit.
    for (std::size_t k = 0; k < b.size; ++k) {
      out[k] = 0.0;
      if (below(k, 0)) out[k] = ninf;
    }
    // The neighbour lists apply to the exact uncapped search only (makeCache made none otherwise).
    ContactCache* cache = reference ? nullptr : static_cast<ContactCache*>(b.cache);
    for (std::size_t i = 0; i < dens.size(); ++i) {
      const std::size_t link = static_cast<std::size_t>(dens[i].link());
      for (std::size_t k = 0; k < b.size; ++k) {
        if (out[k] == ninf) continue;  // below its floor (never -inf otherwise: log Q_i is finite)
        const Pose& p = b.link_poses[k * links_ + link];
        double v;
        if (cache) {
          const std::size_t slot = b.first_slot + k;
          QueryDensity::Neighbourhood& h = cache->slot(slot, b.type)[i];
          // = logDensity(p), bit for bit, whether the list covers p or is made around it.
          if (dens[i].covers(h, p)) {
            v = dens[i].logDensityIn(h, p);
          } else if (cache->full(slot)) {
            v = dens[i].logDensity(p);
          } else {
            const std::size_t before = h.kernels.size();
            v = dens[i].neighbourhood(p, reach_, turn_, h);
            cache->bound(slot, h, before);
          }
        } else {
          v = reference ? dens[i].logDensityReference(p, cap_)
              : leaves_ > 0 ? dens[i].logDensityBounded(p, cap_, leaves_)
                            : dens[i].logDensity(p, cap_);
        }
        out[k] += off[i] + v;
        if (i + 1 < dens.size() && below(k, i + 1)) out[k] = ninf;
      }
    }
  }
  const PlanningScene& scene_;
  std::vector<std::vector<double>> offsets_, rest_;
  std::size_t links_ = 0;
  int cap_ = 0;
  int leaves_ = 0;
  double reach_ = 0.0, turn_ = 0.0;
  std::size_t budget_ = 0;
};

}  // namespace

std::shared_ptr<const PreparedExpert> ContactExpert::prepare(const PlanningScene& scene) const {
  return std::make_shared<PreparedContact>(scene, options_);
}

}  // namespace poegrasp::experts
