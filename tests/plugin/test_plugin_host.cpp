// The plugin host: discovery without running plugin code, the ABI stamp check, lifetime of objects
// made by a plugin, and translation of exceptions thrown inside plugins.
#include <dlfcn.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <fstream>

#include "poegrasp/config/graph.hpp"
#include "poegrasp/plugin/abi.hpp"
#include "poegrasp/plugin/host.hpp"
#include "test_interfaces.hpp"

namespace fs = std::filesystem;
using namespace poegrasp;
using ::testing::HasSubstr;

namespace {

const std::string kTestDir = POEGRASP_TEST_PLUGIN_DIR;
const std::string kGoodLib = kTestDir + "/libpoegrasp_testplug_good.so";

PluginHost testHost() { return PluginHost(PluginSearchPath{{kTestDir}, false, false}); }

// Whether the dynamic loader currently has `path` loaded (RTLD_NOLOAD never loads it).
bool isLoaded(const std::string& path) {
  void* h = dlopen(path.c_str(), RTLD_LAZY | RTLD_NOLOAD);
  if (h) dlclose(h);
  return h != nullptr;
}

template <class E, class F>
std::string messageOf(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an exception";
  return "";
}

struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() / ("poegrasp_plugin_test_" + std::to_string(::getpid()) + "_" +
                                        std::to_string(reinterpret_cast<std::uintptr_t>(this)));
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

const char* kGraph = R"(poegrasp_config: 1
components:
  greeter: {class: test_greeter, params: {greeting: hi, times: 2}}
  hand: {class: test_hand}
  pair: {class: test_pair, params: {first: "@greeter", hand: "@hand"}}
)";

}  // namespace

TEST(PluginHost, ScanListsIdsWithoutLoadingAnyLibrary) {
  ASSERT_TRUE(fs::exists(kGoodLib)) << "test plugins not built";
  PluginHost host = testHost();
  // Listing ids reads the section table only: a library with a wrong stamp must not even be opened.
  EXPECT_TRUE(host.has("test_greeter"));
  EXPECT_TRUE(host.has("test_bad_abi"));
  EXPECT_FALSE(isLoaded(kTestDir + "/libpoegrasp_testplug_bad_abi.so"));
  const auto ids = host.ids();
  EXPECT_TRUE(std::is_sorted(ids.begin(), ids.end()));
  EXPECT_EQ(std::count(ids.begin(), ids.end(), "test_pair"), 1);
  ASSERT_EQ(host.searchPath().size(), 1u);
  EXPECT_EQ(host.libraries().size(), 3u);
}

TEST(PluginHost, ListGivesKindLibraryAndDescriptionAndReportsBrokenLibraries) {
  PluginHost host = testHost();
  const auto list = host.list();
  auto find = [&](const std::string& id) {
    auto it = std::find_if(list.begin(), list.end(), [&](auto& i) { return i.id == id; });
    EXPECT_NE(it, list.end()) << id;
    return *it;
  };
  const auto g = find("test_greeter");
  EXPECT_TRUE(g.ok());
  EXPECT_EQ(g.kind, ComponentKind::Expert);
  EXPECT_EQ(g.library, fs::absolute(kGoodLib).lexically_normal().string());
  EXPECT_EQ(g.description, "Says hello (test plugin)");
  EXPECT_EQ(find("test_hand").kind, ComponentKind::Hand);
  EXPECT_EQ(find("test_pair").kind, ComponentKind::Optimiser);  // from the library's second source
  const auto bad = find("test_bad_abi");
  EXPECT_FALSE(bad.ok());
  EXPECT_THAT(bad.problem, HasSubstr("ABI mismatch"));
}

TEST(PluginHost, UnknownIdNamesWhatIsAvailable) {
  PluginHost host = testHost();
  const std::string msg = messageOf<PluginError>([&] { host.info("test_greter"); });
  EXPECT_THAT(msg, HasSubstr("plugin 'test_greter': no such plugin component"));
  EXPECT_THAT(msg, HasSubstr("did you mean 'test_greeter'?"));
  EXPECT_THAT(msg, HasSubstr("available: "));
  EXPECT_THAT(msg, HasSubstr("test_hand"));
  EXPECT_THAT(msg, HasSubstr(kTestDir));
}

