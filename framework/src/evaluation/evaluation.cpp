// Objects, configurations, records and their aggregates of the benchmark (evaluation.hpp).
#include "poegrasp/evaluation/evaluation.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include "poegrasp/core/error.hpp"
#include "poegrasp/core/io.hpp"
#include "poegrasp/math/statistics.hpp"
#include "poegrasp/mesh/triangle_mesh.hpp"

namespace poegrasp::eval {

namespace fs = std::filesystem;

namespace {

bool isMeshFile(const fs::path& p) {
  const std::string ext = fileExtension(p.string());
  return ext == "stl" || ext == "obj" || ext == "ply";
}

bool isObjectDir(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec) && fs::exists(p / "mesh.stl", ec);
}

bool validName(const std::string& n) {
  if (n.empty()) return false;
  for (char c : n)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) return false;
  return true;
}

}  // namespace

std::vector<EvalObject> expandObjects(const std::vector<std::string>& entries) {
  if (entries.empty()) throw InputError("evaluate: give at least one --objects entry");
  std::vector<EvalObject> out;
  std::set<std::string> seen;
  auto add = [&](const fs::path& p, bool bare) {
    const std::string abs = fs::absolute(p).lexically_normal().string();
    if (!seen.insert(abs).second) throw InputError("--objects: " + abs + " is given twice");
    out.push_back(EvalObject{bare ? p.stem().string() : p.filename().string(), abs, bare});
  };
  for (const std::string& e : entries) {
    fs::path p(e);
    while (!p.empty() && p.filename().empty()) p = p.parent_path();  // "dir/" -> "dir"
    std::error_code ec;
    if (!fs::exists(p, ec)) throw InputError("--objects: " + e + " does not exist");
    if (isObjectDir(p)) {
      add(p, false);
    } else if (fs::is_directory(p, ec)) {
      std::vector<fs::path> children;
      for (const auto& d : fs::directory_iterator(p, ec))
        if (isObjectDir(d.path()) || (d.is_regular_file() && isMeshFile(d.path()))) children.push_back(d.path());
      if (children.empty())
        throw InputError("--objects: " + e + " holds no object (no mesh.stl, no object directory, no .stl/.obj/.ply file)");
      std::sort(children.begin(), children.end());
      for (const auto& c : children) add(c, !fs::is_directory(c, ec));
    } else {
      add(p, true);
    }
  }
  return out;
}

ObjectModel loadEvalObject(const EvalObject& object) {
  if (!object.bare_mesh) return loadObjectDir(object.source);
  ObjectModel m;
  m.mesh = readMesh(object.source);
  m.name = object.name;
  m.source = object.source;
  return m;
}

std::string conditionPreset(int views) {
  if (views == 1) return "one-view";
  if (views == 7) return "seven-views";
  throw InputError("--views " + std::to_string(views) + ": the conditions are 1 and 7 views");
}

std::pair<std::string, std::string> parseConfigArgument(const std::string& a) {
  const auto eq = a.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == a.size())
    throw InputError("--config '" + a + "': expected NAME=GRAPH.yaml");
  return {a.substr(0, eq), a.substr(eq + 1)};
}

std::vector<EvalConfiguration> makeConfigurations(int views, const std::vector<std::pair<std::string, std::string>>& user,
                                                  bool ablations, const std::vector<std::string>& overrides) {
  const std::string preset = conditionPreset(views);
  std::vector<std::string> plan_o, driver_o;
  for (const std::string& o : overrides) {
    const auto dot = o.find(".params.");
    if (dot == std::string::npos || dot == 0 || o.find('=') == std::string::npos || o.find('=') < dot)
      throw InputError("--set '" + o + "': expected NAME.params.KEY=VALUE");
    (o.compare(0, dot, "driver") == 0 ? driver_o : plan_o).push_back(o);
  }
  std::vector<EvalConfiguration> out;
  if (user.empty()) {
    out.push_back({preset, "the " + preset + " preset (Table 1)", preset, "", plan_o, driver_o});
  } else {
    for (const auto& [name, path] : user) {
      std::error_code ec;
      if (!fs::is_regular_file(path, ec)) throw InputError("--config " + name + "=" + path + ": no such file");
      out.push_back({name, "config graph " + path, "", fs::absolute(path).string(), plan_o, driver_o});
    }
  }
  if (ablations) {
    EvalConfiguration a{"no-contact", "ablation: configuration and collision experts only (no contact experts)", preset, "",
                        plan_o, driver_o};
    a.plan_overrides.push_back("planner.params.experts=[\"@configuration\", \"@collision\"]");
    EvalConfiguration b{"no-optimisation", "ablation: the seed grasps ranked by Eq. 26, without optimisation", preset, "",
                        plan_o, driver_o};
    b.plan_overrides.push_back("planner.params.optimisers=[]");
    // The sensitivity row belongs to the configuration under test (the first one): same planner
    // graph, so it replays that configuration's plans in a simulator with friction 1.0.
    EvalConfiguration c = out.front();
    c.name = "friction-1.0";
    c.description = "sensitivity: " + out.front().name + " with sliding friction 1.0 in the simulator (0.6 otherwise)";
    c.driver_overrides.push_back("driver.params.friction=1.0");
    out.push_back(a);
    out.push_back(b);
    out.push_back(c);
  }
  std::set<std::string> names;
  for (const auto& c : out) {
    if (!validName(c.name))
      throw InputError("--config: configuration name '" + c.name + "' must be letters, digits, '_', '-' or '.'");
    if (!names.insert(c.name).second) throw InputError("--config: configuration name '" + c.name + "' is used twice");
  }
  return out;
}

