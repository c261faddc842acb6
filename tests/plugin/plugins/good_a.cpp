// Test plugin "testplug_good", first source: two components in one translation unit.
#include <sstream>

#include "../test_interfaces.hpp"
#include "poegrasp/plugin/export.hpp"

namespace {

class TestGreeter : public poegrasp::test::Greeter {
 public:
  explicit TestGreeter(const poegrasp::Params& p)
      : greeting_(p.getString("greeting")), times_(static_cast<int>(p.getInt("times"))) {}
  poegrasp::ComponentKind kind() const override { return poegrasp::ComponentKind::Expert; }
  std::string greet() const override {
    std::string s;
    for (int i = 0; i < times_; ++i) s += (i ? " " : "") + greeting_;
    return s;
  }

 private:
  std::string greeting_;
  int times_;
};

class TestHand : public poegrasp::test::Counter {
 public:
  explicit TestHand(int n) : n_(n) {}
  poegrasp::ComponentKind kind() const override { return poegrasp::ComponentKind::Hand; }
  int count() const override { return n_; }

 private:
  int n_;
};

}  // namespace

static poegrasp::ParamSchema greeterSchema() {
  poegrasp::ParamSchema s;
  s.addString("greeting", "hello").oneOf({"hello", "hi", "hey"}).withDoc("what to say");
  s.addInt("times", 1).range(1, 10).withDoc("how often");
  s.addDouble("sigma_p", 0.01).range(0.0, 1.0).withUnit("m").withDoc("position bandwidth");
  s.addDouble("sigma_r", 0.5).atLeast(0.0).withUnit("rad");
  s.addBool("verbose", false);
  s.addPath("mesh", "");
  s.addDoubleList("weights", {1.0, 2.0}).range(0.0, 10.0);
  s.addIntList("counts", {});
  s.addStringList("tags", {});
  return s;
}
static std::shared_ptr<poegrasp::Component> greeterMake(const poegrasp::Params& p, poegrasp::BuildContext&) {
  return std::make_shared<TestGreeter>(p);
}

static poegrasp::ParamSchema handSchema() {
  poegrasp::ParamSchema s;
  s.addInt("fingers", 5).range(1, 5);
  return s;
}
static std::shared_ptr<poegrasp::Component> handMake(const poegrasp::Params& p, poegrasp::BuildContext&) {
  return std::make_shared<TestHand>(static_cast<int>(p.getInt("fingers")));
}

POEGRASP_EXPORT_COMPONENT(test_greeter, poegrasp::ComponentKind::Expert, "Says hello (test plugin)", greeterSchema,
                          greeterMake);
POEGRASP_EXPORT_COMPONENT(test_hand, poegrasp::ComponentKind::Hand, "A hand that only counts its fingers (test)",
                          handSchema, handMake);
