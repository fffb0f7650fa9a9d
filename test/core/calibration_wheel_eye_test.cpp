// Wheel-eye (AX=XB) calibration: ViSP's Franka eye-in-hand data against the published eMc,
// a simulated B21 pan-tilt calibration with known X, the degenerate pan-only motion, and
// messages on malformed pose files.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <Eigen/Core>

#include <cstdlib>
#include <fstream>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "edgeloc/core/calibration/benchmark.h"
#include "edgeloc/core/geometry.h"
#include "test_util.h"

using namespace edgeloc;
using namespace edgeloc::calib;

namespace {

using edgeloc::test::dataDir;

std::string tempDir() {
  char tmpl[] = "/tmp/edgeloc_wheel_eye_XXXXXX";
  return ::mkdtemp(tmpl) ? std::string(tmpl) : std::string("/tmp");
}

std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(CalibrationWheelEye, FrankaMatchesPublishedEmc) {
  struct stat st;
  const std::string dir = dataDir() + "/calib/visp_eye_in_hand";
  if (::stat(dir.c_str(), &st) != 0) FAIL() << "data directory missing: " << dir;
  PatternOptions p;
  p.cols = 9;
  p.rows = 6;
  p.square = 0.0236;
  const auto stations = loadVispEyeInHand(
      dir + "/franka_image-*.png", dir + "/franka_pose_rPe_*.yaml", dir + "/franka_camera.xml", p);
  ASSERT_EQ(stations.size(), 8u);
  const CameraInfo cam = loadIntrinsics(dir + "/franka_camera.xml");
  WheelEyeOptions wo;
  wo.refine_reprojection = true;
  const WheelEyeResult r = calibrateWheelEye(stations, wo, &cam);
  Eigen::Isometry3d ref = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d tu(0.00178, 0.00917, 1.58178);
  ref.linear() = Eigen::AngleAxisd(tu.norm(), tu.normalized()).matrix();
  ref.translation() = Eigen::Vector3d(0.05772, -0.03392, -0.04228);
  const PoseError e = poseError(r.effector_T_cam_visp, ref);
  EXPECT_LT(e.rot_deg, 0.05);
  EXPECT_LT(e.trans_mm, 0.5);
  // Residuals are reported per station and are of the published size (0.456 deg, 5.41 mm).
  ASSERT_EQ(r.residuals.size(), 8u);
  EXPECT_GT(r.residual_rotation_deg, 0.0);
  EXPECT_LT(r.residual_rotation_deg, 2.0);
  EXPECT_LT(r.residual_translation_mm, 20.0);
  // The reprojection refinement ran; it trusts the arm's poses, whose errors show up as a
  // reprojection RMS of pixels (not the ~0.3 px of the corners).
  EXPECT_TRUE(r.refined);
  EXPECT_GT(r.reprojection_rms_px, 1.0);
}

TEST(CalibrationWheelEye, SimulatedB21RecoversX) {
  const auto exact = simulateB21WheelEye({-0.25, 0.0, 0.25}, {-0.15, 0.0, 0.15}, 0.0, 1);
  EXPECT_LT(exact.error.rot_deg, 1e-6);
  EXPECT_LT(exact.error.trans_mm, 1e-4);
  const auto noisy = simulateB21WheelEye({-0.25, -0.125, 0.0, 0.125, 0.25},
                                         {-0.3, -0.15, 0.0, 0.15, 0.3}, 0.3, 11);
  EXPECT_GE(noisy.result.stations_used, 9);
  EXPECT_LT(noisy.error.rot_deg, 0.1);
  EXPECT_LT(noisy.error.trans_mm, 2.0);
  EXPECT_NEAR(noisy.result.reprojection_rms_px, 0.3 * std::sqrt(2.0), 0.1);
}

TEST(CalibrationWheelEye, PanOnlyIsRefused) {
  const std::string m = messageOf([] {
    simulateB21WheelEye({-0.4, -0.2, 0.0, 0.2, 0.4}, {0.0}, 0.3, 1);
  });
  EXPECT_NE(m.find("degenerate"), std::string::npos) << m;
  EXPECT_NE(m.find("tilt"), std::string::npos) << m;
  // Too few stations.
  const std::string m2 = messageOf([] { simulateB21WheelEye({0.0, 0.2}, {0.0}, 0.3, 1); });
  EXPECT_NE(m2.find("stations"), std::string::npos) << m2;
}

TEST(CalibrationWheelEye, ReversedBoardOrderIsUndone) {
  SyntheticWheelEyeOptions o;
  for (double pan : {-0.2, 0.0, 0.2})
    for (double tilt : {-0.25, 0.0, 0.25}) o.pan_tilt.emplace_back(pan, tilt);
  o.pixel_noise = 0.0;
  auto st = generateSyntheticWheelEye(o);
  ASSERT_GE(st.size(), 6u);
  // Station 3 detected in reverse order: pose turned 180 deg about the board centre.
  const Eigen::Vector3d c = st[3].board_center;
  Eigen::Isometry3d F = Eigen::Isometry3d::Identity();
  F.linear() = Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitZ()).matrix();
  F.translation() = Eigen::Vector3d(2 * c.x(), 2 * c.y(), 0);
  st[3].cam_T_board = st[3].cam_T_board * F;
  for (auto& P : st[3].object_points) P = F * P;
  const auto r = calibrateWheelEye(st, WheelEyeOptions());
  EXPECT_EQ(r.board_flips, 1);
  EXPECT_LT(poseError(r.effector_T_cam, o.head.tilt_to_left_optical).trans_mm, 1e-3);
}

