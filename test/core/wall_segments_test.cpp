// Wall segments from the floor-wall junction (issue 17, part 1) on synthetic geometry: a known
// camera pose, floor lines projected into both images.
#include "edgeloc/core/wall_segments.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "edgeloc/core/edge_stereo.h"
#include "edgeloc/core/geometry.h"
#include "edgeloc/core/head.h"

using namespace edgeloc;

namespace {

StereoModel wallsModel() {
  StereoModel m;
  m.fx = m.fy = 420;
  m.cx = 319.5;
  m.cy = 239.5;
  m.width = 640;
  m.height = 480;
  m.baseline = nominalB21Head().baseline;
  return m;
}

// Pixel of a base_link point in the camera `T` (maps optical into base_link).
Eigen::Vector2d project(const StereoModel& m, const Eigen::Isometry3d& T,
                        const Eigen::Vector3d& p) {
  const Eigen::Vector3d c = T.inverse() * p;
  return Eigen::Vector2d(m.cx + m.fx * c.x() / c.z(), m.cy + m.fy * c.y() / c.z());
}

// The image segment of the 3D line p-q, oriented as the detector orients it.
Segment segmentOf(const StereoModel& m, const Eigen::Isometry3d& T, const Eigen::Vector3d& p,
                  const Eigen::Vector3d& q) {
  Segment s;
  s.p1 = project(m, T, p);
  s.p2 = project(m, T, q);
  const Eigen::Vector2d d = s.p2 - s.p1;
  if (d.y() < 0 || (d.y() == 0 && d.x() < 0)) std::swap(s.p1, s.p2);
  s.length = (s.p2 - s.p1).norm();
  s.contrast = 40;
  s.contrast_sign = 1;
  return s;
}

struct Scene {
  StereoModel m = wallsModel();
  HeadGeometry head = nominalB21Head();
  Eigen::Isometry3d L, R;
  Scene(double pan, double tilt)
      : L(nominalB21Head().baseToLeftOptical(pan, tilt)),
        R(nominalB21Head().baseToRightOptical(pan, tilt)) {}
};

}  // namespace

TEST(WallSegments, FloorPointOfPixelInvertsTheProjection) {
  const Scene sc(0.2, 0.12);
  const Intrinsics K{sc.m.fx, sc.m.fy, sc.m.cx, sc.m.cy};
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> X(1.5, 4.0), Y(-1.0, 1.0);
  for (int k = 0; k < 50; ++k) {
    const Eigen::Vector3d p(X(rng), Y(rng), 0.0);
    const Eigen::Vector2d px = project(sc.m, sc.L, p);
    Eigen::Vector2d f;
    ASSERT_TRUE(floorPointOfPixel(K, sc.L, px.x(), px.y(), 0.02, &f));
    EXPECT_NEAR((f - p.head<2>()).norm(), 0.0, 1e-9);
  }
}

TEST(WallSegments, RaysAboveTheHorizonAreRefused) {
  const Scene sc(0.0, 0.0);
  const Intrinsics K{sc.m.fx, sc.m.fy, sc.m.cx, sc.m.cy};
  const double h = sc.L.translation().z();
  Eigen::Vector2d f(7, 7);
  for (double z : {h + 0.5, h, h - 0.01}) {  // above, on and 0.14 deg below the horizon at 4 m
    const Eigen::Vector2d px = project(sc.m, sc.L, Eigen::Vector3d(4.0, 0.3, z));
    EXPECT_FALSE(floorPointOfPixel(K, sc.L, px.x(), px.y(), 0.02, &f)) << z;
  }
  EXPECT_EQ(f, Eigen::Vector2d(7, 7));  // untouched
  // A camera below the floor sees no floor.
  Eigen::Isometry3d under = sc.L;
  under.translation().z() = -0.1;
  EXPECT_FALSE(floorPointOfPixel(K, under, sc.m.cx, sc.m.height - 1.0, 0.02, &f));
}

