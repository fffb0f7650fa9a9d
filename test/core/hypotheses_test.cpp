// HypothesisBank: adding and merging places, normalisation and pruning (the kept hypothesis is
// never dropped), posteriors, the covering covariance of a rivalry and the evidence weight.
#include <gtest/gtest.h>

#include <cmath>

#include "edgeloc/core/hypotheses.h"

using namespace edgeloc;

namespace {
PoseTracker at(double x, double y, double theta = 0.0) {
  return PoseTracker(Pose2(x, y, theta), Eigen::Matrix3d::Identity() * 1e-4, Pose2());
}
}  // namespace

TEST(HypothesisBank, AddMergesSamePlace) {
  HypothesisBank b;
  const auto a = b.add(at(1, 1), 0.0);
  EXPECT_EQ(b.add(at(1.1, 1.0), -3.0), a) << "within merge_distance: the same place";
  EXPECT_EQ(b.size(), 1u);
  const auto c = b.add(at(1, 1, deg2rad(90)), -3.0);
  EXPECT_NE(c, a) << "turned: another place";
  const auto d = b.add(at(5, 1), -2.0);
  EXPECT_EQ(b.size(), 3u);
  EXPECT_EQ(b.find(d), 2);
  EXPECT_EQ(b.best(), 0);
  EXPECT_EQ(b.find(12345), -1);
}

TEST(HypothesisBank, NormalizePrunesButKeepsTheCommittedOne) {
  HypothesisBankOptions o;
  o.max_hypotheses = 3;
  HypothesisBank b(o);
  const auto kept = b.add(at(0, 0), -20.0);  // far less likely than the others
  b.add(at(5, 0), 0.0);
  b.add(at(10, 0), -1.0);
  b.add(at(15, 0), -2.0);
  b.add(at(20, 0), -13.0);  // below -prune_log_ratio
  b.normalize(kept);
  EXPECT_EQ(b.size(), 3u);
  EXPECT_GE(b.find(kept), 0);
  double sum = 0.0;
  for (std::size_t i = 0; i < b.size(); ++i) sum += b.posterior(i);
  EXPECT_NEAR(sum, 1.0, 1e-12);
  EXPECT_NEAR(b.hypotheses()[b.best()].log_weight, 0.0, 1e-12);
  // Two hypotheses that converged to one place merge; their weights add.
  HypothesisBank m;
  const auto x = m.add(at(0, 0), 0.0);
  m.add(at(3, 0), 0.0);
  m.hypotheses()[1].track.reset(Pose2(0.05, 0, 0), Eigen::Matrix3d::Identity() * 1e-4, Pose2());
  m.normalize(x);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m.hypotheses()[0].id, x);
  // Non-finite weights (impossible places) go.
  HypothesisBank n;
  n.add(at(0, 0), 0.0);
  n.add(at(4, 0), -std::numeric_limits<double>::infinity());
  n.normalize(0);
  EXPECT_EQ(n.size(), 1u);
}

TEST(HypothesisBank, RivalryCoversEveryPlausibleRival) {
  HypothesisBank b;
  const auto me = b.add(at(0, 0), 0.0);
  b.add(at(3, 4), std::log(0.05));   // posterior about 5 %
  b.add(at(-8, 0), std::log(1e-4));  // negligible
  const Rivalry r = b.rivalry(me, 0.01);
  EXPECT_EQ(r.rivals, 1);
  EXPECT_NEAR(r.rival_distance, 5.0, 1e-12);
  EXPECT_GT(r.posterior, 0.9);
  const Eigen::Vector2d d(3, 4);
  const Eigen::Matrix2d C = r.covariance.topLeftCorner<2, 2>();
  EXPECT_LE(d.dot(C.inverse() * d), 1.0 + 1e-9) << "the rival lies within one sigma";
  // Alone, the rivalry is the hypothesis' own covariance.
  HypothesisBank one;
  const auto only = one.add(at(0, 0), 0.0);
  EXPECT_EQ(one.rivalry(only, 0.01).rivals, 0);
  EXPECT_NEAR(one.rivalry(only, 0.01).covariance(0, 0), 1e-4, 1e-12);
}

TEST(HypothesisBank, EvidenceWeightFollowsTravel) {
  HypothesisBank b;
  const auto& o = b.options();
  EXPECT_DOUBLE_EQ(b.evidenceWeight(Pose2()), o.min_evidence_weight);
  EXPECT_NEAR(b.evidenceWeight(Pose2(0.1, 0, 0)), 0.1 / o.evidence_distance, 1e-12);
  EXPECT_DOUBLE_EQ(b.evidenceWeight(Pose2(5, 0, 0)), 1.0);
  EXPECT_NEAR(b.evidenceWeight(Pose2(0, 0, deg2rad(6))), deg2rad(6) / o.evidence_turn, 1e-12);
  EXPECT_DOUBLE_EQ(b.evidenceWeight(Pose2(std::nan(""), 0, 0)), o.min_evidence_weight);
  HypothesisBankOptions bad;
  bad.kidnap_prior = 1.0;
  EXPECT_THROW(HypothesisBank{bad}, std::invalid_argument);
}
