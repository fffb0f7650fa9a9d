// Perception evaluation against true edges: visibility (field of view, range, walls), one-to-one
// matching, precision / recall / error figures, on hand-made maps with known answers.
#include <gtest/gtest.h>

#include <cmath>

#include "edgeloc/core/head.h"
#include "edgeloc/core/perception_eval.h"
#include "edgeloc/core/world.h"

using namespace edgeloc;

namespace {

CameraInfo leftCamera() {
  CameraInfo c;
  c.width = 640;
  c.height = 480;
  c.K << 420, 0, 319.5, 0, 420, 239.5, 0, 0, 1;
  c.P.leftCols<3>() = c.K;
  return c;
}

// Robot at the map origin looking along +x; the nominal head (left camera at x 0.05, y 0.1,
// z 1.25 in base_link) with pan and tilt.
PerceptionView view(const Pose2& pose = Pose2(), double pan = 0.0, double tilt = 0.0) {
  PerceptionView v;
  v.stamp = 1.0;
  v.map_to_base = pose;
  v.base_to_left_optical = nominalB21Head().baseToLeftOptical(pan, tilt);
  v.left = leftCamera();
  return v;
}

PerceptionTruth truthOf(const std::vector<Eigen::Vector2d>& edges,
                        const std::vector<MapWall>& walls = {}) {
  PerceptionTruth t;
  for (const auto& e : edges) t.map.edges.push_back(MapEdge{e, "test"});
  t.map.walls = walls;
  return t;
}

const Eigen::Vector2d kCam(0.05, 0.1);  // left optical centre in base_link (and map, at origin)

}  // namespace

TEST(PerceptionEval, OptionsValidateNamesTheField) {
  PerceptionEvalOptions o;
  EXPECT_NO_THROW(o.validate());
  auto expectField = [](const PerceptionEvalOptions& bad, const std::string& field) {
    try {
      bad.validate();
      FAIL() << "no throw for " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("PerceptionEvalOptions." + field), std::string::npos)
          << e.what();
    }
  };
  o.match_gate = 0;
  expectField(o, "match_gate");
  o = {};
  o.max_range = o.min_range;
  expectField(o, "max_range");
  o = {};
  o.min_range = -1;
  expectField(o, "min_range");
  o = {};
  o.fov_margin_px = -1;
  expectField(o, "fov_margin_px");
  o = {};
  o.occlusion_margin = NAN;
  expectField(o, "occlusion_margin");
  o = {};
  o.band_max = o.band_min;
  expectField(o, "band_max");
}

TEST(PerceptionEval, KnownPointsOnKnownEdges) {
  const PerceptionTruth t = truthOf({{2.05, 0.1}, {3.0, -0.5}, {1.5, 0.8}});
  // base_link points: 1 cm, 2 cm and 3 cm off their edges.
  const std::vector<Eigen::Vector2d> pts = {{2.06, 0.1}, {3.0, -0.48}, {1.5, 0.83}};
  const PerceptionFrameResult r = evaluatePerceptionFrame(t, view(), pts, {});
  EXPECT_EQ(r.points, 3);
  EXPECT_EQ(r.matched_points, 3);
  EXPECT_EQ(r.visible_edges, 3);
  EXPECT_EQ(r.matched_visible, 3);
  EXPECT_DOUBLE_EQ(r.precision(), 1.0);
  EXPECT_DOUBLE_EQ(r.recall(), 1.0);
  ASSERT_EQ(r.matches.size(), 3u);
  EXPECT_NEAR(r.matches[0].error, 0.01, 1e-9);
  EXPECT_NEAR(r.matches[0].range, 2.0, 1e-9);
  EXPECT_NEAR(r.matches[0].range_error, 0.01, 1e-9);  // straight ahead: all of it is range
  EXPECT_NEAR(r.matches[1].error, 0.02, 1e-9);
  EXPECT_NEAR(r.matches[2].error, 0.03, 1e-9);
  EXPECT_TRUE(r.false_points.empty());
  EXPECT_TRUE(r.missed_edges.empty());
}

