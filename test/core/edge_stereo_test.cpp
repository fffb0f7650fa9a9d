// The whole edge-stereo step on rendered corridor pairs with known truth, and bad input.
#include "edgeloc/core/edge_stereo.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <random>

#include "edgeloc/core/geometry.h"
#include "edgeloc/core/head.h"
#include "edgeloc/core/synthetic_corridor.h"

using namespace edgeloc;

namespace {

StereoModel model() {
  StereoModel m;
  m.fx = m.fy = 500;
  m.cx = 319.5;
  m.cy = 239.5;
  m.width = 640;
  m.height = 480;
  m.baseline = nominalB21Head().baseline;
  return m;
}

}  // namespace

TEST(EdgeStereo, OptionsValidateNamesField) {
  EdgeStereoOptions o;
  EXPECT_NO_THROW(EdgeStereoProcessor p(o));
  o.stereo.min_depth = -1;
  try {
    EdgeStereoProcessor p(o);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("min_depth"), std::string::npos);
  }
}

TEST(EdgeStereo, RenderedCorridorHeadingAndFloorPoints) {
  const StereoModel m = model();
  const HeadGeometry head = nominalB21Head();
  const CorridorWorld world = CorridorWorld::random(21);
  const EdgeStereoProcessor proc{EdgeStereoOptions()};
  struct Case {
    double x, y, yaw, pan, tilt;
  };
  const Case cases[] = {{2.0, 0.1, deg2rad(-8.0), 0.2, 0.05},
                        {5.0, -0.3, deg2rad(4.0), -0.25, 0.12}};
  for (const auto& c : cases) {
    const Eigen::Isometry3d world_base = makeIsometry(c.x, c.y, 0, 0, 0, c.yaw);
    const Eigen::Isometry3d bl = head.baseToLeftOptical(c.pan, c.tilt);
    const cv::Mat L = renderCorridor(world, world_base * bl, m, 2.0, 1, 2);
    const cv::Mat R =
        renderCorridor(world, world_base * head.baseToRightOptical(c.pan, c.tilt), m, 2.0, 2, 2);
    const EdgeStereoResult r = proc.process(L, R, m, bl);
    ASSERT_TRUE(r.ok()) << r.message;
    ASSERT_TRUE(r.heading.valid) << r.heading.reason;
    EXPECT_NEAR(rad2deg(r.heading.heading), rad2deg(c.yaw), 0.3);
    const Eigen::Vector2d rp =
        cameraRollPitchFromUp(bl.linear().transpose() * Eigen::Vector3d::UnitZ());
    EXPECT_NEAR(r.heading.camera_pitch, rp.y(), deg2rad(0.3));
    EXPECT_NEAR(r.heading.camera_roll, rp.x(), deg2rad(0.3));
    EXPECT_FALSE(r.left_groups.vertical.empty());
    EXPECT_FALSE(r.left_groups.along.empty());
    EXPECT_EQ(r.matches.size(), r.floor_points.size());
    // Floor points against the true panel boundaries.
    ASSERT_GE(r.floor_points.size(), 2u);
    int good = 0;
    for (const auto& f : r.floor_points) {
      double best = 1e9;
      for (const auto& e : world.verticalEdges()) {
        const Eigen::Vector3d pb = world_base.inverse() * Eigen::Vector3d(e.x(), e.y(), 0);
        best = std::min(best, (pb.head<2>() - f.xy).norm());
      }
      good += best < 0.05;
      if (best >= 0.05)
        std::printf("off by %.3f m: xy %.2f %.2f depth %.2f length %.0f px\n", best, f.xy.x(),
                    f.xy.y(), f.depth, f.length_px);
      EXPECT_GE(f.depth, 1.0);
      EXPECT_LE(f.depth, 4.0);
      EXPECT_GE(f.score, 0.0);
      EXPECT_LE(f.score, 10.0);
      EXPECT_GT(f.covariance.determinant(), 0.0);
    }
    EXPECT_GE(good, int(0.8 * r.floor_points.size()));
  }
}

TEST(EdgeStereo, NoHeadingWhenPeopleFillTheView) {
  // Blobs and limbs in every orientation, no Manhattan structure.
  const StereoModel m = model();
  cv::Mat img(480, 640, CV_8UC1, cv::Scalar(110));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(0, 1);
  for (int i = 0; i < 60; ++i) {
    const cv::Point c(int(640 * U(rng)), int(480 * U(rng)));
    cv::ellipse(img, c, cv::Size(int(20 + 60 * U(rng)), int(10 + 30 * U(rng))), 180 * U(rng), 0,
                360, cv::Scalar(int(30 + 200 * U(rng))), cv::FILLED, cv::LINE_AA);
  }
  const EdgeStereoProcessor proc{EdgeStereoOptions()};
  const EdgeStereoResult r =
      proc.process(img, img, m, nominalB21Head().baseToLeftOptical(0.0, 0.0));
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_FALSE(r.heading.valid);
  EXPECT_FALSE(r.heading.reason.empty());
}

TEST(EdgeStereo, BadInputGivesStatusNotException) {
  const StereoModel m = model();
  const Eigen::Isometry3d T = nominalB21Head().baseToLeftOptical(0, 0);
  const EdgeStereoProcessor proc{EdgeStereoOptions()};
  cv::Mat good(480, 640, CV_8UC1);
  cv::randu(good, 0, 255);
  auto expect = [&](const cv::Mat& l, const cv::Mat& r, const StereoModel& mm,
                    const Eigen::Isometry3d& t, EdgeStereoStatus s) {
    EdgeStereoResult res;
    EXPECT_NO_THROW(res = proc.process(l, r, mm, t));
    EXPECT_EQ(res.status, s) << res.message;
    EXPECT_FALSE(res.message.empty());
    EXPECT_TRUE(res.floor_points.empty());
  };
  expect(cv::Mat(), good, m, T, EdgeStereoStatus::kEmptyImage);
  expect(good, cv::Mat(), m, T, EdgeStereoStatus::kEmptyImage);
  expect(cv::Mat(480, 640, CV_8UC3, cv::Scalar::all(5)), good, m, T, EdgeStereoStatus::kWrongType);
  expect(good, cv::Mat(240, 320, CV_8UC1, cv::Scalar(9)), m, T, EdgeStereoStatus::kSizeMismatch);
  StereoModel small = m;
  small.width = 320;
  expect(good, good, small, T, EdgeStereoStatus::kSizeMismatch);
  StereoModel nob = m;
  nob.baseline = 0;
  expect(good, good, nob, T, EdgeStereoStatus::kBadModel);
  Eigen::Isometry3d bad = T;
  bad.matrix()(0, 0) = std::nan("");
  expect(good, good, m, bad, EdgeStereoStatus::kBadTransform);
  expect(cv::Mat(480, 640, CV_8UC1, cv::Scalar(0)), good, m, T, EdgeStereoStatus::kBlankImage);
  expect(good, cv::Mat(480, 640, CV_8UC1, cv::Scalar(255)), m, T, EdgeStereoStatus::kBlankImage);
  EXPECT_STREQ(toString(EdgeStereoStatus::kBlankImage), "blank image");
}
