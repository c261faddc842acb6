// `poegrasp hand info|fk`: what a hand model is (joints, couplings, links, frames) and where its
// links and fingertips are for a joint vector (Eq. 22, forward kinematics).
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "command.hpp"
#include "poegrasp/core/error.hpp"
#include "poegrasp/hand/urdf_hand.hpp"

namespace poegrasp::app {
namespace {

using nlohmann::ordered_json;

std::vector<double> parseNumbers(const std::string& text, const std::string& option) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string tok;
  while (std::getline(ss, tok, ',')) {
    const auto b = tok.find_first_not_of(" \t"), e = tok.find_last_not_of(" \t");
    const std::string t = b == std::string::npos ? "" : tok.substr(b, e - b + 1);
    size_t used = 0;
    double x = 0;
    try {
      x = std::stod(t, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (t.empty() || used != t.size() || !std::isfinite(x))
      throw InputError(option + ": '" + t + "' (value " + std::to_string(v.size() + 1) + ") is not a finite number");
    v.push_back(x);
  }
  return v;
}

ordered_json poseJson(const Pose& p) {
  const Quat q = quatCanonical(p.q);
  return {{"position", {p.p.x(), p.p.y(), p.p.z()}}, {"quaternion_wxyz", {q.w(), q.x(), q.y(), q.z()}}};
}

const char* kUnits = "metres, radians; quaternions w,x,y,z";

void info(const std::string& hand_path, bool json) {
  const auto hand = loadUrdfHand(hand_path);
  const auto& d = hand->description();
  if (json) {
    ordered_json j;
    j["hand"] = d.name;
    j["source"] = hand->sourcePath();
    j["units"] = kUnits;
    j["joints"] = ordered_json::array();
    for (int i = 0; i < d.numJoints(); ++i) {
      const auto& J = d.joints[i];
      ordered_json o{{"index", i}, {"name", J.name}, {"lower", J.lower}, {"upper", J.upper},
                     {"velocity_limit", J.velocity_limit}, {"effort_limit", J.effort_limit},
                     {"parent_link", d.links[J.parent_link].name}, {"child_link", d.links[J.child_link].name},
                     {"axis", {J.axis.x(), J.axis.y(), J.axis.z()}}};
      if (J.mimic_of >= 0)
        o["mimic"] = {{"joint", d.joints[J.mimic_of].name}, {"multiplier", J.multiplier}, {"offset", J.offset}};
      else
        o["mimic"] = nullptr;
      j["joints"].push_back(o);
    }
    j["links"] = ordered_json::array();
    for (const auto& L : d.links) {
      ordered_json pieces = ordered_json::array();
      for (const auto& c : L.collision)
        pieces.push_back({{"vertices", c.vertices.size()}, {"triangles", c.triangles.size()}, {"volume_m3", c.volume()}});
      j["links"].push_back({{"name", L.name},
                            {"parent", L.parent_link >= 0 ? ordered_json(d.links[L.parent_link].name) : ordered_json(nullptr)},
                            {"joint", L.parent_joint >= 0 ? ordered_json(d.joints[L.parent_joint].name) : ordered_json(nullptr)},
                            {"contact", L.contact},
                            {"collision", pieces}});
    }
    j["frames"] = ordered_json::array();
    for (const auto& F : d.frames) {
      ordered_json f{{"name", F.name}, {"link", d.links[F.link].name}};
      f["offset"] = poseJson(F.offset);
      j["frames"].push_back(f);
    }
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::printf("hand %s (%s)\nunits: %s\n", d.name.c_str(), hand->sourcePath().c_str(), kUnits);
  std::printf("%d joints:\n", d.numJoints());
  for (int i = 0; i < d.numJoints(); ++i) {
    const auto& J = d.joints[i];
    std::printf("  %2d %-20s [% .6f, % .6f]", i, J.name.c_str(), J.lower, J.upper);
    if (J.mimic_of >= 0)
      std::printf("  = %g * %s + %g", J.multiplier, d.joints[J.mimic_of].name.c_str(), J.offset);
    std::printf("\n");
  }
  std::printf("%d links:\n", d.numLinks());
  for (const auto& L : d.links) {
    std::printf("  %-20s parent %-16s", L.name.c_str(), L.parent_link >= 0 ? d.links[L.parent_link].name.c_str() : "-");
    if (L.hasGeometry()) std::printf(" %zu convex piece(s)%s", L.collision.size(), L.contact ? ", contact" : "");
    std::printf("\n");
  }
  std::printf("%zu frames:\n", d.frames.size());
  for (const auto& F : d.frames) {
    const Vec3& o = F.offset.p;
    std::printf("  %-20s on %-16s at (%g, %g, %g)\n", F.name.c_str(), d.links[F.link].name.c_str(), o.x(), o.y(), o.z());
  }
}

void fk(const std::string& hand_path, const std::string& joints_text, const std::string& wrist_text, bool json) {
  const auto hand = loadUrdfHand(hand_path);
  const auto& d = hand->description();
  const std::vector<double> qv = parseNumbers(joints_text, "--joints");
  if (static_cast<int>(qv.size()) != d.numJoints())
    throw InputError("--joints: hand '" + d.name + "' has " + std::to_string(d.numJoints()) + " joints, got " +
                     std::to_string(qv.size()) + " values (order: see `poegrasp hand info`)");
  Pose wrist;
  if (!wrist_text.empty()) {
    const std::vector<double> w = parseNumbers(wrist_text, "--wrist");
    if (w.size() != 7) throw InputError("--wrist: expected 7 values x,y,z,qw,qx,qy,qz, got " + std::to_string(w.size()));
    const Quat q(w[3], w[4], w[5], w[6]);
    const double n = q.norm();
    if (n < 1e-12) throw InputError("--wrist: the quaternion (qw,qx,qy,qz) is zero");
    if (std::abs(n - 1.0) > 1e-6)
      throw InputError("--wrist: the quaternion (qw,qx,qy,qz) is not unit (norm " + std::to_string(n) + ")");
    wrist = Pose(Vec3(w[0], w[1], w[2]), q.normalized());
  }
  const Eigen::VectorXd input = Eigen::Map<const Eigen::VectorXd>(qv.data(), static_cast<Eigen::Index>(qv.size()));
  const Eigen::VectorXd q = hand->clampAndCouple(input);
  std::vector<Pose> poses;
  hand->forwardKinematics(wrist, q, poses);
  std::vector<std::string> changed;
  for (int i = 0; i < d.numJoints(); ++i)
    if (q[i] != input[i]) changed.push_back(d.joints[i].name);
  if (json) {
    ordered_json j;
    j["hand"] = d.name;
    j["units"] = kUnits;
    j["wrist"] = poseJson(wrist);
    j["joints_input"] = qv;
    j["joints"] = std::vector<double>(q.data(), q.data() + q.size());
    j["clamped"] = !changed.empty();
    j["changed_joints"] = changed;
    j["links"] = ordered_json::array();
    for (int l = 0; l < d.numLinks(); ++l) {
      ordered_json o{{"name", d.links[l].name}};
      o.update(poseJson(poses[l]));
      j["links"].push_back(o);
    }
    j["frames"] = ordered_json::array();
    for (int f = 0; f < static_cast<int>(d.frames.size()); ++f) {
      ordered_json o{{"name", d.frames[f].name}};
      o.update(poseJson(hand->framePose(poses, f)));
      j["frames"].push_back(o);
    }
    std::cout << j.dump(2) << "\n";
    return;
  }
  std::printf("hand %s; units: %s\n", d.name.c_str(), kUnits);
  if (!changed.empty()) {
    std::printf("clamped/coupled:");
    for (const auto& c : changed) std::printf(" %s", c.c_str());
    std::printf("\n");
  }
  auto row = [](const std::string& name, const Pose& p) {
    const Quat r = quatCanonical(p.q);
    std::printf("  %-20s p (% .6f, % .6f, % .6f)  q (% .6f, % .6f, % .6f, % .6f)\n", name.c_str(), p.p.x(), p.p.y(),
                p.p.z(), r.w(), r.x(), r.y(), r.z());
  };
  std::printf("links:\n");
  for (int l = 0; l < d.numLinks(); ++l) row(d.links[l].name, poses[l]);
  std::printf("frames:\n");
  for (int f = 0; f < static_cast<int>(d.frames.size()); ++f) row(d.frames[f].name, hand->framePose(poses, f));
}

void setupHand(CLI::App& root) {
  auto* hand = root.add_subcommand("hand", "Inspect a hand model: joints, links, forward kinematics");
  hand->require_subcommand(1);
  struct Opts {
    std::string hand = defaultHandUrdfPath();
    bool json = false;
    std::string joints, wrist;
  };
  auto o = std::make_shared<Opts>();
  auto* info_cmd = hand->add_subcommand("info", "Joints (limits, couplings), links with geometry, frames");
  info_cmd->add_option("--hand", o->hand, "Hand URDF or hand.yaml (default: the DLR-HIT II)");
  info_cmd->add_flag("--json", o->json, "JSON output");
  info_cmd->callback([o] { info(o->hand, o->json); });
  auto* fk_cmd = hand->add_subcommand("fk", "Pose of every link and fingertip frame for a joint vector");
  fk_cmd->add_option("--hand", o->hand, "Hand URDF or hand.yaml (default: the DLR-HIT II)");
  fk_cmd->add_option("--joints", o->joints, "Joint values q1,...,qN in the hand's joint order (rad or m)")->required();
  fk_cmd->add_option("--wrist", o->wrist, "Wrist pose x,y,z,qw,qx,qy,qz (default: identity)");
  fk_cmd->add_flag("--json", o->json, "JSON output");
  fk_cmd->callback([o] { fk(o->hand, o->joints, o->wrist, o->json); });
}

}  // namespace
}  // namespace poegrasp::app

using poegrasp::app::setupHand;
POEGRASP_COMMAND(setupHand);