TEST(PerceptionEval, MissedEdgeAndFalsePoint) {
  const PerceptionTruth t = truthOf({{2.05, 0.1}, {3.0, -0.5}});
  // One point on the first edge, one 20 cm from the second (beyond the 10 cm gate).
  const std::vector<Eigen::Vector2d> pts = {{2.05, 0.12}, {3.0, -0.3}};
  const PerceptionFrameResult r = evaluatePerceptionFrame(t, view(), pts, {});
  EXPECT_EQ(r.matched_points, 1);
  EXPECT_DOUBLE_EQ(r.precision(), 0.5);
  EXPECT_DOUBLE_EQ(r.recall(), 0.5);
  ASSERT_EQ(r.false_points.size(), 1u);
  EXPECT_EQ(r.false_points[0], 1);
  ASSERT_EQ(r.missed_edges.size(), 1u);
  EXPECT_EQ(r.missed_edges[0], 1);
  // A wider gate takes it.
  PerceptionEvalOptions o;
  o.match_gate = 0.25;
  EXPECT_EQ(evaluatePerceptionFrame(t, view(), pts, o).matched_points, 2);
}

TEST(PerceptionEval, RangeBandCountsForRecallOnly) {
  // Ranges from the camera: 0.6 m (too near), 2 m, 4.95 m (too far).
  const PerceptionTruth t = truthOf({{0.65, 0.1}, {2.05, 0.1}, {5.0, 0.1}});
  const std::vector<double> ranges = visibleEdgeRanges(t, view(), {});
  ASSERT_EQ(ranges.size(), 3u);
  EXPECT_NEAR(ranges[0], 0.6, 1e-9);
  EXPECT_NEAR(ranges[1], 2.0, 1e-9);
  EXPECT_NEAR(ranges[2], 4.95, 1e-9);
  // Only the 2 m edge is required; a correct point on the far edge is still correct.
  const std::vector<Eigen::Vector2d> pts = {{5.0, 0.12}};
  const PerceptionFrameResult r = evaluatePerceptionFrame(t, view(), pts, {});
  EXPECT_EQ(r.visible_edges, 1);
  EXPECT_EQ(r.visible_edge_indices[0], 1);
  EXPECT_EQ(r.matched_visible, 0);
  EXPECT_EQ(r.matched_points, 1);
  EXPECT_DOUBLE_EQ(r.precision(), 1.0);
  EXPECT_DOUBLE_EQ(r.recall(), 0.0);
  EXPECT_NEAR(r.matches[0].range, 4.95, 1e-9);
}

TEST(PerceptionEval, FieldOfViewAndBehindTheCamera) {
  // Horizontal half field of view: atan(319.5 / 420) = 37.3 deg. At 2 m ahead, an edge 1.3 m to
  // the side (33 deg) is in view, 1.7 m (40 deg) is not; an edge behind is never in view.
  const PerceptionTruth t =
      truthOf({kCam + Eigen::Vector2d(2, 1.3), kCam + Eigen::Vector2d(2, 1.7),
               kCam + Eigen::Vector2d(2, -1.3), kCam + Eigen::Vector2d(-2, 0)});
  const std::vector<double> r0 = visibleEdgeRanges(t, view(), {});
  EXPECT_GT(r0[0], 0);
  EXPECT_LT(r0[1], 0);
  EXPECT_GT(r0[2], 0);
  EXPECT_LT(r0[3], 0);
  // A point on the edge outside the view matches nothing: it is false.
  const PerceptionFrameResult f =
      evaluatePerceptionFrame(t, view(), {kCam + Eigen::Vector2d(2, 1.7)}, {});
  EXPECT_EQ(f.matched_points, 0);
  EXPECT_EQ(f.visible_edges, 2);
  // Panned 40 deg left (edge 1 near the image centre), edge 2 is 73 deg off the axis.
  const double pan = std::atan2(1.7, 2.0);
  const std::vector<double> r1 = visibleEdgeRanges(t, view(Pose2(), pan), {});
  EXPECT_GT(r1[1], 0);  // now in view
  EXPECT_LT(r1[2], 0);  // now out of view (right side, 33 + 40 deg from the axis)
}

TEST(PerceptionEval, StereoFieldOfViewNeedsBothCameras) {
  // 1.5 m ahead, 1.1 m to the left: u_left = 319.5 - 420 * 1.1 / 1.5 = 11.5 px, in the left view;
  // the right camera (0.2 m to the right) sees it at u_left - 420 * 0.2 / 1.5 = -44.5 px.
  const PerceptionTruth t = truthOf({kCam + Eigen::Vector2d(1.5, 1.1)});
  PerceptionView v = view();
  EXPECT_GT(visibleEdgeRanges(t, v, {})[0], 0);
  v.baseline = 0.2;
  EXPECT_LT(visibleEdgeRanges(t, v, {})[0], 0);
  v.baseline = -0.2;
  EXPECT_THROW(visibleEdgeRanges(t, v, {}), std::invalid_argument);
}

