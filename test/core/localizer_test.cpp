// The Localizer state machine: global localization on start, tracking with drifting odometry and
// the retroactive correction, heading-only correction, lost detection and recovery within two
// cycles after a 2 m kidnap, ambiguity in a symmetric corridor, options validation.
#include <gtest/gtest.h>

#include <random>

#include "edgeloc/core/localizer.h"

using namespace edgeloc;

namespace {
synthetic::ViewOptions wideView() {
  synthetic::ViewOptions vo;
  vo.fov = deg2rad(100);
  vo.max_range = 5.0;
  return vo;
}
MatureMap mature(const GlobalMap& map, const Pose2& truth, double stamp, std::mt19937& rng,
                 bool with_heading, const synthetic::ViewOptions& vo) {
  MatureMap m;
  m.stamp = stamp;
  m.maps_merged = 3;
  m.points = synthetic::view(map, truth, vo, rng);
  if (with_heading) {
    m.heading.valid = true;
    m.heading.stamp = stamp;
    m.heading.heading = wrapToManhattan(truth.theta + deg2rad(0.3));
    m.heading.variance = std::pow(deg2rad(0.5), 2);
  }
  return m;
}
double err(const Pose2& a, const Pose2& b) { return (a.translation() - b.translation()).norm(); }
}  // namespace

TEST(Localizer, GlobalOnStartThenTracksDriftingOdometry) {
  const GlobalMap map = synthetic::corridor(20.0, 2.4, 31);
  Localizer loc(map);
  std::mt19937 rng(1);
  const auto vo = wideView();
  // Drive along the corridor; odometry has a scale error and a heading bias.
  Pose2 truth(2.0, 1.1, 0.02), odom(0.0, 0.0, 0.0);
  int tracked = 0;
  for (int k = 0; k < 30; ++k) {
    const MatureMap m = mature(map, truth, k * 1.0, rng, k % 3 != 2, vo);
    const LocalizationResult r = loc.update(m, odom);
    if (k == 0) {
      EXPECT_TRUE(r.global_search_run);
      EXPECT_EQ(r.state, LocalizerState::Tracking) << r.message;
    }
    if (r.pose_valid && r.state == LocalizerState::Tracking) {
      ++tracked;
      EXPECT_LT(err(r.pose, truth), 0.08) << k << " " << r.message;
      EXPECT_LT(std::abs(angleDiff(r.pose.theta, truth.theta)), deg2rad(1.5)) << k;
      // The retroactive correction maps this odometry onto the pose.
      const Pose2 back = r.map_to_odom * odom;
      EXPECT_NEAR(back.x, r.pose.x, 1e-9);
      EXPECT_GE(r.covariance(0, 0), 0.0);
    }
    // Move 0.5 m; odometry measures 3 % more and turns 0.3 deg per step too much.
    const Pose2 step(0.5, 0.0, (k % 10 < 5 ? 0.01 : -0.01));
    truth = truth * step;
    odom = odom * Pose2(step.x * 1.03, 0.0, step.theta + deg2rad(0.3));
  }
  EXPECT_EQ(tracked, 30);
  EXPECT_EQ(loc.diagnostics().lost_events, 0u);
  EXPECT_EQ(loc.diagnostics().global_searches, 1u);
}

TEST(Localizer, KidnappedRecoveredWithinTwoCycles) {
  const GlobalMap map = synthetic::corridor(20.0, 2.4, 32);
  Localizer loc(map);
  std::mt19937 rng(2);
  const auto vo = wideView();
  Pose2 truth(3.0, 1.2, 0.0);
  const Pose2 odom(5.0, 5.0, 1.0);
  loc.setInitialPose(truth, Eigen::Matrix3d::Identity() * 0.01, odom);
  for (int k = 0; k < 3; ++k) {
    const auto r = loc.update(mature(map, truth, k, rng, true, vo), odom);
    ASSERT_EQ(r.state, LocalizerState::Tracking) << r.message;
    EXPECT_LT(err(r.pose, truth), 0.05);
  }
  // Carried 2 m without odometry.
  truth = Pose2(truth.x + 2.0, truth.y - 0.2, truth.theta);
  bool recovered = false;
  for (int k = 3; k < 5 && !recovered; ++k) {
    const auto r = loc.update(mature(map, truth, k, rng, true, vo), odom);
    recovered = r.pose_valid && r.state == LocalizerState::Tracking && err(r.pose, truth) < 0.1;
  }
  EXPECT_TRUE(recovered);
  EXPECT_GE(loc.diagnostics().lost_events, 1u);
  EXPECT_GE(loc.diagnostics().recoveries, 1u);
}

