// The enclosure expert: how much of the hand the squeeze closes onto the object. Not one of the
// paper's three experts. Its discussion (Sec. 7) leaves the ranking "by stability" to what
// follows grasp generation; in the simulated experiment (docs/results.md, Sessions 6, 16 and 17)
// most grasps fail because the squeeze pushes the 0.1 kg object away instead of closing on it,
// and the grasps that lift are those whose links close onto the surface. This expert estimates
// that from what the planner has: the cloud and the hand's kinematics.
//
// For a candidate it runs a kinematic squeeze on the seen surface. The joints move from the
// grasp configuration towards the squeeze target of evaluation.md, q_grasp + factor (q_grasp -
// q_pre), in `sweep_steps` equal steps; q_pre is the transferred approach's start, so the type
// fixes q_grasp - q_pre. A link touches where one of its test points (its convex pieces'
// vertices and face centroids) is within `contact_distance` of the seen surface at the grasp
// pose, or crosses the surface during the sweep: behind the tangent plane of the cloud point
// nearest it, within `search_radius`. With T the links the demonstration touched (those with a
// contact model, Sec. 3.3), the cost is
//   c = 1 - |links of T that touch| / |T|,  in [0, 1],
// and the log value -weight c. A pinch is asked to close its few links, a power grasp its whole
// hand. The object stays where it is (the simulator's squeeze moves it), friction and forces are
// left out, and a link that closes through a part the cameras did not see touches nothing.
#pragma once
#include <string>
#include <vector>

#include "poegrasp/expert/expert.hpp"

namespace poegrasp::experts {

struct EnclosureExpertOptions {
  double weight = 60.0;             ///< log value = -weight c, [0, 1e4]
  /// selection: with the collision term W at selection steps and in the final ranking (cheap:
  /// a few hundred thousand evaluations a plan); annealing: a factor of Eq. 23 at every step,
  /// in the configuration term so that Eq. 26's rescaling of the contact term leaves it alone.
  enum class Stage { Selection, Annealing };
  Stage stage = Stage::Selection;
  double squeeze_factor = 2.0;      ///< evaluation.md's squeeze: q_grasp + factor (q_grasp - q_pre), [0, 10]
  int sweep_steps = 8;              ///< steps of the kinematic squeeze, [1, 100]
  double contact_distance = 0.003;  ///< m: a link this near the seen surface at the grasp touches, [0, 0.05]
  double cell = 0.0025;             ///< m: the nearest-point grid's cell, [1e-4, 0.05]
  double search_radius = 0.01;      ///< m: surface farther than this from a test point is not seen, (0, 0.05]
  /// Links of which at least one must touch (by name, for example the thumb's: a power grasp
  /// without the thumb on the object hangs on the fingers); where none does, the log value loses
  /// required_weight more. Empty: no such term.
  std::vector<std::string> required_links;
  double required_weight = 0.0;     ///< [0, 1e4]
  void validate() const;
};

class EnclosureExpert : public Expert {
 public:
  explicit EnclosureExpert(EnclosureExpertOptions options = {});
  ExpertTerm term() const override {
    return options_.stage == EnclosureExpertOptions::Stage::Annealing ? ExpertTerm::Configuration : ExpertTerm::Collision;
  }
  std::shared_ptr<const PreparedExpert> prepare(const PlanningScene& scene) const override;
  const EnclosureExpertOptions& options() const { return options_; }

 private:
  EnclosureExpertOptions options_;
};

/// What the kinematic squeeze of one candidate touched.
struct EnclosureDetail {
  double cost = 1.0;
  std::vector<int> touching;  ///< every link that touches (T's and the others), in link order
  int wanted = 0;             ///< |T|
  int wanted_touching = 0;    ///< |links of T that touch|
  bool required_touching = true;  ///< one of required_links touches (true where there are none)
};
/// The detail behind one candidate's value; `prepared` must come from EnclosureExpert::prepare
/// (InputError otherwise).
EnclosureDetail enclosureDetail(const PreparedExpert& prepared, const Grasp& g, const Pose* link_poses);

/// For tests: of `points`, how many the nearest-point grid answers differently from a scan of the
/// whole cloud (CellNearest::atReference), and in `found` how many have a nearest point at all.
std::size_t enclosureLookupMismatches(const PreparedExpert& prepared, const std::vector<Vec3>& points, std::size_t* found);

}  // namespace poegrasp::experts
