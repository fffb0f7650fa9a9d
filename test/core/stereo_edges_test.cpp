// Vertical-edge stereo matching, triangulation and floor points with known truth.
#include "edgeloc/core/stereo_edges.h"

#include <gtest/gtest.h>

#include "edgeloc/core/geometry.h"

using namespace edgeloc;

namespace {

StereoModel edgesModel() {
  StereoModel m;
  m.fx = m.fy = 500;
  m.cx = 319.5;
  m.cy = 239.5;
  m.width = 640;
  m.height = 480;
  m.baseline = 0.2;
  return m;
}

Segment vseg(double u, double v1, double v2, double contrast, int sign) {
  Segment s;
  s.p1 = Eigen::Vector2d(u, v1);
  s.p2 = Eigen::Vector2d(u, v2);
  s.length = v2 - v1;
  s.contrast = contrast;
  s.contrast_sign = sign;
  return s;
}

// Left and right segments of a vertical edge at optical (x, z) spanning optical y in [y1, y2].
std::pair<Segment, Segment> edgePair(const StereoModel& m, double x, double z, double y1, double y2,
                                     double contrast, int sign) {
  const double uL = m.fx * x / z + m.cx, uR = m.fx * (x - m.baseline) / z + m.cx;
  const double v1 = m.fy * y1 / z + m.cy, v2 = m.fy * y2 / z + m.cy;
  return {vseg(uL, v1, v2, contrast, sign), vseg(uR, v1, v2, contrast * 1.05, sign)};
}

}  // namespace

TEST(StereoEdges, OptionsValidateNamesField) {
  StereoMatchOptions o;
  EXPECT_NO_THROW(o.validate());
  o.max_depth = 0.5;
  try {
    o.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_depth"), std::string::npos);
  }
}

TEST(StereoEdges, MatchesAndTriangulatesKnownEdges) {
  const StereoModel m = edgesModel();
  // Three edges at 1.5, 2.5 and 3.5 m with different contrasts and signs.
  std::vector<Segment> L, R;
  const double xs[3] = {-0.6, 0.1, 0.7}, zs[3] = {1.5, 2.5, 3.5};
  const double cs[3] = {40, 90, 60};
  const int sg[3] = {1, -1, 1};
  for (int i = 0; i < 3; ++i) {
    auto p = edgePair(m, xs[i], zs[i], -0.4, 0.5, cs[i], sg[i]);
    L.push_back(p.first);
    R.insert(R.begin(), p.second);  // a different order on the right
  }
  const auto matches = matchVerticalSegments(L, R, m, StereoMatchOptions());
  ASSERT_EQ(matches.size(), 3u);
  for (const auto& mt : matches) {
    const int i = mt.left;
    EXPECT_EQ(mt.right, 2 - i);
    EXPECT_NEAR(mt.mid.z(), zs[i], 1e-6);
    EXPECT_NEAR(mt.mid.x(), xs[i], 1e-6);
    EXPECT_NEAR(mt.top.y(), -0.4, 1e-6);
    EXPECT_NEAR(mt.bottom.y(), 0.5, 1e-6);
    // Depth variance grows with depth: sigma_z = z^2 / (f b) * sqrt(2) * sigma_px.
    const double sz = zs[i] * zs[i] / (m.fx * m.baseline) * std::sqrt(2.0) * 0.3;
    EXPECT_NEAR(std::sqrt(mt.mid_covariance(2, 2)), sz, 1e-9);
  }
}

TEST(StereoEdges, DropsWrongSignAmbiguousAndOutOfRange) {
  const StereoModel m = edgesModel();
  StereoMatchOptions o;
  // Wrong contrast sign: no match.
  auto p = edgePair(m, 0.0, 2.0, -0.3, 0.4, 50, 1);
  p.second.contrast_sign = -1;
  EXPECT_TRUE(matchVerticalSegments({p.first}, {p.second}, m, o).empty());
  // Two identical candidates in range: ambiguous, dropped.
  auto q = edgePair(m, 0.0, 2.0, -0.3, 0.4, 50, 1);
  Segment twin = q.second;
  twin.p1.x() -= 20, twin.p2.x() -= 20;
  EXPECT_TRUE(matchVerticalSegments({q.first}, {q.second, twin}, m, o).empty());
  // Beyond 4 m: its true partner is found and the point dropped (not a wrong partner in range).
  auto far = edgePair(m, 0.0, 6.0, -0.3, 0.4, 50, 1);
  Segment decoy = far.second;
  decoy.p1.x() -= 30, decoy.p2.x() -= 30;  // would be at ~2.6 m
  decoy.contrast = 50 * 1.3;
  EXPECT_TRUE(matchVerticalSegments({far.first}, {far.second, decoy}, m, o).empty());
  // Closer than 1 m: outside the search window.
  auto near = edgePair(m, 0.0, 0.7, -0.1, 0.1, 50, 1);
  EXPECT_TRUE(matchVerticalSegments({near.first}, {near.second}, m, o).empty());
  // Two left segments wanting the same right one: both dropped.
  auto a = edgePair(m, 0.0, 2.0, -0.3, 0.4, 50, 1);
  Segment l2 = a.first;
  l2.p1.x() += 3, l2.p2.x() += 3;
  EXPECT_TRUE(matchVerticalSegments({a.first, l2}, {a.second}, m, o).empty());
  // No row overlap: no match.
  auto b = edgePair(m, 0.0, 2.0, -0.3, 0.4, 50, 1);
  b.second.p1.y() += 300, b.second.p2.y() += 300;
  EXPECT_TRUE(matchVerticalSegments({b.first}, {b.second}, m, o).empty());
}

