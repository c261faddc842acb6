// UrdfHand: urdfdom parses the URDF; we flatten the tree into one FK step per link (Eq. 22,
// s_{1:N_L} = k^for(h)) so that forward kinematics is a single pass over a flat array.
#include "poegrasp/hand/urdf_hand.hpp"

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>

#include "poegrasp/core/error.hpp"
#include "poegrasp/core/io.hpp"

namespace poegrasp {
namespace fs = std::filesystem;

namespace {

// ---------------------------------------------------------------- urdfdom messages
// urdfdom reports parse errors through console_bridge only; collect them for our InputError.
class CaptureHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) {
      if (!errors.empty()) errors += "; ";
      errors += text;
    }
  }
  std::string errors;
};

std::mutex& urdfdomMutex() {
  static std::mutex m;
  return m;
}

// ---------------------------------------------------------------- meshes
struct Mesh {
  std::vector<Vec3> vertices;
  std::vector<Eigen::Vector3i> triangles;
};

Mesh readObj(const std::string& path) {
  std::istringstream in(readFile(path));
  Mesh m;
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    std::istringstream ls(line);
    std::string tag;
    if (!(ls >> tag)) continue;
    if (tag == "v") {
      Vec3 v;
      if (!(ls >> v.x() >> v.y() >> v.z()))
        throw InputError(path + ":" + std::to_string(lineno) + ": bad vertex line '" + line + "'");
      m.vertices.push_back(v);
    } else if (tag == "f") {
      std::vector<int> idx;
      std::string tok;
      while (ls >> tok) {
        const int i = std::atoi(tok.substr(0, tok.find('/')).c_str());
        const int n = static_cast<int>(m.vertices.size());
        const int j = i > 0 ? i - 1 : n + i;  // OBJ: 1-based, negative = relative to the end
        if (i == 0 || j < 0 || j >= n)
          throw InputError(path + ":" + std::to_string(lineno) + ": face index '" + tok + "' out of range");
        idx.push_back(j);
      }
      for (size_t k = 2; k < idx.size(); ++k) m.triangles.emplace_back(idx[0], idx[k - 1], idx[k]);
    }
  }
  return m;
}

Mesh readStl(const std::string& path) {
  const std::string data = readFile(path);
  Mesh m;
  auto addVertex = [&](const Vec3& v) { m.vertices.push_back(v); };
  if (data.size() >= 84) {
    uint32_t n = 0;
    std::memcpy(&n, data.data() + 80, 4);
    if (data.size() == 84 + 50ull * n) {  // binary
      for (uint32_t t = 0; t < n; ++t) {
        const char* rec = data.data() + 84 + 50ull * t + 12;
        for (int k = 0; k < 3; ++k) {
          float f[3];
          std::memcpy(f, rec + 12 * k, 12);
          addVertex(Vec3(f[0], f[1], f[2]));
        }
        const int b = static_cast<int>(3 * t);
        m.triangles.emplace_back(b, b + 1, b + 2);
      }
      return m;
    }
  }
  std::istringstream in(data);
  std::string tok;
  while (in >> tok)
    if (tok == "vertex") {
      Vec3 v;
      if (!(in >> v.x() >> v.y() >> v.z())) throw InputError(path + ": bad ASCII STL vertex");
      addVertex(v);
    }
  if (m.vertices.empty() || m.vertices.size() % 3 != 0)
    throw InputError(path + ": not a valid STL file (neither binary nor ASCII with vertices)");
  for (int b = 0; b + 2 < static_cast<int>(m.vertices.size()); b += 3) m.triangles.emplace_back(b, b + 1, b + 2);
  return m;
}