TEST(WallSegments, AProjectedJunctionComesBackAtItsFloorPosition) {
  // The junction of a corridor's right wall (y = -0.9 m) from 2.5 m to 3.6 m ahead, seen by a
  // panned and tilted head: an oblique line, checked against the right image.
  const Scene sc(-0.15, 0.1);
  const Eigen::Vector3d p(2.5, -0.9, 0.0), q(3.6, -0.9, 0.0);
  GroupedSegments g;
  g.along.push_back(segmentOf(sc.m, sc.L, p, q));
  const std::vector<Segment> right = {segmentOf(sc.m, sc.R, p, q)};
  WallSegmentStats st;
  const auto walls = extractWallSegments(g, right, sc.m, sc.L, WallSegmentOptions{}, &st);
  ASSERT_EQ(walls.size(), 1u);
  const WallSegment& w = walls[0];
  const bool same = (w.a - p.head<2>()).norm() < 1e-6;
  EXPECT_NEAR(((same ? w.a : w.b) - p.head<2>()).norm(), 0.0, 1e-6);
  EXPECT_NEAR(((same ? w.b : w.a) - q.head<2>()).norm(), 0.0, 1e-6);
  EXPECT_NEAR(w.normal.y(), -1.0, 1e-6);  // away from the camera, into the wall
  EXPECT_TRUE(w.stereo_checked);
  EXPECT_NEAR(w.disparity_residual_px, 0.0, 1e-6);
  EXPECT_EQ(w.group, 1);
  EXPECT_GT(w.sigma_normal, 0.0);
  EXPECT_LT(w.sigma_normal, 0.03);
  EXPECT_NEAR(w.cov.determinant(), std::pow(w.sigma_normal * w.sigma_along, 2), 1e-12);
  EXPECT_EQ(st.candidates, 1);
  EXPECT_EQ(st.accepted, 1);
  EXPECT_EQ(st.accepted_checked, 1);
}

TEST(WallSegments, AnAcrossLineComesBackUncheckedAndIsRefusedWhenStereoIsRequired) {
  const Scene sc(0.0, 0.1);
  const Eigen::Vector3d p(3.0, -0.6, 0.0), q(3.0, 0.7, 0.0);
  GroupedSegments g;
  g.across.push_back(segmentOf(sc.m, sc.L, p, q));
  WallSegmentOptions o;
  auto walls = extractWallSegments(g, {}, sc.m, sc.L, o);
  ASSERT_EQ(walls.size(), 1u);
  EXPECT_FALSE(walls[0].stereo_checked);
  EXPECT_NEAR(std::abs(walls[0].midpoint().x() - 3.0), 0.0, 1e-6);
  EXPECT_NEAR(walls[0].normal.x(), 1.0, 1e-6);
  EXPECT_EQ(walls[0].group, 2);
  o.require_stereo = true;
  WallSegmentStats st;
  walls = extractWallSegments(g, {}, sc.m, sc.L, o, &st);
  EXPECT_TRUE(walls.empty());
  EXPECT_EQ(st.unchecked, 1);
}

TEST(WallSegments, TheNormalSigmaGrowsWithRange) {
  const Scene sc(0.0, 0.1);
  double last = 0.0;
  for (double x : {1.8, 2.5, 3.2, 3.9}) {
    GroupedSegments g;
    g.across.push_back(
        segmentOf(sc.m, sc.L, Eigen::Vector3d(x, -0.5, 0.0), Eigen::Vector3d(x, 0.5, 0.0)));
    const auto walls = extractWallSegments(g, {}, sc.m, sc.L, WallSegmentOptions{});
    ASSERT_EQ(walls.size(), 1u) << x;
    EXPECT_GT(walls[0].sigma_normal, last) << x;
    last = walls[0].sigma_normal;
  }
  // The tilt sigma of 3 mrad alone moves a floor point at range d by (d^2 + h^2) / h * 3e-3:
  // about 4 cm at 3.9 m with the camera 1.25 m up.
  EXPECT_GT(last, 0.01);
}