TEST(CalibrationWheelEye, PoseFilesNameTheLine) {
  const std::string d = tempDir();
  {
    std::ofstream f(d + "/poses.txt");
    f << "# image pan tilt [rad]\nimg1.png 0.0 0.0\n\nimg2.png 0.1\n";
  }
  std::string m = messageOf([&] { loadPanTiltFile(d + "/poses.txt"); });
  EXPECT_NE(m.find("poses.txt:4"), std::string::npos) << m;
  {
    std::ofstream f(d + "/deg.txt");
    f << "img1.png 30 10\n";
  }
  m = messageOf([&] { loadPanTiltFile(d + "/deg.txt"); });
  EXPECT_NE(m.find("deg.txt:1"), std::string::npos) << m;
  EXPECT_NE(m.find("degrees"), std::string::npos) << m;
  {
    std::ofstream f(d + "/ok.txt");
    f << "img1.png 0.1 -0.2  # first\n/abs/img2.png -0.3 0.25\n";
  }
  const auto recs = loadPanTiltFile(d + "/ok.txt");
  ASSERT_EQ(recs.size(), 2u);
  EXPECT_EQ(recs[0].image, d + "/img1.png");
  EXPECT_EQ(recs[1].image, "/abs/img2.png");
  EXPECT_DOUBLE_EQ(recs[1].tilt, 0.25);
  EXPECT_EQ(recs[1].line, 2);
  {
    std::ofstream f(d + "/bad_pose.yaml");
    f << "rows: 6\ncols: 1\ndata:\n  - [0.1]\n  - [0.2]\n";
  }
  m = messageOf([&] { loadVispPoseYaml(d + "/bad_pose.yaml"); });
  EXPECT_NE(m.find("bad_pose.yaml"), std::string::npos) << m;
  {
    std::ofstream f(d + "/pose.yaml");
    f << "rows: 6\ncols: 1\ndata:\n  - [0.1]\n  - [0.2]\n  - [0.3]\n  - [0]\n  - [0]\n  - "
         "[1.5707963267948966]\n";
  }
  const Eigen::Isometry3d T = loadVispPoseYaml(d + "/pose.yaml");
  EXPECT_NEAR(T.translation().z(), 0.3, 1e-12);
  EXPECT_NEAR(rad2deg(yawOf(T.linear())), 90.0, 1e-9);
  EXPECT_NE(urdfJointSnippet(T).find("xyz=\"0.1 0.2 0.3\""), std::string::npos);
}

