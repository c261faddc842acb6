// Making demonstrations without a robot, standing in for kinesthetic teaching (Sec. 5.1): from a
// pre-grasp wrist pose and preshape chosen by a person, the wrist moves along an approach
// direction until a link touches the object, then the fingers close until each link touches the
// surface (geometric closing against the mesh), and the path is recorded as waypoints.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "poegrasp/hand/hand.hpp"
#include "poegrasp/learning/demonstration.hpp"
#include "poegrasp/mesh/triangle_mesh.hpp"

namespace poegrasp {

struct TeachOptions {
  double approach_distance = 0.0;   ///< m: largest wrist travel along the approach, [0, 1]
  Vec3 approach_direction = Vec3::UnitX();  ///< in the hand frame (default: the palm normal)
  double contact_distance = 0.002;  ///< m: a link this close to the surface touches it, (0, 0.02]
  double position_step = 0.0005;    ///< m per approach step, (0, 0.01]
  double joint_step = 0.005;        ///< rad per closing step, (0, 0.1]
  /// Joints that close (names); empty: every independent joint whose lower limit is 0 (flexion).
  std::vector<std::string> closing_joints;
  int waypoints = 5;                ///< recorded from pre-grasp to grasp (the paper records five), [2, 100]
  double surface_spacing = 0.0015;  ///< m: object surface sample spacing for distances, (0, 0.01]
  bool table = true;                ///< links must also stay above the table plane z = table_height
  double table_height = 0.0;        ///< m
  void validate() const;
};

struct TeachResult {
  Demonstration demo;                  ///< path filled; grasp_type/object fields left to the caller
  std::vector<std::string> touching;   ///< links within contact_distance at the grasp
  double max_penetration = 0.0;        ///< m, deepest link penetration into the mesh at the grasp
  double table_clearance = 0.0;        ///< m, lowest link vertex above the table at the grasp
  double approach_travel = 0.0;        ///< m the wrist moved
};

/// `object` is the object's mesh in the world frame (as placed on the table).
TeachResult teachGrasp(const Hand& hand, const TriangleMesh& object, const Pose& pregrasp_wrist,
                       const Eigen::VectorXd& preshape, const TeachOptions& options);

/// Signed distance of every link to the object (negative: penetration depth), from dense surface
/// samples; +inf for a link without geometry or nowhere near.
class LinkSurfaceDistance {
 public:
  LinkSurfaceDistance(const TriangleMesh& object, double spacing);
  /// Smallest signed distance between link `link` at `pose` and the object surface samples.
  double distance(const HandLink& link, const Pose& pose) const;
  double penetration(const Hand& hand, const std::vector<Pose>& poses) const;  ///< >= 0, max over links

 private:
  std::vector<Vec3> samples_;
  std::vector<Vec3> normals_;
  struct Impl;
  std::shared_ptr<const Impl> impl_;
};

}  // namespace poegrasp
