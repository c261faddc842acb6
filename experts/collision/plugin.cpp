// Plugin export of the soft collision expert (Eq. 24-25).
#include "collision_expert.hpp"
#include "poegrasp/plugin/export.hpp"

namespace {
poegrasp::ParamSchema schema() {
  poegrasp::ParamSchema s;
  s.addDouble("rate", 100.0).range(0, 1000).withUnit("1/m").withDoc("log W = -(exp(rate * depth) - 1)");
  s.addDouble("search_radius", 0.02).range(1e-4, 0.1).withUnit("m").withDoc("nearest-feature radius of the inside test");
  s.addInt("max_points", 15000).range(100, 1e7).withDoc("object points used (evenly subsampled above this)");
  const poegrasp::experts::CollisionExpertOptions d;
  s.addDoubleList("approach_points", d.approach_points)
      .withDoc("approach-path checks: fractions of the path from the grasp (0) to the pre-grasp (1); [] checks the grasp only");
  s.addDoubleList("approach_weights", d.approach_weights).withDoc("weight of each approach check");
  s.addDoubleList("approach_inflation", d.approach_inflation).withUnit("m").withDoc("link inflation at each approach check");
  s.addBool("points_in_links", d.points_in_links)
      .withDoc("also count cloud points inside a link, as deep as their distance to its nearest face");
  s.addString("penetration", "deepest")
      .oneOf({"deepest", "point_sum"})
      .withDoc("deepest: e^{rate d} - 1 of the deepest penetration per check (the paper); point_sum: summed over "
               "every cloud point inside a link (the original implementation)");
  s.addDouble("pregrasp_limit", d.pregrasp_limit).range(0, 0.05).withUnit("m")
      .withDoc("a pre-grasp deeper than this in the cloud or the table is unreachable: log W -= 1000 (0: off)");
  return s;
}
std::shared_ptr<poegrasp::Component> make(const poegrasp::Params& p, poegrasp::BuildContext&) {
  poegrasp::experts::CollisionExpertOptions o;
  o.rate = p.getDouble("rate");
  o.search_radius = p.getDouble("search_radius");
  o.max_points = static_cast<int>(p.getInt("max_points"));
  o.approach_points = p.getDoubleList("approach_points");
  o.approach_weights = p.getDoubleList("approach_weights");
  o.approach_inflation = p.getDoubleList("approach_inflation");
  o.points_in_links = p.getBool("points_in_links");
  o.pregrasp_limit = p.getDouble("pregrasp_limit");
  o.penetration = p.getString("penetration") == "point_sum" ? poegrasp::experts::CollisionExpertOptions::Penetration::PointSum
                                                            : poegrasp::experts::CollisionExpertOptions::Penetration::Deepest;
  return std::make_shared<poegrasp::experts::CollisionExpert>(o);
}
}  // namespace

POEGRASP_EXPORT_COMPONENT(collision_expert, poegrasp::ComponentKind::Expert,
                          "soft collision expert: exponential in the deepest penetration through the cloud (Eq. 24-25)",
                          schema, make);
