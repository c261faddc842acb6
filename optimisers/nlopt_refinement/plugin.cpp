// Plugin export of the NLopt local refinement.
#include "nlopt_refinement.hpp"
#include "poegrasp/plugin/export.hpp"

namespace {
poegrasp::ParamSchema schema() {
  poegrasp::ParamSchema s;
  s.addString("algorithm", "bobyqa")
      .oneOf({"bobyqa", "cobyla", "neldermead", "sbplx", "lbfgs", "slsqp", "mma", "ccsaq"})
      .withDoc("NLopt algorithm: derivative-free (bobyqa, cobyla, neldermead, sbplx) or with the experts' analytic gradients (lbfgs, slsqp, mma, ccsaq)");
  s.addInt("max_evaluations", 200).range(1, 1e6).withDoc("evaluations of Eq. 23 per candidate");
  s.addInt("max_candidates", 0).range(0, 1e9).withDoc("refine only the best N candidates (0: all)");
  s.addDouble("xtol", 1e-5).range(1e-12, 1).withDoc("relative tolerance on x");
  s.addDouble("initial_step_position", 0.0).range(0, 0.1).withUnit("m").withDoc("first wrist step (0: NLopt's default, a quarter of the box)");
  s.addDouble("initial_step_rotation", 0.0).range(0, 3.14159).withUnit("rad").withDoc("first wrist turn (0: NLopt's default)");
  s.addDouble("initial_step_joint", 0.0).range(0, 3.14159).withUnit("rad").withDoc("first joint step (0: NLopt's default, a quarter of the joint's range)");
  s.addString("variables", "all").oneOf({"all", "wrist", "joints"}).withDoc("what moves: the wrist and the joints, the wrist only, or the joints only");
  s.addDouble("position_bound", 0.01).range(1e-6, 0.1).withUnit("m").withDoc("largest wrist move per axis");
  s.addDouble("rotation_bound", 0.2).range(1e-6, 3.14159).withUnit("rad").withDoc("largest wrist turn per axis");
  return s;
}
std::shared_ptr<poegrasp::Component> make(const poegrasp::Params& p, poegrasp::BuildContext&) {
  poegrasp::optimisers::NloptRefinementOptions o;
  o.algorithm = p.getString("algorithm");
  o.max_evaluations = static_cast<int>(p.getInt("max_evaluations"));
  o.max_candidates = static_cast<int>(p.getInt("max_candidates"));
  o.xtol = p.getDouble("xtol");
  o.initial_step_position = p.getDouble("initial_step_position");
  o.initial_step_rotation = p.getDouble("initial_step_rotation");
  o.initial_step_joint = p.getDouble("initial_step_joint");
  o.variables = p.getString("variables");
  o.bounds.position = p.getDouble("position_bound");
  o.bounds.rotation = p.getDouble("rotation_bound");
  return std::make_shared<poegrasp::optimisers::NloptRefinement>(o);
}
}  // namespace

POEGRASP_EXPORT_COMPONENT(nlopt_refinement, poegrasp::ComponentKind::Optimiser,
                          "local refinement of each candidate with NLopt (Eq. 23), derivative-free or with analytic gradients", schema, make);
