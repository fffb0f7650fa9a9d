// Stereo calibration on OpenCV's 13 chessboard pairs: the targets, the rectification written for
// image_proc, and the robust averaging.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <Eigen/Core>

#include <cmath>
#include <cstdlib>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <random>

#include "edgeloc/core/calibration/stereo.h"
#include "edgeloc/core/geometry.h"
#include "test_util.h"

using namespace edgeloc;
using namespace edgeloc::calib;

namespace {

using edgeloc::test::dataDir;

}  // namespace

TEST(CalibrationStereo, MeanRotationRecoversTheCentre) {
  const Eigen::Matrix3d R0 = rotationRPY(0.1, -0.2, 0.3);
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 0.01);
  std::vector<Eigen::Matrix3d> Rs;
  for (int i = 0; i < 200; ++i) Rs.push_back(R0 * rotationRPY(n(rng), n(rng), n(rng)));
  EXPECT_LT(rad2deg(rotationAngle(meanRotation(Rs), R0)), 0.1);
}

TEST(CalibrationStereo, MismatchedPairsAreRefused) {
  View v;
  EXPECT_THROW(calibrateStereo({v, v}, {v}, StereoOptions()), std::runtime_error);
  StereoOptions o;
  o.outlier_factor = 1.0;
  EXPECT_THROW(o.validate(), std::invalid_argument);
}

TEST(CalibrationStereo, OpenCvPairsMeetTargetsAndRectify) {
  struct stat st;
  const std::string dir = dataDir() + "/calib/opencv_chessboard_stereo";
  if (::stat(dir.c_str(), &st) != 0) FAIL() << "data directory missing: " << dir;
  PatternOptions p;
  p.cols = 9;
  p.rows = 6;
  p.square = 0.025;
  std::vector<std::string> fl, fr;
  const auto lv = detectViews(expandImages(dir + "/left*.jpg"), p, &fl);
  const auto rv = detectViews(expandImages(dir + "/right*.jpg"), p, &fr);
  ASSERT_TRUE(fl.empty() && fr.empty());
  ASSERT_EQ(lv.size(), 13u);
  ASSERT_EQ(rv.size(), 13u);
  const StereoResult r = calibrateStereo(lv, rv, StereoOptions());
  EXPECT_LE(r.rms_px, 0.45);
  EXPECT_LE(r.epipolar_px, 0.40);
  EXPECT_GE(r.pairs_used, 10);
  // Independent reference: OpenCV's stereo_calib sample, 3.34 squares = 83.6 mm.
  EXPECT_NEAR(r.baseline_m, 0.0836, 0.004);
  EXPECT_LT(r.rotation_deg, 3.0);
  // The right camera is to the right: x of the left camera centre in the right frame is < 0.
  EXPECT_LT(r.right_T_left.translation().x(), 0.0);
  EXPECT_LT(r.spread_rot_deg, 1.0);
  // A sane calibration passes the checks made before it is written.
  EXPECT_TRUE(stereoSanityProblems(r, lv, rv).empty());

  // Files as image_proc reads them; a rectified stereo model comes out of them.
  char tmpl[] = "/tmp/edgeloc_stereo_XXXXXX";
  ASSERT_NE(::mkdtemp(tmpl), nullptr);
  saveCameraInfoYaml(std::string(tmpl) + "/left.yaml", r.left);
  saveCameraInfoYaml(std::string(tmpl) + "/right.yaml", r.right);
  const CameraInfo L = loadCameraInfoYaml(std::string(tmpl) + "/left.yaml");
  const CameraInfo R = loadCameraInfoYaml(std::string(tmpl) + "/right.yaml");
  const StereoModel m = StereoModel::fromCameraInfos(L, R);
  EXPECT_NEAR(m.baseline, r.baseline_m, 1e-4);

  // Rectified corresponding corners lie on the same row.
  double dy = 0;
  size_t n = 0;
  for (size_t i = 0; i < lv.size(); ++i) {
    if (r.pairs[i].rejected) continue;
    std::vector<cv::Point2d> pl, pr, ql, qr;
    for (const auto& q : lv[i].image_points) pl.emplace_back(q.x(), q.y());
    for (const auto& q : rv[i].image_points) pr.emplace_back(q.x(), q.y());
    cv::Mat K1, D1(L.D, true), R1, P1, K2, D2(R.D, true), R2, P2;
    cv::eigen2cv(L.K, K1);
    cv::eigen2cv(L.R, R1);
    cv::eigen2cv(L.P, P1);
    cv::eigen2cv(R.K, K2);
    cv::eigen2cv(R.R, R2);
    cv::eigen2cv(R.P, P2);
    cv::undistortPoints(pl, ql, K1, D1, R1, P1);
    cv::undistortPoints(pr, qr, K2, D2, R2, P2);
    // Same board point order in both (the pair may have been reversed internally): match by
    // nearest row instead of index when orders differ.
    const bool reversed = (ql.back() - ql.front()).dot(qr.back() - qr.front()) < 0;
    for (size_t j = 0; j < ql.size(); ++j) {
      dy += std::abs(ql[j].y - qr[reversed ? ql.size() - 1 - j : j].y);
      ++n;
    }
  }
  EXPECT_LT(dy / n, 0.5) << "rectified rows differ";
}

