// The pose checker finds exactly the poses whose errors were put there by construction.
#include <gtest/gtest.h>

#include <limits>

#include "edgeloc/core/pose_check.h"
#include "test_util.h"

using namespace edgeloc;

namespace {

using edgeloc::test::kInf;

PoseChecker makeRun(const PoseCheckOptions& o, double offset_at_5s, double cov_sigma) {
  PoseChecker c(o);
  for (int i = 0; i <= 100; ++i) c.addTruth(i * 0.1, Pose2(0.15 * i * 0.1, 0.0, 0.0));
  for (int i = 1; i < 10; ++i) {
    const double t = i + 0.05;  // between truth stamps: interpolated
    Pose2 p(0.15 * t, 0.0, 0.0);
    if (i == 5) p.y += offset_at_5s;
    c.addEstimate(t, p, Eigen::Matrix3d::Identity() * cov_sigma * cov_sigma);
  }
  return c;
}
}  // namespace

TEST(PoseCheck, ExactEstimatesPass) {
  PoseCheckOptions o;
  const auto r = makeRun(o, 0.0, 0.02).check();
  EXPECT_EQ(r.checked, 9u);
  EXPECT_TRUE(r.ok(o));
  EXPECT_NEAR(r.max_position_error, 0.0, 1e-12);
}

TEST(PoseCheck, OneBadPoseIsFoundAndNamed) {
  PoseCheckOptions o;
  const auto r = makeRun(o, 0.2, 0.02).check();
  EXPECT_EQ(r.position_failures, 1u);
  EXPECT_EQ(r.covariance_failures, 1u);
  EXPECT_NEAR(r.max_position_error, 0.2, 1e-9);
  EXPECT_FALSE(r.ok(o));
  ASSERT_FALSE(r.messages.empty());
  EXPECT_NE(r.messages[0].find("t=5.05"), std::string::npos);
}

TEST(PoseCheck, OverconfidentCovarianceFails) {
  PoseCheckOptions o;
  o.covariance_floor = 0.0;
  // 5 cm error passes the 10 cm bound but lies 5 sigma outside a 1 cm covariance.
  const auto r = makeRun(o, 0.05, 0.01).check();
  EXPECT_EQ(r.position_failures, 0u);
  EXPECT_EQ(r.covariance_failures, 1u);
  // The same error with an honest 3 cm sigma passes.
  EXPECT_TRUE(makeRun(o, 0.05, 0.03).check().ok(o));
}

TEST(PoseCheck, TooFewPosesAndSettleTime) {
  PoseCheckOptions o;
  o.min_poses = 20;
  EXPECT_FALSE(makeRun(o, 0.0, 0.02).check().ok(o));
  PoseCheckOptions s;
  s.settle_time = 4.5;  // the bad pose at 5.05 s is 4 s after the first: skipped
  const auto r = makeRun(s, 0.5, 0.02).check();
  EXPECT_EQ(r.checked, 4u);
  EXPECT_EQ(r.position_failures, 0u);
  s.settle_time = 4.0;
  EXPECT_EQ(makeRun(s, 0.5, 0.02).check().position_failures, 1u);
  s.settle_time = 4.1;
  EXPECT_EQ(makeRun(s, 0.5, 0.02).check().position_failures, 0u);
}

TEST(PoseCheck, ExcusedWindowSkipsOnlyItsPoses) {
  PoseCheckOptions o;
  o.excuse_start = 5.0;  // truth starts at 0: the bad pose at 5.05 s lies inside [5, 5.5)
  o.excuse_duration = 0.5;
  auto r = makeRun(o, 0.5, 0.02).check();
  EXPECT_EQ(r.excused, 1u);
  EXPECT_EQ(r.checked, 8u);
  EXPECT_TRUE(r.ok(o));
  o.excuse_start = 5.06;  // just after it: checked and failing
  r = makeRun(o, 0.5, 0.02).check();
  EXPECT_EQ(r.excused, 0u);
  EXPECT_EQ(r.position_failures, 1u);
  o.excuse_duration = -1.0;
  EXPECT_THROW(PoseChecker{o}, std::invalid_argument);
}

TEST(PoseCheck, RejectsBadOptions) {
  PoseCheckOptions o;
  o.sigma_factor = 0;
  EXPECT_THROW(PoseChecker{o}, std::invalid_argument);
}

// The oracle must not pass what it cannot compare: every comparison with NaN is false, so a NaN
// position, heading or covariance used to count as no failure at all.
namespace {
PoseCheckResult runWithBadPose(const Pose2& bad, const Eigen::Matrix3d& cov,
                               const PoseCheckOptions& o = {}) {
  PoseChecker c = makeRun(o, 0.0, 0.02);
  c.addEstimate(5.55, bad, cov);
  return c.check();
}
const Eigen::Matrix3d kCov = Eigen::Matrix3d::Identity() * 0.02 * 0.02;
const double kNan = std::numeric_limits<double>::quiet_NaN();
}  // namespace

