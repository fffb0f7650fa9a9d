// Renders known scenes and checks them geometrically: projected columns of vertical edges, the
// depth buffer, texture orientation, and stereo disparity = fx * b / z.
#include <gtest/gtest.h>

#include <cmath>

#include "edgeloc/core/camera.h"
#include "edgeloc/core/geometry.h"
#include "edgeloc/sim/renderer.h"
#include "edgeloc/sim/scene.h"

#include "sim_test_camera.h"

using namespace edgeloc;
using namespace edgeloc::sim;

namespace {

// A dark back wall at x = 4 and a bright box whose left (+y) face edge is a vertical corner.
Scene cornerScene(double box_y_left) {
  Scene s;
  s.background = 0.0;
  TexturedQuad back = wallQuad(Eigen::Vector2d(4, 3), Eigen::Vector2d(4, -3), 0.0, 3.0);
  back.texture = cv::Mat(64, 64, CV_8U, cv::Scalar(60));
  s.quads.push_back(back);
  SolidBox b;
  b.size = Eigen::Vector3d(0.5, 1.0, 2.0);
  b.pose = Eigen::Translation3d(2.75, box_y_left - 0.5, 1.0) * Eigen::Isometry3d::Identity();
  b.gray = 1.0;
  s.boxes.push_back(b);
  return s;
}

// Sub-pixel column of the strongest dark->bright or bright->dark step along row r.
double edgeColumn(const cv::Mat& img, int r) {
  int best = -1;
  int bestd = 0;
  for (int c = 1; c < img.cols; ++c) {
    const int d = std::abs(int(img.at<uint8_t>(r, c)) - int(img.at<uint8_t>(r, c - 1)));
    if (d > bestd) {
      bestd = d;
      best = c;
    }
  }
  return best - 0.5;  // the boundary between pixels best-1 and best
}

// Column of the dark->bright step along row r from the pixels' coverage: each pixel covers
// [c - 0.5, c + 0.5], so the summed dark fraction over a window across the step is the edge's
// distance from the window's left border.
double coverageEdgeColumn(const cv::Mat& img, int r, int u0) {
  const double A = 0.5 * (img.at<uint8_t>(r, u0 - 7) + img.at<uint8_t>(r, u0 - 6));
  const double B = 0.5 * (img.at<uint8_t>(r, u0 + 6) + img.at<uint8_t>(r, u0 + 7));
  double dark = 0.0;
  for (int c = u0 - 5; c <= u0 + 5; ++c) dark += (B - img.at<uint8_t>(r, c)) / (B - A);
  return u0 - 5 - 0.5 + dark;
}

}  // namespace

TEST(SimRender, VerticalCornerAtProjectedColumnAndDepth) {
  const CameraInfo cam = testCamera();
  RenderOptions ro;
  ro.width = cam.width;
  ro.height = cam.height;
  const double y_edge = 0.4;  // corner at (2.5, 0.4) on the front face x = 2.5
  Renderer r(cornerScene(y_edge), cam, ro);
  cv::Mat depth;
  const cv::Mat img = r.render(opticalPose(0, 0, 1.2, 0.0), &depth);
  ASSERT_EQ(img.cols, cam.width);
  ASSERT_EQ(img.type(), CV_8UC1);
  // Corner point in optical frame: x = -y_edge, z = 2.5 -> u = cx + f * x / z.
  const double u_expected = cam.K(0, 2) + cam.K(0, 0) * (-y_edge) / 2.5;
  for (int row : {60, 120, 180}) EXPECT_NEAR(edgeColumn(img, row), u_expected, 1.0) << row;
  // The box (bright) is right of the edge, the back wall left of it.
  EXPECT_GT(img.at<uint8_t>(120, static_cast<int>(u_expected) + 5), 150);
  EXPECT_LT(img.at<uint8_t>(120, static_cast<int>(u_expected) - 5), 120);
  // Depth: 2.5 m on the box face, 4 m on the back wall.
  EXPECT_NEAR(depth.at<float>(120, static_cast<int>(u_expected) + 10), 2.5, 0.02);
  EXPECT_NEAR(depth.at<float>(120, static_cast<int>(u_expected) - 10), 4.0, 0.03);
  // Top of the box (z = 2.0) at v = cy - f * (2.0 - 1.2) / 2.5.
  const double v_top = cam.K(1, 2) - cam.K(1, 1) * 0.8 / 2.5;
  const int col = static_cast<int>(u_expected) + 20;
  EXPECT_GT(img.at<uint8_t>(static_cast<int>(v_top + 2), col), 150);
  EXPECT_LT(img.at<uint8_t>(static_cast<int>(v_top - 2), col), 120);
}

