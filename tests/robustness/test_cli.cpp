// The `poegrasp` binary on bad input and faults: exit 2 with one line naming what and where, 1 for
// an internal error, 130 for an interrupt, never a signal; outputs all or nothing; the same seed
// gives the same grasps whatever the thread count.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "poegrasp/inference/grasp_io.hpp"
#include "robust_util.hpp"

using namespace poegrasp::robust;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

namespace {

std::vector<std::string> planArgs(const std::string& out, std::vector<std::string> extra = {}, std::string model = "") {
  const Fixture& f = fixture();
  if (model.empty()) model = f.model;
  std::vector<std::string> a{"plan", "--model", model, "--cloud", f.cloud, "--out", out, "--threads", "1"};
  for (const auto& s : quickPlanArgs()) a.push_back(s);
  a.insert(a.end(), extra.begin(), extra.end());
  return a;
}

/// No temporary files of writeFileAtomic or probes left behind in `dir`.
void expectNoLeftovers(const std::string& dir) {
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_THAT(e.path().filename().string(), ::testing::Not(::testing::StartsWith("."))) << "left behind: " << e.path();
}

}  // namespace

TEST(Cli, MissingInputFilesNameTheFile) {
  const std::string d = freshDir("missing");
  EXPECT_TRUE(isInputError(runCli({"plan", "--model", d + "/nomodel.json", "--cloud", fixture().cloud, "--out", d + "/g.json"}),
                           {d + "/nomodel.json", "no such file"}));
  EXPECT_TRUE(isInputError(runCli({"plan", "--model", fixture().model, "--cloud", d + "/none.pcd", "--out", d + "/g.json"}),
                           {d + "/none.pcd"}));
  EXPECT_TRUE(isInputError(runCli({"features", "--cloud", d + "/none.ply", "--out", d + "/f.pcd"}), {d + "/none.ply"}));
}

TEST(Cli, GarbageAndTruncatedFilesNameTheFile) {
  const std::string d = freshDir("garbage");
  writeText(d + "/garbage.pcd", "this is not a point cloud\n\x01\x02");
  EXPECT_TRUE(isInputError(runCli({"features", "--cloud", d + "/garbage.pcd", "--out", d + "/f.pcd"}), {d + "/garbage.pcd"}));
  const std::string model = readText(fixture().model);
  writeText(d + "/cut.json", model.substr(0, model.size() / 2));
  EXPECT_TRUE(isInputError(runCli(planArgs(d + "/g.json", {}, d + "/cut.json")), {d + "/cut.json", "truncated"}));
  const std::string cloud = readText(fixture().cloud);
  writeText(d + "/cut.pcd", cloud.substr(0, cloud.size() / 2));
  EXPECT_TRUE(isInputError(runCli({"features", "--cloud", d + "/cut.pcd", "--out", d + "/f.pcd"}), {d + "/cut.pcd"}));
  EXPECT_FALSE(fs::exists(d + "/g.json"));
  EXPECT_FALSE(fs::exists(d + "/f.pcd"));
  expectNoLeftovers(d);
}

TEST(Cli, TooFewPointsNamesTheCount) {
  const std::string d = freshDir("few");
  writeText(d + "/few.pcd", "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 3\nHEIGHT 1\n"
                            "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA ascii\n0 0 0\n0.01 0 0\n0 0.01 0\n");
  EXPECT_TRUE(isInputError(runCli({"features", "--cloud", d + "/few.pcd", "--out", d + "/f.pcd"}), {"3 points"}));
}

TEST(Cli, CloudInMillimetresIsWarnedAbout) {
  const std::string d = freshDir("mm");
  // The fixture cloud scaled to millimetres, as ascii PCD.
  const RunResult conv = runCli({"features", "--cloud", fixture().cloud, "--out", d + "/m.pcd", "--radius", "0.02"});
  ASSERT_EQ(conv.exit_code, 0) << conv.output;
  std::string pcd = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 400\nHEIGHT 1\n"
                    "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 400\nDATA ascii\n";
  for (int i = 0; i < 400; ++i) pcd += std::to_string(i % 20 * 5) + " " + std::to_string(i / 20 * 5) + " 0\n";
  writeText(d + "/mm.pcd", pcd);
  const RunResult r = runCli({"features", "--cloud", d + "/mm.pcd", "--out", d + "/f.pcd", "--radius", "0.2"});
  EXPECT_EQ(r.signal, 0);
  EXPECT_THAT(r.output, HasSubstr(d + "/mm.pcd: the cloud spans 95 m"));
  EXPECT_THAT(r.output, HasSubstr("millimetres"));
}

