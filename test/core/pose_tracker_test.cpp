// PoseTracker, the EKF of one hypothesis: prediction through the pose composition, the Kalman
// update with its gate, the heading-only update, and random sequences that must keep the
// covariance symmetric positive definite and the state finite.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <random>

#include "edgeloc/core/pose_tracker.h"

using namespace edgeloc;

namespace {
bool spd(const Eigen::Matrix3d& c) {
  if (!c.allFinite() || (c - c.transpose()).norm() > 1e-9) return false;
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(c).eigenvalues().minCoeff() > 0.0;
}
}  // namespace

TEST(PoseTracker, PredictComposesAndGrowsLaterallyWithHeadingUncertainty) {
  const PoseTrackerOptions o;
  Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
  c(0, 0) = c(1, 1) = 1e-4;
  c(2, 2) = std::pow(deg2rad(2.0), 2);
  PoseTracker t(Pose2(1, 2, kPi / 2), c, Pose2(5, 5, 0));
  t.predict(Pose2(7, 5, 0), o);  // 2 m forward in odometry
  EXPECT_NEAR(t.pose().x, 1.0, 1e-12);
  EXPECT_NEAR(t.pose().y, 4.0, 1e-12);
  // Heading uncertainty moves into x (the robot drives along map y): 2 m * 2 deg.
  EXPECT_GT(t.covariance()(0, 0), std::pow(2.0 * deg2rad(2.0), 2));
  EXPECT_GT(t.covariance()(0, 0), t.covariance()(1, 1));
  EXPECT_TRUE(spd(t.covariance()));
}

TEST(PoseTracker, UpdateFusesAndGatesOutliers) {
  const PoseTrackerOptions o;
  PoseTracker t(Pose2(0, 0, 0), Eigen::Matrix3d::Identity() * 1e-2, Pose2());
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity() * 1e-2;
  double d2 = 0.0;
  ASSERT_TRUE(t.update(Pose2(0.1, 0, 0), r, o, &d2));
  EXPECT_GT(t.pose().x, 0.0);
  EXPECT_LT(t.pose().x, 0.1);
  EXPECT_LT(t.covariance()(0, 0), 1e-2);
  const Pose2 before = t.pose();
  const Eigen::Matrix3d cb = t.covariance();
  EXPECT_FALSE(t.update(Pose2(3.0, 0, 0), Eigen::Matrix3d::Identity() * 1e-4, o, &d2));
  EXPECT_GT(d2, o.innovation_gate);
  EXPECT_EQ(t.pose().x, before.x);
  EXPECT_EQ(t.covariance(), cb);
  EXPECT_FALSE(t.update(Pose2(std::nan(""), 0, 0), r, o));
  EXPECT_TRUE(std::isfinite(t.pose().x));
  // Heading alone.
  PoseTracker h(Pose2(0, 0, deg2rad(4)), Eigen::Matrix3d::Identity() * 0.01, Pose2());
  ASSERT_TRUE(h.updateHeading(deg2rad(1), 1e-4, o));
  EXPECT_NEAR(h.pose().theta, deg2rad(4) + 0.01 / (0.01 + 1e-4) * deg2rad(-3), 1e-12);
  PoseTracker g(Pose2(0, 0, deg2rad(10)), Eigen::Matrix3d::Identity() * 1e-6, Pose2());
  EXPECT_FALSE(g.updateHeading(deg2rad(1), 1e-4, o));
}

TEST(PoseTracker, RandomSequencesKeepTheCovarianceSpd) {
  const PoseTrackerOptions o;
  std::mt19937 rng(5);
  std::normal_distribution<double> N(0.0, 1.0);
  std::uniform_real_distribution<double> U(-kPi, kPi);
  for (int run = 0; run < 50; ++run) {
    PoseTracker t(Pose2(N(rng), N(rng), U(rng)), Eigen::Matrix3d::Identity() * 0.01, Pose2());
    Pose2 odom;
    for (int k = 0; k < 100; ++k) {
      const Pose2 step(0.1 * std::abs(N(rng)), 0.01 * N(rng), 0.05 * N(rng));
      const Pose2 expected = t.predictedPose(odom * step);
      odom = odom * step;
      t.predict(odom, o);
      EXPECT_NEAR(t.pose().x, expected.x, 1e-12);
      Eigen::Matrix3d r = Eigen::Matrix3d::Identity() * (1e-4 + 1e-3 * std::abs(N(rng)));
      r(0, 1) = r(1, 0) = 0.3 * std::sqrt(r(0, 0) * r(1, 1));
      t.update(Pose2(t.pose().x + 0.02 * N(rng), t.pose().y + 0.02 * N(rng),
                     t.pose().theta + 0.01 * N(rng)),
               r, o);
      ASSERT_TRUE(spd(t.covariance())) << run << " " << k << "\n" << t.covariance();
    }
  }
}

TEST(PoseTracker, OptionsValidated) {
  PoseTrackerOptions o;
  o.innovation_gate = 0.0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = PoseTrackerOptions();
  o.odom_noise_xy = -1.0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
}

TEST(PoseTracker, AScalarMeasurementCorrectsAlongItsJacobianOnly) {
  PoseTrackerOptions o;
  o.measurement_correlation = 1.0;
  // A wall face at y = 2 seen 1 m ahead: residual = 2 - y at the true pose y = 1; the state
  // believes y = 1.1, so the line lies 0.1 m in front of the face (residual -0.1).
  PoseTracker t(Pose2(3.0, 1.1, 0.0), Eigen::Matrix3d::Identity() * 0.01, Pose2());
  Eigen::RowVector3d H(0.0, -1.0, 1.0);  // r = 2 - (y + 1 * sin(theta)) near theta = 0
  double d2 = 0.0;
  ASSERT_TRUE(t.updateScalar(-0.1, H, 1e-4, o, &d2));
  EXPECT_NEAR(d2, 0.01 / (0.02 + 1e-4), 1e-12);
  EXPECT_NEAR(t.pose().x, 3.0, 1e-12);  // along the wall: untouched
  EXPECT_LT(t.pose().y, 1.06);
  EXPECT_GT(t.pose().y, 1.0);
  EXPECT_LT(t.covariance()(1, 1), 0.01);
  EXPECT_NEAR(t.covariance()(0, 0), 0.01, 1e-12);
  EXPECT_LT(t.covariance().ldlt().vectorD().minCoeff(), 1.0);
  EXPECT_GT(t.covariance().ldlt().vectorD().minCoeff(), 0.0);
  // Independence 0.5 doubles the variance; a far residual is gated; non-finite is refused.
  PoseTracker a(Pose2(3.0, 1.1, 0.0), Eigen::Matrix3d::Identity() * 0.01, Pose2());
  PoseTracker b = a;
  ASSERT_TRUE(a.updateScalar(-0.1, H, 0.01, o, nullptr, 1.0));
  ASSERT_TRUE(b.updateScalar(-0.1, H, 0.01, o, nullptr, 0.5));
  EXPECT_LT(std::abs(b.pose().y - 1.1), std::abs(a.pose().y - 1.1));
  const Pose2 before = t.pose();
  EXPECT_FALSE(t.updateScalar(-3.0, H, 1e-4, o, &d2));
  EXPECT_GT(d2, o.heading_gate);
  EXPECT_EQ(t.pose().y, before.y);
  EXPECT_FALSE(t.updateScalar(std::nan(""), H, 1e-4, o));
  EXPECT_FALSE(t.updateScalar(0.0, Eigen::RowVector3d(std::nan(""), 0, 0), 1e-4, o));
  EXPECT_EQ(t.pose().y, before.y);
}
