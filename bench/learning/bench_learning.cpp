// Learning benchmark (issue 4): the five shipped demonstrations learned together, median of 5.
// Reports the models alone (contact models, Eq. 11-13, and configuration models, Eq. 14-16,
// from prepared training clouds) and the whole `learn` (with 7-view scans and features).
#include <algorithm>
#include <chrono>
#include <cstdio>

#include "poegrasp/hand/urdf_hand.hpp"
#include "poegrasp/learning/learner.hpp"

using namespace poegrasp;
using Clock = std::chrono::steady_clock;

static double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

int main() {
  const auto hand = UrdfHand::fromFile(defaultHandUrdfPath());
  std::vector<Demonstration> demos;
  for (const auto& p : shippedDemonstrationPaths()) demos.push_back(loadDemonstration(p, 20));
  std::vector<TrainingScene> scenes;
  for (const auto& d : demos) scenes.push_back(prepareTraining(d, FeatureOptions{}));
  std::vector<double> models, whole;
  std::size_t contacts = 0;
  for (int run = 0; run < 5; ++run) {
    auto t0 = Clock::now();
    contacts = 0;
    for (std::size_t i = 0; i < demos.size(); ++i) contacts += learnGraspType(*hand, demos[i], scenes[i].features, LearningOptions{}).contacts.size();
    models.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
    t0 = Clock::now();
    learnModel(*hand, demos, LearningOptions{}, FeatureOptions{});
    whole.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
  }
  std::printf("five shipped demonstrations, %zu contact models, median of 5 runs\n", contacts);
  std::printf("models only (contact + configuration) %8.3f s\n", median(models));
  std::printf("whole learn (7-view scans, features)  %8.3f s\n", median(whole));
  return 0;
}
