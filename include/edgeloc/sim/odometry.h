// Wheel odometry error model for a synchro-drive base. ROS-free.
//
// Each integration step takes the true body-frame motion (ds forward [m], dth yaw [rad]) and
// reports
//   ds_odom  = ds * (1 + scale_error) + n_s,          n_s  ~ N(0, trans_noise^2 * |ds|)
//   dth_odom = dth * (1 + turn_scale_error) + heading_bias * |ds| + n_th,
//              n_th ~ N(0, rot_noise^2 * |ds| + rot_noise_turn^2 * |dth|)
// plus occasional slip: with probability slip_rate * |ds| per step a slip event adds a forward
// error ~ U(-slip_max, slip_max) [m] and a yaw error ~ U(-slip_yaw_max, slip_yaw_max) [rad].
// Faults (off by default): a wheel-radius error on one side (the base turns while the odometry
// reports straight driving: an extra yaw of wheel_radius_error / track_width per metre) and bumps
// (at a given time the odometry jumps by a forward and a yaw error: a door sill or a cable).
// The defaults make a 23 m straight run at 0.15 m/s drift about 1 m (thesis Table 4): a heading
// bias of 0.0035 rad/m gives b L^2 / 2 = 0.93 m of lateral error, the scale error 0.23 m along.
#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "edgeloc/core/geometry.h"

namespace edgeloc {
namespace sim {

/// A bump: at `time` [s] the odometry's pose gets a forward error [m] and a yaw error [rad].
struct OdometryBump {
  double time = 0.0;
  double forward = 0.0;
  double yaw = 0.0;
};

struct OdometryErrorOptions {
  double scale_error = 0.01;         ///< relative error of the distance (fraction)
  double turn_scale_error = 0.01;    ///< relative error of turns (fraction)
  double heading_bias = 0.0035;      ///< yaw drift per metre travelled [rad/m]
  double trans_noise = 0.01;         ///< random walk of the distance [m/sqrt(m)]
  double rot_noise = 0.004;          ///< random walk of yaw per distance [rad/sqrt(m)]
  double rot_noise_turn = 0.01;      ///< random walk of yaw per turn [rad/sqrt(rad)]
  double slip_rate = 0.02;           ///< slip events per metre travelled [1/m]
  double slip_max = 0.03;            ///< max forward slip [m]
  double slip_yaw_max = deg2rad(1);  ///< max yaw slip [rad]
  /// Covariance reported in the odometry message grows with distance: sigma_xy^2 = cov_xy_per_m *
  /// distance, sigma_yaw^2 = cov_yaw_per_m * distance (plus a floor of 1e-6).
  double wheel_radius_error = 0.0;  ///< relative radius excess of the right wheels (fraction)
  double track_width = 0.40;        ///< distance between the left and right wheels [m]
  std::vector<OdometryBump> bumps;  ///< in time order
  double cov_xy_per_m = 0.002;      ///< [m^2/m]
  double cov_yaw_per_m = 0.0002;    ///< [rad^2/m]
  /// Throws std::invalid_argument naming the field.
  void validate() const;
  /// A model without any error (odometry equals the truth).
  static OdometryErrorOptions perfect();
};

class OdometryModel {
 public:
  OdometryModel(const OdometryErrorOptions& opt, uint64_t seed, const Pose2& start = Pose2());
  /// Integrates one step of true body-frame motion (forward ds [m], lateral dy [m], yaw dth [rad]).
  void step(double ds, double dy, double dth);
  /// Adds a bump's error to the odometry pose (body frame of the current pose).
  void bump(double forward, double yaw);
  /// Total yaw drift per metre [rad/m]: heading_bias plus the wheel-radius error's.
  double yawDriftPerMetre() const;
  /// The odometry pose in the odom frame (starts at `start`).
  const Pose2& pose() const { return pose_; }
  /// Distance travelled so far [m] (true).
  double distance() const { return distance_; }
  /// Reported pose covariance diagonal (x, y, yaw) for the distance travelled.
  Eigen::Vector3d covarianceDiagonal() const;
  int slipCount() const { return slips_; }

 private:
  OdometryErrorOptions opt_;
  std::mt19937_64 rng_;
  Pose2 pose_;
  double distance_ = 0.0;
  int slips_ = 0;
};

}  // namespace sim
}  // namespace edgeloc
