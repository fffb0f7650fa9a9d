// Intrinsic calibration: the exact ViSP -> plumb_bob conversion, the real-data targets (OpenCV's
// chessboard sample, ViSP's circle grid) and messages on bad input.
#include <gtest/gtest.h>

#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpMeterPixelConversion.h>
#include <Eigen/Core>

#include <sys/stat.h>
#include <cstdlib>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <random>

#include "edgeloc/core/calibration/intrinsics.h"
#include "test_util.h"

using namespace edgeloc;
using namespace edgeloc::calib;

namespace {

using edgeloc::test::dataDir;

bool haveData(const std::string& sub) {
  struct stat st;
  return ::stat((dataDir() + "/" + sub).c_str(), &st) == 0;
}

std::vector<View> detectAll(const std::string& glob, const PatternOptions& p) {
  std::vector<std::string> failures;
  auto v = detectViews(expandImages(glob), p, &failures);
  EXPECT_TRUE(failures.empty()) << (failures.empty() ? "" : failures.front());
  return v;
}

PatternOptions chessboard() {
  PatternOptions p;
  p.cols = 9;
  p.rows = 6;
  p.square = 0.025;
  return p;
}

}  // namespace

TEST(CalibrationIntrinsics, VispToPlumbBobIsExact) {
  VispCamera v;
  v.px = 533.2;
  v.py = 531.7;
  v.u0 = 341.1;
  v.v0 = 234.9;
  v.kud = -0.2361;
  v.kdu = 0.2514;
  v.with_distortion = true;
  const CameraInfo info = cameraInfoFromVisp(v, 640, 480);
  ASSERT_EQ(info.D.size(), 5u);
  EXPECT_DOUBLE_EQ(info.D[0], v.kud);
  cv::Mat K, D(info.D, true);
  cv::eigen2cv(info.K, K);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.6, 0.6), z(0.5, 3.0);
  double worst = 0, worst_own = 0;
  for (int i = 0; i < 500; ++i) {
    const double Z = z(rng);
    const Eigen::Vector3d p(u(rng) * Z, u(rng) * Z * 0.75, Z);
    // ViSP's own forward model.
    vpCameraParameters c;
    c.initPersProjWithDistortion(v.px, v.py, v.u0, v.v0, v.kud, v.kdu);
    double uu = 0, vv = 0;
    vpMeterPixelConversion::convertPoint(c, p.x() / p.z(), p.y() / p.z(), uu, vv);
    // OpenCV's plumb_bob with the converted camera_info.
    std::vector<cv::Point3d> P{{p.x(), p.y(), p.z()}};
    std::vector<cv::Point2d> q;
    cv::projectPoints(P, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, D, q);
    worst = std::max(worst, std::hypot(q[0].x - uu, q[0].y - vv));
    const Eigen::Vector2d own = projectPlumbBob(info, p);
    worst_own = std::max(worst_own, std::hypot(own.x() - q[0].x, own.y() - q[0].y));
    EXPECT_NEAR(projectVisp(v, p).x(), uu, 1e-9);
  }
  EXPECT_LT(worst, 1e-9) << "ViSP kud model and plumb_bob D=[kud,0,0,0,0] disagree";
  EXPECT_LT(worst_own, 1e-9);
}

TEST(CalibrationIntrinsics, OwnPlumbBobMatchesOpenCvWithAllCoefficients) {
  CameraInfo c;
  c.width = 640;
  c.height = 480;
  c.K << 530, 0, 320, 0, 529, 240, 0, 0, 1;
  c.D = {-0.27, 0.05, 0.0012, -0.0007, 0.1};
  cv::Mat K, D(c.D, true);
  cv::eigen2cv(c.K, K);
  std::vector<cv::Point3d> P{{0.3, -0.2, 1.0}, {-0.4, 0.3, 1.2}, {0.01, 0.02, 2.0}};
  std::vector<cv::Point2d> q;
  cv::projectPoints(P, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, D, q);
  for (size_t i = 0; i < P.size(); ++i) {
    const Eigen::Vector2d o = projectPlumbBob(c, Eigen::Vector3d(P[i].x, P[i].y, P[i].z));
    EXPECT_NEAR(o.x(), q[i].x, 1e-9);
    EXPECT_NEAR(o.y(), q[i].y, 1e-9);
  }
}

TEST(CalibrationIntrinsics, OptionsValidateNamesTheField) {
  IntrinsicsOptions o;
  o.outlier_factor = 0.5;
  try {
    o.validate();
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("outlier_factor"), std::string::npos);
  }
  int c = 0, r = 0;
  EXPECT_THROW(parseBoardSize("9by6", c, r), std::invalid_argument);
  parseBoardSize("9x6", c, r);
  EXPECT_EQ(c, 9);
  EXPECT_EQ(r, 6);
  EXPECT_THROW(parsePatternType("checkers"), std::invalid_argument);
}

