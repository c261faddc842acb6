// The Expert interface: one factor of the product of experts (Eq. 23-25). A configured Expert
// is immutable; prepare() binds it to one planning scene (building any index it needs) and the
// prepared expert evaluates batches of candidates of one grasp type, returning natural-log values
// (finite wherever a finite penalty is meant, never -inf by underflow).
#pragma once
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
};

class Expert : public Component {
 public:
  ComponentKind kind() const override { return ComponentKind::Expert; }
  virtual ExpertTerm term() const = 0;
  virtual std::shared_ptr<const PreparedExpert> prepare(const PlanningScene& scene) const = 0;
};

}  // namespace poegrasp