void EvalOptions::validate() const {
  conditionPreset(views);
  if (seeds < 1 || seeds > 1000) throw InputError("--seeds " + std::to_string(seeds) + ": expected 1 to 1000");
  if (first_seed < 1 || first_seed > 1000000)
    throw InputError("--first-seed " + std::to_string(first_seed) + ": expected 1 to 1000000");
  if (out_dir.empty()) throw InputError("evaluate: --out REPORT_DIR is required");
  if (configurations.empty()) throw InputError("evaluate: no configuration to run");
  if (threads && (*threads < 1 || *threads > 256)) throw InputError("--threads: expected 1 to 256");
  if (workers < 0 || workers > 256) throw InputError("workers: expected 0 to 256");
  if (!model_path.empty()) {
    std::error_code ec;
    if (!fs::is_regular_file(model_path, ec)) throw InputError("--model " + model_path + ": no such file");
  }
}

std::string TrialRecord::failureReason() const {
  if (!error_stage.empty()) return error_stage + " failed: " + error;
  if (grasps == 0) return "no grasp planned";
  if (first_success) return "";
  return first_outcome + (first_reason.empty() ? "" : ": " + first_reason);
}

std::string recordToJson(const TrialRecord& r) {
  nlohmann::json j;
  j["object_index"] = r.object_index;
  j["object"] = r.object;
  j["object_source"] = r.object_source;
  j["seed"] = r.seed;
  j["configuration"] = r.configuration;
  j["config_hash"] = r.config_hash;
  j["yaw"] = r.yaw;
  j["error_stage"] = r.error_stage;
  j["error"] = r.error;
  j["cloud_points"] = r.cloud_points;
  j["grasps"] = r.grasps;
  j["seconds_query"] = r.seconds_query;
  j["seconds_optimisation"] = r.seconds_optimisation;
  j["seconds_total"] = r.seconds_total;
  j["seconds_execution"] = r.seconds_execution;
  j["executed"] = r.executed;
  j["first_type"] = r.first_type;
  j["first_log_normalised"] = std::isfinite(r.first_log_normalised) ? r.first_log_normalised : -1e300;
  j["first_success"] = r.first_success;
  j["first_outcome"] = r.first_outcome;
  j["first_reason"] = r.first_reason;
  j["penetration_mm"] = r.penetration_mm;
  j["hold_displacement_mm"] = r.hold_displacement_mm;
  j["hold_rotation_deg"] = r.hold_rotation_deg;
  if (r.approach_recorded) j["approach_contacts"] = r.approach_contacts;
  j["grasp_contacts"] = r.grasp_contacts;
  if (r.approach_displacement_mm >= 0) j["approach_displacement_mm"] = r.approach_displacement_mm;
  if (r.squeeze_displacement_mm >= 0) j["squeeze_displacement_mm"] = r.squeeze_displacement_mm;
  j["disturbance_run"] = r.disturbance_run;
  j["disturbance_success"] = r.disturbance_success;
  j["disturbance_displacement_mm"] = r.disturbance_displacement_mm;
  j["disturbance_rotation_deg"] = r.disturbance_rotation_deg;
  j["second_available"] = r.second_available;
  j["second_type"] = r.second_type;
  j["second_success"] = r.second_success;
  j["second_outcome"] = r.second_outcome;
  j["second_reason"] = r.second_reason;
  j["either_success"] = r.either_success;
  j["picture"] = r.picture;
  j["failure_reason"] = r.failureReason();
  return j.dump();
}