TEST(PluginHost, AbiMismatchIsRefusedNamingBothStamps) {
  PluginHost host = testHost();
  const std::string msg = messageOf<PluginError>([&] { host.schema("test_bad_abi"); });
  const std::string h = plugin::describe(plugin::hostAbiStamp());
  PoegraspAbiStamp p = plugin::hostAbiStamp();
  p.api_version = 999;
  EXPECT_THAT(msg, HasSubstr("plugin 'testplug_bad_abi'"));
  EXPECT_THAT(msg, HasSubstr("libpoegrasp_testplug_bad_abi.so: ABI mismatch"));
  EXPECT_THAT(msg, HasSubstr("plugin built with " + plugin::describe(p)));
  EXPECT_THAT(msg, HasSubstr("host has " + h));
  EXPECT_THAT(h, HasSubstr("API " + std::to_string(POEGRASP_PLUGIN_API_VERSION) + ", "));
  EXPECT_THAT(h, HasSubstr("Eigen 3."));
  // Refused every time, not only the first.
  EXPECT_THROW(host.info("test_bad_abi"), PluginError);
}

TEST(PluginHost, StampsCompareEveryField) {
  const PoegraspAbiStamp& h = plugin::hostAbiStamp();
  EXPECT_EQ(h.magic, POEGRASP_ABI_MAGIC);
  EXPECT_EQ(h.api_version, POEGRASP_PLUGIN_API_VERSION);
  EXPECT_TRUE(plugin::compatible(h, h));
  PoegraspAbiStamp a = h;
  a.eigen_max_align_bytes = h.eigen_max_align_bytes == 16 ? 32 : 16;
  EXPECT_FALSE(plugin::compatible(h, a));
  a = h;
  a.debug = !h.debug;
  EXPECT_FALSE(plugin::compatible(h, a));
  a = h;
  a.compiler[0] = 'X';
  EXPECT_FALSE(plugin::compatible(h, a));
}

TEST(PluginHost, ObjectOutlivesHostGraphAndFactory) {
  std::shared_ptr<const test::Greeter> greeter;
  {
    PluginHost host = testHost();
    auto graph = ComponentGraph::loadString(kGraph, "inline", host);
    greeter = graph.instantiateAs<test::Greeter>("greeter");
  }
  // Host and graph are gone; the object's control block keeps its library mapped, so its vtable
  // (plugin code) is still valid.
  EXPECT_TRUE(isLoaded(kGoodLib));
  EXPECT_EQ(greeter->greet(), "hi hi");
  greeter.reset();
  // The last reference to the library went with the object: it is unloaded again.
  EXPECT_FALSE(isLoaded(kGoodLib));
}

TEST(PluginHost, ReferencedObjectsKeepTheLibraryToo) {
  std::shared_ptr<const test::Pair> pair;
  {
    PluginHost host = testHost();
    pair = ComponentGraph::loadString(kGraph, "inline", host).instantiateAs<test::Pair>("pair");
  }
  ASSERT_TRUE(pair->first());
  ASSERT_TRUE(pair->hand());
  EXPECT_EQ(pair->first()->greet(), "hi hi");
  EXPECT_EQ(pair->hand()->count(), 5);
}

