// HypothesisBank: adding and merging places, normalisation and pruning (the kept hypothesis is
// never dropped), posteriors, the covering covariance of a rivalry and the evidence weight.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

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

namespace {
// One view as the observation model books it: `gains` per point (edge index, gain; -1: not
// explained), `missed` expected edges that were not seen.
ViewEvaluation view(const std::vector<std::pair<int, double>>& gains,
                    const std::vector<int>& missed = {}) {
  ViewEvaluation v;
  v.points = static_cast<int>(gains.size());
  v.miss_term = std::log(0.5);
  for (const auto& [e, g] : gains) {
    v.point_edge.push_back(e);
    v.point_gain.push_back(g);
    v.log_likelihood += g;
    v.matched += e >= 0;
  }
  v.missed_edges = missed;
  v.log_likelihood += static_cast<double>(missed.size()) * v.miss_term;
  return v;
}
// Weighs `views` views of the same scene on every hypothesis, as the Localizer does.
void weigh(HypothesisBank& b, const std::vector<ViewEvaluation>& per_hypothesis, int views) {
  for (int k = 0; k < views; ++k) {
    for (std::size_t i = 0; i < b.size(); ++i) {
      b.hypotheses()[i].last = per_hypothesis[i];
      b.hypotheses()[i].log_weight += per_hypothesis[i].log_likelihood;
    }
    b.recordEvidence(1.0, true);
    b.normalize(0);
  }
}
}  // namespace

TEST(HypothesisBank, ALeadThatOneMapErrorExplainsIsNotTrusted) {
  // Twins: both places explain the same five points with their own map edges; the plan has one
  // more edge at place a (index 42) where the twin's plan misses it. Ten views of that.
  HypothesisBank b;
  const auto a = b.add(at(0, 0), 0.0);
  const auto t = b.add(at(6, 0, kPi), 0.0);
  const ViewEvaluation va = view({{1, 3}, {2, 3}, {3, 3}, {4, 3}, {5, 3}, {42, 3}});
  const ViewEvaluation vt = view({{11, 3}, {12, 3}, {13, 3}, {14, 3}, {15, 3}, {-1, 0}});
  weigh(b, {va, vt}, 10);
  const int ia = b.find(a);
  ASSERT_GE(b.find(t), 0);
  EXPECT_GT(b.posterior(ia), 1.0 - 1e-12) << "30 nats of lead: the plain posterior is sure";
  EXPECT_NEAR(b.faultMargin(a, t), 30.0, 1e-9) << "all of it on map edge 42";
  EXPECT_NEAR(b.robustPosterior(ia), 0.5, 1e-9) << "one map error explains it all";
  EXPECT_NEAR(b.faultMargin(t, a), 0.0, 1e-12);
  // Without fault tolerance the plain posterior decides.
  HypothesisBankOptions o;
  o.fault_tolerance = 0;
  HypothesisBank plain(o);
  plain.add(at(0, 0), 0.0);
  plain.add(at(6, 0, kPi), 0.0);
  weigh(plain, {va, vt}, 10);
  EXPECT_DOUBLE_EQ(plain.robustPosterior(0), plain.posterior(0));
}

TEST(HypothesisBank, ALeadOnTwoEdgesSurvivesOneMapError) {
  HypothesisBank b;
  const auto a = b.add(at(0, 0), 0.0);
  const auto t = b.add(at(6, 0, kPi), 0.0);
  // a explains two points (edges 7 and 8) that t cannot: 3 nats a view on each edge; t sees the
  // second behind a wall (-2.3 nats).
  weigh(b, {view({{1, 3}, {7, 3}, {8, 3}}), view({{11, 3}, {-1, 0}, {-1, -2.3}})}, 2);
  const int ia = b.find(a);
  ASSERT_GE(b.find(t), 0);
  EXPECT_NEAR(b.hypotheses()[ia].log_weight - b.hypotheses()[b.find(t)].log_weight, 16.6, 1e-9);
  // The wall term is no map-edge error: each edge books 3 nats a view.
  EXPECT_NEAR(b.faultMargin(a, t), 6.0, 1e-9);
  EXPECT_GT(b.robustPosterior(ia), 0.9999) << "10.6 nats remain after the worst map error";
  // Far behind even with the worst map error forgiven, the rival is dropped.
  weigh(b, {view({{1, 3}, {7, 3}, {8, 3}}), view({{11, 3}, {-1, 0}, {-1, -2.3}})}, 4);
  EXPECT_LT(b.find(t), 0);
}

