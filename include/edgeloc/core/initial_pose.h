// An initial pose (launch parameters, /initialpose, localize_bag --initial) holds where the robot
// stood at one time, the pose's own time. It can only be used together with the odometry of that
// time: the Localizer moves it by the odometry travelled since (Localizer::setInitialPose with
// odom_T_base). When odometry is not known at the pose's time (the odometry tf started later, or
// the pose is older than the tf buffer), the odometry first known after it is used and the pose's
// covariance is inflated by the distance and turn the robot may have made in the gap; when that
// makes it vaguer than max_std_xy the pose is refused (a global search is the honest answer).
// ROS-free: the nodelets and tools look the odometry up and pass it here.
#pragma once

#include <Eigen/Core>
#include <string>

#include "edgeloc/core/geometry.h"

namespace edgeloc {

struct InitialPoseAnchorOptions {
  double max_speed = 0.5;     ///< [m/s] fastest the robot may drive in an odometry gap
  double max_yaw_rate = 0.5;  ///< [rad/s] fastest it may turn in the gap
  double tolerance = 0.1;     ///< [s] a gap up to this is the same time (one odometry period)
  double max_std_xy = 5.0;    ///< [m] a pose vaguer than this after inflation is refused
  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

struct InitialPoseAnchor {
  bool accepted = false;  ///< false: do not use the pose (message says why)
  Pose2 pose;             ///< map -> base_link at pose_time, as given
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();  ///< inflated by the gap
  Pose2 odom;           ///< odom -> base_link the pose is tied to
  double gap = 0.0;     ///< [s] odometry time - pose time (0: odometry of its own time)
  std::string message;  ///< what was done, for the log ("" when nothing to say)
};

/// Ties `pose` (with covariance `cov`, valid at `pose_time` [s]) to the odometry `odom` known at
/// `odom_time` [s]. `what` names the pose's source in the message ("the initial pose from the
/// launch parameters"). Refused: a non-finite pose, odometry or time, a covariance that is not
/// symmetric positive definite, odometry from before the pose's time beyond tolerance (it cannot
/// say where the robot went after), or a gap that leaves the pose vaguer than max_std_xy.
InitialPoseAnchor anchorInitialPose(const Pose2& pose, const Eigen::Matrix3d& cov, double pose_time,
                                    const Pose2& odom, double odom_time,
                                    const InitialPoseAnchorOptions& options,
                                    const std::string& what);

}  // namespace edgeloc
