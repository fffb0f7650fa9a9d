// Round trips through the ROS seam (tf2 / geometry_msgs) for every conversion.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "edgeloc/ros/conversions.h"

using namespace edgeloc;

TEST(Conversions, IsometryRoundTrips) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-10, 10), a(-3, 3);
  for (int i = 0; i < 500; ++i) {
    const Eigen::Isometry3d T = makeIsometry(u(rng), u(rng), u(rng), a(rng), a(rng) / 2, a(rng));
    EXPECT_TRUE(ros_conv::fromTransform(ros_conv::toTransform(T)).isApprox(T, 1e-9));
    EXPECT_TRUE(ros_conv::fromPose(ros_conv::toPose(T)).isApprox(T, 1e-9));
    const Pose2 p(u(rng), u(rng), a(rng));
    const Pose2 q = ros_conv::pose2FromPose(ros_conv::toPose(p));
    const Pose2 r = ros_conv::pose2FromTransform(ros_conv::toTransform(p));
    for (const Pose2& s : {q, r}) {
      EXPECT_NEAR(s.x, p.x, 1e-9);
      EXPECT_NEAR(s.y, p.y, 1e-9);
      EXPECT_NEAR(angleDiff(s.theta, p.theta), 0, 1e-9);
    }
  }
}

TEST(Conversions, PlanarCovarianceRoundTrips) {
  Eigen::Matrix3d c;
  c << 0.04, 0.01, 0.002, 0.01, 0.09, -0.003, 0.002, -0.003, 0.0025;
  const Pose2 p(1.5, -2.0, 0.7);
  const geometry_msgs::PoseWithCovariance m = ros_conv::toPoseWithCovariance(p, c);
  EXPECT_DOUBLE_EQ(m.covariance[0], 0.04);       // x, x
  EXPECT_DOUBLE_EQ(m.covariance[5], 0.002);      // x, yaw
  EXPECT_DOUBLE_EQ(m.covariance[6 + 1], 0.09);   // y, y
  EXPECT_DOUBLE_EQ(m.covariance[35], 0.0025);    // yaw, yaw
  EXPECT_DOUBLE_EQ(m.covariance[2 * 6 + 2], 0);  // z not estimated
  EXPECT_TRUE(ros_conv::planarCovariance(m).isApprox(c, 0));
  const Pose2 back = ros_conv::pose2FromPose(m.pose);
  EXPECT_NEAR(back.theta, 0.7, 1e-12);
  EXPECT_NEAR(back.x, 1.5, 1e-12);
}

TEST(Conversions, QuaternionMatchesYaw) {
  const geometry_msgs::Pose p = ros_conv::toPose(Pose2(1, 2, kPi / 2));
  EXPECT_NEAR(p.orientation.z, std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(p.orientation.w, std::sqrt(0.5), 1e-12);
  EXPECT_DOUBLE_EQ(p.position.x, 1.0);
}

// The Localization nodelet's path (issue 13: it grew without bound): the last N poses, in order,
// with the newest pose's header.
TEST(Conversions, PathIsBounded) {
  nav_msgs::Path path;
  for (int i = 0; i < 25; ++i) {
    geometry_msgs::PoseStamped ps;
    ps.header.stamp = ros::Time(100 + i);
    ps.header.frame_id = "map";
    ps.pose.position.x = i;
    ros_conv::appendBounded(&path, ps, 10);
    EXPECT_EQ(path.poses.size(), std::min<std::size_t>(i + 1, 10));
  }
  EXPECT_EQ(path.header.stamp, ros::Time(124));
  EXPECT_EQ(path.header.frame_id, "map");
  EXPECT_EQ(path.poses.front().pose.position.x, 15.0);
  EXPECT_EQ(path.poses.back().pose.position.x, 24.0);
  ros_conv::appendBounded(&path, path.poses.back(), 0);
  EXPECT_TRUE(path.poses.empty());
}