TEST(Cli, MisspeltConfigKeyNamesTheKey) {
  const std::string d = freshDir("misspelt");
  EXPECT_TRUE(isInputError(runCli(planArgs(d + "/g.json", {"--set", "planner.params.initial_candidate=300"})),
                           {"initial_candidate"}));
  writeText(d + "/cfg.yaml", "poegrasp_config: 1\ncomponents:\n  hand:\n    class: urdf_hand\n    parms: {}\n");
  EXPECT_TRUE(isInputError(runCli({"plan", "--model", fixture().model, "--cloud", fixture().cloud, "--config",
                                   d + "/cfg.yaml", "--out", d + "/g.json"}),
                           {d + "/cfg.yaml:5", "parms"}));
  // Two keys that are each in range but contradict each other: the error names the key.
  EXPECT_TRUE(isInputError(runCli(planArgs(d + "/g.json", {"--set", "planner.params.bandwidth_min=0.01", "--set",
                                                           "planner.params.bandwidth_max=0.005"})),
                           {"bandwidth_max", "bandwidth_min"}));
}

TEST(Cli, MissingPluginDirectoryIsNamed) {
  EXPECT_TRUE(isInputError(runCli({"--plugin-path", "/nonexistent/plugins", "plugins"}), {"/nonexistent/plugins"}));
  EXPECT_TRUE(isInputError(runCli({"plugins"}, {"POEGRASP_PLUGIN_PATH=/nonexistent/env_plugins"}),
                           {"/nonexistent/env_plugins"}));
}

// An InputError thrown by a plugin's code while it runs (not in its factory) reaches main after
// the plugins are released and their libraries unloaded: the exception object must not live in
// the plugin (its vtable did, and printing it crashed). Here: L-BFGS asked to refine a graph whose
// Eq. 23 holds an expert without a gradient (the enclosure expert in its annealing stage).
TEST(Cli, AnErrorARunningPluginThrowsIsReportedAfterItIsUnloaded) {
  const std::string d = freshDir("gradient_refused");
  std::string yaml = readText(std::string(POEGRASP_SOURCE_DIR) + "/docs/configs/clearance-enclosure.yaml");
  const auto replace = [&](const std::string& from, const std::string& to) {
    const auto at = yaml.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    yaml.replace(at, from.size(), to);
  };
  replace("../../hands", std::string(POEGRASP_SOURCE_DIR) + "/hands");
  replace("stage: selection", "stage: annealing");
  replace("  planner:\n", "  refine:\n    class: nlopt_refinement\n    params: {algorithm: lbfgs, max_evaluations: 5}\n  planner:\n");
  replace("optimisers: [\"@annealing\"]", "optimisers: [\"@annealing\", \"@refine\"]");
  { std::ofstream(d + "/lbfgs-enclosure.yaml") << yaml; }
  const RunResult r = runCli(planArgs(d + "/g.json", {"--config", d + "/lbfgs-enclosure.yaml"}));
  EXPECT_TRUE(isInputError(r, {"lbfgs", "needs the gradient", "EnclosureExpert"})) << r.output;
  EXPECT_FALSE(fs::exists(d + "/g.json"));
}

