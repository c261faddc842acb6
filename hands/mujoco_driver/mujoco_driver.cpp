// MuJoCo 2.2.2 execution of planned grasps (docs/simulation.md, ../shared/docs/evaluation.md).
//
// The scene is generated per execution as MJCF text and compiled from memory (a VFS file):
//   table plane (z = 0) | wrist_mocap (mocap body, moved along the planned path)
//   hand_<root link> (free joint, welded to the mocap body with an explicit identity relpose)
//     one body per hand link, joints and limits from the hand description, one mesh geom per convex
//     piece (vertices inline: MuJoCo takes their hull), mimic couplings as joint equalities
//   object (free joint, one mesh geom per convex piece, explicit inertial from the closed mesh)
// Hand-hand contacts are off by contype/conaffinity bits (hand 2/1, object 1/3, table 1/1).
#include "mujoco_driver.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <mutex>
#include <sstream>
#include <stdexcept>

#include "poegrasp/core/error.hpp"
#include "poegrasp/core/log.hpp"
#include "poegrasp/geometry/convex.hpp"
#include "poegrasp/hand/urdf_hand.hpp"
#include "poegrasp/math/random.hpp"

namespace poegrasp::mujoco_driver {

namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}
std::string vec3(const Vec3& v) { return num(v.x()) + " " + num(v.y()) + " " + num(v.z()); }
std::string quatWxyz(const Quat& q) { return num(q.w()) + " " + num(q.x()) + " " + num(q.y()) + " " + num(q.z()); }
std::string vertexList(const std::vector<Vec3>& pts) {
  std::string s;
  s.reserve(pts.size() * 36);
  for (const Vec3& p : pts) {
    if (!s.empty()) s += ' ';
    s += vec3(p);
  }
  return s;
}

// MuJoCo reports fatal errors through mju_user_error (the default handler exits the process).
// The handler throws instead; the exception unwinds through MuJoCo's C frames (built with unwind
// tables on this platform) and the scene that failed is freed by its RAII owner. Warnings (e.g. a
// full contact buffer) are counted in mjData::warning and logged at debug level, not written to
// MUJOCO_LOG.TXT.
void mjErrorHandler(const char* msg) { throw std::runtime_error(std::string("MuJoCo error: ") + msg); }
void mjWarningHandler(const char* msg) { log::debug(std::string("MuJoCo warning: ") + msg); }
void installHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = mjErrorHandler;
    mju_user_warning = mjWarningHandler;
  });
}

// The XML compiler of MuJoCo 2.2.2 is not documented as thread-safe: one compile at a time.
std::mutex& compileMutex() {
  static std::mutex m;
  return m;
}

mjModel* compileXml(const std::string& xml) {
  installHandlers();
  std::lock_guard<std::mutex> lock(compileMutex());
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* name = "poegrasp_scene.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0)
    throw InternalError("MuJoCo: could not make the in-memory scene file");
  const int i = mj_findFileVFS(vfs.get(), name);
  std::memcpy(vfs->filedata[i], xml.data(), xml.size());
  char err[1024] = "";
  mjModel* m = nullptr;
  try {
    m = mj_loadXML(name, vfs.get(), err, sizeof err);
  } catch (...) {
    mj_deleteVFS(vfs.get());
    throw;
  }
  mj_deleteVFS(vfs.get());
  if (!m) throw InternalError(std::string("MuJoCo could not compile the generated scene: ") + err);
  return m;
}

/// Owns a compiled scene and its data, with the ids the protocol needs.
struct Scene {
  mjModel* m = nullptr;
  mjData* d = nullptr;
  int mocap = -1;        // mocap index
  int palm = -1;         // body id of the hand's root link
  int object = -1;       // body id
  int object_qpos = -1;  // qpos address of the object's free joint
  int palm_qpos = -1;
  int table = -1;        // geom id
  std::vector<int> joint_qpos;   // per hand joint
  std::vector<int> actuator;     // per hand joint, -1 for coupled joints
  std::vector<int> body_link;    // per body: hand link index, or -1
  std::vector<int> hand_geoms;
  std::vector<int> saved_contype, saved_conaffinity;

  Scene() = default;
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;
  ~Scene() {
    if (d) mj_deleteData(d);
    if (m) mj_deleteModel(m);
  }

