// The Localizer state machine: global localization on start, tracking with drifting odometry and
// the retroactive correction, heading-only correction, the Kalman update with outlier gating, lost
// detection and recovery after a 2 m kidnap, ambiguity in a symmetric corridor, options validation.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>

#include "edgeloc/core/localizer.h"
#include "edgeloc/core/synthetic_scenes.h"

using namespace edgeloc;

namespace {
using synthetic::wideView;
MatureMap mature(const GlobalMap& map, const Pose2& truth, double stamp, std::mt19937& rng,
                 bool with_heading, const synthetic::ViewOptions& vo) {
  MatureMap m = synthetic::matureView(map, truth, vo, rng, stamp);
  if (with_heading) synthetic::addHeading(m, truth);
  return m;
}
// The wide view without clutter or dropped edges.
synthetic::ViewOptions cleanView() {
  synthetic::ViewOptions vo = wideView();
  vo.clutter = 0;
  vo.dropout = 0.0;
  return vo;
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
    // The unique global result repeats on global_confirm_cycles cycles before it commits (one
    // more when the first view holds fewer than global_commit_points edges).
    const int confirm = static_cast<int>(loc.options().global_confirm_cycles);
    if (k == 0) {
      EXPECT_TRUE(r.global_search_run);
    }
    if (k < confirm - 1) {
      EXPECT_FALSE(r.pose_valid) << k << " " << r.message;
    }
    if (k == confirm + 1) {  // the look-alike check may hold the commit for a cycle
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
  EXPECT_GE(tracked, 30 - 1 - static_cast<int>(loc.options().global_confirm_cycles));
  EXPECT_EQ(loc.diagnostics().lost_events, 0u);
}

TEST(Localizer, KidnappedRecoveredWhenLost) {
  const GlobalMap map = synthetic::corridor(20.0, 2.4, 32);
  LocalizerOptions o;
  o.global_commit_points = 5;  // the robot stands and the synthetic view is all it gets
  Localizer loc(map, o);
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
  // Bad cycles (the view no longer fits) make it lost after lost_after of them in a row; the
  // widened or global search of that cycle finds the pose. A marginal cycle in between (the
  // shifted view happens to score just above lost_score) restarts the count, so allow three
  // times. The robot then drives on at 0.1 m a cycle: standing, one view of this corridor
  // rests on too few edges for a commit that must survive a map error (fault_tolerance).
  bool recovered = false;
  Pose2 od = odom;
  const int limit = 3 + 3 * static_cast<int>(loc.options().lost_after) + 30;
  for (int k = 3; k < limit && !recovered; ++k) {
    const auto r = loc.update(mature(map, truth, k, rng, true, vo), od);
    recovered = r.pose_valid && r.state == LocalizerState::Tracking && err(r.pose, truth) < 0.1;
    if (k >= 3 + static_cast<int>(loc.options().lost_after)) {
      truth = truth * Pose2(0.1, 0.0, 0.0);
      od = od * Pose2(0.1, 0.0, 0.0);
    }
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
  // Kalman update of theta: prior variance 0.01, observation variance 1e-4.
  const double gain = 0.01 / (0.01 + 1e-4);
  EXPECT_NEAR(r.pose.theta, deg2rad(4.0) + gain * deg2rad(1.0 - 4.0), 1e-12);
  // Published: the updated variance plus the systematic heading floor.
  EXPECT_NEAR(r.covariance(2, 2),
              (1.0 - gain) * 0.01 + std::pow(loc.options().covariance_floor_theta, 2), 1e-12);
  EXPECT_NEAR(r.pose.x, 3.0, 1e-12);
  // The 90 deg ambiguity is resolved with the prediction: robot heading ~ 91 deg.
  LocalizerOptions raw;
  raw.fuse_odometry = false;  // the observation taken as it is
  Localizer loc2(map, raw);
  loc2.setInitialPose(Pose2(3, 1, deg2rad(93)), Eigen::Matrix3d::Identity() * 0.01);
  EXPECT_NEAR(loc2.update(m, Pose2()).pose.theta, deg2rad(91.0), 1e-9);
  // A map axis offset shifts the Manhattan axes.
  LocalizerOptions o = raw;
  o.map_axis_offset = deg2rad(10);
  Localizer loc3(map, o);
  loc3.setInitialPose(Pose2(3, 1, deg2rad(8)), Eigen::Matrix3d::Identity() * 0.01);
  EXPECT_NEAR(loc3.update(m, Pose2()).pose.theta, deg2rad(11.0), 1e-9);
  EXPECT_EQ(loc3.diagnostics().heading_only, 1u);
  // A heading far outside the prediction's uncertainty is gated out: odometry only.
  Localizer loc4(map);
  loc4.setInitialPose(Pose2(3, 1, deg2rad(10)), Eigen::Matrix3d::Identity() * 1e-6);
  const auto r4 = loc4.update(m, Pose2());
  EXPECT_TRUE(r4.outlier);
  EXPECT_FALSE(r4.heading_only);
  EXPECT_NEAR(r4.pose.theta, deg2rad(10.0), 1e-12);
  EXPECT_EQ(loc4.diagnostics().outliers, 1u);
}

TEST(Localizer, RegistrationFusedWithOdometryAndOutliersGated) {
  const GlobalMap map = synthetic::corridor(20.0, 2.4, 34);
  std::mt19937 rng(6);
  const auto vo = cleanView();
  const Pose2 truth(6.0, 1.2, 0.0), odom(1.0, 2.0, 0.5);
  // A confident prior 10 cm off: the fused pose lies between prior and registration.
  Localizer loc(map);
  loc.setInitialPose(Pose2(6.1, 1.2, 0.0), Eigen::Matrix3d::Identity() * 1e-4, odom);
  const auto r = loc.update(mature(map, truth, 1.0, rng, true, vo), odom);
  ASSERT_TRUE(r.pose_valid) << r.message;
  EXPECT_FALSE(r.outlier) << r.innovation;
  EXPECT_LT(r.pose.x, 6.1);
  EXPECT_GT(r.pose.x, truth.x - 0.01);
  // The update shrinks the prior; the published covariance adds the systematic floor on top.
  const double floor2 = std::pow(loc.options().covariance_floor_xy, 2);
  EXPECT_LT(r.covariance(0, 0) - floor2, 1e-4);
  EXPECT_GE(r.covariance(0, 0), floor2);
  // The same view registered 25 cm from a prediction certain to 1 mm is an outlier; the
  // prediction is not believed for long: the truth is found within a few cycles.
  LocalizerOptions o;
  o.max_outliers_in_row = 3;
  Localizer loc2(map, o);
  loc2.setInitialPose(Pose2(6.25, 1.2, 0.0), Eigen::Matrix3d::Identity() * 1e-6, odom);
  int outliers = 0;
  LocalizationResult last;
  for (int k = 0; k < 6; ++k) {
    last = loc2.update(mature(map, truth, 1.0 + k, rng, true, vo), odom);
    outliers += last.outlier ? 1 : 0;
    if (err(last.pose, truth) < 0.05) break;
  }
  // Either the prediction is given up after max_outliers_in_row outliers (lost, then searched)
  // or the place found by the kidnap check after the first bad cycle wins first.
  EXPECT_GE(outliers, 1);
  EXPECT_LE(outliers, 3);
  EXPECT_LT(err(last.pose, truth), 0.05) << last.message;
  EXPECT_GE(loc2.diagnostics().lost_events, 1u);
}

TEST(Localizer, WrongVanishingPointHeadingRefusedWhileTracking) {
  // Clutter at another angle (a box at 8.7 deg filling the view) gives a confident but wrong
  // vanishing-point heading. While tracking, a heading that far from the prediction is not used
  // to fix theta: the registration stays on the true pose and the refusal is counted.
  const GlobalMap map = synthetic::corridor(20.0, 2.4, 35);
  std::mt19937 rng(9);
  const auto vo = cleanView();
  const Pose2 truth(6.0, 1.2, 0.0);
  Localizer loc(map);
  loc.setInitialPose(truth, Eigen::Matrix3d::Identity() * 1e-4);
  Pose2 odom;
  for (int k = 0; k < 5; ++k) {
    MatureMap m = mature(map, truth, 1.0 + k, rng, true, vo);
    m.heading.heading = deg2rad(-8.7);
    m.heading.variance = std::pow(deg2rad(0.3), 2);
    const auto r = loc.update(m, odom);
    ASSERT_TRUE(r.pose_valid) << r.message;
    EXPECT_FALSE(r.heading_used) << k;
    EXPECT_LT(std::abs(r.pose.theta - truth.theta), deg2rad(1.0)) << k << " " << r.message;
    EXPECT_LT(err(r.pose, truth), 0.05) << k << " " << r.message;
  }
  EXPECT_EQ(loc.diagnostics().headings_refused, 5u);
  // Consistent refusals, but the heading-free registration stays on the true heading: the
  // tracker's heading is not widened onto the clutter's.
  EXPECT_EQ(loc.diagnostics().heading_resets, 0u);
  // A heading that agrees with the prediction is used.
  MatureMap good = mature(map, truth, 10.0, rng, true, vo);
  EXPECT_TRUE(loc.update(good, odom).heading_used);
  EXPECT_EQ(loc.diagnostics().headings_refused, 5u);
}

TEST(Localizer, OdometryBumpHeadingRecoveredAndCovered) {
  // A bump turns the odometry by 5 deg that the base never turned: beyond the motion noise, so
  // the gate refuses the vanishing-point heading. After heading_reset_after consistent
  // refusals, corroborated by the heading-free registration, the tracker's heading is widened
  // and taken. Until then every published heading covers the error (3 sigma), and the pose is
  // never given up for another place.
  const GlobalMap map = synthetic::corridor(20.0, 2.4, 35);
  std::mt19937 rng(11);
  const auto vo = cleanView();
  for (const double bump_deg : {5.0, -4.0}) {
    Pose2 truth(4.0, 1.2, 0.0), odom;
    Localizer loc(map);
    loc.setInitialPose(truth, Eigen::Matrix3d::Identity() * 1e-4, odom);
    int after = -1;
    for (int k = 0; k < 25; ++k) {
      if (k == 5) odom = odom * Pose2(0.0, 0.0, deg2rad(bump_deg));
      const auto r = loc.update(mature(map, truth, 1.0 + 0.1 * k, rng, true, vo), odom);
      ASSERT_TRUE(r.pose_valid) << k << " " << r.message;
      EXPECT_EQ(r.state, LocalizerState::Tracking) << k << " " << r.message;
      const double dth = std::abs(angleDiff(r.pose.theta, truth.theta));
      EXPECT_LT(err(r.pose, truth), 0.1) << k << " " << r.message;
      EXPECT_LT(dth, 3.0 * std::sqrt(r.covariance(2, 2))) << k << " " << r.message;
      if (k >= 5 && after < 0 && dth < deg2rad(1.0)) after = k - 5;
      truth = truth * Pose2(0.05, 0.0, 0.0);
      odom = odom * Pose2(0.05, 0.0, 0.0);
    }
    EXPECT_GE(after, 0) << bump_deg;
    EXPECT_LE(after, static_cast<int>(loc.options().heading_reset_after) + 1) << bump_deg;
    EXPECT_EQ(loc.diagnostics().heading_resets, 1u) << bump_deg;
    EXPECT_EQ(loc.diagnostics().kidnaps, 0u) << bump_deg;
  }
  // Off: the heading is refused all along and crawls back through the registrations.
  LocalizerOptions off;
  off.heading_reset_after = 0;
  Localizer loc(map, off);
  Pose2 truth(4.0, 1.2, 0.0), odom;
  loc.setInitialPose(truth, Eigen::Matrix3d::Identity() * 1e-4, odom);
  for (int k = 0; k < 10; ++k) {
    if (k == 5) odom = odom * Pose2(0.0, 0.0, deg2rad(5.0));
    loc.update(mature(map, truth, 1.0 + 0.1 * k, rng, true, vo), odom);
  }
  EXPECT_EQ(loc.diagnostics().heading_resets, 0u);
  EXPECT_GE(loc.diagnostics().headings_refused, 4u);
}

namespace {
// A place tracked from `start` in a 20 m corridor, driven 5 cm a cycle at 10 Hz.
struct CorridorDrive {
  GlobalMap map = synthetic::corridor(20.0, 2.4, 35);
  std::mt19937 rng;
  synthetic::ViewOptions vo = cleanView();
  Pose2 truth, odom;
  double stamp = 1.0;
  Localizer loc{map};
  CorridorDrive(const Pose2& start, unsigned seed) : rng(seed), truth(start) {
    loc.setInitialPose(truth, Eigen::Matrix3d::Identity() * 1e-4, odom);
  }
  void step() {
    truth = truth * Pose2(0.05, 0.0, 0.0);
    odom = odom * Pose2(0.05, 0.0, 0.0);
    stamp += 0.1;
  }
  /// A full view (edges and the vanishing point) at the truth.
  LocalizationResult view() { return loc.update(mature(map, truth, stamp, rng, true, vo), odom); }
  /// A view without edges, with the vanishing point at the truth + `bias` of std `std` if
  /// `heading`.
  LocalizationResult blind(bool heading, double bias = 0.0, double std = deg2rad(0.5)) {
    MatureMap m;
    m.stamp = stamp;
    if (heading) synthetic::addHeading(m, truth, bias, std);
    return loc.update(m, odom);
  }
};
}  // namespace

TEST(Localizer, RefusedHeadingStaysCoveredThroughABlindStretch) {
  // A bump where the view has too few vertical edges: the vanishing point is refused once, then
  // neither edges nor a heading are seen for a while. Nothing can resolve the disagreement, so
  // every published heading keeps covering it until a view does.
  CorridorDrive d(Pose2(4.0, 1.2, 0.0), 13);
  for (int k = 0; k < 5; ++k, d.step()) d.view();
  d.odom = d.odom * Pose2(0.0, 0.0, deg2rad(5.0));
  for (int k = 0; k < 12; ++k, d.step()) {
    const auto r = d.blind(k == 0);  // the corridor's lines once, no edges
    ASSERT_TRUE(r.pose_valid) << k << " " << r.message;
    EXPECT_LT(std::abs(angleDiff(r.pose.theta, d.truth.theta)), 3.0 * std::sqrt(r.covariance(2, 2)))
        << k << " " << r.message;
  }
  // The view returns: the heading is recovered and the published heading tight again.
  LocalizationResult r;
  for (int k = 0; k < 8; ++k, d.step()) r = d.view();
  EXPECT_LT(std::abs(angleDiff(r.pose.theta, d.truth.theta)), deg2rad(1.0)) << r.message;
  EXPECT_LT(std::sqrt(r.covariance(2, 2)), deg2rad(1.5));
}

TEST(Localizer, WeakHeadingNearTheRefusedOneLeavesTheBumpCoveredInPositionToo) {
  // A 5 deg bump in a stretch without vertical edges: the vanishing point is refused, then a
  // weak one (few lines, 2 deg) near the refused heading passes the gate on its wide variance.
  // It sides with the bump, not with the prediction (nor with the clutter refused between them,
  // 10 deg the other way), so the question stays open. And driving 3 m on a heading 5 deg off
  // moves the base 26 cm across the corridor: every published position and heading stays
  // within 3 sigma of the truth until the edges return.
  CorridorDrive d(Pose2(3.0, 1.2, 0.0), 17);
  const auto covered = [&](const LocalizationResult& r, const std::string& what) {
    ASSERT_TRUE(r.pose_valid) << what << " " << r.message;
    const Eigen::Vector2d e = r.pose.translation() - d.truth.translation();
    const double d2 = e.dot(r.covariance.topLeftCorner<2, 2>().inverse() * e);
    EXPECT_LT(std::sqrt(d2), 3.0) << what << ": " << e.transpose() << " " << r.message;
    EXPECT_LT(std::abs(angleDiff(r.pose.theta, d.truth.theta)), 3.0 * std::sqrt(r.covariance(2, 2)))
        << what << " " << r.message;
  };
  for (int k = 0; k < 5; ++k, d.step()) d.view();
  d.odom = d.odom * Pose2(0.0, 0.0, deg2rad(5.0));
  double worst = 0.0;
  for (int k = 0; k < 60; ++k, d.step()) {
    LocalizationResult r;
    if (k == 0)
      r = d.blind(true);
    else if (k == 2)
      r = d.blind(true, deg2rad(15.0));  // clutter, refused too
    else if (k == 3)
      r = d.blind(true, 0.0, deg2rad(2.0));
    else
      r = d.blind(false);
    covered(r, "blind " + std::to_string(k));
    worst = std::max(worst, err(r.pose, d.truth));
  }
  EXPECT_GT(worst, 0.2);  // the case is what it claims: the drift is far beyond the floor
  // The edges return: the pose is recovered and the published covariance tight again.
  LocalizationResult r;
  Pose2 at;
  for (int k = 0; k < 10; ++k, d.step()) {
    r = d.view();
    covered(r, "view " + std::to_string(k));
    at = d.truth;
  }
  EXPECT_LT(err(r.pose, at), 0.05) << r.message;
  EXPECT_LT(std::abs(angleDiff(r.pose.theta, at.theta)), deg2rad(1.0)) << r.message;
  EXPECT_LT(std::sqrt(r.covariance(0, 0) + r.covariance(1, 1)), 0.1);
  EXPECT_LT(std::sqrt(r.covariance(2, 2)), deg2rad(1.5));
  EXPECT_EQ(d.loc.diagnostics().kidnaps, 0u);
}

TEST(Localizer, SymmetricCorridorStaysAmbiguous) {
  const GlobalMap map = synthetic::corridor(12.0, 2.4, 8, true);
  Localizer loc(map);
  std::mt19937 rng(4);
  const auto vo = cleanView();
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
  o.global_commit_points = 5;  // the robot stands and the synthetic view is all it gets
  Localizer loc(map, o);
  std::mt19937 rng(6);
  const auto vo = wideView();
  Pose2 truth;
  ASSERT_TRUE(synthetic::randomPose(map, vo, rng, 7, &truth));
  auto r = loc.update(mature(map, truth, 0.0, rng, true, vo), Pose2());
  EXPECT_EQ(r.state, LocalizerState::WaitingForInitialPose);
  EXPECT_FALSE(r.pose_valid);
  loc.requestGlobalLocalization();
  // The robot drives on (standing with a fixed head, one view of a few edges at a time is not
  // enough against the corridor's look-alikes): the search commits within a few metres.
  Pose2 odom;
  for (int k = 0; k < 20 && r.state != LocalizerState::Tracking; ++k) {
    const Pose2 step(0.3, 0.0, 0.0);
    if (!map.crossesWall(truth.translation(), (truth * step).translation())) {
      truth = truth * step;
      odom = odom * step;
    }
    r = loc.update(mature(map, truth, 1.0 + k, rng, true, vo), odom);
  }
  EXPECT_EQ(r.state, LocalizerState::Tracking) << r.message;
  EXPECT_LT(err(r.pose, truth), 0.1);
}

TEST(Localizer, VagueInitialPoseIsSearched) {
  const GlobalMap map = synthetic::corridor(15.0, 2.4, 35);
  LocalizerOptions o;
  o.global_commit_points = 5;  // the robot stands and the synthetic view is all it gets
  Localizer loc(map, o);
  std::mt19937 rng(7);
  const auto vo = wideView();
  Pose2 truth;
  ASSERT_TRUE(synthetic::randomPose(map, vo, rng, 7, &truth));
  loc.setInitialPose(Pose2(truth.x + 0.6, truth.y, truth.theta),
                     Eigen::Matrix3d::Identity() * 0.25);
  // The region the pose gives is searched; its most likely place is confirmed over
  // global_confirm_cycles cycles before it is published.
  LocalizationResult r;
  for (unsigned k = 0; k < loc.options().global_confirm_cycles; ++k) {
    r = loc.update(mature(map, truth, k, rng, true, vo), Pose2());
    if (k + 1 < loc.options().global_confirm_cycles) {
      EXPECT_FALSE(r.pose_valid) << r.message;
    }
  }
  EXPECT_EQ(r.state, LocalizerState::Tracking) << r.message;
  EXPECT_LT(err(r.pose, truth), 0.1);
}

// Places compared over time. The robot stands at `truth`; its view holds `true_points` of the
// edges seen from there plus `other_points` edges that match the map at `other`, 4 m along the
// corridor (false edges that happen to line up with a place elsewhere). A weak view of mixed
// evidence may make the state ambiguous, with a covariance that covers `other`, but a single
// kind of view repeated while standing is little evidence: no switch within 20 cycles. A real
// kidnap to `other` (the whole view from there) is adopted within a few cycles.
namespace {
struct KidnapRun {
  bool switched = false;
  int cycles_to_switch = -1;
  bool ever_ambiguous = false;
  double max_error_truth = 0.0;  ///< of published poses before any switch
  /// Published poses farther than 3 sigma (x, y) from the truth while it was at `truth`.
  int outside_3_sigma = 0;
  /// First cycle whose published pose covers `other` within 3 sigma (x, y), or switched to it.
  int cycles_to_cover = -1;
  LocalizationResult last;
};
KidnapRun standAndChallenge(int true_points, int other_points, int cycles,
                            bool view_change_evidence = true) {
  const GlobalMap map = synthetic::corridor(20.0, 2.4, 41);
  LocalizerOptions o;
  o.view_change_evidence = view_change_evidence;
  // Isolate the comparison of places: the tracked pose is never declared lost.
  o.lost_score = 0.0;
  o.lost_sharpness = 0.0;
  o.lost_after = 1000;
  o.detect_changes = false;
  Localizer loc(map, o);
  std::mt19937 rng(11);
  const auto vo = cleanView();
  const Pose2 truth(6.0, 1.2, 0.0), other(10.0, 1.2, 0.0), odom(1.0, 2.0, 0.3);
  loc.setInitialPose(truth, Eigen::Matrix3d::Identity() * 1e-4, odom);
  for (int k = 0; k < 30; ++k) {
    const auto r = loc.update(mature(map, truth, k, rng, true, vo), odom);
    EXPECT_FALSE(r.kidnap_detected) << k << " " << r.message;
    EXPECT_EQ(r.state, LocalizerState::Tracking) << k << " " << r.message;
  }
  KidnapRun out;
  for (int k = 0; k < cycles; ++k) {
    MatureMap m = mature(map, truth, 30 + k, rng, true, vo);
    const MatureMap far = mature(map, other, 30 + k, rng, true, vo);
    const int n_other = other_points < 0 ? static_cast<int>(far.points.size()) : other_points;
    EXPECT_GE(static_cast<int>(m.points.size()), true_points);
    EXPECT_GE(static_cast<int>(far.points.size()), n_other);
    m.points.resize(std::min<std::size_t>(m.points.size(), true_points));
    m.points.insert(m.points.end(), far.points.begin(),
                    far.points.begin() + std::min<std::size_t>(far.points.size(), n_other));
    out.last = loc.update(m, odom);
    out.ever_ambiguous |= out.last.state == LocalizerState::Ambiguous;
    if (out.last.kidnap_detected) {
      out.switched = true;
      out.cycles_to_switch = k + 1;
      if (out.cycles_to_cover < 0) out.cycles_to_cover = k + 1;
      break;
    }
    if (out.last.pose_valid) {
      const Eigen::Vector2d d = out.last.pose.translation() - truth.translation();
      const Eigen::Matrix2d C = out.last.covariance.topLeftCorner<2, 2>();
      out.max_error_truth = std::max(out.max_error_truth, d.norm());
      if (d.dot(C.inverse() * d) > 9.0) ++out.outside_3_sigma;
      const Eigen::Vector2d e = out.last.pose.translation() - other.translation();
      if (out.cycles_to_cover < 0 && e.dot(C.inverse() * e) <= 9.0) out.cycles_to_cover = k + 1;
    }
  }
  return out;
}
}  // namespace

TEST(Localizer, WeakMixedViewIsNoKidnapRealKidnapIs) {
  // Weak view: 3 true edges and 4 that fit `other`.
  const KidnapRun weak = standAndChallenge(3, 4, 20);
  EXPECT_FALSE(weak.switched) << weak.last.message;
  EXPECT_LT(weak.max_error_truth, 0.05);
  EXPECT_EQ(weak.outside_3_sigma, 0);
  // A real kidnap: the whole view is the view from `other`.
  const KidnapRun strong = standAndChallenge(0, -1, 40);
  ASSERT_TRUE(strong.switched) << strong.last.message;
  EXPECT_LE(strong.cycles_to_switch, 20) << strong.last.message;
  EXPECT_LT(err(strong.last.pose, Pose2(10.0, 1.2, 0.0)), 0.05);
}

TEST(Localizer, ACarryAtAStandstillCountsAsANewView) {
  // The robot stands and is carried 4 m (the whole view is the view from there); the odometry
  // does not move. Weighed as new images of the same view (min_evidence_weight), the carried-to
  // place needs many cycles to become plausible; weighed as the new view it is
  // (view_change_evidence), the published covariance covers it at once.
  const KidnapRun with = standAndChallenge(0, -1, 40, true);
  const KidnapRun without = standAndChallenge(0, -1, 40, false);
  ASSERT_GT(with.cycles_to_cover, 0) << with.last.message;
  EXPECT_LE(with.cycles_to_cover, 2) << with.last.message;
  ASSERT_TRUE(with.switched) << with.last.message;
  EXPECT_LT(err(with.last.pose, Pose2(10.0, 1.2, 0.0)), 0.05);
  EXPECT_TRUE(without.cycles_to_cover < 0 || without.cycles_to_cover > with.cycles_to_cover)
      << without.cycles_to_cover;
}

TEST(Localizer, RivalPlaceMakesStateAmbiguousWithCoveringCovariance) {
  // The point-symmetric corridor: tracked at `truth`, the 180 deg twin explains every view as
  // well. Once the kidnap check has found the twin and it has kept up, the state is ambiguous
  // and the published covariance covers the twin.
  const GlobalMap map = synthetic::corridor(12.0, 2.4, 8, true);
  LocalizerOptions o;
  o.hypotheses.kidnap_prior = 0.05;  // let the twin reach the ambiguity level within the test
  Localizer loc(map, o);
  std::mt19937 rng(4);
  const auto vo = cleanView();
  Pose2 truth;
  ASSERT_TRUE(synthetic::randomPose(map, vo, rng, 6, &truth));
  loc.setInitialPose(truth, Eigen::Matrix3d::Identity() * 1e-4);
  Pose2 odom;
  bool ambiguous = false;
  for (int k = 0; k < 40 && !ambiguous; ++k) {
    const auto r = loc.update(mature(map, truth, k, rng, false, vo), odom);
    ASSERT_TRUE(r.pose_valid) << r.message;
    EXPECT_LT(err(r.pose, truth), 0.1) << k << " " << r.message;
    if (r.state == LocalizerState::Ambiguous) {
      ambiguous = true;
      EXPECT_TRUE(r.ambiguous);
      EXPECT_GT(r.rival_distance, 1.0);
      EXPECT_GE(r.rival_posterior, o.ambiguous_posterior);
      // The twin lies within 1 sigma of the published pose along the line to it.
      const Pose2 twin(12.0 - truth.x, 2.4 - truth.y, wrapAngle(truth.theta + kPi));
      const Eigen::Vector2d d = twin.translation() - r.pose.translation();
      const Eigen::Matrix2d C = r.covariance.topLeftCorner<2, 2>();
      EXPECT_LT(d.dot(C.inverse() * d), 1.5) << d.transpose();
    }
  }
  EXPECT_TRUE(ambiguous);
}

TEST(Localizer, NonFiniteInitialPoseRefused) {
  const GlobalMap map = synthetic::corridor(10.0, 2.4, 33);
  Localizer loc(map);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(loc.setInitialPose(Pose2(nan, 1, 0), Eigen::Matrix3d::Identity()),
               std::invalid_argument);
  Eigen::Matrix3d bad = Eigen::Matrix3d::Identity();
  bad(1, 1) = -1.0;
  EXPECT_THROW(loc.setInitialPose(Pose2(2, 1, 0), bad), std::invalid_argument);
  bad(1, 1) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(loc.setInitialPose(Pose2(2, 1, 0), bad), std::invalid_argument);
  EXPECT_EQ(loc.state(), LocalizerState::WaitingForInitialPose);
}

TEST(Localizer, NonFiniteInputsNeverReachTheOutput) {
  const GlobalMap map = synthetic::corridor(20.0, 2.4, 36);
  Localizer loc(map);
  std::mt19937 rng(8);
  const auto vo = cleanView();
  const Pose2 truth(6.0, 1.2, 0.0);
  loc.setInitialPose(truth, Eigen::Matrix3d::Identity() * 1e-4);
  const double inf = std::numeric_limits<double>::infinity();
  ASSERT_TRUE(loc.update(mature(map, truth, 0.0, rng, true, vo), Pose2()).pose_valid);
  // Odometry with an infinite y: the cycle is refused, the state kept.
  const auto r = loc.update(mature(map, truth, 1.0, rng, true, vo), Pose2(0.0, inf, 0.0));
  EXPECT_FALSE(r.pose_valid);
  EXPECT_EQ(r.state, LocalizerState::Tracking);
  EXPECT_EQ(loc.diagnostics().refused_inputs, 1u);
  // A NaN point and a NaN heading are dropped; the rest of the view still localizes.
  MatureMap m = mature(map, truth, 2.0, rng, true, vo);
  FloorPoint bad;
  bad.p = Eigen::Vector2d(std::nan(""), 1.0);
  m.points.push_back(bad);
  m.heading.heading = std::nan("");
  const auto r2 = loc.update(m, Pose2());
  ASSERT_TRUE(r2.pose_valid) << r2.message;
  EXPECT_TRUE(std::isfinite(r2.pose.x) && std::isfinite(r2.pose.y) && std::isfinite(r2.pose.theta));
  EXPECT_TRUE(r2.covariance.allFinite());
  EXPECT_LT(err(r2.pose, truth), 0.05);
  EXPECT_EQ(loc.diagnostics().refused_inputs, 2u);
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
  LocalizerOptions q;
  q.switch_posterior = 0.0005;  // below ambiguous_posterior
  EXPECT_THROW(q.validate(), std::invalid_argument);
  q = LocalizerOptions();
  q.model.detection_probability = 1.0;
  try {
    q.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("detection_probability"), std::string::npos);
  }
  q = LocalizerOptions();
  q.hypotheses.kidnap_prior = 0.0;
  EXPECT_THROW(q.validate(), std::invalid_argument);
  q = LocalizerOptions();
  q.tracker.innovation_gate = -1;
  EXPECT_THROW(q.validate(), std::invalid_argument);
}

namespace {
// A point-symmetric corridor whose plan misses one real edge in view of the true place: the
// twin place, turned 180 deg, explains that edge with its own (mirrored) map edge at every
// view. Drives `cycles` steps of 0.1 m and returns the largest error of a pose published as
// tracking (0 when none), and whether it ever committed.
double twinWithOneMapError(unsigned fault_tolerance, int cycles, bool* committed) {
  const GlobalMap world = synthetic::corridor(12.0, 2.4, 8, true);
  std::mt19937 rng(11);
  const auto vo = cleanView();
  Pose2 truth;
  EXPECT_TRUE(synthetic::randomPose(world, vo, rng, 6, &truth));
  // The plan: the world without the edge nearest the view axis, 2.5 m or more ahead (it stays
  // in view longest as the robot drives on).
  GlobalMap plan = world;
  std::size_t drop = 0;
  double best = 1e9;
  for (std::size_t i = 0; i < world.edges.size(); ++i) {
    const Eigen::Vector2d q = truth.inverse() * world.edges[i].p;
    const double bearing = std::abs(std::atan2(q.y(), q.x()));
    if (q.x() > 2.5 && q.norm() < vo.max_range - 0.2 && bearing < best) {
      best = bearing;
      drop = i;
    }
  }
  plan.edges.erase(plan.edges.begin() + static_cast<std::ptrdiff_t>(drop));
  LocalizerOptions o;
  o.hypotheses.fault_tolerance = fault_tolerance;
  Localizer loc(plan, o);
  Pose2 odom;
  double worst = 0.0;
  *committed = false;
  for (int k = 0; k < cycles; ++k) {
    const auto r = loc.update(mature(world, truth, k, rng, true, vo), odom);
    if (r.pose_valid && r.state == LocalizerState::Tracking) {
      *committed = true;
      worst = std::max(worst, err(r.pose, truth));
    }
    const Pose2 step(0.1, 0.0, 0.0);
    const Pose2 next = truth * step;
    if (!world.crossesWall(truth.translation(), next.translation())) {
      truth = next;
      odom = odom * step;
    }
  }
  return worst;
}
}  // namespace

TEST(Localizer, TwinPlacesThatOnlyAMapErrorTellsApartAreNotCommitted) {
  bool committed = false;
  const double worst = twinWithOneMapError(1, 30, &committed);
  EXPECT_LT(worst, 0.3) << "tracking a pose that only the plan's error favoured";
  // Without fault tolerance the twin's match at the missing edge wins after a few views.
  bool plain_committed = false;
  const double plain = twinWithOneMapError(0, 30, &plain_committed);
  EXPECT_TRUE(plain_committed);
  EXPECT_GT(plain, 1.0) << "the scene no longer tests what it should";
}

namespace {
// The point-symmetric corridor, its two twin places seen alike from every pose, with a narrow
// search that reports only its best place (global.max_hypotheses 1): whether the localizer ever
// published a tracked pose, the most places it held, and the look-alikes it added.
struct LookalikeRun {
  bool committed = false;
  std::size_t most_held = 0;
  std::uint64_t added = 0;
};
LookalikeRun symmetricWithNarrowSearch(bool lookalike_check, int cycles) {
  const GlobalMap map = synthetic::corridor(12.0, 2.4, 8, true);
  std::mt19937 rng(11);
  const auto vo = cleanView();
  Pose2 truth;
  EXPECT_TRUE(synthetic::randomPose(map, vo, rng, 6, &truth));
  LocalizerOptions o;
  o.global.max_hypotheses = 1;
  o.lookalike_check = lookalike_check;
  Localizer loc(map, o);
  Pose2 odom;
  LookalikeRun run;
  for (int k = 0; k < cycles; ++k) {
    const auto r = loc.update(mature(map, truth, k, rng, true, vo), odom);
    run.committed |= r.pose_valid && r.state == LocalizerState::Tracking;
    run.most_held = std::max(run.most_held, loc.hypotheses().size());
    const Pose2 step(0.1, 0.0, 0.0);
    const Pose2 next = truth * step;
    if (!map.crossesWall(truth.translation(), next.translation())) {
      truth = next;
      odom = odom * step;
    }
  }
  run.added = loc.diagnostics().lookalikes_added;
  return run;
}
}  // namespace

TEST(Localizer, AViewsLookalikesAreWeighedBeforeACommit) {
  // Without the check the one place reported is committed to: half the time the twin.
  const LookalikeRun plain = symmetricWithNarrowSearch(false, 20);
  EXPECT_TRUE(plain.committed) << "the scene no longer tests what it should";
  EXPECT_EQ(plain.most_held, 1u) << "the scene no longer tests what it should";
  // With it, the twin is found before the commit and the two cannot be told apart: no commit.
  const LookalikeRun run = symmetricWithNarrowSearch(true, 20);
  EXPECT_GT(run.added, 0u);
  EXPECT_GE(run.most_held, 2u);
  EXPECT_FALSE(run.committed) << "committed to one of two places no view tells apart";
}

namespace {
// The floor-wall junctions of a corridor's side walls (y = 0 and y = width) from 0.8 to 3.5 m
// ahead of `truth`, in base_link, with `noise` [m] across each line.
std::vector<WallSegment> sideJunctions(const Pose2& truth, double width, std::mt19937& rng,
                                       double noise) {
  std::normal_distribution<double> n(0.0, noise);
  std::vector<WallSegment> out;
  const Pose2 inv = truth.inverse();
  for (double y : {0.0, width}) {
    const double off = n(rng);
    WallSegment w;
    w.a = inv * Eigen::Vector2d(truth.x + 0.8, y + off);
    w.b = inv * Eigen::Vector2d(truth.x + 3.5, y + off);
    w.normal = truth.rotation().transpose() * Eigen::Vector2d(0.0, y > 0.0 ? 1.0 : -1.0);
    w.sigma_normal = std::max(noise, 0.005);
    w.sigma_along = 0.15;
    out.push_back(w);
  }
  return out;
}
}  // namespace

TEST(Localizer, WallJunctionsHoldTheAcrossCorridorPositionWithoutVerticalEdges) {
  // A plain stretch: no vertical edge in view, odometry that slips 3 mm sideways per 10 cm.
  const GlobalMap map = synthetic::corridor(20.0, 2.4, 5);
  auto run = [&](bool walls) {
    LocalizerOptions o;
    o.model.use_walls = walls;
    o.kidnap_check = false;
    Localizer loc(map, o);
    std::mt19937 rng(3);
    Pose2 truth(2.0, 1.2, 0.0), odom;
    loc.setInitialPose(truth, Eigen::Matrix3d::Identity() * 1e-4, odom);
    double worst = 0.0, worst_sigma = 0.0;
    int used = 0;
    for (int k = 1; k <= 80; ++k) {
      truth = truth * Pose2(0.1, 0.0, 0.0);
      odom = odom * Pose2(0.1, 0.003, 0.0);
      MatureMap m;
      m.stamp = k * 0.5;
      synthetic::addHeading(m, truth);
      m.walls = sideJunctions(truth, 2.4, rng, 0.01);
      const LocalizationResult r = loc.update(m, odom);
      EXPECT_TRUE(r.pose_valid);
      used += r.walls_used;
      worst = std::max(worst, std::abs(r.pose.y - truth.y));
      worst_sigma =
          std::max(worst_sigma, std::abs(r.pose.y - truth.y) / std::sqrt(r.covariance(1, 1)));
    }
    return std::make_tuple(worst, worst_sigma, used);
  };
  const auto [with_err, with_sigmas, with_used] = run(true);
  const auto [without_err, without_sigmas, without_used] = run(false);
  EXPECT_GT(with_used, 80);
  EXPECT_EQ(without_used, 0);
  EXPECT_LT(with_err, 0.03);
  EXPECT_LT(with_sigmas, 3.0);  // and the covariance says so
  EXPECT_GT(without_err, 0.2);  // on odometry alone it drifts with the slip (24 cm)
}

namespace {
// A 12 m drive along a corridor in 5 cm steps, from a known pose: the odometry reports
// (1 + odom_over) times the distance, and the cameras see the base turned by camera_yaw (a head
// yaw calibration error: the vanishing point and the edges alike). `each(k, result, truth)` sees
// every cycle; returns the odometry scale and the heading offset the localizer ended with.
template <class Each>
std::pair<double, double> corridorDrive(const LocalizerOptions& o, double odom_over,
                                        double camera_yaw, unsigned seed, Each&& each) {
  const GlobalMap map = synthetic::corridor(20.0, 2.4, 36);
  Localizer loc(map, o);
  std::mt19937 rng(seed);
  const auto vo = cleanView();
  Pose2 truth(2.0, 1.2, 0.0), odom;
  loc.setInitialPose(truth, Eigen::Matrix3d::Identity() * 1e-4, odom);
  for (int k = 0; k < 240; ++k) {
    const Pose2 seen(truth.x, truth.y, truth.theta + camera_yaw);
    each(k, loc.update(mature(map, seen, 1.0 + 0.1 * k, rng, true, vo), odom), truth);
    truth = truth * Pose2(0.05, 0.0, 0.0);
    odom = odom * Pose2(0.05 * (1.0 + odom_over), 0.0, 0.0);
  }
  return {loc.odometryScale().scale(), loc.headingOffset().offset()};
}

// Mean along-track error (estimate ahead of the truth > 0) over the last half of the drive with
// an odometry that reports 2 % more than the base drove, and the scale the localizer ended with.
std::pair<double, double> alongTrackOnOverReportingOdometry(bool estimate) {
  LocalizerOptions o;
  o.odometry_scale.enabled = estimate;
  double sum = 0.0;
  int n = 0;
  const auto end =
      corridorDrive(o, 0.02, 0.0, 19, [&](int k, const LocalizationResult& r, const Pose2& truth) {
        if (k >= 120 && r.pose_valid) {
          sum += r.pose.x - truth.x;
          ++n;
        }
      });
  return {n > 0 ? sum / n : 1e9, end.first};
}
}  // namespace

TEST(Localizer, OdometryScaleLearntAndTheAlongTrackLeadRemoved) {
  // The prediction runs 2 % ahead each cycle and the registrations, weighted down for repeating
  // the last view's edges, pull it back only partly: the estimate leads the truth. With the
  // scale learnt from the registered displacement the lead goes.
  const auto [off, scale_off] = alongTrackOnOverReportingOdometry(false);
  const auto [on, scale_on] = alongTrackOnOverReportingOdometry(true);
  EXPECT_DOUBLE_EQ(scale_off, 1.0);
  EXPECT_NEAR(scale_on, 1.0 / 1.02, 0.004);
  EXPECT_GT(off, 0.005) << "the case shows the lead it is about";
  EXPECT_LT(std::abs(on), 0.5 * off) << on << " against " << off;
}

namespace {
// Mean signed heading error [rad] over the last half of the drive with the cameras turned by
// `yaw`, and the offset the localizer ended with; the worst heading error in its own sigmas too.
struct HeadingRun {
  double mean = 0.0, offset = 0.0, worst_sigmas = 0.0;
};
HeadingRun headingOnMiscalibratedHead(bool estimate, double yaw) {
  LocalizerOptions o;
  o.heading_offset.enabled = estimate;
  HeadingRun out;
  int n = 0;
  const auto end =
      corridorDrive(o, 0.0, yaw, 23, [&](int k, const LocalizationResult& r, const Pose2& truth) {
        if (k >= 120 && r.pose_valid) {
          const double e = angleDiff(r.pose.theta, truth.theta);
          out.mean += e;
          out.worst_sigmas =
              std::max(out.worst_sigmas, std::abs(e) / std::sqrt(r.covariance(2, 2)));
          ++n;
        }
      });
  out.mean = n > 0 ? out.mean / n : 1e9;
  out.offset = end.second;
  return out;
}
}  // namespace

TEST(Localizer, HeadsYawCalibrationErrorLearntFromTheCourseAndRemovedFromThePublishedHeading) {
  // The cameras see the base 0.6 deg turned: the vanishing point and the edges agree with each
  // other, the registrations place the base right, and the published heading is off by the
  // whole offset. The course over ground shows it.
  const double yaw = deg2rad(0.6);
  const HeadingRun off = headingOnMiscalibratedHead(false, yaw);
  const HeadingRun on = headingOnMiscalibratedHead(true, yaw);
  EXPECT_DOUBLE_EQ(off.offset, 0.0);
  // The tracked heading ends beyond the vanishing point's 0.6 deg (0.9 deg here): the prediction
  // drives the odometry on the turned heading, and the registrations (1 cm steps) that pull the
  // position back each cycle lean the filter's heading further. The offset learnt is the tracked
  // heading's against the course, so it covers both.
  EXPECT_GT(off.mean, 0.8 * yaw) << "the case shows the offset it is about";
  // One 12 m stretch against the 3 m prior: 144 / 153 of the offset, and 1 cm of registration
  // noise at 12 m.
  EXPECT_NEAR(on.offset, off.mean * 144.0 / 153.0, 0.2 * off.mean);
  EXPECT_LT(std::abs(on.mean), 0.3 * std::abs(off.mean)) << on.mean << " against " << off.mean;
  EXPECT_LT(on.worst_sigmas, 3.0);
}
