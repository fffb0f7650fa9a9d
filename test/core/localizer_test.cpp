// The Localizer state machine: global localization on start, tracking with drifting odometry and
// the retroactive correction, heading-only correction, the Kalman update with outlier gating, lost
// detection and recovery after a 2 m kidnap, ambiguity in a symmetric corridor, options validation.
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
    if (k == confirm) {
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
  EXPECT_GE(tracked, 30 - static_cast<int>(loc.options().global_confirm_cycles));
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
  // shifted view happens to score just above lost_score) restarts the count, so allow twice.
  bool recovered = false;
  // A global search's result is confirmed over global_confirm_cycles cycles before it commits.
  const int limit = 3 + 2 * static_cast<int>(loc.options().lost_after) +
                    static_cast<int>(loc.options().global_confirm_cycles);
  for (int k = 3; k < limit && !recovered; ++k) {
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
  // The same view registered 25 cm from a prediction certain to 1 mm is an outlier; after
  // max_outliers_in_row of them the prediction is no longer believed and the robot is lost,
  // which searches more widely and finds the truth.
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
  EXPECT_EQ(outliers, 3);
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
  // A heading that agrees with the prediction is used.
  MatureMap good = mature(map, truth, 10.0, rng, true, vo);
  EXPECT_TRUE(loc.update(good, odom).heading_used);
  EXPECT_EQ(loc.diagnostics().headings_refused, 5u);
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
  for (unsigned k = 0; k < o.global_confirm_cycles; ++k)
    r = loc.update(mature(map, truth, 1.0 + k, rng, true, vo), Pose2());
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

// The kidnap check in a weak view: the robot stands at `truth`; its view holds only a few of the
// edges seen from there plus edges that match the map at `other`, 4 m along the corridor (false
// edges that happen to line up with a place elsewhere). `other` then leads the true pose on every
// cycle but explains the view far worse than normal tracking does: not adopted. A real kidnap to
// `other` (the whole view from there) is still adopted after challenge_cycles cycles, and so is
// the weak one without the level test (challenge_min_level 0).
namespace {
struct KidnapRun {
  bool switched = false;
  int cycles_to_switch = -1;  ///< cycles after the challenger appeared
  double max_error_truth = 0.0;
  std::uint64_t held = 0;  ///< challengers that led challenge_cycles but were not adopted
  LocalizationResult last;
};
KidnapRun standAndChallenge(
    double min_level, int true_points, int other_points, int cycles,
    double max_incumbent = LocalizerOptions().challenge_max_incumbent_level) {
  const GlobalMap map = synthetic::corridor(20.0, 2.4, 41);
  LocalizerOptions o;
  o.challenge_min_level = min_level;
  o.challenge_max_incumbent_level = max_incumbent;
  // Isolate the kidnap check: the tracked pose is never declared lost, however badly it scores.
  o.lost_score = 0.0;
  o.lost_sharpness = 0.0;
  o.lost_after = 1000;
  o.detect_changes = false;
  Localizer loc(map, o);
  std::mt19937 rng(11);
  const auto vo = cleanView();
  const Pose2 truth(6.0, 1.2, 0.0), other(10.0, 1.2, 0.0), odom(1.0, 2.0, 0.3);
  loc.setInitialPose(truth, Eigen::Matrix3d::Identity() * 1e-4, odom);
  // Normal tracking establishes the score level.
  for (int k = 0; k < 30; ++k) {
    const auto r = loc.update(mature(map, truth, k, rng, true, vo), odom);
    EXPECT_FALSE(r.kidnap_detected) << k << " " << r.message;
  }
  EXPECT_GT(loc.scoreLevel(), 0.5);
  KidnapRun out;
  const unsigned challengers = loc.diagnostics().challengers;
  int since_challenger = -1;
  for (int k = 0; k < cycles; ++k) {
    MatureMap m = mature(map, truth, 30 + k, rng, true, vo);
    const MatureMap far = mature(map, other, 30 + k, rng, true, vo);
    // The first edges of each (shuffled) view; other_points < 0: all of the view from `other`.
    const int n_other = other_points < 0 ? static_cast<int>(far.points.size()) : other_points;
    EXPECT_GE(static_cast<int>(m.points.size()), true_points);
    EXPECT_GE(static_cast<int>(far.points.size()), n_other);
    m.points.resize(std::min<std::size_t>(m.points.size(), true_points));
    m.points.insert(m.points.end(), far.points.begin(),
                    far.points.begin() + std::min<std::size_t>(far.points.size(), n_other));
    out.last = loc.update(m, odom);
    if (since_challenger < 0 && loc.diagnostics().challengers > challengers) since_challenger = 0;
    if (since_challenger >= 0) ++since_challenger;
    if (out.last.kidnap_detected) {
      out.switched = true;
      out.cycles_to_switch = since_challenger;
      break;
    }
    out.max_error_truth = std::max(out.max_error_truth, err(out.last.pose, truth));
  }
  out.held = loc.diagnostics().held_challengers;
  return out;
}
}  // namespace

TEST(Localizer, WeakViewChallengerNotAdoptedStrongOneIs) {
  const LocalizerOptions defaults;
  ASSERT_GT(defaults.challenge_min_level, 0.0);
  const int n = static_cast<int>(defaults.challenge_cycles);
  // Weak view: 3 true edges and 4 that fit `other`: the tracked pose explains less than half of
  // the view, `other` a little more than half, neither anywhere near a normal view.
  const KidnapRun weak = standAndChallenge(defaults.challenge_min_level, 3, 4, 4 * n);
  EXPECT_FALSE(weak.switched) << weak.last.message;
  EXPECT_LT(weak.max_error_truth, 0.05);
  EXPECT_GE(weak.held, 1u) << "the weak challenger led on challenge_cycles cycles and was held";
  // Without the level test the same weak challenger wins (the false switch the rule prevents).
  const KidnapRun unguarded = standAndChallenge(0.0, 3, 4, 4 * n);
  EXPECT_TRUE(unguarded.switched) << unguarded.last.message;
  // A real kidnap: the whole view is the view from `other`; adopted as fast as before.
  const KidnapRun strong = standAndChallenge(defaults.challenge_min_level, 0, -1, 4 * n);
  ASSERT_TRUE(strong.switched) << strong.last.message;
  EXPECT_EQ(strong.held, 0u);
  EXPECT_EQ(strong.cycles_to_switch, n) << strong.last.message;
  EXPECT_LT(err(strong.last.pose, Pose2(10.0, 1.2, 0.0)), 0.05);
}

TEST(Localizer, ChallengerNotAdoptedWhileTheTrackedPoseStillExplainsTheView) {
  // The unguarded weak view above: the tracked pose keeps 3 true edges, well under the normal
  // level. A switch needs the tracked pose to have failed (challenge_max_incumbent_level): with
  // the bar below its score it is not adopted, with the bar at 1 (disabled) it is.
  const int n = static_cast<int>(LocalizerOptions().challenge_cycles);
  const KidnapRun strict = standAndChallenge(0.0, 3, 4, 4 * n, 0.05);
  EXPECT_FALSE(strict.switched) << strict.last.message;
  EXPECT_GE(strict.held, 1u);
  EXPECT_LT(strict.max_error_truth, 0.05);
  const KidnapRun off = standAndChallenge(0.0, 3, 4, 4 * n, 1.0);
  EXPECT_TRUE(off.switched) << off.last.message;
  // The real kidnap: the old pose explains nothing of the new view; adopted with the default.
  const KidnapRun strong = standAndChallenge(LocalizerOptions().challenge_min_level, 0, -1, 4 * n);
  EXPECT_TRUE(strong.switched) << strong.last.message;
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
  q.challenge_min_level = -0.1;
  EXPECT_THROW(q.validate(), std::invalid_argument);
  q = LocalizerOptions();
  q.score_level_cycles = 0;
  EXPECT_THROW(q.validate(), std::invalid_argument);
  q = LocalizerOptions();
  q.challenge_max_incumbent_level = -0.5;
  EXPECT_THROW(q.validate(), std::invalid_argument);
}
