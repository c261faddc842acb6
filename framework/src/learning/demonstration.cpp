#include "poegrasp/learning/demonstration.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <iomanip>
#include <sstream>

#include "poegrasp/core/error.hpp"
#include "poegrasp/core/io.hpp"

namespace poegrasp {
namespace {

struct Reader {
  std::string file;
  [[noreturn]] void fail(const YAML::Node& n, const std::string& key, const std::string& what) const {
    const int line = n.IsDefined() ? n.Mark().line + 1 : 0;
    throw InputError(file + ":" + std::to_string(line) + ": " + key + ": " + what);
  }
  YAML::Node need(const YAML::Node& parent, const std::string& name, const std::string& key) const {
    const YAML::Node n = parent[name];
    if (!n) fail(parent, key, "missing required key '" + name + "'");
    return n;
  }
  double number(const YAML::Node& n, const std::string& key) const {
    try {
      const double v = n.as<double>();
      if (!std::isfinite(v)) fail(n, key, "not a finite number");
      return v;
    } catch (const YAML::Exception&) {
      fail(n, key, "expected a number");
    }
  }
  std::vector<double> numbers(const YAML::Node& n, const std::string& key, std::size_t expected) const {
    if (!n.IsSequence()) fail(n, key, "expected a list of numbers");
    if (expected && n.size() != expected)
      fail(n, key, "expected " + std::to_string(expected) + " numbers, got " + std::to_string(n.size()));
    std::vector<double> v;
    for (std::size_t i = 0; i < n.size(); ++i) v.push_back(number(n[i], key + "[" + std::to_string(i) + "]"));
    return v;
  }
  std::string text(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(n, key, "expected a string");
    return n.as<std::string>();
  }
  void onlyKeys(const YAML::Node& n, const std::string& key, std::initializer_list<const char*> allowed) const {
    if (!n.IsMap()) fail(n, key, "expected a mapping");
    for (const auto& kv : n) {
      const std::string k = kv.first.as<std::string>();
      bool ok = false;
      for (const char* a : allowed) ok = ok || k == a;
      if (!ok) {
        std::string list;
        for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
        fail(kv.first, key.empty() ? k : key + "." + k, "unknown key (known: " + list + ")");
      }
    }
  }
  Pose pose(const YAML::Node& n, const std::string& key) const {
    onlyKeys(n, key, {"position", "quaternion_wxyz"});
    const auto p = numbers(need(n, "position", key + ".position"), key + ".position", 3);
    const auto q = numbers(need(n, "quaternion_wxyz", key + ".quaternion_wxyz"), key + ".quaternion_wxyz", 4);
    Quat quat(q[0], q[1], q[2], q[3]);
    const double norm = quat.norm();
    if (std::abs(norm - 1.0) > 1e-3)
      fail(n["quaternion_wxyz"], key + ".quaternion_wxyz", "quaternion (w, x, y, z) is not unit (norm " + std::to_string(norm) + ")");
    return Pose(Vec3(p[0], p[1], p[2]), quat.normalized());
  }
};

}  // namespace

Demonstration loadDemonstration(const std::string& path, int num_joints) {
  const std::string text = readFile(path);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(path + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML/JSON: " + e.msg);
  }
  Reader r{path};
  if (!root.IsMap()) r.fail(root, "(root)", "expected a mapping (a poegrasp demonstration)");
  r.onlyKeys(root, "", {"poegrasp_demonstration", "grasp_type", "hand", "object", "cloud", "path"});
  const YAML::Node ver = r.need(root, "poegrasp_demonstration", "poegrasp_demonstration");
  if (r.number(ver, "poegrasp_demonstration") != 1)
    r.fail(ver, "poegrasp_demonstration", "unsupported version (this poegrasp reads version 1)");
  Demonstration d;
  d.source = path;
  d.grasp_type = r.text(r.need(root, "grasp_type", "grasp_type"), "grasp_type");
  if (d.grasp_type.empty()) r.fail(root["grasp_type"], "grasp_type", "must not be empty");
  if (root["hand"]) d.hand = r.text(root["hand"], "hand");
  const YAML::Node obj = r.need(root, "object", "object");
  r.onlyKeys(obj, "object", {"procedural", "directory", "yaw"});
  if (obj["procedural"]) d.object_procedural = r.text(obj["procedural"], "object.procedural");
  if (obj["directory"]) d.object_dir = r.text(obj["directory"], "object.directory");
  if (d.object_procedural.empty() == d.object_dir.empty())
    r.fail(obj, "object", "give exactly one of 'procedural' (a built-in object) or 'directory'");
  if (obj["yaw"]) d.object_yaw = r.number(obj["yaw"], "object.yaw");
  if (const YAML::Node c = root["cloud"]) {
    r.onlyKeys(c, "cloud", {"file", "views", "seed"});
    if (c["file"]) d.cloud_file = r.text(c["file"], "cloud.file");
    if (c["views"]) {
      // Compare as a double first: casting 1e300 to int is undefined behaviour.
      const double views = r.number(c["views"], "cloud.views");
      if (views != 1 && views != 7) r.fail(c["views"], "cloud.views", "must be 1 or 7");
      d.cloud_views = static_cast<int>(views);
    }
    if (c["seed"]) {
      const double seed = r.number(c["seed"], "cloud.seed");
      if (!(seed >= 0 && seed < 18446744073709551616.0) || seed != std::floor(seed))
        r.fail(c["seed"], "cloud.seed", "must be a whole number in [0, 2^64)");
      d.cloud_seed = static_cast<std::uint64_t>(seed);
    }
  }
  const YAML::Node p = r.need(root, "path", "path");
  if (!p.IsSequence() || p.size() < 2) r.fail(p, "path", "expected at least two waypoints (pre-grasp first, grasp last)");
  for (std::size_t i = 0; i < p.size(); ++i) {
    const std::string key = "path[" + std::to_string(i) + "]";
    r.onlyKeys(p[i], key, {"wrist", "joints"});
    Waypoint w;
    w.wrist = r.pose(r.need(p[i], "wrist", key + ".wrist"), key + ".wrist");
    const auto q = r.numbers(r.need(p[i], "joints", key + ".joints"), key + ".joints",
                             num_joints > 0 ? static_cast<std::size_t>(num_joints) : 0);
    w.joints = Eigen::Map<const Eigen::VectorXd>(q.data(), static_cast<Eigen::Index>(q.size()));
    if (!d.path.empty() && w.joints.size() != d.path.front().joints.size())
      r.fail(p[i]["joints"], key + ".joints", "waypoints have different joint counts");
    d.path.push_back(w);
  }
  return d;
}

static void emitPose(YAML::Emitter& e, const Pose& p) {
  e << YAML::BeginMap << YAML::Key << "position" << YAML::Value << YAML::Flow << YAML::BeginSeq << p.p.x() << p.p.y()
    << p.p.z() << YAML::EndSeq << YAML::Key << "quaternion_wxyz" << YAML::Value << YAML::Flow << YAML::BeginSeq
    << p.q.w() << p.q.x() << p.q.y() << p.q.z() << YAML::EndSeq << YAML::EndMap;
}

std::string demonstrationToYaml(const Demonstration& d) {
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  e << YAML::BeginMap;
  e << YAML::Key << "poegrasp_demonstration" << YAML::Value << 1;
  e << YAML::Key << "grasp_type" << YAML::Value << d.grasp_type;
  e << YAML::Key << "hand" << YAML::Value << d.hand;
  e << YAML::Key << "object" << YAML::Value << YAML::BeginMap;
  if (!d.object_procedural.empty()) e << YAML::Key << "procedural" << YAML::Value << d.object_procedural;
  if (!d.object_dir.empty()) e << YAML::Key << "directory" << YAML::Value << d.object_dir;
  e << YAML::Key << "yaw" << YAML::Value << d.object_yaw << YAML::EndMap;
  e << YAML::Key << "cloud" << YAML::Value << YAML::BeginMap;
  if (!d.cloud_file.empty()) e << YAML::Key << "file" << YAML::Value << d.cloud_file;
  e << YAML::Key << "views" << YAML::Value << d.cloud_views << YAML::Key << "seed" << YAML::Value << d.cloud_seed
    << YAML::EndMap;
  e << YAML::Key << "path" << YAML::Value << YAML::BeginSeq;
  for (const Waypoint& w : d.path) {
    e << YAML::BeginMap << YAML::Key << "wrist" << YAML::Value;
    emitPose(e, w.wrist);
    e << YAML::Key << "joints" << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (int i = 0; i < w.joints.size(); ++i) e << w.joints[i];
    e << YAML::EndSeq << YAML::EndMap;
  }
  e << YAML::EndSeq << YAML::EndMap;
  return std::string("# poegrasp demonstration (docs/demonstrations.md). Metres, radians; quaternions w,x,y,z.\n") +
         e.c_str() + "\n";
}

void saveDemonstration(const std::string& path, const Demonstration& d) { writeFileAtomic(path, demonstrationToYaml(d)); }

}  // namespace poegrasp
