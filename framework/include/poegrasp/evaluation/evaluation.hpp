// The benchmark of the paper's experiment in simulation (Sec. 5.2, Tables 2-3; the protocol is
// ../shared/docs/evaluation.md, the report format docs/evaluation.md): for every object and seed,
// the object is turned by a seeded yaw, scanned with the condition's rig (1 or 7 views), planned
// with every configuration on that same scan, and the first-choice grasp (and the best grasp of
// the second-best type) is executed in the simulated hand driver. Results are stored per
// (object, seed, configuration) so that an interrupted run resumes where it stopped; the report
// (Markdown and JSON) is regenerated from every stored record.
//
// Seeds: trial (seed s, object index i) draws from Rng(s, i): yaw = uniform [0, 2 pi), then the
// scan seed and the plan seed (two more draws). Every configuration sees the same scan and plan
// seed. Results do not depend on --threads or on the number of execution workers.
#pragma once
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "poegrasp/objects/object_model.hpp"
#include "poegrasp/plugin/host.hpp"

namespace poegrasp::eval {

/// One object of the run: an object directory (mesh.stl [+ collision.obj, object.yaml]) or a bare
/// mesh file (STL, OBJ, PLY; mass 0.1 kg, no supplied decomposition).
struct EvalObject {
  std::string name;    ///< the directory's or file's stem
  std::string source;  ///< absolute path
  bool bare_mesh = false;
};

/// Expands the --objects entries, in the order given: an object directory (holds mesh.stl) is
/// itself; another directory gives its object subdirectories and mesh files, sorted by name; a
/// file is a bare mesh. InputError naming an entry that does not exist or holds no object, or an
/// object given twice. Files are not read here: an unreadable mesh is that object's failure.
std::vector<EvalObject> expandObjects(const std::vector<std::string>& entries);
/// Loads one object (InputError naming the file if unreadable).
ObjectModel loadEvalObject(const EvalObject& object);

/// One named configuration: a planner config graph with overrides, and driver overrides.
struct EvalConfiguration {
  std::string name;         ///< [A-Za-z0-9_.-]+, unique in a run
  std::string description;  ///< one line for the report
  std::string preset;       ///< used when `config` is empty ("one-view", "seven-views")
  std::string config;       ///< a config graph file (replaces the preset)
  std::vector<std::string> plan_overrides;    ///< "name.params.key=value" for the planner graph
  std::vector<std::string> driver_overrides;  ///< "driver.params.key=value"
};

/// The preset of a condition: "one-view" for 1 view, "seven-views" for 7. InputError otherwise.
std::string conditionPreset(int views);

/// The configurations of a run. `user_configs` are (name, graph file) pairs from --config; none:
/// the condition's preset, named after it. `ablations` adds, derived from the condition's preset
/// (evaluation.md): "no-contact" (configuration and collision experts only), "no-optimisation"
/// (the seed grasps ranked by Eq. 26, empty optimiser chain) and "friction-1.0" (the driver's
/// sliding friction 1.0 instead of 0.6). `overrides` (--set) are split by component: those of
/// "driver" go to the driver, the rest to every planner graph. InputError for a bad name, a
/// duplicate name, a missing graph file or a malformed override.
std::vector<EvalConfiguration> makeConfigurations(int views, const std::vector<std::pair<std::string, std::string>>& user_configs,
                                                  bool ablations, const std::vector<std::string>& overrides);
/// "NAME=GRAPH.yaml" -> (NAME, GRAPH.yaml); InputError naming the argument if malformed.
std::pair<std::string, std::string> parseConfigArgument(const std::string& argument);

struct EvalOptions {
  std::vector<std::string> objects;  ///< --objects entries (see expandObjects)
  int views = 1;                     ///< 1 or 7
  int seeds = 1;                     ///< how many seeds: first_seed .. first_seed + seeds - 1, [1, 1000]
  /// The first seed, [1, 1000000]: a run can be split, or extended by seeds 4-6 without repeating
  /// 1-3 (a trial's yaw, scan and plan depend only on its seed and object, never on the others).
  int first_seed = 1;
  std::string model_path;            ///< empty: <out_dir>/model.json, learned from the shipped demonstrations if absent
  std::vector<EvalConfiguration> configurations;  ///< at least one (makeConfigurations)
  std::optional<int> threads;        ///< planner threads (default: the config's)
  int workers = 0;                   ///< concurrent executions; 0: threads or 1
  bool resume = false;               ///< keep the stored records of finished trials
  bool pictures = true;              ///< a picture of every first-choice grasp
  /// Also write every plan as a grasps file, REPORT_DIR/grasps/<configuration>/<index>_<object>_s<seed>.json,
  /// with the object's pose, so any rank can be replayed: poegrasp execute --grasps F --object DIR --rank N.
  bool save_grasps = false;
  std::string out_dir;               ///< the report directory (created)
  std::string command_line;          ///< recorded in the report
  std::string hand_urdf;             ///< the driver's hand; empty: the DLR-HIT II of the source tree
  std::string driver_class = "mujoco_driver";
  void validate() const;             ///< InputError naming the bad option
};

/// One trial: an object, a seed and a configuration.
struct TrialRecord {
  int object_index = 0;
  std::string object, object_source;
  std::uint64_t seed = 0;
  std::string configuration, config_hash;
  double yaw = 0;                 ///< rad
  std::string error_stage;        ///< "", or where it failed: "load", "scan", "plan", "execute"
  std::string error;              ///< the exception's message
  std::size_t cloud_points = 0;
  std::size_t grasps = 0;         ///< planned (after merging near-duplicates)
  double seconds_query = 0, seconds_optimisation = 0, seconds_total = 0;  ///< planning
  double seconds_execution = 0;   ///< wall time of the executions
  // First choice.
  bool executed = false;
  std::string first_type;
  double first_log_normalised = 0;
  bool first_success = false;
  std::string first_outcome, first_reason;  ///< toString(ExecutionOutcome), the driver's line
  double penetration_mm = -1;     ///< the hand into the full mesh at the grasp pose; < 0: not measured
  double hold_displacement_mm = 0, hold_rotation_deg = 0;
  std::vector<std::string> approach_contacts;  ///< links touching the object at the grasp pose (before the squeeze)
  bool approach_recorded = false;  ///< approach_contacts was recorded (records stored before session 15 lack it)
  std::vector<std::string> grasp_contacts;     ///< links touching it after the squeeze
  /// mm the object moved during the approach and during the squeeze (ExecutionResult); < 0: not
  /// recorded (records stored before session 16).
  double approach_displacement_mm = -1, squeeze_displacement_mm = -1;
  bool disturbance_run = false, disturbance_success = false;
  double disturbance_displacement_mm = 0, disturbance_rotation_deg = 0;  ///< the worst direction
  // Best grasp of the second-best type.
  bool second_available = false;
  std::string second_type, second_outcome, second_reason;
  bool second_success = false;
  bool either_success = false;    ///< first or second choice succeeded
  std::string picture;            ///< relative to the report directory; "" if none

