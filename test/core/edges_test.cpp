// Line segments, contrast and Manhattan groups on synthetic images.
#include "edgeloc/core/edges.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "edgeloc/core/geometry.h"
#include "edgeloc/core/head.h"
#include "edgeloc/core/synthetic_corridor.h"

using namespace edgeloc;

namespace {

// A bright rectangle (u 200..440, v 120..360) on a dark background, lightly blurred.
cv::Mat rectangleImage() {
  cv::Mat img(480, 640, CV_8UC1, cv::Scalar(40));
  cv::rectangle(img, cv::Point(200, 120), cv::Point(440, 360), cv::Scalar(200), cv::FILLED);
  cv::GaussianBlur(img, img, cv::Size(5, 5), 1.0);
  return img;
}

StereoModel testCamera() {
  StereoModel m;
  m.fx = m.fy = 500;
  m.cx = 319.5;
  m.cy = 239.5;
  m.width = 640;
  m.height = 480;
  m.baseline = 0.2;
  return m;
}

}  // namespace

TEST(Edges, OptionsValidateNamesField) {
  EdgeOptions o;
  EXPECT_NO_THROW(o.validate());
  o.min_length_px = 0;
  try {
    o.validate();
    FAIL() << "expected invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("min_length_px"), std::string::npos);
  }
  o = EdgeOptions();
  o.canny_high = o.canny_low - 1;
  EXPECT_THROW(o.validate(), std::invalid_argument);
  EXPECT_THROW(lineDetectorFromString("hough"), std::invalid_argument);
  EXPECT_EQ(lineDetectorFromString("edlines"), LineDetector::kEdLines);
}

TEST(Edges, BadImageThrowsClearly) {
  EdgeOptions o;
  EXPECT_THROW(detectSegments(cv::Mat(), o), std::invalid_argument);
  EXPECT_THROW(detectSegments(cv::Mat(10, 10, CV_8UC3, cv::Scalar::all(0)), o),
               std::invalid_argument);
}

class EveryDetector : public ::testing::TestWithParam<LineDetector> {};

TEST_P(EveryDetector, RectangleSidesWithContrastAndSign) {
  EdgeOptions o;
  o.detector = GetParam();
  const auto segs = detectSegments(rectangleImage(), o);
  // Left side u = 200: the +normal side (right of a downward segment) is the bright inside.
  int left_side = 0, right_side = 0, top_side = 0;
  for (const auto& s : segs) {
    EXPECT_GE(s.length, o.min_length_px);
    EXPECT_TRUE(s.p2.y() > s.p1.y() || (s.p2.y() == s.p1.y() && s.p2.x() > s.p1.x()));
    const Eigen::Vector2d m = s.midpoint();
    const bool vertical = std::abs(s.direction().x()) < 0.02;
    if (vertical && std::abs(m.x() - 200) < 2.0) {
      ++left_side;
      EXPECT_EQ(s.contrast_sign, 1);
      EXPECT_GT(s.contrast, 100);
      EXPECT_LT(s.contrast, 170);
    }
    if (vertical && std::abs(m.x() - 440) < 2.0) {
      ++right_side;
      EXPECT_EQ(s.contrast_sign, -1);
    }
    if (std::abs(s.direction().y()) < 0.02 && std::abs(m.y() - 120) < 2.0) ++top_side;
  }
  EXPECT_GE(left_side, 1) << toString(GetParam());
  EXPECT_GE(right_side, 1) << toString(GetParam());
  EXPECT_GE(top_side, 1) << toString(GetParam());
}

INSTANTIATE_TEST_SUITE_P(Detectors, EveryDetector,
                         ::testing::Values(LineDetector::kCanny, LineDetector::kFld,
                                           LineDetector::kLsd, LineDetector::kEdLines));

TEST(Edges, AngleToVanishingPoint) {
  Segment s;
  s.p1 = Eigen::Vector2d(100, 100);
  s.p2 = Eigen::Vector2d(100, 200);
  s.length = 100;
  // A vanishing point straight above: angle 0; at infinity to the right: 90 deg.
  EXPECT_NEAR(angleToVanishingPointH(s, Eigen::Vector3d(100, -1000, 1)), 0.0, 1e-9);
  EXPECT_NEAR(angleToVanishingPointH(s, Eigen::Vector3d(1, 0, 0)), kPi / 2, 1e-6);
  // 5 deg off.
  const double a = deg2rad(5.0);
  EXPECT_NEAR(angleToVanishingPointH(s, Eigen::Vector3d(std::sin(a), std::cos(a), 0)), a, 1e-6);
}

TEST(Edges, CorridorGroupsWithTiltedPannedCamera) {
  const StereoModel cam = testCamera();
  const HeadGeometry head = nominalB21Head();
  const CorridorWorld world = CorridorWorld::random(3);
  const double yaw = deg2rad(6.0), pan = 0.25, tilt = 0.12;
  const Eigen::Isometry3d world_base = makeIsometry(2.0, 0.2, 0, 0, 0, yaw);
  const Eigen::Isometry3d base_cam = head.baseToLeftOptical(pan, tilt);
  const cv::Mat img = renderCorridor(world, world_base * base_cam, cam, 2.0, 1, 2);
  const Intrinsics K{cam.fx, cam.fy, cam.cx, cam.cy};
  const auto segs = detectSegments(img, EdgeOptions());
  ASSERT_GT(segs.size(), 20u);
  // True Manhattan frame in the camera: world z (up), world x (along), world y (across).
  const Eigen::Matrix3d R_cw = (world_base * base_cam).linear().transpose();
  Eigen::Matrix3d R;
  R.col(0) = R_cw * Eigen::Vector3d::UnitZ();
  R.col(1) = R_cw * Eigen::Vector3d::UnitX();
  R.col(2) = R_cw * Eigen::Vector3d::UnitY();
  const GroupedSegments g = groupSegments(segs, K, R, deg2rad(1.5));
  EXPECT_GE(g.vertical.size(), 8u);
  EXPECT_GE(g.along.size(), 3u);   // baseboards, wall/floor and wall/ceiling junctions
  EXPECT_GE(g.across.size(), 3u);  // floor tile joints
  EXPECT_EQ(int(g.vertical.size() + g.along.size() + g.across.size()) + g.dropped,
            int(segs.size()));
  // Vertical selection with the tf prior alone agrees with the group.
  const auto v = selectVertical(segs, K, R.col(0), deg2rad(1.5));
  EXPECT_EQ(v.size(), g.vertical.size());
  // With the camera tilted, the verticals converge below the image: not parallel in the image.
  double min_dx = 1e9, max_dx = -1e9;
  for (const auto& s : g.vertical) {
    if (s.length < 100) continue;
    min_dx = std::min(min_dx, s.direction().x());
    max_dx = std::max(max_dx, s.direction().x());
  }
  EXPECT_GT(max_dx - min_dx, 0.05);
}
