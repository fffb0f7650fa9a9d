// The online heading offset: the tracked heading against the course over ground on straight
// stretches, weighted by their length, a prior of 0; stretches broken at turns, at a turning fix
// and by breakStretch; fixes beyond max_offset not used.
#include "edgeloc/core/heading_offset.h"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

using namespace edgeloc;

namespace {
// Drives `metres` straight from `truth` in steps of 0.1 m; the tracked heading is the truth's
// plus `offset`, the odometry's heading drifts by `drift` per metre (its path curves away), each
// registered position has Gaussian noise `sigma` [m].
void drive(HeadingOffsetEstimator& e, Pose2& truth, Pose2& odom, double metres, double offset,
           double drift, double sigma, std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, sigma);
  for (double d = 0.0; d < metres - 1e-9; d += 0.1) {
    truth = truth * Pose2(0.1, 0.0, 0.0);
    odom = odom * Pose2(0.1, 0.0, drift * 0.1);
    e.addFix(Pose2(truth.x + n(rng), truth.y + n(rng), truth.theta + offset), odom);
  }
}
}  // namespace

TEST(HeadingOffset, PriorUntilAStretchIsLongEnough) {
  HeadingOffsetEstimator e;
  EXPECT_DOUBLE_EQ(e.offset(), 0.0);
  e.addFix(Pose2(0, 0, 0.02), Pose2(0, 0, 0));
  e.addFix(Pose2(0.5, 0, 0.02), Pose2(0.5, 0, 0));  // shorter than min_stretch
  EXPECT_DOUBLE_EQ(e.offset(), 0.0);
  EXPECT_DOUBLE_EQ(e.support(), 0.0);
}

TEST(HeadingOffset, LearntFromTheCourseOverGroundWithADriftingOdometry) {
  std::mt19937 rng(5);
  for (const double offset : {deg2rad(0.5), deg2rad(-1.2)}) {
    // The odometry's heading drifts 0.2 deg a metre: the rotation odom -> map changes along the
    // stretch, and the travel-weighted mean of the headings follows it as the chord does.
    for (const double drift : {0.0, deg2rad(0.2)}) {
      HeadingOffsetEstimator e;
      Pose2 truth(3.0, -1.0, 1.2), odom(0.5, 0.2, -0.4);
      drive(e, truth, odom, 12.0, offset, drift, 0.01, rng);
      const double w = 12.0 * 12.0 / (9.0 + 12.0 * 12.0);
      // 1 cm of registration noise at 12 m: 0.07 deg of course.
      EXPECT_NEAR(e.offset(), w * offset, deg2rad(0.15)) << offset << " " << drift;
      EXPECT_NEAR(e.support(), 11.9, 0.05);
      // A U-turn starts a new stretch (the odometry turns 180 deg in one step); driving back
      // adds to it.
      truth = truth * Pose2(0.0, 0.0, kPi);
      odom = odom * Pose2(0.0, 0.0, kPi);
      e.addFix(Pose2(truth.x, truth.y, truth.theta + offset), odom);
      drive(e, truth, odom, 12.0, offset, drift, 0.01, rng);
      const double w2 = 2 * 144.0 / (9.0 + 2 * 144.0);
      EXPECT_NEAR(e.offset(), w2 * offset, deg2rad(0.12)) << offset << " " << drift;
    }
  }
}

TEST(HeadingOffset, AConstantRegistrationOffsetCancelsAndSidewaysJumpsAreNotUsed) {
  HeadingOffsetEstimator e;
  // Registrations 3 cm to the left all along (a map bias), the heading as tracked is right.
  e.addFix(Pose2(0.0, 0.03, 0.0), Pose2(0.0, 0.0, 0.0));
  e.addFix(Pose2(5.0, 0.03, 0.0), Pose2(5.0, 0.0, 0.0));
  EXPECT_NEAR(e.offset(), 0.0, 1e-12);
  EXPECT_NEAR(e.support(), 5.0, 1e-12);
  // A registration 40 cm sideways after 5.5 m (another door): 4.2 deg of course, beyond
  // max_offset: not this fix; the stretch keeps the last good one.
  e.addFix(Pose2(5.5, 0.43, 0.0), Pose2(5.5, 0.0, 0.0));
  EXPECT_NEAR(e.offset(), 0.0, 1e-12);
  EXPECT_NEAR(e.support(), 5.0, 1e-12);
}