TEST(WallSegments, ALineAboveTheFloorFailsTheStereoCheck) {
  // A baseboard's top edge (10 cm above the floor) along the wall: its right-image line sits
  // at its own disparity, larger than the floor predicts.
  const Scene sc(-0.15, 0.1);
  const Eigen::Vector3d p(2.5, -0.9, 0.1), q(3.6, -0.9, 0.1);
  GroupedSegments g;
  g.along.push_back(segmentOf(sc.m, sc.L, p, q));
  WallSegmentStats st;
  const auto walls =
      extractWallSegments(g, {segmentOf(sc.m, sc.R, p, q)}, sc.m, sc.L, WallSegmentOptions{}, &st);
  EXPECT_TRUE(walls.empty());
  EXPECT_EQ(st.stereo, 1);
}

TEST(WallSegments, AnUncheckedLineJustBehindAnotherIsRefused) {
  // An end wall 3 m ahead: its junction and its baseboard top (10 cm up), both horizontal in the
  // image; the top lands on the floor behind the junction.
  const Scene sc(0.0, 0.1);
  GroupedSegments g;
  g.across.push_back(
      segmentOf(sc.m, sc.L, Eigen::Vector3d(3.0, -0.8, 0.1), Eigen::Vector3d(3.0, 0.8, 0.1)));
  g.across.push_back(
      segmentOf(sc.m, sc.L, Eigen::Vector3d(3.0, -0.8, 0.0), Eigen::Vector3d(3.0, 0.8, 0.0)));
  WallSegmentOptions o;
  WallSegmentStats st;
  auto walls = extractWallSegments(g, {}, sc.m, sc.L, o, &st);
  ASSERT_EQ(walls.size(), 1u);
  EXPECT_NEAR(walls[0].midpoint().x(), 3.0, 1e-6);
  EXPECT_EQ(st.behind, 1);
  o.behind_max = 0;  // rule off: both come back
  EXPECT_EQ(extractWallSegments(g, {}, sc.m, sc.L, o).size(), 2u);
}

TEST(WallSegments, ACheckedLineJustBehindAnotherIsRefused) {
  // A side wall's junction and a line 3 cm up on its baseboard, both oblique with their
  // right-image partners: the stereo check passes both (the upper one is 0.5-0.8 px nearer than
  // the floor puts it), the upper one lands 2.5 cm behind on the floor.
  const Scene sc(-0.15, 0.1);
  GroupedSegments g;
  std::vector<Segment> right;
  for (double z : {0.03, 0.0}) {
    const Eigen::Vector3d p(2.5, -0.9, z), q(3.6, -0.9, z);
    g.along.push_back(segmentOf(sc.m, sc.L, p, q));
    right.push_back(segmentOf(sc.m, sc.R, p, q));
  }
  WallSegmentOptions o;
  WallSegmentStats st;
  const auto walls = extractWallSegments(g, right, sc.m, sc.L, o, &st);
  ASSERT_EQ(walls.size(), 1u);
  EXPECT_NEAR(walls[0].midpoint().y(), -0.9, 1e-6);
  EXPECT_TRUE(walls[0].stereo_checked);
  EXPECT_EQ(st.behind, 1);
  o.behind_checked = false;  // only unchecked lines: both come back
  EXPECT_EQ(extractWallSegments(g, right, sc.m, sc.L, o).size(), 2u);
}

