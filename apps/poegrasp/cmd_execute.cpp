// poegrasp execute: runs one planned grasp in the simulated hand driver (docs/simulation.md) and
// prints the verdict of ../shared/docs/evaluation.md. Exit 0 whatever the verdict; 2 for bad input.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>

#include "command.hpp"
#include "plugin_host_cli.hpp"
#include "poegrasp/camera/depth_camera.hpp"
#include "poegrasp/config/graph.hpp"
#include "poegrasp/core/error.hpp"
#include "poegrasp/core/io.hpp"
#include "poegrasp/core/log.hpp"
#include "poegrasp/driver/hand_driver.hpp"
#include "poegrasp/hand/urdf_hand.hpp"
#include "poegrasp/inference/grasp_io.hpp"
#include "poegrasp/learning/learner.hpp"

namespace poegrasp::app {
namespace {

namespace fs = std::filesystem;

/// The config graph of the driver: the hand (a hand.yaml's `hand` component, or a URDF) and a
/// `driver` component of class `driver_class` referring to it.
ComponentGraph driverGraph(const std::string& hand_path, const std::string& driver_class,
                           const std::vector<std::string>& overrides, const PluginHost& host) {
  const std::string driver = "  driver:\n    class: " + driver_class + "\n    params:\n      hand: \"@hand\"\n";
  const std::string ext = fileExtension(hand_path);
  if (ext == "yaml" || ext == "yml") {
    std::string text = readFile(hand_path);
    if (!text.empty() && text.back() != '\n') text += '\n';
    // The hand.yaml files are one `components:` mapping indented by two spaces: the driver joins it.
    return ComponentGraph::loadString(text + driver, hand_path, host, overrides,
                                      fs::absolute(hand_path).parent_path().string());
  }
  const std::string yaml = "poegrasp_config: 1\ncomponents:\n  hand:\n    class: urdf_hand\n    params:\n      urdf: \"" +
                           fs::absolute(hand_path).string() + "\"\n" + driver;
  return ComponentGraph::loadString(yaml, "<execute: hand " + hand_path + ">", host, overrides);
}

void setupExecute(CLI::App& root) {
  auto* c = root.add_subcommand("execute", "Execute a planned grasp in physics and judge it (docs/simulation.md)");
  struct Args {
    std::string grasps, demo, object_dir, procedural, mesh, hand, driver = "mujoco_driver";
    std::vector<std::string> overrides;
    std::size_t rank = 1;
    bool json = false, no_disturbance = false;
    std::vector<double> shift;
  };
  auto a = std::make_shared<Args>();
  c->add_option("--grasps", a->grasps, "Grasps file (poegrasp plan)");
  c->add_option("--demo", a->demo, "A demonstration file instead: executes its recorded path on its own object");
  c->add_option("--object", a->object_dir, "Object directory (mesh.stl, optional collision.obj and object.yaml)");
  c->add_option("--procedural", a->procedural, "Procedural object name (poegrasp object list)");
  c->add_option("--mesh", a->mesh, "A bare mesh file (STL, OBJ or PLY; mass 0.1 kg, decomposed if concave)");
  c->add_option("--rank", a->rank, "Which grasp: 1 is the best")->check(CLI::PositiveNumber);
  c->add_option("--hand", a->hand, "Hand URDF or hand.yaml (default: hands/dlr_hit2/hand.yaml)");
  c->add_option("--driver", a->driver, "Hand driver plugin class");
  c->add_option("--set", a->overrides, "Override a driver parameter: driver.params.KEY=VALUE (repeatable)");
  c->add_flag("--json", a->json, "Print the verdict as JSON");
  c->add_flag("--no-disturbance", a->no_disturbance, "Skip the disturbance test");
  c->add_option("--shift", a->shift,
                "Move the whole planned path by DX,DY,DZ (m, world frame): how far a grasp's verdict holds under a placement error")
      ->delimiter(',')
      ->expected(3);
  c->callback([a] {
    if (a->grasps.empty() == a->demo.empty()) throw InputError("execute: give exactly one of --grasps FILE or --demo FILE");
    const int sources = !a->object_dir.empty() + !a->procedural.empty() + !a->mesh.empty();
    if (a->demo.empty() && sources != 1)
      throw InputError("execute: give exactly one of --object DIR, --procedural NAME, --mesh FILE");
    if (!a->demo.empty() && sources != 0)
      throw InputError("execute: --demo brings its own object; do not give --object, --procedural or --mesh");
    GraspsFile file;
    PlannedGrasp planned;
    std::optional<Demonstration> demo;
    if (!a->demo.empty()) {
      demo = loadDemonstration(a->demo);
      planned.type_name = demo->grasp_type;
      planned.approach = demo->path;
      planned.grasp = Grasp{};
      planned.grasp.wrist = demo->grasp().wrist;
      planned.grasp.joints = demo->grasp().joints;
      file.hand = demo->hand;
    } else {
      file = loadGrasps(a->grasps);
      if (file.grasps.empty()) throw InputError(a->grasps + ": the grasps file holds no grasp");
      if (a->rank > file.grasps.size())
        throw InputError("--rank " + std::to_string(a->rank) + ": " + a->grasps + " holds " +
                         std::to_string(file.grasps.size()) + " grasps");
      planned = file.grasps[a->rank - 1];
    }
    auto object = std::make_shared<ObjectModel>();
    if (demo) {
      *object = demonstrationObject(*demo);
      file.object_pose = placeOnTable(object->mesh, demo->object_yaw).pose();
    } else if (!a->object_dir.empty()) {
      *object = loadObjectDir(a->object_dir);
    } else if (!a->procedural.empty()) {
      *object = makeProceduralObject(a->procedural);
    } else {
      object->mesh = readMesh(a->mesh);
      object->name = fs::path(a->mesh).stem().string();
      object->source = a->mesh;
    }
    const std::string hand_path =
        a->hand.empty() ? std::string(POEGRASP_SOURCE_DIR) + "/hands/dlr_hit2/hand.yaml" : a->hand;
    const PluginHost host = makePluginHost();
    const ComponentGraph graph = driverGraph(hand_path, a->driver, a->overrides, host);
    const auto hand = graph.instantiateAs<Hand>("hand");
    const auto driver = graph.instantiateAs<HandDriver>("driver");
    const HandDescription& h = hand->description();
    if (!file.hand.empty() && file.hand != h.name)
      throw InputError((demo ? a->demo : a->grasps) + ": planned for hand '" + file.hand + "', the driver's hand is '" + h.name + "'");

    ExecutionRequest req;
    req.approach = planned.approach;
    if (req.approach.empty()) req.approach = {Waypoint{planned.grasp.wrist, planned.grasp.joints}};
    if (!a->shift.empty()) {
      const Vec3 d(a->shift[0], a->shift[1], a->shift[2]);
      if (!d.allFinite() || d.norm() > 0.5) throw InputError("--shift: must be finite and at most 0.5 m long");
      for (Waypoint& w : req.approach) w.wrist.p += d;
    }
    req.object = object;
    // The world pose the grasps were planned in: the scan's (sidecar) if known, else the
    // mesh as given, lowered onto the table (placeOnTable with yaw 0, as `poegrasp scan`).
    if (file.object_pose) {
      req.object_pose = *file.object_pose;
    } else {
      req.object_pose = placeOnTable(object->mesh, 0.0).pose();
      log::info("execute: " + a->grasps + " has no object pose; the object is placed on the table with yaw 0");
    }
    req.options.disturbance = !a->no_disturbance;
    const ExecutionResult r = driver->execute(req);
    if (a->json) {
      std::printf("%s\n", executionResultToJson(r).c_str());
    } else {
      std::printf("grasp #%zu (%s) of %s\n%s", a->rank, planned.type_name.c_str(),
                  object->name.empty() ? "the object" : object->name.c_str(), executionResultSummary(r).c_str());
    }
  });
}
POEGRASP_COMMAND(setupExecute);

}  // namespace
}  // namespace poegrasp::app