// calibrate_stereo used to write a calibration (exit 0) with left and right swapped (right
// P[0][3] > 0) or with the same images for both cameras (baseline 1e-17 m).
TEST(CalibrationStereo, SwappedOrSameImagesAreRefused) {
  struct stat st;
  const std::string dir = dataDir() + "/calib/opencv_chessboard_stereo";
  if (::stat(dir.c_str(), &st) != 0) FAIL() << "data directory missing: " << dir;
  PatternOptions p;
  p.cols = 9;
  p.rows = 6;
  p.square = 0.025;
  std::vector<std::string> fl, fr;
  auto lfiles = expandImages(dir + "/left*.jpg"), rfiles = expandImages(dir + "/right*.jpg");
  lfiles.resize(6);
  rfiles.resize(6);
  const auto lv = detectViews(lfiles, p, &fl);
  const auto rv = detectViews(rfiles, p, &fr);
  ASSERT_EQ(lv.size(), 6u);
  ASSERT_EQ(rv.size(), 6u);
  StereoOptions o;
  o.joint_refine = false;

  const StereoResult swapped = calibrateStereo(rv, lv, o);
  const auto sp = stereoSanityProblems(swapped, rv, lv);
  ASSERT_EQ(sp.size(), 1u);
  EXPECT_NE(sp[0].find("swapped"), std::string::npos) << sp[0];
  EXPECT_GT(swapped.right.P(0, 3), 0.0);

  std::vector<std::string> problems;
  try {
    const StereoResult same = calibrateStereo(lv, lv, o);
    problems = stereoSanityProblems(same, lv, lv);
  } catch (const std::runtime_error& e) {
    problems.push_back(e.what());  // refusing in calibrateStereo itself is as good
  }
  ASSERT_FALSE(problems.empty());
  bool named = false;
  for (const auto& s : problems) named |= s.find("same") != std::string::npos;
  EXPECT_TRUE(named) << problems[0];
}

// The checks of stereoSanityProblems on made-up results (no data needed): a baseline of zero,
// below the bound or not a number, and a non-finite projection each refuse the calibration.
TEST(CalibrationStereo, SanityChecksOnBaselineAndFiniteness) {
  auto view = [](const std::string& name, double dx) {
    View v;
    v.name = name;
    for (int k = 0; k < 4; ++k) v.image_points.push_back({100.0 + 10 * k + dx, 200.0});
    return v;
  };
  const std::vector<View> lv{view("l1", 0), view("l2", 0)}, rv{view("r1", -40), view("r2", -40)};
  auto result = [](double baseline) {
    StereoResult r;
    r.baseline_m = baseline;
    r.left.P(0, 0) = r.right.P(0, 0) = 500.0;
    r.right.P(0, 3) = -500.0 * baseline;
    r.right_T_left.translation() = Eigen::Vector3d(-baseline, 0, 0);
    return r;
  };
  EXPECT_TRUE(stereoSanityProblems(result(0.1), lv, rv).empty());
  for (double b : {0.0, 0.001, -0.1, std::nan("")}) {
    const auto p = stereoSanityProblems(result(b), lv, rv);
    bool named = false;  // a NaN baseline also makes P not finite: two problems
    for (const auto& s : p) named |= s.find("baseline") != std::string::npos;
    EXPECT_TRUE(named) << "baseline " << b << ": " << (p.empty() ? "no problem" : p[0]);
  }
  StereoResult nan_p = result(0.1);
  nan_p.right.P(0, 2) = std::nan("");
  const auto p = stereoSanityProblems(nan_p, lv, rv);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_NE(p[0].find("not finite"), std::string::npos) << p[0];
}
