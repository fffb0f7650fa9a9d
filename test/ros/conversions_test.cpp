// Round trips through the ROS seam (tf2 / geometry_msgs) for every conversion.
#include <gtest/gtest.h>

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

TEST(Conversions, QuaternionMatchesYaw) {
  const geometry_msgs::Pose p = ros_conv::toPose(Pose2(1, 2, kPi / 2));
  EXPECT_NEAR(p.orientation.z, std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(p.orientation.w, std::sqrt(0.5), 1e-12);
  EXPECT_DOUBLE_EQ(p.position.x, 1.0);
}