TEST(HypothesisBank, AnExpectedEdgeTheRivalKeepsMissingIsOneMapError) {
  HypothesisBank b;
  const auto a = b.add(at(0, 0), 0.0);
  const auto t = b.add(at(6, 0, kPi), 0.0);
  // Same points explained; t's plan has an edge (index 99) in plain view that is never seen.
  weigh(b, {view({{1, 3}, {2, 3}}), view({{11, 3}, {12, 3}}, {99})}, 10);
  const int ia = b.find(a);
  EXPECT_NEAR(b.hypotheses()[ia].log_weight - b.hypotheses()[b.find(t)].log_weight,
              -10.0 * std::log(0.5), 1e-9);
  EXPECT_NEAR(b.faultMargin(a, t), -10.0 * std::log(0.5), 1e-9);
  EXPECT_NEAR(b.robustPosterior(ia), 0.5, 1e-9);
  // A merged standstill view replaces what was booked.
  for (auto& h : b.hypotheses()) h.last = view({{1, 3}});
  b.recordEvidence(1.0, false);
  EXPECT_NEAR(b.faultMargin(a, t), 0.0, 1e-12);
  // The books of a hypothesis that is gone go with it.
  weigh(b, {view({{1, 3}, {2, 3}}), view({{11, 3}, {12, 3}}, {99})}, 2);
  b.hypotheses()[b.find(t)].log_weight = -1e6;
  b.normalize(a);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_NEAR(b.faultMargin(a, t), 0.0, 1e-12);
  HypothesisBankOptions bad;
  bad.fault_tolerance = 9;
  EXPECT_THROW(HypothesisBank{bad}, std::invalid_argument);
}

namespace {
// `view` with every point's own variance `var` [m^2] and the map's position_sigma of 3 cm.
ViewEvaluation withVariance(ViewEvaluation v, double var) {
  v.point_var.assign(v.point_edge.size(), var);
  v.position_var = 0.03 * 0.03;
  return v;
}
}  // namespace

TEST(HypothesisBank, TheSameMapEdgesSurveyErrorIsOneErrorHoweverOftenItIsSeen) {
  // Twins in a symmetric building whose plans differ by centimetres of survey noise: both
  // explain the same eight points with their own edges, a slightly better on every edge (0.4
  // nats each, the same edges view after view). Forty independent views of that: 128 nats of
  // plain lead, but each edge's position is one survey error.
  HypothesisBank b;
  const auto a = b.add(at(0, 0), 0.0);
  const auto t = b.add(at(6, 0, kPi), 0.0);
  std::vector<std::pair<int, double>> ga, gt;
  for (int e = 0; e < 8; ++e) {
    ga.push_back({e, 2.4});
    gt.push_back({100 + e, 2.0});
  }
  // The points' own noise equals position_sigma: an edge is worth two sightings.
  const double var = 0.03 * 0.03;
  weigh(b, {withVariance(view(ga), var), withVariance(view(gt), var)}, 40);
  const int ia = b.find(a);
  ASSERT_GE(b.find(t), 0) << "a lead that survey errors explain must not prune the twin";
  EXPECT_NEAR(b.hypotheses()[ia].log_weight - b.hypotheses()[b.find(t)].log_weight, 128.0, 1e-6);
  // Per edge: 40 views of 0.4 nats count for 2 sightings: 0.8 of the 16 nats.
  EXPECT_NEAR(b.positionExcess(a, t), 8 * (16.0 - 0.8), 1e-6);
  EXPECT_NEAR(b.positionExcess(t, a), 0.0, 1e-12);
  // What is left (6.4 nats) less the best edge's 0.8 (fault tolerance): 5.6 nats, not 128.
  EXPECT_NEAR(b.robustPosterior(ia), 1.0 / (1.0 + std::exp(-5.6)), 1e-6);
  // A point the twin does not explain at all is presence, not position: not capped.
  HypothesisBank p;
  const auto pa = p.add(at(0, 0), 0.0);
  const auto pt = p.add(at(6, 0, kPi), 0.0);
  weigh(p,
        {withVariance(view({{1, 3}, {2, 3}, {3, 3}}), var),
         withVariance(view({{11, 3}, {12, 3}, {-1, 0}}), var)},
        4);
  EXPECT_NEAR(p.positionExcess(pa, pt), 0.0, 1e-12);
  EXPECT_NEAR(p.faultMargin(pa, pt), 12.0, 1e-9);
  // Without fault tolerance nothing is booked or corrected.
  HypothesisBankOptions o;
  o.fault_tolerance = 0;
  HypothesisBank plain(o);
  const auto xa = plain.add(at(0, 0), 0.0);
  const auto xt = plain.add(at(6, 0, kPi), 0.0);
  weigh(plain, {withVariance(view(ga), var), withVariance(view(gt), var)}, 3);
  EXPECT_DOUBLE_EQ(plain.positionExcess(xa, xt), 0.0);
}

TEST(HypothesisBank, AStandstillReplacesOnlyItsOwnEvidence) {
  // Driving gave the right place a 6-nat lead. The robot stops: each merged view of the
  // standstill replaces the previous one, on top of what the drive gave, not instead of it.
  HypothesisBank b;
  const auto a = b.add(at(0, 0), 0.0);
  const auto t = b.add(at(6, 0, kPi), -6.0);
  b.normalize(a);
  b.beginStandstill();
  for (int k = 0; k < 5; ++k) {
    for (auto& h : b.hypotheses()) {
      h.last = view({{h.id == a ? 1 : 11, 2.0}});  // the standstill's view: alike at both
      h.log_weight = h.standstill_base + h.last.log_likelihood;
    }
    b.recordEvidence(1.0, false);
    b.normalize(a);
  }
  EXPECT_NEAR(b.hypotheses()[b.find(a)].log_weight - b.hypotheses()[b.find(t)].log_weight, 6.0,
              1e-9);
  // A place found during the standstill enters level with the best before the merged view.
  const auto n = b.add(at(20, 0), 0.0);
  const PlaceHypothesis& hn = b.hypotheses()[b.find(n)];
  const PlaceHypothesis& ha = b.hypotheses()[b.find(a)];
  EXPECT_NEAR(hn.standstill_base - hn.log_weight, ha.standstill_base - ha.log_weight, 1e-12);
}

