// The objective of grasp optimisation: forward kinematics (Eq. 22), the product of the
// likelihood experts (Eq. 23), the collision expert at selection steps (Eq. 24-25) and the
// cross-type normalisation (Eq. 26). Shared, read-only, by every optimiser.
#pragma once
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "poegrasp/expert/expert.hpp"
#include "poegrasp/inference/grasp.hpp"
#include "poegrasp/inference/scene.hpp"

namespace poegrasp {

struct ObjectiveOptions {
  /// Cross-type normalisation: Eq. 26 raises L_Q to N_max / N_g ("paper"); the original adds
  /// (N_max - n) p log(mean active contact likelihood) ("additive").
  enum class Normalisation { Paper, Additive } normalisation = Normalisation::Paper;
  double additive_p = 1.4;  ///< p of the additive penalty, [0, 10]
  double table_margin = 0.002;  ///< m: a link vertex below table_height - margin collides with the table
  int threads = 1;          ///< worker threads for batch evaluation, [1, 256]
  void validate() const;
};

class Objective {
 public:
  Objective(const PlanningScene& scene, std::vector<std::shared_ptr<const Expert>> experts, ObjectiveOptions options);

  const PlanningScene& scene() const { return scene_; }
  const ObjectiveOptions& options() const { return options_; }

  /// Fills log_contact, log_configuration and log_likelihood (Eq. 23) and table_collision of
  /// every grasp.
  void evaluateLikelihood(std::vector<Grasp>& grasps) const;
  /// evaluateLikelihood for a test against thresholds (Alg. 2's acceptance step). A grasp whose
  /// Eq. 23 value is >= floors[k] and, where table_rejects[k] != 0, that clears the table gets
  /// exactly the values evaluateLikelihood gives, bit for bit; any other grasp gets log_likelihood
  /// = -inf (its other terms unspecified), often at a fraction of the cost: the experts that
  /// prune (PreparedExpert::prunes) stop once a grasp is known to fall short. Both vectors have
  /// one entry per grasp; a floor of -inf asks for the exact value.
  void evaluateLikelihoodAbove(std::vector<Grasp>& grasps, const std::vector<double>& floors,
                               const std::vector<char>& table_rejects) const;
  /// Every expert's ExpertCache for `slots` candidate slots (grasp k of an evaluation is slot k).
  class Cache {
   public:
    std::size_t slots() const { return slots_; }
   private:
    friend class Objective;
    const Objective* owner_ = nullptr;
    std::size_t slots_ = 0;
    std::vector<std::unique_ptr<ExpertCache>> experts_;  // per expert; null where it keeps none
  };
  /// A cache for an optimiser that evaluates the same slots again and again (an annealing run's
  /// candidates and their proposals). It must not outlive this objective.
  std::unique_ptr<Cache> makeCache(std::size_t slots) const;
  /// evaluateLikelihoodAbove with the experts' caches: the same values, bit for bit, usually
  /// faster. grasps.size() <= cache.slots(); grasp k uses slot k.
  void evaluateLikelihoodAbove(std::vector<Grasp>& grasps, const std::vector<double>& floors,
                               const std::vector<char>& table_rejects, Cache& cache) const;
  /// True if every expert of Eq. 23 (the contact and configuration terms) gives a gradient
  /// (PreparedExpert::differentiable); the names of those that do not go to `missing`, if given.
  bool differentiable(std::vector<std::string>* missing = nullptr) const;
  /// InputError unless differentiable(): "<what> needs the gradient of every expert of Eq. 23,
  /// and these give none: <names> (<instead>)".
  void requireGradient(const std::string& what, const std::string& instead) const;
  /// Eq. 23 of g, as evaluateLikelihood gives it (through slot 0 of `cache`, if given: the same
  /// value, faster), filled into g, and its gradient into grad (resized to 6 + numJoints):
  /// grad[0..3) = d/dp of the wrist position (1/m), grad[3..6) = d/dw for the wrist rotation
  /// R' = exp([w]x) R (world frame, 1/rad), grad[6 + j] = d/dq_j for every joint j, each joint
  /// on its own (a caller that moves a joint with its mimics adds their entries, times the
  /// multipliers). Chain rule through forward kinematics (Eq. 22): each expert gives its
  /// gradient per link pose (PreparedExpert::addGradient). InputError if an expert of Eq. 23
  /// is not differentiable.
  double likelihoodGradient(Grasp& g, Cache* cache, std::vector<double>& grad) const;
  /// Also fills log_collision, table_collision and log_normalised (Eq. 26, with W of Eq. 24-25).
  void evaluateSelection(std::vector<Grasp>& grasps) const;
  /// Same as evaluateSelection but with every expert's brute-force reference.
  void evaluateSelectionReference(std::vector<Grasp>& grasps) const;

