// Test plugin "testplug_bad_abi": built with POEGRASP_ABI_STAMP_TEST_API_VERSION=999, so its stamp
// claims API 999 and the host must refuse it before calling anything in it.
#include <cstdlib>

#include "poegrasp/plugin/export.hpp"

static poegrasp::ParamSchema schema() {
  std::abort();  // never called: the stamp check comes first
}
static std::shared_ptr<poegrasp::Component> make(const poegrasp::Params&, poegrasp::BuildContext&) { std::abort(); }

POEGRASP_EXPORT_COMPONENT(test_bad_abi, poegrasp::ComponentKind::Expert, "never loaded", schema, make);
