// Plugin export of the configuration expert (Eq. 16).
#include "configuration_expert.hpp"
#include "poegrasp/plugin/export.hpp"

namespace {
poegrasp::ParamSchema schema() { return poegrasp::ParamSchema(); }
std::shared_ptr<poegrasp::Component> make(const poegrasp::Params&, poegrasp::BuildContext&) {
  return std::make_shared<poegrasp::experts::ConfigurationExpert>();
}
}  // namespace

POEGRASP_EXPORT_COMPONENT(configuration_expert, poegrasp::ComponentKind::Expert,
                          "hand configuration expert: C(h_c) of Eq. 16", schema, make);
