// Integrity metrics (bench_integrity) on hand-made runs: a straight drive along x at 1 m/s with
// truth every 0.05 s and one localization cycle every 0.1 s.
#include "edgeloc/core/integrity_metrics.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace edgeloc;

namespace {

// Truth: x = t along the x axis for t in [0, T]; with a kidnap at tk the robot is carried dy.
Trajectory2 straightTruth(double T, double tk = -1.0, double dy = 0.0) {
  Trajectory2 t;
  for (int i = 0; i * 0.05 <= T + 1e-9; ++i) {
    const double s = i * 0.05;
    t.push_back({s, Pose2(s, (tk >= 0 && s >= tk) ? dy : 0.0, 0.0)});
  }
  return t;
}

IntegrityPose pose(double t, double x, double y, double theta, double sigma = 0.05,
                   double sigma_theta = 0.01) {
  IntegrityPose p;
  p.t = t;
  p.pose = Pose2(x, y, theta);
  p.covariance =
      Eigen::Vector3d(sigma * sigma, sigma * sigma, sigma_theta * sigma_theta).asDiagonal();
  p.has_map_to_odom = true;
  p.map_to_odom = Pose2(0, 0, 0);
  return p;
}

// A run tracking the truth exactly: cycles every 0.1 s from 0.1 to T.
void perfectRun(double T, std::vector<IntegrityCycle>* c, std::vector<IntegrityPose>* p) {
  for (int i = 1; i * 0.1 <= T + 1e-9; ++i) {
    const double t = i * 0.1;
    c->push_back({t, "tracking", "tracking"});
    p->push_back(pose(t, t, 0.0, 0.0));
  }
}

}  // namespace

TEST(IntegrityMetrics, PerfectRunIsClean) {
  std::vector<IntegrityCycle> c;
  std::vector<IntegrityPose> p;
  perfectRun(10.0, &c, &p);
  const IntegrityResult r = computeIntegrity(straightTruth(10.0), {}, c, p);
  EXPECT_EQ(r.cycles, 100u);
  EXPECT_EQ(r.poses_checked, 100u);
  EXPECT_NEAR(r.max_position_error, 0.0, 1e-9);
  EXPECT_EQ(r.wrong_pose_seconds, 0.0);
  EXPECT_EQ(r.commits + r.recoveries + r.switches, 0u);
  EXPECT_EQ(r.outside_sigma, 0u);
  EXPECT_EQ(r.lost_cycles, 0u);
  EXPECT_NEAR(r.time_to_first_fix, 0.1, 1e-9);
}

TEST(IntegrityMetrics, WrongPoseSecondsCountTrackingOnly) {
  std::vector<IntegrityCycle> c;
  std::vector<IntegrityPose> p;
  perfectRun(10.0, &c, &p);
  // Cycles 20..39 (t = 2.1 .. 4.0): 1 m off; the first ten say tracking, the next ten ambiguous.
  for (int i = 20; i < 40; ++i) {
    p[i].pose.y = 1.0;
    p[i].covariance(1, 1) = (i < 30) ? 0.0025 : 1.0;  // ambiguous: a covariance covering 1 m
    if (i >= 30) c[i].state = "ambiguous";
  }
  const IntegrityResult r = computeIntegrity(straightTruth(10.0), {}, c, p);
  EXPECT_NEAR(r.wrong_pose_seconds, 1.0, 1e-6);  // ten tracking cycles of 0.1 s
  EXPECT_EQ(r.ambiguous_cycles, 10u);
  EXPECT_EQ(r.lost_cycles, 20u);
  EXPECT_NEAR(r.max_position_error, 1.0, 1e-9);
  EXPECT_NEAR(r.max_position_error_tracking, 1.0, 1e-9);
  // The ambiguous poses are checked too; their 1 m sigma covers the 1 m error.
  EXPECT_EQ(r.outside_sigma_xy, 10u);
  EXPECT_NEAR(r.fraction_outside_sigma, 0.1, 1e-9);
  // Ambiguous -> tracking is a commit (onto the right pose here).
  ASSERT_EQ(r.commits, 1u);
  EXPECT_EQ(r.events[0].from_state, "ambiguous");
  EXPECT_FALSE(r.events[0].wrong);
  EXPECT_EQ(r.wrong_commits, 0u);
}

TEST(IntegrityMetrics, HeadingOutsideItsSigma) {
  std::vector<IntegrityCycle> c;
  std::vector<IntegrityPose> p;
  perfectRun(2.0, &c, &p);
  p[5].pose.theta = 0.1;  // 5.7 deg against a 0.01 rad sigma (+ 0.005 floor)
  const IntegrityResult r = computeIntegrity(straightTruth(2.0), {}, c, p);
  EXPECT_EQ(r.outside_sigma_theta, 1u);
  EXPECT_EQ(r.outside_sigma_xy, 0u);
  EXPECT_NEAR(r.max_heading_error, 0.1, 1e-9);
}