  Pose bodyPose(int b) const {
    return Pose(Vec3(d->xpos[3 * b], d->xpos[3 * b + 1], d->xpos[3 * b + 2]),
                Quat(d->xquat[4 * b], d->xquat[4 * b + 1], d->xquat[4 * b + 2], d->xquat[4 * b + 3]).normalized());
  }
  Vec3 bodyCom(int b) const { return Vec3(d->xipos[3 * b], d->xipos[3 * b + 1], d->xipos[3 * b + 2]); }
  void setMocap(const Pose& p) {
    for (int k = 0; k < 3; ++k) d->mocap_pos[3 * mocap + k] = p.p[k];
    d->mocap_quat[4 * mocap] = p.q.w();
    d->mocap_quat[4 * mocap + 1] = p.q.x();
    d->mocap_quat[4 * mocap + 2] = p.q.y();
    d->mocap_quat[4 * mocap + 3] = p.q.z();
  }
  Pose mocapPose() const {
    return Pose(Vec3(d->mocap_pos[3 * mocap], d->mocap_pos[3 * mocap + 1], d->mocap_pos[3 * mocap + 2]),
                Quat(d->mocap_quat[4 * mocap], d->mocap_quat[4 * mocap + 1], d->mocap_quat[4 * mocap + 2],
                     d->mocap_quat[4 * mocap + 3]));
  }
  static void setFree(mjtNum* qpos, const Pose& p) {
    for (int k = 0; k < 3; ++k) qpos[k] = p.p[k];
    qpos[3] = p.q.w();
    qpos[4] = p.q.x();
    qpos[5] = p.q.y();
    qpos[6] = p.q.z();
  }
  void setControls(const Eigen::VectorXd& q) {
    for (std::size_t j = 0; j < actuator.size(); ++j)
      if (actuator[j] >= 0) d->ctrl[actuator[j]] = q[static_cast<Eigen::Index>(j)];
  }
  void handContacts(bool on) {
    for (std::size_t i = 0; i < hand_geoms.size(); ++i) {
      m->geom_contype[hand_geoms[i]] = on ? saved_contype[i] : 0;
      m->geom_conaffinity[hand_geoms[i]] = on ? saved_conaffinity[i] : 0;
    }
  }
  /// Cancels the hand links' weight: a Cartesian force -m g at each hand body's centre of mass
  /// (MuJoCo 2.2.2 has no gravcomp). xfrc_applied persists across steps.
  void gravityCompensation(bool on) {
    for (int b = 0; b < m->nbody; ++b) {
      if (body_link[b] < 0) continue;
      for (int k = 0; k < 3; ++k) d->xfrc_applied[6 * b + k] = on ? -m->opt.gravity[k] * m->body_mass[b] : 0.0;
    }
  }
  /// The hand link of a hand-object contact, or -1 for any other contact; `object_second`: the
  /// object is geom2 (MuJoCo's contact force acts on geom2 along the normal).
  int handLinkOnObject(const mjContact& c, bool* object_second = nullptr) const {
    const int b1 = m->geom_bodyid[c.geom1], b2 = m->geom_bodyid[c.geom2];
    if (object_second) *object_second = b2 == object;
    if (b1 == object) return body_link[b2];
    if (b2 == object) return body_link[b1];
    return -1;
  }
  /// Hand links touching the object (contacts within 1 mm), in link order.
  std::vector<int> touchingLinks() const {
    std::vector<int> links;
    for (int i = 0; i < d->ncon; ++i) {
      const mjContact& c = d->contact[i];
      if (c.dist > 1e-3) continue;
      const int link = handLinkOnObject(c);
      if (link >= 0) links.push_back(link);
    }
    std::sort(links.begin(), links.end());
    links.erase(std::unique(links.begin(), links.end()), links.end());
    return links;
  }
  /// The hand's contact forces on the object (after mj_forward or a step): the sum of the normal
  /// forces (N) and the net force in the world frame (N), for the debug log.
  void handForceOnObject(double& normal_sum, Vec3& net) const {
    normal_sum = 0;
    net = Vec3::Zero();
    for (int i = 0; i < d->ncon; ++i) {
      const mjContact& c = d->contact[i];
      bool object_second = false;
      if (handLinkOnObject(c, &object_second) < 0) continue;
      mjtNum f[6];
      mj_contactForce(m, d, i, f);  // in the contact frame: normal first; the force on geom2
      Vec3 w = Vec3::Zero();
      for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 3; ++k) w[k] += f[r] * c.frame[3 * r + k];
      normal_sum += f[0];
      net += object_second ? w : Vec3(-w);  // the force on the object
    }
  }
  /// Deepest hand-object penetration among MuJoCo's contacts (the contacts' softness shows here).
  double objectPenetration() const {
    double deepest = 0;
    for (int i = 0; i < d->ncon; ++i)
      if (handLinkOnObject(d->contact[i]) >= 0) deepest = std::max(deepest, -d->contact[i].dist);
    return deepest;
  }
  /// Deepest hand-object or hand-table penetration among MuJoCo's contacts (after mj_forward).
  double contactPenetration() const {
    double deepest = 0;
    for (int i = 0; i < d->ncon; ++i) {
      const mjContact& c = d->contact[i];
      const bool h1 = body_link[m->geom_bodyid[c.geom1]] >= 0, h2 = body_link[m->geom_bodyid[c.geom2]] >= 0;
      if (h1 != h2) deepest = std::max(deepest, -c.dist);
    }
    return deepest;
  }
};

