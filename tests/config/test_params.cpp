// ParamSchema / Params without any plugin (the path core options such as preset files use):
// typed values, defaults, ranges, allowed values, strictness and messages naming file, line and key.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "poegrasp/config/params.hpp"
#include "poegrasp/core/error.hpp"

using namespace poegrasp;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

namespace {

ParamSchema schema() {
  ParamSchema s;
  s.addDouble("sigma_p", 0.005).range(0.0, 0.1).withUnit("m").withDoc("kernel position bandwidth");
  s.addInt("iterations", 100).atLeast(1);
  s.addBool("refine", true);
  s.addString("mode", "fast").oneOf({"fast", "exact"});
  s.addPath("model", "");
  s.addDoubleList("weights", {1.0, 0.5}).range(0.0, 1.0);
  s.addIntList("views", {0});
  s.addStringList("experts", {"contact"});
  s.addDouble("required_thing");
  return s;
}

std::string configError(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
  try {
    parseParams(schema(), yaml, "preset.yaml", overrides, "/base", "preset");
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ConfigError for:\n" << yaml;
  return "";
}

}  // namespace

TEST(Params, DefaultsAreFilledAndTypedGettersReturnValidatedValues) {
  const Params p = parseParams(schema(), "required_thing: 2\niterations: 7\nmodel: models/a.json\n", "preset.yaml", {},
                               "/base", "preset");
  EXPECT_EQ(p.getDouble("sigma_p"), 0.005);
  EXPECT_EQ(p.getInt("iterations"), 7);
  EXPECT_TRUE(p.getBool("refine"));
  EXPECT_EQ(p.getString("mode"), "fast");
  EXPECT_EQ(p.getPath("model"), "/base/models/a.json");  // relative to the file's directory
  EXPECT_EQ(p.getDoubleList("weights"), (std::vector<double>{1.0, 0.5}));
  EXPECT_EQ(p.getIntList("views"), (std::vector<std::int64_t>{0}));
  EXPECT_EQ(p.getStringList("experts"), (std::vector<std::string>{"contact"}));
  EXPECT_EQ(p.getDouble("required_thing"), 2.0);  // an int literal is a valid double
  EXPECT_TRUE(p.isExplicit("iterations"));
  EXPECT_FALSE(p.isExplicit("sigma_p"));
  EXPECT_EQ(p.where("iterations"), "preset.yaml:2: preset.iterations");
}

TEST(Params, GettersRefuseUndeclaredKeysAndWrongTypes) {
  const Params p = parseParams(schema(), "required_thing: 1", "x.yaml");
  EXPECT_THROW(p.getDouble("sigma"), InternalError);
  try {
    p.getInt("sigma_p");
    FAIL();
  } catch (const InternalError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("'sigma_p' of this parameter set is a double, read as an int"));
  }
}

TEST(Params, UnknownKeySuggestsTheClosest) {
  EXPECT_EQ(configError("required_thing: 1\nsigma_pp: 0.01\n"),
            "preset.yaml:2: preset.sigma_pp: unknown parameter 'sigma_pp'; did you mean 'sigma_p'?");
  EXPECT_THAT(configError("required_thing: 1\nzzzzzzzz: 1\n"), HasSubstr("unknown parameter 'zzzzzzzz'; known: sigma_p, "));
}

TEST(Params, WrongTypesAreRejected) {
  EXPECT_EQ(configError("required_thing: 1\nsigma_p: abc\n"),
            "preset.yaml:2: preset.sigma_p: expected a double, got 'abc'");
  EXPECT_EQ(configError("required_thing: 1\niterations: 1.5\n"),
            "preset.yaml:2: preset.iterations: expected an int, got '1.5'");
  // A quoted number is a string, not an int: no silent conversion.
  EXPECT_EQ(configError("required_thing: 1\niterations: \"5\"\n"),
            "preset.yaml:2: preset.iterations: expected an int, got '5'");
  EXPECT_EQ(configError("required_thing: 1\nrefine: yes\n"),
            "preset.yaml:2: preset.refine: expected a bool (true or false), got 'yes'");
  EXPECT_THAT(configError("required_thing: 1\nweights: 0.5\n"),
              HasSubstr("preset.weights: expected a double list (e.g. [1, 2]), got '0.5'"));
  EXPECT_EQ(configError("required_thing: 1\nweights: [0.5, x]\n"),
            "preset.yaml:2: preset.weights[1]: expected a double, got 'x'");
  EXPECT_EQ(configError("required_thing: 1\nmode: [a]\n"), "preset.yaml:2: preset.mode: expected a string, got a list");
  EXPECT_EQ(configError("required_thing: 1\nsigma_p:\n"),
            "preset.yaml:2: preset.sigma_p: has no value (expected a double)");
  EXPECT_EQ(configError("required_thing: .nan\n"),
            "preset.yaml:1: preset.required_thing: expected a double, got '.nan'");
}