TEST(PoseCheck, NonFinitePositionFails) {
  PoseCheckOptions o;
  for (const Pose2& p :
       {Pose2(kNan, 0, 0), Pose2(0.8325, kNan, 0), Pose2(kInf, 0, 0), Pose2(0.8325, -kInf, 0)}) {
    const auto r = runWithBadPose(p, kCov, o);
    EXPECT_EQ(r.invalid_estimates, 1u);
    EXPECT_FALSE(r.ok(o));
    ASSERT_FALSE(r.messages.empty());
    EXPECT_NE(r.messages[0].find("non-finite position"), std::string::npos) << r.messages[0];
  }
}

TEST(PoseCheck, NonFiniteHeadingFails) {
  PoseCheckOptions o;
  const auto r = runWithBadPose(Pose2(0.8325, 0, kNan), kCov, o);
  EXPECT_EQ(r.invalid_estimates, 1u);
  EXPECT_FALSE(r.ok(o));
  EXPECT_NE(r.messages[0].find("non-finite heading"), std::string::npos) << r.messages[0];
}

TEST(PoseCheck, NonFiniteOrIndefiniteCovarianceFails) {
  PoseCheckOptions o;
  const Pose2 good(0.8325, 0, 0);  // exact truth at 5.55 s
  Eigen::Matrix3d nan_cov = kCov;
  nan_cov(0, 0) = kNan;
  Eigen::Matrix3d neg = kCov;
  neg(1, 1) = -0.01;  // a negative variance
  Eigen::Matrix3d neg_heading = kCov;
  neg_heading(2, 2) = -1e-4;
  Eigen::Matrix3d indefinite = kCov;  // correlation > 1: not positive definite
  indefinite(0, 1) = indefinite(1, 0) = 0.01;
  Eigen::Matrix3d asym = kCov;
  asym(0, 1) = 1e-4;
  for (const auto& cov :
       {nan_cov, neg, neg_heading, indefinite, asym, Eigen::Matrix3d(Eigen::Matrix3d::Zero()),
        Eigen::Matrix3d(Eigen::Matrix3d::Constant(kInf))}) {
    const auto r = runWithBadPose(good, cov, o);
    EXPECT_EQ(r.invalid_estimates, 1u) << cov;
    EXPECT_EQ(r.position_failures, 0u);
    EXPECT_FALSE(r.ok(o)) << cov;
  }
  // The same pose with an honest covariance passes.
  EXPECT_TRUE(runWithBadPose(good, kCov, o).ok(o));
  EXPECT_EQ(covarianceProblem(kCov), "");
  EXPECT_NE(covarianceProblem(neg).find("not positive definite"), std::string::npos);
}

TEST(PoseCheck, InvalidPoseIsNeverExcused) {
  PoseCheckOptions o;
  o.excuse_start = 5.0;
  o.excuse_duration = 1.0;  // 5.55 s lies in the window
  EXPECT_EQ(runWithBadPose(Pose2(kNan, kNan, kNan), kCov, o).invalid_estimates, 1u);
  PoseCheckOptions s;
  s.settle_time = 100;  // nothing is checked for error, yet a NaN still fails
  const auto r = runWithBadPose(Pose2(kNan, 0, 0), kCov, s);
  EXPECT_EQ(r.invalid_estimates, 1u);
  // Outside the truth's time span too.
  PoseChecker c = makeRun(o, 0.0, 0.02);
  c.addEstimate(50.0, Pose2(kNan, 0, 0), kCov);
  EXPECT_EQ(c.check().invalid_estimates, 1u);
}

TEST(PoseCheck, NonFiniteTruthFails) {
  PoseCheckOptions o;
  PoseChecker c = makeRun(o, 0.0, 0.02);
  c.addTruth(5.52, Pose2(kNan, 0, 0));
  const auto r = c.check();
  EXPECT_EQ(r.invalid_truth, 1u);
  EXPECT_EQ(r.position_failures, 0u);  // the NaN sample is not interpolated into the others
  EXPECT_FALSE(r.ok(o));
}

// Issue 13's late-start target: a pose far off with a tight sigma is a failure even inside the
// settle time and the excused window; the same error with a covering sigma is not.
TEST(PoseCheck, ConfidentlyWrongPoseFailsEvenWhenSettlingOrExcused) {
  PoseCheckOptions o;
  o.settle_time = 100.0;  // nothing is checked the usual way
  o.excuse_start = 0.0;
  o.excuse_duration = 100.0;
  o.min_poses = 0;
  o.confident_sigma = 0.3;
  o.max_confident_error = 0.3;
  auto r = makeRun(o, 3.1, 0.026).check();  // the 3.1 m off with sigma 2.6 cm
  EXPECT_EQ(r.confident_failures, 1u);
  EXPECT_FALSE(r.ok(o));
  ASSERT_FALSE(r.messages.empty());
  EXPECT_NE(r.messages[0].find("confidently wrong"), std::string::npos) << r.messages[0];
  r = makeRun(o, 3.1, 1.5).check();  // covering sigma: honest
  EXPECT_EQ(r.confident_failures, 0u);
  EXPECT_TRUE(r.ok(o));
  o.confident_sigma = 0.0;  // off by default
  EXPECT_EQ(makeRun(o, 3.1, 0.026).check().confident_failures, 0u);
  o.max_confident_error = 0.0;
  o.confident_sigma = 0.3;
  EXPECT_THROW(PoseChecker{o}, std::invalid_argument);
}