TEST(PerceptionEval, TiltDoesNotChangeHorizontalVisibility) {
  const PerceptionTruth t = truthOf({kCam + Eigen::Vector2d(2, 1.3), kCam + Eigen::Vector2d(3, 0)});
  const std::vector<double> r = visibleEdgeRanges(t, view(Pose2(), 0.0, 0.15), {});
  EXPECT_GT(r[0], 0);
  EXPECT_GT(r[1], 0);
}

TEST(PerceptionEval, EdgeBehindAWallIsHidden) {
  // A wall across the view at x = 2.5 from y = -1 to 1: an edge on its face (facing the robot) is
  // visible, an edge 1 m behind it is hidden, an edge beside its end is visible.
  const PerceptionTruth t =
      truthOf({{2.5, 0.5}, {3.5, 0.1}, {3.5, 1.8}}, {MapWall{{2.5, -1.0}, {2.5, 1.0}}});
  const std::vector<double> r = visibleEdgeRanges(t, view(), {});
  EXPECT_GT(r[0], 0);
  EXPECT_LT(r[1], 0);
  EXPECT_GT(r[2], 0);
  // A point on the hidden edge is false; the visible ones are required.
  const PerceptionFrameResult f = evaluatePerceptionFrame(t, view(), {{3.5, 0.1}}, {});
  EXPECT_EQ(f.matched_points, 0);
  EXPECT_EQ(f.visible_edges, 2);
  EXPECT_EQ(f.matched_visible, 0);
  // Without the occlusion margin the sight line to the wall-face edge touches the wall.
  PerceptionEvalOptions o;
  o.occlusion_margin = 0.0;
  EXPECT_LT(visibleEdgeRanges(t, view(), o)[0], 0);
}

TEST(PerceptionEval, OneToOneMatching) {
  // Two points near one edge: the nearer is matched, the other is false.
  {
    const PerceptionTruth t = truthOf({{2.05, 0.1}});
    const PerceptionFrameResult r =
        evaluatePerceptionFrame(t, view(), {{2.05, 0.16}, {2.05, 0.12}}, {});
    EXPECT_EQ(r.matched_points, 1);
    ASSERT_EQ(r.matches.size(), 1u);
    EXPECT_EQ(r.matches[0].point, 1);
    EXPECT_DOUBLE_EQ(r.precision(), 0.5);
    EXPECT_DOUBLE_EQ(r.recall(), 1.0);
  }
  // Two edges 6 cm apart (a door frame trim), one point between: one edge stays missed.
  {
    const PerceptionTruth t = truthOf({{2.05, 0.1}, {2.05, 0.16}});
    const PerceptionFrameResult r = evaluatePerceptionFrame(t, view(), {{2.05, 0.12}}, {});
    EXPECT_EQ(r.matched_points, 1);
    EXPECT_EQ(r.matches[0].edge, 0);
    EXPECT_DOUBLE_EQ(r.recall(), 0.5);
  }
  // Nearest pairs first: p0 is 5 cm from e0 and 3 cm from e1; p1 is 2.2 cm from e1 and beyond
  // the gate from e0. Taking the points in order (p0 -> e1) would leave p1 unmatched.
  {
    const PerceptionTruth t = truthOf({{2.05, 0.10}, {2.05, 0.18}});
    const PerceptionFrameResult r =
        evaluatePerceptionFrame(t, view(), {{2.05, 0.15}, {2.06, 0.20}}, {});
    EXPECT_EQ(r.matched_points, 2);
    EXPECT_DOUBLE_EQ(r.recall(), 1.0);
    ASSERT_EQ(r.matches.size(), 2u);
    EXPECT_EQ(r.matches[0].edge, 0);
    EXPECT_EQ(r.matches[1].edge, 1);
  }
}