TrialRecord recordFromJson(const std::string& line, const std::string& source) {
  try {
    const auto j = nlohmann::json::parse(line);
    TrialRecord r;
    r.object_index = j.at("object_index").get<int>();
    r.object = j.at("object").get<std::string>();
    r.object_source = j.at("object_source").get<std::string>();
    r.seed = j.at("seed").get<std::uint64_t>();
    r.configuration = j.at("configuration").get<std::string>();
    r.config_hash = j.at("config_hash").get<std::string>();
    r.yaw = j.at("yaw").get<double>();
    r.error_stage = j.at("error_stage").get<std::string>();
    r.error = j.at("error").get<std::string>();
    r.cloud_points = j.at("cloud_points").get<std::size_t>();
    r.grasps = j.at("grasps").get<std::size_t>();
    r.seconds_query = j.at("seconds_query").get<double>();
    r.seconds_optimisation = j.at("seconds_optimisation").get<double>();
    r.seconds_total = j.at("seconds_total").get<double>();
    r.seconds_execution = j.at("seconds_execution").get<double>();
    r.executed = j.at("executed").get<bool>();
    r.first_type = j.at("first_type").get<std::string>();
    r.first_log_normalised = j.at("first_log_normalised").get<double>();
    r.first_success = j.at("first_success").get<bool>();
    r.first_outcome = j.at("first_outcome").get<std::string>();
    r.first_reason = j.at("first_reason").get<std::string>();
    r.penetration_mm = j.at("penetration_mm").get<double>();
    r.hold_displacement_mm = j.at("hold_displacement_mm").get<double>();
    r.hold_rotation_deg = j.at("hold_rotation_deg").get<double>();
    // Absent from records stored before it was recorded (session 15).
    r.approach_recorded = j.contains("approach_contacts");
    r.approach_contacts = j.value("approach_contacts", std::vector<std::string>{});
    r.grasp_contacts = j.at("grasp_contacts").get<std::vector<std::string>>();
    // Absent from records stored before they were recorded (session 16): -1.
    r.approach_displacement_mm = j.value("approach_displacement_mm", -1.0);
    r.squeeze_displacement_mm = j.value("squeeze_displacement_mm", -1.0);
    r.disturbance_run = j.at("disturbance_run").get<bool>();
    r.disturbance_success = j.at("disturbance_success").get<bool>();
    r.disturbance_displacement_mm = j.at("disturbance_displacement_mm").get<double>();
    r.disturbance_rotation_deg = j.at("disturbance_rotation_deg").get<double>();
    r.second_available = j.at("second_available").get<bool>();
    r.second_type = j.at("second_type").get<std::string>();
    r.second_success = j.at("second_success").get<bool>();
    r.second_outcome = j.at("second_outcome").get<std::string>();
    r.second_reason = j.at("second_reason").get<std::string>();
    r.either_success = j.at("either_success").get<bool>();
    r.picture = j.at("picture").get<std::string>();
    return r;
  } catch (const std::exception& e) {
    throw InputError(source + ": not a trial record (" + e.what() + ")");
  }
}

namespace {

TimeStats timeStats(std::vector<double> v) {
  TimeStats t;
  if (v.empty()) return t;
  t.median = median(v);
  t.max = *std::max_element(v.begin(), v.end());
  return t;
}

}  // namespace

ConfigSummary summarise(const std::vector<TrialRecord>& records, const std::string& configuration) {
  ConfigSummary s;
  s.configuration = configuration;
  std::vector<double> pen, tq, to, tt;
  for (const TrialRecord& r : records) {
    if (r.configuration != configuration) continue;
    ++s.trials;
    if (!r.error_stage.empty() && !r.executed) {
      ++s.errors;
      ++s.outcomes["error (" + r.error_stage + ")"];
    } else if (r.grasps == 0) {
      ++s.no_grasp;
      ++s.outcomes["no_grasp"];
    } else {
      ++s.outcomes[r.first_outcome.empty() ? "unknown" : r.first_outcome];
      if (r.first_outcome == "never_lifted") {
        // The thumb is the links named thumb* (the DLR-HIT II's and the usual URDF naming); a
        // hand without such links counts every grip as "without the thumb".
        const bool thumb = std::any_of(r.grasp_contacts.begin(), r.grasp_contacts.end(),
                                       [](const std::string& l) { return l.rfind("thumb", 0) == 0; });
        const double knocked = ConfigSummary::kKnockedAwayMm;
        if (r.grasp_contacts.empty() && r.approach_displacement_mm >= 0 && r.squeeze_displacement_mm >= 0)
          ++(r.approach_displacement_mm > knocked  ? s.never_lifted_knocked_approach
             : r.squeeze_displacement_mm > knocked ? s.never_lifted_knocked_squeeze
                                                   : s.never_lifted_missed);
        else if (r.grasp_contacts.empty())
          ++(!r.approach_recorded ? s.never_lifted_no_contact_unsplit
                                  : r.approach_contacts.empty() ? s.never_lifted_untouched_at_grasp
                                                                : s.never_lifted_pushed);
        else if (thumb) ++s.never_lifted_with_thumb;
        else ++s.never_lifted_no_thumb;
      }
    }
    if (r.grasps > 0 || r.error_stage.empty() || r.error_stage == "execute") {
      if (r.seconds_total > 0) {
        tq.push_back(r.seconds_query);
        to.push_back(r.seconds_optimisation);
        tt.push_back(r.seconds_total);
      }
    }
    if (!r.first_type.empty()) {
      ++s.first_types[r.first_type];
      if (r.first_success) ++s.first_type_successes[r.first_type];
    }
    s.first_success += r.first_success;
    s.either_success += r.either_success;
    s.disturbance_success += r.disturbance_run && r.disturbance_success;
    if (r.penetration_mm >= 0) pen.push_back(r.penetration_mm);
  }
  s.penetration_count = static_cast<int>(pen.size());
  if (!pen.empty()) {
    double sum = 0;
    for (double p : pen) sum += p;
    s.penetration_mean_mm = sum / pen.size();
    s.penetration_p95_mm = nearestRankPercentile(pen, 0.95);
  }
  s.query = timeStats(tq);
  s.optimisation = timeStats(to);
  s.total = timeStats(tt);
  return s;
}

}  // namespace poegrasp::eval