  /// A selection step of Alg. 2 (Eq. 24-26): keeps the `keep` best grasps by log_normalised
  /// (ties to the lower id), ranked. The grasps' Eq. 23 terms must be current (from
  /// evaluateLikelihood or evaluateSelection of these very poses); only the collision term is
  /// computed, and only where it can matter: log W <= 0, so a grasp whose normalised value
  /// without W is below the keep-th best value found so far cannot be kept. The result is
  /// identical to evaluateSelection, sort and truncation (test_fast_paths); the skipped grasps
  /// are dropped. Returns how many grasps had their collision term computed. Throws
  /// InternalError if a collision expert returns a positive log value (the bound's premise).
  std::size_t selectTop(std::vector<Grasp>& grasps, std::size_t keep) const;

  /// log ||L^g|| from the terms already in g (Eq. 26 or the additive option).
  double normalised(const Grasp& g) const;
  /// True if any link vertex is below the table (link_poses: numLinks poses of one candidate).
  bool collidesWithTable(const Pose* link_poses) const;
  /// The same test over every vertex of every link, without the bounding spheres (the fast
  /// path's reference in test_fast_paths).
  bool collidesWithTableReference(const Pose* link_poses) const;

  /// Runs f(begin, end) over [0, n) on the configured number of threads, in fixed blocks so the
  /// split does not depend on timing (results never depend on the thread count).
  void parallelFor(std::size_t n, const std::function<void(std::size_t, std::size_t)>& f) const;

 private:
  enum class Mode { Likelihood, Selection, SelectionReference, CollisionOnly };
  void evaluate(std::vector<Grasp>& grasps, Mode mode) const;
  void evaluateRange(std::vector<Grasp>& grasps, std::size_t begin, std::size_t end, Mode mode,
                     const double* floors = nullptr, const char* table_rejects = nullptr, Cache* cache = nullptr) const;
  /// Both evaluateLikelihoodAbove: the arguments checked, then evaluateRange (cache may be null).
  void likelihoodAbove(std::vector<Grasp>& grasps, const std::vector<double>& floors,
                       const std::vector<char>& table_rejects, Cache* cache) const;
  /// Any link vertex below the table? With use_spheres, a link whose sphere is above it is skipped.
  bool tableTest(const Pose* link_poses, bool use_spheres) const;
  /// log ||L^g|| of g with log_collision taken as `collision`.
  double normalisedWith(const Grasp& g, double collision) const;
  const PlanningScene& scene_;
  /// Per link: the centre (link frame) and radius of a sphere holding its collision vertices
  /// (radius < 0: no geometry), so that collidesWithTable visits a link's vertices only when
  /// the sphere reaches below the table: most links of most candidates are far above it.
  struct LinkSphere {
    Vec3 centre = Vec3::Zero();
    double radius = -1.0;
  };
  std::vector<LinkSphere> spheres_;
  std::vector<std::shared_ptr<const PreparedExpert>> prepared_;
  std::vector<std::string> names_;  // the experts' component names, for messages
  /// joint_links_[j]: the links joint j moves (its child link and every link below it).
  std::vector<std::vector<int>> joint_links_;
  std::vector<ExpertTerm> terms_;
  /// The experts' evaluation order: those that do not prune first, so that the floors passed to
  /// those that do are as high as the exact terms make them (the same order in every mode).
  std::vector<std::size_t> order_;
  /// upper_[e][type]: PreparedExpert::upperBound of expert e for each grasp type.
  std::vector<std::vector<double>> upper_;
  ObjectiveOptions options_;
};

}  // namespace poegrasp
