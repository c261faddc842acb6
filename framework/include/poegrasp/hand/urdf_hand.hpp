// A Hand built from a URDF file (any tree of revolute, prismatic and fixed joints): the DLR-HIT II
// of the paper (hands/dlr_hit2/dlr_hit2.urdf) and any other hand given only its URDF.
//
// Model (docs/hands.md):
// - the URDF root link is the wrist frame: forwardKinematics(wrist, q) puts it at `wrist`;
// - joints: every non-fixed joint, in UrdfHandOptions::joint_order or else in depth-first order
//   (children visited in the order their <joint> elements appear in the file);
// - links: depth-first order (a parent before its children); a leaf link attached by a fixed joint
//   and without collision geometry is not a link but a HandFrame on its parent (fingertips);
// - couplings: <mimic joint= multiplier= offset=> (q = multiplier * q_m + offset); a mimic of a
//   mimic joint is refused;
// - geometry: every <collision> element is one convex piece in the link frame: a convex mesh
//   (OBJ or STL, path relative to the URDF file, scale applied), or a <box>, or a <cylinder> /
//   <sphere> approximated by an inscribed polytope with primitive_segments sides.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "poegrasp/hand/hand.hpp"

namespace poegrasp {

struct UrdfHandOptions {
  /// Names of every non-fixed joint in the order of the joint vector; empty: depth-first URDF order.
  std::vector<std::string> joint_order;
  /// Links that get contact models (HandLink::contact); empty: every link with collision geometry.
  std::vector<std::string> contact_links;
  /// Sides of the polygons approximating <cylinder> and <sphere>; in [6, 256].
  int primitive_segments = 24;
  /// Hand name; empty: the URDF's robot name.
  std::string name;
  /// InputError naming the bad field.
  void validate() const;
};

class UrdfHand final : public Hand {
 public:
  /// Loads a URDF file. InputError (message names the file and the element) for a missing file, an
  /// XML or URDF parse error, an unsupported joint type, an unknown or chained mimic joint, a bad
  /// joint_order, a mesh that is missing, non-convex or degenerate.
  static std::shared_ptr<UrdfHand> fromFile(const std::string& urdf_path, const UrdfHandOptions& options = {});
  /// Same from XML text; mesh paths are relative to base_dir; source names the text in messages.
  static std::shared_ptr<UrdfHand> fromString(const std::string& urdf_xml, const std::string& base_dir,
                                              const UrdfHandOptions& options = {},
                                              const std::string& source = "<urdf string>");

  const HandDescription& description() const override { return desc_; }
  void forwardKinematics(const Pose& wrist, const Eigen::VectorXd& q, std::vector<Pose>& link_poses) const override;
  void forwardKinematicsBatch(const std::vector<Pose>& wrists, const Eigen::MatrixXd& joints,
                              std::vector<Pose>& out) const override;
  Eigen::VectorXd clampAndCouple(const Eigen::VectorXd& q) const override;

  /// The URDF file this hand was loaded from ("" if from a string).
  const std::string& sourcePath() const { return source_path_; }

  /// One forward-kinematics step per link, flat, in link order (public for tests and benchmarks).
  struct Step {
    int parent = -1;  ///< parent link index, -1 for the root
    int joint = -1;   ///< index into q, -1 for a fixed attachment
    int type = 0;     ///< 0 fixed/root, 1 revolute, 2 prismatic
    Vec3 origin_p = Vec3::Zero();
    Quat origin_q = Quat::Identity();
    Vec3 axis = Vec3::UnitZ();
    /// origin_q * (0, axis): a revolute joint's rotation is origin_q * (cos q/2, sin q/2 axis)
    /// = cos(q/2) origin_q + sin(q/2) spin, two scalings instead of a quaternion product.
    Quat spin = Quat(0, 0, 0, 0);
  };
  const std::vector<Step>& steps() const { return steps_; }

 private:
  UrdfHand() = default;
  void forwardOne(const Pose& wrist, const double* q, Pose* out) const;

  HandDescription desc_;
  std::vector<Step> steps_;
  Eigen::VectorXd lower_, upper_;
  std::string source_path_;
};

/// hands/dlr_hit2/dlr_hit2.urdf of the source tree (POEGRASP_SOURCE_DIR).
std::string defaultHandUrdfPath();

/// Loads a hand from a URDF file, or from a hand.yaml config graph file whose `hand` component has
/// class urdf_hand and params {urdf: path relative to the YAML, joint_order: [names] (optional),
/// contact_links: [names] (optional)}. InputError naming the file and key for anything else.
std::shared_ptr<UrdfHand> loadUrdfHand(const std::string& urdf_or_yaml_path);

}  // namespace poegrasp
