#include "poegrasp/driver/hand_driver.hpp"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

namespace poegrasp {

using nlohmann::json;

const char* toString(ExecutionOutcome o) {
  switch (o) {
    case ExecutionOutcome::Ok: return "ok";
    case ExecutionOutcome::Infeasible: return "infeasible";
    case ExecutionOutcome::Dropped: return "dropped";
    case ExecutionOutcome::NeverLifted: return "never_lifted";
  }
  return "unknown";
}

namespace {
// JSON has no NaN or infinity.
json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
}  // namespace

std::string executionResultToJson(const ExecutionResult& r, int indent) {
  json j;
  j["success"] = r.success;
  j["outcome"] = toString(r.outcome);
  j["reason"] = r.reason;
  j["units"] = "metres, radians, seconds; quaternions (w, x, y, z)";
  j["start_penetration"] = num(r.start_penetration);
  j["squeeze_penetration"] = num(r.squeeze_penetration);
  j["hold_displacement"] = num(r.hold_displacement);
  j["hold_max_displacement"] = num(r.hold_max_displacement);
  j["hold_rotation"] = num(r.hold_rotation);
  j["final_height"] = num(r.final_height);
  j["max_rise"] = num(r.max_rise);
  j["approach_displacement"] = num(r.approach_displacement);
  j["squeeze_displacement"] = num(r.squeeze_displacement);
  j["approach_contacts"] = r.approach_contacts;
  j["grasp_contacts"] = r.grasp_contacts;
  j["contacts"] = r.contacts;
  const Pose& p = r.final_object_pose;
  j["final_object_pose"] = {{"position", {num(p.p.x()), num(p.p.y()), num(p.p.z())}},
                            {"quaternion_wxyz", {num(p.q.w()), num(p.q.x()), num(p.q.y()), num(p.q.z())}}};
  json d;
  d["run"] = r.disturbance.run;
  d["success"] = r.disturbance.success;
  json dirs = json::array();
  for (std::size_t i = 0; i < 6; ++i)
    dirs.push_back({{"direction", DisturbanceResult::kDirections[i]},
                    {"displacement", num(r.disturbance.displacement[i])},
                    {"rotation", num(r.disturbance.rotation[i])}});
  d["directions"] = dirs;
  j["disturbance"] = d;
  j["simulated_time"] = num(r.simulated_time);
  return j.dump(indent);
}

std::string executionResultSummary(const ExecutionResult& r) {
  char buf[512];
  std::string s;
  std::snprintf(buf, sizeof buf, "verdict: %s (%s): %s\n", r.success ? "success" : "failure", toString(r.outcome),
                r.reason.c_str());
  s += buf;
  std::snprintf(buf, sizeof buf,
                "start penetration %.1f mm, after the squeeze %.1f mm; hold slip %.1f mm (max %.1f mm), rotation %.1f deg; final lowest point %.3f m\n",
                1e3 * r.start_penetration, 1e3 * r.squeeze_penetration, 1e3 * r.hold_displacement, 1e3 * r.hold_max_displacement,
                r.hold_rotation * 180.0 / M_PI, r.final_height);
  s += buf;
  std::snprintf(buf, sizeof buf, "the object moved %.1f mm during the approach, %.1f mm during the squeeze\n",
                1e3 * r.approach_displacement, 1e3 * r.squeeze_displacement);
  s += buf;
  auto list = [](const std::vector<std::string>& v) {
    std::string out;
    for (const auto& n : v) out += (out.empty() ? "" : ", ") + n;
    return out.empty() ? std::string("none") : out;
  };
  s += "contacts at the grasp pose: " + list(r.approach_contacts) + "\n";
  s += "contacts after the squeeze: " + list(r.grasp_contacts) + "\n";
  s += "contacts at the end: " + list(r.contacts) + "\n";
  if (r.disturbance.run) {
    s += std::string("disturbance test: ") + (r.disturbance.success ? "success" : "failure") + "\n";
    for (std::size_t i = 0; i < 6; ++i) {
      std::snprintf(buf, sizeof buf, "  %s: moved %.1f mm, turned %.1f deg\n", DisturbanceResult::kDirections[i],
                    1e3 * r.disturbance.displacement[i], r.disturbance.rotation[i] * 180.0 / M_PI);
      s += buf;
    }
  } else {
    s += "disturbance test: not run\n";
  }
  return s;
}

}  // namespace poegrasp