TEST(CalibrationIntrinsics, OpenCvChessboardLeftMeetsTarget) {
  if (!haveData("calib/opencv_chessboard_stereo")) {
    FAIL() << "data directory missing: " << dataDir()
           << "/calib/opencv_chessboard_stereo (set EDGELOC_DATA_DIR)";
  }
  const auto views =
      detectAll(dataDir() + "/calib/opencv_chessboard_stereo/left*.jpg", chessboard());
  ASSERT_EQ(views.size(), 13u);
  const IntrinsicsResult r = calibrateIntrinsics(views, IntrinsicsOptions());
  EXPECT_LE(r.rms_px, 0.40);
  EXPECT_LE(r.rms_all_px, 0.40);
  EXPECT_GE(r.images_used, 10);
  // ViSP's one-coefficient model is worse than the full plumb_bob refinement, and much better
  // than no distortion (ViSP's tutorial: 1.553 px without).
  EXPECT_LT(r.rms_px, r.rms_visp_px);
  EXPECT_GT(r.rms_visp_nodist_px, 1.0);
  // Independent reference: OpenCV's sample found fx = fy = 535.9 px.
  EXPECT_NEAR(r.camera.K(0, 0), 535.9, 0.02 * 535.9);
  EXPECT_NEAR(r.camera.K(1, 1), 535.9, 0.02 * 535.9);
  ASSERT_EQ(r.per_image.size(), 13u);
  for (const auto& p : r.per_image) EXPECT_GT(p.rms_px, 0.0) << p.name;

  // The files round-trip.
  char tmpl[] = "/tmp/edgeloc_calib_XXXXXX";
  ASSERT_NE(::mkdtemp(tmpl), nullptr);
  const std::string dir = tmpl;
  saveCameraInfoYaml(dir + "/camera.yaml", r.camera);
  saveVispCameraXml(dir + "/camera.xml", r, "left");
  const CameraInfo y = loadIntrinsics(dir + "/camera.yaml");
  EXPECT_NEAR(y.K(0, 0), r.camera.K(0, 0), 1e-6);
  ASSERT_EQ(y.D.size(), 5u);
  EXPECT_NEAR(y.D[1], r.camera.D[1], 1e-9);
  const CameraInfo x = loadIntrinsics(dir + "/camera.xml");
  EXPECT_NEAR(x.K(0, 0), r.visp.px, 1e-3);
  EXPECT_NEAR(x.D[0], r.visp.kud, 1e-6);
  EXPECT_EQ(x.width, 640);
}

TEST(CalibrationIntrinsics, VispCircleGridMeetsTarget) {
  if (!haveData("calib/visp_circles")) {
    FAIL() << "data directory missing: " << dataDir() << "/calib/visp_circles";
  }
  PatternOptions p;
  p.type = PatternType::Circles;
  p.cols = 6;
  p.rows = 6;
  p.square = 0.034;
  const auto views = detectAll(dataDir() + "/calib/visp_circles/circles-*.jpg", p);
  ASSERT_EQ(views.size(), 5u);
  const IntrinsicsResult r = calibrateIntrinsics(views, IntrinsicsOptions());
  EXPECT_LE(r.rms_px, 0.30);
  EXPECT_EQ(r.images_used, 5);
}

TEST(CalibrationIntrinsics, BadInputNamesTheImage) {
  if (!haveData("calib/opencv_chessboard_stereo") || !haveData("calib/visp_circles")) {
    FAIL() << "data directory missing: " << dataDir();
  }
  PatternOptions wrong = chessboard();
  wrong.cols = 8;
  wrong.rows = 5;
  View v;
  std::string why;
  const std::string img = dataDir() + "/calib/opencv_chessboard_stereo/left01.jpg";
  EXPECT_FALSE(detectPattern(img, wrong, v, &why));
  EXPECT_NE(why.find("left01.jpg"), std::string::npos) << why;
  EXPECT_NE(why.find("--size"), std::string::npos) << why;
  EXPECT_THROW(detectPattern("/nonexistent/x.png", wrong, v, &why), std::runtime_error);

  // Images of different sizes.
  View a, b, c;
  ASSERT_TRUE(detectPattern(img, chessboard(), a, &why));
  ASSERT_TRUE(detectPattern(dataDir() + "/calib/opencv_chessboard_stereo/left03.jpg", chessboard(),
                            b, &why));
  PatternOptions circles;
  circles.type = PatternType::Circles;
  circles.cols = circles.rows = 6;
  circles.square = 0.034;
  ASSERT_TRUE(detectPattern(dataDir() + "/calib/visp_circles/circles-01.jpg", circles, c, &why));
  try {
    calibrateIntrinsics({a, b, c}, IntrinsicsOptions());
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("circles-01.jpg"), std::string::npos) << m;
    EXPECT_NE(m.find("same size"), std::string::npos) << m;
  }
  EXPECT_THROW(calibrateIntrinsics({a, b}, IntrinsicsOptions()), std::runtime_error);
  EXPECT_THROW(expandImages(dataDir() + "/calib/nothing_here_*.jpg"), std::runtime_error);
}