TEST(PerceptionEval, IsolatedEdgesScoredApart) {
  // A door frame's trim corners 6 cm apart (crowded) and a pillar corner 1 m away (isolated):
  // one point on the trim, one on the pillar. Recall 2/3; of the isolated edges 1/1.
  const PerceptionTruth t = truthOf({{2.05, 0.10}, {2.05, 0.16}, {2.5, -0.9}});
  const PerceptionFrameResult r =
      evaluatePerceptionFrame(t, view(), {{2.05, 0.11}, {2.5, -0.9}}, {});
  ASSERT_EQ(r.visible_edges, 3);
  ASSERT_EQ(r.visible_edge_isolated.size(), 3u);
  EXPECT_FALSE(r.visible_edge_isolated[0]);
  EXPECT_FALSE(r.visible_edge_isolated[1]);
  EXPECT_TRUE(r.visible_edge_isolated[2]);
  PerceptionScore score;
  score.add(r);
  EXPECT_DOUBLE_EQ(score.recall(), 2.0 / 3.0);
  EXPECT_EQ(score.isolatedVisibleEdges(), 1);
  EXPECT_DOUBLE_EQ(score.recallIsolated(), 1.0);
  // With a smaller isolation distance the trim corners count as isolated too.
  PerceptionEvalOptions o;
  o.isolation_distance = 0.05;
  PerceptionScore s2(o);
  s2.add(evaluatePerceptionFrame(t, view(), {{2.05, 0.11}, {2.5, -0.9}}, o));
  EXPECT_EQ(s2.isolatedVisibleEdges(), 3);
  EXPECT_DOUBLE_EQ(s2.recallIsolated(), 2.0 / 3.0);
  o.isolation_distance = -1;
  EXPECT_THROW(o.validate(), std::invalid_argument);
}

TEST(PerceptionEval, TruePoseMovesPointsIntoTheMap) {
  // Robot at (10, 5) facing +y: base_link (2, 0) is map (10, 7).
  const Pose2 pose(10, 5, M_PI / 2);
  const Eigen::Vector2d cam_map = pose * kCam;
  const PerceptionTruth t = truthOf({pose * Eigen::Vector2d(2.05, 0.1), {12.0, 5.0}});
  const PerceptionFrameResult r = evaluatePerceptionFrame(t, view(pose), {{2.05, 0.11}}, {});
  EXPECT_EQ(r.matched_points, 1);
  EXPECT_EQ(r.visible_edges, 1);  // (12, 5) is to the robot's right, 90 deg off the axis
  EXPECT_NEAR(r.matches[0].error, 0.01, 1e-9);
  EXPECT_NEAR(r.matches[0].range, (t.map.edges[0].p - cam_map).norm(), 1e-9);
  EXPECT_NEAR(r.points_map[0].x(), 10 - 0.11, 1e-9);
  EXPECT_NEAR(r.points_map[0].y(), 5 + 2.05, 1e-9);
}

TEST(PerceptionEval, OptionalEdgesMakePointsCorrectWithoutRecall) {
  PerceptionTruth t = truthOf({{2.05, 0.1}});
  t.optional_edges = {{3.0, -0.5}};
  const PerceptionFrameResult r =
      evaluatePerceptionFrame(t, view(), {{2.05, 0.1}, {3.0, -0.52}}, {});
  EXPECT_EQ(r.matched_points, 2);
  EXPECT_EQ(r.visible_edges, 1);
  EXPECT_EQ(r.matches[1].edge, -1);
}

TEST(PerceptionEval, BadCameraThrows) {
  PerceptionView v = view();
  v.left.P.setZero();
  EXPECT_THROW(visibleEdgeRanges(truthOf({{2, 0}}), v, {}), std::invalid_argument);
}

TEST(PerceptionEval, ScoreAccumulatesAndMediansByRange) {
  PerceptionScore s;
  EXPECT_DOUBLE_EQ(s.precision(), 1.0);
  EXPECT_TRUE(std::isnan(s.medianError()));
  const PerceptionTruth t = truthOf({{2.05, 0.1}, {3.05, 0.5}, {1.5, -0.5}});
  // Frame 1: all three seen with 1, 3, 2 cm error; frame 2: one seen (1 cm) and one false point.
  s.add(evaluatePerceptionFrame(t, view(), {{2.06, 0.1}, {3.05, 0.53}, {1.5, -0.52}}, {}));
  s.add(evaluatePerceptionFrame(t, view(), {{2.05, 0.09}, {0.0, 3.0}}, {}));
  EXPECT_EQ(s.frames(), 2);
  EXPECT_EQ(s.points(), 5);
  EXPECT_EQ(s.matchedPoints(), 4);
  EXPECT_EQ(s.visibleEdges(), 6);
  EXPECT_EQ(s.matchedVisible(), 4);
  EXPECT_DOUBLE_EQ(s.precision(), 0.8);
  EXPECT_NEAR(s.recall(), 4.0 / 6.0, 1e-12);
  EXPECT_NEAR(s.medianError(), 0.015, 1e-9);  // 1, 1, 2, 3 cm
  long n = 0;
  EXPECT_NEAR(s.medianErrorInBand(&n), 0.01, 1e-9);  // the 2 m edge twice
  EXPECT_EQ(n, 2);
  EXPECT_NEAR(s.recallInRange(2.5, 3.5), 0.5, 1e-12);
  // +1 cm (frame 1, along the sight line) and about 0 (frame 2, across it).
  EXPECT_NEAR(s.medianRangeErrorInRange(1.75, 2.25), 0.005, 1e-4);
}

