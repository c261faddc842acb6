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

/// A batch of candidates of one grasp type with their link poses (candidate-major, numLinks each).
struct ExpertBatch {
  int type = 0;
  const Grasp* grasps = nullptr;
  std::size_t size = 0;
  const Pose* link_poses = nullptr;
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
};

class Expert : public Component {
 public:
  ComponentKind kind() const override { return ComponentKind::Expert; }
  virtual ExpertTerm term() const = 0;
  virtual std::shared_ptr<const PreparedExpert> prepare(const PlanningScene& scene) const = 0;
};

}  // namespace poegrasp
