// Property tests for the planar and spatial transforms and the angle helpers.
#include <gtest/gtest.h>

#include <random>

#include "edgeloc/core/geometry.h"

using edgeloc::kPi;
using edgeloc::Pose2;

namespace {

Pose2 randomPose(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-20.0, 20.0), a(-kPi, kPi);
  return Pose2(u(rng), u(rng), a(rng));
}

void expectNear(const Pose2& a, const Pose2& b, double tol = 1e-9) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(edgeloc::angleDiff(a.theta, b.theta), 0.0, tol);
}

}  // namespace

TEST(Angles, WrapIsInHalfOpenRange) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-100.0, 100.0);
  for (int i = 0; i < 10000; ++i) {
    const double a = u(rng);
    const double w = edgeloc::wrapAngle(a);
    EXPECT_GT(w, -kPi);
    EXPECT_LE(w, kPi);
    EXPECT_NEAR(std::remainder(a - w, 2 * kPi), 0.0, 1e-9);
  }
  EXPECT_DOUBLE_EQ(edgeloc::wrapAngle(kPi), kPi);
  EXPECT_DOUBLE_EQ(edgeloc::wrapAngle(-kPi), kPi);
  EXPECT_NEAR(edgeloc::wrapAngle(3 * kPi), kPi, 1e-12);
  EXPECT_NEAR(edgeloc::wrapAngle(-kPi + 1e-9), -kPi + 1e-9, 1e-12);
}

TEST(Angles, ManhattanWrapAndAmbiguity) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-10.0, 10.0), small(-0.7, 0.7);
  for (int i = 0; i < 5000; ++i) {
    const double a = u(rng);
    const double m = edgeloc::wrapToManhattan(a);
    EXPECT_GT(m, -kPi / 4 - 1e-12);
    EXPECT_LE(m, kPi / 4 + 1e-12);
    EXPECT_NEAR(std::remainder(a - m, kPi / 2), 0.0, 1e-9);
    // A heading known modulo 90 deg is recovered exactly from a prediction within 45 deg.
    const double truth = u(rng);
    const double pred = truth + small(rng) * 0.99 * (kPi / 4) / 0.7;
    const double resolved =
        edgeloc::resolveManhattanAmbiguity(edgeloc::wrapToManhattan(truth), pred);
    EXPECT_NEAR(edgeloc::angleDiff(resolved, truth), 0.0, 1e-9);
  }
  EXPECT_EQ(edgeloc::nearestManhattanAxis(0.1), 0);
  EXPECT_EQ(edgeloc::nearestManhattanAxis(kPi / 2 + 0.3), 1);
  EXPECT_EQ(edgeloc::nearestManhattanAxis(-kPi + 0.1), 2);
  EXPECT_EQ(edgeloc::nearestManhattanAxis(-kPi / 2), 3);
}

TEST(Pose2, ComposeInverseRoundTrips) {
  std::mt19937 rng(3);
  for (int i = 0; i < 2000; ++i) {
    const Pose2 a = randomPose(rng), b = randomPose(rng), c = randomPose(rng);
    expectNear(a * a.inverse(), Pose2::identity());
    expectNear(a.inverse() * a, Pose2::identity());
    expectNear((a * b) * c, a * (b * c), 1e-8);
    expectNear((a * b).inverse(), b.inverse() * a.inverse(), 1e-8);
    const Eigen::Vector2d p(b.x, b.y);
    EXPECT_LT((a.inverse() * (a * p) - p).norm(), 1e-9);
    EXPECT_LT(((a * b) * p - a * (b * p)).norm(), 1e-8);
  }
}

TEST(Pose2, AgreesWithIsometry) {
  std::mt19937 rng(4);
  for (int i = 0; i < 1000; ++i) {
    const Pose2 a = randomPose(rng), b = randomPose(rng);
    const Eigen::Isometry3d T = a.toIsometry(0.7) * b.toIsometry();
    expectNear(Pose2::fromIsometry(T), a * b, 1e-9);
    EXPECT_NEAR(T.translation().z(), 0.7, 1e-12);
  }
}

TEST(Pose2, InterpolateEndsAndShortestArc) {
  std::mt19937 rng(5);
  for (int i = 0; i < 1000; ++i) {
    const Pose2 a = randomPose(rng), b = randomPose(rng);
    expectNear(Pose2::interpolate(a, b, 0.0), a);
    expectNear(Pose2::interpolate(a, b, 1.0), b);
    const Pose2 m = Pose2::interpolate(a, b, 0.5);
    EXPECT_LE(std::abs(edgeloc::angleDiff(m.theta, a.theta)), kPi / 2 + 1e-9);
  }
  // Across the +-pi seam the heading goes the short way.
  const Pose2 m = Pose2::interpolate(Pose2(0, 0, kPi - 0.1), Pose2(0, 0, -kPi + 0.1), 0.5);
  EXPECT_NEAR(std::abs(m.theta), kPi, 1e-9);
}

TEST(Isometry, RpyYawAndInterpolation) {
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> a(-1.4, 1.4), u(-5, 5);
  for (int i = 0; i < 1000; ++i) {
    const double yaw = a(rng) * 2, pitch = a(rng), roll = a(rng);
    EXPECT_NEAR(edgeloc::angleDiff(edgeloc::yawOf(edgeloc::rotationRPY(roll, pitch, yaw)), yaw), 0,
                1e-9);
    const Eigen::Isometry3d A = edgeloc::makeIsometry(u(rng), u(rng), u(rng), roll, pitch, yaw);
    const Eigen::Isometry3d B = edgeloc::makeIsometry(u(rng), u(rng), u(rng), pitch, roll, -yaw);
    EXPECT_TRUE(edgeloc::interpolate(A, B, 0.0).isApprox(A, 1e-9));
    EXPECT_TRUE(edgeloc::interpolate(A, B, 1.0).isApprox(B, 1e-9));
    EXPECT_TRUE((A * A.inverse()).isApprox(Eigen::Isometry3d::Identity(), 1e-9));
  }
}

TEST(Geometry, PointSegmentDistanceAndCrossing) {
  const Eigen::Vector2d a(0, 0), b(4, 0);
  EXPECT_DOUBLE_EQ(edgeloc::pointSegmentDistance({2, 3}, a, b), 3.0);
  EXPECT_DOUBLE_EQ(edgeloc::pointSegmentDistance({-3, 4}, a, b), 5.0);            // beyond an end
  EXPECT_DOUBLE_EQ(edgeloc::pointSegmentDistance({1, 1}, a, a), std::sqrt(2.0));  // degenerate
  EXPECT_TRUE(edgeloc::segmentCrossesSegment({2, -1}, {2, 1}, a, b));
  EXPECT_FALSE(edgeloc::segmentCrossesSegment({2, 1}, {2, 2}, a, b));   // short of it
  EXPECT_FALSE(edgeloc::segmentCrossesSegment({-1, 0}, {5, 0}, a, b));  // along it: parallel
  EXPECT_TRUE(edgeloc::segmentCrossesSegment({2, 1}, {2, 0}, a, b));    // ends on it
  EXPECT_FALSE(edgeloc::segmentCrossesSegment({2, 0}, {2, 1}, a, b));   // starts on it
  // Crossing does not depend on the orientation of the wall.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-5, 5);
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector2d p(U(rng), U(rng)), q(U(rng), U(rng)), c(U(rng), U(rng)),
        d(U(rng), U(rng));
    EXPECT_EQ(edgeloc::segmentCrossesSegment(p, q, c, d),
              edgeloc::segmentCrossesSegment(p, q, d, c));
  }
}