// One convex piece from a mesh file: InputError unless the mesh is (within 1e-4 of its size) convex.
ConvexPolytope convexFromMesh(const std::string& path, const Vec3& scale, const std::string& where) {
  const std::string ext = fileExtension(path);
  Mesh m;
  if (ext == "obj") m = readObj(path);
  else if (ext == "stl") m = readStl(path);
  else throw InputError(where + ": mesh '" + path + "': unsupported format '" + ext + "' (use .obj or .stl)");
  for (auto& v : m.vertices) v = v.cwiseProduct(scale);
  ConvexPolytope hull;
  try {
    hull = ConvexPolytope::fromPoints(m.vertices);
  } catch (const InputError& e) {
    throw InputError(where + ": mesh '" + path + "' is degenerate: " + e.what());
  }
  Vec3 lo = m.vertices[0], hi = m.vertices[0];
  for (const auto& v : m.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  const double tol = 1e-4 * (hi - lo).maxCoeff();
  for (const auto& v : m.vertices)
    if (hull.maxPlaneValue(v) < -tol)
      throw InputError(where + ": mesh '" + path + "' is not convex (vertex (" + std::to_string(v.x()) + ", " +
                       std::to_string(v.y()) + ", " + std::to_string(v.z()) +
                       ") lies inside its convex hull); split it into convex pieces, one <collision> each");
  if (!m.triangles.empty()) {
    // Same vertices, different faces (a dent made of hull vertices): the enclosed volumes differ.
    double vol = 0;
    for (const auto& t : m.triangles)
      vol += m.vertices[t[0]].dot(m.vertices[t[1]].cross(m.vertices[t[2]])) / 6.0;
    const double hv = hull.volume();
    if (std::abs(std::abs(vol) - hv) > 1e-3 * hv)
      throw InputError(where + ": mesh '" + path + "' is not a closed convex mesh (its faces enclose " +
                       std::to_string(std::abs(vol)) + " m^3, its convex hull " + std::to_string(hv) + " m^3)");
  }
  return hull;
}

// Inscribed polytopes for the URDF primitives (URDF cylinders are along z, centred).
ConvexPolytope cylinderPolytope(double r, double len, int seg) {
  std::vector<Vec3> pts;
  for (int i = 0; i < seg; ++i) {
    const double a = 2 * M_PI * i / seg;
    for (double z : {-len / 2, len / 2}) pts.emplace_back(r * std::cos(a), r * std::sin(a), z);
  }
  return ConvexPolytope::fromPoints(pts);
}

ConvexPolytope spherePolytope(double r, int seg) {
  std::vector<Vec3> pts{Vec3(0, 0, r), Vec3(0, 0, -r)};
  const int rings = std::max(3, seg / 2);
  for (int k = 1; k < rings; ++k) {
    const double th = M_PI * k / rings;
    for (int i = 0; i < seg; ++i) {
      const double a = 2 * M_PI * i / seg;
      pts.emplace_back(r * std::sin(th) * std::cos(a), r * std::sin(th) * std::sin(a), r * std::cos(th));
    }
  }
  return ConvexPolytope::fromPoints(pts);
}

Pose toPose(const urdf::Pose& p) {
  double x, y, z, w;
  p.rotation.getQuaternion(x, y, z, w);
  return Pose(Vec3(p.position.x, p.position.y, p.position.z), Quat(w, x, y, z).normalized());
}

const char* jointTypeName(int t) {
  switch (t) {
    case urdf::Joint::REVOLUTE: return "revolute";
    case urdf::Joint::CONTINUOUS: return "continuous";
    case urdf::Joint::PRISMATIC: return "prismatic";
    case urdf::Joint::FLOATING: return "floating";
    case urdf::Joint::PLANAR: return "planar";
    case urdf::Joint::FIXED: return "fixed";
    default: return "unknown";
  }
}

std::string resolveMeshPath(const std::string& filename, const std::string& base_dir, const std::string& where) {
  std::string f = filename;
  if (f.rfind("package://", 0) == 0)
    throw InputError(where + ": mesh '" + filename +
                     "': package:// paths are not supported; give a path relative to the URDF file");
  if (f.rfind("file://", 0) == 0) f = f.substr(7);
  fs::path p(f);
  if (p.is_relative()) p = fs::path(base_dir) / p;
  if (!fs::exists(p)) throw InputError(where + ": mesh file '" + p.string() + "' not found");
  return p.lexically_normal().string();
}

}  // namespace

// ---------------------------------------------------------------- options
void UrdfHandOptions::validate() const {
  if (primitive_segments < 6 || primitive_segments > 256)
    throw InputError("UrdfHandOptions.primitive_segments must be in [6, 256], got " + std::to_string(primitive_segments));
  std::set<std::string> seen;
  for (const auto& j : joint_order)
    if (!seen.insert(j).second) throw InputError("UrdfHandOptions.joint_order: joint '" + j + "' listed twice");
}

// ---------------------------------------------------------------- loading
std::shared_ptr<UrdfHand> UrdfHand::fromFile(const std::string& urdf_path, const UrdfHandOptions& options) {
  if (!fs::exists(urdf_path)) throw InputError("hand URDF '" + urdf_path + "' not found");
  const std::string xml = readFile(urdf_path);
  const std::string base = fs::absolute(fs::path(urdf_path)).parent_path().string();
  auto hand = fromString(xml, base, options, urdf_path);
  hand->source_path_ = urdf_path;
  return hand;
}