/// The object's centre of mass and orientation in the palm frame.
struct Relative {
  Vec3 p;
  Quat q;
};
Relative objectInHand(const Scene& s) {
  const Pose palm = s.bodyPose(s.palm);
  const Pose obj = s.bodyPose(s.object);
  const Quat qi = palm.q.conjugate();
  return {qi * (s.bodyCom(s.object) - palm.p), qi * obj.q};
}

Pose interpolate(const Pose& a, const Pose& b, double t) {
  return Pose(a.p + t * (b.p - a.p), a.q.slerp(t, b.q).normalized());
}

}  // namespace

std::string linkBodyName(const std::string& link) { return "hand_" + link; }

void Options::validate() const {
  auto bad = [](const char* key, const std::string& why) {
    throw InputError(std::string("mujoco_driver: ") + key + ": " + why);
  };
  if (!(friction > 0)) bad("friction", "must be positive");
  if (!(torsional_friction >= 0)) bad("torsional_friction", "must be >= 0");
  if (!(timestep > 0 && timestep <= 0.01)) bad("timestep", "must be in (0, 0.01] s");
  if (noslip_iterations < 0) bad("noslip_iterations", "must be >= 0");
  if (condim != 3 && condim != 4 && condim != 6) bad("condim", "must be 3, 4 or 6");
  if (cone != "elliptic" && cone != "pyramidal") bad("cone", "must be elliptic or pyramidal");
  if (solver_iterations < 1) bad("solver_iterations", "must be >= 1");
  if (!(wrist_timeconst >= 2 * timestep && wrist_timeconst <= 1))
    bad("wrist_timeconst", "must be in [2 timestep, 1] s (MuJoCo needs at least two steps per time constant)");
  if (!(contact_timeconst >= 2 * timestep && contact_timeconst <= 1))
    bad("contact_timeconst", "must be in [2 timestep, 1] s (MuJoCo needs at least two steps per time constant)");
  if (!(contact_dampratio > 0 && contact_dampratio <= 10)) bad("contact_dampratio", "must be in (0, 10]");
  if (!(contact_solimp[0] > 0 && contact_solimp[0] <= contact_solimp[1] && contact_solimp[1] < 1 && contact_solimp[2] > 0))
    bad("contact_solimp", "must be [dmin, dmax, width] with 0 < dmin <= dmax < 1 and width > 0 m");
  if (!(torque_limit >= 0)) bad("torque_limit", "must be >= 0");
  if (!(default_torque > 0)) bad("default_torque", "must be positive");
  if (!(kp > 0)) bad("kp", "must be positive");
  if (!(joint_damping >= 0)) bad("joint_damping", "must be >= 0");
  if (!(armature >= 0)) bad("armature", "must be >= 0");
  if (!(hand_density > 0)) bad("hand_density", "must be positive");
  if (!(object_mass >= 0)) bad("object_mass", "must be >= 0");
  slabs.validate();
  if (!(settle_time >= 0)) bad("settle_time", "must be >= 0");
  if (!(max_penetration >= 0)) bad("max_penetration", "must be >= 0");
  if (!(approach_time > 0)) bad("approach_time", "must be positive");
  if (!(squeeze_time > 0)) bad("squeeze_time", "must be positive");
  if (!(squeeze_factor >= 0)) bad("squeeze_factor", "must be >= 0");
  if (!(lift_height > 0)) bad("lift_height", "must be positive");
  if (!(lift_speed > 0)) bad("lift_speed", "must be positive");
  if (!(hold_time >= 0)) bad("hold_time", "must be >= 0");
  if (!(success_height >= 0)) bad("success_height", "must be >= 0");
  if (!(lifted_rise > 0)) bad("lifted_rise", "must be positive");
  if (!(drop_time > 0)) bad("drop_time", "must be positive");
  if (!(disturbance_time > 0)) bad("disturbance_time", "must be positive");
  if (!(disturbance_max_displacement > 0)) bad("disturbance_max_displacement", "must be positive");
  if (!(disturbance_max_rotation > 0)) bad("disturbance_max_rotation", "must be positive");
}

