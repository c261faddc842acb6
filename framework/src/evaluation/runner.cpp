// runEvaluation (evaluation.hpp): the trial loop, the execution worker pool, the record store and
// the report. Planning runs on the calling thread (itself multi-threaded through --threads);
// executions of planned trials run in a pool meanwhile. Every record depends only on its own
// inputs, so the results are the same whatever the thread and worker counts and the finishing order.
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <functional>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "poegrasp/camera/depth_camera.hpp"
#include "poegrasp/cloud/cloud_io.hpp"
#include "poegrasp/config/graph.hpp"
#include "poegrasp/core/error.hpp"
#include "poegrasp/core/interrupt.hpp"
#include "poegrasp/core/io.hpp"
#include "poegrasp/core/log.hpp"
#include "poegrasp/driver/hand_driver.hpp"
#include "poegrasp/evaluation/evaluation.hpp"
#include "poegrasp/hand/urdf_hand.hpp"
#include "poegrasp/inference/plan_session.hpp"
#include "poegrasp/learning/learner.hpp"
#include "poegrasp/learning/teach.hpp"
#include "poegrasp/math/random.hpp"
#include "poegrasp/viz/image.hpp"
#include "poegrasp/viz/scene_render.hpp"
#include "report.hpp"

namespace poegrasp::eval {

namespace fs = std::filesystem;
using detail::ResolvedConfiguration;
using Clock = std::chrono::steady_clock;

namespace {

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

/// FNV-1a, 64 bit: a stable hash (std::hash is not specified to be stable across builds).
std::string fnv1a(const std::string& s) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

/// A fixed set of threads running queued jobs; wait() returns when every job has finished.
class WorkerPool {
 public:
  explicit WorkerPool(int n) {
    for (int i = 0; i < std::max(1, n); ++i) threads_.emplace_back([this] { loop(); });
  }
  ~WorkerPool() {
    {
      std::lock_guard<std::mutex> l(m_);
      stop_ = true;
    }
    cv_.notify_all();
    for (auto& t : threads_) t.join();
  }
  void submit(std::function<void()> job) {
    {
      std::lock_guard<std::mutex> l(m_);
      jobs_.push_back(std::move(job));
      ++pending_;
    }
    cv_.notify_one();
  }
  void wait() {
    std::unique_lock<std::mutex> l(m_);
    done_.wait(l, [this] { return pending_ == 0; });
  }
  /// Blocks while more than `n` jobs wait to start (keeps the planner from running far ahead).
  void waitQueueBelow(std::size_t n) {
    std::unique_lock<std::mutex> l(m_);
    done_.wait(l, [&] { return jobs_.size() <= n; });
  }

 private:
  void loop() {
    for (;;) {
      std::function<void()> job;
      {
        std::unique_lock<std::mutex> l(m_);
        cv_.wait(l, [this] { return stop_ || !jobs_.empty(); });
        if (jobs_.empty()) return;
        job = std::move(jobs_.front());
        jobs_.pop_front();
      }
      done_.notify_all();  // the queue shrank
      job();               // jobs catch their own exceptions
      {
        std::lock_guard<std::mutex> l(m_);
        --pending_;
      }
      done_.notify_all();
    }
  }
  std::vector<std::thread> threads_;
  std::deque<std::function<void()>> jobs_;
  std::mutex m_;
  std::condition_variable cv_, done_;
  std::size_t pending_ = 0;
  bool stop_ = false;
};

/// The records of the run, keyed by (object index, seed, configuration index); the store file
/// (results.jsonl, one record a line) is rewritten atomically after each new record, so an
/// interrupted run loses at most the trials in flight.
class RecordStore {
 public:
  using Key = std::tuple<int, std::uint64_t, std::size_t>;
  explicit RecordStore(std::string path) : path_(std::move(path)) {}
  bool has(const Key& k) const {
    std::lock_guard<std::mutex> l(m_);
    return records_.count(k) > 0;
  }
  void put(const Key& k, TrialRecord r, bool persist = true) {
    std::lock_guard<std::mutex> l(m_);
    records_[k] = std::move(r);
    if (persist) writeLocked();
  }
  void write() {
    std::lock_guard<std::mutex> l(m_);
    writeLocked();
  }
  std::vector<TrialRecord> all() const {
    std::lock_guard<std::mutex> l(m_);
    std::vector<TrialRecord> out;
    for (const auto& [k, r] : records_) out.push_back(r);
    return out;
  }