std::shared_ptr<UrdfHand> UrdfHand::fromString(const std::string& xml, const std::string& base_dir,
                                               const UrdfHandOptions& options, const std::string& source) {
  options.validate();
  // Document order of the <joint> elements: urdfdom keeps joints in a name-sorted map.
  std::map<std::string, int> doc_order;
  {
    TiXmlDocument doc;
    doc.Parse(xml.c_str());
    if (doc.Error())
      throw InputError(source + ":" + std::to_string(doc.ErrorRow()) + ": XML error: " + doc.ErrorDesc());
    const TiXmlElement* robot = doc.FirstChildElement("robot");
    if (!robot) throw InputError(source + ": not a URDF file (no <robot> element)");
    int k = 0;
    for (const TiXmlElement* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint"))
      if (const char* n = j->Attribute("name")) doc_order.emplace(n, k++);
  }
  urdf::ModelInterfaceSharedPtr model;
  {
    std::lock_guard<std::mutex> lock(urdfdomMutex());
    CaptureHandler capture;
    console_bridge::useOutputHandler(&capture);
    try {
      model = urdf::parseURDF(xml);
    } catch (const std::exception& e) {
      console_bridge::restorePreviousOutputHandler();
      throw InputError(source + ": URDF error: " + e.what());
    }
    console_bridge::restorePreviousOutputHandler();
    if (!model)
      throw InputError(source + ": URDF error: " + (capture.errors.empty() ? std::string("urdfdom could not parse it")
                                                                           : capture.errors));
  }

  auto hand = std::shared_ptr<UrdfHand>(new UrdfHand());
  HandDescription& d = hand->desc_;
  d.name = options.name.empty() ? model->getName() : options.name;
  urdf::LinkConstSharedPtr root = model->getRoot();
  if (!root) throw InputError(source + ": URDF has no root link");

  // Depth-first traversal, children in document order.
  struct Visit {
    urdf::LinkConstSharedPtr link;
    urdf::JointConstSharedPtr joint;  // null for the root
    int parent_index;                 // index into d.links
  };
  std::vector<urdf::JointConstSharedPtr> moving;  // non-fixed joints in DFS order
  std::vector<urdf::JointConstSharedPtr> link_joint;  // per link, the joint above it (null: root)
  std::vector<Visit> stack{{root, nullptr, -1}};
  while (!stack.empty()) {
    Visit v = stack.back();
    stack.pop_back();
    const std::string where = source + ": link '" + v.link->name + "'";
    const bool fixed = !v.joint || v.joint->type == urdf::Joint::FIXED;
    if (v.joint) {
      const auto t = v.joint->type;
      if (t != urdf::Joint::FIXED && t != urdf::Joint::REVOLUTE && t != urdf::Joint::PRISMATIC)
        throw InputError(source + ": joint '" + v.joint->name + "' has unsupported type '" + jointTypeName(t) +
                         "' (supported: revolute, prismatic, fixed)");
    }
    // A leaf on a fixed joint without geometry is a reference frame (fingertips), not a link.
    if (v.joint && fixed && v.link->child_joints.empty() && v.link->collision_array.empty() && !v.link->collision) {
      d.frames.push_back(HandFrame{v.link->name, v.parent_index, toPose(v.joint->parent_to_joint_origin_transform)});
      continue;
    }
    HandLink L;
    L.name = v.link->name;
    L.parent_link = v.parent_index;
    if (v.joint && fixed) L.fixed_offset = toPose(v.joint->parent_to_joint_origin_transform);
    std::vector<urdf::CollisionSharedPtr> cols = v.link->collision_array;
    if (cols.empty() && v.link->collision) cols.push_back(v.link->collision);
    for (size_t c = 0; c < cols.size(); ++c) {
      const auto& col = cols[c];
      const std::string cw = where + " <collision> " + std::to_string(c + 1);
      if (!col->geometry) throw InputError(cw + ": no geometry");
      ConvexPolytope piece;
      switch (col->geometry->type) {
        case urdf::Geometry::MESH: {
          auto mesh = std::dynamic_pointer_cast<urdf::Mesh>(col->geometry);
          const std::string path = resolveMeshPath(mesh->filename, base_dir, cw);
          piece = convexFromMesh(path, Vec3(mesh->scale.x, mesh->scale.y, mesh->scale.z), cw);
          break;
        }
        case urdf::Geometry::BOX: {
          auto b = std::dynamic_pointer_cast<urdf::Box>(col->geometry);
          const Vec3 h(b->dim.x / 2, b->dim.y / 2, b->dim.z / 2);
          if (!(h.minCoeff() > 0)) throw InputError(cw + ": box size must be > 0 in x, y and z");
          piece = ConvexPolytope::box(h);
          break;
        }
        case urdf::Geometry::CYLINDER: {
          auto cy = std::dynamic_pointer_cast<urdf::Cylinder>(col->geometry);
          if (!(cy->radius > 0 && cy->length > 0)) throw InputError(cw + ": cylinder radius and length must be > 0");
          piece = cylinderPolytope(cy->radius, cy->length, options.primitive_segments);
          break;
        }
        case urdf::Geometry::SPHERE: {
          auto s = std::dynamic_pointer_cast<urdf::Sphere>(col->geometry);
          if (!(s->radius > 0)) throw InputError(cw + ": sphere radius must be > 0");
          piece = spherePolytope(s->radius, options.primitive_segments);
          break;
        }
        default: throw InputError(cw + ": unsupported geometry type");
      }
      L.collision.push_back(piece.transformed(toPose(col->origin)));
    }
    const int index = static_cast<int>(d.links.size());
    d.links.push_back(std::move(L));
    link_joint.push_back(v.joint && !fixed ? v.joint : nullptr);
    if (v.joint && !fixed) moving.push_back(v.joint);
    // Children in document order; pushed reversed so the first is visited first.
    std::vector<urdf::JointConstSharedPtr> kids(v.link->child_joints.begin(), v.link->child_joints.end());
    std::sort(kids.begin(), kids.end(), [&](const auto& a, const auto& b) {
      return doc_order.at(a->name) < doc_order.at(b->name);
    });
    for (auto it = kids.rbegin(); it != kids.rend(); ++it) {
      auto child = model->getLink((*it)->child_link_name);
      if (!child) throw InputError(source + ": joint '" + (*it)->name + "' has unknown child link");
      stack.push_back({child, *it, index});
    }
  }

  // Joint order.
  std::vector<urdf::JointConstSharedPtr> order;
  if (options.joint_order.empty()) {
    order = moving;
  } else {
    std::map<std::string, urdf::JointConstSharedPtr> by_name;
    for (const auto& j : moving) by_name[j->name] = j;
    for (const auto& n : options.joint_order) {
      auto it = by_name.find(n);
      if (it == by_name.end())
        throw InputError(source + ": joint_order names '" + n + "', which is not a revolute or prismatic joint of the URDF");
      order.push_back(it->second);
    }
    if (order.size() != moving.size()) {
      std::string missing;
      std::set<std::string> listed(options.joint_order.begin(), options.joint_order.end());
      for (const auto& j : moving)
        if (!listed.count(j->name)) missing += (missing.empty() ? "" : ", ") + j->name;
      throw InputError(source + ": joint_order must list every non-fixed joint; missing: " + missing);
    }
  }
  std::map<std::string, int> joint_index;
  for (size_t i = 0; i < order.size(); ++i) joint_index[order[i]->name] = static_cast<int>(i);
  for (const auto& j : order) {
    HandJoint J;
    J.name = j->name;
    if (!j->limits) throw InputError(source + ": joint '" + j->name + "' has no <limit>");
    J.lower = j->limits->lower;
    J.upper = j->limits->upper;
    if (!(J.lower <= J.upper))
      throw InputError(source + ": joint '" + j->name + "': lower limit " + std::to_string(J.lower) +
                       " > upper limit " + std::to_string(J.upper));
    J.velocity_limit = j->limits->velocity;
    J.effort_limit = j->limits->effort;
    const Vec3 axis(j->axis.x, j->axis.y, j->axis.z);
    if (!(axis.norm() > 1e-12)) throw InputError(source + ": joint '" + j->name + "' has a zero axis");
    J.axis = axis.normalized();
    J.prismatic = j->type == urdf::Joint::PRISMATIC;
    J.origin = toPose(j->parent_to_joint_origin_transform);
    d.joints.push_back(J);
  }
  for (size_t i = 0; i < order.size(); ++i) {
    const auto& j = order[i];
    if (!j->mimic) continue;
    const std::string& m = j->mimic->joint_name;
    auto it = joint_index.find(m);
    if (it == joint_index.end()) {
      auto other = model->getJoint(m);
      throw InputError(source + ": joint '" + j->name + "' mimics " +
                       (other ? "fixed joint '" + m + "' (only revolute or prismatic joints can be mimicked)"
                              : "unknown joint '" + m + "'"));
    }
    if (it->second == static_cast<int>(i)) throw InputError(source + ": joint '" + j->name + "' mimics itself");
    if (order[it->second]->mimic)
      throw InputError(source + ": joint '" + j->name + "' mimics '" + m +
                       "', which is itself a mimic joint (chained couplings are not supported)");
    d.joints[i].mimic_of = it->second;
    d.joints[i].multiplier = j->mimic->multiplier;
    d.joints[i].offset = j->mimic->offset;
  }

  // Link <-> joint indices and the flat FK steps.
  hand->steps_.resize(d.links.size());
  for (size_t l = 0; l < d.links.size(); ++l) {
    Step& s = hand->steps_[l];
    HandLink& L = d.links[l];
    s.parent = L.parent_link;
    if (link_joint[l]) {
      const int ji = joint_index.at(link_joint[l]->name);
      HandJoint& J = d.joints[ji];
      L.parent_joint = ji;
      J.child_link = static_cast<int>(l);
      J.parent_link = L.parent_link;
      s.joint = ji;
      s.type = link_joint[l]->type == urdf::Joint::REVOLUTE ? 1 : 2;
      s.origin_p = J.origin.p;
      s.origin_q = J.origin.q;
      s.axis = J.axis;
      s.spin = s.origin_q * Quat(0.0, s.axis.x(), s.axis.y(), s.axis.z());
    } else {
      s.origin_p = L.fixed_offset.p;
      s.origin_q = L.fixed_offset.q;
    }
  }

  // Contact links.
  if (options.contact_links.empty()) {
    for (auto& L : d.links) L.contact = L.hasGeometry();
  } else {
    for (const auto& n : options.contact_links) {
      const int li = d.linkIndex(n);
      if (li < 0) throw InputError(source + ": contact_links names unknown link '" + n + "'");
      if (!d.links[li].hasGeometry())
        throw InputError(source + ": contact_links names link '" + n + "', which has no collision geometry");
      d.links[li].contact = true;
    }
  }
  hand->lower_ = d.lowerLimits();
  hand->upper_ = d.upperLimits();
  return hand;
}

// ---------------------------------------------------------------- kinematics
void UrdfHand::forwardOne(const Pose& wrist, const double* q, Pose* out) const {
  const size_t n = steps_.size();
  for (size_t l = 0; l < n; ++l) {
    const Step& s = steps_[l];
    const Pose& parent = s.parent < 0 ? wrist : out[s.parent];
    Vec3 p = s.origin_p;
    Quat r = s.origin_q;
    if (s.type == 1) {
      // Rotation by q about the unit axis, (cos q/2, sin q/2 axis), after the origin's.
      const double h = 0.5 * q[s.joint];
      const double ch = std::cos(h), sh = std::sin(h);
      r.coeffs() = ch * s.origin_q.coeffs() + sh * s.spin.coeffs();
    } else if (s.type == 2) {
      p += s.origin_q * (s.axis * q[s.joint]);
    }
    Pose& o = out[l];
    o.p = parent.p + parent.q * p;
    // Products of unit quaternions stay unit to a few ulps a link (r is: origin_q and spin are
    // orthogonal unit quaternions), so no normalisation, which was a sixth of this loop.
    o.q = parent.q * r;
  }
}

void UrdfHand::forwardKinematics(const Pose& wrist, const Eigen::VectorXd& q, std::vector<Pose>& link_poses) const {
  if (q.size() != desc_.numJoints())
    throw InputError("forwardKinematics: hand '" + desc_.name + "' has " + std::to_string(desc_.numJoints()) +
                     " joints, got a vector of " + std::to_string(q.size()));
  link_poses.resize(steps_.size());
  forwardOne(wrist, q.data(), link_poses.data());
}

void UrdfHand::forwardKinematicsBatch(const std::vector<Pose>& wrists, const Eigen::MatrixXd& joints,
                                      std::vector<Pose>& out) const {
  const size_t n = wrists.size();
  if (joints.cols() != static_cast<Eigen::Index>(n) || joints.rows() != desc_.numJoints())
    throw InputError("forwardKinematicsBatch: joints must be " + std::to_string(desc_.numJoints()) + " x " +
                     std::to_string(n) + " (one column per wrist), got " + std::to_string(joints.rows()) + " x " +
                     std::to_string(joints.cols()));
  const size_t nl = steps_.size();
  out.resize(n * nl);
  // Column-major: column c is contiguous, so it is a plain joint array.
  for (size_t c = 0; c < n; ++c) forwardOne(wrists[c], joints.data() + c * joints.rows(), out.data() + c * nl);
}

Eigen::VectorXd UrdfHand::clampAndCouple(const Eigen::VectorXd& q) const {
  const int n = desc_.numJoints();
  if (q.size() != n)
    throw InputError("clampAndCouple: hand '" + desc_.name + "' has " + std::to_string(n) + " joints, got " +
                     std::to_string(q.size()));
  Eigen::VectorXd out(n);
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(q[i]))
      throw InputError("clampAndCouple: joint '" + desc_.joints[i].name + "' value is not finite");
    out[i] = std::clamp(q[i], lower_[i], upper_[i]);
  }
  // Mimic targets are independent (chains are refused at load), so one pass suffices.
  for (int i = 0; i < n; ++i) {
    const HandJoint& J = desc_.joints[i];
    if (J.mimic_of >= 0) out[i] = std::clamp(J.multiplier * out[J.mimic_of] + J.offset, lower_[i], upper_[i]);
  }
  return out;
}