TEST(Localizer, HeadingOnlyWithoutEdges) {
  const GlobalMap map = synthetic::corridor(10.0, 2.4, 33);
  Localizer loc(map);
  loc.setInitialPose(Pose2(3, 1, deg2rad(4)), Eigen::Matrix3d::Identity() * 0.01);
  MatureMap m;
  m.stamp = 1.0;
  m.heading.valid = true;
  m.heading.heading = deg2rad(1.0);
  m.heading.variance = 1e-4;
  const auto r = loc.update(m, Pose2());
  EXPECT_TRUE(r.heading_only);
  EXPECT_TRUE(r.pose_valid);
  EXPECT_NEAR(r.pose.theta, deg2rad(1.0), 1e-12);
  EXPECT_NEAR(r.pose.x, 3.0, 1e-12);
  // The 90 deg ambiguity is resolved with the prediction: robot heading ~ 91 deg.
  Localizer loc2(map);
  loc2.setInitialPose(Pose2(3, 1, deg2rad(93)), Eigen::Matrix3d::Identity() * 0.01);
  EXPECT_NEAR(loc2.update(m, Pose2()).pose.theta, deg2rad(91.0), 1e-9);
  // A map axis offset shifts the Manhattan axes.
  LocalizerOptions o;
  o.map_axis_offset = deg2rad(10);
  Localizer loc3(map, o);
  loc3.setInitialPose(Pose2(3, 1, deg2rad(8)), Eigen::Matrix3d::Identity() * 0.01);
  EXPECT_NEAR(loc3.update(m, Pose2()).pose.theta, deg2rad(11.0), 1e-9);
  EXPECT_EQ(loc3.diagnostics().heading_only, 1u);
}

TEST(Localizer, SymmetricCorridorStaysAmbiguous) {
  const GlobalMap map = synthetic::corridor(12.0, 2.4, 8, true);
  Localizer loc(map);
  std::mt19937 rng(4);
  auto vo = wideView();
  vo.clutter = 0;
  vo.dropout = 0;
  Pose2 truth;
  ASSERT_TRUE(synthetic::randomPose(map, vo, rng, 6, &truth));
  const auto r = loc.update(mature(map, truth, 0.0, rng, false, vo), Pose2());
  EXPECT_TRUE(r.ambiguous);
  EXPECT_FALSE(r.pose_valid);
  EXPECT_EQ(r.state, LocalizerState::GlobalSearch);
  EXPECT_GE(r.hypotheses, 2);
  // Evidence over further cycles (hypotheses moved with odometry) cannot break the symmetry:
  // the localizer keeps both and never commits.
  Pose2 odom;
  for (int k = 1; k < 4; ++k) {
    const Pose2 step(0.3, 0.0, 0.0);
    const Pose2 next = truth * step;
    if (!map.crossesWall(truth.translation(), next.translation())) {
      truth = next;
      odom = odom * step;
    }
    const auto rk = loc.update(mature(map, truth, k, rng, false, vo), odom);
    EXPECT_TRUE(rk.ambiguous) << k;
    EXPECT_FALSE(rk.pose_valid) << k;
    EXPECT_EQ(rk.hypotheses, 2) << k;
  }
  EXPECT_EQ(loc.diagnostics().global_searches, 1u) << "the held hypotheses were followed";
}

TEST(Localizer, WaitsWithoutGlobalOnStartAndHonoursRequests) {
  const GlobalMap map = synthetic::corridor(15.0, 2.4, 34);
  LocalizerOptions o;
  o.global_on_start = false;
  Localizer loc(map, o);
  std::mt19937 rng(6);
  const auto vo = wideView();
  Pose2 truth;
  ASSERT_TRUE(synthetic::randomPose(map, vo, rng, 7, &truth));
  auto r = loc.update(mature(map, truth, 0.0, rng, true, vo), Pose2());
  EXPECT_EQ(r.state, LocalizerState::WaitingForInitialPose);
  EXPECT_FALSE(r.pose_valid);
  loc.requestGlobalLocalization();
  r = loc.update(mature(map, truth, 1.0, rng, true, vo), Pose2());
  EXPECT_EQ(r.state, LocalizerState::Tracking) << r.message;
  EXPECT_LT(err(r.pose, truth), 0.1);
}

TEST(Localizer, VagueInitialPoseIsSearched) {
  const GlobalMap map = synthetic::corridor(15.0, 2.4, 35);
  Localizer loc(map);
  std::mt19937 rng(7);
  const auto vo = wideView();
  Pose2 truth;
  ASSERT_TRUE(synthetic::randomPose(map, vo, rng, 7, &truth));
  loc.setInitialPose(Pose2(truth.x + 0.6, truth.y, truth.theta),
                     Eigen::Matrix3d::Identity() * 0.25);
  const auto r = loc.update(mature(map, truth, 0.0, rng, true, vo), Pose2());
  EXPECT_EQ(r.state, LocalizerState::Tracking) << r.message;
  EXPECT_LT(err(r.pose, truth), 0.1);
}

TEST(Localizer, ValidateNamesNestedField) {
  LocalizerOptions o;
  o.registration.window_xy = -1;
  try {
    Localizer loc(GlobalMap(), o);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("window_xy"), std::string::npos);
  }
  LocalizerOptions p;
  p.lost_score = 2;
  EXPECT_THROW(p.validate(), std::invalid_argument);
}
