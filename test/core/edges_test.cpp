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

namespace {

// A dark/bright step along the line u = u0 + slope (v - 240), box-filtered over each pixel's
// area (16 x 16 samples), as a camera integrates light; then 0.6 px of blur and 2 grey levels
// of noise, like the simulator's sensor model.
cv::Mat stepImage(double u0, double slope, uint64_t seed) {
  constexpr int kS = 16;
  cv::Mat hi(480 * kS, 640 * kS, CV_8UC1);
  for (int r = 0; r < hi.rows; ++r) {
    const double v = (r + 0.5) / kS - 0.5;
    const double ue = u0 + slope * (v - 240.0);
    uint8_t* row = hi.ptr<uint8_t>(r);
    for (int c = 0; c < hi.cols; ++c) row[c] = ((c + 0.5) / kS - 0.5) < ue ? 60 : 160;
  }
  cv::Mat img;
  cv::resize(hi, img, cv::Size(640, 480), 0, 0, cv::INTER_AREA);
  cv::Mat f;
  img.convertTo(f, CV_32F);
  cv::GaussianBlur(f, f, cv::Size(0, 0), 0.6);
  cv::Mat noise(f.size(), CV_32F);
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, 2.0);
  f += noise;
  f.convertTo(img, CV_8U);
  return img;
}

// Largest distance [px] of the end points of the segments found near the step from its line.
double stepLineError(const cv::Mat& img, double u0, double slope, const EdgeOptions& o) {
  double worst = -1.0;
  const double nrm = std::hypot(1.0, slope);
  for (const Segment& s : detectSegments(img, o)) {
    if (s.length < 100) continue;
    for (const Eigen::Vector2d& p : {s.p1, s.p2}) {
      const double d = std::abs(p.x() - (u0 + slope * (p.y() - 240.0))) / nrm;
      if (d < 3.0) worst = std::max(worst, d);
    }
  }
  return worst;
}

}  // namespace

TEST(Edges, SubpixelRefinementFindsStepsBetweenPixels) {
  EdgeOptions on, off;
  off.subpixel = false;
  double worst_on = 0.0, worst_off = 0.0;
  uint64_t seed = 1;
  for (double frac : {0.0, 0.25, 0.5, 0.75}) {
    for (double slope : {0.0, 0.03}) {
      const double u0 = 300.0 + frac;
      const cv::Mat img = stepImage(u0, slope, seed++);
      const double e_on = stepLineError(img, u0, slope, on);
      const double e_off = stepLineError(img, u0, slope, off);
      ASSERT_GE(e_on, 0.0) << "no segment on the step at u0 " << u0 << ", slope " << slope;
      ASSERT_GE(e_off, 0.0);
      worst_on = std::max(worst_on, e_on);
      worst_off = std::max(worst_off, e_off);
    }
  }
  EXPECT_LT(worst_on, 0.1) << "without refinement: " << worst_off;  // [px]
  EXPECT_GT(worst_off, 0.2) << "refined: " << worst_on;  // Canny's pixels: rounded to the grid
}