// ---------------------------------------------------------------- helpers
std::string defaultHandUrdfPath() { return std::string(POEGRASP_SOURCE_DIR) + "/hands/dlr_hit2/dlr_hit2.urdf"; }

std::shared_ptr<UrdfHand> loadUrdfHand(const std::string& path) {
  const std::string ext = fileExtension(path);
  if (ext != "yaml" && ext != "yml") return UrdfHand::fromFile(path);
  if (!fs::exists(path)) throw InputError("hand file '" + path + "' not found");
  YAML::Node root;
  try {
    root = YAML::Load(readFile(path));
  } catch (const YAML::Exception& e) {
    throw ConfigError(path, e.mark.line + 1, "", std::string("YAML error: ") + e.msg);
  }
  auto line = [](const YAML::Node& n) { return n.Mark().line + 1; };
  if (!root.IsMap()) throw ConfigError(path, 1, "", "expected a mapping with poegrasp_config and components");
  if (!root["poegrasp_config"] || root["poegrasp_config"].as<std::string>() != "1")
    throw ConfigError(path, line(root), "poegrasp_config", "must be 1");
  const YAML::Node comps = root["components"];
  if (!comps || !comps.IsMap()) throw ConfigError(path, line(root), "components", "missing or not a mapping");
  YAML::Node hand;
  std::string hand_name;
  if (comps["hand"]) {
    hand = comps["hand"];
    hand_name = "hand";
  } else {
    for (const auto& kv : comps)
      if (kv.second.IsMap() && kv.second["class"] && kv.second["class"].as<std::string>() == "urdf_hand") {
        if (hand) throw ConfigError(path, line(kv.second), "components", "several urdf_hand components; name one 'hand'");
        hand = kv.second;
        hand_name = kv.first.as<std::string>();
      }
  }
  const std::string kp = "components." + hand_name;
  if (!hand) throw ConfigError(path, line(comps), "components.hand", "missing (no urdf_hand component)");
  if (!hand["class"] || hand["class"].as<std::string>() != "urdf_hand")
    throw ConfigError(path, line(hand), kp + ".class", "must be urdf_hand");
  const YAML::Node params = hand["params"];
  if (!params || !params.IsMap()) throw ConfigError(path, line(hand), kp + ".params", "missing or not a mapping");
  UrdfHandOptions opt;
  std::string urdf;
  for (const auto& kv : params) {
    const std::string key = kv.first.as<std::string>();
    const std::string kpath = kp + ".params." + key;
    try {
      if (key == "urdf") urdf = kv.second.as<std::string>();
      else if (key == "joint_order") opt.joint_order = kv.second.as<std::vector<std::string>>();
      else if (key == "contact_links") opt.contact_links = kv.second.as<std::vector<std::string>>();
      else if (key == "primitive_segments") opt.primitive_segments = kv.second.as<int>();
      else throw ConfigError(path, line(kv.first), kpath, "unknown key (known: urdf, joint_order, contact_links, primitive_segments)");
    } catch (const YAML::Exception& e) {
      throw ConfigError(path, line(kv.second), kpath, "wrong type: " + e.msg);
    }
  }
  if (urdf.empty()) throw ConfigError(path, line(params), kp + ".params.urdf", "required (path of the URDF file)");
  fs::path u(urdf);
  if (u.is_relative()) u = fs::path(path).parent_path() / u;
  return UrdfHand::fromFile(u.string(), opt);
}

}  // namespace poegrasp
