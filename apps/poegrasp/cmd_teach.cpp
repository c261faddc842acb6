// poegrasp teach: a demonstration without a robot (geometric closing against the mesh).
#include <nlohmann/json.hpp>

#include <iostream>
#include <sstream>

#include "command.hpp"
#include "poegrasp/camera/depth_camera.hpp"
#include "poegrasp/core/error.hpp"
#include "poegrasp/core/log.hpp"
#include "poegrasp/hand/urdf_hand.hpp"
#include "poegrasp/learning/learner.hpp"
#include "poegrasp/learning/teach.hpp"

namespace poegrasp::app {
namespace {

std::vector<double> parseNumbers(const std::string& text, const std::string& what) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      std::size_t used = 0;
      const double x = std::stod(item, &used);
      if (used != item.size() || !std::isfinite(x)) throw std::invalid_argument(item);
      v.push_back(x);
    } catch (const std::exception&) {
      throw InputError(what + ": '" + item + "' is not a number");
    }
  }
  return v;
}

void setupTeach(CLI::App& root) {
  auto* c = root.add_subcommand("teach", "Make a demonstration: approach from a pre-grasp, close the fingers onto the mesh");
  struct Args {
    std::string object_dir, procedural, pregrasp, preshape, type, out, hand, closing, approach_dir = "1,0,0";
    double yaw = 0, approach = 0.0;
    bool json = false;
  };
  auto a = std::make_shared<Args>();
  c->add_option("--object", a->object_dir, "Object directory (mesh.stl)");
  c->add_option("--procedural", a->procedural, "Built-in object name (poegrasp object list)");
  c->add_option("--yaw", a->yaw, "Object yaw about z (rad) before it is lowered onto the table");
  c->add_option("--pregrasp", a->pregrasp, "Pre-grasp wrist pose x,y,z,qw,qx,qy,qz (world, m)")->required();
  c->add_option("--preshape", a->preshape, "Pre-grasp joint vector, comma-separated (rad)")->required();
  c->add_option("--approach", a->approach, "Largest wrist travel along the approach (m)");
  c->add_option("--approach-dir", a->approach_dir, "Approach direction in the hand frame (default 1,0,0: the palm normal)");
  c->add_option("--closing", a->closing, "Joints that close, comma-separated names (default: every flexion joint)");
  c->add_option("--type", a->type, "Grasp type name")->required();
  c->add_option("--hand", a->hand, "Hand URDF or hand.yaml (default: the DLR-HIT II)");
  c->add_option("--out", a->out, "Demonstration file to write (YAML)")->required();
  c->add_flag("--json", a->json, "Print the outcome (touching links, penetration) as JSON on stdout");
  c->callback([a] {
    if (a->object_dir.empty() == a->procedural.empty()) throw InputError("teach: give exactly one of --object DIR or --procedural NAME");
    const auto hand = loadUrdfHand(a->hand.empty() ? defaultHandUrdfPath() : a->hand);
    const int dof = hand->description().numJoints();
    const auto pre = parseNumbers(a->pregrasp, "--pregrasp");
    if (pre.size() != 7) throw InputError("--pregrasp: expected x,y,z,qw,qx,qy,qz (7 numbers), got " + std::to_string(pre.size()));
    const Quat q(pre[3], pre[4], pre[5], pre[6]);
    if (std::abs(q.norm() - 1.0) > 1e-3) throw InputError("--pregrasp: the quaternion (w, x, y, z) is not unit");
    const auto shape = parseNumbers(a->preshape, "--preshape");
    if (static_cast<int>(shape.size()) != dof)
      throw InputError("--preshape: the hand has " + std::to_string(dof) + " joints, got " + std::to_string(shape.size()));
    const auto dir = parseNumbers(a->approach_dir, "--approach-dir");
    if (dir.size() != 3) throw InputError("--approach-dir: expected three numbers");
    Demonstration demo;
    demo.object_procedural = a->procedural;
    demo.object_dir = a->object_dir;
    demo.object_yaw = a->yaw;
    const ObjectModel object = demonstrationObject(demo);
    const TriangleMesh world = object.mesh.transformed(placeOnTable(object.mesh, a->yaw).pose());
    TeachOptions o;
    o.approach_distance = a->approach;
    o.approach_direction = Vec3(dir[0], dir[1], dir[2]);
    if (!a->closing.empty()) {
      std::stringstream ss(a->closing);
      std::string name;
      while (std::getline(ss, name, ',')) o.closing_joints.push_back(name);
    }
    TeachResult r = teachGrasp(*hand, world, Pose(Vec3(pre[0], pre[1], pre[2]), q.normalized()),
                               Eigen::Map<const Eigen::VectorXd>(shape.data(), dof), o);
    r.demo.grasp_type = a->type;
    r.demo.object_procedural = demo.object_procedural;
    r.demo.object_dir = demo.object_dir;
    r.demo.object_yaw = a->yaw;
    saveDemonstration(a->out, r.demo);
    std::string touching;
    for (const auto& l : r.touching) touching += (touching.empty() ? "" : ", ") + l;
    if (a->json) {
      nlohmann::json j;
      j["touching"] = r.touching;
      j["max_penetration_m"] = r.max_penetration;
      j["approach_travel_m"] = r.approach_travel;
      j["table_clearance_m"] = r.table_clearance;
      j["out"] = a->out;
      std::cout << j.dump() << "\n";
    }
    log::info("approach " + std::to_string(r.approach_travel * 1000) + " mm; touching: " + (touching.empty() ? "none" : touching) +
              "; deepest penetration " + std::to_string(r.max_penetration * 1000) + " mm; wrote " + a->out);
  });
}
POEGRASP_COMMAND(setupTeach);

}  // namespace
}  // namespace poegrasp::app
