// Trajectory evaluation on trajectories whose errors are known by construction.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>

#include "edgeloc/core/evaluation.h"

using namespace edgeloc;

namespace {

// Straight run along x from (1, 1) at 0.5 m/s for 46 s (23 m), truth at 10 Hz.
Trajectory2 straightTruth() {
  Trajectory2 t;
  for (int i = 0; i <= 460; ++i) t.push_back({0.1 * i, Pose2(1.0 + 0.05 * i, 1.0, 0.0)});
  return t;
}

Pose2 truthAt(double t) { return Pose2(1.0 + 0.5 * t, 1.0, 0.0); }

}  // namespace

TEST(Evaluation, ConstantOffsetGivesExactErrors) {
  Trajectory2 est;
  for (int i = 0; i <= 46; ++i) {
    const double t = i + 0.05;  // between truth samples: exercises the interpolation
    if (t > 46.0) break;
    Pose2 p = truthAt(t);
    p.y += 0.1;
    p.theta = deg2rad(1.0);
    est.push_back({t, p});
  }
  const EvaluationResult r = evaluateTrajectory(straightTruth(), {}, est);
  const auto& s = r.summary;
  EXPECT_EQ(s.cycles, 46u);
  EXPECT_EQ(s.skipped, 0u);
  EXPECT_NEAR(s.mean_position_error, 0.1, 1e-9);
  EXPECT_NEAR(s.rms_position_error, 0.1, 1e-9);
  EXPECT_NEAR(s.max_position_error, 0.1, 1e-9);
  EXPECT_NEAR(rad2deg(s.mean_heading_error), 1.0, 1e-9);
  EXPECT_NEAR(rad2deg(s.max_heading_error), 1.0, 1e-9);
  EXPECT_EQ(s.lost_cycles, 0u);
  EXPECT_NEAR(s.time_to_first_good_fix, 0.05, 1e-9);
  EXPECT_NEAR(s.distance_travelled, 0.5 * 45.05, 1e-9);
  EXPECT_TRUE(std::isnan(s.odometry_final_error));
  for (const auto& row : r.rows) {
    EXPECT_NEAR(row.truth.x, truthAt(row.t).x, 1e-9);
    EXPECT_FALSE(row.has_odometry);
  }
}