TEST(SimRender, OffCentrePrincipalPointAndYaw) {
  CameraInfo cam = testCamera();
  cam.K(0, 2) = 140.0;
  cam.K(1, 2) = 130.0;
  cam.P.block<3, 3>(0, 0) = cam.K;
  RenderOptions ro;
  ro.width = cam.width;
  ro.height = cam.height;
  Renderer r(cornerScene(0.4), cam, ro);
  const double yaw = deg2rad(5.0);
  const cv::Mat img = r.render(opticalPose(0, 0, 1.2, yaw), nullptr);
  const Eigen::Isometry3d T = opticalPose(0, 0, 1.2, yaw);
  const Eigen::Vector3d pc = T.inverse() * Eigen::Vector3d(2.5, 0.4, 1.0);
  const double u = cam.K(0, 2) + cam.K(0, 0) * pc.x() / pc.z();
  EXPECT_NEAR(edgeColumn(img, 130), u, 1.0);
}

TEST(SimRender, TextureRowZeroIsTop) {
  Scene s;
  TexturedQuad q = wallQuad(Eigen::Vector2d(3, 2), Eigen::Vector2d(3, -2), 0.2, 2.2);
  q.texture = cv::Mat(64, 64, CV_8U, cv::Scalar(30));
  q.texture.rowRange(0, 32).setTo(220);  // top half bright
  s.quads.push_back(q);
  const CameraInfo cam = testCamera();
  RenderOptions ro;
  ro.width = cam.width;
  ro.height = cam.height;
  Renderer r(s, cam, ro);
  const cv::Mat img = r.render(opticalPose(0, 0, 1.2, 0.0));
  // Texture midline at z = 1.2 -> image row cy; above it bright.
  EXPECT_GT(img.at<uint8_t>(60, 160), 150);
  EXPECT_LT(img.at<uint8_t>(180, 160), 80);
}

TEST(SimRender, StereoDisparityMatchesBaseline) {
  const CameraInfo cam = testCamera();
  RenderOptions ro;
  ro.width = cam.width;
  ro.height = cam.height;
  Renderer r(cornerScene(0.4), cam, ro);
  const double b = 0.2;
  const Eigen::Isometry3d left = opticalPose(0, 0.1, 1.2, 0.0);
  const Eigen::Isometry3d right = left * Eigen::Translation3d(b, 0, 0);
  const cv::Mat L = r.render(left), R = r.render(right);
  StereoModel sm;
  sm.fx = cam.K(0, 0);
  sm.baseline = b;
  // The corner (y = 0.4) seen 0.3 m and 0.5 m left of the cameras at 2.5 m depth.
  const double uL = cam.K(0, 2) - cam.K(0, 0) * 0.3 / 2.5,
               uR = cam.K(0, 2) - cam.K(0, 0) * 0.5 / 2.5;
  const double d = coverageEdgeColumn(L, 120, static_cast<int>(std::lround(uL))) -
                   coverageEdgeColumn(R, 120, static_cast<int>(std::lround(uR)));
  EXPECT_NEAR(d, sm.disparityAt(2.5), 0.3);
  EXPECT_GT(d, 10.0);
}