TEST(IntegrityMetrics, TruthKidnapDetected) {
  const Trajectory2 truth = straightTruth(10.0, 5.0, 2.0);
  const std::vector<double> k = detectTruthKidnaps(truth);
  ASSERT_EQ(k.size(), 1u);
  EXPECT_NEAR(k[0], 5.0, 1e-9);
  EXPECT_TRUE(detectTruthKidnaps(straightTruth(10.0)).empty());
  // A turn in place at 1 rad/s is motion, not a kidnap.
  Trajectory2 turn;
  for (int i = 0; i < 100; ++i) turn.push_back({i * 0.05, Pose2(0, 0, wrapAngle(i * 0.05))});
  EXPECT_TRUE(detectTruthKidnaps(turn).empty());
}

TEST(IntegrityMetrics, FalseKidnapAndWrongSwitch) {
  std::vector<IntegrityCycle> c;
  std::vector<IntegrityPose> p;
  perfectRun(10.0, &c, &p);
  // At t = 3 the localizer switches 6 m away (map -> odom jumps) with nothing having happened.
  for (std::size_t i = 29; i < p.size(); ++i) {
    p[i].pose.y = 6.0;
    p[i].map_to_odom = Pose2(0, 6.0, 0);
  }
  const IntegrityResult r = computeIntegrity(straightTruth(10.0), {}, c, p);
  ASSERT_EQ(r.switches, 1u);
  EXPECT_EQ(r.false_kidnaps, 1u);
  EXPECT_EQ(r.wrong_commits, 1u);
  EXPECT_NEAR(r.events[0].t, 3.0, 1e-9);
  EXPECT_NEAR(r.wrong_pose_seconds, 7.1, 1e-6);  // t = 3.0 .. 10.0, 71 cycles
}

TEST(IntegrityMetrics, SwitchAfterARealKidnapIsNoFalseKidnap) {
  const Trajectory2 truth = straightTruth(10.0, 5.0, 2.0);
  std::vector<IntegrityCycle> c;
  std::vector<IntegrityPose> p;
  perfectRun(10.0, &c, &p);
  // Tracking stays on y = 0 until t = 5.5, then the localizer switches (by its message only:
  // no map -> odom recorded) to the carried pose.
  for (std::size_t i = 0; i < p.size(); ++i) {
    p[i].has_map_to_odom = false;
    if (c[i].t > 5.45) p[i].pose.y = 2.0;
  }
  c[54].message = "kidnap detected: a pose 2 m away led over 5 cycles; switched to it";
  const IntegrityResult r = computeIntegrity(truth, detectTruthKidnaps(truth), c, p);
  ASSERT_EQ(r.switches, 1u);
  EXPECT_EQ(r.false_kidnaps, 0u);
  EXPECT_EQ(r.wrong_commits, 0u);
  EXPECT_NEAR(r.wrong_pose_seconds, 0.5, 1e-6);  // t = 5.0 .. 5.4 (five cycles)
  ASSERT_EQ(r.kidnap_recovery.size(), 1u);
  EXPECT_NEAR(r.kidnap_recovery[0], 0.5, 1e-6);
  // The five poses between the carry and the switch are outside their 3 sigma, and carried.
  EXPECT_EQ(r.outside_sigma, 5u);
  EXPECT_EQ(r.outside_sigma_carried, 5u);
  ASSERT_EQ(r.kidnap_cover.size(), 1u);
  EXPECT_NEAR(r.kidnap_cover[0], 0.5, 1e-6);
}

TEST(IntegrityMetrics, AnEnvelopeCoversACarryAndLaterFailuresAreNotCarried) {
  const Trajectory2 truth = straightTruth(10.0, 5.0, 2.0);
  std::vector<IntegrityCycle> c;
  std::vector<IntegrityPose> p;
  perfectRun(10.0, &c, &p);
  for (std::size_t i = 0; i < p.size(); ++i) {
    p[i].has_map_to_odom = false;
    const double t = c[i].t;
    if (t > 5.15 && t < 5.45) {  // ambiguous: the envelope covers the carried pose 2 m away
      c[i].state = "ambiguous";
      p[i].covariance(1, 1) = 4.0;
    }
    if (t > 5.45) p[i].pose.y = 2.0;
    if (t > 7.95 && t < 8.05) p[i].pose.y = 2.5;  // one pose 0.5 m off at 8 s: no carry
  }
  const IntegrityResult r = computeIntegrity(truth, detectTruthKidnaps(truth), c, p);
  ASSERT_EQ(r.kidnap_cover.size(), 1u);
  EXPECT_NEAR(r.kidnap_cover[0], 0.2, 1e-6);  // 5.0 and 5.1 uncovered, 5.2 in the envelope
  EXPECT_EQ(r.outside_sigma_carried, 2u);
  EXPECT_EQ(r.outside_sigma, 3u);
  IntegrityAggregate a;
  a.add(r);
  EXPECT_EQ(a.outside_sigma_carried, 2u);
  EXPECT_NEAR(a.fraction_outside_sigma_uncarried, 1.0 / static_cast<double>(r.poses_checked),
              1e-12);
  EXPECT_NEAR(a.max_kidnap_cover, 0.2, 1e-6);
}