TEST(HeadingOffset, ATurningFixEndsTheStretchBeforeIt) {
  // The base begins to turn: its fix registers 9 cm aside (the mature map fused across the
  // turn); the stretch ends before it, and the turn's fixes start nothing.
  HeadingOffsetEstimator e;
  for (int k = 0; k <= 60; ++k) e.addFix(Pose2(0.1 * k, 0.0, 0.0), Pose2(0.1 * k, 0.0, 0.0));
  EXPECT_NEAR(e.offset(), 0.0, 1e-12);
  e.addFix(Pose2(6.1, 0.09, deg2rad(1.6)), Pose2(6.1, 0.0, deg2rad(1.6)));
  e.addFix(Pose2(6.1, 0.09, deg2rad(3.2)), Pose2(6.1, 0.0, deg2rad(3.2)));
  EXPECT_NEAR(e.offset(), 0.0, 1e-12);
  EXPECT_NEAR(e.support(), 6.0, 1e-9);
  // Straight again: a new stretch from the first fix after the turn.
  for (int k = 0; k <= 30; ++k)
    e.addFix(Pose2(6.1 + 0.1 * k, 0.09, deg2rad(3.2)), Pose2(6.1 + 0.1 * k, 0.0, deg2rad(3.2)));
  EXPECT_NEAR(e.support(), 9.0, 1e-9);
  EXPECT_NEAR(e.offset(), 0.0, 1e-9);
}

TEST(HeadingOffset, BreakStretchClampDisabledAndValidated) {
  HeadingOffsetEstimator e;
  e.addFix(Pose2(0, 0, 0), Pose2(0, 0, 0));
  e.breakStretch();  // a kidnap between them is not a stretch
  e.addFix(Pose2(10.0, 0, 0), Pose2(3.0, 0, 0));
  EXPECT_DOUBLE_EQ(e.support(), 0.0);
  HeadingOffsetOptions tight;
  tight.max_offset = deg2rad(1.0);
  tight.prior_length = 0.1;
  HeadingOffsetEstimator c(tight);
  c.addFix(Pose2(0, 0, deg2rad(0.9)), Pose2(0, 0, 0));
  c.addFix(Pose2(9.0, 0, deg2rad(0.9)), Pose2(9.0, 0, 0));
  EXPECT_NEAR(c.offset(), deg2rad(0.9), 1e-3);
  EXPECT_LE(c.offset(), deg2rad(1.0));
  HeadingOffsetOptions o;
  o.enabled = false;
  HeadingOffsetEstimator off(o);
  off.addFix(Pose2(0, 0, 0.01), Pose2(0, 0, 0));
  off.addFix(Pose2(9.0, 0, 0.01), Pose2(9.0, 0, 0));
  EXPECT_DOUBLE_EQ(off.offset(), 0.0);
  EXPECT_DOUBLE_EQ(off.support(), 0.0);
  for (auto bad : {&HeadingOffsetOptions::min_stretch, &HeadingOffsetOptions::max_turn,
                   &HeadingOffsetOptions::max_turn_step, &HeadingOffsetOptions::prior_length,
                   &HeadingOffsetOptions::max_offset}) {
    HeadingOffsetOptions b;
    b.*bad = -1.0;
    EXPECT_THROW(b.validate(), std::invalid_argument);
  }
  HeadingOffsetOptions wide;
  wide.max_offset = deg2rad(45.0);
  EXPECT_THROW(HeadingOffsetEstimator{wide}, std::invalid_argument);
}