TEST(Cli, UnwritableOutputIsRefusedBeforePlanning) {
  const std::string d = freshDir("unwritable");
  EXPECT_TRUE(isInputError(runCli(planArgs(d + "/no/such/dir/g.json")), {d + "/no/such/dir", "does not exist"}));
  writeText(d + "/file", "x");
  EXPECT_TRUE(isInputError(runCli(planArgs(d + "/file/g.json")), {d + "/file", "does not exist"}));
  // /proc refuses new files even to root (permissions would not stop root).
  EXPECT_TRUE(isInputError(runCli(planArgs("/proc/g.json")), {"/proc/g.json", "cannot write"}));
  EXPECT_TRUE(isInputError(runCli({"features", "--cloud", fixture().cloud, "--out", "/proc/f.pcd"}), {"/proc/f.pcd"}));
  EXPECT_TRUE(isInputError(runCli(planArgs(d)), {d, "is a directory"}));
}

TEST(Cli, ModelLearnedForAnotherHandIsRefused) {
  const std::string d = freshDir("otherhand");
  auto j = nlohmann::json::parse(readText(fixture().model));
  j["hand"]["name"] = "gripper";
  writeText(d + "/other.json", j.dump());
  EXPECT_TRUE(isInputError(runCli(planArgs(d + "/g.json", {}, d + "/other.json")),
                           {d + "/other.json", "learned for hand 'gripper'"}));
}

TEST(Cli, BadArgumentsExit2) {
  const RunResult r = runCli({"plan", "--threads", "0", "--model", "m", "--cloud", "c", "--out", "o"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(r.signal, 0);
  EXPECT_EQ(runCli({"no-such-command"}).exit_code, 2);
}

TEST(Cli, PluginThatThrowsIsAnInternalErrorExit1) {
  const std::string d = freshDir("internal");
  writeText(d + "/cfg.yaml", "poegrasp_config: 1\ncomponents:\n  planner:\n    class: test_throws_runtime\n");
  const RunResult r = runCli({"--plugin-path", POEGRASP_TEST_PLUGIN_DIR, "plan", "--model", fixture().model, "--cloud",
                              fixture().cloud, "--config", d + "/cfg.yaml", "--out", d + "/g.json"});
  EXPECT_EQ(r.signal, 0);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_THAT(r.output, HasSubstr("poegrasp: internal error: "));
  EXPECT_THAT(r.output, HasSubstr("boom"));
}

TEST(Cli, EnormousCloudIsDownsampledAndSaidSo) {
  // 2.1 million points of a flat 1 m x 1 m patch (binary PCD, 25 MB): above the 2 million limit.
  const std::string d = freshDir("enormous");
  const int n = 1450;
  std::string pcd = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " + std::to_string(n * n) +
                    "\nHEIGHT 1\nVIEWPOINT 0 0 1 1 0 0 0\nPOINTS " + std::to_string(n * n) + "\nDATA binary\n";
  std::string body(static_cast<std::size_t>(n) * n * 12, '\0');
  float* p = reinterpret_cast<float*>(body.data());
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < n; ++k) {
      *p++ = static_cast<float>(i) / n;
      *p++ = static_cast<float>(k) / n;
      *p++ = 0.0f;
    }
  writeText(d + "/big.pcd", pcd + body);
  const RunResult r = runCli({"features", "--cloud", d + "/big.pcd", "--out", d + "/f.pcd", "--radius", "0.01",
                              "--threads", "2"});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr(d + "/big.pcd: 2102500 points, more than the limit of 2000000: voxel-downsampled"));
  fs::remove(d + "/big.pcd");
}

TEST(Cli, InterruptedPlanExits130AndKeepsTheOldOutput) {
  const std::string d = freshDir("interrupt");
  const std::string out = d + "/g.json";
  writeText(out, "old grasps\n");
  // A plan with the default preset takes seconds after the features stage: the signal arrives
  // while the planner runs, and the check after it stops the run before anything is written.
  Child c({"plan", "--model", fixture().model, "--cloud", fixture().cloud, "--out", out, "--threads", "1"});
  ASSERT_TRUE(c.waitForLine("features:"));
  c.signal(SIGINT);
  const RunResult r = c.wait();
  EXPECT_EQ(r.signal, 0) << r.output;
  EXPECT_EQ(r.exit_code, 130) << r.output;
  EXPECT_THAT(r.output, HasSubstr("poegrasp: interrupted"));
  EXPECT_EQ(readText(out), "old grasps\n");
  expectNoLeftovers(d);
}

