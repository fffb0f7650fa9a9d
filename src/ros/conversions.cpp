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

namespace {
constexpr int kPlanar[3] = {0, 1, 5};  // x, y, yaw in the 6x6 (x y z roll pitch yaw)
}

geometry_msgs::PoseWithCovariance toPoseWithCovariance(const Pose2& p, const Eigen::Matrix3d& cov) {
  geometry_msgs::PoseWithCovariance out;
  out.pose = toPose(p);
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) out.covariance[kPlanar[a] * 6 + kPlanar[b]] = cov(a, b);
  return out;
}

Eigen::Matrix3d planarCovariance(const geometry_msgs::PoseWithCovariance& p) {
  Eigen::Matrix3d cov;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) cov(a, b) = p.covariance[kPlanar[a] * 6 + kPlanar[b]];
  return cov;
}

void appendBounded(nav_msgs::Path* path, const geometry_msgs::PoseStamped& pose,
                   std::size_t max_poses) {
  path->header = pose.header;
  path->poses.push_back(pose);
  if (path->poses.size() > max_poses)
    path->poses.erase(path->poses.begin(), path->poses.begin() + (path->poses.size() - max_poses));
}

}  // namespace ros_conv
}  // namespace edgeloc