TEST(StereoEdges, FloorPointsInBaseLinkWithScore) {
  const StereoModel m = edgesModel();
  // Level camera 1.2 m above the floor, looking along base x, 0.1 m left of the centre.
  Eigen::Matrix3d R_base_opt;
  R_base_opt << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R_base_opt;
  T.translation() = Eigen::Vector3d(0.05, 0.1, 1.2);
  // Edge at base (2.55, -0.4) from z 0.2 to 2.0 m: optical x = 0.5, z = 2.5, y from -0.8 to 1.0.
  auto tall = edgePair(m, 0.5, 2.5, -0.8, 1.0, 60, -1);
  auto shrt = edgePair(m, -0.5, 2.0, -0.25, 0.15, 60, 1);
  const std::vector<Segment> L = {tall.first, shrt.first}, R = {tall.second, shrt.second};
  StereoMatchOptions o;
  const auto matches = matchVerticalSegments(L, R, m, o);
  ASSERT_EQ(matches.size(), 2u);
  const auto fp = floorPoints(matches, L, T, o);
  ASSERT_EQ(fp.size(), 2u);
  const VerticalEdgePoint& f = matches[0].left == 0 ? fp[0] : fp[1];
  const VerticalEdgePoint& g = matches[0].left == 0 ? fp[1] : fp[0];
  EXPECT_NEAR(f.xy.x(), 2.55, 1e-6);
  EXPECT_NEAR(f.xy.y(), -0.4, 1e-6);
  EXPECT_NEAR(f.z_bottom, 0.2, 1e-6);
  EXPECT_NEAR(f.z_top, 2.0, 1e-6);
  EXPECT_NEAR(f.height_span, 1.8, 1e-6);
  EXPECT_NEAR(f.score, 10.0, 1e-9);
  EXPECT_EQ(f.contrast_sign, -1);
  EXPECT_DOUBLE_EQ(f.length_px, tall.first.length);
  // Range uncertainty along base x (the viewing direction) dominates.
  EXPECT_GT(f.covariance(0, 0), f.covariance(1, 1));
  EXPECT_GT(f.covariance.determinant(), 0.0);
  // A 0.4 m tall edge scores 10 exp(-0.5 (0.6 / 0.4)^2) = 3.25.
  EXPECT_NEAR(g.height_span, 0.4, 1e-6);
  EXPECT_NEAR(g.score, 10.0 * std::exp(-1.125), 1e-6);
  // A 0.2 m tall one is below min_height_span and dropped.
  auto tiny = edgePair(m, -0.5, 2.0, -0.1, 0.1, 60, 1);
  EXPECT_TRUE(matchVerticalSegments({tiny.first}, {tiny.second}, m, o).empty());
  EXPECT_GT(g.score, 0.0);
}

