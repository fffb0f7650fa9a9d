// Round trips core <-> message for the local-map types.
#include <gtest/gtest.h>

#include <limits>
#include <random>

#include "edgeloc/ros/msg_conversions.h"

using namespace edgeloc;

namespace {
FloorPoint randomPoint(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-4, 4), c(1e-5, 1e-2);
  FloorPoint p;
  p.p = Eigen::Vector2d(u(rng), u(rng));
  const double a = c(rng), b = c(rng), off = 0.3 * std::sqrt(a * b);
  p.cov << a, off, off, b;
  p.contrast = 37.5f;
  p.contrast_sign = -1;
  p.length_px = 120.0f;
  p.height_span = 1.4f;
  p.score = 7.25f;
  p.observations = 3;
  return p;
}
void expectSame(const FloorPoint& a, const FloorPoint& b) {
  EXPECT_EQ(a.p, b.p);
  EXPECT_EQ(a.cov, b.cov);
  EXPECT_EQ(a.contrast, b.contrast);
  EXPECT_EQ(a.contrast_sign, b.contrast_sign);
  EXPECT_EQ(a.length_px, b.length_px);
  EXPECT_EQ(a.height_span, b.height_span);
  EXPECT_EQ(a.score, b.score);
  EXPECT_EQ(a.observations, b.observations);
}
}  // namespace

TEST(MsgConversions, LocalMapRoundTrip) {
  std::mt19937 rng(11);
  LocalMap m;
  m.stamp = 1700000012.25;
  for (int i = 0; i < 20; ++i) m.points.push_back(randomPoint(rng));
  const auto msg = ros_conv::toMsg(m, "base_link");
  EXPECT_EQ(msg.header.frame_id, "base_link");
  EXPECT_EQ(msg.points.size(), 20u);
  const LocalMap back = ros_conv::fromMsg(msg);
  EXPECT_NEAR(back.stamp, m.stamp, 1e-6);
  ASSERT_EQ(back.points.size(), m.points.size());
  for (size_t i = 0; i < m.points.size(); ++i) expectSame(back.points[i], m.points[i]);
}

TEST(MsgConversions, MatureMapAndHeadingRoundTrip) {
  std::mt19937 rng(12);
  MatureMap m;
  m.stamp = 1700000020.5;
  for (int i = 0; i < 7; ++i) m.points.push_back(randomPoint(rng));
  m.maps_merged = 3;
  m.distance_travelled = 0.52;
  m.heading.stamp = 1700000020.4;
  m.heading.heading = -0.031;
  m.heading.variance = 2e-5;
  m.heading.camera_roll = 0.01;
  m.heading.camera_pitch = -0.2;
  m.heading.supporting_lines = 14;
  m.heading.valid = true;
  const MatureMap back = ros_conv::fromMsg(ros_conv::toMsg(m, "base_link"));
  EXPECT_NEAR(back.stamp, m.stamp, 1e-6);
  EXPECT_EQ(back.maps_merged, 3u);
  EXPECT_DOUBLE_EQ(back.distance_travelled, 0.52);
  ASSERT_EQ(back.points.size(), 7u);
  for (size_t i = 0; i < m.points.size(); ++i) expectSame(back.points[i], m.points[i]);
  EXPECT_NEAR(back.heading.stamp, m.heading.stamp, 1e-6);
  EXPECT_EQ(back.heading.heading, m.heading.heading);
  EXPECT_EQ(back.heading.variance, m.heading.variance);
  EXPECT_EQ(back.heading.camera_roll, m.heading.camera_roll);
  EXPECT_EQ(back.heading.camera_pitch, m.heading.camera_pitch);
  EXPECT_EQ(back.heading.supporting_lines, 14u);
  EXPECT_TRUE(back.heading.valid);
}

