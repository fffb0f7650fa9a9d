#include "edgeloc/ros/conversions.h"

#include <tf2_eigen/tf2_eigen.h>

namespace edgeloc {
namespace ros_conv {

geometry_msgs::Transform toTransform(const Eigen::Isometry3d& T) {
  return tf2::eigenToTransform(T).transform;
}

Eigen::Isometry3d fromTransform(const geometry_msgs::Transform& t) {
  geometry_msgs::TransformStamped ts;
  ts.transform = t;
  return tf2::transformToEigen(ts);
}

geometry_msgs::Pose toPose(const Eigen::Isometry3d& T) { return tf2::toMsg(T); }

Eigen::Isometry3d fromPose(const geometry_msgs::Pose& p) {
  Eigen::Isometry3d T;
  tf2::fromMsg(p, T);
  return T;
}

geometry_msgs::Pose toPose(const Pose2& p) { return toPose(p.toIsometry()); }
Pose2 pose2FromPose(const geometry_msgs::Pose& p) { return Pose2::fromIsometry(fromPose(p)); }
geometry_msgs::Transform toTransform(const Pose2& p) { return toTransform(p.toIsometry()); }
Pose2 pose2FromTransform(const geometry_msgs::Transform& t) {
  return Pose2::fromIsometry(fromTransform(t));
}

}  // namespace ros_conv
}  // namespace edgeloc
