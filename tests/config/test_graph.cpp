// The config graph with the test plugins: strict loading (each error names file, line and key
// path), references, overrides, instantiation with shared references and the resolved config.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "../plugin/test_interfaces.hpp"
#include "poegrasp/config/graph.hpp"
#include "poegrasp/core/error.hpp"

using namespace poegrasp;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

namespace {

const PluginHost& host() {
  static const PluginHost h(PluginSearchPath{{POEGRASP_TEST_PLUGIN_DIR}, false, false});
  return h;
}

ComponentGraph load(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  return ComponentGraph::loadString(yaml, "g.yaml", host(), overrides, "/cfg");
}

std::string errorOf(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  try {
    load(yaml, overrides);
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ConfigError for:\n" << yaml;
  return "";
}

const std::string kGood = R"(poegrasp_config: 1
components:
  hello:
    class: test_greeter
    params:
      greeting: hey
      times: 3
      sigma_p: 0.02
      mesh: meshes/mug.stl
  hand:
    class: test_hand
  pair_a:
    class: test_pair
    params:
      first: "@hello"
      hand: "@hand"
      others: ["@hand", "@hello"]
  pair_b:
    class: test_pair
    params: {first: "@hello"}
)";

}  // namespace

TEST(ComponentGraph, LoadsValidatesAndInstantiatesWithSharedReferences) {
  const ComponentGraph g = load(kGood);
  EXPECT_EQ(g.names(), (std::vector<std::string>{"hello", "hand", "pair_a", "pair_b"}));
  EXPECT_EQ(g.className("pair_a"), "test_pair");
  EXPECT_EQ(g.kind("hand"), ComponentKind::Hand);
  EXPECT_EQ(g.params("hello").getPath("mesh"), "/cfg/meshes/mug.stl");
  EXPECT_EQ(g.params("hello").where("times"), "g.yaml:7: components.hello.params.times");
  EXPECT_EQ(g.params("hand").where("fingers"), "g.yaml:10: components.hand.params.fingers");  // default: the component's line

  auto all = g.instantiateAll();
  ASSERT_EQ(all.size(), 4u);
  auto a = std::dynamic_pointer_cast<const test::Pair>(std::shared_ptr<const Component>(all["pair_a"]));
  auto b = std::dynamic_pointer_cast<const test::Pair>(std::shared_ptr<const Component>(all["pair_b"]));
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->first()->greet(), "hey hey hey");
  // Built once per context and shared by everyone who refers to it.
  EXPECT_EQ(a->first().get(), b->first().get());
  EXPECT_EQ(static_cast<const Component*>(a->first().get()), all["hello"].get());
  EXPECT_EQ(a->hand()->count(), 5);
  EXPECT_EQ(b->hand(), nullptr);  // optional ref left unset
  ASSERT_EQ(a->others().size(), 2u);
  EXPECT_EQ(a->others()[0].get(), all["hand"].get());

  // A fresh instantiate() builds fresh objects.
  auto h1 = g.instantiateAs<test::Greeter>("hello");
  EXPECT_NE(static_cast<const Component*>(h1.get()), all["hello"].get());
  EXPECT_THROW(g.instantiateAs<test::Counter>("hello"), InputError);
  EXPECT_THROW(g.params("nope"), InputError);
}

TEST(ComponentGraph, StructuralErrorsNameFileLineAndKey) {
  EXPECT_EQ(errorOf("poegrasp_config: 1\ncomponets: {}\n"),
            "g.yaml:2: componets: unknown top-level key 'componets'; did you mean 'components'?");
  EXPECT_EQ(errorOf("components: {}\n"),
            "g.yaml:1: poegrasp_config: missing required key (the format version: 'poegrasp_config: 1')");
  EXPECT_EQ(errorOf("poegrasp_config: 2\ncomponents: {}\n"),
            "g.yaml:1: poegrasp_config: unsupported format version '2' (this build reads 1)");
  EXPECT_EQ(errorOf("poegrasp_config: 1\ncomponents:\n  h:\n    clas: test_hand\n"),
            "g.yaml:4: components.h.clas: unknown component key 'clas'; did you mean 'class'?");
  EXPECT_EQ(errorOf("poegrasp_config: 1\ncomponents:\n  h:\n    params: {}\n"),
            "g.yaml:3: components.h.class: missing required key 'class' (a plugin component id)");
  EXPECT_EQ(errorOf("poegrasp_config: 1\ncomponents:\n  my-hand: {class: test_hand}\n"),
            "g.yaml:3: components.my-hand: component name must be an identifier ([A-Za-z_][A-Za-z0-9_]*)");
  EXPECT_EQ(errorOf("poegrasp_config: 1\ncomponents:\n  h: {class: test_hand}\n  h: {class: test_hand}\n"),
            "g.yaml:4: components.h: duplicate key (first at line 3)");
  EXPECT_THAT(errorOf("poegrasp_config: 1\ncomponents:\n  p: {class: test_pair, params: {first: @h}}\n"),
              HasSubstr("g.yaml:3: (document): YAML syntax error"));
  EXPECT_THAT(errorOf("poegrasp_config: 1\ncomponents:\n  p:\n    class: test_pair\n    params:\n      first: @h\n"),
              HasSubstr("(a reference must be quoted: \"@name\")"));
}

