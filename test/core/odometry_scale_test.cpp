// The online odometry scale: learnt from straight stretches, weighted by their length, a prior
// of 1, stretches broken at turns and by breakStretch, fixes beyond max_correction not used.
#include "edgeloc/core/odometry_scale.h"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

using namespace edgeloc;

namespace {
// Drives `metres` straight along heading `theta` from `start` in steps of 0.1 m; the odometry
// reports (1 + over) times the distance; each registration has Gaussian noise `sigma` [m].
void drive(OdometryScaleEstimator& e, Pose2& truth, Pose2& odom, double metres, double over,
           double sigma, std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, sigma);
  for (double d = 0.0; d < metres - 1e-9; d += 0.1) {
    truth = truth * Pose2(0.1, 0.0, 0.0);
    odom = odom * Pose2(0.1 * (1.0 + over), 0.0, 0.0);
    e.addFix(Pose2(truth.x + n(rng), truth.y + n(rng), truth.theta), odom);
  }
}
}  // namespace

TEST(OdometryScale, PriorUntilAStretchIsLongEnough) {
  OdometryScaleEstimator e;
  EXPECT_DOUBLE_EQ(e.scale(), 1.0);
  e.addFix(Pose2(0, 0, 0), Pose2(0, 0, 0));
  e.addFix(Pose2(0.5, 0, 0), Pose2(0.52, 0, 0));  // shorter than min_stretch
  EXPECT_DOUBLE_EQ(e.scale(), 1.0);
  EXPECT_DOUBLE_EQ(e.support(), 0.0);
}

TEST(OdometryScale, LearnsAnOverReportingOdometryOnStraightStretches) {
  std::mt19937 rng(3);
  for (const double over : {0.02, -0.015}) {
    OdometryScaleEstimator e;
    Pose2 truth(1.0, 1.0, 0.3), odom;
    drive(e, truth, odom, 11.5, over, 0.01, rng);
    // The prior (3 m) still holds a little against 11.5 m: (9 + 11.5^2 s) / (9 + 11.5^2).
    const double expect = 1.0 / (1.0 + over);
    const double w = 11.5 * 11.5 / (9.0 + 11.5 * 11.5);
    EXPECT_NEAR(e.scale(), w * expect + (1.0 - w), 0.005) << over;  // 4 sigma of 1 cm at 11 m
    EXPECT_NEAR(e.support(), 11.5 * (1.0 + over), 0.2);
    // A U-turn (the odometry turns 180 deg) starts a new stretch; driving back adds to it.
    truth = truth * Pose2(0.0, 0.0, kPi);
    odom = odom * Pose2(0.0, 0.0, kPi);
    e.addFix(truth, odom);
    drive(e, truth, odom, 11.5, over, 0.01, rng);
    const double w2 = 2 * 11.5 * 11.5 / (9.0 + 2 * 11.5 * 11.5);
    EXPECT_NEAR(e.scale(), w2 * expect + (1.0 - w2), 0.004) << over;
  }
}

TEST(OdometryScale, AConstantRegistrationOffsetCancels) {
  // Registrations 3 cm ahead all along (a map bias): the displacement is unbiased.
  OdometryScaleEstimator e;
  Pose2 odom;
  e.addFix(Pose2(0.03, 0.0, 0.0), odom);
  odom = Pose2(5.1, 0.0, 0.0);
  e.addFix(Pose2(5.03, 0.0, 0.0), odom);
  const double w = 5.1 * 5.1 / (9.0 + 5.1 * 5.1);
  EXPECT_NEAR(e.scale(), w * (5.0 / 5.1) + (1.0 - w), 1e-12);
}

TEST(OdometryScale, JumpsAndCarriesAreNotLearnt) {
  OdometryScaleEstimator e;
  e.addFix(Pose2(0, 0, 0), Pose2(0, 0, 0));
  e.addFix(Pose2(2.5, 0, 0), Pose2(2.0, 0, 0));  // a carry: 25 % more than the odometry
  EXPECT_DOUBLE_EQ(e.scale(), 1.0);
  e.addFix(Pose2(3.0, 0, 0), Pose2(3.0, 0, 0));  // consistent again: used
  EXPECT_DOUBLE_EQ(e.scale(), 1.0);
  EXPECT_NEAR(e.support(), 3.0, 1e-12);
  // breakStretch: the next fix starts anew (a kidnap between them is not a stretch).
  e.breakStretch();
  e.addFix(Pose2(10.0, 0, 0), Pose2(3.5, 0, 0));
  e.addFix(Pose2(11.96, 0, 0), Pose2(5.5, 0, 0));  // 2 % short over 2 m: used
  EXPECT_LT(e.scale(), 1.0);
  EXPECT_GT(e.scale(), 0.99);
}

TEST(OdometryScale, ClampedDisabledAndValidated) {
  OdometryScaleOptions o;
  o.max_correction = 0.01;
  o.prior_length = 0.1;
  OdometryScaleEstimator e(o);
  e.addFix(Pose2(0, 0, 0), Pose2(0, 0, 0));
  e.addFix(Pose2(9.0, 0, 0), Pose2(9.085, 0, 0));  // 0.94 % short: within, so learnt
  EXPECT_NEAR(e.scale(), 9.0 / 9.085, 1e-3);
  o.enabled = false;
  OdometryScaleEstimator off(o);
  off.addFix(Pose2(0, 0, 0), Pose2(0, 0, 0));
  off.addFix(Pose2(9.0, 0, 0), Pose2(9.085, 0, 0));
  EXPECT_DOUBLE_EQ(off.scale(), 1.0);
  EXPECT_DOUBLE_EQ(off.support(), 0.0);
  for (auto bad : {&OdometryScaleOptions::min_stretch, &OdometryScaleOptions::max_turn,
                   &OdometryScaleOptions::prior_length, &OdometryScaleOptions::max_correction}) {
    OdometryScaleOptions b;
    b.*bad = -1.0;
    EXPECT_THROW(b.validate(), std::invalid_argument);
  }
  OdometryScaleOptions big;
  big.max_correction = 0.6;
  EXPECT_THROW(OdometryScaleEstimator{big}, std::invalid_argument);
}
