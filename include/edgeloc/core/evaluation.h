// Trajectory evaluation: an estimated trajectory (map -> base_link) against ground truth, with the
// odometry (odom -> base_link) aligned to the truth at the start, side by side as in the thesis'
// Table 4 (odometry error and localized error every 2 m of travel). ROS-free; the tool
// `rosrun edgeloc evaluate` reads bags or CSV files and prints the results.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <string>
#include <vector>

#include "edgeloc/core/geometry.h"

namespace edgeloc {

/// A time-stamped planar pose [s; m, m, rad].
struct StampedPose2 {
  double t = 0.0;
  Pose2 pose;
  bool has_covariance = false;  ///< covariance is set (an estimate with its own uncertainty)
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  ///< x, y, theta [m^2, rad^2]
};
using Trajectory2 = std::vector<StampedPose2>;

struct EvaluationOptions {
  double good_fix_threshold = 0.3;     ///< a fix is good below this position error [m]
  double lost_threshold = 0.3;         ///< a cycle is lost above this position error [m]
  double table_spacing = 2.0;          ///< distance between table rows [m] of travel
  double max_interpolation_gap = 1.0;  ///< truth samples further apart than this do not
                                       ///< interpolate; estimates there are skipped [s]
  /// Empty, or {x0, y0, x1, y1} [m]: the summary also reports the cycles whose true position
  /// lies in that box of the map (a plain stretch: EvaluationSummary::region_*).
  std::vector<double> region;
  void validate() const;  ///< throws std::invalid_argument naming the bad field
};

/// One localization cycle (one estimate) compared with the truth.
struct EvaluationRow {
  double t = 0.0;         ///< estimate stamp [s]
  double distance = 0.0;  ///< distance travelled along the truth since the start [m]
  Pose2 truth;            ///< interpolated ground truth at t
  Pose2 estimate;
  double position_error = 0.0;  ///< |estimate - truth| [m]
  double heading_error = 0.0;   ///< estimate - truth, wrapped [rad]
  /// (estimate - truth) across the true heading (+ to the robot's left) [m]: across a
  /// corridor when driving along it.
  double lateral_error = 0.0;
  bool in_region = false;     ///< the truth lies in EvaluationOptions::region
  bool has_odometry = false;  ///< odometry covers t
  Pose2 odometry;             ///< odometry aligned to the truth at the start (map frame)
  double odometry_position_error = std::numeric_limits<double>::quiet_NaN();  ///< [m]
  double odometry_heading_error = std::numeric_limits<double>::quiet_NaN();   ///< [rad]
};

struct EvaluationSummary {
  std::size_t cycles = 0;   ///< estimates compared
  std::size_t skipped = 0;  ///< estimates outside the truth's time span or in a gap
  /// Estimates with a non-finite stamp, position or heading, or (when given) a non-finite or
  /// non-positive-definite covariance: failures, never compared, never averaged.
  std::size_t invalid_estimates = 0;
  std::string first_invalid;         ///< what was wrong with the first of them (empty: none)
  double mean_position_error = 0.0;  ///< [m]
  double rms_position_error = 0.0;   ///< [m]
  double max_position_error = 0.0;   ///< [m]
  double mean_heading_error = 0.0;   ///< mean |heading error| [rad]
  double max_heading_error = 0.0;    ///< max |heading error| [rad]
  double mean_lateral_error = 0.0;   ///< mean |lateral error| [m]
  double max_lateral_error = 0.0;    ///< max |lateral error| [m]
  /// The cycles in EvaluationOptions::region (0 without one) and their errors [m].
  std::size_t region_cycles = 0;
  double region_max_position_error = 0.0;
  double region_mean_lateral_error = 0.0;
  double region_max_lateral_error = 0.0;
  double distance_travelled = 0.0;  ///< along the truth, start to last cycle [m]
  /// Time from the start to the first cycle with position error < good_fix_threshold [s];
  /// NaN when there is none.
  double time_to_first_good_fix = std::numeric_limits<double>::quiet_NaN();
  std::size_t lost_cycles = 0;  ///< cycles with position error > lost_threshold
  /// Odometry (aligned at the start) error at the last stamp common to odometry and truth [m];
  /// NaN without odometry.
  double odometry_final_error = std::numeric_limits<double>::quiet_NaN();
  double odometry_max_error = std::numeric_limits<double>::quiet_NaN();  ///< [m]
  double start_time = 0.0;  ///< first truth stamp (first common with odometry, if any) [s]
};

struct EvaluationResult {
  std::vector<EvaluationRow> rows;   ///< one per compared estimate, in time order
  std::vector<EvaluationRow> table;  ///< the first row at or past every table_spacing of travel
  EvaluationSummary summary;
  /// No invalid estimate (a run that published a NaN or an impossible covariance fails).
  bool ok() const { return summary.invalid_estimates == 0; }
};

/// Sorts by time and checks a trajectory (finite values, no duplicate stamps); throws
/// std::invalid_argument naming `what` and the index.
Trajectory2 sortedTrajectory(Trajectory2 traj, const std::string& what);

/// The pose of a time-sorted trajectory at time t (Pose2::interpolate between the neighbouring
/// samples). Returns false when t is outside its span or the neighbours are more than max_gap
/// apart.
bool interpolateTrajectory(const Trajectory2& traj, double t, double max_gap, Pose2* out);

/// Odometry aligned to the truth at the first common stamp t0: T = truth(t0) * odom(t0)^-1 applied
/// to every odometry pose (so it starts on the truth and drifts as the odometry does). Empty when
/// there is no common stamp.
Trajectory2 alignOdometry(const Trajectory2& truth, const Trajectory2& odometry,
                          double max_gap = 1.0);

/// Compares `estimates` (map -> base_link) with `truth` (map -> base_link); `odometry`
/// (odom -> base_link, may be empty) is aligned with alignOdometry and reported side by side.
/// All three are sorted first. Throws std::invalid_argument when truth has fewer than 2 poses or
/// truth or odometry hold a non-finite value; non-finite estimates (and estimates whose
/// covariance is not finite and positive definite) are counted in summary.invalid_estimates.
EvaluationResult evaluateTrajectory(const Trajectory2& truth, const Trajectory2& odometry,
                                    const Trajectory2& estimates,
                                    const EvaluationOptions& options = {});

/// The thesis' Table 4 as text: distance, odometry error, localized error (and heading errors),
/// one row every table_spacing of travel, or every cycle with per_cycle; then the summary.
std::string formatEvaluationTable(const EvaluationResult& r, bool per_cycle = false);
/// One JSON object with the summary (keys *_m, *_deg, lost_cycles, ...).
std::string evaluationJson(const EvaluationResult& r);
/// The per-cycle rows as CSV (header line first).
std::string evaluationCsv(const EvaluationResult& r);

}  // namespace edgeloc