TEST(MsgConversions, ViewConesRoundTripAndInvalidOnesDropped) {
  ViewCone v;
  v.origin = Eigen::Vector2d(0.12, -0.03);
  v.yaw = 0.7;
  v.half_fov = 0.45;
  v.min_depth = 1.0;
  v.max_depth = 4.0;
  ViewCone bad = v;
  bad.half_fov = std::numeric_limits<double>::quiet_NaN();
  LocalMap lm;
  lm.views = {v, bad};
  const LocalMap lback = ros_conv::fromMsg(ros_conv::toMsg(lm, "base_link"));
  ASSERT_EQ(lback.views.size(), 1u);
  EXPECT_EQ(lback.views[0].origin, v.origin);
  EXPECT_EQ(lback.views[0].yaw, v.yaw);
  EXPECT_EQ(lback.views[0].half_fov, v.half_fov);
  EXPECT_EQ(lback.views[0].min_depth, v.min_depth);
  EXPECT_EQ(lback.views[0].max_depth, v.max_depth);
  MatureMap mm;
  mm.views = {bad, v, v};
  const MatureMap mback = ros_conv::fromMsg(ros_conv::toMsg(mm, "base_link"));
  ASSERT_EQ(mback.views.size(), 2u);
  EXPECT_EQ(mback.views[1].yaw, v.yaw);
}

namespace {
WallSegment randomWall(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-4, 4), a(-3.1, 3.1);
  WallSegment w;
  w.a = Eigen::Vector2d(u(rng), u(rng));
  w.b = w.a + Eigen::Vector2d(1.5, -0.25);
  const double t = a(rng);
  w.normal = Eigen::Vector2d(std::cos(t), std::sin(t));
  w.sigma_normal = 0.012;
  w.sigma_along = 0.15;
  w.cov << 2e-4, 3e-5, 3e-5, 1e-3;
  w.length_px = 88.5f;
  w.contrast = 21.0f;
  w.contrast_sign = -1;
  w.group = 2;
  w.stereo_checked = true;
  w.disparity_residual_px = -0.375f;
  w.observations = 2;
  return w;
}
void expectSame(const WallSegment& x, const WallSegment& y) {
  EXPECT_EQ(x.a, y.a);
  EXPECT_EQ(x.b, y.b);
  EXPECT_EQ(x.normal, y.normal);
  EXPECT_EQ(x.sigma_normal, y.sigma_normal);
  EXPECT_EQ(x.sigma_along, y.sigma_along);
  EXPECT_EQ(x.cov, y.cov);
  EXPECT_EQ(x.length_px, y.length_px);
  EXPECT_EQ(x.contrast, y.contrast);
  EXPECT_EQ(x.contrast_sign, y.contrast_sign);
  EXPECT_EQ(x.group, y.group);
  EXPECT_EQ(x.stereo_checked, y.stereo_checked);
  EXPECT_EQ(x.disparity_residual_px, y.disparity_residual_px);
  EXPECT_EQ(x.observations, y.observations);
}
}  // namespace

TEST(MsgConversions, WallSegmentsRoundTripInLocalAndMatureMaps) {
  std::mt19937 rng(17);
  LocalMap l;
  MatureMap m;
  for (int i = 0; i < 5; ++i) l.walls.push_back(randomWall(rng));
  for (int i = 0; i < 4; ++i) m.walls.push_back(randomWall(rng));
  const LocalMap lb = ros_conv::fromMsg(ros_conv::toMsg(l, "base_link"));
  const MatureMap mb = ros_conv::fromMsg(ros_conv::toMsg(m, "base_link"));
  ASSERT_EQ(lb.walls.size(), l.walls.size());
  ASSERT_EQ(mb.walls.size(), m.walls.size());
  for (size_t i = 0; i < l.walls.size(); ++i) expectSame(lb.walls[i], l.walls[i]);
  for (size_t i = 0; i < m.walls.size(); ++i) expectSame(mb.walls[i], m.walls[i]);
}

TEST(MsgConversions, UnusableWallSegmentsAreDropped) {
  std::mt19937 rng(18);
  edgeloc::MatureLocalMap msg;
  for (int i = 0; i < 5; ++i) msg.walls.push_back(ros_conv::toMsg(randomWall(rng)));
  msg.walls[0].ax = std::numeric_limits<double>::quiet_NaN();
  msg.walls[1].bx = msg.walls[1].ax;  // no length
  msg.walls[1].by = msg.walls[1].ay;
  msg.walls[2].normal_x = 3.0;  // not a unit normal
  msg.walls[3].sigma_normal = 0.0;
  const MatureMap back = ros_conv::fromMsg(msg);
  ASSERT_EQ(back.walls.size(), 1u);
  expectSame(back.walls[0], ros_conv::fromMsg(msg.walls[4]));
}
