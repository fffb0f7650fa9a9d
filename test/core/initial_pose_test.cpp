// An initial pose is tied to the odometry of its own time; a gap before the first odometry
// widens it by what the robot may have driven, or refuses it (issue 13: late odometry tf).
#include <gtest/gtest.h>

#include <limits>

#include "edgeloc/core/initial_pose.h"

using namespace edgeloc;

namespace {
Eigen::Matrix3d cov0() { return Eigen::Vector3d(0.01, 0.01, 0.0025).asDiagonal(); }
const Pose2 kPose(1.0, 1.0, 0.0), kOdom(0.3, -0.2, 0.1);
}  // namespace

TEST(InitialPose, OdometryOfItsOwnTimeKeepsTheCovariance) {
  InitialPoseAnchorOptions o;
  const auto a = anchorInitialPose(kPose, cov0(), 100.0, kOdom, 100.02, o, "the pose");
  ASSERT_TRUE(a.accepted) << a.message;
  EXPECT_TRUE(a.covariance.isApprox(cov0()));
  EXPECT_DOUBLE_EQ(a.odom.x, kOdom.x);
  EXPECT_TRUE(a.message.empty()) << a.message;
}

TEST(InitialPose, LateOdometryWidensByTheDistanceTheRobotMayHaveDriven) {
  InitialPoseAnchorOptions o;  // 0.5 m/s
  const auto a = anchorInitialPose(kPose, cov0(), 100.0, kOdom, 106.0, o, "the launch pose");
  ASSERT_TRUE(a.accepted) << a.message;
  EXPECT_NEAR(a.covariance(0, 0), 0.01 + 9.0, 1e-9);  // 6 s at 0.5 m/s: 3 m
  EXPECT_NEAR(a.covariance(1, 1), 0.01 + 9.0, 1e-9);
  EXPECT_GT(a.covariance(2, 2), 1.0);
  EXPECT_NEAR(a.gap, 6.0, 1e-12);
  EXPECT_NE(a.message.find("the launch pose"), std::string::npos) << a.message;
  EXPECT_NE(a.message.find("6 s later"), std::string::npos) << a.message;
  EXPECT_NE(a.message.find("odometry tf"), std::string::npos) << a.message;
}

TEST(InitialPose, TooLateOrOlderOdometryIsRefused) {
  InitialPoseAnchorOptions o;
  auto a = anchorInitialPose(kPose, cov0(), 100.0, kOdom, 120.0, o, "the launch pose");
  EXPECT_FALSE(a.accepted);
  EXPECT_NE(a.message.find("searching globally"), std::string::npos) << a.message;
  // Odometry only from before the pose's time: where the robot went since is unknown.
  a = anchorInitialPose(kPose, cov0(), 100.0, kOdom, 99.0, o, "/initialpose");
  EXPECT_FALSE(a.accepted);
  EXPECT_NE(a.message.find("/initialpose"), std::string::npos) << a.message;
}

TEST(InitialPose, NonFiniteInputsAreRefusedWithAMessage) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  InitialPoseAnchorOptions o;
  EXPECT_FALSE(anchorInitialPose(Pose2(nan, 1, 0), cov0(), 0, kOdom, 0, o, "p").accepted);
  EXPECT_FALSE(anchorInitialPose(Pose2(1, 1, inf), cov0(), 0, kOdom, 0, o, "p").accepted);
  Eigen::Matrix3d c = cov0();
  c(0, 0) = nan;
  EXPECT_FALSE(anchorInitialPose(kPose, c, 0, kOdom, 0, o, "p").accepted);
  c = cov0();
  c(1, 1) = -1.0;
  auto a = anchorInitialPose(kPose, c, 0, kOdom, 0, o, "p");
  EXPECT_FALSE(a.accepted);
  EXPECT_NE(a.message.find("positive definite"), std::string::npos) << a.message;
  EXPECT_FALSE(anchorInitialPose(kPose, cov0(), 0, Pose2(0, inf, 0), 0, o, "p").accepted);
  EXPECT_FALSE(anchorInitialPose(kPose, cov0(), nan, kOdom, 0, o, "p").accepted);
  o.max_speed = -1;
  EXPECT_THROW(anchorInitialPose(kPose, cov0(), 0, kOdom, 0, o, "p"), std::invalid_argument);
}
