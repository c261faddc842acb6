#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <sstream>

#include "poegrasp/core/error.hpp"
#include "poegrasp/core/io.hpp"
#include "poegrasp/core/log.hpp"
#include "poegrasp/objects/object_model.hpp"

namespace poegrasp {

ObjectModel loadObjectDir(const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(dir + ": not an object directory (expected a directory with mesh.stl)");
  const fs::path d(dir);
  ObjectModel o;
  o.source = dir;
  o.name = fs::path(dir).lexically_normal().filename().string();
  if (o.name.empty()) o.name = fs::path(dir).lexically_normal().parent_path().filename().string();
  const fs::path mesh = d / "mesh.stl";
  if (!fs::exists(mesh, ec)) throw InputError(dir + ": object directory has no mesh.stl");
  o.mesh = readStl(mesh.string());
  const fs::path coll = d / "collision.obj";
  if (fs::exists(coll, ec)) o.pieces = readObjPieces(coll.string());
  const fs::path manifest = d / "object.yaml";
  if (fs::exists(manifest, ec)) {
    YAML::Node y;
    try {
      y = YAML::LoadFile(manifest.string());
    } catch (const YAML::Exception& e) {
      throw InputError(manifest.string() + ":" + std::to_string(e.mark.line + 1) + ": YAML error: " + e.msg);
    }
    if (y && !y.IsNull()) {
      if (!y.IsMap()) throw InputError(manifest.string() + ": expected a mapping with keys name, mass");
      for (const auto& kv : y) {
        const std::string key = kv.first.as<std::string>();
        const int line = kv.first.Mark().line + 1;
        if (key == "mass") {
          double m = 0;
          try {
            m = kv.second.as<double>();
          } catch (const YAML::Exception&) {
            throw InputError(manifest.string() + ":" + std::to_string(line) + ": mass: expected a number (kg)");
          }
          if (!(m > 0) || !std::isfinite(m))
            throw InputError(manifest.string() + ":" + std::to_string(line) + ": mass: must be > 0 kg");
          o.mass = m;
        } else if (key == "name") {
          o.name = kv.second.as<std::string>();
        } else if (key == "description" || key == "source" || key == "licence" || key == "license") {
          // informative only
        } else {
          throw InputError(manifest.string() + ":" + std::to_string(line) + ": unknown key '" + key +
                           "' (known: name, mass, description, source, licence)");
        }
      }
    }
  }
  return o;
}

void saveObjectDir(const std::string& dir, const ObjectModel& o) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (!fs::is_directory(dir, ec)) throw InputError(dir + ": cannot create the object directory");
  writeStl((fs::path(dir) / "mesh.stl").string(), o.mesh);
  if (!o.pieces.empty()) writeObjPieces((fs::path(dir) / "collision.obj").string(), o.pieces);
  std::ostringstream y;
  y.precision(9);
  y << "# poegrasp object manifest (SI units)\nname: " << o.name << "\nmass: " << o.mass << "\nsource: \"" << o.source
    << "\"\n";
  writeFileAtomic((fs::path(dir) / "object.yaml").string(), y.str());
}

}  // namespace poegrasp
