// MapFuser (thesis step 5): odometry motion of old points, Mahalanobis pairing and
// covariance-weighted averaging, unpaired points added, unseen points dropped.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "edgeloc/core/fusion.h"

using namespace edgeloc;

namespace {
FloorPoint pt(double x, double y, double var = 1e-4, float score = 10.0f) {
  FloorPoint p;
  p.p = {x, y};
  p.cov = Eigen::Matrix2d::Identity() * var;
  p.score = score;
  return p;
}
LocalMap lm(double stamp, std::vector<FloorPoint> pts) {
  LocalMap m;
  m.stamp = stamp;
  m.points = std::move(pts);
  return m;
}
}  // namespace

TEST(Fusion, OldPointsMovedWithOdometryExactly) {
  MapFuserOptions o;
  o.min_observations = 1;
  o.odom_noise_per_m = 0.0;
  MapFuser f(o);
  // A world point at (3, 1) in odom; the robot moves and turns between the maps.
  const Eigen::Vector2d w(3.0, 1.0);
  const Pose2 o0(0.0, 0.0, 0.0), o1(0.2, 0.05, deg2rad(10));
  f.addLocalMap(lm(0.0, {pt((o0.inverse() * w).x(), (o0.inverse() * w).y())}), o0);
  f.addLocalMap(lm(0.5, {}), o1);
  const MatureMap m = f.mature();
  ASSERT_EQ(m.points.size(), 1u);
  const Eigen::Vector2d expect = o1.inverse() * w;
  EXPECT_NEAR(m.points[0].p.x(), expect.x(), 1e-12);
  EXPECT_NEAR(m.points[0].p.y(), expect.y(), 1e-12);
  // Covariance rotated with the frame: an anisotropic one turns by -10 deg.
  MapFuser g(o);
  FloorPoint a = pt(2, 0);
  a.cov << 4e-4, 0, 0, 1e-4;
  g.addLocalMap(lm(0.0, {a}), o0);
  g.addLocalMap(lm(0.5, {}), o1);
  const Eigen::Matrix2d R = o1.rotation().transpose();
  EXPECT_TRUE(g.mature().points[0].cov.isApprox(R * a.cov * R.transpose(), 1e-12));
  EXPECT_EQ(m.stamp, 0.5);
  EXPECT_EQ(m.maps_merged, 2u);
  EXPECT_NEAR(m.distance_travelled, std::hypot(0.2, 0.05), 1e-12);
}

TEST(Fusion, PairsAveragedByCovarianceUnpairedAddedUnseenDropped) {
  MapFuserOptions o;  // min_observations 2
  o.odom_noise_per_m = 0.0;
  MapFuser f(o);
  const Pose2 id;
  FloorPoint a = pt(2.0, 0.0, 1e-4), b = pt(2.02, 0.0, 3e-4);
  f.addLocalMap(lm(0.0, {a, pt(3.0, 1.0)}), id);
  f.addLocalMap(lm(0.3, {b, pt(1.0, -1.0)}), id);
  // Only one map held: everything is published.
  MapFuser single(o);
  single.addLocalMap(lm(0.0, {a, pt(3.0, 1.0)}), id);
  EXPECT_EQ(single.mature().points.size(), 2u);

  const MatureMap m = f.mature();
  ASSERT_EQ(m.points.size(), 1u) << "the two unpaired points were seen once only";
  // Information-weighted mean: (2/1e-4 + 2.02/3e-4) / (1/1e-4 + 1/3e-4) = 2.005.
  EXPECT_NEAR(m.points[0].p.x(), 2.005, 1e-9);
  EXPECT_NEAR(m.points[0].cov(0, 0), 1.0 / (1.0 / 1e-4 + 1.0 / 3e-4), 1e-12);
  EXPECT_EQ(m.points[0].observations, 2u);

  // With min_observations 1 the unpaired points are added.
  MapFuserOptions o1 = o;
  o1.min_observations = 1;
  MapFuser g(o1);
  g.addLocalMap(lm(0.0, {a, pt(3.0, 1.0)}), id);
  g.addLocalMap(lm(0.3, {b, pt(1.0, -1.0)}), id);
  EXPECT_EQ(g.mature().points.size(), 3u);
}

