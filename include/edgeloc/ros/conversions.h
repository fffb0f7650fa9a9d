// The one seam between core types and ROS messages / tf2 types. Every conversion here has a
// round-trip test in test/ros/conversions_test.cpp.
#pragma once

#include <geometry_msgs/Pose.h>
#include <geometry_msgs/PoseWithCovariance.h>
#include <geometry_msgs/Transform.h>
#include <nav_msgs/Path.h>
#include <ros/time.h>

#include <cstddef>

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

/// Appends `pose` to `path` (the path's header becomes the pose's) and keeps only the last
/// `max_poses` poses: the Localization nodelet's published path is bounded (issue 13: it grew by
/// 340 bytes a cycle without end). max_poses 0 keeps none.
void appendBounded(nav_msgs::Path* path, const geometry_msgs::PoseStamped& pose,
                   std::size_t max_poses);

/// Seconds since the epoch as used in the core (double) and back.
inline double toSec(const ros::Time& t) { return t.toSec(); }
inline ros::Time toRosTime(double s) { return ros::Time(s); }

}  // namespace ros_conv
}  // namespace edgeloc