TEST(ComponentGraph, UnknownClassSuggestsAndListsAvailable) {
  const std::string e = errorOf("poegrasp_config: 1\ncomponents:\n  h: {class: test_hnad}\n");
  EXPECT_THAT(e, HasSubstr("g.yaml:3: components.h.class: unknown component class 'test_hnad'; did you mean 'test_hand'?"));
  EXPECT_THAT(e, HasSubstr("(available: "));
  EXPECT_THAT(e, HasSubstr("test_greeter"));
}

TEST(ComponentGraph, ParamErrorsNameTheComponentAndClass) {
  EXPECT_EQ(errorOf("poegrasp_config: 1\ncomponents:\n  g:\n    class: test_greeter\n    params:\n      sigma_pp: 0.1\n"),
            "g.yaml:6: components.g.params.sigma_pp: unknown parameter 'sigma_pp' of class 'test_greeter'; "
            "did you mean 'sigma_p'?");
  EXPECT_EQ(errorOf("poegrasp_config: 1\ncomponents:\n  g:\n    class: test_greeter\n    params:\n      times: 11\n"),
            "g.yaml:6: components.g.params.times: value 11 is out of range [1, 10]");
  EXPECT_EQ(errorOf("poegrasp_config: 1\ncomponents:\n  g:\n    class: test_greeter\n    params:\n      verbose: 1\n"),
            "g.yaml:6: components.g.params.verbose: expected a bool (true or false), got '1'");
  EXPECT_EQ(errorOf("poegrasp_config: 1\ncomponents:\n  p: {class: test_pair}\n"),
            "g.yaml:3: components.p.params.first: missing required parameter (a ref: the greeter)");
  EXPECT_EQ(errorOf("poegrasp_config: 1\ncomponents:\n  h: {class: test_hand}\n  p: {class: test_pair, params: {first: h}}\n"),
            "g.yaml:4: components.p.params.first: expected a reference \"@name\", got 'h'");
}

TEST(ComponentGraph, ReferenceErrors) {
  EXPECT_EQ(errorOf("poegrasp_config: 1\ncomponents:\n  hello: {class: test_greeter}\n"
                    "  p: {class: test_pair, params: {first: \"@helo\"}}\n"),
            "g.yaml:4: components.p.params.first: class 'test_pair': dangling reference '@helo': no component named "
            "'helo'; did you mean 'hello'?");
  // The schema says `first` must be an expert.
  EXPECT_EQ(errorOf("poegrasp_config: 1\ncomponents:\n  h: {class: test_hand}\n"
                    "  p: {class: test_pair, params: {first: \"@h\"}}\n"),
            "g.yaml:4: components.p.params.first: class 'test_pair': '@h' is a hand (class 'test_hand'), expected an "
            "expert");
  EXPECT_EQ(errorOf("poegrasp_config: 1\ncomponents:\n  g: {class: test_greeter}\n"
                    "  a: {class: test_pair, params: {first: \"@g\", others: [\"@b\"]}}\n"
                    "  b: {class: test_pair, params: {first: \"@g\", others: [\"@a\"]}}\n"),
            "g.yaml:5: components.b.params.others: class 'test_pair': reference cycle: a -> b -> a");
  EXPECT_THAT(errorOf("poegrasp_config: 1\ncomponents:\n  g: {class: test_greeter}\n"
                      "  a: {class: test_pair, params: {first: \"@g\", others: [\"@a\"]}}\n"),
              HasSubstr("reference cycle: a -> a"));
}

