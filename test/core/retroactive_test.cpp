// Retroactive pose update: map->odom = map_T_base(t) * inverse(odom_T_base(t)), exact.
#include <gtest/gtest.h>

#include <random>

#include "edgeloc/core/retroactive.h"

using namespace edgeloc;

TEST(Retroactive, CompositionExact) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> U(-5, 5), A(-3.1, 3.1);
  for (int i = 0; i < 100; ++i) {
    const Pose2 map_T_base(U(rng), U(rng), A(rng)), odom_T_base(U(rng), U(rng), A(rng));
    const Pose2 c = mapToOdom(map_T_base, odom_T_base);
    const Pose2 back = c * odom_T_base;
    EXPECT_NEAR(back.x, map_T_base.x, 1e-12);
    EXPECT_NEAR(back.y, map_T_base.y, 1e-12);
    EXPECT_NEAR(angleDiff(back.theta, map_T_base.theta), 0.0, 1e-12);
  }
}

TEST(Retroactive, CorrectionAppliesToLaterOdometry) {
  // Truth: odometry drifts by a fixed transform D (map_T_odom). A registration at t(n-1) finds
  // the true pose; later odometry composed with the correction gives the true pose later.
  const Pose2 D(0.4, -0.2, deg2rad(5));
  const Pose2 odom_then(3.0, 1.0, 0.3), odom_now(3.5, 1.2, 0.35);
  RetroactiveCorrection rc;
  EXPECT_FALSE(rc.valid());
  EXPECT_TRUE(rc.update(10.0, D * odom_then, odom_then));
  const Pose2 now = rc.mapToBase(odom_now), truth = D * odom_now;
  EXPECT_NEAR(now.x, truth.x, 1e-12);
  EXPECT_NEAR(now.y, truth.y, 1e-12);
  EXPECT_NEAR(angleDiff(now.theta, truth.theta), 0.0, 1e-12);
  EXPECT_FALSE(rc.update(9.0, Pose2(), Pose2())) << "an older correction is ignored";
  EXPECT_NEAR(rc.mapToOdom().x, D.x, 1e-12);
  EXPECT_DOUBLE_EQ(rc.stamp(), 10.0);
}
