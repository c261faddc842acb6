// Plugin export of the Ceres local refinement.
#include "ceres_refinement.hpp"
#include "poegrasp/plugin/export.hpp"

namespace {
poegrasp::ParamSchema schema() {
  poegrasp::ParamSchema s;
  s.addInt("max_iterations", 20).range(1, 10000).withDoc("trust-region iterations per candidate");
  s.addInt("max_candidates", 0).range(0, 1e9).withDoc("refine only the best N candidates (0: all)");
  s.addDouble("margin", 100.0).range(1e-6, 1e6).withDoc("M - log L(start) of the residual sqrt(2 (M - log L))");
  s.addDouble("relative_step", 1e-4).range(1e-9, 0.1).withDoc("numeric differentiation step");
  s.addString("derivatives", "numeric").oneOf({"numeric", "analytic"}).withDoc("the Jacobian: central differences, or the experts' analytic gradient");
  s.addDouble("position_bound", 0.01).range(1e-6, 0.1).withUnit("m").withDoc("largest wrist move per axis");
  s.addDouble("rotation_bound", 0.2).range(1e-6, 3.14159).withUnit("rad").withDoc("largest wrist turn per axis");
  return s;
}
std::shared_ptr<poegrasp::Component> make(const poegrasp::Params& p, poegrasp::BuildContext&) {
  poegrasp::optimisers::CeresRefinementOptions o;
  o.max_iterations = static_cast<int>(p.getInt("max_iterations"));
  o.max_candidates = static_cast<int>(p.getInt("max_candidates"));
  o.margin = p.getDouble("margin");
  o.relative_step = p.getDouble("relative_step");
  o.analytic = p.getString("derivatives") == "analytic";
  o.bounds.position = p.getDouble("position_bound");
  o.bounds.rotation = p.getDouble("rotation_bound");
  return std::make_shared<poegrasp::optimisers::CeresRefinement>(o);
}
}  // namespace

POEGRASP_EXPORT_COMPONENT(ceres_refinement, poegrasp::ComponentKind::Optimiser,
                          "local refinement of each candidate with Ceres (negative log of Eq. 23 as residual)", schema, make);