TEST(ComponentGraph, WrongInterfaceBehindAReferenceNamesTheKey) {
  const ComponentGraph g = load("poegrasp_config: 1\ncomponents:\n  x: {class: test_plain_expert}\n"
                                "  p: {class: test_pair, params: {first: \"@x\"}}\n");
  try {
    g.instantiate("p");
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.keyPath(), "components.p.params.first");
    EXPECT_THAT(std::string(e.what()),
                HasSubstr("'@x' (class 'test_plain_expert', an expert) does not implement poegrasp::test::Greeter"));
  }
}

TEST(ComponentGraph, OverridesApplyBeforeValidation) {
  const ComponentGraph g = load(kGood, {"hello.params.times=2", "pair_b.params.hand=@hand", "hand.params.fingers=4"});
  EXPECT_EQ(g.params("hello").getInt("times"), 2);
  EXPECT_EQ(g.params("pair_b").getRef("hand"), "hand");
  EXPECT_EQ(g.instantiateAs<test::Pair>("pair_b")->hand()->count(), 4);
  EXPECT_EQ(g.params("hello").where("times"), "override 'hello.params.times=2':1: components.hello.params.times");
  EXPECT_EQ(errorOf(kGood, {"hello.params.time=2"}),
            "override 'hello.params.time=2':1: components.hello.params.time: unknown parameter 'time' of class "
            "'test_greeter'; did you mean 'times'?");
  EXPECT_EQ(errorOf(kGood, {"helo.params.times=2"}),
            "override 'helo.params.times=2':1: components.helo: unknown component 'helo'; did you mean 'hello'?");
  EXPECT_EQ(errorOf(kGood, {"hello.times=2"}),
            "override 'hello.times=2':1: hello.times: expected <component>.params.<key>=<value>");
  EXPECT_EQ(errorOf(kGood, {"hello.params.times=0"}),
            "override 'hello.params.times=0':1: components.hello.params.times: value 0 is out of range [1, 10]");
  EXPECT_THAT(errorOf(kGood, {"pair_b.params.first=@nobody"}), HasSubstr("dangling reference '@nobody'"));
}

TEST(ComponentGraph, ResolvedConfigLoadsAgainToTheSameThing) {
  const ComponentGraph g = load(kGood, {"hello.params.sigma_p=0.1"});
  const std::string y = g.toYaml();
  EXPECT_THAT(y, HasSubstr("    params:\n      greeting: \"hey\"\n      times: 3\n      sigma_p: 0.1  # m\n"));
  EXPECT_THAT(y, HasSubstr("      mesh: \"/cfg/meshes/mug.stl\"\n"));
  EXPECT_THAT(y, HasSubstr("      fingers: 5\n"));  // defaults written out
  EXPECT_THAT(y, HasSubstr("      hand: \"\"\n"));  // an unset optional ref stays unset
  EXPECT_THAT(y, HasSubstr("      others: [\"@hand\", \"@hello\"]\n"));
  const ComponentGraph back = ComponentGraph::loadString(y, "resolved.yaml", host(), {}, "/elsewhere");
  EXPECT_EQ(back.names(), g.names());
  for (auto& n : g.names()) {
    EXPECT_EQ(back.className(n), g.className(n));
    EXPECT_TRUE(back.params(n) == g.params(n)) << n;
  }
  EXPECT_EQ(back.toYaml(), y);
  EXPECT_EQ(back.instantiateAs<test::Greeter>("hello")->greet(), "hey hey hey");
}

TEST(ComponentGraph, LoadFileResolvesPathsAgainstItsDirectory) {
  const fs::path dir = fs::temp_directory_path() / ("poegrasp_graph_" + std::to_string(::getpid()));
  fs::create_directories(dir / "sub");
  { std::ofstream(dir / "sub" / "g.yaml") << kGood; }
  const ComponentGraph g = ComponentGraph::loadFile((dir / "sub" / "g.yaml").string(), host());
  EXPECT_EQ(g.params("hello").getPath("mesh"), (dir / "sub" / "meshes" / "mug.stl").string());
  fs::remove_all(dir);
  EXPECT_THROW(ComponentGraph::loadFile((dir / "sub" / "g.yaml").string(), host()), InputError);
}

TEST(ComponentGraph, EmptyComponentsAndAbiMismatchedClass) {
  EXPECT_TRUE(load("poegrasp_config: 1\ncomponents: {}\n").names().empty());
  // A class whose library has a bad ABI stamp: a PluginError showing both stamps, not a crash.
  try {
    load("poegrasp_config: 1\ncomponents:\n  x: {class: test_bad_abi}\n");
    FAIL();
  } catch (const PluginError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("ABI mismatch: plugin built with API 999"));
  }
}
