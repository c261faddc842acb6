// Plugin export of the enclosure expert (not one of the paper's: enclosure_expert.hpp).
#include "enclosure_expert.hpp"
#include "poegrasp/plugin/export.hpp"

namespace {
poegrasp::ParamSchema schema() {
  poegrasp::ParamSchema s;
  const poegrasp::experts::EnclosureExpertOptions d;
  s.addDouble("weight", d.weight).range(0, 1e4)
      .withDoc("log value = -weight c, c in [0, 1] the share of the demonstration's contact links the squeeze leaves untouched");
  s.addString("stage", "selection")
      .oneOf({"selection", "annealing"})
      .withDoc("selection: with the collision term at selection steps and in the ranking; annealing: a factor of Eq. 23 at every step");
  s.addDouble("squeeze_factor", d.squeeze_factor).range(0, 10).withDoc("the squeeze's target: q_grasp + factor (q_grasp - q_pregrasp)");
  s.addInt("sweep_steps", d.sweep_steps).range(1, 100).withDoc("steps of the kinematic squeeze on the cloud");
  s.addDouble("contact_distance", d.contact_distance).range(0, 0.05).withUnit("m")
      .withDoc("a link this near the seen surface at the grasp pose touches it");
  s.addDouble("cell", d.cell).range(1e-4, 0.05).withUnit("m").withDoc("cell of the nearest-point grid");
  s.addDouble("search_radius", d.search_radius).range(1e-4, 0.05).withUnit("m")
      .withDoc("surface farther than this from a link point is not seen");
  s.addStringList("required_links", d.required_links)
      .withDoc("link names of which at least one must touch in the squeeze (for example the thumb's); [] for none");
  s.addDouble("required_weight", d.required_weight).range(0, 1e4)
      .withDoc("where none of required_links touches, the log value loses this much more");
  return s;
}
std::shared_ptr<poegrasp::Component> make(const poegrasp::Params& p, poegrasp::BuildContext&) {
  poegrasp::experts::EnclosureExpertOptions o;
  o.weight = p.getDouble("weight");
  o.stage = p.getString("stage") == "annealing" ? poegrasp::experts::EnclosureExpertOptions::Stage::Annealing
                                                : poegrasp::experts::EnclosureExpertOptions::Stage::Selection;
  o.squeeze_factor = p.getDouble("squeeze_factor");
  o.sweep_steps = static_cast<int>(p.getInt("sweep_steps"));
  o.contact_distance = p.getDouble("contact_distance");
  o.cell = p.getDouble("cell");
  o.search_radius = p.getDouble("search_radius");
  o.required_links = p.getStringList("required_links");
  o.required_weight = p.getDouble("required_weight");
  return std::make_shared<poegrasp::experts::EnclosureExpert>(o);
}
}  // namespace

POEGRASP_EXPORT_COMPONENT(enclosure_expert, poegrasp::ComponentKind::Expert,
                          "enclosure expert: a kinematic squeeze on the cloud; the demonstration's contact links it closes onto "
                          "the surface (not in the paper)",
                          schema, make);