TEST(Evaluation, OdometryScaleDriftIsAlignedAndMeasured) {
  // Odometry with a 4 % scale error, in an odom frame rotated and moved arbitrarily.
  const Pose2 A(3.0, -2.0, 0.7);
  Trajectory2 odom;
  for (int i = 0; i <= 920; ++i) {
    const double t = 0.05 * i;
    odom.push_back({t, A * Pose2(1.04 * 0.5 * t, 0.0, 0.0)});
  }
  // The localizer holds a constant 5 cm error after a bad first 5 s (50 cm).
  Trajectory2 est;
  for (int i = 0; i <= 46; ++i) {
    Pose2 p = truthAt(i);
    p.x += i < 5 ? 0.5 : 0.05;
    est.push_back({static_cast<double>(i), p});
  }
  est.push_back({60.0, truthAt(46)});  // after the truth ends: skipped
  const EvaluationResult r = evaluateTrajectory(straightTruth(), odom, est);
  const auto& s = r.summary;
  EXPECT_EQ(s.cycles, 47u);
  EXPECT_EQ(s.skipped, 1u);
  EXPECT_EQ(s.lost_cycles, 5u);
  EXPECT_NEAR(s.time_to_first_good_fix, 5.0, 1e-9);
  EXPECT_NEAR(s.max_position_error, 0.5, 1e-9);
  EXPECT_NEAR(s.mean_position_error, (5 * 0.5 + 42 * 0.05) / 47.0, 1e-9);
  EXPECT_NEAR(s.rms_position_error, std::sqrt((5 * 0.25 + 42 * 0.0025) / 47.0), 1e-9);
  // Aligned odometry: x = 1 + 0.52 t, so its error is 0.02 t: 0.92 m after 23 m.
  EXPECT_NEAR(s.odometry_final_error, 0.92, 1e-6);
  EXPECT_NEAR(s.odometry_max_error, 0.92, 1e-6);
  for (const auto& row : r.rows) {
    ASSERT_TRUE(row.has_odometry);
    EXPECT_NEAR(row.odometry_position_error, 0.02 * row.t, 1e-6);
    EXPECT_NEAR(row.odometry_heading_error, 0.0, 1e-9);
    EXPECT_NEAR(row.odometry.y, 1.0, 1e-9);
  }
  // Table 4: one row every 2 m of travel (estimates every 0.5 m): 0, 2, ..., 22 m.
  ASSERT_EQ(r.table.size(), 12u);
  for (std::size_t k = 0; k < r.table.size(); ++k) {
    EXPECT_NEAR(r.table[k].distance, 2.0 * k, 1e-9);
    EXPECT_NEAR(r.table[k].odometry_position_error, 0.02 * 4.0 * k, 1e-6);
  }
  const std::string table = formatEvaluationTable(r);
  EXPECT_NE(table.find("odometry error"), std::string::npos);
  EXPECT_NE(table.find("0.880"), std::string::npos);  // odometry error at 22 m

  const std::string json = evaluationJson(r);
  for (const char* key :
       {"\"mean_position_error_m\"", "\"rms_position_error_m\"", "\"max_position_error_m\"",
        "\"mean_heading_error_deg\"", "\"max_heading_error_deg\"", "\"odometry_final_error_m\"",
        "\"distance_travelled_m\"", "\"lost_cycles\": 5"})
    EXPECT_NE(json.find(key), std::string::npos) << key << " not in " << json;
  const std::string csv = evaluationCsv(r);
  EXPECT_EQ(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')), 48u);
}

TEST(Evaluation, OdometryAloneScoresItsDrift) {
  Trajectory2 odom;
  for (int i = 0; i <= 460; ++i) odom.push_back({0.1 * i, Pose2(0.98 * 0.05 * i, 0.0, 0.0)});
  const Trajectory2 aligned = alignOdometry(straightTruth(), odom);
  const EvaluationResult r = evaluateTrajectory(straightTruth(), odom, aligned);
  EXPECT_NEAR(r.summary.max_position_error, 0.02 * 23.0, 1e-6);
  EXPECT_NEAR(r.summary.odometry_final_error, 0.46, 1e-6);
  EXPECT_NEAR(r.summary.max_position_error, r.summary.odometry_max_error, 1e-9);
}

TEST(Evaluation, HeadingErrorWrapsAndTurnsCount) {
  // Turning in place (no travel) at pi - 0.01, estimate on the other side of the cut.
  Trajectory2 truth = {{0.0, Pose2(0, 0, kPi - 0.01)}, {1.0, Pose2(0, 0, kPi - 0.01)}};
  Trajectory2 est = {{0.5, Pose2(0, 0, -kPi + 0.01)}};
  const EvaluationResult r = evaluateTrajectory(truth, {}, est);
  EXPECT_NEAR(r.rows[0].heading_error, 0.02, 1e-9);
  EXPECT_NEAR(r.summary.distance_travelled, 0.0, 1e-12);
}

TEST(Evaluation, GapsAndBadInput) {
  Trajectory2 truth = {{0.0, Pose2(0, 0, 0)}, {1.0, Pose2(1, 0, 0)}, {5.0, Pose2(2, 0, 0)}};
  Trajectory2 est = {{0.5, Pose2(0.5, 0, 0)}, {3.0, Pose2(1.5, 0, 0)}};
  EvaluationOptions opt;
  opt.max_interpolation_gap = 1.5;
  const EvaluationResult r = evaluateTrajectory(truth, {}, est, opt);
  EXPECT_EQ(r.summary.cycles, 1u);
  EXPECT_EQ(r.summary.skipped, 1u);  // in the 4 s gap of the truth
  EXPECT_THROW(evaluateTrajectory({{0.0, Pose2()}}, {}, est), std::invalid_argument);
  Trajectory2 bad = truth;
  bad[1].pose.x = std::nan("");
  EXPECT_THROW(evaluateTrajectory(bad, {}, est), std::invalid_argument);
  opt.lost_threshold = -1;
  EXPECT_THROW(evaluateTrajectory(truth, {}, est, opt), std::invalid_argument);
  // Unsorted input is sorted; the result does not depend on the order.
  Trajectory2 shuffled = {truth[2], truth[0], truth[1]};
  EXPECT_NEAR(evaluateTrajectory(shuffled, {}, est).summary.mean_position_error,
              evaluateTrajectory(truth, {}, est).summary.mean_position_error, 1e-12);
}

// A run that published NaN poses or impossible covariances must fail the evaluation, not vanish
// from it (comparisons with NaN are false: the thresholds alone let such poses through).
TEST(Evaluation, NonFiniteEstimatesAreCountedAsInvalid) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  Trajectory2 est;
  for (int i = 1; i <= 10; ++i) est.push_back({i + 0.05, truthAt(i + 0.05)});
  const EvaluationResult good = evaluateTrajectory(straightTruth(), {}, est);
  EXPECT_TRUE(good.ok());
  EXPECT_EQ(good.summary.invalid_estimates, 0u);
  EXPECT_NE(evaluationJson(good).find("\"invalid_estimates\": 0"), std::string::npos);

  Trajectory2 bad = est;
  bad[2].pose.x = nan;
  bad[4].pose.theta = nan;
  bad[6].pose.y = inf;
  const EvaluationResult r = evaluateTrajectory(straightTruth(), {}, bad);
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.summary.invalid_estimates, 3u);
  EXPECT_EQ(r.summary.cycles, 7u);  // the valid ones are still compared
  EXPECT_NEAR(r.summary.max_position_error, 0.0, 1e-9);
  EXPECT_NE(r.summary.first_invalid.find("non-finite position"), std::string::npos)
      << r.summary.first_invalid;
  EXPECT_NE(evaluationJson(r).find("\"invalid_estimates\": 3"), std::string::npos);
  EXPECT_NE(formatEvaluationTable(r).find("INVALID: 3"), std::string::npos);
}

