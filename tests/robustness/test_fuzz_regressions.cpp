// Every seed of the fuzz corpora (tests/fuzz/corpus/<reader>) must load, and every input that
// fuzzing found to crash a reader (tests/robustness/inputs/<reader>/) must now be an InputError
// whose message names the file: the fuzz findings kept as regression tests (docs/robustness.md).
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <map>

#include "poegrasp/cloud/cloud_io.hpp"
#include "poegrasp/config/graph.hpp"
#include "poegrasp/core/error.hpp"
#include "poegrasp/hand/urdf_hand.hpp"
#include "poegrasp/inference/grasp_io.hpp"
#include "poegrasp/learning/demonstration.hpp"
#include "poegrasp/learning/grasp_model.hpp"
#include "poegrasp/mesh/triangle_mesh.hpp"
#include "poegrasp/plugin/host.hpp"
#include "robust_util.hpp"

using namespace poegrasp;
namespace fs = std::filesystem;

namespace {

const PluginHost& testHost() {
  static const PluginHost h(PluginSearchPath{{POEGRASP_TEST_PLUGIN_DIR}, false, false});
  return h;
}

/// The reader each fuzz target drives, on a path; the name is the "source" its messages carry.
const std::map<std::string, std::function<void(const std::string&)>>& readers() {
  static const std::map<std::string, std::function<void(const std::string&)>> r{
      {"pcd", [](const std::string& p) { loadPcd(p); }},
      {"ply_cloud", [](const std::string& p) { loadPly(p); }},
      {"stl", [](const std::string& p) { readStl(p); }},
      {"obj", [](const std::string& p) { readObj(p); readObjPieces(p); }},
      {"ply_mesh", [](const std::string& p) { readPly(p); }},
      {"urdf", [](const std::string& p) {
         UrdfHand::fromString(robust::readText(p), std::string(POEGRASP_SOURCE_DIR) + "/hands/gripper", {}, p);
       }},
      {"config", [](const std::string& p) {
         const auto g = ComponentGraph::loadString(robust::readText(p), p, testHost(), {}, "/cfg");
         for (const auto& n : g.names()) g.params(n);
       }},
      {"demonstration", [](const std::string& p) { loadDemonstration(p, 0); }},
      {"model", [](const std::string& p) { loadModel(p); }},
      {"grasps", [](const std::string& p) { loadGrasps(p); }},
  };
  return r;
}

std::vector<fs::path> filesUnder(const fs::path& dir) {
  std::vector<fs::path> out;
  if (fs::is_directory(dir))
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_regular_file()) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

TEST(FuzzCorpus, EverySeedLoads) {
  int n = 0;
  for (const auto& [name, read] : readers())
    for (const auto& f : filesUnder(fs::path(POEGRASP_FUZZ_CORPUS_DIR) / name)) {
      EXPECT_NO_THROW(read(f.string())) << f;
      ++n;
    }
  EXPECT_GE(n, 10);  // at least one seed per reader
}

TEST(FuzzRegressions, EveryFindingIsAnInputErrorNamingTheFile) {
  int n = 0;
  for (const auto& [name, read] : readers())
    for (const auto& f : filesUnder(fs::path(POEGRASP_REGRESSION_DIR) / name)) {
      ++n;
      try {
        read(f.string());
        ADD_FAILURE() << f << ": no InputError";
      } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find(f.filename().string()), std::string::npos) << f << ": " << e.what();
      } catch (const std::exception& e) {
        ADD_FAILURE() << f << ": " << typeid(e).name() << " instead of an InputError: " << e.what();
      }
    }
  // The findings of the fuzzing runs in docs/robustness.md: PCD header overflow, JSON number
  // overflow in a model file and in a grasps file (first run); a carriage-return line in a PCD
  // header, PCD data that starts with a header keyword, a PCD field outside the point, a PCD COUNT
  // that overflows an int (second run; the first two also kept unminimised).
  EXPECT_GE(n, 9);
}