TEST(Fusion, GateRefusesFarPairsAndPairsOneToOne) {
  MapFuserOptions o;
  o.min_observations = 1;
  const auto fused = fusePointSets({{pt(0, 0)}, {pt(0.1, 0.0), pt(0.005, 0.0)}}, o);
  // sigma 1 cm each: 0.1 m is 7 sigma (refused), 5 mm is inside; one-to-one: 2 points.
  ASSERT_EQ(fused.size(), 2u);
  EXPECT_NEAR(fused[0].p.x(), 0.0025, 1e-9);
  EXPECT_EQ(fused[0].observations, 2u);
  EXPECT_EQ(fused[1].observations, 1u);
}

TEST(Fusion, KeepsLastMapsWithinTravelAndHeading) {
  MapFuserOptions o;
  MapFuser f(o);
  for (int i = 0; i < 5; ++i) f.addLocalMap(lm(i * 0.5, {pt(2, 0)}), Pose2(0.1 * i, 0, 0));
  EXPECT_EQ(f.mapsHeld(), 3u);
  f.addLocalMap(lm(3.0, {pt(2, 0)}), Pose2(1.0, 0, 0));  // a 0.6 m jump: older maps go
  EXPECT_EQ(f.mapsHeld(), 1u);
  HeadingObs h;
  h.valid = true;
  h.stamp = 2.9;
  h.heading = 0.05;
  f.addHeading(h);
  HeadingObs far = h;
  far.stamp = 1.0;
  far.heading = 0.2;
  f.addHeading(far);
  const MatureMap m = f.mature();
  EXPECT_TRUE(m.heading.valid);
  EXPECT_DOUBLE_EQ(m.heading.heading, 0.05);
  EXPECT_THROW(f.addLocalMap(lm(1.0, {}), Pose2()), std::invalid_argument);
  const FloatGrid g = f.scoreGrid();
  EXPECT_NEAR(sampleBilinear(g, 2.0, 0.0), 10.0, 0.15);
}

TEST(Fusion, ValidateNamesField) {
  MapFuserOptions o;
  o.max_travel = 0;
  try {
    MapFuser f(o);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_travel"), std::string::npos);
  }
}

// Issue 13: an odometry tf with y = inf must not get into the fusion (it poisoned every map
// kept, so the mature maps carried non-finite points until the maps aged out).
TEST(Fusion, NonFiniteOdometryIsRefusedAndTheFusionStaysFinite) {
  MapFuserOptions o;
  o.min_observations = 1;
  MapFuser f(o);
  const double inf = std::numeric_limits<double>::infinity();
  f.addLocalMap(lm(0.0, {pt(2.0, 0.5)}), Pose2(0.0, 0.0, 0.0));
  try {
    f.addLocalMap(lm(0.1, {pt(2.0, 0.5)}), Pose2(0.01, inf, 0.0));
    FAIL() << "inf odometry accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("not finite"), std::string::npos) << e.what();
  }
  EXPECT_THROW(f.addLocalMap(lm(0.2, {}), Pose2(std::nan(""), 0.0, 0.0)), std::invalid_argument);
  f.addLocalMap(lm(0.3, {pt(1.98, 0.5)}), Pose2(0.02, 0.0, 0.0));
  const MatureMap m = f.mature();
  EXPECT_EQ(m.maps_merged, 2u);
  for (const auto& p : m.points) EXPECT_TRUE(p.p.allFinite() && p.cov.allFinite());
  EXPECT_TRUE(std::isfinite(m.distance_travelled));
}

