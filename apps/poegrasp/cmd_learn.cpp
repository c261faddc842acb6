// poegrasp learn / model info: learning from demonstrations (Sec. 3) into one model file.
#include <nlohmann/json.hpp>

#include <iostream>

#include "command.hpp"
#include "poegrasp/core/error.hpp"
#include "poegrasp/core/log.hpp"
#include "poegrasp/hand/urdf_hand.hpp"
#include "poegrasp/learning/learner.hpp"

namespace poegrasp::app {
namespace {

void setupLearn(CLI::App& root) {
  auto* c = root.add_subcommand("learn", "Learn contact and configuration models from demonstrations (Sec. 3)");
  auto demos = std::make_shared<std::vector<std::string>>();
  auto out = std::make_shared<std::string>();
  auto hand = std::make_shared<std::string>();
  auto shipped = std::make_shared<bool>(false);
  auto options = std::make_shared<LearningOptions>();
  c->add_option("--demo", *demos, "Demonstration file (YAML or JSON); repeat for several grasp types");
  c->add_flag("--shipped", *shipped, "Learn the five demonstrations shipped with the project");
  c->add_option("--hand", *hand, "Hand URDF or hand.yaml (default: the DLR-HIT II)");
  c->add_option("--out", *out, "Model file to write (JSON)")->required();
  // Eq. 11's two numbers, for sweeps (reference-parameters.md: "treat lambda as a parameter").
  c->add_option("--contact-cutoff", options->contact.cutoff, "delta of Eq. 11 (m): features this close to a link make its contact model")
      ->capture_default_str();
  c->add_option("--contact-lambda", options->contact.lambda, "lambda of Eq. 11 (1/m^2): feature weight exp(-lambda d^2)")
      ->capture_default_str();
  c->callback([=] {
    std::vector<std::string> paths = *demos;
    if (*shipped) {
      const auto s = shippedDemonstrationPaths();
      paths.insert(paths.end(), s.begin(), s.end());
    }
    if (paths.empty()) throw InputError("learn: give at least one --demo FILE (or --shipped)");
    options->contact.validate();
    const auto h = loadUrdfHand(hand->empty() ? defaultHandUrdfPath() : *hand);
    std::vector<Demonstration> list;
    for (const auto& p : paths) list.push_back(loadDemonstration(p, h->description().numJoints()));
    const ModelFile model = learnModel(*h, list, *options, FeatureOptions{});
    saveModel(*out, model);
    log::info("wrote " + *out + " (" + std::to_string(model.types.size()) + " grasp types)");
  });
}
POEGRASP_COMMAND(setupLearn);

void setupModel(CLI::App& root) {
  auto* c = root.add_subcommand("model", "Inspect a model file");
  c->require_subcommand(1);
  auto* info = c->add_subcommand("info", "Grasp types, links with a contact model and their kernel counts");
  auto path = std::make_shared<std::string>();
  auto json_out = std::make_shared<bool>(false);
  info->add_option("model", *path, "Model file")->required();
  info->add_flag("--json", *json_out, "Print JSON");
  info->callback([=] {
    const ModelFile m = loadModel(*path);
    nlohmann::json j;
    j["hand"] = m.hand_name;
    j["version"] = ModelFile::kVersion;
    j["grasp_types"] = nlohmann::json::array();
    for (const auto& t : m.types) {
      nlohmann::json jt;
      jt["name"] = t.name;
      jt["configuration_kernels"] = t.configuration.kernels().size();
      jt["contact_models"] = nlohmann::json::array();
      for (const auto& cm : t.contacts)
        jt["contact_models"].push_back({{"link", cm.linkName()}, {"kernels", cm.kernels().size()},
                                        {"weight_sum", cm.weightSum()},
                                        {"sigma_r", {cm.bandwidth().sigma_r[0], cm.bandwidth().sigma_r[1]}}});
      j["grasp_types"].push_back(jt);
    }
    if (*json_out) {
      std::cout << j.dump(2) << "\n";
      return;
    }
    std::cout << "model " << *path << " (version " << ModelFile::kVersion << ", hand " << m.hand_name << ")\n";
    for (const auto& t : m.types) {
      std::cout << "  " << t.name << ": " << t.contacts.size() << " contact models, "
                << t.configuration.kernels().size() << " configuration kernels\n";
      for (const auto& cm : t.contacts) std::cout << "    " << cm.linkName() << ": " << cm.kernels().size() << " kernels\n";
    }
  });
}
POEGRASP_COMMAND(setupModel);

}  // namespace
}  // namespace poegrasp::app
