// Checks every estimated pose of a run against ground truth and against its own covariance
// (mcl_3dl's rostest pattern). One checker serves the rostests of the nodelet stack and the
// tests of the offline runner. ROS-free.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "edgeloc/core/geometry.h"

namespace edgeloc {

struct PoseCheckOptions {
  double max_position_error = 0.10;  ///< [m] every checked pose must be closer than this
  double max_heading_error = 0.035;  ///< [rad] (2 deg)
  double sigma_factor = 3.0;         ///< error must lie within this many sigma of the covariance
  double covariance_floor = 0.01;    ///< [m] added (in quadrature) to the position sigma
  double heading_floor = 0.005;      ///< [rad] added (in quadrature) to the heading sigma
  double settle_time = 0.0;          ///< [s] after the first estimate, poses are not checked
  /// An excused window [s after the first ground-truth sample]: poses in
  /// [excuse_start, excuse_start + excuse_duration) are not checked (the seconds a kidnapped
  /// robot may need to notice); every pose after it is. 0 duration: no window.
  double excuse_start = 0.0;
  double excuse_duration = 0.0;
  unsigned min_poses = 3;  ///< fewer checked poses than this is a failure
  /// A confidently wrong pose: position sigma (largest of the x, y covariance) under
  /// confident_sigma [m] and more than max_confident_error [m] from ground truth. Checked for
  /// every pose with ground truth, also in the settle time and the excused window (issue 13's
  /// late-start target: no pose 0.3 m off with a sigma under 0.3 m). 0: not checked.
  double confident_sigma = 0.0;
  double max_confident_error = 0.3;
  void validate() const;
};

struct PoseCheckResult {
  unsigned checked = 0;
  unsigned excused = 0;  ///< poses inside the excused window
  unsigned position_failures = 0;
  unsigned heading_failures = 0;
  unsigned covariance_failures = 0;
  unsigned confident_failures = 0;  ///< confidently wrong poses (PoseCheckOptions)
  /// Estimates with a non-finite position or heading, or a covariance that is non-finite, not
  /// symmetric or not positive definite. Always checked (also in the settle time, the excused
  /// window and outside the truth's span): such a pose must never be published.
  unsigned invalid_estimates = 0;
  unsigned invalid_truth = 0;         ///< ground-truth samples with a non-finite stamp or pose
  double mean_position_error = 0.0;   ///< [m]
  double max_position_error = 0.0;    ///< [m]
  double max_heading_error = 0.0;     ///< [rad]
  std::vector<std::string> messages;  ///< one line per failing pose (first 20)
  bool ok(const PoseCheckOptions& o) const {
    return checked >= o.min_poses && position_failures == 0 && heading_failures == 0 &&
           covariance_failures == 0 && confident_failures == 0 && invalid_estimates == 0 &&
           invalid_truth == 0;
  }
};

/// Empty when `pose` and `cov` (x, y, theta) are usable: finite values, a symmetric and positive
/// definite covariance. Otherwise what is wrong ("non-finite heading", "covariance not positive
/// definite (smallest eigenvalue -0.01)").
std::string poseProblem(const Pose2& pose, const Eigen::Matrix3d& cov);
/// The same for a covariance alone.
std::string covarianceProblem(const Eigen::Matrix3d& cov);

class PoseChecker {
 public:
  explicit PoseChecker(const PoseCheckOptions& options);
  /// Ground truth map -> base_link at time t [s]; any order.
  void addTruth(double t, const Pose2& pose);
  /// An estimate with its 3x3 covariance (x, y, theta) [m^2, rad^2].
  void addEstimate(double t, const Pose2& pose, const Eigen::Matrix3d& cov);
  /// Truth interpolated at t; false when t is outside the truth's time span (or a gap > 0.5 s).
  bool truthAt(double t, Pose2* out) const;
  PoseCheckResult check() const;

 private:
  struct Est {
    double t;
    Pose2 p;
    Eigen::Matrix3d cov;
  };
  PoseCheckOptions o_;
  mutable std::vector<std::pair<double, Pose2>> truth_;
  mutable bool sorted_ = true;
  std::vector<Est> est_;
  std::vector<std::string> invalid_truth_;  ///< one message per non-finite truth sample
};

}  // namespace edgeloc
