// The Expert interface: one factor of the product of experts (Eq. 23-25). A configured Expert
// is immutable; prepare() binds it to one planning scene (building any index it needs) and the
// prepared expert evaluates batches of candidates of one grasp type, returning natural-log values
// (finite wherever a finite penalty is meant, never -inf by underflow).
#pragma once
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "poegrasp/core/component.hpp"
#include "poegrasp/inference/grasp.hpp"
#include "poegrasp/inference/scene.hpp"

namespace poegrasp {

/// Which term of Grasp an expert fills, and when it is used: contact and configuration make
/// Eq. 23 (the annealing objective); collision is used only at selection steps (Sec. 4.2).
enum class ExpertTerm { Contact, Configuration, Collision };

/// What an expert may remember about each candidate slot of an optimiser between evaluations
/// (a slot: the place of a candidate in the optimiser's array, which its proposals reuse), to
/// evaluate the next pose of that slot faster: the contact expert keeps each link's nearby
/// kernels (QueryDensity::Neighbourhood). Made by PreparedExpert::makeCache, owned by the
/// caller, and destroyed before the prepared expert. A cache may change the cost, never a value:
/// an evaluation with a cache returns what it returns without one, bit for bit. Different slots
/// may be evaluated concurrently; one slot by one thread at a time.
class ExpertCache {
 public:
  virtual ~ExpertCache() = default;
};

/// A batch of candidates of one grasp type with their link poses (candidate-major, numLinks each).
struct ExpertBatch {
  int type = 0;
  const Grasp* grasps = nullptr;
  std::size_t size = 0;
  const Pose* link_poses = nullptr;
  /// Optional: a cache from this expert's makeCache; candidate k of the batch is slot first_slot + k.
  ExpertCache* cache = nullptr;
  std::size_t first_slot = 0;
};

/// The gradient of a log value with respect to one link's pose (PreparedExpert::addGradient).
struct LinkGradient {
  Vec3 position = Vec3::Zero();  ///< d/dp, 1/m
  Vec3 rotation = Vec3::Zero();  ///< d/dw of R' = exp([w]x) R (world frame), 1/rad
};

class PreparedExpert {
 public:
  virtual ~PreparedExpert() = default;
  /// log value of each candidate in out[0 .. batch.size).
  virtual void evaluate(const ExpertBatch& batch, double* out) const = 0;
  /// The brute-force reference (same values within a stated tolerance); default: evaluate().
  virtual void evaluateReference(const ExpertBatch& batch, double* out) const { evaluate(batch, out); }

  // Bounded evaluation, for tests that only need to know whether a value clears a threshold
  // (Alg. 2's acceptance step rejects most proposals: docs/performance.md, "Update 5").
  /// An upper bound of every value evaluate() returns for candidates of grasp type `type`
  /// (+inf: none known). Must hold in floating point, rounding included.
  virtual double upperBound(int /*type*/) const { return std::numeric_limits<double>::infinity(); }
  /// True if evaluateAbove() can stop early; the objective evaluates such experts after the others,
  /// so that their floors are as high as the exact terms allow.
  virtual bool prunes() const { return false; }
  /// Like evaluate(), except where a candidate's value is below floors[k]: then out[k] may be any
  /// value below floors[k] (the expert may stop as soon as it knows). Where the value is >=
  /// floors[k], out[k] must equal what evaluate() returns, bit for bit. Default: evaluate().
  virtual void evaluateAbove(const ExpertBatch& batch, const double* /*floors*/, double* out) const { evaluate(batch, out); }
  /// A cache for `slots` candidate slots (ExpertCache), or none (the default: nothing to keep).
  virtual std::unique_ptr<ExpertCache> makeCache(std::size_t /*slots*/) const { return nullptr; }

  // Gradients, for gradient-based local refinement (optional; docs/optimisers.md).
  /// True if addGradient() is implemented. An expert that is not differentiable (or whose value
  /// is an approximation the gradient would not match) keeps the default, false, and gradient
  /// optimisers refuse a graph that uses it in Eq. 23.
  virtual bool differentiable() const { return false; }
  /// Adds the gradient of the log value of candidate 0 of `batch` (batch.size == 1; its cache,
  /// if any, is the one its value was just computed with, at the same pose) to:
  ///  - link_grad[l] (numLinks entries): the derivative with respect to a world-frame
  ///    perturbation of link l's pose, p' = p + dp, R' = exp([dw]x) R, as (d/dp, d/dw);
  ///  - joint_grad[j] (numJoints entries): the derivative with respect to joint j where the
  ///    value depends on the joints directly (the configuration model), coupled joints apart.
  /// The gradient is that of the value evaluate() returns (the same kernels, cut-offs and
  /// floors), exact up to rounding; where the value is flat (a floor) it is zero.
  virtual void addGradient(const ExpertBatch& /*batch*/, LinkGradient* /*link_grad*/, double* /*joint_grad*/) const {}
};

class Expert : public Component {
 public:
  ComponentKind kind() const override { return ComponentKind::Expert; }
  virtual ExpertTerm term() const = 0;
  virtual std::shared_ptr<const PreparedExpert> prepare(const PlanningScene& scene) const = 0;
};

}  // namespace poegrasp
