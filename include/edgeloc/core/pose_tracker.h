// PoseTracker: the extended Kalman filter of one pose hypothesis on x, y, theta. The odometry
// increment is the motion model (first-order propagation through the pose composition
// p' = p * delta, so heading uncertainty becomes lateral uncertainty, plus motion noise); a
// registration of the mature local map, or a vanishing-point heading alone, is the measurement,
// gated on its squared Mahalanobis innovation. ROS-free; poses map -> base_link.
#pragma once

#include <Eigen/Core>

#include "edgeloc/core/geometry.h"

namespace edgeloc {

struct PoseTrackerOptions {
  double odom_noise_xy = 0.05;  ///< std added per metre travelled [m/m]
  /// Random walk of the position [m/sqrt(m)]: variance odom_noise_xy_rw^2 per metre travelled,
  /// whatever the cycle rate. odom_noise_xy alone (a std per increment) vanishes when the same
  /// metre is cut into many cycles: at 10 cycles a second 6 m of dead reckoning grew the sigma by
  /// 2 cm while a 1 % scale error drifts 6 cm. 0.03 covers 1 % over 9 m without a fix.
  double odom_noise_xy_rw = 0.03;
  double odom_noise_theta = 0.05;        ///< std added per radian turned [rad/rad]
  double odom_noise_theta_per_m = 0.02;  ///< heading std added per metre travelled [rad/m]
  /// The registration's x, y covariance is inflated by this before the update: consecutive
  /// mature maps share most of their points, so their errors are far from independent [factor].
  double measurement_correlation = 3.0;
  /// Std added to the registration's x and y before the update [m], >= 0: the map's own survey
  /// error, which the registration's covariance (its fit to this view) does not carry. Without
  /// it, a registration pulled 10 cm by a surveyed plan's errors at a corridor's end is followed
  /// as soon as the motion noise lets the filter move.
  double measurement_floor_xy = 0.02;
  double innovation_gate = 16.27;  ///< squared Mahalanobis innovation, chi2 3 dof 99.9 %
  double heading_gate = 10.83;     ///< the same for a heading alone, chi2 1 dof 99.9 %
  /// Throws std::invalid_argument naming the offending field.
  void validate() const;
};

class PoseTracker {
 public:
  PoseTracker() = default;
  /// A hypothesis at `pose` with covariance `cov` (x, y, theta), valid at odometry `odom`.
  PoseTracker(const Pose2& pose, const Eigen::Matrix3d& cov, const Pose2& odom);

  /// The covariance moved to odometry `odom` (motion noise added), without changing the state;
  /// `scale`: true metres per odometry metre of the translation (OdometryScaleEstimator).
  Eigen::Matrix3d predictedCovariance(const Pose2& odom, const PoseTrackerOptions& o,
                                      double scale = 1.0) const;
  /// The pose at odometry `odom`, the odometry's translation times `scale`.
  Pose2 predictedPose(const Pose2& odom, double scale = 1.0) const;
  /// Moves the state to odometry `odom` (its translation times `scale`).
  void predict(const Pose2& odom, const PoseTrackerOptions& o, double scale = 1.0);
  /// Kalman update with a measured pose and its covariance (x, y inflated by
  /// measurement_correlation). False (state unchanged) when the innovation is beyond the gate or
  /// not finite; `innovation` gets its squared Mahalanobis length.
  /// `independence` in (0, 1]: how much of the measurement is new (the hypothesis layer's
  /// evidence weight: a mature map 3 cm further on repeats the last one's edges, and with them
  /// the registration's bias on a surveyed plan); the covariance is divided by it.
  bool update(const Pose2& measured, const Eigen::Matrix3d& cov, const PoseTrackerOptions& o,
              double* innovation = nullptr, double independence = 1.0);
  /// The same with a heading alone (x, y follow through their correlation with theta).
  bool updateHeading(double heading, double variance, const PoseTrackerOptions& o,
                     double* innovation = nullptr);
  /// The same with one scalar measurement of the pose: `residual` is its predicted value at the
  /// current pose (0 when the pose is right: a wall line's distance from the map's face) and H
  /// its derivative by (x, y, theta); `variance` is inflated by measurement_correlation and
  /// divided by `independence` as in update(). Gated by heading_gate (1 dof).
  bool updateScalar(double residual, const Eigen::RowVector3d& H, double variance,
                    const PoseTrackerOptions& o, double* innovation = nullptr,
                    double independence = 1.0);
  /// Replaces the state (a registration taken as it is).
  void reset(const Pose2& pose, const Eigen::Matrix3d& cov, const Pose2& odom);

  const Pose2& pose() const { return pose_; }
  const Eigen::Matrix3d& covariance() const { return cov_; }
  const Pose2& odom() const { return odom_; }

 private:
  Pose2 pose_, odom_;
  Eigen::Matrix3d cov_ = Eigen::Matrix3d::Identity();
};

}  // namespace edgeloc
