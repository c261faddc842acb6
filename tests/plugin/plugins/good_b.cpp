// Test plugin "testplug_good", second source: a component that refers to others (BuildContext),
// and an expert that implements no test interface (for the wrong-type error).
#include "../test_interfaces.hpp"
#include "poegrasp/plugin/export.hpp"

namespace {

class TestPair : public poegrasp::test::Pair {
 public:
  TestPair(std::shared_ptr<const poegrasp::test::Greeter> g, std::shared_ptr<const poegrasp::test::Counter> h,
           std::vector<std::shared_ptr<const poegrasp::Component>> o)
      : g_(std::move(g)), h_(std::move(h)), o_(std::move(o)) {}
  poegrasp::ComponentKind kind() const override { return poegrasp::ComponentKind::Optimiser; }
  std::shared_ptr<const poegrasp::test::Greeter> first() const override { return g_; }
  std::shared_ptr<const poegrasp::test::Counter> hand() const override { return h_; }
  std::vector<std::shared_ptr<const poegrasp::Component>> others() const override { return o_; }

 private:
  std::shared_ptr<const poegrasp::test::Greeter> g_;
  std::shared_ptr<const poegrasp::test::Counter> h_;
  std::vector<std::shared_ptr<const poegrasp::Component>> o_;
};

class PlainExpert : public poegrasp::Component {
 public:
  poegrasp::ComponentKind kind() const override { return poegrasp::ComponentKind::Expert; }
};

}  // namespace

static poegrasp::ParamSchema pairSchema() {
  poegrasp::ParamSchema s;
  s.addRef("first", poegrasp::ComponentKind::Expert).withDoc("the greeter");
  s.addOptionalRef("hand", poegrasp::ComponentKind::Hand);
  s.addRefList("others");
  return s;
}
static std::shared_ptr<poegrasp::Component> pairMake(const poegrasp::Params& p, poegrasp::BuildContext& ctx) {
  return std::make_shared<TestPair>(ctx.get<poegrasp::test::Greeter>(p, "first"),
                                    ctx.getOptional<poegrasp::test::Counter>(p, "hand"),
                                    ctx.getList<poegrasp::Component>(p, "others"));
}

static poegrasp::ParamSchema plainSchema() { return {}; }
static std::shared_ptr<poegrasp::Component> plainMake(const poegrasp::Params&, poegrasp::BuildContext&) {
  return std::make_shared<PlainExpert>();
}

POEGRASP_EXPORT_COMPONENT(test_pair, poegrasp::ComponentKind::Optimiser, "Refers to a greeter and a hand (test)",
                          pairSchema, pairMake);
POEGRASP_EXPORT_COMPONENT(test_plain_expert, poegrasp::ComponentKind::Expert, "An expert with no interface (test)",
                          plainSchema, plainMake);