  /// One line: the error, "no grasp planned", or "outcome: driver's reason"; "" for a success.
  std::string failureReason() const;
};

std::string recordToJson(const TrialRecord& record);  ///< one line
/// InputError naming `source` if the line is not a record.
TrialRecord recordFromJson(const std::string& line, const std::string& source);

/// Aggregates of one configuration's records.
struct TimeStats {
  double median = 0, max = 0;
};
struct ConfigSummary {
  std::string configuration;
  int trials = 0;
  int first_success = 0, either_success = 0, disturbance_success = 0;
  int errors = 0, no_grasp = 0;
  int penetration_count = 0;
  double penetration_mean_mm = 0, penetration_p95_mm = 0;  ///< nearest-rank 95th percentile
  std::map<std::string, int> first_types;                  ///< Table 3 analogue
  std::map<std::string, int> first_type_successes;
  std::map<std::string, int> outcomes;                     ///< "ok", "dropped", ..., "error", "no_grasp"
  /// First choices never lifted, by the hand's contacts on the object and how far it moved.
  /// With nothing touching after the squeeze: knocked away during the approach (the object moved
  /// more than kKnockedAwayMm before the grasp pose), knocked away by the squeeze (it moved more
  /// than that while the fingers closed), or missed (it moved less: never touched). Records
  /// stored before the displacements were recorded (session 16) split these by the grasp pose's
  /// contacts instead: none (never_lifted_untouched_at_grasp) or some (never_lifted_pushed, out
  /// of reach after the squeeze); records stored before those were recorded (session 15) are
  /// counted apart (never_lifted_no_contact_unsplit).
  /// With links touching after the squeeze: without the thumb (nothing opposed the fingers), or
  /// with it (a grip that did not hold).
  int never_lifted_missed = 0, never_lifted_pushed = 0, never_lifted_no_thumb = 0, never_lifted_with_thumb = 0;
  int never_lifted_knocked_approach = 0, never_lifted_knocked_squeeze = 0;
  int never_lifted_untouched_at_grasp = 0, never_lifted_no_contact_unsplit = 0;
  /// mm: above the 2 ms lag of the recorded positions and the settling's sub-millimetre creep,
  /// below every object's size; a finger that strikes the 0.1 kg object moves it centimetres.
  static constexpr double kKnockedAwayMm = 5.0;
  TimeStats query, optimisation, total;                    ///< s, over planned trials
};
ConfigSummary summarise(const std::vector<TrialRecord>& records, const std::string& configuration);

struct EvalResult {
  std::vector<TrialRecord> records;  ///< every stored record of the run's trials, sorted
  std::vector<ConfigSummary> summaries;  ///< in configuration order
  std::size_t trials_total = 0;      ///< objects x seeds x configurations
  std::size_t trials_run = 0;        ///< run by this invocation (the rest came from --resume)
  bool interrupted = false;          ///< stopped by Ctrl-C; the report covers the finished trials
  double wall_seconds = 0;
  std::string report_md, report_json;  ///< the written paths
};

/// Runs the benchmark and writes <out_dir>/{report.md, report.json, results.jsonl, configs/,
/// pictures/, model.json when learned}. Progress on stderr, one line per trial. An exception in
/// one trial is that trial's failure; InputError for bad options or an unusable configuration
/// (before any trial runs). After Ctrl-C (interrupt::requested) it stops after the current
/// object, writes the report of the finished trials and returns with `interrupted` set.
EvalResult runEvaluation(const EvalOptions& options, const PluginHost& host);

}  // namespace poegrasp::eval
