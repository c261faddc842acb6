// Test plugin "testplug_throwing": factories that fail in every way a plugin can.
#include <stdexcept>

#include "poegrasp/core/error.hpp"
#include "poegrasp/plugin/export.hpp"

namespace {
class Nothing : public poegrasp::Component {
 public:
  poegrasp::ComponentKind kind() const override { return poegrasp::ComponentKind::Expert; }
};
}  // namespace

static poegrasp::ParamSchema schema() {
  poegrasp::ParamSchema s;
  s.addDouble("limit", 1.0);
  return s;
}
static std::shared_ptr<poegrasp::Component> makeRuntime(const poegrasp::Params&, poegrasp::BuildContext&) {
  throw std::runtime_error("boom");
}
static std::shared_ptr<poegrasp::Component> makeInput(const poegrasp::Params&, poegrasp::BuildContext&) {
  throw poegrasp::InputError("cannot read model.json");
}
static std::shared_ptr<poegrasp::Component> makeConfig(const poegrasp::Params& p, poegrasp::BuildContext&) {
  p.fail("limit", "must be smaller than the other limit");
}
static std::shared_ptr<poegrasp::Component> makeInt(const poegrasp::Params&, poegrasp::BuildContext&) { throw 42; }
static std::shared_ptr<poegrasp::Component> makeNull(const poegrasp::Params&, poegrasp::BuildContext&) {
  return nullptr;
}
static std::shared_ptr<poegrasp::Component> makeWrongKind(const poegrasp::Params&, poegrasp::BuildContext&) {
  return std::make_shared<Nothing>();  // an expert, declared a hand below
}
static std::shared_ptr<poegrasp::Component> makeBadGet(const poegrasp::Params& p, poegrasp::BuildContext&) {
  (void)p.getInt("limit");  // declared a double: a plugin bug, InternalError
  return std::make_shared<Nothing>();
}

POEGRASP_EXPORT_COMPONENT(test_throws_runtime, poegrasp::ComponentKind::Expert, "throws std::runtime_error", schema, makeRuntime);
POEGRASP_EXPORT_COMPONENT(test_throws_input, poegrasp::ComponentKind::Expert, "throws InputError", schema, makeInput);
POEGRASP_EXPORT_COMPONENT(test_throws_config, poegrasp::ComponentKind::Expert, "Params::fail", schema, makeConfig);
POEGRASP_EXPORT_COMPONENT(test_throws_int, poegrasp::ComponentKind::Expert, "throws an int", schema, makeInt);
POEGRASP_EXPORT_COMPONENT(test_returns_null, poegrasp::ComponentKind::Expert, "returns nullptr", schema, makeNull);
POEGRASP_EXPORT_COMPONENT(test_wrong_kind, poegrasp::ComponentKind::Hand, "makes an expert", schema, makeWrongKind);
POEGRASP_EXPORT_COMPONENT(test_bad_get, poegrasp::ComponentKind::Expert, "reads a double as int", schema, makeBadGet);
