// The HandDriver interface: executes a planned grasp on a (simulated or real) hand and judges it
// (docs/simulation.md; the protocol is ../shared/docs/evaluation.md "Executing a grasp", which
// mirrors the paper's Sec. 5.2: raise the object and hold it for 10 s).
//
// World frame: table top z = 0, z up (the convention of camera/depth_camera.hpp). The object is its
// mesh placed by `object_pose` (x_world = object_pose * x_mesh). Metres, radians, seconds.
#pragma once
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "poegrasp/core/component.hpp"
#include "poegrasp/learning/demonstration.hpp"
#include "poegrasp/math/pose.hpp"
#include "poegrasp/objects/object_model.hpp"

namespace poegrasp {

/// Why an execution ended as it did.
enum class ExecutionOutcome {
  Ok,           ///< lifted and held: lowest point above the success height, still touching the hand
  Infeasible,   ///< the pre-grasp penetrates the object or the table by more than the allowance
  Dropped,      ///< the object rose with the hand but was not held to the end of the hold
  NeverLifted,  ///< the object never rose with the hand
};
/// "ok", "infeasible", "dropped", "never_lifted".
const char* toString(ExecutionOutcome outcome);

struct ExecutionOptions {
  bool disturbance = true;  ///< also run the disturbance test (second verdict)
};

struct ExecutionRequest {
  /// The planned approach: pre-grasp first, the grasp last (a single waypoint: pre-grasp == grasp).
  /// Every joint vector has one entry per hand joint (couplings respected).
  std::vector<Waypoint> approach;
  std::shared_ptr<const ObjectModel> object;
  Pose object_pose;  ///< world pose of the object's mesh frame (e.g. placeOnTable(mesh, yaw).pose())
  ExecutionOptions options;
};

/// The disturbance test: after the squeeze, without table and gravity, a force m*g on the object
/// along +x, -x, +y, -y, +z, -z (world axes), each from the same post-squeeze state for a fixed time.
struct DisturbanceResult {
  static constexpr std::array<const char*, 6> kDirections{"+x", "-x", "+y", "-y", "+z", "-z"};
  bool run = false;                     ///< false: not requested, or the execution was infeasible
  bool success = false;                 ///< every direction within both thresholds
  std::array<double, 6> displacement{};  ///< m: largest displacement of the object in the hand frame
  std::array<double, 6> rotation{};      ///< rad: largest rotation of the object in the hand frame
};

struct ExecutionResult {
  bool success = false;  ///< outcome == Ok
  ExecutionOutcome outcome = ExecutionOutcome::NeverLifted;
  std::string reason;            ///< one line for people, e.g. "lowest point 0.002 m after the hold"
  double start_penetration = 0;  ///< m: deepest penetration of the hand into object or table at the pre-grasp
  double squeeze_penetration = 0;  ///< m: deepest hand-object contact penetration after the squeeze (contact stiffness)
  double hold_displacement = 0;  ///< m: object displacement in the hand frame, end vs start of the hold
  double hold_max_displacement = 0;  ///< m: the largest during the hold
  double hold_rotation = 0;      ///< rad: object rotation in the hand frame, end vs start of the hold
  double final_height = 0;       ///< m: the object's lowest point at the end
  double max_rise = 0;           ///< m: the largest rise of the object's centre of mass above its rest height
  /// m: how far the object's centre of mass moved during the approach (settled to grasp pose) and
  /// during the squeeze: an object knocked away before the fingers close tells a different failure
  /// from one never touched (docs/simulation.md).
  double approach_displacement = 0;
  double squeeze_displacement = 0;
  std::vector<std::string> approach_contacts;  ///< hand links touching the object at the grasp pose (before the squeeze)
  std::vector<std::string> grasp_contacts;  ///< hand links touching the object after the squeeze
  std::vector<std::string> contacts;        ///< hand links touching the object at the end
  Pose final_object_pose;        ///< world pose of the mesh frame at the end
  DisturbanceResult disturbance;
  double simulated_time = 0;     ///< s of simulated time, every phase included
};

class HandDriver : public Component {
 public:
  ComponentKind kind() const override { return ComponentKind::HandDriver; }
  /// Executes and judges one grasp. InputError for a malformed request (no waypoint, wrong joint
  /// count, no object, non-finite pose). Thread-safe: concurrent calls share nothing mutable.
  virtual ExecutionResult execute(const ExecutionRequest& request) const = 0;
};

/// The result as a JSON object (quaternion as w, x, y, z; lengths in m, angles in rad).
std::string executionResultToJson(const ExecutionResult& result, int indent = 2);
/// A few lines for people (lengths in mm, angles in degrees).
std::string executionResultSummary(const ExecutionResult& result);

}  // namespace poegrasp