TEST(Cli, SecondInterruptExits130AtOnce) {
  const std::string d = freshDir("interrupt2");
  Child c({"plan", "--model", fixture().model, "--cloud", fixture().cloud, "--out", d + "/g.json", "--threads", "1"});
  ASSERT_TRUE(c.waitForLine("features:"));
  c.signal(SIGINT);
  ASSERT_TRUE(c.waitForLine("again to quit now"));
  c.signal(SIGINT);
  const RunResult r = c.wait();
  EXPECT_EQ(r.signal, 0) << r.output;
  EXPECT_EQ(r.exit_code, 130) << r.output;
  EXPECT_FALSE(fs::exists(d + "/g.json"));
}

TEST(Cli, SameSeedSameGraspsWhateverTheThreadCount) {
  const std::string d = freshDir("threads");
  auto run = [&](const std::string& threads, const std::string& out) {
    std::vector<std::string> a = planArgs(out, {"--seed", "3"});
    for (std::size_t i = 0; i + 1 < a.size(); ++i)
      if (a[i] == "--threads") a[i + 1] = threads;
    const RunResult r = runCli(a);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return nlohmann::json::parse(readText(out));
  };
  const auto one = run("1", d + "/t1.json"), two = run("2", d + "/t2.json");
  ASSERT_FALSE(one.at("grasps").empty());
  // Bit for bit: the JSON numbers are printed with round-trip precision.
  EXPECT_EQ(one.at("grasps").dump(), two.at("grasps").dump());
  EXPECT_EQ(one.at("candidates"), two.at("candidates"));
}

TEST(Cli, LearnRejectsBadContactModelNumbers) {
  const std::string d = freshDir("learnopts");
  EXPECT_TRUE(isInputError(runCli({"learn", "--shipped", "--contact-lambda", "-1", "--out", d + "/m.json"}), {"lambda"}));
  EXPECT_TRUE(isInputError(runCli({"learn", "--shipped", "--contact-cutoff", "0.5", "--out", d + "/m.json"}), {"cutoff"}));
  EXPECT_FALSE(fs::exists(d + "/m.json"));
}

