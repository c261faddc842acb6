#include "poegrasp/inference/objective.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <utility>

#include "poegrasp/core/error.hpp"
#include "poegrasp/core/parallel.hpp"

#include <Eigen/Geometry>
#include <boost/core/demangle.hpp>
#include <typeinfo>

namespace poegrasp {

int PlanningScene::maxDensities() const {
  int n = 0;
  for (const auto& d : densities) n = std::max(n, static_cast<int>(d.size()));
  return n;
}

void ObjectiveOptions::validate() const {
  if (!(additive_p >= 0 && additive_p <= 10)) throw InputError("objective option 'additive_p': must be in [0, 10]");
  if (!(table_margin >= 0 && table_margin < 0.1)) throw InputError("objective option 'table_margin': must be in [0, 0.1) m");
  if (threads < 1 || threads > 256) throw InputError("objective option 'threads': must be in [1, 256]");
}

Objective::Objective(const PlanningScene& scene, std::vector<std::shared_ptr<const Expert>> experts, ObjectiveOptions options)
    : scene_(scene), options_(options) {
  options_.validate();
  if (!scene.hand) throw InternalError("objective: scene has no hand");
  for (const auto& e : experts) {
    prepared_.push_back(e->prepare(scene));
    terms_.push_back(e->term());
    const Expert& ref = *e;
    names_.push_back(boost::core::demangle(typeid(ref).name()));
  }
  for (int pass = 0; pass < 2; ++pass)
    for (std::size_t e = 0; e < prepared_.size(); ++e)
      if (prepared_[e]->prunes() == (pass == 1)) order_.push_back(e);
  const HandDescription& d = scene.hand->description();
  // Links in topological order: a link is below joint j if its chain of parents reaches j's child.
  joint_links_.resize(static_cast<std::size_t>(d.numJoints()));
  for (int j = 0; j < d.numJoints(); ++j) {
    const int child = d.joints[static_cast<std::size_t>(j)].child_link;
    for (int l = 0; l < d.numLinks(); ++l)
      for (int a = l; a >= 0; a = d.links[static_cast<std::size_t>(a)].parent_link)
        if (a == child) {
          joint_links_[static_cast<std::size_t>(j)].push_back(l);
          break;
        }
  }
  spheres_.resize(static_cast<std::size_t>(d.numLinks()));
  for (int l = 0; l < d.numLinks(); ++l) {
    Eigen::AlignedBox3d box;
    for (const auto& piece : d.links[static_cast<std::size_t>(l)].collision)
      for (const Vec3& v : piece.vertices) box.extend(v);
    if (box.isEmpty()) continue;
    LinkSphere& s = spheres_[static_cast<std::size_t>(l)];
    s.centre = box.center();
    double r = 0.0;
    for (const auto& piece : d.links[static_cast<std::size_t>(l)].collision)
      for (const Vec3& v : piece.vertices) r = std::max(r, (v - s.centre).norm());
    // Outward rounding margin (1 um): a vertex exactly at the limit must still be visited.
    s.radius = r + 1e-6;
  }
  for (const auto& p : prepared_) {
    std::vector<double> ub;
    for (std::size_t t = 0; t < scene.densities.size(); ++t) ub.push_back(p->upperBound(static_cast<int>(t)));
    upper_.push_back(std::move(ub));
  }
}

void Objective::parallelFor(std::size_t n, const std::function<void(std::size_t, std::size_t)>& f) const {
  // About 32 blocks per thread, of at least 4 candidates: an evaluation of Eq. 23 costs tens of
  // microseconds (a local refinement, thousands), so a claim (one atomic add) costs nothing next
  // to a block, and small blocks keep the threads finishing together: with 8 blocks per thread
  // the last block of mixed-cost candidates (5 to 16 contact links) left one core idle for half
  // a block at every annealing step (2 threads gave 1.73x; see docs/performance.md).
  const std::size_t threads = std::min<std::size_t>(static_cast<std::size_t>(options_.threads), std::max<std::size_t>(1, n / 8));
  const std::size_t per = std::max<std::size_t>(1, threads) * 32;
  parallelBlocks(threads, n, std::max<std::size_t>(4, (n + per - 1) / per), f);
}

bool Objective::tableTest(const Pose* link_poses, bool use_spheres) const {
  const HandDescription& d = scene_.hand->description();
  const double limit = scene_.table_height - options_.table_margin;
  for (int l = 0; l < d.numLinks(); ++l) {
    const Pose& pose = link_poses[static_cast<std::size_t>(l)];
    const LinkSphere& s = spheres_[static_cast<std::size_t>(l)];
    if (use_spheres && (s.radius < 0 || pose.transform(s.centre).z() - s.radius >= limit)) continue;
    for (const auto& piece : d.links[static_cast<std::size_t>(l)].collision)
      for (const Vec3& v : piece.vertices)
        if (pose.transform(v).z() < limit) return true;
  }
  return false;
}

bool Objective::collidesWithTable(const Pose* link_poses) const { return tableTest(link_poses, true); }
bool Objective::collidesWithTableReference(const Pose* link_poses) const { return tableTest(link_poses, false); }

double Objective::normalised(const Grasp& g) const { return normalisedWith(g, g.log_collision); }

double Objective::normalisedWith(const Grasp& g, double collision) const {
  const int n = static_cast<int>(scene_.densities[static_cast<std::size_t>(g.type)].size());
  const int nmax = scene_.maxDensities();
  if (n == 0) return -std::numeric_limits<double>::infinity();
  if (options_.normalisation == ObjectiveOptions::Normalisation::Paper) {
    // Eq. 26: ||L^g|| = L_W L_C (L_Q)^(N_max / N_g).
    return collision + g.log_configuration + (static_cast<double>(nmax) / n) * g.log_contact;
  }
  // The original: L_W L_C L_Q plus (N_max - n) p log(mean active contact likelihood).
  return collision + g.log_configuration + g.log_contact + (nmax - n) * options_.additive_p * (g.log_contact / n);
}

void Objective::evaluate(std::vector<Grasp>& grasps, Mode mode) const { evaluateRange(grasps, 0, grasps.size(), mode); }

void Objective::evaluateRange(std::vector<Grasp>& grasps, std::size_t first, std::size_t last, Mode mode,
                              const double* floors, const char* table_rejects, Cache* cache) const {
  const bool selection = mode != Mode::Likelihood;
  const bool reference = mode == Mode::SelectionReference;
  const bool collision_only = mode == Mode::CollisionOnly;
  // In CollisionOnly mode `floors` are floors of log_normalised (a selection step's threshold):
  // a grasp whose W would put it below its floor may get any log W that does (selectTop drops it).
  const bool bounded = floors != nullptr && !collision_only;
  const bool collision_bounded = floors != nullptr && collision_only;
  const double ninf = -std::numeric_limits<double>::infinity();
  const double inf = std::numeric_limits<double>::infinity();
  const Hand& hand = *scene_.hand;
  const std::size_t links = static_cast<std::size_t>(hand.description().numLinks());
  // Group by type: experts evaluate batches of one type. Candidates of one type are contiguous
  // in practice, so runs are found in one pass.
  parallelFor(last - first, [&](std::size_t begin, std::size_t end) {
    begin += first;
    end += first;
    // Scratch per block (a block is >= 32 candidates): no allocation per candidate, and no
    // thread-local state outliving the plugins.
    std::vector<Pose> poses, one;
    std::vector<double> values, expert_floors;
    std::vector<char> out;  // bounded mode: known to be below its floor (or rejected by the table)
    poses.reserve((end - begin) * links);
    one.reserve(links);
    values.reserve(end - begin);
    std::size_t i = begin;
    while (i < end) {
      std::size_t j = i;
      while (j < end && grasps[j].type == grasps[i].type) ++j;
      const std::size_t n = j - i;
      const std::size_t type = static_cast<std::size_t>(grasps[i].type);
      if (poses.size() < n * links) poses.resize(n * links);
      for (std::size_t k = 0; k < n; ++k) {
        hand.forwardKinematics(grasps[i + k].wrist, grasps[i + k].joints, one);
        std::copy(one.begin(), one.end(), poses.begin() + static_cast<std::ptrdiff_t>(k * links));
      }
      ExpertBatch batch{grasps[i].type, &grasps[i], n, poses.data(), nullptr, i};
      if (values.size() < n) values.resize(n);
      for (std::size_t k = 0; k < n; ++k) {
        Grasp& g = grasps[i + k];
        if (!collision_only) {
          g.log_contact = 0.0;
          g.log_configuration = 0.0;
          g.table_collision = collidesWithTable(poses.data() + k * links);
        }
        if (selection) g.log_collision = 0.0;
      }
      if (bounded) {
        out.assign(n, 0);
        expert_floors.resize(n);
        for (std::size_t k = 0; k < n; ++k) out[k] = table_rejects[i + k] != 0 && grasps[i + k].table_collision;
      }
      for (std::size_t oi = 0; oi < order_.size(); ++oi) {
        const std::size_t e = order_[oi];
        if (terms_[e] == ExpertTerm::Collision ? !selection : collision_only) continue;
        batch.cache = cache ? cache->experts_[e].get() : nullptr;
        if (reference) {
          prepared_[e]->evaluateReference(batch, values.data());
        } else if (collision_bounded && terms_[e] == ExpertTerm::Collision) {
          // This collision expert's floor: the grasp's floor less its value with the collision
          // terms so far (later ones are <= 0, so they can only lower it further), with a slack
          // for the rounding of the sum in normalised().
          expert_floors.resize(n);
          for (std::size_t k = 0; k < n; ++k) {
            const Grasp& g = grasps[i + k];
            const double rest = normalisedWith(g, g.log_collision);
            const double f = floors[i + k] - rest - 1e-9 * (1.0 + std::abs(floors[i + k]) + std::abs(rest));
            expert_floors[k] = std::isnan(f) ? -std::numeric_limits<double>::infinity() : f;
          }
          prepared_[e]->evaluateAbove(batch, expert_floors.data(), values.data());
        } else if (bounded && prepared_[e]->prunes()) {
          // This expert's floor: the grasp's floor less the exact terms so far and the bounds of
          // the likelihood experts still to come (+inf: already out, nothing to compute).
          double later = 0.0;
          for (std::size_t oj = oi + 1; oj < order_.size(); ++oj)
            if (terms_[order_[oj]] != ExpertTerm::Collision) later += upper_[order_[oj]][type];
          for (std::size_t k = 0; k < n; ++k) {
            const Grasp& g = grasps[i + k];
            const double f = floors[i + k] - (g.log_contact + g.log_configuration) - later;
            expert_floors[k] = out[k] ? inf : (std::isnan(f) ? ninf : f);
          }
          prepared_[e]->evaluateAbove(batch, expert_floors.data(), values.data());
          for (std::size_t k = 0; k < n; ++k)
            if (values[k] < expert_floors[k]) out[k] = 1;
        } else {
          prepared_[e]->evaluate(batch, values.data());
        }
        for (std::size_t k = 0; k < n; ++k) {
          Grasp& g = grasps[i + k];
          switch (terms_[e]) {
            case ExpertTerm::Contact: g.log_contact += values[k]; break;
            case ExpertTerm::Configuration: g.log_configuration += values[k]; break;
            case ExpertTerm::Collision: g.log_collision += values[k]; break;
          }
        }
      }
      for (std::size_t k = 0; k < n; ++k) {
        Grasp& g = grasps[i + k];
        if (!collision_only) {
          g.log_likelihood = g.log_contact + g.log_configuration;  // Eq. 23
          if (bounded && (out[k] || g.log_likelihood < floors[i + k])) g.log_likelihood = ninf;
        }
        if (selection) g.log_normalised = normalised(g);
      }
      i = j;
    }
  });
}

void Objective::evaluateLikelihood(std::vector<Grasp>& grasps) const { evaluate(grasps, Mode::Likelihood); }

bool Objective::differentiable(std::vector<std::string>* missing) const {
  bool all = true;
  for (std::size_t e = 0; e < prepared_.size(); ++e)
    if (terms_[e] != ExpertTerm::Collision && !prepared_[e]->differentiable()) {
      all = false;
      if (missing) missing->push_back(names_[e]);
    }
  return all;
}

void Objective::requireGradient(const std::string& what, const std::string& instead) const {
  std::vector<std::string> missing;
  if (differentiable(&missing)) return;
  std::string list;
  for (const auto& m : missing) list += (list.empty() ? "" : ", ") + m;
  throw InputError(what + " needs the gradient of every expert of Eq. 23, and these give none: " + list + " (" + instead + ")");
}

double Objective::likelihoodGradient(Grasp& g, Cache* cache, std::vector<double>& grad) const {
  requireGradient("Objective::likelihoodGradient", "check Objective::differentiable first");
  {
    std::vector<Grasp> one{g};
    const double ninf = -std::numeric_limits<double>::infinity();
    if (cache) likelihoodAbove(one, {ninf}, {0}, cache);  // no floor, no table rejection: evaluateLikelihood's values
    else evaluate(one, Mode::Likelihood);
    g = one[0];
  }
  const Hand& hand = *scene_.hand;
  const HandDescription& d = hand.description();
  std::vector<Pose> poses;
  hand.forwardKinematics(g.wrist, g.joints, poses);
  std::vector<LinkGradient> links(static_cast<std::size_t>(d.numLinks()));
  grad.assign(6 + static_cast<std::size_t>(d.numJoints()), 0.0);
  double* joint_grad = grad.data() + 6;  // the experts' direct joint terms first
  for (std::size_t e = 0; e < prepared_.size(); ++e) {
    if (terms_[e] == ExpertTerm::Collision) continue;
    ExpertBatch batch{g.type, &g, 1, poses.data(), cache ? cache->experts_[e].get() : nullptr, 0};
    prepared_[e]->addGradient(batch, links.data(), joint_grad);
  }
  // Chain rule (Eq. 22). A world twist (dp, dw) of the wrist moves link l by dp + dw x (p_l -
  // p_wrist) and turns it by dw; a revolute joint j with world axis a through its child link's
  // origin o moves each link below it by a x (p_l - o) dq and turns it by a dq; a prismatic
  // one moves them by a dq.
  Vec3 gp = Vec3::Zero(), gw = Vec3::Zero();
  for (std::size_t l = 0; l < links.size(); ++l) {
    gp += links[l].position;
    gw += links[l].rotation + (poses[l].p - g.wrist.p).cross(links[l].position);
  }
  for (int i = 0; i < 3; ++i) {
    grad[static_cast<std::size_t>(i)] = gp[i];
    grad[3 + static_cast<std::size_t>(i)] = gw[i];
  }
  for (int j = 0; j < d.numJoints(); ++j) {
    const HandJoint& J = d.joints[static_cast<std::size_t>(j)];
    const Pose& child = poses[static_cast<std::size_t>(J.child_link)];
    const Vec3 a = child.q * J.axis;
    double sum = 0.0;
    for (int l : joint_links_[static_cast<std::size_t>(j)]) {
      const LinkGradient& lg = links[static_cast<std::size_t>(l)];
      sum += J.prismatic ? a.dot(lg.position) : a.dot((poses[static_cast<std::size_t>(l)].p - child.p).cross(lg.position) + lg.rotation);
    }
    joint_grad[j] += sum;
  }
  return g.log_likelihood;
}
void Objective::evaluateLikelihoodAbove(std::vector<Grasp>& grasps, const std::vector<double>& floors,
                                        const std::vector<char>& table_rejects) const {
  likelihoodAbove(grasps, floors, table_rejects, nullptr);
}
void Objective::evaluateSelection(std::vector<Grasp>& grasps) const { evaluate(grasps, Mode::Selection); }
void Objective::evaluateSelectionReference(std::vector<Grasp>& grasps) const { evaluate(grasps, Mode::SelectionReference); }

std::unique_ptr<Objective::Cache> Objective::makeCache(std::size_t slots) const {
  auto c = std::make_unique<Cache>();
  c->owner_ = this;
  c->slots_ = slots;
  for (const auto& p : prepared_) c->experts_.push_back(p->makeCache(slots));
  return c;
}

void Objective::evaluateLikelihoodAbove(std::vector<Grasp>& grasps, const std::vector<double>& floors,
                                        const std::vector<char>& table_rejects, Cache& cache) const {
  likelihoodAbove(grasps, floors, table_rejects, &cache);
}

void Objective::likelihoodAbove(std::vector<Grasp>& grasps, const std::vector<double>& floors,
                                const std::vector<char>& table_rejects, Cache* cache) const {
  if (floors.size() != grasps.size() || table_rejects.size() != grasps.size())
    throw InternalError("objective: evaluateLikelihoodAbove needs one floor and one table flag per grasp");
  if (cache && (grasps.size() > cache->slots_ || cache->owner_ != this))
    throw InternalError("objective: the cache has fewer slots than grasps, or is another objective's");
  evaluateRange(grasps, 0, grasps.size(), Mode::Likelihood, floors.data(), table_rejects.data(), cache);
}

std::size_t Objective::selectTop(std::vector<Grasp>& grasps, std::size_t keep) const {
  const std::size_t n = grasps.size();
  keep = std::min(keep, n);
  const double ninf = -std::numeric_limits<double>::infinity();
  // Upper bounds: the normalised value with W = 1 (log W = 0). NaN sorts as -inf.
  std::vector<std::pair<double, std::size_t>> order(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double u = normalisedWith(grasps[i], 0.0);
    order[i] = {std::isnan(u) ? ninf : u, i};
  }
  std::sort(order.begin(), order.end(), [&](const auto& a, const auto& b) {
    if (a.first != b.first) return a.first > b.first;
    return grasps[a.second].id < grasps[b.second].id;
  });
  {
    std::vector<Grasp> sorted;
    sorted.reserve(n);
    for (const auto& o : order) sorted.push_back(std::move(grasps[o.second]));
    grasps = std::move(sorted);
  }
  // Blocks of a size fixed by the counts alone (never by timing or threads), so the grasps
  // evaluated, and hence the result, do not depend on the thread count. Within a block the
  // grasps are grouped by type: experts take one-type batches.
  const std::size_t block = std::max<std::size_t>(512, keep / 8);
  // The keep best exact values so far (a min-heap); `threshold` is the keep-th best once full.
  std::vector<double> best, floors;
  best.reserve(keep + 1);
  double threshold = ninf;
  std::size_t done = 0;
  while (done < n) {
    if (keep > 0 && best.size() == keep && order[done].first < threshold) break;  // sorted: none after can enter
    const std::size_t end = std::min(n, done + block);
    std::stable_sort(grasps.begin() + static_cast<std::ptrdiff_t>(done), grasps.begin() + static_cast<std::ptrdiff_t>(end),
                     [](const Grasp& a, const Grasp& b) { return a.type < b.type; });
    // Once `keep` exact values are known, a grasp whose W puts it below the keep-th best cannot
    // be kept: a collision expert may stop early on it (PreparedExpert::evaluateAbove), and it
    // is ranked out below. The same grasps are kept as with every W exact.
    if (keep > 0 && best.size() == keep) {
      floors.assign(end, threshold);  // indexed like grasps
      evaluateRange(grasps, done, end, Mode::CollisionOnly, floors.data());
    } else {
      evaluateRange(grasps, done, end, Mode::CollisionOnly);
    }
    for (std::size_t i = done; i < end; ++i) {
      if (grasps[i].log_collision > 0.0)
        throw InternalError("objective: a collision expert returned log W = " + std::to_string(grasps[i].log_collision) +
                            " > 0 (W is a penalty, at most 1)");
      if (keep == 0) continue;
      const double v = std::isnan(grasps[i].log_normalised) ? ninf : grasps[i].log_normalised;
      if (best.size() < keep) {
        best.push_back(v);
        std::push_heap(best.begin(), best.end(), std::greater<double>());
      } else if (v > best.front()) {
        std::pop_heap(best.begin(), best.end(), std::greater<double>());
        best.back() = v;
        std::push_heap(best.begin(), best.end(), std::greater<double>());
      }
    }
    if (best.size() == keep && keep > 0) threshold = best.front();
    done = end;
  }
  // Every grasp after `done` is below the threshold, and at least `keep` evaluated ones are at or
  // above it: ranking the evaluated ones is enough.
  grasps.resize(done);
  std::stable_sort(grasps.begin(), grasps.end(), [](const Grasp& a, const Grasp& b) {
    if (a.log_normalised != b.log_normalised) return a.log_normalised > b.log_normalised;
    return a.id < b.id;
  });
  grasps.resize(keep);
  return done;
}

}  // namespace poegrasp