TEST(Evaluation, NonPositiveDefiniteCovarianceIsInvalid) {
  Trajectory2 est;
  for (int i = 1; i <= 10; ++i) {
    StampedPose2 s{i + 0.05, truthAt(i + 0.05)};
    s.has_covariance = true;
    s.covariance = Eigen::Matrix3d::Identity() * 1e-4;
    est.push_back(s);
  }
  EXPECT_TRUE(evaluateTrajectory(straightTruth(), {}, est).ok());
  est[1].covariance(0, 0) = -1e-4;                           // negative variance
  est[3].covariance(2, 2) = std::nan("");                    // NaN heading variance
  est[5].covariance(0, 1) = est[5].covariance(1, 0) = 0.01;  // correlation > 1
  est[7].covariance.setZero();                               // zero: not positive definite
  const EvaluationResult r = evaluateTrajectory(straightTruth(), {}, est);
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.summary.invalid_estimates, 4u);
  EXPECT_EQ(r.summary.cycles, 6u);
  EXPECT_NE(r.summary.first_invalid.find("positive definite"), std::string::npos)
      << r.summary.first_invalid;
}

TEST(Evaluation, LateralErrorIsAcrossTheTrueHeadingAndTheRegionIsReportedApart) {
  Trajectory2 est;
  for (int i = 0; i <= 46; ++i) {
    Pose2 p = truthAt(i);
    p.x += 0.3;                            // along the heading: not lateral
    p.y += i * 0.5 >= 10.0 ? 0.02 : 0.05;  // to the left: lateral
    est.push_back({double(i), p});
  }
  EvaluationOptions o;
  o.region = {11.0, 0.0, 30.0, 2.0};  // truth x >= 11: t >= 20
  const EvaluationResult r = evaluateTrajectory(straightTruth(), {}, est, o);
  const auto& s = r.summary;
  EXPECT_NEAR(s.max_lateral_error, 0.05, 1e-9);
  EXPECT_EQ(s.region_cycles, 27u);
  EXPECT_NEAR(s.region_max_lateral_error, 0.02, 1e-9);
  EXPECT_NEAR(s.region_mean_lateral_error, 0.02, 1e-9);
  EXPECT_NEAR(s.region_max_position_error, std::hypot(0.3, 0.02), 1e-9);
  EXPECT_NEAR(r.rows.front().lateral_error, 0.05, 1e-9);
  EXPECT_NE(evaluationJson(r).find("\"region_max_lateral_error_m\": 0.02"), std::string::npos);
  EXPECT_NE(evaluationCsv(r).find(",lateral_error\n"), std::string::npos);
  // Heading pi/2: the lateral axis is -x.
  Trajectory2 truth2, est2;
  for (int i = 0; i <= 10; ++i) {
    truth2.push_back({double(i), Pose2(1.0, double(i), kPi / 2)});
    est2.push_back({double(i), Pose2(1.1, double(i), kPi / 2)});
  }
  EXPECT_NEAR(evaluateTrajectory(truth2, {}, est2).rows[3].lateral_error, -0.1, 1e-9);
  // A malformed region is refused.
  o.region = {1.0, 2.0, 0.0, 3.0};
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o.region = {1.0, 2.0};
  EXPECT_THROW(o.validate(), std::invalid_argument);
}

TEST(Evaluation, CsvKeepsEpochStampsToTheMicrosecond) {
  Trajectory2 truth, est;
  const double t0 = 1700000000.0;
  for (int i = 0; i <= 10; ++i) truth.push_back({t0 + 0.1 * i, Pose2(0.1 * i, 0.0, 0.0)});
  est.push_back({t0 + 0.25, Pose2(0.025, 0.0, 0.0)});
  est.push_back({t0 + 0.75, Pose2(0.075, 0.0, 0.0)});
  const std::string csv = evaluationCsv(evaluateTrajectory(truth, {}, est));
  EXPECT_NE(csv.find("\n1700000000.250000,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\n1700000000.750000,"), std::string::npos) << csv;
}