TEST(HypothesisBank, ALateLookalikeIsNotHeldResponsibleForOneMapError) {
  // The place a explains six points; the look-alike b, found late, explains five of them with
  // its own part of the plan, misses one (a map edge missing there, 3 nats) and keeps missing
  // an expected edge 77 (spurious there, -log 0.5 nats).
  HypothesisBank b;
  const ViewEvaluation va = view({{1, 3}, {2, 3}, {3, 3}, {4, 3}, {5, 3}, {6, 3}});
  const ViewEvaluation vb = view({{11, 3}, {12, 3}, {13, 3}, {14, 3}, {15, 3}, {-1, 0}}, {77});
  const double lead = va.log_likelihood - vb.log_likelihood;
  EXPECT_NEAR(lead, 3.0 - std::log(0.5), 1e-12);
  // The larger of the two items is forgiven (fault_tolerance 1), the rest is held against b.
  EXPECT_NEAR(b.robustViewLead(va, vb), -std::log(0.5), 1e-12);
  // Two errors forgiven: none of it; none forgiven: all of it.
  HypothesisBankOptions two;
  two.fault_tolerance = 2;
  EXPECT_NEAR(HypothesisBank(two).robustViewLead(va, vb), 0.0, 1e-12);
  HypothesisBankOptions none;
  none.fault_tolerance = 0;
  EXPECT_NEAR(HypothesisBank(none).robustViewLead(va, vb), lead, 1e-12);
  // b better on the view: no lead to hold against it.
  EXPECT_DOUBLE_EQ(b.robustViewLead(vb, va), 0.0);
  // An impossible b (log-likelihood -inf): infinitely behind.
  ViewEvaluation wall = vb;
  wall.possible = false;
  wall.log_likelihood = -std::numeric_limits<double>::infinity();
  EXPECT_TRUE(std::isinf(b.robustViewLead(va, wall)));
}

TEST(HypothesisBank, AHeldPlaceProposedUnderTheKidnapPriorStartsAfresh) {
  // The tracked place a led its twin t on 3 views by 3 nats each on map edge 42 (the twin fell
  // to -9 nats). A carry since the last check could have brought the robot to t whatever those
  // views said: proposed again under the kidnap prior, t starts afresh at the prior, its books
  // against a emptied, its id and tracker kept. Proposed without renewal, it stays where it was.
  HypothesisBank b;
  const auto a = b.add(at(0, 0), 0.0);
  const auto t = b.add(at(6, 0, kPi), 0.0);
  weigh(b, {view({{1, 3}, {42, 3}}), view({{11, 3}, {-1, 0}})}, 3);
  ASSERT_NEAR(b.hypotheses()[b.find(t)].log_weight, -9.0, 1e-9);
  ASSERT_NEAR(b.faultMargin(a, t), 9.0, 1e-9);
  EXPECT_EQ(b.add(at(6.05, 0, kPi), -12.0, true), t) << "below the prior: kept as it was";
  EXPECT_NEAR(b.hypotheses()[b.find(t)].log_weight, -9.0, 1e-9);
  EXPECT_EQ(b.add(at(6.05, 0, kPi), -3.0, false), t) << "no renewal: kept as it was";
  EXPECT_NEAR(b.hypotheses()[b.find(t)].log_weight, -9.0, 1e-9);
  EXPECT_EQ(b.add(at(6.05, 0, kPi), -3.0, true), t);
  const PlaceHypothesis& h = b.hypotheses()[b.find(t)];
  EXPECT_NEAR(h.log_weight, -3.0, 1e-9);
  EXPECT_NEAR(h.track.pose().x, 6.0, 1e-12) << "its tracker kept";
  EXPECT_EQ(h.age, 0u);
  EXPECT_DOUBLE_EQ(h.matched_total, 0.0);
  EXPECT_NEAR(b.faultMargin(a, t), 0.0, 1e-12) << "what its earlier views booked is gone";
  EXPECT_NEAR(b.robustPosterior(b.find(t)), b.posterior(b.find(t)), 1e-12);
  // The committed place is never renewed (its running counts decide a switch away from it).
  weigh(b, {view({{1, 3}, {42, 3}}), view({{11, 3}, {-1, 0}})}, 2);
  const double before = b.hypotheses()[b.find(t)].log_weight;
  EXPECT_EQ(b.add(at(6.05, 0, kPi), -1.0, true, t), t);
  EXPECT_NEAR(b.hypotheses()[b.find(t)].log_weight, before, 1e-12);
}