Driver::Driver(std::shared_ptr<const Hand> hand, Options options) : hand_(std::move(hand)), o_(std::move(options)) {
  if (!hand_) throw InputError("mujoco_driver: no hand");
  o_.validate();
  const HandDescription& h = hand_->description();
  if (h.numJoints() == 0 || h.links.empty()) throw InputError("mujoco_driver: hand '" + h.name + "' has no joint");
  // Joint types: the hand description has none; a URDF hand knows them (steps()).
  slide_.assign(h.joints.size(), false);
  if (const auto* urdf = dynamic_cast<const UrdfHand*>(hand_.get())) {
    for (std::size_t j = 0; j < h.joints.size(); ++j) {
      const int link = h.joints[j].child_link;
      if (link >= 0 && link < static_cast<int>(urdf->steps().size())) slide_[j] = urdf->steps()[link].type == 2;
    }
  }
  for (std::size_t l = 0; l < h.links.size(); ++l)
    if (h.links[l].parent_link < 0 && l != 0) throw InputError("mujoco_driver: hand '" + h.name + "' has several root links");

  // Assets: one mesh per convex piece of every link.
  std::ostringstream assets;
  for (std::size_t l = 0; l < h.links.size(); ++l)
    for (std::size_t k = 0; k < h.links[l].collision.size(); ++k)
      assets << "    <mesh name=\"hm_" << l << "_" << k << "\" vertex=\"" << vertexList(h.links[l].collision[k].vertices)
             << "\"/>\n";
  hand_assets_ = assets.str();

  // Bodies: children lists, then a recursive emit (links are in topological order).
  std::vector<std::vector<int>> children(h.links.size());
  for (std::size_t l = 1; l < h.links.size(); ++l) children[h.links[l].parent_link].push_back(static_cast<int>(l));
  std::ostringstream body;
  std::function<void(int, int)> emit = [&](int l, int depth) {
    const HandLink& link = h.links[l];
    const std::string pad(4 + 2 * depth, ' ');
    Pose rel;
    if (link.parent_joint >= 0) rel = h.joints[link.parent_joint].origin;
    else if (link.parent_link >= 0) rel = link.fixed_offset;
    body << pad << "<body name=\"" << linkBodyName(link.name) << "\" pos=\"" << vec3(rel.p) << "\" quat=\""
         << quatWxyz(rel.q) << "\">\n";
    if (link.parent_link < 0) {
      body << pad << "  <freejoint name=\"hand_free\"/>\n";
    } else if (link.parent_joint >= 0) {
      const HandJoint& j = h.joints[link.parent_joint];
      body << pad << "  <joint name=\"" << j.name << "\" type=\"" << (slide_[link.parent_joint] ? "slide" : "hinge")
           << "\" axis=\"" << vec3(j.axis) << "\" limited=\"true\" range=\"" << num(j.lower) << " " << num(j.upper)
           << "\" damping=\"" << num(o_.joint_damping) << "\" armature=\"" << num(o_.armature) << "\"/>\n";
    }
    for (std::size_t k = 0; k < link.collision.size(); ++k)
      body << pad << "  <geom type=\"mesh\" mesh=\"hm_" << l << "_" << k
           << "\" contype=\"2\" conaffinity=\"1\" group=\"1\" density=\"" << num(o_.hand_density) << "\"/>\n";
    for (int c : children[l]) emit(c, depth + 1);
    body << pad << "</body>\n";
  };
  emit(0, 0);
  hand_body_ = body.str();

  std::ostringstream eq, act;
  // The weld's relpose is given explicitly: in 2.2.2 the default keeps the reference-pose offset.
  eq << "    <weld name=\"wrist\" body1=\"wrist_mocap\" body2=\"" << linkBodyName(h.links[0].name)
     << "\" relpose=\"0 0 0 1 0 0 0\" solref=\"" << num(o_.wrist_timeconst) << " 1\"/>\n";
  for (const HandJoint& j : h.joints) {
    if (j.independent()) {
      const double t = o_.torque_limit > 0 ? o_.torque_limit : (j.effort_limit > 0 ? j.effort_limit : o_.default_torque);
      act << "    <position name=\"act_" << j.name << "\" joint=\"" << j.name << "\" kp=\"" << num(o_.kp)
          << "\" ctrllimited=\"true\" ctrlrange=\"" << num(j.lower) << " " << num(j.upper)
          << "\" forcelimited=\"true\" forcerange=\"" << num(-t) << " " << num(t) << "\"/>\n";
    } else {
      // q = multiplier * q_m + offset (MuJoCo: q1 = c0 + c1 q2 + ...).
      eq << "    <joint joint1=\"" << j.name << "\" joint2=\"" << h.joints[j.mimic_of].name << "\" polycoef=\""
         << num(j.offset) << " " << num(j.multiplier) << " 0 0 0\" solref=\"0.004 1\"/>\n";
    }
  }
  hand_equality_ = eq.str();
  hand_actuators_ = act.str();
}