 private:
  void writeLocked() {
    std::string text;
    for (const auto& [k, r] : records_) text += recordToJson(r) + "\n";
    writeFileAtomic(path_, text);
  }
  std::string path_;
  mutable std::mutex m_;
  std::map<Key, TrialRecord> records_;
};

std::string driverGraphYaml(const std::string& hand_urdf, const std::string& driver_class) {
  return "poegrasp_config: 1\ncomponents:\n  hand:\n    class: urdf_hand\n    params:\n      urdf: \"" + hand_urdf +
         "\"\n  driver:\n    class: " + driver_class + "\n    params:\n      hand: \"@hand\"\n";
}

std::string sanitise(const std::string& s) {
  std::string o;
  for (char c : s) o += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.') ? c : '_';
  return o;
}

struct PreparedConfiguration {
  ResolvedConfiguration resolved;
  PlanRequest request;
  PlanSetup setup;
  std::shared_ptr<const HandDriver> driver;
  std::size_t plan_source = 0;  ///< index of the configuration whose plans this one reuses (itself if none)
};

/// Everything a trial's executions need, shared by the configurations of one scan.
struct ScanShared {
  std::shared_ptr<const ObjectModel> object;
  ScanResult scan;
  std::shared_ptr<const LinkSurfaceDistance> surface;  ///< of the full mesh as placed
};

/// Executes one planned grasp; the approach as planned (a lone grasp if it has no path).
ExecutionResult executeGrasp(const HandDriver& driver, const PlannedGrasp& g, const ScanShared& s, bool disturbance) {
  ExecutionRequest req;
  req.approach = g.approach;
  if (req.approach.empty()) req.approach = {Waypoint{g.grasp.wrist, g.grasp.joints}};
  req.object = s.object;
  req.object_pose = s.scan.placement.pose();
  req.options.disturbance = disturbance;
  return driver.execute(req);
}

/// The executions, measurements and picture of one planned trial; fills `r`.
void runExecutions(TrialRecord& r, const PreparedConfiguration& pc, const GraspsFile& plan, const ScanShared& s,
                   const EvalOptions& o) {
  const auto t0 = Clock::now();
  const PlannedGrasp& first = plan.grasps.front();
  const Hand& hand = pc.setup.planner->hand();
  r.error_stage = "execute";  // cleared below once the first choice has run
  r.error.clear();
  // Penetration at the grasp pose against the full mesh (the planner saw only the scan).
  r.penetration_mm = 1000.0 * s.surface->penetration(hand, viz::handLinkPoses(hand, first.grasp.wrist, first.grasp.joints));
  const ExecutionResult e1 = executeGrasp(*pc.driver, first, s, true);
  r.executed = true;
  r.error_stage.clear();
  r.first_success = e1.success;
  r.first_outcome = toString(e1.outcome);
  r.first_reason = e1.reason;
  r.hold_displacement_mm = 1000.0 * e1.hold_displacement;
  r.hold_rotation_deg = e1.hold_rotation * 180.0 / M_PI;
  r.approach_contacts = e1.approach_contacts;
  r.approach_recorded = true;
  r.grasp_contacts = e1.grasp_contacts;
  r.approach_displacement_mm = 1000.0 * e1.approach_displacement;
  r.squeeze_displacement_mm = 1000.0 * e1.squeeze_displacement;
  r.disturbance_run = e1.disturbance.run;
  r.disturbance_success = e1.disturbance.run && e1.disturbance.success;
  for (std::size_t i = 0; i < 6; ++i) {
    r.disturbance_displacement_mm = std::max(r.disturbance_displacement_mm, 1000.0 * e1.disturbance.displacement[i]);
    r.disturbance_rotation_deg = std::max(r.disturbance_rotation_deg, e1.disturbance.rotation[i] * 180.0 / M_PI);
  }
  // "1st or 2nd choice": the best grasp of the second-best type, run only when the first failed
  // (a success of the first decides the verdict either way; this halves the execution time).
  for (const PlannedGrasp& g : plan.grasps)
    if (g.type_name != first.type_name) {
      r.second_available = true;
      r.second_type = g.type_name;
      if (e1.success) {
        r.second_outcome = "not_run";
        r.second_reason = "the first choice succeeded";
      } else {
        try {
          const ExecutionResult e2 = executeGrasp(*pc.driver, g, s, false);
          r.second_success = e2.success;
          r.second_outcome = toString(e2.outcome);
          r.second_reason = e2.reason;
        } catch (const Interrupted&) {
          throw;
        } catch (const std::exception& e) {
          r.second_outcome = "error";
          r.second_reason = e.what();
        }
      }
      break;
    }
  r.either_success = r.first_success || r.second_success;
  r.seconds_execution = since(t0);
  if (o.pictures) {
    try {
      viz::SceneContent scene;
      scene.cloud = s.scan.cloud.points;
      scene.mesh = s.scan.world_mesh;
      viz::PictureOptions po;
      po.width = 480;
      po.height = 360;
      po.view = viz::View::Iso;
      const viz::Image img = viz::renderGraspGrid(scene, hand, {first}, {1}, po, 1);
      const std::string rel = "pictures/" + sanitise(r.configuration) + "/" + std::to_string(r.object_index) + "_" +
                              sanitise(r.object) + "_s" + std::to_string(r.seed) + ".png";
      fs::create_directories((fs::path(o.out_dir) / rel).parent_path());
      viz::savePng((fs::path(o.out_dir) / rel).string(), img);
      r.picture = rel;
    } catch (const Interrupted&) {
      throw;
    } catch (const std::exception& e) {
      log::warn("evaluate: no picture of " + r.object + " seed " + std::to_string(r.seed) + ": " + e.what());
    }
  }
}

std::string verdictLine(const TrialRecord& r) {
  if (!r.error_stage.empty()) return r.error_stage + " failed: " + r.error;
  if (r.grasps == 0) return "no grasp planned";
  std::string s = std::string(r.first_success ? "ok" : r.first_outcome) + " (" + r.first_type + ")";
  if (!r.first_success && r.second_available) s += ", 2nd " + r.second_outcome + " (" + r.second_type + ")";
  s += r.disturbance_success ? ", disturbance ok" : ", disturbance failed";
  char buf[64];
  std::snprintf(buf, sizeof buf, ", plan %.1f s", r.seconds_total);
  return s + buf;
}

}  // namespace

EvalResult runEvaluation(const EvalOptions& o, const PluginHost& host) {
  const auto t_start = Clock::now();
  o.validate();
  const std::vector<EvalObject> objects = expandObjects(o.objects);
  std::error_code ec;
  fs::create_directories(o.out_dir, ec);
  if (!fs::is_directory(o.out_dir)) throw InputError("--out " + o.out_dir + ": cannot create the directory");
  fs::create_directories(fs::path(o.out_dir) / "configs", ec);

  // The model: the given one, else the run's own (learned once from the shipped demonstrations).
  detail::ReportInput report;
  report.options = &o;
  report.objects = objects;
  report.model_path = o.model_path;
  if (report.model_path.empty()) {
    report.model_path = (fs::path(o.out_dir) / "model.json").string();
    if (!(o.resume && fs::exists(report.model_path))) {
      log::info("evaluate: learning the shipped demonstrations into " + report.model_path);
      const auto hand = loadUrdfHand(o.hand_urdf.empty() ? defaultHandUrdfPath() : o.hand_urdf);
      std::vector<Demonstration> demos;
      for (const auto& p : shippedDemonstrationPaths()) demos.push_back(loadDemonstration(p, hand->description().numJoints()));
      saveModel(report.model_path, learnModel(*hand, demos, LearningOptions{}, FeatureOptions{}));
      report.model_learned = true;
    }
  }
  report.model_path = fs::absolute(report.model_path).string();
  const auto model = std::make_shared<const ModelFile>(loadModel(report.model_path));
  const std::string model_hash = fnv1a(readFile(report.model_path));

  // Every configuration is built before any trial runs: a bad one is the user's error (exit 2).
  std::vector<PreparedConfiguration> configs;
  const std::string hand_urdf = fs::absolute(o.hand_urdf.empty() ? defaultHandUrdfPath() : o.hand_urdf).string();
  for (const EvalConfiguration& c : o.configurations) {
    PreparedConfiguration pc;
    pc.resolved.request = c;
    pc.request.preset = c.preset;
    pc.request.config = c.config;
    pc.request.overrides = c.plan_overrides;
    pc.request.threads = o.threads;
    try {
      pc.setup = setupPlanner(pc.request, host);
      const ComponentGraph dg = ComponentGraph::loadString(driverGraphYaml(hand_urdf, o.driver_class),
                                                           "<evaluate: driver of configuration " + c.name + ">", host,
                                                           c.driver_overrides);
      pc.driver = dg.instantiateAs<HandDriver>("driver");
      const auto dhand = dg.instantiateAs<Hand>("hand");
      if (dhand->description().name != pc.setup.planner->hand().description().name)
        throw InputError("the planner's hand is '" + pc.setup.planner->hand().description().name +
                         "', the driver's hand is '" + dhand->description().name + "'");
      checkModelHand(*model, pc.setup.planner->hand(), report.model_path);
      pc.resolved.driver_yaml = dg.toYaml();
    } catch (const InputError& e) {
      throw InputError("configuration '" + c.name + "': " + e.what());
    }
    pc.resolved.planner_yaml = pc.setup.config_yaml;
    // Threads do not change results (Planner::plan), so they do not enter the hash: it is taken
    // over the graph resolved without --threads (the resolved graph above holds the count), so
    // a run resumed with another --threads keeps its trials.
    std::string hashed_planner_yaml = pc.resolved.planner_yaml;
    if (pc.request.threads) {
      PlanRequest unthreaded = pc.request;
      unthreaded.threads.reset();
      hashed_planner_yaml = setupPlanner(unthreaded, host).config_yaml;
    }
    pc.resolved.hash = fnv1a("poegrasp-evaluate/2\nviews " + std::to_string(o.views) + "\nmodel " + model_hash + "\n" +
                             hashed_planner_yaml + "\n" + pc.resolved.driver_yaml);
    pc.plan_source = configs.size();
    for (std::size_t k = 0; k < configs.size(); ++k)
      if (configs[k].resolved.planner_yaml == pc.resolved.planner_yaml) {
        pc.plan_source = k;
        pc.resolved.shares_plans_with = configs[k].resolved.request.name;
        break;
      }
    pc.resolved.planner_file = "configs/" + c.name + ".planner.yaml";
    pc.resolved.driver_file = "configs/" + c.name + ".driver.yaml";
    writeFileAtomic((fs::path(o.out_dir) / pc.resolved.planner_file).string(), pc.resolved.planner_yaml);
    writeFileAtomic((fs::path(o.out_dir) / pc.resolved.driver_file).string(), pc.resolved.driver_yaml);
    configs.push_back(std::move(pc));
  }
  for (int s = o.first_seed; s < o.first_seed + o.seeds; ++s) report.seeds.push_back(static_cast<std::uint64_t>(s));
  report.trials_total = objects.size() * report.seeds.size() * configs.size();
  for (const auto& pc : configs) report.configurations.push_back(pc.resolved);

  // Trial seeds (header comment): yaw, scan seed, plan seed from Rng(seed, object index).
  struct TrialSeeds {
    double yaw;
    std::uint64_t scan, plan;
  };
  auto trialSeeds = [](std::uint64_t seed, int index) {
    Rng rng(seed, static_cast<std::uint64_t>(index));
    TrialSeeds t;
    t.yaw = rng.uniform(0.0, 2.0 * M_PI);
    t.scan = rng.next();
    t.plan = rng.next();
    return t;
  };

  RecordStore store((fs::path(o.out_dir) / "results.jsonl").string());
  const std::string store_path = (fs::path(o.out_dir) / "results.jsonl").string();
  if (o.resume && fs::exists(store_path)) {
    const std::string previous = readFile(store_path);
    std::istringstream in(previous);
    std::string line;
    std::size_t n = 0, kept = 0, records = 0;
    while (std::getline(in, line)) {
      ++n;
      if (line.empty()) continue;
      TrialRecord r;
      ++records;
      try {
        r = recordFromJson(line, store_path + ":" + std::to_string(n));
      } catch (const InputError& e) {
        log::warn(std::string("evaluate: ") + e.what() + "; that trial runs again");
        continue;
      }
      // A record is reused only for the same object at the same place in the list (the yaw
      // depends on it), the same seed and a configuration of the same name and hash.
      if (r.object_index < 0 || r.object_index >= static_cast<int>(objects.size()) ||
          objects[r.object_index].source != r.object_source)
        continue;
      for (std::size_t c = 0; c < configs.size(); ++c)
        if (configs[c].resolved.request.name == r.configuration && configs[c].resolved.hash == r.config_hash &&
            r.seed >= static_cast<std::uint64_t>(o.first_seed) &&
            r.seed < static_cast<std::uint64_t>(o.first_seed) + static_cast<std::uint64_t>(o.seeds) &&
            std::abs(trialSeeds(r.seed, r.object_index).yaw - r.yaw) < 1e-9) {
          store.put({r.object_index, r.seed, c}, r, false);
          ++kept;
        }
    }
    log::info("evaluate: --resume: " + std::to_string(kept) + " finished trials kept from " + store_path);
    if (kept < records) {
      // The store is rewritten below with this run's records only: keep the old one whole, so
      // trials of another configuration (or another objects list) are not lost.
      std::string keep_path;
      for (int k = 1;; ++k) {
        keep_path = store_path + ".previous-" + std::to_string(k);
        if (!fs::exists(keep_path)) break;
      }
      writeFileAtomic(keep_path, previous);
      log::warn("evaluate: --resume: " + std::to_string(records - kept) + " of " + std::to_string(records) +
                " stored trials do not match this run (another configuration, hash, objects list or seed count) "
                "and run again; the old store is kept as " + keep_path);
    }
  }
  store.write();  // without --resume, an old store is replaced

  ScanOptions scan_options;
  scan_options.views = o.views;
  const int workers = o.workers > 0 ? o.workers : std::max(1, o.threads.value_or(1));
  std::size_t trials_run = 0;
  bool interrupted = false;
  {
    WorkerPool pool(workers);
    std::mutex log_mutex;
    for (std::size_t i = 0; i < objects.size() && !interrupted; ++i) {
      if (interrupt::requested()) {
        interrupted = true;
        break;
      }
      const EvalObject& eo = objects[i];
      const int oi = static_cast<int>(i);
      std::shared_ptr<const ObjectModel> object;
      std::string load_error;
      log::info("evaluate: [" + std::to_string(i + 1) + "/" + std::to_string(objects.size()) + "] " + eo.name);
      for (std::uint64_t seed : report.seeds) {
        if (interrupted) break;
        const TrialSeeds ts = trialSeeds(seed, oi);
        std::vector<std::size_t> todo;
        for (std::size_t c = 0; c < configs.size(); ++c)
          if (!store.has({oi, seed, c})) todo.push_back(c);
        if (todo.empty()) continue;
        auto base = [&](std::size_t c) {
          TrialRecord r;
          r.object_index = oi;
          r.object = eo.name;
          r.object_source = eo.source;
          r.seed = seed;
          r.configuration = configs[c].resolved.request.name;
          r.config_hash = configs[c].resolved.hash;
          r.yaw = ts.yaw;
          return r;
        };
        auto failAll = [&](const std::string& stage, const std::string& what) {
          for (std::size_t c : todo) {
            TrialRecord r = base(c);
            r.error_stage = stage;
            r.error = what;
            store.put({oi, seed, c}, r);
            ++trials_run;
          }
          log::warn("evaluate: " + eo.name + " seed " + std::to_string(seed) + ": " + stage + " failed: " + what);
        };
        if (!object && load_error.empty()) {
          try {
            object = std::make_shared<const ObjectModel>(loadEvalObject(eo));
          } catch (const Interrupted&) {
            interrupted = true;
            break;
          } catch (const std::exception& e) {
            load_error = e.what();
          }
        }
        if (!load_error.empty()) {
          failAll("load", load_error);
          continue;
        }
        auto shared = std::make_shared<ScanShared>();
        shared->object = object;
        try {
          shared->scan = scanMesh(object->mesh, ts.yaw, scan_options, ts.scan);
          shared->surface = std::make_shared<const LinkSurfaceDistance>(shared->scan.world_mesh, 0.0015);
        } catch (const Interrupted&) {
          interrupted = true;
          break;
        } catch (const std::exception& e) {
          failAll("scan", e.what());
          continue;
        }
        std::map<std::size_t, std::shared_ptr<const GraspsFile>> plans;  // by plan source
        for (std::size_t c : todo) {
          if (interrupt::requested()) {
            interrupted = true;
            break;
          }
          const PreparedConfiguration& pc = configs[c];
          TrialRecord r = base(c);
          r.cloud_points = shared->scan.cloud.size();
          std::shared_ptr<const GraspsFile> plan;
          try {
            auto it = plans.find(pc.plan_source);
            if (it != plans.end()) {
              plan = it->second;
            } else {
              PlanRequest req = configs[pc.plan_source].request;
              req.seed = ts.plan;
              plan = std::make_shared<const GraspsFile>(runPlan(configs[pc.plan_source].setup, model, report.model_path,
                                                                shared->scan.cloud, "<scan of " + eo.name + ">", req));
              plans[pc.plan_source] = plan;
              if (o.save_grasps) {
                GraspsFile saved = *plan;
                saved.object_pose = shared->scan.placement.pose();
                const std::string rel = "grasps/" + sanitise(configs[pc.plan_source].resolved.request.name) + "/" +
                                        std::to_string(oi) + "_" + sanitise(eo.name) + "_s" + std::to_string(seed) + ".json";
                fs::create_directories((fs::path(o.out_dir) / rel).parent_path());
                saveGrasps((fs::path(o.out_dir) / rel).string(), saved);
                // The scan the plan was made from, beside it (world frame), so that a plan can be
                // re-planned or re-ranked without re-scanning.
                savePointCloud((fs::path(o.out_dir) / fs::path(rel).replace_extension(".pcd")).string(),
                               shared->scan.cloud);
              }
            }
          } catch (const Interrupted&) {
            interrupted = true;
            break;
          } catch (const std::exception& e) {
            r.error_stage = "plan";
            r.error = e.what();
          }
          ++trials_run;
          if (plan) {
            r.grasps = plan->grasps.size();
            r.seconds_query = plan->seconds_query;
            r.seconds_optimisation = plan->seconds_optimisation;
            r.seconds_total = plan->seconds_total;
            if (!plan->grasps.empty()) {
              r.first_type = plan->grasps.front().type_name;
              r.first_log_normalised = plan->grasps.front().grasp.log_normalised;
            }
          }
          const std::string label = "evaluate: [" + std::to_string(i + 1) + "/" + std::to_string(objects.size()) + "] " +
                                    eo.name + " seed " + std::to_string(seed) + " " + r.configuration + ": ";
          if (!plan || plan->grasps.empty()) {
            log::info(label + verdictLine(r));
            store.put({oi, seed, c}, r);
            continue;
          }
          pool.submit([&store, &o, &log_mutex, &pc, plan, shared, r, label, key = RecordStore::Key{oi, seed, c}]() mutable {
            try {
              runExecutions(r, pc, *plan, *shared, o);
            } catch (const Interrupted&) {
              return;  // not stored: a resumed run does it again
            } catch (const std::exception& e) {
              r.error = e.what();  // error_stage is "execute" (set by runExecutions)
              if (r.error_stage.empty()) r.error_stage = "execute";
            }
            try {
              store.put(key, r);
            } catch (const std::exception& e) {
              log::warn(std::string("evaluate: cannot store a record: ") + e.what());
            }
            std::lock_guard<std::mutex> l(log_mutex);
            log::info(label + verdictLine(r));
          });
          // Plans run ahead of the executions by at most a few trials.
          pool.waitQueueBelow(static_cast<std::size_t>(2 * workers));
        }
      }
    }
    pool.wait();
  }
  if (interrupt::requested()) interrupted = true;

  EvalResult result;
  result.records = store.all();
  for (const auto& pc : configs) result.summaries.push_back(summarise(result.records, pc.resolved.request.name));
  result.trials_total = report.trials_total;
  result.trials_run = trials_run;
  result.interrupted = interrupted;
  result.wall_seconds = since(t_start);
  report.trials_run = trials_run;
  report.interrupted = interrupted;
  report.wall_seconds = result.wall_seconds;
  result.report_md = (fs::path(o.out_dir) / "report.md").string();
  result.report_json = (fs::path(o.out_dir) / "report.json").string();
  writeFileAtomic(result.report_json, detail::reportJson(report, result.records, result.summaries));
  writeFileAtomic(result.report_md, detail::reportMarkdown(report, result.records, result.summaries));
  if (interrupted)
    log::warn("evaluate: interrupted; the report covers " + std::to_string(result.records.size()) + " of " +
              std::to_string(result.trials_total) + " trials (--resume continues)");
  return result;
}

}  // namespace poegrasp::eval