TEST(PerceptionEval, TruthFromWorldUsesUnperturbedEdgesAndUnmappedAsOptional) {
  World w;
  w.name = "t";
  Wall a;
  a.from = {0, 0};
  a.to = {4, 0};
  a.visible = WallSide::kLeft;
  WallOpening o;
  o.at = 1.0;
  o.width = 1.0;
  o.door = false;
  a.openings.push_back(o);
  w.walls = {a};
  Box chair;
  chair.kind = BoxKind::kChair;
  chair.center = {1, 2};
  chair.size = {0.4, 0.4};
  w.unmapped.push_back(chair);
  w.validate();
  const GlobalMap derived = deriveGlobalMap(w);
  const PerceptionTruth t = perceptionTruthFromWorld(w);
  ASSERT_EQ(t.map.edges.size(), derived.edges.size());
  for (size_t i = 0; i < derived.edges.size(); ++i)
    EXPECT_EQ((t.map.edges[i].p - derived.edges[i].p).norm(), 0.0);
  EXPECT_EQ(t.optional_edges.size(), 4u);
  EXPECT_TRUE(perceptionTruthFromWorld(w, false).optional_edges.empty());
}

// Wall segments (issue 17) against the true wall faces.
TEST(PerceptionEval, WallSegmentsAreScoredAlongTheFaceNormal) {
  // A wall face at y = -1 from x = 0 to 6, and an end wall at x = 6; the robot at (1, 0.2)
  // looking along +x.
  const PerceptionTruth truth =
      truthOf({}, {MapWall{Eigen::Vector2d(0, -1), Eigen::Vector2d(6, -1)},
                   MapWall{Eigen::Vector2d(6, -1), Eigen::Vector2d(6, 1)}});
  const PerceptionView v = view(Pose2(1.0, 0.2, 0.0));
  auto seg = [](Eigen::Vector2d a, Eigen::Vector2d b) {  // map -> base_link at (1, 0.2)
    WallSegment w;
    w.a = a - Eigen::Vector2d(1.0, 0.2);
    w.b = b - Eigen::Vector2d(1.0, 0.2);
    return w;
  };
  const std::vector<WallSegment> walls = {
      seg({2.0, -0.99}, {3.0, -0.99}),  // 1 cm in front of the face: correct, error -0.01
      seg({2.0, -1.10}, {3.0, -1.10}),  // 10 cm behind: not correct, error +0.10
      seg({5.98, -0.5}, {5.98, 0.5}),   // the end wall, 2 cm in front
      seg({2.0, -0.5}, {2.0, 0.5}),     // across the corridor, no face there: 4 m from x = 6
      seg({7.0, -1.0}, {8.0, -1.0}),    // on the face's line, beyond its end: no overlap
  };
  WallEvalOptions o;
  const WallFrameResult f = evaluateWallFrame(truth, v, walls, o);
  ASSERT_EQ(f.matches.size(), 5u);
  EXPECT_EQ(f.segments, 5);
  EXPECT_EQ(f.correct, 2);
  EXPECT_TRUE(f.matches[0].correct);
  EXPECT_EQ(f.matches[0].wall, 0);
  EXPECT_NEAR(f.matches[0].error, -0.01, 1e-9);
  EXPECT_NEAR(f.matches[0].overlap, 1.0, 1e-9);
  EXPECT_FALSE(f.matches[1].correct);
  EXPECT_NEAR(f.matches[1].error, 0.10, 1e-9);
  EXPECT_TRUE(f.matches[2].correct);
  EXPECT_EQ(f.matches[2].wall, 1);
  EXPECT_NEAR(f.matches[2].error, -0.02, 1e-9);
  EXPECT_EQ(f.matches[3].wall, -1);
  EXPECT_EQ(f.matches[4].wall, -1);
  const Eigen::Vector2d cam(1.05, 0.3);
  EXPECT_NEAR(f.matches[0].range, (Eigen::Vector2d(2.5, -0.99) - cam).norm(), 1e-9);

  WallScore score(o);
  score.add(f);
  EXPECT_EQ(score.frames(), 1);
  EXPECT_EQ(score.segments(), 5);
  EXPECT_EQ(score.correct(), 2);
  EXPECT_NEAR(score.precision(), 0.4, 1e-12);
  long n = 0;
  // Segments 0 and 1 lie at 1.94 and 2.02 m, the others nearer than 1 m or beyond 4 m.
  EXPECT_NEAR(score.medianAbsErrorInRange(1, 2.1, &n), 0.055, 1e-9);
  EXPECT_EQ(n, 2);
  EXPECT_NEAR(score.medianErrorInRange(1, 2.1), 0.045, 1e-9);
  EXPECT_NEAR(score.precisionInRange(1, 2.1, &n), 0.5, 1e-12);
  EXPECT_EQ(n, 2);
  EXPECT_TRUE(std::isnan(WallScore(o).precision()));

  o.gate = 0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = {};
  o.search_gate = 0.01;
  try {
    o.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("WallEvalOptions.search_gate"), std::string::npos);
  }
}