std::string Driver::sceneXml(const ObjectModel& object) const {
  const std::vector<ConvexPiece> pieces = simulationPieces(object, o_.slabs);
  const double mass = o_.object_mass > 0 ? o_.object_mass : object.mass;
  const MassProperties mp = meshMassProperties(object.mesh, mass);
  std::ostringstream x;
  x << "<mujoco model=\"poegrasp_execute\">\n"
    << "  <compiler angle=\"radian\" inertiafromgeom=\"auto\" boundmass=\"1e-4\" boundinertia=\"1e-9\"/>\n"
    << "  <option timestep=\"" << num(o_.timestep) << "\" cone=\"" << o_.cone << "\" noslip_iterations=\""
    << o_.noslip_iterations << "\" iterations=\"" << o_.solver_iterations
    << "\" gravity=\"0 0 -9.81\" impratio=\"1\">\n"
    // multiccd: several contact points per convex-convex pair (2.2.2 otherwise gives one, and a
    // flat pad on a flat face pivots about it).
    << "    <flag multiccd=\"" << (o_.multiccd ? "enable" : "disable") << "\"/>\n  </option>\n"
    << "  <size njmax=\"4000\" nconmax=\"1000\"/>\n"
    << "  <default>\n"
    << "    <geom condim=\"" << o_.condim << "\" friction=\"" << num(o_.friction) << " " << num(o_.torsional_friction)
    << " 0.0001\" margin=\"0\" solref=\"" << num(o_.contact_timeconst) << " " << num(o_.contact_dampratio)
    << "\" solimp=\"" << num(o_.contact_solimp[0]) << " " << num(o_.contact_solimp[1]) << " " << num(o_.contact_solimp[2])
    << "\"/>\n"
    << "  </default>\n"
    << "  <asset>\n"
    << hand_assets_;
  for (std::size_t k = 0; k < pieces.size(); ++k)
    x << "    <mesh name=\"om_" << k << "\" vertex=\"" << vertexList(pieces[k]) << "\"/>\n";
  x << "  </asset>\n  <worldbody>\n"
    << "    <geom name=\"table\" type=\"plane\" size=\"2 2 0.01\" contype=\"1\" conaffinity=\"1\"/>\n"
    << "    <body name=\"wrist_mocap\" mocap=\"true\"/>\n"
    << hand_body_ << "    <body name=\"object\">\n"
    << "      <freejoint name=\"object_free\"/>\n";
  const Mat3& I = mp.inertia;
  x << "      <inertial pos=\"" << vec3(mp.com) << "\" mass=\"" << num(mp.mass) << "\" fullinertia=\"" << num(I(0, 0))
    << " " << num(I(1, 1)) << " " << num(I(2, 2)) << " " << num(I(0, 1)) << " " << num(I(0, 2)) << " " << num(I(1, 2))
    << "\"/>\n";
  for (std::size_t k = 0; k < pieces.size(); ++k)
    x << "      <geom type=\"mesh\" mesh=\"om_" << k << "\" contype=\"1\" conaffinity=\"3\" group=\"2\"/>\n";
  x << "    </body>\n  </worldbody>\n  <equality>\n"
    << hand_equality_ << "  </equality>\n  <actuator>\n"
    << hand_actuators_ << "  </actuator>\n</mujoco>\n";
  return x.str();
}

namespace {

std::unique_ptr<Scene> makeScene(const std::string& xml, const HandDescription& h) {
  auto s = std::make_unique<Scene>();
  s->m = compileXml(xml);
  s->d = mj_makeData(s->m);
  if (!s->d) throw InternalError("MuJoCo: mj_makeData failed");
  mjModel* m = s->m;
  auto id = [&](mjtObj type, const std::string& name) {
    const int i = mj_name2id(m, type, name.c_str());
    if (i < 0) throw InternalError("MuJoCo scene: no " + name);
    return i;
  };
  s->mocap = m->body_mocapid[id(mjOBJ_BODY, "wrist_mocap")];
  s->palm = id(mjOBJ_BODY, linkBodyName(h.links[0].name));
  s->object = id(mjOBJ_BODY, "object");
  s->object_qpos = m->jnt_qposadr[id(mjOBJ_JOINT, "object_free")];
  s->palm_qpos = m->jnt_qposadr[id(mjOBJ_JOINT, "hand_free")];
  s->table = id(mjOBJ_GEOM, "table");
  s->body_link.assign(m->nbody, -1);
  for (int l = 0; l < h.numLinks(); ++l) s->body_link[id(mjOBJ_BODY, linkBodyName(h.links[l].name))] = l;
  for (const HandJoint& j : h.joints) {
    s->joint_qpos.push_back(m->jnt_qposadr[id(mjOBJ_JOINT, j.name)]);
    s->actuator.push_back(j.independent() ? id(mjOBJ_ACTUATOR, "act_" + j.name) : -1);
  }
  for (int g = 0; g < m->ngeom; ++g) {
    if (s->body_link[m->geom_bodyid[g]] < 0) continue;
    s->hand_geoms.push_back(g);
    s->saved_contype.push_back(m->geom_contype[g]);
    s->saved_conaffinity.push_back(m->geom_conaffinity[g]);
  }
  return s;
}

void setHand(Scene& s, const Pose& wrist, const Eigen::VectorXd& q) {
  Scene::setFree(s.d->qpos + s.palm_qpos, wrist);
  s.setMocap(wrist);
  for (std::size_t j = 0; j < s.joint_qpos.size(); ++j) s.d->qpos[s.joint_qpos[j]] = q[static_cast<Eigen::Index>(j)];
  s.setControls(q);
}

}  // namespace

