#include "poegrasp/inference/planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "poegrasp/core/error.hpp"
#include "poegrasp/core/parallel.hpp"
#include "poegrasp/core/interrupt.hpp"
#include "poegrasp/core/log.hpp"
#include "poegrasp/inference/approach.hpp"

namespace poegrasp {

using Clock = std::chrono::steady_clock;
static double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

void PlannerOptions::validate() const {
  query.validate();
  objective.validate();
  if (initial_candidates < 1 || initial_candidates > 10000000) throw InputError("planner 'initial_candidates': must be in [1, 1e7]");
  if (!(cluster_position >= 0)) throw InputError("planner 'cluster_position': must be >= 0 m");
  if (!(cluster_angle >= 0 && cluster_angle <= M_PI)) throw InputError("planner 'cluster_angle': must be in [0, pi] rad");
  if (max_output < 1) throw InputError("planner 'max_output': must be >= 1");
  if (!(seed_pilot_fraction >= 0 && seed_pilot_fraction < 1)) throw InputError("planner 'seed_pilot_fraction': must be in [0, 1)");
  if (!(seed_pilot_keep > 0 && seed_pilot_keep <= 1)) throw InputError("planner 'seed_pilot_keep': must be in (0, 1]");
  if (!(seed_floor >= 0 && seed_floor <= 1)) throw InputError("planner 'seed_floor': must be in [0, 1]");
}

Planner::Planner(std::shared_ptr<const Hand> hand, std::vector<std::shared_ptr<const Expert>> experts,
                 std::vector<std::shared_ptr<const Optimiser>> chain, PlannerOptions options)
    : hand_(std::move(hand)), experts_(std::move(experts)), chain_(std::move(chain)), options_(std::move(options)) {
  options_.validate();
  if (!hand_) throw InputError("planner: no hand");
}

PlanningScene Planner::buildScene(std::shared_ptr<const ModelFile> model, const FeatureCloud& features,
                                  std::uint64_t seed) const {
  if (features.empty()) throw InputError("planner: the object cloud has no surface features");
  PlanningScene scene;
  scene.hand = hand_;
  scene.model = model;
  scene.features = features;
  scene.threads = std::max(1, options_.objective.threads);
  scene.densities.resize(model->types.size());
  // One job per (type, contact model); each density has its own seed, so the result does not
  // depend on how jobs are spread over threads.
  std::vector<std::pair<std::size_t, std::size_t>> jobs;
  for (std::size_t g = 0; g < model->types.size(); ++g) {
    scene.densities[g].resize(model->types[g].contacts.size());
    for (std::size_t i = 0; i < model->types[g].contacts.size(); ++i) jobs.emplace_back(g, i);
  }
  // The costliest first (Alg. 1 scans the contact model's kernels for each of its K_Q samples),
  // so the last claims are short and the threads finish together. A stable sort: the order of
  // ties does not depend on anything but the model.
  std::stable_sort(jobs.begin(), jobs.end(), [&](const auto& x, const auto& y) {
    return model->types[x.first].contacts[x.second].kernels().size() >
           model->types[y.first].contacts[y.second].kernels().size();
  });
  // One density per claim (2-10 ms each with one view; Objective::parallelFor's blocks of >= 32
  // would keep the ~50 of a plan on one thread). Each job writes only its own slot, so the scene
  // is identical for any thread count (test_fast_paths).
  parallelBlocks(static_cast<std::size_t>(std::max(1, options_.objective.threads)), jobs.size(), 1,
                 [&](std::size_t b, std::size_t e) {
                   for (std::size_t k = b; k < e; ++k) {
                     const auto [g, i] = jobs[k];
                     scene.densities[g][i] = buildQueryDensity(model->types[g].contacts[i], features, options_.query,
                                                               seed ^ (0x9E3779B97F4A7C15ULL * (g * 1000 + i + 1)));
                   }
                 });
  return scene;
}

// The types that can be seeded: those with at least one contact model.
static std::vector<int> seedableTypes(const PlanningScene& scene) {
  std::vector<int> types;
  for (int g = 0; g < scene.numTypes(); ++g)
    if (!scene.densities[static_cast<std::size_t>(g)].empty()) types.push_back(g);
  if (types.empty()) throw InputError("planner: the model has no grasp type with a contact model");
  return types;
}

std::vector<Grasp> Planner::seedGrasps(const PlanningScene& scene, int total, std::uint64_t seed) const {
  const std::vector<int> types = seedableTypes(scene);
  const std::size_t per_type = std::max<std::size_t>(1, static_cast<std::size_t>(total) / types.size());
  std::vector<std::size_t> counts(static_cast<std::size_t>(scene.numTypes()), 0);
  for (int g : types) counts[static_cast<std::size_t>(g)] = per_type;
  return seedGrasps(scene, counts, seed, 0);
}

std::vector<Grasp> Planner::seedGrasps(const PlanningScene& scene, const std::vector<std::size_t>& counts,
                                       std::uint64_t seed, std::size_t first_id) const {
  if (counts.size() != static_cast<std::size_t>(scene.numTypes()))
    throw InternalError("planner: seed counts for " + std::to_string(counts.size()) + " types, the scene has " +
                        std::to_string(scene.numTypes()));
  // type_of[k]: the type of seed k, types in order, so equal counts give seedGrasps(total)'s list.
  std::vector<int> type_of;
  for (std::size_t g = 0; g < counts.size(); ++g) {
    if (counts[g] > 0 && scene.densities[g].empty())
      throw InternalError("planner: seeds asked of grasp type " + std::to_string(g) + ", which has no contact model");
    type_of.insert(type_of.end(), counts[g], static_cast<int>(g));
  }
  std::vector<Grasp> out(type_of.size());
  const Hand& hand = *hand_;
  Objective runner(scene, {}, options_.objective);
  runner.parallelFor(out.size(), [&](std::size_t b, std::size_t e) {
    std::vector<Pose> poses, world;
    for (std::size_t k = b; k < e; ++k) {
      const int g = type_of[k];
      const auto& dens = scene.densities[static_cast<std::size_t>(g)];
      Grasp& grasp = out[k];
      grasp.type = g;
      grasp.id = first_id + k;
      Rng rng(seed, first_id + k);
      // The table is known (z = table_height): a seed through it is drawn again (up to 50
      // times), so that the final list keeps Table 1's candidate counts off the table.
      for (int attempt = 0; attempt < 50; ++attempt) {
        const std::size_t i = rng.index(dens.size());  // a link uniformly (Sec. 4.2)
        grasp.seed_link = dens[i].link();
        const Pose s = dens[i].sample(rng);
        grasp.joints = hand.clampAndCouple(scene.model->types[static_cast<std::size_t>(g)].configuration.sample(rng));
        hand.forwardKinematics(Pose::identity(), grasp.joints, poses);
        // wrist o T_link = s  =>  wrist = s o T_link^-1
        grasp.wrist = s * poses[static_cast<std::size_t>(grasp.seed_link)].inverse();
        // The links in the world, for the table test, as wrist o T_link: a second forward
        // kinematics from the wrist would cost twice as much, and it was most of this loop.
        world.resize(poses.size());
        for (std::size_t l = 0; l < poses.size(); ++l) world[l] = grasp.wrist * poses[l];
        if (!runner.collidesWithTable(world.data())) break;
      }
    }
  });
  return out;
}

// Whole counts for the types' real-valued wants (summing to `total`): each its floor, then one
// more for the largest remainders (ties to the earlier type), so the counts add up to `total`
// exactly and depend on nothing but the wants.
static std::vector<std::size_t> apportion(const std::vector<double>& want, const std::vector<int>& types, std::size_t total) {
  std::vector<std::size_t> counts(want.size(), 0);
  std::size_t given = 0;
  for (int g : types) {
    counts[static_cast<std::size_t>(g)] = static_cast<std::size_t>(std::floor(want[static_cast<std::size_t>(g)]));
    given += counts[static_cast<std::size_t>(g)];
  }
  std::vector<int> by_remainder = types;
  auto remainder = [&](int g) { return want[static_cast<std::size_t>(g)] - std::floor(want[static_cast<std::size_t>(g)]); };
  std::stable_sort(by_remainder.begin(), by_remainder.end(), [&](int a, int b) { return remainder(a) > remainder(b); });
  for (std::size_t i = 0; given < total && !by_remainder.empty(); ++i, ++given)
    ++counts[static_cast<std::size_t>(by_remainder[i % by_remainder.size()])];
  return counts;
}

std::vector<Grasp> Planner::initialCandidates(const PlanningScene& scene, const Objective& objective,
                                              std::uint64_t seed) const {
  const int pilot = static_cast<int>(std::lround(options_.seed_pilot_fraction * options_.initial_candidates));
  if (pilot <= 0) return seedGrasps(scene, options_.initial_candidates, seed);
  // The pilot: equal shares, then a selection step of Alg. 2 (Eq. 24-26, the collision expert
  // where it can change what is kept) on a copy. Types whose seeds rarely survive a selection
  // rarely reach the final top either, so the rest of the budget goes where the first selection
  // would keep it; the floor keeps every type explored (the second-best type's grasp is used).
  const std::vector<int> types = seedableTypes(scene);
  std::vector<Grasp> grasps = seedGrasps(scene, pilot, seed);
  // At least one seed per type: a pilot of tiny budgets may be all there is.
  if (grasps.size() >= static_cast<std::size_t>(options_.initial_candidates)) return grasps;
  // Evaluated on a copy: an optimiser takes its candidates as poses and evaluates them itself,
  // so the pilot's seeds are evaluated twice (a tenth to a fifth of the seeds, where used).
  std::vector<Grasp> kept = grasps;
  objective.evaluateLikelihood(kept);
  const std::size_t keep = std::max<std::size_t>(1, static_cast<std::size_t>(std::ceil(options_.seed_pilot_keep * kept.size())));
  objective.selectTop(kept, keep);
  // Each type's count among the kept (all types alike if nothing was ranked).
  std::vector<double> share(static_cast<std::size_t>(scene.numTypes()), 0.0);
  for (const Grasp& g : kept) share[static_cast<std::size_t>(g.type)] += 1.0;
  double counted = static_cast<double>(kept.size());
  if (kept.empty()) {
    for (int g : types) share[static_cast<std::size_t>(g)] = 1.0;
    counted = static_cast<double>(types.size());
  }
  // Each type: the floor, plus its share of what is left above the floors.
  const std::size_t rest = static_cast<std::size_t>(options_.initial_candidates) - grasps.size();
  const double floor_each = options_.seed_floor * static_cast<double>(rest) / static_cast<double>(types.size());
  const double above = static_cast<double>(rest) - floor_each * static_cast<double>(types.size());
  std::vector<double> want(share.size(), 0.0);
  for (int g : types) want[static_cast<std::size_t>(g)] = floor_each + above * share[static_cast<std::size_t>(g)] / counted;
  const std::vector<std::size_t> counts = apportion(want, types, rest);
  std::vector<Grasp> more = seedGrasps(scene, counts, seed ^ 0x94D049BB133111EBULL, grasps.size());
  grasps.insert(grasps.end(), std::make_move_iterator(more.begin()), std::make_move_iterator(more.end()));
  return grasps;
}

std::vector<Waypoint> Planner::approachPath(const GraspTypeModel& type, const Grasp& g) const {
  return transferredApproach(*hand_, type, g);
}

std::vector<Grasp> clusterGrasps(const std::vector<Grasp>& ranked, double position, double angle, std::size_t max_output) {
  std::vector<Grasp> kept;
  for (const Grasp& g : ranked) {
    bool duplicate = false;
    for (const Grasp& k : kept)
      if (k.type == g.type && (k.wrist.p - g.wrist.p).norm() < position && quatAngle(k.wrist.q, g.wrist.q) < angle) {
        duplicate = true;
        break;
      }
    if (!duplicate) kept.push_back(g);
    if (kept.size() >= max_output) break;
  }
  return kept;
}

PlanResult Planner::plan(std::shared_ptr<const ModelFile> model, const FeatureCloud& features, std::uint64_t seed) const {
  const auto t0 = Clock::now();
  if (!model || model->types.empty()) throw InputError("planner: the model has no grasp types");
  PlanResult result;
  log::info("query densities: " + std::to_string(model->types.size()) + " grasp types, K_Q = " +
            std::to_string(options_.query.num_kernels));
  const PlanningScene scene = buildScene(model, features, seed);
  for (const auto& t : scene.densities) {
    std::vector<double> sums;
    for (const auto& d : t) sums.push_back(d.rawWeightSum());
    result.density_weight_sums.push_back(sums);
  }
  result.seconds_query = since(t0);
  const auto t1 = Clock::now();
  const Objective objective(scene, experts_, options_.objective);
  const double prepared_s = since(t1);
  const auto t_seeds = Clock::now();
  std::vector<Grasp> grasps = initialCandidates(scene, objective, seed ^ 0x2545F4914F6CDD1DULL);
  result.seeds_per_type.assign(static_cast<std::size_t>(scene.numTypes()), 0);
  for (const Grasp& g : grasps) ++result.seeds_per_type[static_cast<std::size_t>(g.type)];
  std::string per_type;
  for (std::size_t g = 0; g < result.seeds_per_type.size(); ++g)
    per_type += (g ? ", " : "") + model->types[g].name + " " + std::to_string(result.seeds_per_type[g]);
  log::info("optimising " + std::to_string(grasps.size()) + " seed grasps (" + per_type + "; experts prepared in " +
            std::to_string(prepared_s) + " s, seeds drawn in " + std::to_string(since(t_seeds)) + " s" +
            (options_.seed_pilot_fraction > 0 ? ", a pilot's share included" : "") + ")");
  std::uint64_t stage_seed = seed;
  for (const auto& opt : chain_) {
    interrupt::throwIfRequested();
    stage_seed = stage_seed * 6364136223846793005ULL + 1442695040888963407ULL;
    result.stages.push_back(opt->optimise(objective, grasps, stage_seed));
    const OptimiserReport& r = result.stages.back();
    log::info(r.name + ": " + std::to_string(r.seconds) + " s, " + std::to_string(r.evaluations) + " evaluations of Eq. 23, " +
              std::to_string(r.candidates_in) + " -> " + std::to_string(r.candidates_out) + " candidates");
  }
  // Final ranking (Alg. 2's last line): Eq. 26 with the collision expert.
  objective.evaluateSelection(grasps);
  std::stable_sort(grasps.begin(), grasps.end(), [](const Grasp& a, const Grasp& b) {
    if (a.log_normalised != b.log_normalised) return a.log_normalised > b.log_normalised;
    return a.id < b.id;
  });
  result.candidates_final = grasps.size();
  std::vector<Grasp> free;
  for (const Grasp& g : grasps)
    if (!g.table_collision) free.push_back(g);
  result.candidates_collision_free = free.size();
  result.seconds_optimisation = since(t1);
  for (const Grasp& g : clusterGrasps(free, options_.cluster_position, options_.cluster_angle,
                                      static_cast<std::size_t>(options_.max_output))) {
    const GraspTypeModel& type = model->types[static_cast<std::size_t>(g.type)];
    result.grasps.push_back(PlannedGrasp{g, type.name, approachPath(type, g)});
  }
  result.seconds_total = since(t0);
  return result;
}

}  // namespace poegrasp