TEST(WallSegments, ALineTheFloorGoesOnBehindIsRefused) {
  // An across floor-tile edge 3 m ahead with the checkerboard's along edge of the next tile row
  // starting on it and running 0.5 m further (the floor goes on behind it): refused. The same
  // line as an end wall's foot, the along tile edge ending on it: kept. An along line starting
  // at the candidate's end (the other wall of a corner, a door's floor) does not count.
  const Scene sc(0.0, 0.1);
  GroupedSegments g;
  g.across.push_back(
      segmentOf(sc.m, sc.L, Eigen::Vector3d(3.0, -0.6, 0.0), Eigen::Vector3d(3.0, 0.7, 0.0)));
  GroupedSegments tile = g, wall = g, corner = g, crossing = g;
  tile.along.push_back(
      segmentOf(sc.m, sc.L, Eigen::Vector3d(3.0, 0.2, 0.0), Eigen::Vector3d(3.5, 0.2, 0.0)));
  crossing.along.push_back(
      segmentOf(sc.m, sc.L, Eigen::Vector3d(2.6, 0.2, 0.0), Eigen::Vector3d(3.4, 0.2, 0.0)));
  wall.along.push_back(
      segmentOf(sc.m, sc.L, Eigen::Vector3d(2.5, 0.2, 0.0), Eigen::Vector3d(3.0, 0.2, 0.0)));
  corner.along.push_back(
      segmentOf(sc.m, sc.L, Eigen::Vector3d(3.0, 0.7, 0.0), Eigen::Vector3d(3.6, 0.7, 0.0)));
  WallSegmentOptions o;
  for (const GroupedSegments* floor : {&tile, &crossing}) {
    WallSegmentStats st;
    EXPECT_TRUE(extractWallSegments(*floor, {}, sc.m, sc.L, o, &st).empty());
    EXPECT_EQ(st.beyond, 1);
  }
  for (const GroupedSegments* junction : {&wall, &corner}) {
    WallSegmentStats st;
    const auto walls = extractWallSegments(*junction, {}, sc.m, sc.L, o, &st);
    ASSERT_EQ(walls.size(), 1u);  // the across line; the along one has no right-image partner
    EXPECT_NEAR(walls[0].midpoint().x(), 3.0, 1e-6);
    EXPECT_EQ(st.beyond, 0);
    EXPECT_EQ(st.stereo, 1);
  }
  // A line only 5 cm behind is not enough (a baseboard top's shadow, a detector's overshoot).
  GroupedSegments shortpiece = g;
  shortpiece.along.push_back(
      segmentOf(sc.m, sc.L, Eigen::Vector3d(3.0, 0.2, 0.0), Eigen::Vector3d(3.05, 0.2, 0.0)));
  EXPECT_EQ(extractWallSegments(shortpiece, {}, sc.m, sc.L, o).size(), 1u);
  // A floor line starting 0.15 m behind (the detector loses the tile corner): refused. One
  // starting 0.6 m behind is taken for the floor image of a line high on a wall: kept.
  GroupedSegments gap = g, high = g;
  gap.along.push_back(
      segmentOf(sc.m, sc.L, Eigen::Vector3d(3.15, 0.2, 0.0), Eigen::Vector3d(3.5, 0.2, 0.0)));
  high.along.push_back(
      segmentOf(sc.m, sc.L, Eigen::Vector3d(3.6, 0.2, 0.0), Eigen::Vector3d(4.2, 0.2, 0.0)));
  EXPECT_TRUE(extractWallSegments(gap, {}, sc.m, sc.L, o).empty());
  EXPECT_EQ(extractWallSegments(high, {}, sc.m, sc.L, o).size(), 1u);
  o.beyond_min = 0;  // rule off
  EXPECT_EQ(extractWallSegments(tile, {}, sc.m, sc.L, o).size(), 1u);
}

