#include "poegrasp/learning/grasp_model.hpp"

#include <nlohmann/json.hpp>

#include "poegrasp/core/error.hpp"
#include "poegrasp/core/io.hpp"

namespace poegrasp {

using nlohmann::json;

GraspTypeModel learnGraspType(const Hand& hand, const Demonstration& demo, const FeatureCloud& features,
                              const LearningOptions& options) {
  const HandDescription& desc = hand.description();
  if (demo.path.size() < 2) throw InputError(demo.source + ": a demonstration needs at least two waypoints");
  for (const Waypoint& w : demo.path)
    if (w.joints.size() != desc.numJoints())
      throw InputError(demo.source + ": waypoints have " + std::to_string(w.joints.size()) + " joints, the hand '" +
                       desc.name + "' has " + std::to_string(desc.numJoints()));
  GraspTypeModel m;
  m.name = demo.grasp_type;
  m.path = demo.path;
  // Sec. 5.1: models are learned from the final configuration of the demonstrated trajectory.
  const Eigen::VectorXd q = hand.clampAndCouple(demo.grasp().joints);
  std::vector<Pose> poses;
  hand.forwardKinematics(demo.grasp().wrist, q, poses);
  for (int l = 0; l < desc.numLinks(); ++l) {
    if (auto cm = learnContactModel(hand, poses, l, features, options.contact)) m.contacts.push_back(std::move(*cm));
  }
  m.configuration = learnConfigurationModel(hand, hand.clampAndCouple(demo.pregrasp().joints), q, options.configuration);
  return m;
}

namespace {

json poseJson(const Pose& p) { return json::array({p.p.x(), p.p.y(), p.p.z(), p.q.w(), p.q.x(), p.q.y(), p.q.z()}); }
Pose poseFrom(const json& j) {
  const Quat q(j.at(3).get<double>(), j.at(4), j.at(5), j.at(6));
  // A zero quaternion is no rotation at all: it would silently give NaN frames downstream.
  const double n = q.norm();
  if (!(n > 1e-6)) throw InputError("a pose has a zero quaternion");
  // Unit to rounding (as saved): kept as written, so a model loads bit for bit (normalising a
  // normalised quaternion again may move its last bit); any other is normalised.
  return Pose(Vec3(j.at(0), j.at(1), j.at(2)), std::abs(n - 1.0) <= 1e-14 ? q : q.normalized());
}
json vecJson(const Eigen::VectorXd& v) { return json(std::vector<double>(v.data(), v.data() + v.size())); }
Eigen::VectorXd vecFrom(const json& j) {
  const auto v = j.get<std::vector<double>>();
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

}  // namespace

void saveModel(const std::string& path, const ModelFile& m) {
  json j;
  j["format"] = "poegrasp-model";
  j["version"] = ModelFile::kVersion;
  j["units"] = "metres, radians; poses [x, y, z, qw, qx, qy, qz]";
  j["hand"] = {{"name", m.hand_name}, {"joints", m.hand_joints}, {"links", m.hand_links}};
  const auto& c = m.options.contact;
  const auto& h = m.options.configuration;
  j["parameters"] = {
      {"contact", {{"cutoff", c.cutoff}, {"lambda", c.lambda}, {"min_features", c.min_features},
                   {"require_normal_facing", c.require_normal_facing}, {"sigma_p", c.sigma_p}, {"kappa_q", c.kappa_q},
                   {"sigma_r_scale", c.sigma_r_scale}, {"sigma_r_min", c.sigma_r_min}}},
      {"configuration", {{"num_kernels", h.num_kernels}, {"beta", h.beta}, {"sigma", h.sigma},
                         {"weight", h.weight == ConfigurationModelOptions::Weight::Paper ? "paper" : "original"},
                         {"alpha", h.alpha}}}};
  json types = json::array();
  for (const GraspTypeModel& t : m.types) {
    json jt;
    jt["name"] = t.name;
    json contacts = json::array();
    for (const ContactModel& cm : t.contacts) {
      json kernels = json::array();
      for (const ContactKernel& k : cm.kernels()) {
        json row = poseJson(k.u);
        row.push_back(k.r[0]);
        row.push_back(k.r[1]);
        row.push_back(k.weight);
        kernels.push_back(row);
      }
      const auto& bw = cm.bandwidth();
      contacts.push_back({{"link", cm.link()}, {"link_name", cm.linkName()}, {"weight_sum", cm.weightSum()},
                          {"sigma_p", bw.sigma_p}, {"kappa_q", bw.kappa_q}, {"sigma_r", {bw.sigma_r[0], bw.sigma_r[1]}},
                          {"kernels_pose_r_w", kernels}});
    }
    jt["contact_models"] = contacts;
    json ck = json::array();
    for (const auto& k : t.configuration.kernels()) ck.push_back(vecJson(k));
    jt["configuration_model"] = {{"sigma", t.configuration.sigma()}, {"grasp", vecJson(t.configuration.grasp())},
                                 {"weights", t.configuration.weights()}, {"kernels", ck}};
    json path = json::array();
    for (const Waypoint& w : t.path) path.push_back({{"wrist", poseJson(w.wrist)}, {"joints", vecJson(w.joints)}});
    jt["path"] = path;
    types.push_back(jt);
  }
  j["grasp_types"] = types;
  writeFileAtomic(path, j.dump() + "\n");
}

ModelFile loadModel(const std::string& path) {
  const std::string text = readFile(path);
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    throw InputError(path + ": not a poegrasp model file (JSON parse error at byte " + std::to_string(e.byte) +
                     (text.size() > 0 && e.byte >= text.size() ? ", file truncated?" : "") + ")");
  } catch (const json::exception& e) {
    // Not only syntax errors: a number too large for a double is out_of_range (found by fuzzing).
    throw InputError(path + ": not a poegrasp model file (" + std::string(e.what()) + ")");
  }
  // Typed look-ups that cannot throw on a field of the wrong type (fuzzing habits).
  if (!j.is_object() || !j.contains("format") || !j["format"].is_string() || j["format"] != "poegrasp-model")
    throw InputError(path + ": not a poegrasp model file (no \"format\": \"poegrasp-model\")");
  const int version = j.contains("version") && j["version"].is_number_integer() ? j["version"].get<int>() : -1;
  if (version != ModelFile::kVersion)
    throw InputError(path + ": model file version " + std::to_string(version) + ", this poegrasp reads version " +
                     std::to_string(ModelFile::kVersion) + " (learn the model again)");
  ModelFile m;
  try {
    m.hand_name = j.at("hand").at("name");
    m.hand_joints = j.at("hand").at("joints").get<std::vector<std::string>>();
    m.hand_links = j.at("hand").at("links").get<std::vector<std::string>>();
    const json& pc = j.at("parameters").at("contact");
    auto& c = m.options.contact;
    c.cutoff = pc.at("cutoff");
    c.lambda = pc.at("lambda");
    c.min_features = pc.at("min_features");
    c.require_normal_facing = pc.at("require_normal_facing");
    c.sigma_p = pc.at("sigma_p");
    c.kappa_q = pc.at("kappa_q");
    c.sigma_r_scale = pc.at("sigma_r_scale");
    c.sigma_r_min = pc.at("sigma_r_min");
    const json& ph = j.at("parameters").at("configuration");
    auto& h = m.options.configuration;
    h.num_kernels = ph.at("num_kernels");
    h.beta = ph.at("beta");
    h.sigma = ph.at("sigma");
    h.weight = ph.at("weight") == "original" ? ConfigurationModelOptions::Weight::Original : ConfigurationModelOptions::Weight::Paper;
    h.alpha = ph.at("alpha");
    for (const json& jt : j.at("grasp_types")) {
      GraspTypeModel t;
      t.name = jt.at("name");
      for (const json& jc : jt.at("contact_models")) {
        std::vector<ContactKernel> kernels;
        for (const json& row : jc.at("kernels_pose_r_w")) {
          ContactKernel k;
          k.u = poseFrom(row);
          k.r = Eigen::Vector2d(row.at(7), row.at(8));
          k.weight = row.at(9);
          kernels.push_back(k);
        }
        KernelBandwidth bw;
        bw.sigma_p = jc.at("sigma_p");
        bw.kappa_q = jc.at("kappa_q");
        bw.sigma_r = Eigen::Vector2d(jc.at("sigma_r").at(0), jc.at("sigma_r").at(1));
        // The link indexes the hand's links in planning: check it against the names stored here.
        const int link = jc.at("link");
        const std::string link_name = jc.at("link_name");
        if (link < 0 || static_cast<std::size_t>(link) >= m.hand_links.size() || m.hand_links[link] != link_name)
          throw InputError("contact model of link " + std::to_string(link) + " ('" + link_name +
                           "') does not match the hand's links");
        if (!(bw.sigma_p > 0 && bw.kappa_q > 0 && bw.sigma_r[0] > 0 && bw.sigma_r[1] > 0))
          throw InputError("contact model of link '" + link_name + "' has a bandwidth that is not > 0");
        t.contacts.push_back(ContactModel::fromNormalised(link, link_name, std::move(kernels), bw, jc.at("weight_sum")));
      }
      const json& jm = jt.at("configuration_model");
      // Sizes are checked here: the models index them without checks (Eigen asserts, or reads
      // out of bounds in a release build).
      const std::string where = "grasp type '" + t.name + "': ";
      const std::size_t nj = m.hand_joints.size();
      const Eigen::VectorXd grasp = vecFrom(jm.at("grasp"));
      if (static_cast<std::size_t>(grasp.size()) != nj)
        throw InputError(where + "configuration_model.grasp has " + std::to_string(grasp.size()) + " joints, the hand " +
                         std::to_string(nj));
      std::vector<Eigen::VectorXd> kernels;
      for (const json& k : jm.at("kernels")) {
        kernels.push_back(vecFrom(k));
        if (kernels.back().size() != grasp.size())
          throw InputError(where + "configuration_model.kernels[" + std::to_string(kernels.size() - 1) + "] has " +
                           std::to_string(kernels.back().size()) + " joints, the hand " + std::to_string(nj));
      }
      auto weights = jm.at("weights").get<std::vector<double>>();
      if (weights.size() != kernels.size())
        throw InputError(where + "configuration_model has " + std::to_string(kernels.size()) + " kernels but " +
                         std::to_string(weights.size()) + " weights");
      const double sigma = jm.at("sigma");
      if (!(sigma > 0)) throw InputError(where + "configuration_model.sigma must be > 0");
      t.configuration = ConfigurationModel(std::move(kernels), std::move(weights), sigma, grasp, true);
      for (const json& w : jt.at("path")) {
        t.path.push_back(Waypoint{poseFrom(w.at("wrist")), vecFrom(w.at("joints"))});
        if (static_cast<std::size_t>(t.path.back().joints.size()) != nj)
          throw InputError(where + "a path waypoint has " + std::to_string(t.path.back().joints.size()) +
                           " joints, the hand " + std::to_string(nj));
      }
      if (t.path.empty()) throw InputError(where + "empty approach path");
      m.types.push_back(std::move(t));
    }
  } catch (const json::exception& e) {
    throw InputError(path + ": malformed poegrasp model file: " + e.what());
  } catch (const InputError& e) {
    throw InputError(path + ": malformed poegrasp model file: " + e.what());
  }
  return m;
}

void checkModelHand(const ModelFile& m, const Hand& hand, const std::string& model_path) {
  const HandDescription& d = hand.description();
  std::vector<std::string> joints, links;
  for (const auto& jt : d.joints) joints.push_back(jt.name);
  for (const auto& l : d.links) links.push_back(l.name);
  if (m.hand_name != d.name || m.hand_joints != joints || m.hand_links != links)
    throw InputError(model_path + ": model was learned for hand '" + m.hand_name + "' (" +
                     std::to_string(m.hand_joints.size()) + " joints), not for hand '" + d.name + "' (" +
                     std::to_string(joints.size()) + " joints): learn it again for this hand");
}

}  // namespace poegrasp
