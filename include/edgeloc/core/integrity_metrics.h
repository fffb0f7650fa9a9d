// Localization integrity metrics (issue 12): how often and how long a run was confidently wrong.
// Input is what `localize_bag` records in its result bag, converted to plain structs: the
// per-cycle state and message (/edgeloc/diagnostics), the published poses with their covariance
// and map -> odom (/edgeloc/pose, /tf), and the ground truth (/ground_truth/pose). ROS-free; the
// tool `bench_integrity` reads the bags and prints the tables.
//
// Definitions (IntegrityOptions holds the thresholds):
// * wrong-pose seconds: time spent in cycles whose state is "tracking" while the published pose
//   is more than wrong_pose_error from the truth. Every other state ("ambiguous", "lost",
//   "global_search", ...) is not tracking and does not count.
// * events, from consecutive cycles: a commit (into "tracking" from any state other than
//   "tracking" and "lost"), a recovery (from "lost" into "tracking", or "tracking" to
//   "tracking" with a message saying a lost episode ended within the cycle: "widened search
//   found", "lost: ... recovered"), a switch (any other "tracking" to "tracking" with a
//   message naming a kidnap or switch, or map -> odom jumping by more than
//   switch_jump_distance / switch_jump_angle at the robot between consecutive published
//   cycles). The first cycle of a run starts no event (a known initial pose).
// * wrong commit: a commit, recovery or switch whose pose is more than commit_error from truth.
// * false kidnap: a switch with no ground-truth kidnap in [k - kidnap_window_before,
//   k + kidnap_window_after].
// * 3 sigma: every published pose (whatever the state, "ambiguous" included) is checked on x, y
//   (squared Mahalanobis distance on the x, y block with covariance_floor^2 added, against
//   sigma_factor^2) and on theta (|error| against sigma_factor times the heading sigma with
//   heading_floor added in quadrature): check_poses' definition.
// * carried, not yet covered: after a ground-truth kidnap the published poses until the first
//   one whose 3 sigma covers the truth again. A carry is instantaneous and the pose published
//   before the first view after it cannot know of it; how long it takes until the covariance
//   (an ambiguous state's envelope) or a switch covers the truth is the kidnap's cover time.
//   These poses are counted in outside_sigma and, apart, in outside_sigma_carried; the rest,
//   outside_sigma - outside_sigma_carried, is the integrity of the run beyond carries.
// * lost cycles: published poses more than lost_threshold from the truth (evaluate's
//   definition); lost-state cycles: cycles whose state is "lost".
// * ground-truth kidnaps: the simulator carries the robot instantaneously, so the truth jumps
//   between two consecutive samples by more than truth_jump_distance (+ max_speed * dt) or
//   truth_jump_angle (+ max_turn_rate * dt).
#pragma once

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "edgeloc/core/evaluation.h"
#include "edgeloc/core/geometry.h"