std::vector<Pose> Driver::mujocoLinkPoses(const ObjectModel& object, const Pose& wrist, const Eigen::VectorXd& q) const {
  const HandDescription& h = hand_->description();
  auto s = makeScene(sceneXml(object), h);
  setHand(*s, wrist, q);
  mj_kinematics(s->m, s->d);
  std::vector<Pose> out;
  for (int l = 0; l < h.numLinks(); ++l) out.push_back(s->bodyPose(mj_name2id(s->m, mjOBJ_BODY, linkBodyName(h.links[l].name).c_str())));
  return out;
}

ExecutionResult Driver::execute(const ExecutionRequest& req) const {
  const HandDescription& h = hand_->description();
  // --- the request
  if (req.approach.empty()) throw InputError("execute: the approach path has no waypoint");
  for (std::size_t i = 0; i < req.approach.size(); ++i) {
    const Waypoint& w = req.approach[i];
    if (w.joints.size() != h.numJoints())
      throw InputError("execute: waypoint " + std::to_string(i) + " has " + std::to_string(w.joints.size()) +
                       " joints, hand '" + h.name + "' has " + std::to_string(h.numJoints()));
    if (!w.wrist.isFinite() || !w.joints.allFinite())
      throw InputError("execute: waypoint " + std::to_string(i) + " is not finite");
  }
  if (!req.object || req.object->mesh.empty()) throw InputError("execute: no object mesh");
  if (!req.object_pose.isFinite()) throw InputError("execute: the object pose is not finite");

  const ObjectModel& obj = *req.object;
  auto scene = makeScene(sceneXml(obj), h);
  Scene& s = *scene;
  mjModel* m = s.m;
  mjData* d = s.d;
  const double dt = m->opt.timestep;
  auto steps = [dt](double seconds) { return std::max(0, static_cast<int>(std::lround(seconds / dt))); };

  std::vector<Eigen::VectorXd> qs;
  for (const Waypoint& w : req.approach) qs.push_back(hand_->clampAndCouple(w.joints));
  const Eigen::VectorXd& q_pre = qs.front();
  const Eigen::VectorXd& q_grasp = qs.back();

  ExecutionResult r;
  // --- scene: object placed, hand at the pre-grasp with its contacts off while the object settles
  Scene::setFree(d->qpos + s.object_qpos, Pose(req.object_pose.p, req.object_pose.q.normalized()));
  setHand(s, req.approach.front().wrist, q_pre);
  s.gravityCompensation(o_.gravity_compensation);
  s.handContacts(false);
  mj_forward(m, d);
  for (int i = 0, n = steps(o_.settle_time); i < n; ++i) mj_step(m, d);
  // Put the hand back exactly at the pre-grasp (the weld let it move a little) with contacts on.
  setHand(s, req.approach.front().wrist, q_pre);
  for (int k = 0; k < m->nv; ++k)
    if (m->body_rootid[m->dof_bodyid[k]] == s.palm) d->qvel[k] = 0;
  s.handContacts(true);
  mj_forward(m, d);
  const Vec3 rest_com = s.bodyCom(s.object);
  const double rest_com_z = rest_com.z();
  auto objectLowest = [&]() {
    const Pose p = s.bodyPose(s.object);
    double lo = 1e9;
    for (const Vec3& v : obj.mesh.vertices) lo = std::min(lo, p.transform(v).z());
    return lo;
  };
  auto linkNames = [&](const std::vector<int>& links) {
    std::vector<std::string> names;
    for (int l : links) names.push_back(h.links[l].name);
    return names;
  };
  auto finish = [&](ExecutionResult& res) {
    res.final_object_pose = s.bodyPose(s.object);
    res.final_height = objectLowest();
    res.contacts = linkNames(s.touchingLinks());
    res.simulated_time = d->time;
  };

  auto phase = [&](const char* name) {
    if (log::level() < log::Level::Debug) return;
    const Pose o = s.bodyPose(s.object), palm = s.bodyPose(s.palm), mc = s.mocapPose();
    char buf[400];
    std::snprintf(buf, sizeof buf, "mujoco_driver: %s t=%.3f object (%.4f %.4f %.4f) palm (%.4f %.4f %.4f) mocap (%.4f %.4f %.4f) contacts %zu pen %.1f mm obj %.1f mm",
                  name, d->time, o.p.x(), o.p.y(), o.p.z(), palm.p.x(), palm.p.y(), palm.p.z(), mc.p.x(), mc.p.y(), mc.p.z(),
                  s.touchingLinks().size(), 1e3 * s.contactPenetration(), 1e3 * s.objectPenetration());
    double normal = 0;
    Vec3 net;
    s.handForceOnObject(normal, net);
    char fbuf[120];
    std::snprintf(fbuf, sizeof fbuf, " hand on object: normal %.2f N, net (%.2f %.2f %.2f) N", normal, net.x(), net.y(), net.z());
    std::string q;
    for (std::size_t j = 0; j < s.joint_qpos.size(); ++j) q += " " + num(std::round(d->qpos[s.joint_qpos[j]] * 1000) / 1000);
    log::debug(std::string(buf) + fbuf + " q" + q);
  };
  phase("settled");
  // --- 1. penetration at the pre-grasp: the hand's convex pieces against the object's mesh surface
  // (surface samples inside a link) and the table, and MuJoCo's contact depths against the pieces
  // (which also catch a link entirely inside the object).
  {
    std::vector<Pose> links;
    hand_->forwardKinematics(req.approach.front().wrist, q_pre, links);
    Rng rng(0x5eed, 0);
    const Pose op = s.bodyPose(s.object);
    std::vector<Vec3> pts = sampleSurface(obj.mesh, 4000, rng);
    for (Vec3& p : pts) p = op.transform(p);
    double pen = s.contactPenetration();
    for (int l = 0; l < h.numLinks(); ++l) {
      if (!h.links[l].hasGeometry()) continue;
      pen = std::max(pen, maxPenetrationDepth(h.links[l].collision, links[l], pts));
      for (const ConvexPolytope& piece : h.links[l].collision)
        for (const Vec3& v : piece.vertices) pen = std::max(pen, -links[l].transform(v).z());
    }
    r.start_penetration = pen;
    if (pen > o_.max_penetration) {
      r.outcome = ExecutionOutcome::Infeasible;
      char buf[160];
      std::snprintf(buf, sizeof buf, "the pre-grasp penetrates the object or the table by %.1f mm (more than %.1f mm)",
                    1e3 * pen, 1e3 * o_.max_penetration);
      r.reason = buf;
      finish(r);
      return r;
    }
  }

  // --- 2. approach: the wrist (mocap) and the finger targets along the waypoints
  const int nseg = static_cast<int>(req.approach.size()) - 1;
  if (nseg > 0) {
    const int n = steps(o_.approach_time);
    for (int i = 1; i <= n; ++i) {
      const double t = static_cast<double>(i) / n * nseg;
      const int k = std::min(nseg - 1, static_cast<int>(std::floor(t)));
      const double a = t - k;
      s.setMocap(interpolate(req.approach[k].wrist, req.approach[k + 1].wrist, a));
      s.setControls((1 - a) * qs[k] + a * qs[k + 1]);
      mj_step(m, d);
    }
  }

  // --- 3. squeeze: targets past the grasp, clamped; the torque limits bound the force
  // Positions as of the last step's start (mj_step leaves them one step, 2 ms, behind): no extra
  // mj_forward here, which would recompute the contacts the next step's solver starts from.
  r.approach_contacts = linkNames(s.touchingLinks());
  const Vec3 approached_com = s.bodyCom(s.object);
  r.approach_displacement = (approached_com - rest_com).norm();
  phase("approached");
  const Eigen::VectorXd q_target = hand_->clampAndCouple(q_grasp + o_.squeeze_factor * (q_grasp - q_pre));
  {
    const int n = std::max(1, steps(o_.squeeze_time));
    for (int i = 1; i <= n; ++i) {
      const double a = std::min(1.0, 2.0 * i / n);  // ramp over the first half, then hold
      s.setControls(q_grasp + a * (q_target - q_grasp));
      mj_step(m, d);
    }
  }
  r.grasp_contacts = linkNames(s.touchingLinks());
  r.squeeze_penetration = s.objectPenetration();
  r.squeeze_displacement = (s.bodyCom(s.object) - approached_com).norm();
  phase("squeezed");
  mjData* snapshot = mj_copyData(nullptr, m, d);
  struct DataFree {
    mjData* p;
    ~DataFree() { mj_deleteData(p); }
  } snapshot_owner{snapshot};

  // --- 4. lift the wrist, then hold
  auto trackRise = [&]() { r.max_rise = std::max(r.max_rise, s.bodyCom(s.object).z() - rest_com_z); };
  {
    const Pose start = s.mocapPose();
    const int n = steps(o_.lift_height / o_.lift_speed);
    for (int i = 1; i <= n; ++i) {
      Pose p = start;
      p.p.z() += o_.lift_height * i / n;
      s.setMocap(p);
      mj_step(m, d);
      trackRise();
      if (i == n / 10) phase("lifting");  // 2 cm up: the object has left the table or is slipping
    }
  }
  phase("lifted");
  {
    mj_forward(m, d);
    const Relative start = objectInHand(s);
    const int n = steps(o_.hold_time);
    const int drop_steps = std::max(1, steps(o_.drop_time));
    int untouched = 0;
    Relative now = start;
    for (int i = 0; i < n; ++i) {
      mj_step(m, d);
      trackRise();
      now = objectInHand(s);
      r.hold_max_displacement = std::max(r.hold_max_displacement, (now.p - start.p).norm());
      untouched = s.touchingLinks().empty() ? untouched + 1 : 0;
      if (untouched >= drop_steps) break;  // nothing holds it any more: the verdict cannot change
    }
    r.hold_displacement = (now.p - start.p).norm();
    r.hold_rotation = quatAngle(now.q, start.q);
  }
  mj_forward(m, d);
  phase("held");
  finish(r);

  // --- 5. verdict
  char buf[200];
  const bool high = r.final_height > o_.success_height;
  const bool touching = !r.contacts.empty();
  if (high && touching) {
    r.success = true;
    r.outcome = ExecutionOutcome::Ok;
    std::snprintf(buf, sizeof buf, "held for %.1f s; lowest point %.3f m, touching %zu links", o_.hold_time,
                  r.final_height, r.contacts.size());
  } else if (r.max_rise > o_.lifted_rise) {
    r.outcome = ExecutionOutcome::Dropped;
    std::snprintf(buf, sizeof buf, "rose %.3f m with the hand but ended with its lowest point at %.3f m%s", r.max_rise,
                  r.final_height, touching ? "" : ", not touching the hand");
  } else {
    r.outcome = ExecutionOutcome::NeverLifted;
    std::snprintf(buf, sizeof buf, "never rose with the hand (largest rise %.3f m); %zu links touched it after the squeeze",
                  r.max_rise, r.grasp_contacts.size());
  }
  r.reason = buf;

  // --- disturbance test: from the post-squeeze state, without table and gravity
  if (o_.disturbance && req.options.disturbance) {
    r.disturbance.run = true;
    r.disturbance.success = true;
    for (int k = 0; k < 3; ++k) m->opt.gravity[k] = 0;
    m->geom_contype[s.table] = 0;
    m->geom_conaffinity[s.table] = 0;
    const double force = m->body_mass[s.object] * 9.81;
    const int n = steps(o_.disturbance_time);
    for (int dir = 0; dir < 6; ++dir) {
      mj_copyData(d, m, snapshot);
      mju_zero(d->xfrc_applied, 6 * m->nbody);
      d->xfrc_applied[6 * s.object + dir / 2] = (dir % 2 == 0 ? 1.0 : -1.0) * force;
      mj_forward(m, d);
      const Relative start = objectInHand(s);
      double disp = 0, rot = 0;
      for (int i = 0; i < n; ++i) {
        mj_step(m, d);
        const Relative now = objectInHand(s);
        disp = std::max(disp, (now.p - start.p).norm());
        rot = std::max(rot, quatAngle(now.q, start.q));
        // Far beyond both thresholds: the verdict for this direction is settled.
        if (disp > 4 * o_.disturbance_max_displacement) break;
      }
      r.disturbance.displacement[dir] = disp;
      r.disturbance.rotation[dir] = rot;
      if (disp >= o_.disturbance_max_displacement || rot >= o_.disturbance_max_rotation) r.disturbance.success = false;
    }
  }
  for (int w = 0; w < mjNWARNING; ++w)
    if (d->warning[w].number > 0 && (w == mjWARN_CONTACTFULL || w == mjWARN_CNSTRFULL || w == mjWARN_BADQACC))
      log::warn("mujoco_driver: MuJoCo warning " + std::to_string(w) + " occurred " + std::to_string(d->warning[w].number) +
                " times (the simulation may be unreliable)");
  return r;
}

}  // namespace poegrasp::mujoco_driver
