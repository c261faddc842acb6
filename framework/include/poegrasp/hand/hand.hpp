// The Hand interface: a kinematic model of a multi-fingered hand (Eq. 22: s_{1:N_L} = k^for(h)).
// Joint order for the DLR-HIT II: thumb, index, middle, ring, little; within a finger abduction,
// proximal, medial, distal. A joint vector always has one entry per joint (coupled joints too);
// clampAndCouple() applies the limits and re-imposes every coupling, and is the only place that does.
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "poegrasp/core/component.hpp"
#include "poegrasp/geometry/convex.hpp"
#include "poegrasp/math/pose.hpp"

namespace poegrasp {

struct HandJoint {
  std::string name;
  double lower = 0.0;           ///< rad
  double upper = 0.0;           ///< rad
  double velocity_limit = 0.0;  ///< rad/s, 0 if unknown
  double effort_limit = 0.0;    ///< N m, 0 if unknown
  int mimic_of = -1;            ///< index of the joint this one copies (q = multiplier * q_m + offset), or -1
  double multiplier = 1.0;
  double offset = 0.0;
  int child_link = -1;  ///< index of the link this joint moves
  Vec3 axis = Vec3::UnitZ();  ///< in the child link's frame (a unit vector)
  /// Revolute (false): the child link turns by q about the axis through its own origin.
  /// Prismatic (true): it moves by q along the axis.
  bool prismatic = false;
  Pose origin;                ///< parent link frame -> joint frame at q = 0
  int parent_link = -1;
  bool independent() const { return mimic_of < 0; }
};

struct HandLink {
  std::string name;
  int parent_joint = -1;  ///< -1 for the root link (the wrist / palm frame)
  int parent_link = -1;
  Pose fixed_offset;      ///< parent link -> this link when attached by a fixed joint (parent_joint == -1)
  std::vector<ConvexPolytope> collision;  ///< convex pieces in the link frame; empty: a frame only
  /// True if the link gets a contact model (Eq. 11); always false without geometry. Links with
  /// geometry but contact == false still take part in collision checks.
  bool contact = false;
  bool hasGeometry() const { return !collision.empty(); }
};

/// A named reference frame on a link (fingertip reference points: thumb_tip, index_tip, ...).
struct HandFrame {
  std::string name;
  int link = -1;
  Pose offset;  ///< link frame -> this frame
};

struct HandDescription {
  std::string name;  ///< e.g. "dlr_hit2"
  std::vector<HandJoint> joints;  ///< non-fixed joints, in the hand's joint order
  std::vector<HandLink> links;    ///< links in topological order: a link's parent comes first
  std::vector<HandFrame> frames;
  int numJoints() const { return static_cast<int>(joints.size()); }
  int numLinks() const { return static_cast<int>(links.size()); }
  int linkIndex(const std::string& name) const;   ///< -1 if absent
  int jointIndex(const std::string& name) const;  ///< -1 if absent
  int frameIndex(const std::string& name) const;  ///< -1 if absent
  Eigen::VectorXd lowerLimits() const;
  Eigen::VectorXd upperLimits() const;
};

class Hand : public Component {
 public:
  ComponentKind kind() const override { return ComponentKind::Hand; }
  virtual const HandDescription& description() const = 0;

  /// World pose of every link (description().links order) for a wrist pose and joint vector q
  /// (size numJoints()). q is used as given: call clampAndCouple() first where needed.
  virtual void forwardKinematics(const Pose& wrist, const Eigen::VectorXd& q, std::vector<Pose>& link_poses) const = 0;

  /// Batch form: wrists[n], joints (numJoints x n, one column per candidate), out resized to
  /// n * numLinks (candidate-major). Must equal n calls of forwardKinematics().
  virtual void forwardKinematicsBatch(const std::vector<Pose>& wrists, const Eigen::MatrixXd& joints,
                                      std::vector<Pose>& out) const;

  /// Clamps every independent joint to its limits, then re-imposes every coupling (and clamps the
  /// coupled joints too). Idempotent.
  virtual Eigen::VectorXd clampAndCouple(const Eigen::VectorXd& q) const = 0;

  /// World pose of a named frame (HandFrame) given the link poses (InputError if the index is out
  /// of range or link_poses has the wrong size).
  Pose framePose(const std::vector<Pose>& link_poses, int frame_index) const;
};

}  // namespace poegrasp
