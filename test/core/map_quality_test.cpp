// Map quality (issue 16 item 3): a learned map scored against the true edges (precision, recall
// over the seen true edges, position error of the one-to-one matches), the view / range /
// occlusion rule of "seen", and the option checks.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "edgeloc/core/map_quality.h"
#include "edgeloc/core/map_source.h"
#include "test_util.h"

using namespace edgeloc;

namespace {

using edgeloc::test::kInf;

MapEdge edge(double x, double y) {
  MapEdge e;
  e.p = {x, y};
  return e;
}

// Ten true edges 1 m apart along y = 0 (x = 0..9) and a wall far away.
GlobalMap truthRow() {
  GlobalMap g;
  g.name = "row";
  for (int i = 0; i < 10; ++i) g.edges.push_back(edge(i, 0.0));
  g.walls.push_back({Eigen::Vector2d(-1, 3), Eigen::Vector2d(10, 3)});
  return g;
}

ViewCone cone(double x, double y, double yaw, double half_fov_deg = 30.0, double min_depth = 0.5,
              double max_depth = 6.0) {
  ViewCone v;
  v.origin = {x, y};
  v.yaw = yaw;
  v.half_fov = deg2rad(half_fov_deg);
  v.min_depth = min_depth;
  v.max_depth = max_depth;
  return v;
}

void expectRefused(const MapQualityOptions& o, const std::string& field) {
  try {
    o.validate();
    ADD_FAILURE() << "validate() accepted a bad " << field;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
  // evaluateMapQuality() checks its options too.
  EXPECT_THROW(evaluateMapQuality(GlobalMap(), GlobalMap(), o), std::invalid_argument) << field;
}

}  // namespace

TEST(MapQuality, PerfectMap) {
  const GlobalMap truth = truthRow();
  const MapQualityReport r = evaluateMapQuality(truth, truth);
  EXPECT_EQ(r.learned_edges, 10u);
  EXPECT_EQ(r.truth_edges, 10u);
  EXPECT_FALSE(r.views_given);
  EXPECT_EQ(r.seen_truth_edges, 10u);
  EXPECT_EQ(r.matched, 10u);
  EXPECT_EQ(r.matched_seen, 10u);
  EXPECT_DOUBLE_EQ(r.precision, 1.0);
  EXPECT_DOUBLE_EQ(r.recall, 1.0);
  EXPECT_DOUBLE_EQ(r.error_median, 0.0);
  EXPECT_DOUBLE_EQ(r.error_mean, 0.0);
  EXPECT_DOUBLE_EQ(r.error_max, 0.0);
  EXPECT_DOUBLE_EQ(r.error_p90, 0.0);
  EXPECT_TRUE(r.false_positives.empty());
  EXPECT_TRUE(r.missed.empty());
  for (const MapQualityMatch& m : r.matches) EXPECT_EQ(m.learned, m.truth);
}

TEST(MapQuality, MovedEdgesGiveExactErrors) {
  const GlobalMap truth = truthRow();
  GlobalMap learned = truth;
  // Five edges moved by 1..5 cm (in different directions), five left in place.
  learned.edges[0].p += Eigen::Vector2d(0.01, 0.0);
  learned.edges[1].p += Eigen::Vector2d(0.0, -0.02);
  learned.edges[2].p += Eigen::Vector2d(-0.03, 0.0);
  learned.edges[3].p += Eigen::Vector2d(0.0, 0.04);
  learned.edges[4].p += Eigen::Vector2d(0.03, 0.04);  // 5 cm
  const MapQualityReport r = evaluateMapQuality(learned, truth);
  EXPECT_EQ(r.matched, 10u);
  EXPECT_DOUBLE_EQ(r.precision, 1.0);
  EXPECT_DOUBLE_EQ(r.recall, 1.0);
  // Errors sorted: 0 0 0 0 0 .01 .02 .03 .04 .05.
  EXPECT_NEAR(r.error_median, 0.005, 1e-12);  // between the 5th and 6th
  EXPECT_NEAR(r.error_mean, 0.015, 1e-12);
  EXPECT_NEAR(r.error_max, 0.05, 1e-12);
  EXPECT_NEAR(r.error_p90, 0.041, 1e-12);  // position 8.1: .04 + 0.1 * .01
  ASSERT_EQ(r.matches.size(), 10u);
  EXPECT_NEAR(r.matches.back().error, 0.05, 1e-12);  // by increasing error
  EXPECT_EQ(r.matches.back().learned, 4u);

  // Moved beyond the gate (0.10 m): no longer a match, a false positive and a miss.
  learned.edges[4].p = truth.edges[4].p + Eigen::Vector2d(0.0, 0.15);
  const MapQualityReport far = evaluateMapQuality(learned, truth);
  EXPECT_EQ(far.matched, 9u);
  EXPECT_DOUBLE_EQ(far.precision, 0.9);
  EXPECT_DOUBLE_EQ(far.recall, 0.9);
  EXPECT_NEAR(far.error_max, 0.04, 1e-12);
  ASSERT_EQ(far.false_positives.size(), 1u);
  EXPECT_EQ(far.false_positives[0].learned, 4u);
  EXPECT_EQ(far.false_positives[0].nearest_truth, 4);
  EXPECT_NEAR(far.false_positives[0].nearest_truth_distance, 0.15, 1e-12);
  ASSERT_EQ(far.missed.size(), 1u);
  EXPECT_EQ(far.missed[0].truth, 4u);
  EXPECT_NEAR(far.missed[0].nearest_learned_distance, 0.15, 1e-12);
  // A wider gate takes it back.
  MapQualityOptions wide;
  wide.match_gate = 0.2;
  EXPECT_EQ(evaluateMapQuality(learned, truth, wide).matched, 10u);
}

TEST(MapQuality, SpuriousAndMissingEdges) {
  const GlobalMap truth = truthRow();
  GlobalMap learned;
  // Seven of the ten true edges (x = 0..6; 7, 8, 9 missed) and three spurious ones.
  for (int i = 0; i < 7; ++i) learned.edges.push_back(edge(i, 0.0));
  learned.edges.push_back(edge(2.0, 1.0));   // 1 m from x = 2
  learned.edges.push_back(edge(4.5, 0.0));   // half way between two true edges
  learned.edges.push_back(edge(3.05, 0.0));  // a duplicate of x = 3 (one to one)
  const MapQualityReport r = evaluateMapQuality(learned, truth);
  EXPECT_EQ(r.learned_edges, 10u);
  EXPECT_EQ(r.matched, 7u);
  EXPECT_DOUBLE_EQ(r.precision, 0.7);
  EXPECT_DOUBLE_EQ(r.recall, 0.7);
  EXPECT_DOUBLE_EQ(r.error_max, 0.0);  // the exact copy of x = 3 wins over the duplicate
  ASSERT_EQ(r.false_positives.size(), 3u);
  EXPECT_EQ(r.false_positives[0].learned, 7u);
  EXPECT_NEAR(r.false_positives[0].nearest_truth_distance, 1.0, 1e-12);
  EXPECT_EQ(r.false_positives[0].nearest_truth, 2);
  EXPECT_NEAR(r.false_positives[1].nearest_truth_distance, 0.5, 1e-12);
  EXPECT_EQ(r.false_positives[2].learned, 9u);
  EXPECT_EQ(r.false_positives[2].nearest_truth, 3);
  EXPECT_NEAR(r.false_positives[2].nearest_truth_distance, 0.05, 1e-12);
  ASSERT_EQ(r.missed.size(), 3u);
  EXPECT_EQ(r.missed[0].truth, 7u);
  EXPECT_EQ(r.missed[1].truth, 8u);
  EXPECT_EQ(r.missed[2].truth, 9u);
  EXPECT_NEAR(r.missed[0].nearest_learned_distance, 1.0, 1e-12);  // x = 6
  EXPECT_NEAR(r.missed[2].nearest_learned_distance, 3.0, 1e-12);

  // Greedy by distance, not by order: the closer learned edge takes the true one.
  GlobalMap two;
  two.edges = {edge(5.06, 0.0), edge(5.02, 0.0)};
  GlobalMap one;
  one.edges = {edge(5.0, 0.0)};
  const MapQualityReport g = evaluateMapQuality(two, one);
  ASSERT_EQ(g.matches.size(), 1u);
  EXPECT_EQ(g.matches[0].learned, 1u);
  EXPECT_NEAR(g.error_mean, 0.02, 1e-12);
  EXPECT_DOUBLE_EQ(g.precision, 0.5);
  EXPECT_DOUBLE_EQ(g.recall, 1.0);

  // Nothing learned: precision undefined, recall 0, no error figures.
  const MapQualityReport empty = evaluateMapQuality(GlobalMap(), truth);
  EXPECT_TRUE(std::isnan(empty.precision));
  EXPECT_DOUBLE_EQ(empty.recall, 0.0);
  EXPECT_TRUE(std::isnan(empty.error_median));
  EXPECT_EQ(empty.missed.size(), 10u);
  EXPECT_EQ(empty.missed[0].nearest_learned, -1);
}

TEST(MapQuality, SeenRuleViewRangeAndOcclusion) {
  GlobalMap truth;
  truth.edges = {
      edge(2.0, 0.0),   // 0: in the cone, 2 m: seen
      edge(0.7, 0.0),   // 1: in the cone (depth 0.7 > 0.5) but closer than min_range 1 m
      edge(4.5, -1.8),  // 2: in the cone (21.8 deg, depth 4.5) but 4.85 m: beyond max_range
      edge(2.0, 2.0),   // 3: 45 deg off the axis, outside the 30 deg half field of view
      edge(3.0, 0.5),   // 4: behind the wall x = 2.5
      edge(2.5, -0.6),  // 5: on the wall's face (its end point, the wall's corner): seen
      edge(3.0, -1.5),  // 6: 3.35 m, 26.6 deg, past the wall's end: seen
  };
  truth.walls.push_back({Eigen::Vector2d(2.5, -0.6), Eigen::Vector2d(2.5, 1.0)});
  const std::vector<ViewCone> views = {cone(0.0, 0.0, 0.0)};
  const std::vector<char> seen = seenTrueEdges(truth, views);
  ASSERT_EQ(seen.size(), 7u);
  EXPECT_EQ(seen[0], 1);
  EXPECT_EQ(seen[1], 0) << "closer than min_range";
  EXPECT_EQ(seen[2], 0) << "farther than max_range";
  EXPECT_EQ(seen[3], 0) << "outside the field of view";
  EXPECT_EQ(seen[4], 0) << "behind a wall";
  EXPECT_EQ(seen[5], 1) << "on the wall's end: not hidden by it";
  EXPECT_EQ(seen[6], 1);

  // The range band and the margin are options.
  MapQualityOptions o;
  o.min_range = 0.5;
  o.max_range = 5.0;
  const std::vector<char> wide = seenTrueEdges(truth, views, o);
  EXPECT_EQ(wide[1], 1);
  EXPECT_EQ(wide[2], 1);
  EXPECT_EQ(wide[4], 0);
  o.sight_margin = 0.0;  // the sight line touches the wall's end: hidden
  EXPECT_EQ(seenTrueEdges(truth, views, o)[5], 0);

  // A second view from behind the wall sees edge 4 (3 is 26.6 deg off its axis: outside).
  const std::vector<ViewCone> two = {cone(0.0, 0.0, 0.0), cone(5.0, 0.5, kPi, 20.0)};
  const std::vector<char> seen2 = seenTrueEdges(truth, two);
  EXPECT_EQ(seen2[4], 1);
  EXPECT_EQ(seen2[3], 0);
  // Invalid cones are skipped.
  ViewCone bad = cone(0.0, 0.0, 0.0);
  bad.half_fov = 0.0;
  const std::vector<char> none = seenTrueEdges(truth, {bad});
  for (char s : none) EXPECT_EQ(s, 0);

  // Recall over the seen true edges only; a learned edge on an unseen true edge is still right.
  GlobalMap learned;
  learned.edges = {edge(2.0, 0.02), edge(3.0, 0.5), edge(8.0, 8.0)};  // 0 (seen), 4 (hidden), junk
  const MapQualityReport r = evaluateMapQuality(learned, truth, views);
  EXPECT_TRUE(r.views_given);
  EXPECT_EQ(r.views, 1u);
  EXPECT_EQ(r.seen_truth_edges, 3u);  // 0, 5, 6
  EXPECT_EQ(r.matched, 2u);
  EXPECT_EQ(r.matched_seen, 1u);
  EXPECT_DOUBLE_EQ(r.precision, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(r.recall, 1.0 / 3.0);
  ASSERT_EQ(r.missed.size(), 2u);  // 5 and 6; the unseen 1, 2, 3 are not misses
  EXPECT_EQ(r.missed[0].truth, 5u);
  EXPECT_EQ(r.missed[1].truth, 6u);
  ASSERT_EQ(r.false_positives.size(), 1u);
  EXPECT_EQ(r.false_positives[0].learned, 2u);
  bool unseen_match = false;
  for (const MapQualityMatch& m : r.matches)
    if (m.truth == 4u) unseen_match = !m.truth_seen;
  EXPECT_TRUE(unseen_match);
  // No views at all: nothing seen, recall undefined.
  const MapQualityReport blind = evaluateMapQuality(learned, truth, std::vector<ViewCone>{});
  EXPECT_EQ(blind.seen_truth_edges, 0u);
  EXPECT_TRUE(std::isnan(blind.recall));
  EXPECT_DOUBLE_EQ(blind.precision, 2.0 / 3.0);
}

TEST(MapQuality, ViewInMapFrame) {
  // Camera 0.2 m ahead of base_link, looking forward; the robot at (1, 2) facing +y.
  ViewCone base = cone(0.2, 0.0, 0.0);
  const ViewCone m = viewInMap(base, Pose2(1.0, 2.0, kPi / 2));
  EXPECT_NEAR(m.origin.x(), 1.0, 1e-12);
  EXPECT_NEAR(m.origin.y(), 2.2, 1e-12);
  EXPECT_NEAR(m.yaw, kPi / 2, 1e-12);
  EXPECT_DOUBLE_EQ(m.half_fov, base.half_fov);
  EXPECT_DOUBLE_EQ(m.max_depth, base.max_depth);
  EXPECT_TRUE(m.contains(Eigen::Vector2d(1.0, 4.0)));
  EXPECT_FALSE(m.contains(Eigen::Vector2d(3.0, 2.0)));
}

TEST(MapQuality, BundledMapAgainstItsWorld) {
  // maps/mmw4f/map.yaml is the world's derived map: every edge matches, without error.
  const std::string dir = std::string(EDGELOC_SOURCE_DIR) + "/maps/mmw4f/";
  const GlobalMap learned = loadMapSource(dir + "map.yaml");
  const GlobalMap truth = loadMapSource(dir + "world.yaml");
  ASSERT_GT(truth.edges.size(), 50u);
  const MapQualityReport r = evaluateMapQuality(learned, truth);
  EXPECT_DOUBLE_EQ(r.precision, 1.0);
  EXPECT_DOUBLE_EQ(r.recall, 1.0);
  EXPECT_LT(r.error_max, 0.005);
}

TEST(MapQuality, OptionsRefusedNamingTheField) {
  MapQualityOptions ok;
  EXPECT_NO_THROW(ok.validate());
  EXPECT_DOUBLE_EQ(ok.match_gate, 0.10);
  EXPECT_DOUBLE_EQ(ok.min_range, 1.0);
  EXPECT_DOUBLE_EQ(ok.max_range, 4.0);
  for (double bad : {0.0, -0.1, std::nan(""), kInf}) {
    MapQualityOptions o;
    o.match_gate = bad;
    expectRefused(o, "match_gate");
  }
  for (double bad : {-1.0, std::nan(""), kInf}) {
    MapQualityOptions o;
    o.min_range = bad;
    expectRefused(o, "min_range");
  }
  for (double bad : {0.0, -2.0, std::nan(""), kInf, 1.0 /* = min_range */}) {
    MapQualityOptions o;
    o.max_range = bad;
    expectRefused(o, "max_range");
  }
  for (double bad : {-0.01, 0.5, std::nan("")}) {
    MapQualityOptions o;
    o.sight_margin = bad;
    expectRefused(o, "sight_margin");
  }
  MapQualityOptions o;
  o.match_gate = 0.0;
  EXPECT_THROW(seenTrueEdges(GlobalMap(), {}, o), std::invalid_argument);
}