TEST(StereoEdges, PiecesOfOneEdgeAreMergedIntoOnePoint) {
  const StereoModel m = edgesModel();
  Eigen::Matrix3d R_base_opt;
  R_base_opt << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R_base_opt;
  T.translation() = Eigen::Vector3d(0.05, 0.1, 1.2);
  // A door edge at optical (0.5, 2.5) split at its handle: z 0.2..1.0 and 1.1..2.0 m above the
  // floor (optical y 0.2..1.0 and -0.8..0.1), with 0.3 px of disparity between the pieces; a
  // second edge 0.3 m to the side stays apart.
  auto lower = edgePair(m, 0.5, 2.5, 0.2, 1.0, 60, -1);
  auto upper = edgePair(m, 0.5, 2.5, -0.8, 0.1, 60, -1);
  upper.second.p1.x() += 0.3;
  upper.second.p2.x() += 0.3;
  auto other = edgePair(m, 0.2, 2.5, -0.8, 1.0, 60, 1);
  const std::vector<Segment> L = {lower.first, upper.first, other.first},
                             R = {lower.second, upper.second, other.second};
  StereoMatchOptions o;
  std::vector<StereoMatch> matches = matchVerticalSegments(L, R, m, o);
  ASSERT_EQ(matches.size(), 3u);
  std::vector<VerticalEdgePoint> fp = floorPoints(matches, L, T, o);
  const double sep = (fp[0].xy - fp[1].xy).norm();
  EXPECT_GT(sep, 0.01);  // along the viewing ray, within the range uncertainty
  mergeEdgePieces(&matches, &fp, o);
  ASSERT_EQ(matches.size(), 2u);
  ASSERT_EQ(fp.size(), 2u);
  const VerticalEdgePoint& door = fp[0].contrast_sign < 0 ? fp[0] : fp[1];
  const StereoMatch& dm = fp[0].contrast_sign < 0 ? matches[0] : matches[1];
  EXPECT_NEAR(door.z_bottom, 0.2, 1e-6);
  EXPECT_NEAR(door.z_top, 2.0, 0.01);  // the upper piece is 0.3 px of disparity off
  EXPECT_NEAR(door.height_span, 1.8, 0.01);
  EXPECT_NEAR(door.score, 10.0, 1e-9);
  EXPECT_NEAR(door.xy.y(), -0.4, 5e-3);
  EXPECT_LT(std::abs(door.xy.x() - 2.55), sep);
  EXPECT_NEAR(dm.v_bottom - dm.v_top, L[0].p2.y() - L[1].p1.y(), 1e-9);
  // Overlapping in height (two edges seen at once along one ray): kept apart.
  {
    std::vector<StereoMatch> m3 = matches;
    std::vector<VerticalEdgePoint> f3 = fp;
    f3[1] = f3[0];
    f3[1].xy.x() += 0.02;
    m3[1] = m3[0];
    mergeEdgePieces(&m3, &f3, o);
    EXPECT_EQ(f3.size(), 2u);
  }
  // Merging off: nothing is merged; a bad option names its field.
  o.merge_sigma = 0;
  std::vector<StereoMatch> m2 = matchVerticalSegments(L, R, m, o);
  std::vector<VerticalEdgePoint> f2 = floorPoints(m2, L, T, o);
  mergeEdgePieces(&m2, &f2, o);
  EXPECT_EQ(f2.size(), 3u);
  o.merge_sigma = -1;
  try {
    o.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("merge_sigma"), std::string::npos);
  }
}

TEST(StereoEdges, ThinShortBarsOfOppositeContrastAreDroppedAsLimbs) {
  auto pt = [](double x, double y, double z0, double z1, int sign) {
    VerticalEdgePoint p;
    p.xy = Eigen::Vector2d(x, y);
    p.z_bottom = z0;
    p.z_top = z1;
    p.height_span = z1 - z0;
    p.contrast_sign = sign;
    p.contrast = 30;
    return p;
  };
  StereoMatchOptions o;  // the defaults: 0.06-0.25 m wide, under 0.9 m
  auto run = [&](std::vector<VerticalEdgePoint> pts, int* dropped = nullptr) {
    std::vector<StereoMatch> m(pts.size());
    for (size_t i = 0; i < m.size(); ++i) m[i].left = int(i);  // tells the survivors apart
    const int d = dropLimbPairs(&m, &pts, o);
    EXPECT_EQ(m.size(), pts.size());
    if (dropped) *dropped = d;
    std::vector<int> kept;
    for (const auto& x : m) kept.push_back(x.left);
    return kept;
  };
  int dropped = 0;
  // A leg: two silhouette edges 0.13 m apart, 0.1-0.7 m, opposite signs; a door frame 0.5 m
  // away stays.
  EXPECT_EQ(
      run({pt(2.0, 0.0, 0.1, 0.7, 1), pt(2.0, 0.13, 0.05, 0.65, -1), pt(2.0, 0.6, 0.0, 2.0, 1)},
          &dropped),
      std::vector<int>({2}));
  EXPECT_EQ(dropped, 2);
  // Same sign (two edges of a staircase of shades), too tall (a trim), too wide (a cabinet),
  // too near (the two sides of a board 4 cm proud), or one above the other: kept.
  EXPECT_EQ(run({pt(2.0, 0.0, 0.1, 0.7, 1), pt(2.0, 0.13, 0.1, 0.7, 1)}).size(), 2u);
  EXPECT_EQ(run({pt(2.0, 0.0, 0.0, 2.0, 1), pt(2.0, 0.13, 0.0, 2.0, -1)}).size(), 2u);
  EXPECT_EQ(run({pt(2.0, 0.0, 0.1, 0.7, 1), pt(2.0, 0.41, 0.1, 0.7, -1)}).size(), 2u);
  EXPECT_EQ(run({pt(2.0, 0.0, 0.9, 1.7, 1), pt(2.0, 0.04, 0.9, 1.7, -1)}).size(), 2u);
  EXPECT_EQ(run({pt(2.0, 0.0, 0.0, 0.5, 1), pt(2.0, 0.13, 0.6, 1.1, -1)}).size(), 2u);
  // Off with limb_max_width 0; bad options name their field.
  o.limb_max_width = 0;
  EXPECT_EQ(run({pt(2.0, 0.0, 0.1, 0.7, 1), pt(2.0, 0.13, 0.05, 0.65, -1)}).size(), 2u);
  o.limb_max_width = 0.05;  // below limb_min_width
  try {
    o.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("limb_min_width"), std::string::npos);
  }
  o = {};
  o.limb_max_height = 0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
}
