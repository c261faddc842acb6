// `poegrasp object`: procedural training objects and object directories.
#include <cstdio>

#include <nlohmann/json.hpp>

#include "command.hpp"
#include "poegrasp/camera/depth_camera.hpp"
#include "poegrasp/objects/object_model.hpp"

namespace {

void setupObject(CLI::App& root) {
  auto* c = root.add_subcommand("object", "Procedural objects and object directories (mesh.stl, collision.obj, object.yaml)");
  c->require_subcommand(1);
  auto* list = c->add_subcommand("list", "List the procedural objects");
  list->callback([] {
    for (const auto& n : poegrasp::proceduralObjectNames()) std::printf("%s\n", n.c_str());
  });
  auto* make = c->add_subcommand("make", "Write a procedural object as an object directory");
  auto name = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  make->add_option("name", *name, "Procedural object (see `poegrasp object list`)")->required();
  make->add_option("--out", *out, "Output directory (created if missing)")->required();
  make->callback([name, out] {
    const poegrasp::ObjectModel o = poegrasp::makeProceduralObject(*name);
    poegrasp::saveObjectDir(*out, o);
    std::fprintf(stderr, "wrote %s: %zu triangles, %zu convex pieces, mass %.3f kg\n", out->c_str(), o.mesh.triangles.size(),
                 o.pieces.size(), o.mass);
  });
  auto* info = c->add_subcommand("info", "Load an object directory and print its size");
  auto dir = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  info->add_option("dir", *dir, "Object directory")->required();
  info->add_flag("--json", *json, "Print as JSON, with the box of the object as `poegrasp scan` places it (yaw 0)");
  info->callback([dir, json] {
    const poegrasp::ObjectModel o = poegrasp::loadObjectDir(*dir);
    const auto b = o.mesh.bounds();
    const bool closed = poegrasp::countNonManifoldEdges(o.mesh) == 0;
    if (!*json) {
      std::printf("name %s\ntriangles %zu\npieces %zu\nmass_kg %.4f\nextent_m %.4f %.4f %.4f\nclosed %s\n", o.name.c_str(),
                  o.mesh.triangles.size(), o.pieces.size(), o.mass, b.diagonal().x(), b.diagonal().y(), b.diagonal().z(),
                  closed ? "yes" : "no");
      return;
    }
    // On the table (z = 0 its lowest point), unturned: the world frame of `scan --yaw 0` and `teach`.
    const auto placed = o.mesh.transformed(poegrasp::placeOnTable(o.mesh, 0.0).pose()).bounds();
    const auto v = [](const poegrasp::Vec3& x) { return nlohmann::json::array({x.x(), x.y(), x.z()}); };
    nlohmann::json j = {{"name", o.name},
                        {"triangles", o.mesh.triangles.size()},
                        {"pieces", o.pieces.size()},
                        {"mass_kg", o.mass},
                        {"extent_m", v(b.diagonal())},
                        {"closed", closed},
                        {"placed_bounds", {{"min", v(placed.min())}, {"max", v(placed.max())}}}};
    std::printf("%s\n", j.dump(2).c_str());
  });
}

}  // namespace

POEGRASP_COMMAND(setupObject);
