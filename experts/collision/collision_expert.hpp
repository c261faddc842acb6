// The soft collision expert W(h_w, h_c) of Eq. 24-25: a cost rising exponentially with the
// deepest penetration of any hand link through the object's point cloud. A link point is behind
// the surface when it lies on the inner side of the tangent plane of its nearest cloud feature
// (the cloud's normals face outwards, towards the cameras); its depth is that distance.
#pragma once
#include <vector>

#include "poegrasp/expert/expert.hpp"

namespace poegrasp::experts {

struct CollisionExpertOptions {
  double rate = 100.0;          ///< 1/m: log W = -weight * (exp(rate * depth) - 1), [0, 1000]
  double search_radius = 0.02;  ///< m: nearest-feature search radius for the inside test, (0, 0.1]
  int max_points = 15000;       ///< object points used (subsampled evenly above this), [100, 1e7]
  /// Checks along the transferred approach path, as the original does (reference-parameters.md:
  /// four points of the path with weights 0.1, 0.2, 0.5, 1 and the links inflated by 0, 0, 5 and
  /// 10 mm): fractions of the path from the grasp (0) to the pre-grasp (1), a weight and an
  /// inflation (m) each. The original's path distances -1, -2, -4, -7 become 1/7, 2/7, 4/7, 1.
  /// log W adds -weight (exp(rate (depth + inflation)) - 1) per point whose inflated links
  /// penetrate. Empty lists: the grasp pose only (Eq. 24-25 as the paper writes them).
  std::vector<double> approach_points{1.0 / 7.0, 2.0 / 7.0, 4.0 / 7.0, 1.0};
  std::vector<double> approach_weights{0.1, 0.2, 0.5, 1.0};
  std::vector<double> approach_inflation{0.0, 0.0, 0.005, 0.01};
  /// Also count the cloud's points inside a link (at every check, inflated alike): such a point is
  /// as deep as its distance to the link's nearest face. The link-point test alone misses an edge
  /// or a corner of the object pressed into a link's face between its test points, which in
  /// physics pushes the object away during the approach (docs/results.md).
  bool points_in_links = false;
  /// How a check's penetration becomes a cost. Deepest (the paper's words for Eq. 24-25): one
  /// depth per check, the deepest of the link test points (and, with points_in_links, of the
  /// cloud points inside links), cost e^{rate d} - 1. PointSum (the original implementation's
  /// behaviour, reference-parameters.md: "-w sum(exp(100 depth) - 1)"): the sum over every cloud
  /// point inside a link (links inflated as at the check) of e^{rate d_p} - 1, d_p its depth
  /// inside that link (the deepest over the link's pieces); the table below a path check adds its
  /// own e^{rate d} - 1. Many shallow points then cost as much as one deep one: a link resting
  /// 5 mm inside a seen surface pays for every point it covers, not for 5 mm once. With
  /// PointSum, points_in_links affects only the pre-grasp reachability test (pregrasp_limit),
  /// which stays a deepest-penetration test.
  enum class Penetration { Deepest, PointSum };
  Penetration penetration = Penetration::Deepest;
  /// Reachability of the pre-grasp (m; 0 = off): a grasp whose pre-grasp (the start of its
  /// transferred approach) puts a link deeper than this into the cloud or the table cannot be
  /// reached, and log W loses kUnreachablePenalty, which ranks it below every reachable grasp
  /// while the value stays finite. The paper prunes unreachable grasps after optimisation and
  /// plans a collision-free approach to the pre-grasp (Sec. 4.2), impossible from a pre-grasp
  /// inside the object; the simulator calls such a start infeasible beyond 5 mm (evaluation.md).
  /// Checked with every link test point (vertices, edge midpoints, face centroids), no inflation.
  double pregrasp_limit = 0.0;
  static constexpr double kUnreachablePenalty = 1000.0;
  void validate() const;
};

class CollisionExpert : public Expert {
 public:
  explicit CollisionExpert(CollisionExpertOptions options = {});
  ExpertTerm term() const override { return ExpertTerm::Collision; }
  std::shared_ptr<const PreparedExpert> prepare(const PlanningScene& scene) const override;
  const CollisionExpertOptions& options() const { return options_; }

 private:
  CollisionExpertOptions options_;
};

/// The deepest penetration (m, >= 0) of the given link poses through the features; the brute
/// force reference loops over every feature.
double deepestPenetration(const HandDescription& hand, const Pose* link_poses, const FeatureCloud& features,
                          double search_radius);

}  // namespace poegrasp::experts
