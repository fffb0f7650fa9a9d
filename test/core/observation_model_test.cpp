// The observation model on small hand-made maps: matched edges against clutter, negative
// evidence for map edges in view, occlusion by walls, points behind walls, the vanishing-point
// heading, free space (wall slabs, the outside of the building) and option validation.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "edgeloc/core/observation_model.h"

using namespace edgeloc;

namespace {
std::shared_ptr<const GlobalMap> makeMap(
    const std::vector<Eigen::Vector2d>& edges,
    const std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>>& walls) {
  auto g = std::make_shared<GlobalMap>();
  g->name = "test";
  for (const auto& e : edges) {
    MapEdge m;
    m.p = e;
    g->edges.push_back(m);
  }
  for (const auto& w : walls) {
    MapWall m;
    m.a = w.first;
    m.b = w.second;
    g->walls.push_back(m);
  }
  return g;
}
// A closed 10 m x 6 m room (walls on its border).
std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> room() {
  return {{{0, 0}, {10, 0}}, {{10, 0}, {10, 6}}, {{10, 6}, {0, 6}}, {{0, 6}, {0, 0}}};
}
FloorPoint point(const Eigen::Vector2d& p) {
  FloorPoint f;
  f.p = p;
  f.cov = Eigen::Matrix2d::Identity() * 1e-4;
  return f;
}
// The camera at the base looking along x, 60 deg wide, 1 to 4 m deep.
ViewCone cone() {
  ViewCone v;
  v.half_fov = deg2rad(30);
  v.min_depth = 1.0;
  v.max_depth = 4.0;
  return v;
}
const std::vector<ViewCone> kViews = {cone(), cone()};
// The model refuses options `o`, naming `field`.
void expectRefused(const std::shared_ptr<const GlobalMap>& map, const ObservationModelOptions& o,
                   const char* field) {
  try {
    ObservationModel m(map, o);
    FAIL() << field;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}
}  // namespace

TEST(ObservationModel, MatchedEdgesBeatClutterAndAShiftedPose) {
  const auto map = makeMap({{4, 2.5}, {5, 3.5}, {4.5, 3.0}}, room());
  const ObservationModel model(map);
  const Pose2 truth(2.0, 3.0, 0.0);
  std::vector<FloorPoint> pts;
  for (const auto& e : map->edges) pts.push_back(point(truth.inverse() * e.p));
  const ViewEvaluation at = model.evaluate(pts, kViews, truth);
  ASSERT_TRUE(at.possible);
  EXPECT_EQ(at.points, 3);
  EXPECT_EQ(at.matched, 3);
  EXPECT_EQ(at.expected, 3);
  EXPECT_EQ(at.missed, 0);
  // Each match weighs at most log(1 / missing_probability).
  EXPECT_GT(at.log_likelihood, 8.0);
  const ViewEvaluation off = model.evaluate(pts, kViews, Pose2(2.0, 3.4, 0.0));
  EXPECT_LT(off.log_likelihood, at.log_likelihood - 5.0);
  EXPECT_LT(off.matched, 3);
  // One more point that no map edge explains changes nothing (clutter is the baseline).
  pts.push_back(point(Eigen::Vector2d(2.0, -0.3)));
  const ViewEvaluation clutter = model.evaluate(pts, kViews, truth);
  EXPECT_EQ(clutter.matched, 3);
  EXPECT_NEAR(clutter.log_likelihood, at.log_likelihood, 1e-9);
}

TEST(ObservationModel, UnseenMapEdgeInViewIsNegativeEvidence) {
  const Pose2 pose(2.0, 3.0, 0.0);
  const auto one = makeMap({{4, 3.0}}, room());
  const auto two = makeMap({{4, 3.0}, {5, 2.5}}, room());
  const std::vector<FloorPoint> pts = {point(pose.inverse() * Eigen::Vector2d(4, 3.0))};
  const ObservationModel m1(one), m2(two);
  const ViewEvaluation a = m1.evaluate(pts, kViews, pose), b = m2.evaluate(pts, kViews, pose);
  EXPECT_EQ(b.expected, 2);
  EXPECT_EQ(b.missed, 1);
  const ObservationModelOptions& o = m2.options();
  const double pd = o.detection_probability * (1.0 - o.spurious_probability);
  EXPECT_NEAR(b.log_likelihood - a.log_likelihood, std::log(1.0 - pd), 1e-9);
  // Outside the view cone (behind the robot) or beyond its depth it is not expected.
  const auto behind = makeMap({{4, 3.0}, {0.5, 3.0}, {7.5, 3.0}}, room());
  const ViewEvaluation c = ObservationModel(behind).evaluate(pts, kViews, pose);
  EXPECT_EQ(c.expected, 1);
  // Without view cones there is no negative evidence at all.
  EXPECT_EQ(m2.evaluate(pts, {}, pose).expected, 0);
}

TEST(ObservationModel, WallsHideEdgesAndPointsBehindThemAreNotExplained) {
  // A wall across the view at x = 4: the edge at x = 5 is hidden from (2, 3).
  auto walls = room();
  walls.push_back({{4, 1}, {4, 5}});
  const auto map = makeMap({{3.5, 2.8}, {5, 3.0}}, walls);
  const ObservationModel model(map);
  const Pose2 pose(2.0, 3.0, 0.0);
  const std::vector<FloorPoint> seen = {point(pose.inverse() * Eigen::Vector2d(3.5, 2.8))};
  const ViewEvaluation a = model.evaluate(seen, kViews, pose);
  EXPECT_EQ(a.expected, 1) << "the hidden edge is not expected";
  EXPECT_EQ(a.missed, 0);
  // A point observed where the hidden edge stands cannot be explained by it, and costs.
  std::vector<FloorPoint> through = seen;
  through.push_back(point(pose.inverse() * Eigen::Vector2d(5, 3.0)));
  const ViewEvaluation b = model.evaluate(through, kViews, pose);
  EXPECT_EQ(b.matched, 1);
  EXPECT_EQ(b.behind_wall, 1);
  EXPECT_NEAR(b.log_likelihood - a.log_likelihood,
              std::log(model.options().behind_wall_clutter_ratio), 1e-9);
  EXPECT_TRUE(model.occluded(pose.translation(), Eigen::Vector2d(5, 3)));
  EXPECT_FALSE(model.occluded(pose.translation(), Eigen::Vector2d(3.5, 3)));
}

TEST(ObservationModel, FreeSpaceRefusesWallSlabsAndTheOutside) {
  // The room with a 0.9 m door in its south wall: the gap is closed for the outside test.
  auto walls = room();
  walls[0] = {{0, 0}, {4, 0}};
  walls.push_back({{4.9, 0}, {10, 0}});
  const auto map = makeMap({{4, 0}, {4.9, 0}}, walls);
  const ObservationModel model(map);
  EXPECT_TRUE(model.outsideKnown());
  EXPECT_TRUE(model.isFree({5.0, 3.0}));
  EXPECT_TRUE(model.isFree({4.45, 0.5}));
  EXPECT_FALSE(model.isFree({5.0, 0.1})) << "inside the wall slab";
  EXPECT_FALSE(model.isFree({5.0, -2.0})) << "outside the building";
  EXPECT_FALSE(model.isFree({-0.5, 3.0})) << "outside the building";
  EXPECT_FALSE(model.isFree({500.0, 3.0})) << "outside the grid";
  const ViewEvaluation ev = model.evaluate({}, kViews, Pose2(5.0, -2.0, 0.0));
  EXPECT_FALSE(ev.possible);
  EXPECT_TRUE(std::isinf(ev.log_likelihood));
  EXPECT_FALSE(model.motionAllowed({5.0, 3.0}, {5.0, -1.0}));
  EXPECT_TRUE(model.motionAllowed({5.0, 3.0}, {6.0, 2.0}));
  // A map whose walls do not close anything: no outside test, only the slabs.
  const auto open = makeMap({{1, 1}}, {{{0, 0}, {10, 0}}});
  const ObservationModel m2(open);
  EXPECT_FALSE(m2.outsideKnown());
  EXPECT_TRUE(m2.isFree({5.0, 1.0}));
  EXPECT_TRUE(m2.isFree({5.0, -0.5}));
  EXPECT_FALSE(m2.isFree({5.0, 0.05}));
}

TEST(ObservationModel, VanishingPointHeadingWeighsTheHeading) {
  const auto map = makeMap({{4, 3.0}}, room());
  const ObservationModel model(map);
  HeadingObs h;
  h.valid = true;
  h.heading = 0.0;
  h.variance = std::pow(deg2rad(0.3), 2);
  const ViewEvaluation right = model.evaluate({}, {}, Pose2(5, 3, 0.0), h);
  const ViewEvaluation turned = model.evaluate({}, {}, Pose2(5, 3, deg2rad(9)), h);
  const ViewEvaluation manhattan = model.evaluate({}, {}, Pose2(5, 3, kPi / 2), h);
  EXPECT_GT(right.log_likelihood - turned.log_likelihood, 5.0);
  EXPECT_NEAR(right.log_likelihood, manhattan.log_likelihood, 1e-9) << "a quarter turn is alike";
  EXPECT_NEAR(turned.heading_error, -deg2rad(9), 1e-9);
  // The outlier floor: a wrong frame costs at most -log(heading_outlier_probability).
  EXPECT_GT(turned.log_likelihood, std::log(model.options().heading_outlier_probability) - 1e-9);
}

TEST(ObservationModel, OptionsValidated) {
  const auto map = makeMap({{4, 3.0}}, room());
  auto expectBad = [&](const ObservationModelOptions& o, const char* field) {
    expectRefused(map, o, field);
  };
  ObservationModelOptions o;
  o.detection_probability = 0.0;
  expectBad(o, "detection_probability");
  o = ObservationModelOptions();
  o.clutter_density = std::nan("");
  expectBad(o, "clutter_density");
  o = ObservationModelOptions();
  o.behind_wall_clutter_ratio = 0.0;
  expectBad(o, "behind_wall_clutter_ratio");
  o = ObservationModelOptions();
  o.robot_radius = -0.1;
  expectBad(o, "robot_radius");
  EXPECT_THROW(ObservationModel(std::make_shared<GlobalMap>()), std::invalid_argument);
}

TEST(ObservationModel, PerPointBooksAddUpToTheLikelihood) {
  // Three edges in view, one of them never seen, a point behind a wall and one of clutter.
  auto walls = room();
  walls.push_back({{6, 1}, {6, 5}});
  const auto map = makeMap({{4, 2.5}, {5, 3.5}, {4.5, 3.0}}, walls);
  const ObservationModel model(map);
  const Pose2 pose(2.0, 3.0, 0.0);
  std::vector<FloorPoint> pts = {point(pose.inverse() * Eigen::Vector2d(4, 2.5)),
                                 point(pose.inverse() * Eigen::Vector2d(5, 3.5)),
                                 point(pose.inverse() * Eigen::Vector2d(3.5, 2.0)),
                                 point(pose.inverse() * Eigen::Vector2d(7.0, 3.0))};
  const ViewEvaluation ev = model.evaluate(pts, kViews, pose);
  ASSERT_EQ(ev.point_edge.size(), pts.size());
  ASSERT_EQ(ev.point_gain.size(), pts.size());
  EXPECT_EQ(ev.point_edge[0], 0);
  EXPECT_EQ(ev.point_edge[1], 1);
  EXPECT_EQ(ev.point_edge[2], -1) << "clutter";
  EXPECT_DOUBLE_EQ(ev.point_gain[2], 0.0);
  EXPECT_EQ(ev.point_edge[3], -1) << "behind the wall at x = 6";
  EXPECT_NEAR(ev.point_gain[3], std::log(model.options().behind_wall_clutter_ratio), 1e-12);
  ASSERT_EQ(ev.missed_edges.size(), 1u);
  EXPECT_EQ(ev.missed_edges[0], 2);
  // Every expected edge adds log(1 - p_d); a match of one takes it back in its gain.
  EXPECT_EQ(ev.expected, 3);
  double sum = ev.miss_term * ev.expected;
  for (double g : ev.point_gain) sum += g;
  EXPECT_NEAR(sum, ev.log_likelihood, 1e-9) << "no heading: the books are the whole likelihood";
}

TEST(ObservationModel, ASurveyedEdgeALittleInsideItsOwnWallIsStillInSight) {
  // A 0.4 m pillar, its faces surveyed apart from its corner edges: the north-east corner edge
  // lies 2 cm inside the pillar. From (2, 3.5) the north face is seen at a grazing angle, and
  // the sight line to that edge crosses the north face 24 cm before it; a line to a point
  // 7.5 cm beside the edge (2.5 position_sigma, its survey error) is clear: in sight. The
  // south-east corner, 8.5 cm inside the pillar's outline seen from there, stays hidden.
  auto walls = room();
  walls.push_back({{4.3, 3.0}, {4.3, 3.4}});  // west face
  walls.push_back({{4.3, 3.4}, {4.7, 3.4}});  // north face
  walls.push_back({{4.7, 3.4}, {4.7, 3.0}});  // east face
  walls.push_back({{4.7, 3.0}, {4.3, 3.0}});  // south face
  const Eigen::Vector2d grazing(4.68, 3.39), back(4.7, 3.0);
  const auto map = makeMap({grazing, back}, walls);
  const ObservationModel model(map);
  const Pose2 pose(2.0, 3.5, 0.0);
  const ViewEvaluation none = model.evaluate({}, kViews, pose);
  EXPECT_EQ(none.expected, 1) << "the grazing edge is expected, the back corner is not";
  ASSERT_EQ(none.missed_edges.size(), 1u);
  EXPECT_EQ(map->edges[none.missed_edges[0]].p, grazing);
  // Seen, it is explained.
  const ViewEvaluation seen =
      model.evaluate({point(pose.inverse() * Eigen::Vector2d(4.69, 3.405))}, kViews, pose);
  EXPECT_EQ(seen.matched, 1);
  EXPECT_EQ(seen.missed, 0);
  // Nearer, from (3, 3.5), the back corner is 14 cm inside the outline: hidden.
  const ViewEvaluation nearer = model.evaluate({}, kViews, Pose2(3.0, 3.5, 0.0));
  for (int e : nearer.missed_edges) EXPECT_NE(map->edges[e].p, back);
  EXPECT_TRUE(model.occluded(Eigen::Vector2d(3.0, 3.5), back));
}

namespace {
// A floor-wall junction from a to b (base_link) seen from the camera at the origin.
WallSegment junction(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double sigma = 0.01) {
  WallSegment w;
  w.a = a;
  w.b = b;
  const Eigen::Vector2d t = (b - a).normalized();
  w.normal = Eigen::Vector2d(-t.y(), t.x());
  if (w.normal.dot(0.5 * (a + b)) < 0.0) w.normal = -w.normal;
  w.sigma_normal = sigma;
  w.sigma_along = 0.15;
  return w;
}
// The two side walls of a corridor 2 m wide along x, y in [0, 2], seen from (x, 1).
std::vector<WallSegment> corridorJunctions(const Pose2& truth) {
  const Pose2 inv = truth.inverse();
  return {junction(inv * Eigen::Vector2d(truth.x + 0.8, 2.0),
                   inv * Eigen::Vector2d(truth.x + 3.0, 2.0)),
          junction(inv * Eigen::Vector2d(truth.x + 0.8, 0.0),
                   inv * Eigen::Vector2d(truth.x + 3.0, 0.0))};
}
std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> corridor() {
  return {{{0, 0}, {20, 0}}, {{20, 0}, {20, 2}}, {{20, 2}, {0, 2}}, {{0, 2}, {0, 0}}};
}
}  // namespace

TEST(ObservationModel, WallJunctionsFixTheAcrossCorridorPositionNotTheAlongOne) {
  const auto map = makeMap({{15, 0}}, corridor());
  const ObservationModel model(map);
  const Pose2 truth(5.0, 1.0, 0.0);
  const std::vector<WallSegment> segs = corridorJunctions(truth);
  const std::vector<FloorPoint> none;
  const ViewEvaluation at =
      model.evaluate(none, kViews, truth, HeadingObs(), Eigen::Matrix3d::Zero(), &segs);
  ASSERT_TRUE(at.possible);
  EXPECT_EQ(at.wall_segments, 2);
  EXPECT_EQ(at.walls_matched, 2);
  ASSERT_EQ(at.wall_matches.size(), 2u);
  EXPECT_GT(at.wall_log_likelihood, 2.0);
  EXPECT_NEAR(at.log_likelihood, at.wall_log_likelihood, 1e-9);
  for (const WallMatch& m : at.wall_matches) {
    EXPECT_NEAR(m.residual, 0.0, 1e-9);
    // The jacobian: the residual grows as the pose moves towards the face it is behind.
    EXPECT_NEAR(std::abs(m.jacobian(1)), 1.0, 1e-9);
    EXPECT_NEAR(m.jacobian(0), 0.0, 1e-9);
  }
  // 5 cm across: both faces explain their lines worse; 1 m along: the same view (a corridor).
  const ViewEvaluation across = model.evaluate(none, kViews, Pose2(5.0, 1.05, 0.0), HeadingObs(),
                                               Eigen::Matrix3d::Zero(), &segs);
  const ViewEvaluation along = model.evaluate(none, kViews, Pose2(6.0, 1.0, 0.0), HeadingObs(),
                                              Eigen::Matrix3d::Zero(), &segs);
  EXPECT_LT(across.log_likelihood, at.log_likelihood - 4.0);
  EXPECT_NEAR(along.log_likelihood, at.log_likelihood, 1e-9);
  for (const WallMatch& m : across.wall_matches) EXPECT_NEAR(std::abs(m.residual), 0.05, 1e-9);
  // The same lines seen three times (three local maps) are one measurement, not three.
  std::vector<WallSegment> thrice;
  for (int k = 0; k < 3; ++k) thrice.insert(thrice.end(), segs.begin(), segs.end());
  const ViewEvaluation three = model.evaluate(none, kViews, Pose2(5.0, 1.05, 0.0), HeadingObs(),
                                              Eigen::Matrix3d::Zero(), &thrice);
  EXPECT_EQ(three.walls_matched, 6);
  EXPECT_NEAR(three.log_likelihood, across.log_likelihood, 1e-9);
  // Off: nothing.
  ObservationModelOptions o;
  o.use_walls = false;
  const ObservationModel off(map, o);
  const ViewEvaluation none_ev =
      off.evaluate(none, kViews, truth, HeadingObs(), Eigen::Matrix3d::Zero(), &segs);
  EXPECT_EQ(none_ev.log_likelihood, 0.0);
  EXPECT_TRUE(off.matchWalls(segs, Eigen::Vector2d::Zero(), truth).empty());
}

TEST(ObservationModel, AJunctionBehindAWallIsPenalisedOneInFreeSpaceIsClutter) {
  const auto map = makeMap({{15, 0}}, corridor());
  const ObservationModel model(map);
  const Pose2 pose(5.0, 1.0, 0.0);
  const std::vector<FloorPoint> none;
  // 1 m beyond the left wall (y = 3): seen through it.
  const std::vector<WallSegment> behind = {junction({1.0, 2.0}, {3.0, 2.0})};
  const ViewEvaluation b =
      model.evaluate(none, kViews, pose, HeadingObs(), Eigen::Matrix3d::Zero(), &behind);
  EXPECT_EQ(b.walls_matched, 0);
  EXPECT_EQ(b.walls_behind, 1);
  EXPECT_NEAR(b.log_likelihood, std::log(model.options().behind_wall_clutter_ratio), 1e-9);
  // In the middle of the corridor (a floor tile's edge): no wall explains it, no cost.
  const std::vector<WallSegment> tile = {junction({1.0, 0.5}, {3.0, 0.5})};
  const ViewEvaluation t =
      model.evaluate(none, kViews, pose, HeadingObs(), Eigen::Matrix3d::Zero(), &tile);
  EXPECT_EQ(t.walls_matched, 0);
  EXPECT_EQ(t.walls_behind, 0);
  EXPECT_EQ(t.log_likelihood, 0.0);
  // A line across the view (the end wall's direction) is never matched to a side wall.
  const std::vector<WallSegment> turned = {junction({1.0, 0.9}, {1.05, 1.0})};
  EXPECT_TRUE(model.matchWalls(turned, Eigen::Vector2d::Zero(), pose).empty());
}

TEST(ObservationModel, WallOptionsValidated) {
  const auto map = makeMap({{15, 0}}, corridor());
  struct Bad {
    const char* field;
    void (*set)(ObservationModelOptions&);
  };
  const Bad bad[] = {
      {"wall_detection_probability",
       [](ObservationModelOptions& o) { o.wall_detection_probability = 0.0; }},
      {"wall_clutter_density", [](ObservationModelOptions& o) { o.wall_clutter_density = -1.0; }},
      {"wall_position_sigma", [](ObservationModelOptions& o) { o.wall_position_sigma = 0.0; }},
      {"wall_max_angle", [](ObservationModelOptions& o) { o.wall_max_angle = 1.0; }},
      {"wall_max_distance", [](ObservationModelOptions& o) { o.wall_max_distance = std::nan(""); }},
      {"wall_min_overlap", [](ObservationModelOptions& o) { o.wall_min_overlap = -0.1; }},
      {"wall_max_gain", [](ObservationModelOptions& o) { o.wall_max_gain = 0.0; }},
  };
  for (const Bad& b : bad) {
    ObservationModelOptions o;
    b.set(o);
    expectRefused(map, o, b.field);
  }
}

TEST(ObservationModel, ALineInFrontOfAFaceIsNotAveragedIntoIt) {
  const auto map = makeMap({{15, 0}}, corridor());
  const ObservationModel model(map);
  const Pose2 truth(5.0, 1.0, 0.0);
  // The junction at y = 2 and a floor tile's edge 15 cm in front of it (y = 1.85).
  const std::vector<WallSegment> segs = {junction({1.0, 1.0}, {3.0, 1.0}),
                                         junction({1.0, 0.85}, {3.0, 0.85})};
  const auto m =
      model.matchWalls(segs, Eigen::Vector2d::Zero(), truth, Eigen::Matrix3d::Identity() * 1e-4);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0].sightings, 1);
  EXPECT_NEAR(m[0].residual, 0.0, 1e-9);
  // Seen alone from a pose 3 cm off with a tight covariance, the tile's edge is clutter (it
  // fits the face worse than clutter does), not a pull on the pose.
  const std::vector<WallSegment> tile = {junction({1.0, 0.85}, {3.0, 0.85})};
  EXPECT_TRUE(model
                  .matchWalls(tile, Eigen::Vector2d::Zero(), Pose2(5.0, 1.03, 0.0),
                              Eigen::Matrix3d::Identity() * 1e-4)
                  .empty());
}