namespace {

// A textured grey level of a surface point (u, w) [m]: a few sinusoids, wavelengths 2-7 cm.
double texture(double u, double w) {
  return 128 + 30 * std::sin(171 * u + 37 * w) + 25 * std::sin(97 * u - 121 * w + 1.3) +
         20 * std::sin(263 * u + 190 * w + 0.4);
}

// Ray-cast image of the camera T (optical -> base_link) in a scene of a textured floor z = 0
// and, when wall_x > 0, a textured end wall x = wall_x; plain: both uniform grey 120.
cv::Mat render(const StereoModel& m, const Eigen::Isometry3d& T, double wall_x, bool plain) {
  const Intrinsics K{m.fx, m.fy, m.cx, m.cy};
  cv::Mat im(m.height, m.width, CV_8UC1, cv::Scalar(200));
  const Eigen::Vector3d c = T.translation();
  for (int v = 0; v < m.height; ++v)
    for (int u = 0; u < m.width; ++u) {
      const Eigen::Vector3d r = T.linear() * K.ray(u, v);
      double g = 200;
      const double tf = r.z() < 0 ? -c.z() / r.z() : INFINITY;
      const double tw = wall_x > 0 && r.x() > 0 ? (wall_x - c.x()) / r.x() : INFINITY;
      if (tw < tf) {
        const Eigen::Vector3d p = c + tw * r;
        g = plain ? 120 : texture(p.y(), p.z());
      } else if (std::isfinite(tf)) {
        const Eigen::Vector3d p = c + tf * r;
        g = plain ? 120 : texture(p.x(), p.y());
      }
      im.at<uint8_t>(v, u) = cv::saturate_cast<uint8_t>(g);
    }
  return im;
}

}  // namespace

TEST(WallSegments, TheBandAboveALineTellsAWallFromTheFloor) {
  // The same across line 3 m ahead (from y = -0.6 to 0.7) in three scenes: an end wall stands
  // on it (kept), the floor goes on behind it (a tile edge: refused), everything plain (no
  // verdict: kept).
  const Scene sc(0.0, 0.1);
  GroupedSegments g;
  g.across.push_back(
      segmentOf(sc.m, sc.L, Eigen::Vector3d(3.0, -0.6, 0.0), Eigen::Vector3d(3.0, 0.7, 0.0)));
  WallSegmentOptions o;
  const WallImages wall{render(sc.m, sc.L, 3.0, false), render(sc.m, sc.R, 3.0, false)};
  const WallImages floor{render(sc.m, sc.L, 0.0, false), render(sc.m, sc.R, 0.0, false)};
  const WallImages plain{render(sc.m, sc.L, 3.0, true), render(sc.m, sc.R, 3.0, true)};
  WallSegmentStats st;
  EXPECT_EQ(extractWallSegments(g, {}, sc.m, sc.L, o, &st, &wall).size(), 1u);
  EXPECT_EQ(st.band, 0);
  EXPECT_EQ(st.band_unsure, 0);
  st = {};
  EXPECT_TRUE(extractWallSegments(g, {}, sc.m, sc.L, o, &st, &floor).empty());
  EXPECT_EQ(st.band, 1);
  st = {};
  EXPECT_EQ(extractWallSegments(g, {}, sc.m, sc.L, o, &st, &plain).size(), 1u);
  EXPECT_EQ(st.band_unsure, 1);
  // Without the images, or with the rule off, the floor line passes.
  EXPECT_EQ(extractWallSegments(g, {}, sc.m, sc.L, o).size(), 1u);
  o.band_check = false;
  EXPECT_EQ(extractWallSegments(g, {}, sc.m, sc.L, o, nullptr, &floor).size(), 1u);
}

