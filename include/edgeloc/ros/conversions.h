// The one seam between core types and ROS messages / tf2 types. Every conversion here has a
// round-trip test in test/ros/conversions_test.cpp.
#pragma once

#include <geometry_msgs/Pose.h>
#include <geometry_msgs/PoseWithCovariance.h>
#include <geometry_msgs/Transform.h>
#include <ros/time.h>

#include "edgeloc/core/geometry.h"

namespace edgeloc {
namespace ros_conv {

geometry_msgs::Transform toTransform(const Eigen::Isometry3d& T);
Eigen::Isometry3d fromTransform(const geometry_msgs::Transform& t);
geometry_msgs::Pose toPose(const Eigen::Isometry3d& T);
Eigen::Isometry3d fromPose(const geometry_msgs::Pose& p);
geometry_msgs::Pose toPose(const Pose2& p);
Pose2 pose2FromPose(const geometry_msgs::Pose& p);
geometry_msgs::Transform toTransform(const Pose2& p);
Pose2 pose2FromTransform(const geometry_msgs::Transform& t);

/// A planar pose with its x, y, theta covariance [m^2, rad^2] as PoseWithCovariance (rows and
/// columns 0, 1, 5 of the 6x6; z, roll, pitch left 0 as amcl does) and back.
geometry_msgs::PoseWithCovariance toPoseWithCovariance(const Pose2& p, const Eigen::Matrix3d& cov);
Eigen::Matrix3d planarCovariance(const geometry_msgs::PoseWithCovariance& p);

/// Seconds since the epoch as used in the core (double) and back.
inline double toSec(const ros::Time& t) { return t.toSec(); }
inline ros::Time toRosTime(double s) { return ros::Time(s); }

}  // namespace ros_conv
}  // namespace edgeloc
