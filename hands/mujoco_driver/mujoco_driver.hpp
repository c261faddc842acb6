// The MuJoCo (2.2.2) hand driver: a HandDriver that runs the execution protocol of
// ../shared/docs/evaluation.md in physics (docs/simulation.md). Private to the plugin and its tests
// (the only header of the project that knows about MuJoCo is none: MuJoCo types stay in the .cpp).
#pragma once
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "poegrasp/driver/hand_driver.hpp"
#include "poegrasp/driver/simulation_object.hpp"
#include "poegrasp/hand/hand.hpp"

namespace poegrasp::mujoco_driver {

struct Options {
  // Contact and solver (evaluation.md "Scene").
  double friction = 0.6;         ///< sliding friction coefficient
  double torsional_friction = 0.005;  ///< m (MuJoCo's default; condim 4 uses it)
  double timestep = 0.002;       ///< s
  int noslip_iterations = 10;    ///< > 0: without noslip held objects creep-slip (evaluation.md)
  int condim = 4;                ///< 3, 4 or 6
  std::string cone = "elliptic";  ///< "elliptic" or "pyramidal"
  int solver_iterations = 50;
  bool multiccd = true;          ///< several contact points per convex pair (MuJoCo's multiccd flag)
  /// Hand-object (and table) contact stiffness: MuJoCo's solref (time constant, damping ratio)
  /// and solimp. MuJoCo's defaults (0.02 s; 0.9, 0.95, 0.001 m) let a 10 N squeeze sink the
  /// fingers 5-12 mm into a 0.1 kg object, which then squeezes out like soap when lifted; these
  /// keep it under 1 mm, as rigid objects and padded fingers do (docs/simulation.md).
  double contact_timeconst = 0.005;  ///< s, at least 2 time steps
  /// s: solref time constant of the weld that drives the wrist along the path (at least 2 time
  /// steps). 0.004 holds the palm on the path whatever the object pushes back with.
  double wrist_timeconst = 0.004;
  double contact_dampratio = 1.0;
  std::array<double, 3> contact_solimp{0.95, 0.99, 0.001};
  // Hand actuation.
  double torque_limit = 0;       ///< N m for every actuator; 0: each joint's URDF effort limit (1 N m default)
  double default_torque = 1.0;   ///< N m where the URDF gives no effort limit
  double kp = 20.0;              ///< N m / rad, position gain of the actuators
  double joint_damping = 0.2;    ///< N m s / rad
  double armature = 0.001;       ///< kg m^2 added to every finger joint (stabilises light links)
  double hand_density = 1000.0;  ///< kg / m^3 of the hand links (their weight is compensated)
  bool gravity_compensation = true;  ///< cancel the hand links' weight (xfrc_applied = -m g)
  // Object.
  double object_mass = 0;        ///< kg; 0: the object's own mass (0.1 kg unless its manifest says)
  SlabOptions slabs;             ///< decomposition of concave objects without pieces
  // Protocol (evaluation.md "Executing a grasp").
  double settle_time = 0.3;      ///< s the object settles before the hand arrives
  double max_penetration = 0.005;  ///< m at the pre-grasp, else "infeasible"
  double approach_time = 1.0;    ///< s from pre-grasp to grasp
  double squeeze_time = 0.5;     ///< s
  double squeeze_factor = 2.0;   ///< q_target = q_grasp + factor (q_grasp - q_pregrasp), clamped
  double lift_height = 0.20;     ///< m
  double lift_speed = 0.10;      ///< m / s
  double hold_time = 10.0;       ///< s
  double success_height = 0.10;  ///< m: lowest point of the object after the hold
  double lifted_rise = 0.05;     ///< m: a centre-of-mass rise beyond this means the object was lifted
  double drop_time = 0.5;        ///< s without any hand contact during the hold ends it early
  // Disturbance test.
  bool disturbance = true;
  double disturbance_time = 2.0;             ///< s per direction
  double disturbance_max_displacement = 0.05;  ///< m
  double disturbance_max_rotation = 15.0 * M_PI / 180.0;  ///< rad
  void validate() const;  ///< InputError naming the bad field
};

class Driver final : public HandDriver {
 public:
  /// The model of the hand is generated from hand->description() (links, convex pieces, joints,
  /// limits, mimic couplings). InputError if the hand has no joint or the options are bad.
  Driver(std::shared_ptr<const Hand> hand, Options options);
  ExecutionResult execute(const ExecutionRequest& request) const override;

  /// The MJCF text of the scene with this object (hand, table, object; poses set at run time).
  std::string sceneXml(const ObjectModel& object) const;
  const Options& options() const { return o_; }
  const Hand& hand() const { return *hand_; }

  /// Test hook: compiles the scene, puts the hand at (wrist, q) and returns the world pose of every
  /// hand link (description().links order) as MuJoCo's kinematics computes it.
  std::vector<Pose> mujocoLinkPoses(const ObjectModel& object, const Pose& wrist, const Eigen::VectorXd& q) const;

 private:
  std::shared_ptr<const Hand> hand_;
  Options o_;
  std::vector<bool> slide_;  ///< per joint: prismatic
  std::string hand_assets_, hand_body_, hand_equality_, hand_actuators_;
};

/// The simulation's name of a link's body ("hand_" + link name, so that names never collide).
std::string linkBodyName(const std::string& link);

}  // namespace poegrasp::mujoco_driver
