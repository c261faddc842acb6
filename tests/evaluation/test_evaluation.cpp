// The benchmark of evaluation.md: object lists, configurations and ablations, records and their
// aggregates, and a tiny run end to end (a cylinder and an unreadable mesh, reduced planner and
// shortened hold) that writes the report, records the bad object as its failure and resumes.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "poegrasp/cloud/cloud_io.hpp"
#include "poegrasp/core/error.hpp"
#include "poegrasp/core/interrupt.hpp"
#include "poegrasp/core/io.hpp"
#include "poegrasp/evaluation/evaluation.hpp"
#include "poegrasp/hand/urdf_hand.hpp"
#include "poegrasp/inference/grasp_io.hpp"
#include "poegrasp/learning/learner.hpp"
// The report's renderer is internal to the core; its header is read from the source tree.
#include "../../framework/src/evaluation/report.hpp"

using namespace poegrasp;
using namespace poegrasp::eval;
namespace fs = std::filesystem;

namespace {

fs::path tempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("poegrasp_test_evaluation_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

template <class F>
std::string errorOf(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

}  // namespace

TEST(EvaluationObjects, ExpandsDirectoriesOfObjectsAndMeshFiles) {
  const fs::path d = tempDir("expand");
  saveObjectDir((d / "set" / "b_box").string(), makeProceduralObject("box"));
  saveObjectDir((d / "set" / "a_tube").string(), makeProceduralObject("tube"));
  writeFileAtomic((d / "set" / "c_mesh.stl").string(), readFile((d / "set" / "b_box" / "mesh.stl").string()));
  writeFileAtomic((d / "set" / "notes.txt").string(), "not an object");
  EXPECT_NE(errorOf([&] { expandObjects({(d / "set").string(), (d / "set" / "b_box").string() + "/../a_tube/"}); })
                .find("given twice"),
            std::string::npos);
  const auto list = expandObjects({(d / "set").string()});
  ASSERT_EQ(list.size(), 3u);
  EXPECT_EQ(list[0].name, "a_tube");
  EXPECT_FALSE(list[0].bare_mesh);
  EXPECT_EQ(list[1].name, "b_box");
  EXPECT_EQ(list[2].name, "c_mesh");
  EXPECT_TRUE(list[2].bare_mesh);
  EXPECT_NE(errorOf([&] { expandObjects({(d / "nope").string()}); }).find("nope does not exist"), std::string::npos);
  EXPECT_NE(errorOf([&] { expandObjects({(d / "set").string(), (d / "set" / "a_tube").string()}); }).find("given twice"),
            std::string::npos);
  fs::create_directories(d / "empty");
  EXPECT_NE(errorOf([&] { expandObjects({(d / "empty").string()}); }).find("holds no object"), std::string::npos);
  fs::remove_all(d);
}

TEST(EvaluationObjects, ExpandRejectsTheSameObjectGivenTwiceThroughDifferentSpellings) {
  const fs::path d = tempDir("twice");
  saveObjectDir((d / "a").string(), makeProceduralObject("box"));
  EXPECT_NE(errorOf([&] { expandObjects({(d / "a").string(), (d / "a").string() + "/"}); }).find("given twice"),
            std::string::npos);
  fs::remove_all(d);
}

TEST(EvaluationConfigurations, PresetAndAblationsSideBySide) {
  const auto cs = makeConfigurations(1, {}, true, {"planner.params.initial_candidates=100", "driver.params.hold_time=2"});
  ASSERT_EQ(cs.size(), 4u);
  EXPECT_EQ(cs[0].name, "one-view");
  EXPECT_EQ(cs[0].preset, "one-view");
  EXPECT_EQ(cs[1].name, "no-contact");
  EXPECT_EQ(cs[2].name, "no-optimisation");
  EXPECT_EQ(cs[3].name, "friction-1.0");
  for (const auto& c : cs) {
    // --set reaches every configuration, split between planner and driver by component name.
    EXPECT_EQ(c.plan_overrides.front(), "planner.params.initial_candidates=100") << c.name;
    EXPECT_EQ(c.driver_overrides.front(), "driver.params.hold_time=2") << c.name;
  }
  EXPECT_EQ(cs[1].plan_overrides.back(), "planner.params.experts=[\"@configuration\", \"@collision\"]");
  EXPECT_EQ(cs[2].plan_overrides.back(), "planner.params.optimisers=[]");
  EXPECT_EQ(cs[3].driver_overrides.back(), "driver.params.friction=1.0");
  // With --config, the friction row replays the first configuration's plans (same planner graph).
  {
    const std::string graph = std::string(POEGRASP_SOURCE_DIR) + "/docs/configs/one-view-tuned.yaml";
    const auto uc = makeConfigurations(1, {{"tuned", graph}}, true, {});
    ASSERT_EQ(uc.size(), 4u);
    EXPECT_EQ(uc[3].name, "friction-1.0");
    EXPECT_EQ(uc[3].config, uc[0].config);
    EXPECT_EQ(uc[3].plan_overrides, uc[0].plan_overrides);
    EXPECT_EQ(uc[3].driver_overrides.back(), "driver.params.friction=1.0");
    EXPECT_EQ(uc[1].preset, "one-view");  // the ablations stay the paper's preset
  }
  EXPECT_EQ(makeConfigurations(7, {}, false, {}).front().preset, "seven-views");
  EXPECT_NE(errorOf([] { makeConfigurations(3, {}, false, {}); }).find("--views 3"), std::string::npos);
  EXPECT_NE(errorOf([] { makeConfigurations(1, {}, false, {"planner.threads=2"}); }).find("NAME.params.KEY=VALUE"),
            std::string::npos);
  EXPECT_NE(errorOf([] { parseConfigArgument("nograph"); }).find("expected NAME=GRAPH.yaml"), std::string::npos);
  EXPECT_EQ(parseConfigArgument("sa=a/b=c.yaml").second, "a/b=c.yaml");
  EXPECT_NE(errorOf([] { makeConfigurations(1, {{"x", "/nonexistent/g.yaml"}}, false, {}); }).find("no such file"),
            std::string::npos);
  const std::string preset = std::string(POEGRASP_SOURCE_DIR) + "/plugins/planner/presets/one-view.yaml";
  EXPECT_NE(errorOf([&] { makeConfigurations(1, {{"a", preset}, {"a", preset}}, false, {}); }).find("used twice"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { makeConfigurations(1, {{"a b", preset}}, false, {}); }).find("'a b'"), std::string::npos);
}

TEST(EvaluationRecords, JsonRoundTripAndSummary) {
  std::vector<TrialRecord> rs;
  for (int i = 0; i < 20; ++i) {
    TrialRecord r;
    r.object_index = i;
    r.object = "o" + std::to_string(i);
    r.object_source = "/x/o" + std::to_string(i);
    r.seed = 1;
    r.configuration = "c";
    r.config_hash = "h";
    r.grasps = 5;
    r.executed = true;
    r.first_type = i < 15 ? "pinch" : "handle";
    r.first_success = i % 4 != 0;  // 15 of 20
    r.first_outcome = r.first_success ? "ok" : "dropped";
    r.either_success = i % 4 != 0 || i == 0;
    r.disturbance_run = true;
    r.disturbance_success = i < 10;
    r.penetration_mm = i + 1;  // 1..20 mm
    r.seconds_total = i;
    rs.push_back(r);
  }
  // Four of the five failures never lifted: missed (it did not move), knocked away by the
  // squeeze, fingers only, fingers and thumb.
  rs[0].first_outcome = rs[4].first_outcome = rs[8].first_outcome = rs[12].first_outcome = "never_lifted";
  rs[4].grasp_contacts = {"index_distal", "palm"};
  rs[8].grasp_contacts = {"index_distal", "thumb_distal"};
  rs[12].approach_contacts = {"palm"};
  rs[12].grasp_contacts = {};
  for (int i : {0, 12}) rs[static_cast<std::size_t>(i)].approach_recorded = true;
  rs[0].approach_displacement_mm = 0.4;
  rs[0].squeeze_displacement_mm = 4.9;  // below kKnockedAwayMm: never touched
  rs[12].approach_displacement_mm = 1.0;
  rs[12].squeeze_displacement_mm = 38.0;
  {
    const TrialRecord b12 = recordFromJson(recordToJson(rs[12]), "test");
    EXPECT_DOUBLE_EQ(b12.approach_displacement_mm, 1.0);
    EXPECT_DOUBLE_EQ(b12.squeeze_displacement_mm, 38.0);
    // Knocked away before the grasp pose: the approach's displacement decides first.
    std::vector<TrialRecord> one{b12};
    one[0].approach_displacement_mm = 12.0;
    const ConfigSummary sa = summarise(one, "c");
    EXPECT_EQ(sa.never_lifted_knocked_approach, 1);
    EXPECT_EQ(sa.never_lifted_knocked_squeeze + sa.never_lifted_missed + sa.never_lifted_pushed, 0);
    // Stored before the displacements were recorded (session 15): split by the grasp pose's
    // contacts, the fields written only when recorded.
    auto s15 = nlohmann::json::parse(recordToJson(rs[12]));
    s15.erase("approach_displacement_mm");
    s15.erase("squeeze_displacement_mm");
    EXPECT_FALSE(nlohmann::json::parse(recordToJson(recordFromJson(s15.dump(), "s15"))).contains("squeeze_displacement_mm"));
    std::vector<TrialRecord> legacy{recordFromJson(s15.dump(), "s15"), recordFromJson(s15.dump(), "s15")};
    EXPECT_LT(legacy[0].squeeze_displacement_mm, 0.0);
    legacy[1].approach_contacts.clear();
    const ConfigSummary sl = summarise(legacy, "c");
    EXPECT_EQ(sl.never_lifted_pushed, 1);
    EXPECT_EQ(sl.never_lifted_untouched_at_grasp, 1);
    EXPECT_EQ(sl.never_lifted_missed + sl.never_lifted_knocked_squeeze, 0);
  }
  rs[3].first_reason = "a reason | with a bar";
  const TrialRecord back = recordFromJson(recordToJson(rs[3]), "test");
  EXPECT_EQ(back.first_reason, rs[3].first_reason);
  EXPECT_EQ(recordFromJson(recordToJson(rs[12]), "test").approach_contacts, rs[12].approach_contacts);
  {
    // A record stored before the grasp pose's contacts were recorded still loads (--resume).
    auto old = nlohmann::json::parse(recordToJson(rs[12]));
    old.erase("approach_contacts");
    old.erase("approach_displacement_mm");
    old.erase("squeeze_displacement_mm");
    const TrialRecord o = recordFromJson(old.dump(), "old");
    EXPECT_TRUE(o.approach_contacts.empty());
    EXPECT_FALSE(o.approach_recorded);
    // Nothing after the squeeze and no grasp-pose record: neither missed nor pushed.
    std::vector<TrialRecord> one{o};
    one[0].grasp_contacts.clear();
    const ConfigSummary so = summarise(one, "c");
    EXPECT_EQ(so.never_lifted_no_contact_unsplit, 1);
    EXPECT_EQ(so.never_lifted_missed + so.never_lifted_pushed + so.never_lifted_untouched_at_grasp, 0);
  }
  EXPECT_EQ(back.object_source, "/x/o3");
  EXPECT_EQ(back.penetration_mm, 4.0);
  EXPECT_NE(errorOf([] { recordFromJson("{\"seed\": 1}", "store.jsonl:7"); }).find("store.jsonl:7"), std::string::npos);
  TrialRecord err;
  err.configuration = "c";
  err.error_stage = "load";
  err.error = "bad.stl: not a mesh";
  rs.push_back(err);
  EXPECT_EQ(err.failureReason(), "load failed: bad.stl: not a mesh");
  const ConfigSummary s = summarise(rs, "c");
  EXPECT_EQ(s.trials, 21);
  EXPECT_EQ(s.first_success, 15);
  EXPECT_EQ(s.either_success, 16);
  EXPECT_EQ(s.disturbance_success, 10);
  EXPECT_EQ(s.errors, 1);
  EXPECT_EQ(s.outcomes.at("ok"), 15);
  EXPECT_EQ(s.outcomes.at("dropped"), 1);
  EXPECT_EQ(s.outcomes.at("never_lifted"), 4);
  EXPECT_EQ(s.never_lifted_missed, 1);
  EXPECT_EQ(s.never_lifted_knocked_squeeze, 1);
  EXPECT_EQ(s.never_lifted_knocked_approach + s.never_lifted_pushed + s.never_lifted_untouched_at_grasp, 0);
  EXPECT_EQ(s.never_lifted_no_thumb, 1);
  EXPECT_EQ(s.never_lifted_with_thumb, 1);
  EXPECT_EQ(s.outcomes.at("error (load)"), 1);
  EXPECT_EQ(s.first_types.at("pinch"), 15);
  EXPECT_EQ(s.first_type_successes.at("handle"), 4);  // i = 15..19 except 16
  EXPECT_EQ(s.penetration_count, 20);
  EXPECT_DOUBLE_EQ(s.penetration_mean_mm, 10.5);
  EXPECT_DOUBLE_EQ(s.penetration_p95_mm, 19.0);  // nearest rank: ceil(0.95 * 20) = 19th value
  EXPECT_DOUBLE_EQ(s.total.max, 19.0);
  EXPECT_DOUBLE_EQ(s.total.median, 10.0);  // of 1..19 (the trial with 0 s did not plan: skipped)

  // The report renders the never-lifted split, in Markdown and in JSON.
  EvalOptions eo;
  eo.views = 1;
  eo.seeds = 1;
  eo.command_line = "test";
  detail::ReportInput in;
  in.options = &eo;
  detail::ResolvedConfiguration rc;
  rc.request.name = "c";
  in.configurations = {rc};
  in.trials_total = rs.size();
  const std::string md = detail::reportMarkdown(in, rs, {s});
  EXPECT_NE(md.find("(more than 5 mm: knocked away)"), std::string::npos) << md;
  for (const char* row : {"| none after the squeeze, the object never touched (missed) | 1 |",
                          "| none after the squeeze, the object knocked away by the squeeze | 1 |",
                          "| none after the squeeze, the object knocked away during the approach | 0 |",
                          "| after the squeeze, the thumb not among them | 1 |",
                          "| after the squeeze, with the thumb (the grip did not hold) | 1 |", "| never_lifted | 4 |"})
    EXPECT_NE(md.find(row), std::string::npos) << row << "\n" << md;
  const auto j = nlohmann::json::parse(detail::reportJson(in, rs, {s}));
  EXPECT_EQ(j.at("summaries").at("c").at("never_lifted_contacts").at("knocked_away_squeeze"), 1);
  EXPECT_EQ(j.at("summaries").at("c").at("never_lifted_contacts").at("pushed_out"), 0);
  // The session-15 rows appear only when such records are there.
  EXPECT_EQ(md.find("stored before the displacements were recorded"), std::string::npos) << md;
  // ... and when they are, each older kind gets its row.
  ConfigSummary old = s;
  old.never_lifted_untouched_at_grasp = 2;
  old.never_lifted_pushed = 3;
  old.never_lifted_no_contact_unsplit = 4;
  const std::string md_old = detail::reportMarkdown(in, rs, {old});
  for (const char* row : {"| none after the squeeze, none at the grasp pose (stored before the displacements were recorded) | 2 |",
                          "| none after the squeeze, some at the grasp pose (stored before the displacements were recorded) | 3 |",
                          "| none after the squeeze (stored before the grasp pose's contacts were recorded) | 4 |"})
    EXPECT_NE(md_old.find(row), std::string::npos) << row << "\n" << md_old;
}

// A tiny run end to end: a cylinder and an unreadable mesh, reduced planner, shortened hold.
TEST(EvaluationRun, ReportsFailsOneObjectAndResumes) {
  const fs::path d = tempDir("run");
  saveObjectDir((d / "objects" / "cylinder").string(), makeCylinderObject(0.03, 0.12));
  writeFileAtomic((d / "objects" / "broken.stl").string(), "this is not an STL file");
  // One model for the test (the run would otherwise learn one into its report directory).
  const std::string model = (d / "model.json").string();
  {
    const auto hand = loadUrdfHand(defaultHandUrdfPath());
    std::vector<Demonstration> demos;
    for (const auto& p : shippedDemonstrationPaths()) demos.push_back(loadDemonstration(p, hand->description().numJoints()));
    saveModel(model, learnModel(*hand, demos, LearningOptions{}, FeatureOptions{}));
  }
  EvalOptions o;
  o.objects = {(d / "objects").string()};
  o.views = 1;
  o.seeds = 1;
  o.model_path = model;
  o.configurations = makeConfigurations(
      1, {}, false,
      {"planner.params.initial_candidates=200", "planner.params.query_kernels=200", "annealing.params.steps=20",
       "annealing.params.selection_steps=[1, 10]", "driver.params.hold_time=1", "driver.params.disturbance_time=0.3"});
  // A second configuration side by side: the same planner with more friction (its plans are reused).
  EvalConfiguration f = o.configurations.front();
  f.name = "friction-1.0";
  f.driver_overrides.push_back("driver.params.friction=1.0");
  o.configurations.push_back(f);
  o.threads = 2;
  o.out_dir = (d / "report").string();
  o.command_line = "test";
  o.save_grasps = true;
  PluginSearchPath sp;
  sp.use_environment = false;
  const PluginHost host(sp);
  const EvalResult r = runEvaluation(o, host);
  EXPECT_FALSE(r.interrupted);
  EXPECT_EQ(r.trials_total, 4u);  // 2 objects x 1 seed x 2 configurations
  EXPECT_EQ(r.trials_run, 4u);
  ASSERT_EQ(r.records.size(), 4u);
  ASSERT_TRUE(fs::exists(r.report_md));
  ASSERT_TRUE(fs::exists(r.report_json));
  const auto j = nlohmann::json::parse(readFile(r.report_json));
  EXPECT_EQ(j.at("trials_total"), 4);
  EXPECT_EQ(j.at("complete"), true);
  EXPECT_EQ(j.at("objects").size(), 2u);
  EXPECT_EQ(j.at("objects")[0].at("name"), "broken");  // sorted by name
  EXPECT_EQ(j.at("configurations").size(), 2u);
  EXPECT_EQ(j.at("configurations")[1].at("shares_plans_with"), "one-view");
  for (const char* c : {"one-view", "friction-1.0"}) {
    const auto& s = j.at("summaries").at(c);
    EXPECT_EQ(s.at("trials"), 2) << c;
    EXPECT_EQ(s.at("errors"), 1) << c;
    for (const char* k : {"first_choice_successes", "either_choice_successes", "disturbance_successes",
                          "penetration_mean_mm", "penetration_p95_mm", "first_choice_types", "seconds_total"})
      EXPECT_TRUE(s.contains(k)) << c << " " << k;
    EXPECT_GE(s.at("either_choice_successes").get<int>(), s.at("first_choice_successes").get<int>());
  }
  for (const TrialRecord& t : r.records) {
    if (t.object == "broken") {
      // The unreadable mesh is that object's failure, with the loader's message.
      EXPECT_EQ(t.error_stage, "load");
      EXPECT_NE(t.failureReason().find("broken.stl"), std::string::npos) << t.failureReason();
    } else {
      EXPECT_EQ(t.error_stage, "") << t.error;
      EXPECT_GT(t.grasps, 0u);
      EXPECT_TRUE(t.executed);
      EXPECT_FALSE(t.first_type.empty());
      EXPECT_FALSE(t.first_outcome.empty());
      EXPECT_GE(t.penetration_mm, 0.0);
      EXPECT_GT(t.seconds_total, 0.0);
      ASSERT_FALSE(t.picture.empty());
      EXPECT_TRUE(fs::exists(fs::path(o.out_dir) / t.picture)) << t.picture;
      // --save-grasps: the plan and the scan it was made from, side by side.
      const fs::path saved = fs::path(o.out_dir) / "grasps" / "one-view" / "1_cylinder_s1";
      EXPECT_EQ(loadGrasps(saved.string() + ".json").grasps.size(), t.grasps);
      EXPECT_EQ(loadPointCloud(saved.string() + ".pcd").size(), t.cloud_points);
    }
  }
  const std::string md = readFile(r.report_md);
  for (const char* s : {"First-choice success (Table 2)", "| one-view | friction-1.0 |", "Table 3 analogue",
                        "## Trials: one-view", "## Failures of one-view", "load failed:", "Command: `test`"})
    EXPECT_NE(md.find(s), std::string::npos) << s;

  // --resume: every trial is stored, so nothing runs again and the records stay the same.
  const std::string store = readFile((fs::path(o.out_dir) / "results.jsonl").string());
  o.resume = true;
  const EvalResult again = runEvaluation(o, host);
  EXPECT_EQ(again.trials_run, 0u);
  EXPECT_EQ(again.records.size(), 4u);
  EXPECT_EQ(readFile((fs::path(o.out_dir) / "results.jsonl").string()), store);
  // Another thread count changes no result, so it keeps every trial too.
  o.threads = 1;
  const EvalResult one_thread = runEvaluation(o, host);
  EXPECT_EQ(one_thread.trials_run, 0u);
  EXPECT_EQ(readFile((fs::path(o.out_dir) / "results.jsonl").string()), store);
  EXPECT_FALSE(fs::exists(fs::path(o.out_dir) / "results.jsonl.previous-1"));
  o.threads = 2;
  // A changed configuration (other hash) is not reused: its trials run again, the other's stay,
  // and the old store is kept whole beside the new one (nothing the user had is lost).
  o.configurations[1].driver_overrides.back() = "driver.params.friction=0.9";
  const EvalResult changed = runEvaluation(o, host);
  EXPECT_EQ(changed.trials_run, 2u);
  EXPECT_EQ(changed.records.size(), 4u);
  EXPECT_EQ(readFile((fs::path(o.out_dir) / "results.jsonl.previous-1").string()), store);

  // --first-seed: a run of seed 2 alone, then seeds 1-2 resumed in the same directory. The
  // seed-2 trials are kept (a trial depends on its seed and object only: the stored yaw matches
  // the one seed 2 gives in the longer run), so only seed 1 runs.
  {
    EvalOptions split = o;
    split.configurations.resize(1);
    split.resume = false;
    split.first_seed = 2;
    split.seeds = 1;
    split.save_grasps = false;
    split.pictures = false;
    split.out_dir = (d / "split").string();
    const EvalResult second = runEvaluation(split, host);
    ASSERT_EQ(second.records.size(), 2u);
    for (const TrialRecord& t : second.records) EXPECT_EQ(t.seed, 2u);
    EXPECT_NE(readFile(second.report_md).find("seeds: 2..2"), std::string::npos);
    split.first_seed = 1;
    split.seeds = 2;
    split.resume = true;
    const EvalResult both = runEvaluation(split, host);
    EXPECT_EQ(both.trials_run, 2u);
    EXPECT_EQ(both.records.size(), 4u);
    split.first_seed = 0;
    EXPECT_THROW(split.validate(), InputError);
  }

  // Ctrl-C before the first object: nothing runs, the (empty) report is still written, marked
  // incomplete, and the caller learns that the run was interrupted.
  interrupt::request();
  o.resume = false;
  o.out_dir = (d / "interrupted").string();
  const EvalResult stopped = runEvaluation(o, host);
  interrupt::reset();
  EXPECT_TRUE(stopped.interrupted);
  EXPECT_EQ(stopped.trials_run, 0u);
  EXPECT_EQ(nlohmann::json::parse(readFile(stopped.report_json)).at("complete"), false);
  EXPECT_NE(readFile(stopped.report_md).find("Partial run: 0 of 4 trials (interrupted)"), std::string::npos);
  fs::remove_all(d);
}