namespace edgeloc {

struct IntegrityOptions {
  double wrong_pose_error = 0.5;      ///< tracking farther than this from truth is wrong [m]
  double commit_error = 0.5;          ///< a commit / recovery / switch farther is wrong [m]
  double lost_threshold = 0.3;        ///< evaluate's lost cycle [m]
  double sigma_factor = 3.0;          ///< the "3 sigma" of the covariance check
  double covariance_floor = 0.01;     ///< added in quadrature to the position sigma [m]
  double heading_floor = 0.005;       ///< added in quadrature to the heading sigma [rad]
  double kidnap_window_before = 1.0;  ///< a switch this long before a kidnap is no false one [s]
  double kidnap_window_after = 15.0;  ///< ... and this long after it [s]
  double switch_jump_distance = 1.0;  ///< map -> odom jump that counts as a switch [m]
  double switch_jump_angle = 0.1745;  ///< ... or this [rad] (10 deg)
  double truth_jump_distance = 0.25;  ///< truth step that is a kidnap, beyond motion [m]
  double truth_jump_angle = 0.1745;   ///< ... or this [rad] (10 deg)
  double max_speed = 1.5;             ///< fastest real motion, for the truth jump test [m/s]
  double max_turn_rate = 1.5;         ///< [rad/s]
  double max_cycle_duration = 0.5;    ///< longest time credited to one cycle [s]
  double max_truth_gap = 1.0;         ///< truth samples farther apart do not interpolate [s]
  double fix_error = 0.3;             ///< first fix / kidnap recovery: error below this [m]
  void validate() const;              ///< throws std::invalid_argument naming the field
};

/// One localization cycle as /edgeloc/diagnostics records it.
struct IntegrityCycle {
  double t = 0.0;
  std::string state;    ///< toString(LocalizerState): "tracking", "lost", "ambiguous", ...
  std::string message;  ///< the cycle's message (what happened)
};

/// One published pose (/edgeloc/pose) with its covariance and map -> odom (/tf) of that cycle.
struct IntegrityPose {
  double t = 0.0;
  Pose2 pose;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();  ///< x, y, theta
  bool has_map_to_odom = false;
  Pose2 map_to_odom;
};

enum class IntegrityEventKind { Commit, Recovery, Switch };
const char* toString(IntegrityEventKind k);

struct IntegrityEvent {
  double t = 0.0;
  IntegrityEventKind kind = IntegrityEventKind::Commit;
  std::string from_state, message;
  bool has_pose = false;  ///< a published pose at (or within 1 s after) the event
  Pose2 pose;
  double error = std::numeric_limits<double>::quiet_NaN();  ///< position error [m]
  bool wrong = false;                                       ///< error > commit_error
  bool near_kidnap = false;  ///< inside a ground-truth kidnap's window
};

struct IntegrityResult {
  std::size_t cycles = 0, tracking_cycles = 0, ambiguous_cycles = 0, lost_state_cycles = 0;
  std::size_t poses = 0;            ///< published poses
  std::size_t poses_checked = 0;    ///< published poses with ground truth at their stamp
  double position_error_sum = 0.0;  ///< over poses_checked [m] (for pooled means)
  double mean_position_error = 0.0, max_position_error = 0.0;  ///< [m]
  double max_position_error_tracking = 0.0;  ///< over poses of "tracking" cycles only [m]
  double max_heading_error = 0.0;            ///< [rad]
  double wrong_pose_seconds = 0.0;
  std::size_t commits = 0, recoveries = 0, switches = 0;
  std::size_t wrong_commits = 0;  ///< commits, recoveries and switches onto a wrong pose
  std::size_t false_kidnaps = 0;  ///< switches away from every ground-truth kidnap
  std::size_t outside_sigma_xy = 0, outside_sigma_theta = 0;
  std::size_t outside_sigma = 0;        ///< either
  double fraction_outside_sigma = 0.0;  ///< outside_sigma / poses_checked
  /// Of outside_sigma: poses after a ground-truth kidnap before the first one that covers the
  /// truth (see the definitions above).
  std::size_t outside_sigma_carried = 0;
  std::size_t lost_cycles = 0;  ///< poses with error > lost_threshold
  /// From the first truth stamp to the first published pose closer than fix_error [s]; NaN: none.
  double time_to_first_fix = std::numeric_limits<double>::quiet_NaN();
  double start_time = 0.0;            ///< first truth stamp; the JSON gives times from it [s]
  std::vector<double> truth_kidnaps;  ///< times of ground-truth kidnaps [s]
  /// Per truth kidnap: time to the first "tracking" pose closer than fix_error after it [s]
  /// (NaN: never).
  std::vector<double> kidnap_recovery;
  /// Per truth kidnap: time to the first published pose whose 3 sigma covers the truth [s]
  /// (NaN: never).
  std::vector<double> kidnap_cover;
  std::vector<IntegrityEvent> events;
};

/// Times where the ground truth jumps (a kidnap: the robot carried without motion).
std::vector<double> detectTruthKidnaps(const Trajectory2& truth, const IntegrityOptions& o = {});

/// The metrics of one run. `truth` may be unsorted; cycles and poses are sorted by time.
/// `kidnaps` are the ground-truth kidnap times (detectTruthKidnaps). Throws
/// std::invalid_argument when truth has fewer than 2 poses.
IntegrityResult computeIntegrity(const Trajectory2& truth, const std::vector<double>& kidnaps,
                                 std::vector<IntegrityCycle> cycles,
                                 std::vector<IntegrityPose> poses, const IntegrityOptions& o = {});

/// Several runs (a benchmark cell: scenarios x seeds) pooled: sums of counts and seconds,
/// maxima of maxima, pose-weighted mean error and 3-sigma fraction.
struct IntegrityAggregate {
  std::size_t runs = 0, failed_runs = 0;  ///< failed: the run produced no result
  std::size_t cycles = 0, poses = 0, poses_checked = 0;
  double mean_position_error = 0.0, max_position_error = 0.0, max_heading_error = 0.0;
  double wrong_pose_seconds = 0.0;
  std::size_t commits = 0, recoveries = 0, switches = 0, wrong_commits = 0, false_kidnaps = 0;
  std::size_t outside_sigma = 0;
  double fraction_outside_sigma = 0.0;
  std::size_t outside_sigma_carried = 0;  ///< of outside_sigma, see IntegrityResult
  /// (outside_sigma - outside_sigma_carried) / poses_checked
  double fraction_outside_sigma_uncarried = 0.0;
  std::size_t lost_cycles = 0, lost_state_cycles = 0, ambiguous_cycles = 0;
  /// Largest kidnap recovery time over the runs [s]; NaN: no kidnap, +inf: one never recovered.
  double max_kidnap_recovery = std::numeric_limits<double>::quiet_NaN();
  /// Largest kidnap cover time over the runs [s]; NaN: no kidnap, +inf: one never covered.
  double max_kidnap_cover = std::numeric_limits<double>::quiet_NaN();
  void add(const IntegrityResult& r);
  void addFailure() {
    ++runs;
    ++failed_runs;
  }
};

/// One JSON object (keys *_m, *_deg, *_s, counts) of a run's metrics, events included.
std::string integrityJson(const IntegrityResult& r);
/// One JSON object of an aggregate.
std::string integrityJson(const IntegrityAggregate& a);

}  // namespace edgeloc
