// Plugin export of Alg. 2's selection step alone (Eq. 24-26).
#include "poegrasp/plugin/export.hpp"
#include "selection.hpp"

namespace {
poegrasp::ParamSchema schema() {
  poegrasp::ParamSchema s;
  s.addDouble("keep_fraction", 0.1).range(1e-6, 1).withDoc("p of Alg. 2: the share of the candidates kept, ranked by Eq. 26");
  return s;
}
std::shared_ptr<poegrasp::Component> make(const poegrasp::Params& p, poegrasp::BuildContext&) {
  poegrasp::optimisers::SelectionOptions o;
  o.keep_fraction = p.getDouble("keep_fraction");
  return std::make_shared<poegrasp::optimisers::Selection>(o);
}
}  // namespace

POEGRASP_EXPORT_COMPONENT(selection, poegrasp::ComponentKind::Optimiser,
                          "a selection step of Alg. 2 alone: Eq. 23 of every candidate, the best keep_fraction by Eq. 26 kept", schema, make);
