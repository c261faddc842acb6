// Plugin export of the grasp planner (Sec. 4): the component that ties a hand, the experts and
// the optimiser chain together with the query-density and seeding parameters of Table 1.
#include "poegrasp/hand/hand.hpp"
#include "poegrasp/inference/planner.hpp"
#include "poegrasp/plugin/export.hpp"

namespace {
poegrasp::ParamSchema schema() {
  poegrasp::ParamSchema s;
  s.addRef("hand", poegrasp::ComponentKind::Hand).withDoc("the hand (kinematics and link geometry)");
  s.addRefList("experts", poegrasp::ComponentKind::Expert).withDoc("the product of experts (Eq. 23-25)");
  s.addRefList("optimisers", poegrasp::ComponentKind::Optimiser).withDoc("the optimiser chain, run in order");
  s.addInt("query_kernels", 5000).range(1, 1e6).withDoc("K_Q per query density (Table 1)");
  s.addDouble("query_cutoff", 12.0).range(1, 700)
      .withDoc("query density kernels more than this below their peak (log) are ignored, fast path and reference alike");
  s.addBool("normalised_densities", false)
      .withDoc("query densities as normalised densities (Eq. 21) instead of peak-1 kernels (the original; see docs/inference.md)");
  s.addInt("initial_candidates", 50000).range(1, 1e7).withDoc("seed grasps, total over all grasp types (Table 1)");
  s.addDouble("seed_pilot_fraction", 0.0).range(0, 0.99)
      .withDoc("share of the seeds drawn first, in equal shares, whose selection shares out the rest by type (not in the paper); 0: equal shares (Table 1)");
  s.addDouble("seed_pilot_keep", 0.1).range(1e-6, 1).withDoc("the top fraction of the pilot whose type counts set the shares");
  s.addDouble("seed_floor", 0.25).range(0, 1).withDoc("every type's least share of the seeds after the pilot, as a fraction of an equal share");
  s.addString("bandwidth", "silverman").oneOf({"silverman", "fixed"})
      .withDoc("query density position bandwidth: Silverman's rule (Sec. 4.1) or the contact model's sigma_p");
  s.addDouble("bandwidth_min", 0.002).range(1e-4, 1).withUnit("m")
      .withDoc("floor of the Silverman bandwidth (equal to bandwidth_max: a fixed bandwidth of that value)");
  s.addDouble("bandwidth_max", 0.02).range(1e-4, 1).withUnit("m").withDoc("ceiling of the Silverman bandwidth");
  s.addString("normalisation", "paper").oneOf({"paper", "additive"})
      .withDoc("cross-type normalisation: Eq. 26 or the original's additive penalty");
  s.addDouble("additive_p", 1.4).range(0, 10).withDoc("p of the additive normalisation");
  s.addDouble("table_margin", 0.002).range(0, 0.1).withUnit("m").withDoc("a link vertex this far below the table collides");
  s.addDouble("cluster_position", 0.01).range(0, 1).withUnit("m").withDoc("near-duplicate merge distance of wrists");
  s.addDouble("cluster_angle", 0.2618).range(0, 3.14159266).withUnit("rad").withDoc("near-duplicate merge angle of wrists");
  s.addInt("max_output", 100).range(1, 1e7).withDoc("grasps returned after merging near-duplicates");
  s.addInt("threads", 1).range(1, 256).withDoc("worker threads (results do not depend on it)");
  return s;
}
std::shared_ptr<poegrasp::Component> make(const poegrasp::Params& p, poegrasp::BuildContext& ctx) {
  poegrasp::PlannerOptions o;
  o.query.num_kernels = static_cast<int>(p.getInt("query_kernels"));
  o.query.silverman = p.getString("bandwidth") == "silverman";
  o.query.cutoff = p.getDouble("query_cutoff");
  o.query.sigma_p_min = p.getDouble("bandwidth_min");
  o.query.sigma_p_max = p.getDouble("bandwidth_max");
  if (o.query.sigma_p_max < o.query.sigma_p_min) p.fail("bandwidth_max", "must be >= bandwidth_min");
  o.query.normalised = p.getBool("normalised_densities");
  o.initial_candidates = static_cast<int>(p.getInt("initial_candidates"));
  o.seed_pilot_fraction = p.getDouble("seed_pilot_fraction");
  o.seed_pilot_keep = p.getDouble("seed_pilot_keep");
  o.seed_floor = p.getDouble("seed_floor");
  o.objective.normalisation = p.getString("normalisation") == "paper" ? poegrasp::ObjectiveOptions::Normalisation::Paper
                                                                      : poegrasp::ObjectiveOptions::Normalisation::Additive;
  o.objective.additive_p = p.getDouble("additive_p");
  o.objective.table_margin = p.getDouble("table_margin");
  o.objective.threads = static_cast<int>(p.getInt("threads"));
  o.cluster_position = p.getDouble("cluster_position");
  o.cluster_angle = p.getDouble("cluster_angle");
  o.max_output = static_cast<int>(p.getInt("max_output"));
  auto hand = ctx.get<poegrasp::Hand>(p, "hand");
  auto experts = ctx.getList<poegrasp::Expert>(p, "experts");
  if (experts.empty()) p.fail("experts", "a planner needs at least one expert");
  auto chain = ctx.getList<poegrasp::Optimiser>(p, "optimisers");
  return std::make_shared<poegrasp::Planner>(hand, experts, chain, o);
}
}  // namespace

POEGRASP_EXPORT_COMPONENT(grasp_planner, poegrasp::ComponentKind::Planner,
                          "grasp planner: query densities, seeds, optimiser chain, ranking (Sec. 4)", schema, make);