// End to end on rendered images: a chessboard seen through the B21 head at pan/tilt stations,
// written with a pan-tilt pose file, detected, and solved as calibrate_wheel_eye --pan-tilt does.
TEST(CalibrationWheelEye, RenderedPanTiltImages) {
  HeadGeometry head = nominalB21Head();
  head.tilt_to_left_optical =
      head.tilt_to_left_optical * makeIsometry(0.01, 0.006, -0.012, 0.02, -0.015, 0.01);
  CameraInfo cam;
  cam.width = 640;
  cam.height = 480;
  cam.K << 525, 0, 319.5, 0, 525, 239.5, 0, 0, 1;
  cam.D.assign(5, 0.0);
  cam.P.leftCols<3>() = cam.K;
  PatternOptions board;
  board.square = 0.05;
  // Texture: (cols+1) x (rows+1) squares of S px with a one-square white margin.
  const int S = 40, M = S;
  cv::Mat tex(2 * M + (board.rows + 1) * S, 2 * M + (board.cols + 1) * S, CV_8U, cv::Scalar(255));
  for (int r = 0; r <= board.rows; ++r)
    for (int c = 0; c <= board.cols; ++c)
      if ((r + c) % 2 == 0) tex(cv::Rect(M + c * S, M + r * S, S, S)).setTo(0);
  const double k = board.square / S;
  Eigen::Matrix3d A;
  A << k, 0, -(M + S - 0.5) * k, 0, k, -(M + S - 0.5) * k, 0, 0, 1;
  const Eigen::Isometry3d cam0 = head.baseToLeftOptical(0, 0);
  const Eigen::Isometry3d W =
      cam0 * Eigen::Translation3d(-4 * board.square, -2.5 * board.square, 0.9);
  const std::string d = tempDir();
  std::ofstream poses(d + "/stations.txt");
  poses << "# image pan tilt [rad]\n";
  int n = 0;
  for (double pan : {-0.2, 0.0, 0.2})
    for (double tilt : {-0.15, 0.0, 0.15}) {
      const Eigen::Isometry3d cMo = head.baseToLeftOptical(pan, tilt).inverse() * W;
      Eigen::Matrix3d Rt;
      Rt.col(0) = cMo.linear().col(0);
      Rt.col(1) = cMo.linear().col(1);
      Rt.col(2) = cMo.translation();
      const Eigen::Matrix3d H = cam.K * Rt * A;
      cv::Mat Hc, img;
      cv::eigen2cv(H, Hc);
      cv::warpPerspective(tex, img, Hc, cv::Size(640, 480), cv::INTER_AREA, cv::BORDER_CONSTANT,
                          cv::Scalar(128));
      const std::string name = "st" + std::to_string(++n) + ".png";
      cv::imwrite(d + "/" + name, img);
      poses << name << " " << pan << " " << tilt << "\n";
    }
  poses.close();
  std::vector<WheelEyeStation> st;
  for (const auto& rec : loadPanTiltFile(d + "/stations.txt")) {
    View v;
    std::string why;
    ASSERT_TRUE(detectPattern(rec.image, board, v, &why)) << why;
    WheelEyeStation s;
    s.name = rec.image;
    s.base_T_effector = head.baseToTilt(rec.pan, rec.tilt);
    s.cam_T_board = estimateBoardPose(v, cam);
    s.board_center = 0.5 * (v.object_points.front() + v.object_points.back());
    s.image_points = v.image_points;
    s.object_points = v.object_points;
    st.push_back(s);
  }
  ASSERT_EQ(st.size(), 9u);
  WheelEyeOptions o;
  o.refine_reprojection = true;
  const auto r = calibrateWheelEye(st, o, &cam);
  const PoseError e = poseError(r.effector_T_cam, head.tilt_to_left_optical);
  EXPECT_LT(e.rot_deg, 0.1);
  EXPECT_LT(e.trans_mm, 2.0);
  EXPECT_LT(r.reprojection_rms_px, 0.5);
}