TEST(Params, RangesAndAllowedValuesAreChecked) {
  EXPECT_EQ(configError("required_thing: 1\nsigma_p: 0.5\n"),
            "preset.yaml:2: preset.sigma_p: value 0.5 is out of range [0, 0.1] m");
  EXPECT_EQ(configError("required_thing: 1\niterations: 0\n"),
            "preset.yaml:2: preset.iterations: value 0 is below the minimum 1");
  EXPECT_EQ(configError("required_thing: 1\nweights: [0.5, 2]\n"),
            "preset.yaml:2: preset.weights[1]: value 2 is out of range [0, 1]");
  EXPECT_EQ(configError("required_thing: 1\nmode: exakt\n"),
            "preset.yaml:2: preset.mode: 'exakt' is not one of: fast, exact; did you mean 'exact'?");
}

TEST(Params, MissingRequiredAndDuplicateKeys) {
  EXPECT_EQ(configError("sigma_p: 0.01\n"),
            "preset.yaml:1: preset.required_thing: missing required parameter (a double)");
  EXPECT_EQ(configError("required_thing: 1\nsigma_p: 0.01\nsigma_p: 0.02\n"),
            "preset.yaml:3: preset.sigma_p: duplicate key (first at line 2)");
  EXPECT_THAT(configError("required_thing: 1\n  bad: [\n"), HasSubstr("preset.yaml:"));
}

TEST(Params, OverridesAreValidatedLikeTheFile) {
  const Params p = parseParams(schema(), "required_thing: 1\nsigma_p: 0.01\n", "preset.yaml",
                               {"sigma_p=0.02", "weights=[0.1, 0.2, 0.3]"});
  EXPECT_EQ(p.getDouble("sigma_p"), 0.02);
  EXPECT_EQ(p.getDoubleList("weights").size(), 3u);
  EXPECT_EQ(p.where("sigma_p"), "override 'sigma_p=0.02':1: sigma_p");
  EXPECT_EQ(configError("required_thing: 1", {"sigma_p=0.01", "sigma_q=1"}),
            "override 'sigma_q=1':2: preset.sigma_q: unknown parameter 'sigma_q'; did you mean 'sigma_p'?");
  EXPECT_EQ(configError("required_thing: 1", {"sigma_p=9"}),
            "override 'sigma_p=9':1: preset.sigma_p: value 9 is out of range [0, 0.1] m");
  EXPECT_EQ(configError("required_thing: 1", {"sigma_p"}), "override 'sigma_p':1: preset: expected key=value");
}

TEST(Params, ResolvedYamlLoadsBackToEqualParams) {
  const Params a = parseParams(schema(), "required_thing: 0.1\nmode: exact\nmodel: m.json\nexperts: [a, \"b c\"]\n",
                               "preset.yaml", {}, "/base");
  const std::string y = a.toYaml();
  EXPECT_THAT(y, HasSubstr("sigma_p: 0.005  # m\n"));
  EXPECT_THAT(y, HasSubstr("required_thing: 0.1\n"));
  const Params b = parseParams(schema(), y, "resolved.yaml", {}, "/elsewhere");
  EXPECT_TRUE(a == b);  // the path is absolute, so the new base directory does not matter
  EXPECT_EQ(b.getPath("model"), "/base/m.json");
  EXPECT_EQ(b.toYaml(), y);
  EXPECT_FALSE(a == parseParams(schema(), y, "x", {"sigma_p=0.006"}));
}

TEST(Params, DefaultsOnlyAndSchemaMistakes) {
  ParamSchema s;
  s.addDouble("a", 1.0);
  EXPECT_EQ(defaultParams(s).getDouble("a"), 1.0);
  s.addInt("n");
  EXPECT_THAT([&] {
    try {
      defaultParams(s);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  }(), HasSubstr("n: missing required parameter (an int)"));
  ParamSchema bad;
  bad.addDouble("x", 5.0).range(0, 1);
  EXPECT_THROW(defaultParams(bad), InternalError);  // the schema author's bug, not the user's
  EXPECT_THROW(bad.addInt("x", 1), InternalError);  // declared twice
}

TEST(Params, LoadsFromAFileRelativeToItsDirectory) {
  const fs::path dir = fs::temp_directory_path() / ("poegrasp_params_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  {
    std::ofstream(dir / "p.yaml") << "required_thing: 1\nmodel: ../m.json\n";
  }
  const Params p = loadParamsFile(schema(), (dir / "p.yaml").string());
  EXPECT_EQ(p.getPath("model"), (dir.parent_path() / "m.json").string());
  EXPECT_EQ(p.where("model"), (dir / "p.yaml").string() + ":2: model");
  fs::remove_all(dir);
  EXPECT_THROW(loadParamsFile(schema(), (dir / "p.yaml").string()), InputError);
}

TEST(Params, ClosestName) {
  EXPECT_EQ(closestName("sigma_pp", {"sigma_p", "sigma_r"}), "sigma_p");
  EXPECT_EQ(closestName("componets", {"poegrasp_config", "components"}), "components");
  EXPECT_EQ(closestName("xyz", {"sigma_p"}), "");
  EXPECT_EQ(closestName("a", {"b"}), "");  // one letter: no real suggestion
}