TEST(WallSegments, RangeClipsAndRefuses) {
  const Scene sc(0.0, 0.0);
  // Along the right wall from 2.5 m to 8 m: clipped at 4 m from the camera.
  GroupedSegments g;
  g.along.push_back(
      segmentOf(sc.m, sc.L, Eigen::Vector3d(2.5, -0.9, 0.0), Eigen::Vector3d(8.0, -0.9, 0.0)));
  WallSegmentOptions o;
  const auto walls = extractWallSegments(g, {}, sc.m, sc.L, o);
  // No right image: the oblique line cannot be confirmed.
  EXPECT_TRUE(walls.empty());
  o.stereo_min_angle = kPi / 2;  // treat it as unchecked
  const auto clipped = extractWallSegments(g, {}, sc.m, sc.L, o);
  ASSERT_EQ(clipped.size(), 1u);
  const Eigen::Vector2d c = sc.L.translation().head<2>();
  EXPECT_NEAR(std::max((clipped[0].a - c).norm(), (clipped[0].b - c).norm()), o.max_range, 1e-6);
  // Entirely beyond max_range: refused.
  GroupedSegments far;
  far.across.push_back(
      segmentOf(sc.m, sc.L, Eigen::Vector3d(5.0, -0.5, 0.0), Eigen::Vector3d(5.0, 0.5, 0.0)));
  WallSegmentStats st;
  EXPECT_TRUE(extractWallSegments(far, {}, sc.m, sc.L, o, &st).empty());
  EXPECT_EQ(st.range, 1);
  // Too short on the floor (a 0.3 m tile edge), too weak in the image.
  GroupedSegments tile;
  tile.across.push_back(
      segmentOf(sc.m, sc.L, Eigen::Vector3d(3.0, -0.1, 0.0), Eigen::Vector3d(3.0, 0.2, 0.0)));
  Segment weak = tile.across[0];
  weak.contrast = 2;
  tile.across.push_back(weak);
  st = WallSegmentStats{};
  EXPECT_TRUE(extractWallSegments(tile, {}, sc.m, sc.L, o, &st).empty());
  EXPECT_EQ(st.length, 1);
  EXPECT_EQ(st.weak, 1);
  o.enabled = false;
  EXPECT_TRUE(extractWallSegments(g, {}, sc.m, sc.L, o).empty());
}

TEST(WallSegments, OptionsAreValidated) {
  EXPECT_NO_THROW(WallSegmentOptions{}.validate());
  auto expectBad = [](WallSegmentOptions o, const std::string& field) {
    try {
      o.validate();
      ADD_FAILURE() << field << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("WallSegmentOptions." + field), std::string::npos)
          << e.what();
    }
  };
  WallSegmentOptions o;
  o.min_depression = 0;
  expectBad(o, "min_depression");
  o = {};
  o.max_range = o.min_range;
  expectBad(o, "max_range");
  o = {};
  o.min_range = -1;
  expectBad(o, "min_range");
  o = {};
  o.min_length = NAN;
  expectBad(o, "min_length");
  o = {};
  o.stereo_tolerance_px = 0;
  expectBad(o, "stereo_tolerance_px");
  o = {};
  o.stereo_min_angle = 2.0;
  expectBad(o, "stereo_min_angle");
  o = {};
  o.pixel_noise_px = -1;
  expectBad(o, "pixel_noise_px");
  o = {};
  o.tilt_sigma = -1;
  expectBad(o, "tilt_sigma");
  o = {};
  o.behind_max = INFINITY;
  expectBad(o, "behind_max");
  o = {};
  o.beyond_min = -0.1;
  expectBad(o, "beyond_min");
  o = {};
  o.beyond_max_start = NAN;
  expectBad(o, "beyond_max_start");
  o = {};
  o.beyond_end_margin = -1;
  expectBad(o, "beyond_end_margin");
  o = {};
  o.band_far_px = o.band_near_px;
  expectBad(o, "band_far_px");
  o = {};
  o.band_step_px = 0;
  expectBad(o, "band_step_px");
  o = {};
  o.band_min_pixels = 0;
  expectBad(o, "band_min_pixels");
  o = {};
  o.band_margin = -0.1;
  expectBad(o, "band_margin");
  // The EdgeStereo step validates them too.
  EdgeStereoOptions eo;
  eo.walls.max_range = -1;
  EXPECT_THROW(EdgeStereoProcessor p(eo), std::invalid_argument);
}
