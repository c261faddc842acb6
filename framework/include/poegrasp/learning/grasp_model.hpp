// The learned models of every grasp type (one demonstration each) in one versioned model file,
// with the parameters used and the hand it was learned for.
#pragma once
#include <string>
#include <vector>

#include "poegrasp/learning/configuration_model.hpp"
#include "poegrasp/learning/contact_model.hpp"
#include "poegrasp/learning/demonstration.hpp"

namespace poegrasp {

struct GraspTypeModel {
  std::string name;
  std::vector<ContactModel> contacts;  ///< one per link with a model (N_M of Sec. 3.3)
  ConfigurationModel configuration;
  std::vector<Waypoint> path;          ///< the demonstrated approach, for executing transfers
  /// Wrist of the grasp relative to the demonstrated pre-grasp: transfers copy it (Sec. 4.2).
  int numContacts() const { return static_cast<int>(contacts.size()); }
};

struct LearningOptions {
  ContactModelOptions contact;
  ConfigurationModelOptions configuration;
};

struct ModelFile {
  static constexpr int kVersion = 1;
  std::string hand_name;
  std::vector<std::string> hand_joints;  ///< names, to check a model against a hand
  std::vector<std::string> hand_links;
  LearningOptions options;
  std::vector<GraspTypeModel> types;
};

/// Learns one grasp type from a demonstration and the training object's features.
GraspTypeModel learnGraspType(const Hand& hand, const Demonstration& demo, const FeatureCloud& training_features,
                              const LearningOptions& options);

void saveModel(const std::string& path, const ModelFile& model);
/// Loads and checks the format and version; a truncated or foreign file is an InputError.
ModelFile loadModel(const std::string& path);
/// InputError if the model was learned for another hand (name, joints or links differ).
void checkModelHand(const ModelFile& model, const Hand& hand, const std::string& model_path);

}  // namespace poegrasp