// Wall segments (issue 17, part 1) are carried into the newest frame, not fused.
TEST(MapFuser, WallSegmentsAreMovedIntoTheNewestFrame) {
  MapFuserOptions o;
  o.wall_min_observations = 1;  // the two sightings below are not of one line
  MapFuser f(o);
  LocalMap m1;
  m1.stamp = 1.0;
  WallSegment w;
  w.a = Eigen::Vector2d(2.0, -1.0);
  w.b = Eigen::Vector2d(3.0, -1.0);
  w.normal = Eigen::Vector2d(0.0, -1.0);
  m1.walls.push_back(w);
  f.addLocalMap(m1, Pose2(0, 0, 0));
  LocalMap m2 = m1;
  m2.stamp = 2.0;
  f.addLocalMap(m2, Pose2(0.2, 0.0, kPi / 2));  // moved 0.2 m along x, turned left
  const MatureMap mm = f.mature();
  ASSERT_EQ(mm.walls.size(), 2u);
  // The first map's wall, seen from the newest base: (2 - 0.2, -1) rotated by -90 deg.
  EXPECT_NEAR((mm.walls[0].a - Eigen::Vector2d(-1.0, -1.8)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((mm.walls[0].normal - Eigen::Vector2d(-1.0, 0.0)).norm(), 0.0, 1e-9);
  EXPECT_GT(mm.walls[0].sigma_normal, w.sigma_normal);    // odometry noise over 0.2 m
  EXPECT_NEAR((mm.walls[1].a - w.a).norm(), 0.0, 1e-12);  // the newest map's own
  EXPECT_TRUE(mm.points.empty());
}

TEST(MapFuser, AWallSegmentIsKeptWhenAnotherFusedMapSawTheSameLine) {
  MapFuser f;
  WallSegment w;
  w.a = Eigen::Vector2d(2.0, -1.0);
  w.b = Eigen::Vector2d(3.0, -1.0);
  w.normal = Eigen::Vector2d(0.0, -1.0);
  w.sigma_normal = 0.01;
  w.group = 1;
  // The same junction from 0.1 m further on (1 cm of noise across it), and a line seen once.
  LocalMap m1, m2;
  m1.stamp = 1.0;
  m1.walls = {w};
  WallSegment w2 = w;
  w2.a = Eigen::Vector2d(1.9, -1.01);
  w2.b = Eigen::Vector2d(2.9, -1.01);
  WallSegment once = w;
  once.a = Eigen::Vector2d(1.5, 0.6);
  once.b = Eigen::Vector2d(2.5, 0.6);
  once.normal = Eigen::Vector2d(0.0, 1.0);
  m2.stamp = 2.0;
  m2.walls = {w2, once};
  f.addLocalMap(m1, Pose2(0, 0, 0));
  // One map held: the cap lets its lines through.
  EXPECT_EQ(f.mature().walls.size(), 1u);
  f.addLocalMap(m2, Pose2(0.1, 0.0, 0.0));
  const MatureMap mm = f.mature();
  ASSERT_EQ(mm.walls.size(), 2u);  // both sightings of the junction; the single line dropped
  for (const WallSegment& s : mm.walls) {
    EXPECT_EQ(s.observations, 2u);
    EXPECT_NEAR(s.a.y(), -1.0, 0.011);
  }
  // Another group (an across line) or 0.1 m away along the normal: not the same line.
  WallSegment far = w2;
  far.a.y() = far.b.y() = -1.1;
  WallSegment across = w2;
  across.group = 2;
  for (const WallSegment& other : {far, across}) {
    MapFuser g;
    g.addLocalMap(m1, Pose2(0, 0, 0));
    LocalMap m3 = m2;
    m3.walls = {other};
    g.addLocalMap(m3, Pose2(0.1, 0.0, 0.0));
    EXPECT_TRUE(g.mature().walls.empty());
  }
  MapFuserOptions bad;
  bad.wall_gate_angle = 0.0;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
  bad = MapFuserOptions();
  bad.wall_min_observations = 0;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}
