#include "poegrasp/inference/grasp_io.hpp"

#include <nlohmann/json.hpp>

#include "poegrasp/core/error.hpp"
#include "poegrasp/core/io.hpp"

namespace poegrasp {

using nlohmann::json;

namespace {
json poseJson(const Pose& p) {
  return {{"position", {p.p.x(), p.p.y(), p.p.z()}}, {"quaternion_wxyz", {p.q.w(), p.q.x(), p.q.y(), p.q.z()}}};
}
Pose poseFrom(const json& j) {
  const auto p = j.at("position").get<std::vector<double>>();
  const auto q = j.at("quaternion_wxyz").get<std::vector<double>>();
  if (p.size() != 3 || q.size() != 4) throw InputError("pose needs position[3] and quaternion_wxyz[4]");
  // normalized() leaves a zero quaternion zero: no rotation at all, NaN frames downstream.
  if (!(Quat(q[0], q[1], q[2], q[3]).norm() > 1e-6)) throw InputError("pose has a zero quaternion");
  return Pose(Vec3(p[0], p[1], p[2]), Quat(q[0], q[1], q[2], q[3]).normalized());
}
json vec(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }
Eigen::VectorXd vecFrom(const json& j) {
  const auto v = j.get<std::vector<double>>();
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}
// JSON has no infinity: a term that was not evaluated is written as null.
json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
double numFrom(const json& j) { return j.is_null() ? -std::numeric_limits<double>::infinity() : j.get<double>(); }
}  // namespace

std::string graspsToJson(const GraspsFile& f) {
  json j;
  j["format"] = "poegrasp-grasps";
  j["version"] = GraspsFile::kVersion;
  j["units"] = "metres, radians; quaternions (w, x, y, z); log values are natural logs";
  j["hand"] = f.hand;
  j["joint_names"] = f.joint_names;
  j["seed"] = f.seed;
  j["threads"] = f.threads;
  j["model"] = f.model_path;
  j["cloud"] = f.cloud_path;
  j["preset"] = f.preset;
  j["object_pose"] = f.object_pose ? poseJson(*f.object_pose) : json(nullptr);
  j["object"] = f.object_path;
  j["timings"] = {{"query_densities_s", f.seconds_query}, {"optimisation_s", f.seconds_optimisation}, {"total_s", f.seconds_total}};
  json stages = json::array();
  for (const OptimiserReport& r : f.stages)
    stages.push_back({{"optimiser", r.name},
                      {"seconds", r.seconds},
                      {"evaluations", r.evaluations},
                      {"collision_evaluations", r.collision_evaluations},
                      {"candidates_in", r.candidates_in},
                      {"candidates_out", r.candidates_out}});
  j["timings"]["stages"] = stages;
  j["candidates"] = {{"seeds_per_type", f.seeds_per_type}, {"final", f.candidates_final}, {"collision_free", f.candidates_collision_free}, {"returned", f.grasps.size()}};
  j["grasp_types"] = f.type_names;
  j["query_density_weight_sums"] = f.density_weight_sums;
  json grasps = json::array();
  int rank = 1;
  for (const PlannedGrasp& p : f.grasps) {
    const Grasp& g = p.grasp;
    json approach = json::array();
    for (const Waypoint& w : p.approach) approach.push_back({{"wrist", poseJson(w.wrist)}, {"joints", vec(w.joints)}});
    grasps.push_back({{"rank", rank++},
                      {"type", p.type_name},
                      {"log_likelihood_normalised", num(g.log_normalised)},
                      {"log_likelihood", num(g.log_likelihood)},
                      {"terms", {{"contact", num(g.log_contact)}, {"configuration", num(g.log_configuration)}, {"collision", num(g.log_collision)}}},
                      {"wrist", poseJson(g.wrist)},
                      {"joints", vec(g.joints)},
                      {"candidate_id", g.id},
                      {"seed_link", g.seed_link},
                      {"approach", approach}});
  }
  j["grasps"] = grasps;
  j["config"] = f.config_yaml;
  return j.dump(1) + "\n";
}

void saveGrasps(const std::string& path, const GraspsFile& f) { writeFileAtomic(path, graspsToJson(f)); }

GraspsFile loadGrasps(const std::string& path) {
  const std::string text = readFile(path);
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    throw InputError(path + ": not a grasps file (JSON parse error at byte " + std::to_string(e.byte) + ")");
  } catch (const json::exception& e) {
    // Not only syntax errors: a number too large for a double is out_of_range (found by fuzzing).
    throw InputError(path + ": not a grasps file (" + std::string(e.what()) + ")");
  }
  if (!j.is_object() || !j.contains("format") || !j["format"].is_string() || j["format"] != "poegrasp-grasps")
    throw InputError(path + ": not a poegrasp grasps file (no \"format\": \"poegrasp-grasps\")");
  const int version = j.contains("version") && j["version"].is_number_integer() ? j["version"].get<int>() : -1;
  if (version != GraspsFile::kVersion)
    throw InputError(path + ": grasps file version " + std::to_string(version) + ", this poegrasp reads " +
                     std::to_string(GraspsFile::kVersion));
  GraspsFile f;
  try {
    f.hand = j.at("hand");
    f.joint_names = j.at("joint_names").get<std::vector<std::string>>();
    f.seed = j.at("seed");
    f.threads = j.value("threads", 1);
    f.model_path = j.value("model", "");
    f.cloud_path = j.value("cloud", "");
    f.preset = j.value("preset", "");
    f.object_path = j.value("object", "");
    if (j.contains("object_pose") && !j["object_pose"].is_null()) f.object_pose = poseFrom(j["object_pose"]);
    f.seconds_query = j.at("timings").at("query_densities_s");
    f.seconds_optimisation = j.at("timings").at("optimisation_s");
    f.seconds_total = j.at("timings").at("total_s");
    for (const json& js : j.at("timings").value("stages", json::array())) {
      OptimiserReport r;
      r.name = js.at("optimiser").get<std::string>();
      r.seconds = js.at("seconds").get<double>();
      r.evaluations = js.at("evaluations").get<std::size_t>();
      r.collision_evaluations = js.value("collision_evaluations", std::size_t{0});
      r.candidates_in = js.at("candidates_in").get<std::size_t>();
      r.candidates_out = js.at("candidates_out").get<std::size_t>();
      f.stages.push_back(r);
    }
    f.candidates_final = j.at("candidates").at("final");
    f.candidates_collision_free = j.at("candidates").at("collision_free");
    f.seeds_per_type = j.at("candidates").value("seeds_per_type", std::vector<std::size_t>{});
    f.type_names = j.value("grasp_types", std::vector<std::string>{});
    f.density_weight_sums = j.value("query_density_weight_sums", std::vector<std::vector<double>>{});
    f.config_yaml = j.value("config", "");
    for (const json& jg : j.at("grasps")) {
      PlannedGrasp p;
      p.type_name = jg.at("type");
      Grasp& g = p.grasp;
      g.log_normalised = numFrom(jg.at("log_likelihood_normalised"));
      g.log_likelihood = numFrom(jg.at("log_likelihood"));
      g.log_contact = numFrom(jg.at("terms").at("contact"));
      g.log_configuration = numFrom(jg.at("terms").at("configuration"));
      g.log_collision = numFrom(jg.at("terms").at("collision"));
      g.wrist = poseFrom(jg.at("wrist"));
      g.joints = vecFrom(jg.at("joints"));
      if (g.joints.size() != static_cast<Eigen::Index>(f.joint_names.size()))
        throw InputError("grasp " + std::to_string(jg.value("rank", 0)) + " has " + std::to_string(g.joints.size()) +
                         " joints, the file names " + std::to_string(f.joint_names.size()));
      g.id = jg.value("candidate_id", 0ULL);
      g.seed_link = jg.value("seed_link", -1);
      for (size_t t = 0; t < f.type_names.size(); ++t)
        if (f.type_names[t] == p.type_name) g.type = static_cast<int>(t);
      for (const json& w : jg.at("approach")) p.approach.push_back(Waypoint{poseFrom(w.at("wrist")), vecFrom(w.at("joints"))});
      if (p.approach.empty()) throw InputError("grasp " + std::to_string(jg.value("rank", 0)) + " has an empty approach path");
      f.grasps.push_back(std::move(p));
    }
  } catch (const InputError& e) {
    throw InputError(path + ": " + e.what());
  } catch (const json::exception& e) {
    throw InputError(path + ": malformed grasps file: " + e.what());
  }
  return f;
}

}  // namespace poegrasp