TEST(PluginHost, ExceptionsFromFactoriesNameThePlugin) {
  PluginHost host = testHost();
  auto graph = ComponentGraph::loadString(R"(poegrasp_config: 1
components:
  runtime: {class: test_throws_runtime}
  input: {class: test_throws_input}
  config:
    class: test_throws_config
    params: {limit: 2.5}
  integer: {class: test_throws_int}
  nothing: {class: test_returns_null}
  kind: {class: test_wrong_kind}
  badget: {class: test_bad_get}
)",
                                          "throwing.yaml", host);
  EXPECT_EQ(messageOf<PluginError>([&] { graph.instantiate("runtime"); }),
            "plugin 'test_throws_runtime': factory failed: boom");
  // An InputError from a plugin stays an InputError (exit code 2), labelled with the plugin.
  const std::string in = messageOf<InputError>([&] { graph.instantiate("input"); });
  EXPECT_EQ(in, "plugin 'test_throws_input': cannot read model.json");
  EXPECT_THROW(graph.instantiate("input"), PluginInputError);
  // Params::fail from a plugin: a ConfigError at the value's file, line and key path.
  try {
    graph.instantiate("config");
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.file(), "throwing.yaml");
    EXPECT_EQ(e.line(), 7);
    EXPECT_EQ(e.keyPath(), "components.config.params.limit");
    EXPECT_THAT(std::string(e.what()), HasSubstr("class 'test_throws_config': must be smaller than the other limit"));
  }
  EXPECT_EQ(messageOf<PluginError>([&] { graph.instantiate("integer"); }),
            "plugin 'test_throws_int': factory threw a non-standard exception");
  EXPECT_EQ(messageOf<PluginError>([&] { graph.instantiate("nothing"); }),
            "plugin 'test_returns_null': factory returned no object");
  EXPECT_THAT(messageOf<PluginError>([&] { graph.instantiate("kind"); }),
              HasSubstr("factory made an expert, but the component is declared as hand"));
  EXPECT_THAT(messageOf<PluginError>([&] { graph.instantiate("badget"); }),
              HasSubstr("plugin 'test_bad_get': factory failed: Params: 'limit' of class 'test_bad_get' is a double, "
                        "read as an int"));
}

TEST(PluginHost, MissingExplicitDirectoryIsAnErrorNamingIt) {
  const std::string msg =
      messageOf<InputError>([] { PluginHost(PluginSearchPath{{"/nonexistent/plugins"}, false, false}); });
  EXPECT_EQ(msg, "plugin directory '/nonexistent/plugins' (given explicitly) does not exist or is not a directory");
}

TEST(PluginHost, EnvironmentPathIsSearchedAndChecked) {
  ::setenv("POEGRASP_PLUGIN_PATH", (kTestDir + "::").c_str(), 1);
  {
    PluginHost host(PluginSearchPath{{}, true, false});
    EXPECT_TRUE(host.has("test_greeter"));
  }
  ::setenv("POEGRASP_PLUGIN_PATH", "/nope/a:/nope/b", 1);
  EXPECT_THAT(messageOf<InputError>([] { PluginHost(PluginSearchPath{{}, true, false}); }),
              HasSubstr("'/nope/a' (from $POEGRASP_PLUGIN_PATH)"));
  ::unsetenv("POEGRASP_PLUGIN_PATH");
  EXPECT_EQ(splitSearchPath("a::b:"), (std::vector<std::string>{"a", "b"}));
}

TEST(PluginHost, DefaultHostNeverListsTestPlugins) {
  ::unsetenv("POEGRASP_PLUGIN_PATH");
  PluginHost host;  // default dir only
  EXPECT_FALSE(host.has("test_greeter"));
  for (auto& d : host.searchPath()) EXPECT_NE(d, fs::absolute(kTestDir).lexically_normal().string());
}

TEST(PluginHost, JunkLibraryIsReportedNotThrownAndShadowedIdsWarn) {
  TempDir tmp;
  { std::ofstream(tmp.path / "libpoegrasp_junk.so") << "not an ELF file"; }
  fs::copy_file(kGoodLib, tmp.path / "libpoegrasp_copy.so");
  PluginHost host(PluginSearchPath{{kTestDir, tmp.path.string()}, false, false});
  // The copy comes later on the path: its ids are shadowed by the original.
  EXPECT_EQ(host.info("test_greeter").library, fs::absolute(kGoodLib).lexically_normal().string());
  const auto list = host.list();
  auto junk = std::find_if(list.begin(), list.end(), [](auto& i) { return i.library.find("junk") != std::string::npos; });
  ASSERT_NE(junk, list.end());
  EXPECT_FALSE(junk->ok());
  EXPECT_THAT(junk->problem, HasSubstr("not a readable plugin library"));
  EXPECT_EQ(std::count_if(list.begin(), list.end(), [](auto& i) { return i.id == "test_greeter"; }), 1);
}