TEST(SimRender, DynamicPartsAppearAndMove) {
  const CameraInfo cam = testCamera();
  RenderOptions ro;
  ro.width = cam.width;
  ro.height = cam.height;
  Renderer r(cornerScene(2.5), cam, ro);  // box out of view: only the back wall
  Part p;
  p.kind = Part::Kind::Cylinder;
  p.r0 = p.r1 = 0.3;
  p.length = 2.0;
  p.gray = 1.0;
  p.pose = Eigen::Translation3d(3.0, 0.0, 0.0) * Eigen::Isometry3d::Identity();
  r.setDynamicParts({p});
  cv::Mat depth;
  r.render(opticalPose(0, 0, 1.2, 0.0), &depth);
  EXPECT_NEAR(depth.at<float>(120, 160), 2.7, 0.07);  // polygonal cylinder (16 slices)
  p.pose = Eigen::Translation3d(3.0, 1.5, 0.0) * Eigen::Isometry3d::Identity();
  r.setDynamicParts({p});
  r.render(opticalPose(0, 0, 1.2, 0.0), &depth);
  EXPECT_NEAR(depth.at<float>(120, 160), 4.0, 0.03);
  r.setDynamicParts({});
}

TEST(SimRender, SensorModelAddsNoiseAndKeepsMean) {
  SensorOptions so;
  so.noise_sigma = 3.0;
  so.blur_sigma = 0.0;
  so.exposure_jitter = 0.0;
  SensorModel sm(so, 7);
  const CameraInfo cam = testCamera();
  const cv::Mat clean(240, 320, CV_8U, cv::Scalar(100));
  const cv::Mat out = sm.apply(clean, cam);
  cv::Scalar mean, sd;
  cv::meanStdDev(out, mean, sd);
  EXPECT_NEAR(mean[0], 100.0, 0.5);
  EXPECT_NEAR(sd[0], 3.0, 0.5);
  SensorOptions bad = so;
  bad.noise_sigma = -1;
  EXPECT_THROW(SensorModel(bad, 1), std::invalid_argument);
}

TEST(SimRender, ScaleCameraInfoKeepsFieldOfView) {
  const CameraInfo cam = testCamera(640, 480, 420.0);
  const CameraInfo half = scaleCameraInfo(cam, 320, 240);
  EXPECT_DOUBLE_EQ(half.K(0, 0), 210.0);
  EXPECT_DOUBLE_EQ(half.K(0, 2), 159.5);
  EXPECT_DOUBLE_EQ(half.P(1, 2), 119.5);
}

TEST(SimRender, SupersamplingPutsEdgesAtSubPixelColumns) {
  // The corner at several sub-pixel offsets: with 4 x 4 samples per pixel the box-filtered
  // step sits within 0.2 px of the projection (quantised to 1/4 px, grey levels to 8 bits);
  // with one sample the column is rounded to the pixel grid (errors up to 0.5 px).
  const CameraInfo cam = testCamera();
  double worst[2] = {0.0, 0.0};
  for (int ss : {1, 4}) {
    RenderOptions ro;
    ro.width = cam.width;
    ro.height = cam.height;
    ro.supersample = ss;
    for (double y_edge : {0.400, 0.403, 0.406, 0.409}) {
      Renderer r(cornerScene(y_edge), cam, ro);
      const cv::Mat img = r.render(opticalPose(0, 0, 1.2, 0.0));
      ASSERT_EQ(img.cols, cam.width);
      ASSERT_EQ(img.rows, cam.height);
      const double u = cam.K(0, 2) + cam.K(0, 0) * (-y_edge) / 2.5;
      const int u0 = static_cast<int>(std::lround(u));
      for (int row : {80, 120}) {
        const double e = std::abs(coverageEdgeColumn(img, row, u0) - u);
        worst[ss == 4] = std::max(worst[ss == 4], e);
      }
    }
  }
  EXPECT_LT(worst[1], 0.2) << "1 sample: " << worst[0];
  EXPECT_GT(worst[0], 0.3) << "4 x 4 samples: " << worst[1];  // one sample: on the pixel grid
}

TEST(SimRender, SupersampleIsValidated) {
  RenderOptions ro;
  ro.supersample = 0;
  EXPECT_THROW(ro.validate(), std::invalid_argument);
  ro.supersample = 5;
  EXPECT_THROW(ro.validate(), std::invalid_argument);
  ro.supersample = 2;
  EXPECT_NO_THROW(ro.validate());
}