TEST(IntegrityMetrics, WrongCommitAfterGlobalSearchAndRecoveryFromLost) {
  std::vector<IntegrityCycle> c;
  std::vector<IntegrityPose> p;
  perfectRun(6.0, &c, &p);
  // Global search for the first second (no poses), then a commit 3 m off, lost at t = 3 for a
  // second, recovered onto the truth.
  std::vector<IntegrityPose> q;
  for (std::size_t i = 0; i < c.size(); ++i) {
    const double t = c[i].t;
    if (t < 1.05) {
      c[i].state = "global_search";
      continue;
    }
    if (t > 2.95 && t < 4.05) c[i].state = "lost";
    if (t < 4.05) p[i].pose.x += 3.0;
    q.push_back(p[i]);
  }
  const IntegrityResult r = computeIntegrity(straightTruth(6.0), {}, c, q);
  EXPECT_EQ(r.commits, 1u);
  EXPECT_EQ(r.recoveries, 1u);
  EXPECT_EQ(r.wrong_commits, 1u);
  EXPECT_EQ(r.false_kidnaps, 0u);
  EXPECT_EQ(r.lost_state_cycles, 11u);
  EXPECT_NEAR(r.wrong_pose_seconds, 1.9, 1e-6);  // tracking 3 m off from t = 1.1 to 2.9
  EXPECT_NEAR(r.time_to_first_fix, 4.1, 1e-6);
}

TEST(IntegrityMetrics, HeadingCorrectionFarFromTheOriginIsNoSwitch) {
  // 20 m from the map origin a 2 deg correction of map -> odom moves the origin's image by
  // 0.7 m, but the robot's pose by nothing: no switch.
  Trajectory2 truth;
  for (int i = 0; i <= 40; ++i) truth.push_back({i * 0.05, Pose2(20.0, 0.0, 0.0)});
  std::vector<IntegrityCycle> c;
  std::vector<IntegrityPose> p;
  for (int i = 1; i <= 20; ++i) {
    c.push_back({i * 0.1, "tracking", "tracking"});
    IntegrityPose q = pose(i * 0.1, 20.0, 0.0, 0.0);
    // map -> odom rotated about the robot by 2 deg from cycle 10 on
    const double a = i >= 10 ? deg2rad(2.0) : 0.0;
    const Pose2 rot_about_robot = Pose2(20.0, 0.0, 0.0) * Pose2(0, 0, a) * Pose2(-20.0, 0.0, 0.0);
    q.map_to_odom = rot_about_robot;
    q.pose.theta = a;
    p.push_back(q);
  }
  const IntegrityResult r = computeIntegrity(truth, {}, c, p);
  EXPECT_EQ(r.switches, 0u);
}

TEST(IntegrityMetrics, AggregatePoolsRuns) {
  std::vector<IntegrityCycle> c;
  std::vector<IntegrityPose> p;
  perfectRun(2.0, &c, &p);
  std::vector<IntegrityPose> off = p;
  for (auto& q : off) q.pose.y = 0.1;
  IntegrityAggregate a;
  a.add(computeIntegrity(straightTruth(2.0), {}, c, p));
  a.add(computeIntegrity(straightTruth(2.0), {}, c, off));
  a.addFailure();
  EXPECT_EQ(a.runs, 3u);
  EXPECT_EQ(a.failed_runs, 1u);
  EXPECT_EQ(a.poses_checked, 40u);
  EXPECT_NEAR(a.mean_position_error, 0.05, 1e-9);
  EXPECT_NEAR(a.max_position_error, 0.1, 1e-9);
  EXPECT_TRUE(std::isnan(a.max_kidnap_recovery));
  EXPECT_NE(integrityJson(a).find("\"runs\": 3"), std::string::npos);
}

TEST(IntegrityMetrics, OptionsValidated) {
  IntegrityOptions o;
  o.wrong_pose_error = 0.0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  EXPECT_THROW(computeIntegrity({{0.0, Pose2()}}, {}, {}, {}), std::invalid_argument);
}

TEST(IntegrityMetrics, LostAndRecoveredWithinOneCycleIsARecovery) {
  std::vector<IntegrityCycle> c;
  std::vector<IntegrityPose> p;
  perfectRun(4.0, &c, &p);
  // Tracking 1 m off until t = 2, then "lost" and a widened search within the same cycle puts
  // the pose back (map -> odom jumps by 1.2 m): a recovery, not a (false) kidnap.
  for (std::size_t i = 0; i < p.size(); ++i)
    if (c[i].t < 1.95) {
      p[i].pose.y = 1.2;
      p[i].map_to_odom = Pose2(0, 1.2, 0);
    }
  c[19].message = "widened search found the pose";
  const IntegrityResult r = computeIntegrity(straightTruth(4.0), {}, c, p);
  EXPECT_EQ(r.switches, 0u);
  EXPECT_EQ(r.false_kidnaps, 0u);
  ASSERT_EQ(r.recoveries, 1u);
  EXPECT_NEAR(r.events[0].t, 2.0, 1e-9);
  EXPECT_EQ(r.wrong_commits, 0u);
  EXPECT_NE(integrityJson(r).find("\"kind\": \"recovery\""), std::string::npos);
}