// trueEdgeImageContrast: a grey step drawn at the column where the true edge projects.
namespace {

// A 640x480 image of grey `lo` with `hi` right of column u_step on rows [v0, v1).
cv::Mat stepImage(double u_step, int v0, int v1, int lo = 100, int hi = 140) {
  cv::Mat img(480, 640, CV_8UC1, cv::Scalar(lo));
  for (int v = v0; v < v1; ++v)
    for (int u = 0; u < img.cols; ++u)
      if (u > u_step) img.at<uchar>(v, u) = uchar(hi);
  return img;
}

}  // namespace

TEST(PerceptionEval, TrueEdgeContrastOfAStepAtTheProjectedColumn) {
  const PerceptionView v = view();
  // 2 m straight ahead of the left camera: column 319.5; at depth 2 m, height z is on row
  // 239.5 + 210 (1.25 - z).
  const Eigen::Vector2d e = kCam + Eigen::Vector2d(2.0, 0.0);
  EXPECT_NEAR(trueEdgeImageContrast(stepImage(319.5, 0, 480), v, e), 40.0, 0.5);
  // The step over 0.4 m of the line only (z 0.5-0.9): still the full contrast (best window).
  EXPECT_NEAR(trueEdgeImageContrast(stepImage(319.5, 313, 397), v, e), 40.0, 0.5);
  // Over 0.1 m only: shorter than the 0.3 m window, so the median sees no step.
  EXPECT_NEAR(trueEdgeImageContrast(stepImage(319.5, 355, 376), v, e), 0.0, 0.5);
  // A step 20 px away from the projected column is not this edge's contrast.
  EXPECT_NEAR(trueEdgeImageContrast(stepImage(339.5, 0, 480), v, e), 0.0, 0.5);
  // A uniform image: no contrast.
  EXPECT_NEAR(trueEdgeImageContrast(stepImage(1e9, 0, 480), v, e), 0.0, 1e-9);
  // Behind the camera or outside the image: -1.
  EXPECT_EQ(trueEdgeImageContrast(stepImage(319.5, 0, 480), v, kCam - Eigen::Vector2d(2, 0)), -1.0);
  EXPECT_EQ(trueEdgeImageContrast(stepImage(319.5, 0, 480), v, kCam + Eigen::Vector2d(0.1, 2)),
            -1.0);
}

TEST(PerceptionEval, TrueEdgeContrastFollowsTheViewAndRefusesBadInput) {
  // Turned by 0.2 rad: the edge 2 m ahead of the turned camera projects to the centre again.
  const Pose2 pose(0.0, 0.0, 0.2);
  const PerceptionView v = view(pose);
  const Eigen::Isometry3d cam = pose.toIsometry() * v.base_to_left_optical;
  const Eigen::Vector3d ahead = cam * Eigen::Vector3d(0, 0, 2.0);
  const Eigen::Vector2d e = ahead.head<2>();
  EXPECT_NEAR(trueEdgeImageContrast(stepImage(319.5, 0, 480, 60, 30), v, e), 30.0, 0.5);
  EXPECT_THROW(trueEdgeImageContrast(cv::Mat(480, 640, CV_8UC3), v, e), std::invalid_argument);
  EdgeContrastOptions o;
  o.window_m = 0.0;
  try {
    trueEdgeImageContrast(stepImage(319.5, 0, 480), v, e, o);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& ex) {
    EXPECT_NE(std::string(ex.what()).find("EdgeContrastOptions.window_m"), std::string::npos);
  }
}