// `object info --json`: the object as `scan` and `teach` place it (lowest point on the table,
// yaw 0), which scripts read to aim pre-grasps. The procedural mug is 8 cm + handle wide.
TEST(Cli, ObjectInfoJsonGivesThePlacedBox) {
  const std::string d = freshDir("object_info");
  ASSERT_EQ(runCli({"object", "make", "mug", "--out", d + "/mug"}).exit_code, 0);
  const RunResult r = runCli({"object", "info", d + "/mug", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  const auto lo = j.at("placed_bounds").at("min"), hi = j.at("placed_bounds").at("max");
  EXPECT_NEAR(lo[2].get<double>(), 0.0, 1e-9);  // on the table
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(hi[k].get<double>() - lo[k].get<double>(), j.at("extent_m")[k].get<double>(), 1e-9);
    EXPECT_GT(j.at("extent_m")[k].get<double>(), 0.05);
    EXPECT_LT(j.at("extent_m")[k].get<double>(), 0.2);
  }
  EXPECT_GT(j.at("pieces").get<int>(), 1);  // the mug's convex decomposition
  EXPECT_TRUE(isInputError(runCli({"object", "info", d + "/none", "--json"}), {d + "/none"}));
}

// `bench --scaling`: the same plan on 1 thread and on --threads, alternated; the grasps must be
// identical (the timings are only reported: no test asserts a time).
TEST(Cli, BenchScalingComparesThreadsOnTheSamePlan) {
  const std::string d = freshDir("bench_scaling");
  ASSERT_EQ(runCli({"object", "make", "mug", "--out", d + "/mug"}).exit_code, 0);
  const RunResult r = runCli({"-q", "bench", "--preset", "one-view", "--model", fixture().model, "--object", d + "/mug",
                              "--scaling", "--runs", "2", "--threads", "2", "--json", "--set",
                              "planner.params.initial_candidates=300", "--set", "planner.params.query_kernels=300",
                              "--set", "annealing.params.steps=10", "--set", "annealing.params.selection_steps=[1, 5]"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output).at("scaling");
  EXPECT_TRUE(j.at("identical_grasps").get<bool>());
  EXPECT_EQ(j.at("seconds_total_1_thread").size(), 2u);
  EXPECT_EQ(j.at("ratio_per_pair").size(), 2u);
  EXPECT_GT(j.at("ratio_of_medians").get<double>(), 0.0);
  EXPECT_EQ(runCli({"bench", "--scaling", "--sweep"}).exit_code, 2);
}

// `score`: the saved grasps evaluated again by each expert of a graph. With the graph that
// planned them it gives back the terms the plan wrote (the same scene from the same seed); with
// the enclosure config it adds the enclosure expert's column, within [-weight, 0].
TEST(Cli, ScoreGivesBackThePlansTermsAndAddsAnExpert) {
  const std::string d = freshDir("score");
  ASSERT_EQ(runCli(planArgs(d + "/g.json")).exit_code, 0);
  std::vector<std::string> a{"-q", "score", "--grasps", d + "/g.json", "--top", "5", "--json"};
  for (const auto& s : quickPlanArgs()) a.push_back(s);
  const RunResult r = runCli(a);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto file = nlohmann::json::parse(readText(d + "/g.json"));
  const auto plan = file.at("grasps");
  const auto scores = nlohmann::json::parse(r.output).at("scores");
  // The chain's stages (the one-view preset: simulated annealing alone), read back as written.
  const auto stages = file.at("timings").at("stages");
  ASSERT_EQ(stages.size(), 1u);
  EXPECT_EQ(stages[0].at("optimiser"), "simulated_annealing");
  EXPECT_GT(stages[0].at("evaluations").get<std::size_t>(), stages[0].at("candidates_in").get<std::size_t>());
  EXPECT_LE(stages[0].at("seconds").get<double>(), file.at("timings").at("optimisation_s").get<double>());
  const poegrasp::GraspsFile loaded = poegrasp::loadGrasps(d + "/g.json");
  ASSERT_EQ(loaded.stages.size(), 1u);
  EXPECT_EQ(loaded.stages[0].evaluations, stages[0].at("evaluations").get<std::size_t>());
  ASSERT_EQ(scores.size(), std::min<std::size_t>(5, plan.size()));
  for (std::size_t i = 0; i < scores.size(); ++i) {
    const auto& e = scores[i].at("experts");
    const auto& t = plan[i].at("terms");
    EXPECT_NEAR(e.at("contact").get<double>(), t.at("contact").get<double>(), 1e-9) << i;
    EXPECT_NEAR(e.at("configuration").get<double>(), t.at("configuration").get<double>(), 1e-9) << i;
    EXPECT_NEAR(e.at("collision").get<double>(), t.at("collision").get<double>(), 1e-9) << i;
  }
  // --links: each contact link's log Q_i. With the default contact expert (exact search, no
  // weighting by match) they sum to its column; kernels of peak 1 with weights summing to 1 keep
  // each at or below 0, and the floor bounds it from below.
  std::vector<std::string> al = a;
  al.push_back("--links");
  const RunResult rl = runCli(al);
  ASSERT_EQ(rl.exit_code, 0) << rl.output;
  int at_floor = 0, links = 0;
  const auto scored = nlohmann::json::parse(rl.output);  // kept: the loop reads into it
  for (const auto& s : scored.at("scores")) {
    double sum = 0.0;
    ASSERT_FALSE(s.at("links").empty());
    for (const auto& l : s.at("links")) {
      const double v = l.at("log_q").get<double>(), f = l.at("floor").get<double>();
      EXPECT_LE(v, 0.0);
      EXPECT_GE(v, f);
      EXPECT_EQ(l.at("at_floor").get<bool>(), v <= f);
      at_floor += l.at("at_floor").get<bool>();
      ++links;
      sum += v;
    }
    EXPECT_NEAR(sum, s.at("experts").at("contact").get<double>(), 1e-9);
  }
  EXPECT_LT(at_floor, links);  // the best grasps place some links on matching surface
  std::vector<std::string> b{"-q", "score", "--grasps", d + "/g.json", "--json", "--config",
                             std::string(POEGRASP_SOURCE_DIR) + "/docs/configs/clearance-enclosure.yaml"};
  const RunResult rb = runCli(b);
  ASSERT_EQ(rb.exit_code, 0) << rb.output;
  const auto j = nlohmann::json::parse(rb.output);
  EXPECT_EQ(j.at("terms").at("enclosure"), "collision");
  for (const auto& s : j.at("scores")) {
    const double v = s.at("experts").at("enclosure").get<double>();
    EXPECT_LE(v, 0.0);
    EXPECT_GE(v, -60.0);
  }
  // Without --preset or --config, the grasps file's own preset: a seven-views plan (K_Q 2000, not
  // overridden here) is scored with the seven-views experts, whose contact terms one-view's
  // K_Q 5000 would not give back.
  const std::vector<std::string> quick7{"--set", "planner.params.initial_candidates=300", "--set", "annealing.params.steps=30"};
  std::vector<std::string> p7{"plan", "--model", fixture().model, "--cloud", fixture().cloud, "--out", d + "/g7.json",
                              "--threads", "1", "--preset", "seven-views"};
  p7.insert(p7.end(), quick7.begin(), quick7.end());
  ASSERT_EQ(runCli(p7).exit_code, 0);
  std::vector<std::string> c7{"-q", "score", "--grasps", d + "/g7.json", "--top", "3", "--json"};
  c7.insert(c7.end(), quick7.begin(), quick7.end());
  const RunResult r7 = runCli(c7);
  ASSERT_EQ(r7.exit_code, 0) << r7.output;
  const auto plan7 = nlohmann::json::parse(readText(d + "/g7.json")).at("grasps");
  const auto scores7 = nlohmann::json::parse(r7.output).at("scores");
  ASSERT_FALSE(scores7.empty());
  for (std::size_t i = 0; i < scores7.size(); ++i)
    EXPECT_NEAR(scores7[i].at("experts").at("contact").get<double>(), plan7[i].at("terms").at("contact").get<double>(), 1e-9) << i;
  c7.insert(c7.end(), {"--preset", "one-view", "--set", "annealing.params.selection_steps=[1, 10]"});
  const auto other = nlohmann::json::parse(runCli(c7).output).at("scores");
  EXPECT_NE(other[0].at("experts").at("contact").get<double>(), plan7[0].at("terms").at("contact").get<double>());
  EXPECT_TRUE(isInputError(runCli({"score", "--grasps", d + "/none.json"}), {d + "/none.json"}));
  EXPECT_TRUE(isInputError(runCli({"score", "--grasps", d + "/g.json", "--model", d + "/none.json"}), {d + "/none.json"}));
}

// `execute --shift`: the whole planned path moved rigidly. The shipped tube demonstration lifts
// its tube as taught; 10 cm higher it closes on air and is never lifted. A shift longer than
// 0.5 m or with other than three numbers is refused.
TEST(Cli, ExecuteShiftMovesTheWholePath) {
  const std::string demo = std::string(POEGRASP_SOURCE_DIR) + "/hands/dlr_hit2/demonstrations/power_tube.yaml";
  auto verdict = [&](std::vector<std::string> extra) {
    std::vector<std::string> a{"-q", "execute", "--demo", demo, "--json", "--no-disturbance"};
    a.insert(a.end(), extra.begin(), extra.end());
    const RunResult r = runCli(a);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return nlohmann::json::parse(r.output);
  };
  EXPECT_TRUE(verdict({}).at("success").get<bool>());
  const auto up = verdict({"--shift", "0,0,0.1"});
  EXPECT_FALSE(up.at("success").get<bool>());
  EXPECT_EQ(up.at("outcome").get<std::string>(), "never_lifted");
  EXPECT_TRUE(isInputError(runCli({"execute", "--demo", demo, "--shift", "0.6,0,0"}), {"--shift"}));
  EXPECT_EQ(runCli({"execute", "--demo", demo, "--shift", "0.1,0"}).exit_code, 2);
}
