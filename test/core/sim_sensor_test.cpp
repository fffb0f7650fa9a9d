// The physical sensor model (issue 14): shot and read noise against the EMVA 1288 formula, the
// auto-exposure loop (exposure first, then gain; recovery after a light is switched), motion
// blur along the image motion, vignetting, the left/right offset, drops and trigger jitter; the
// calibration and odometry faults of a scenario; and that the original model is untouched.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <opencv2/imgproc.hpp>

#include "edgeloc/core/camera.h"
#include "edgeloc/core/geometry.h"
#include "edgeloc/core/head.h"
#include "edgeloc/core/world.h"
#include "edgeloc/sim/odometry.h"
#include "edgeloc/sim/scenario.h"
#include "edgeloc/sim/sensor.h"
#include "edgeloc/sim/simulator.h"

#include "sim_test_camera.h"

using namespace edgeloc;
using namespace edgeloc::sim;

namespace {

// Physical model with nothing but what a test turns on.
SensorOptions bare() {
  SensorOptions o;
  o.noise_sigma = 0.0;
  o.blur_sigma = 0.0;
  o.exposure_jitter = 0.0;
  return o;
}

double stddev(const cv::Mat& m) {
  cv::Scalar mean, sd;
  cv::meanStdDev(m, mean, sd);
  return sd[0];
}

}  // namespace

TEST(SimSensor, ShotAndReadNoiseFollowTheLinearModel) {
  SensorOptions o = bare();
  o.electrons_per_dn = 45.0;
  o.read_noise_e = 30.0;
  ASSERT_TRUE(o.physical());
  SensorModel sm(o, 3);
  const CameraInfo cam = testCamera();
  for (double level : {20.0, 80.0, 200.0}) {
    sm.nextFrame(0.0);
    const cv::Mat out = sm.apply(cv::Mat(240, 320, CV_8U, cv::Scalar(level)), cam);
    // sigma [DN] = sqrt(S / K + (read / K)^2); 8-bit rounding adds 1/12 DN^2.
    const double expected = std::sqrt(level / 45.0 + std::pow(30.0 / 45.0, 2) + 1.0 / 12.0);
    EXPECT_NEAR(cv::mean(out)[0], level, 0.3) << level;
    EXPECT_NEAR(stddev(out), expected, 0.1 * expected) << level;
  }
}

TEST(SimSensor, AutoExposureUsesExposureFirstThenGain) {
  SensorOptions o = bare();
  o.auto_exposure = true;
  o.electrons_per_dn = 45.0;
  SensorModel sm(o, 5);
  const CameraInfo cam = testCamera();
  // A dim scene: 40 DN at the reference exposure needs 110 / 40 = 2.75 x the exposure.
  const cv::Mat dim(240, 320, CV_8U, cv::Scalar(40));
  double t = 0.0;
  for (int k = 0; k < 40; ++k, t += 0.1) {
    sm.nextFrame(t);
    sm.apply(dim, cam);
  }
  sm.nextFrame(t);
  const cv::Mat out_dim = sm.apply(dim, cam);
  EXPECT_NEAR(cv::mean(out_dim)[0], 110.0, 3.0);
  EXPECT_NEAR(sm.exposureTime(), 0.0275, 0.002);
  EXPECT_NEAR(sm.currentGain(), 1.0, 1e-9);
  // A darker one: the exposure stops at 30 ms, the gain makes up the rest (and the noise grows).
  const cv::Mat dark(240, 320, CV_8U, cv::Scalar(10));
  for (int k = 0; k < 60; ++k, t += 0.1) {
    sm.nextFrame(t);
    sm.apply(dark, cam);
  }
  sm.nextFrame(t);
  const cv::Mat out_dark = sm.apply(dark, cam);
  EXPECT_NEAR(cv::mean(out_dark)[0], 110.0, 3.0);
  EXPECT_DOUBLE_EQ(sm.exposureTime(), o.exposure_time_max);
  EXPECT_NEAR(sm.currentGain(), 110.0 / 30.0, 0.15);
  EXPECT_GT(stddev(out_dark), 1.5 * stddev(out_dim));
}

TEST(SimSensor, LightSwitchedOffDarkensThenTheExposureRecovers) {
  SensorOptions o = bare();
  o.auto_exposure = true;
  o.light_events = {{2.0, 0.4}};
  SensorModel sm(o, 9);
  const CameraInfo cam = testCamera();
  const cv::Mat scene(240, 320, CV_8U, cv::Scalar(110));
  std::vector<double> means;
  for (int k = 0; k < 60; ++k) {
    sm.nextFrame(0.1 * k);
    means.push_back(cv::mean(sm.apply(scene, cam))[0]);
  }
  EXPECT_NEAR(means[19], 110.0, 1.0);  // t = 1.9 s
  EXPECT_NEAR(means[20], 44.0, 1.5);   // the light goes off: 0.4 x
  EXPECT_LT(means[21], 60.0);          // the loop corrects a fraction per frame
  EXPECT_NEAR(means[59], 110.0, 3.0);  // and recovers
  EXPECT_DOUBLE_EQ(o.lightAt(1.99), 1.0);
  EXPECT_DOUBLE_EQ(o.lightAt(2.0), 0.4);
}

TEST(SimSensor, MotionBlurSmearsAlongTheImageMotionOnly) {
  SensorOptions o = bare();
  o.motion_blur = true;
  SensorModel sm(o, 1);
  const CameraInfo cam = testCamera();
  cv::Mat step(240, 320, CV_8U, cv::Scalar(50));
  step.colRange(160, 320).setTo(200);
  sm.nextFrame(0.0);
  const cv::Mat h = sm.apply(step, cam, 0, cv::Point2d(8.0, 0.0));
  const cv::Mat v = sm.apply(step, cam, 0, cv::Point2d(0.0, 8.0));
  // Horizontal motion: the step ramps over about 8 px; vertical motion leaves it sharp.
  int ramp = 0;
  for (int c = 140; c < 180; ++c) {
    const int g = h.at<uchar>(120, c);
    if (g > 60 && g < 190) ++ramp;
  }
  EXPECT_GE(ramp, 6);
  EXPECT_LE(ramp, 9);
  EXPECT_EQ(v.at<uchar>(120, 159), 50);
  EXPECT_EQ(v.at<uchar>(120, 160), 200);
  // The image motion of a camera turning by 0.5 deg about its vertical axis: fx tan(0.5 deg).
  Eigen::Isometry3d a = Eigen::Isometry3d::Identity(), b = a;
  b.linear() = Eigen::AngleAxisd(deg2rad(0.5), Eigen::Vector3d::UnitY()).toRotationMatrix();
  const cv::Point2d d = imageMotion(a, b, 420.0, 420.0);
  EXPECT_NEAR(std::abs(d.x), 420.0 * std::tan(deg2rad(0.5)), 0.05);
  EXPECT_NEAR(d.y, 0.0, 1e-9);
}

TEST(SimSensor, VignettingAndTheRightCamerasOffset) {
  SensorOptions o = bare();
  o.vignetting = 0.3;
  o.right_gain_offset = 0.05;
  SensorModel sm(o, 1);
  const CameraInfo cam = testCamera();
  const cv::Mat flat(240, 320, CV_8U, cv::Scalar(200));
  sm.nextFrame(0.0);
  const cv::Mat l = sm.apply(flat, cam, 0);
  const cv::Mat r = sm.apply(flat, cam, 1);
  EXPECT_NEAR(l.at<uchar>(120, 160), 200, 1);
  EXPECT_NEAR(l.at<uchar>(0, 0), 140, 1);  // 1 - 0.3 at the corner
  EXPECT_NEAR(r.at<uchar>(120, 160), 210, 1);
}

TEST(SimSensor, DropsAndTriggerJitterAtTheirRates) {
  SensorOptions o = bare();
  o.drop_rate = 0.1;
  o.sync_jitter = 0.002;
  SensorModel sm(o, 11);
  int drops[2] = {0, 0};
  double s2 = 0.0;
  const int n = 4000;
  for (int k = 0; k < n; ++k) {
    sm.nextFrame(0.1 * k);
    for (int c = 0; c < 2; ++c) drops[c] += sm.dropped(c);
    s2 += sm.rightDelay() * sm.rightDelay();
  }
  EXPECT_NEAR(drops[0] / static_cast<double>(n), 0.1, 0.02);
  EXPECT_NEAR(drops[1] / static_cast<double>(n), 0.1, 0.02);
  EXPECT_NEAR(std::sqrt(s2 / n), 0.002, 0.0002);
}

TEST(SimSensor, OriginalModelUnchangedAndOptionsChecked) {
  EXPECT_FALSE(SensorOptions().physical());
  EXPECT_TRUE(SensorOptions::realistic().physical());
  EXPECT_NO_THROW(SensorOptions::realistic().validate());
  SensorOptions o = bare();
  o.read_noise_e = 10.0;  // without electrons_per_dn
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = bare();
  o.light_events = {{5.0, 0.5}, {2.0, 2.0}};
  EXPECT_THROW(o.validate(), std::invalid_argument);
  o = bare();
  o.exposure_time = 0.5;  // above exposure_time_max
  EXPECT_THROW(o.validate(), std::invalid_argument);
  // A lens distortion is added only where the calibration has none.
  const CameraInfo d = withLensDistortion(testCamera());
  ASSERT_EQ(d.D.size(), 5u);
  EXPECT_LT(d.D[0], 0.0);
  CameraInfo own = testCamera();
  own.D = {0.1, 0, 0, 0, 0};
  EXPECT_DOUBLE_EQ(withLensDistortion(own).D[0], 0.1);
}

TEST(SimSensor, ScenarioKeysPresetAndFaults) {
  const Scenario s = parseScenarioYaml(R"(
start: {x: 1, y: 2, theta_deg: 0}
segments:
  - {straight: 1.0}
sensor: {preset: realistic, vignetting: 0.1, light_events: [{time: 3, factor: 0.5}]}
calibration_error: {baseline_rel: 0.005, head_yaw_deg: 0.3, cx_px: 1.5}
odometry: {wheel_radius_error: 0.002, track_width: 0.4, bumps: [{time: 5, forward: 0.01, yaw_deg: 2}]}
)",
                                       "t");
  EXPECT_TRUE(s.sensor.auto_exposure);
  EXPECT_DOUBLE_EQ(s.sensor.vignetting, 0.1);  // the key overrides the preset
  ASSERT_EQ(s.sensor.light_events.size(), 1u);
  EXPECT_DOUBLE_EQ(s.calibration_error.baseline_rel, 0.005);
  EXPECT_NEAR(s.calibration_error.head_yaw, deg2rad(0.3), 1e-12);
  ASSERT_EQ(s.odometry.bumps.size(), 1u);
  EXPECT_NEAR(s.odometry.bumps[0].yaw, deg2rad(2), 1e-12);
  auto err = [](const std::string& extra) {
    try {
      parseScenarioYaml(
          "start: {x: 1, y: 2, theta_deg: 0}\nsegments:\n  - {straight: 1.0}\n" + extra,
          "bad.yaml");
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(err("sensor: {preset: cinema}").find("sensor.preset"), std::string::npos);
  EXPECT_NE(err("calibration_error: {baseline: 0.01}").find("calibration_error.baseline"),
            std::string::npos);
  EXPECT_NE(err("calibration_error: {head_yaw_deg: 90}").find("head_yaw_deg"), std::string::npos);
  EXPECT_NE(err("odometry: {bumps: [{forward: 0.01}]}").find("bumps[0].time"), std::string::npos);
  EXPECT_NE(err("sensor: {light_events: [{time: 1}]}").find("light_events[0]"), std::string::npos);
  // The realistic profile keeps the scenario's own calibration error and light events.
  Scenario p = s;
  applyRealisticProfile(&p);
  EXPECT_DOUBLE_EQ(p.calibration_error.cx_px, 1.5);
  EXPECT_EQ(p.sensor.light_events.size(), 1u);
  EXPECT_DOUBLE_EQ(p.odometry.wheel_radius_error, 0.002);
  Scenario q =
      parseScenarioYaml("start: {x: 1, y: 2, theta_deg: 0}\nsegments:\n  - {straight: 1.0}\n", "t");
  applyRealisticProfile(&q);
  EXPECT_DOUBLE_EQ(q.calibration_error.baseline_rel, 0.005);
  EXPECT_GT(q.odometry.bumps.size(), 10u);
}

TEST(SimSensor, CalibrationErrorPerturbsTheTrueHeadAndCamera) {
  CalibrationError e;
  e.baseline_rel = 0.01;
  e.head_yaw = deg2rad(0.3);
  e.focal_rel = 0.02;
  e.cx_px = 2.0;
  const HeadGeometry nominal = nominalB21Head();
  const HeadGeometry h = e.perturbHead(nominal);
  EXPECT_NEAR(h.baseline, 1.01 * nominal.baseline, 1e-12);
  // The optical axis turns by the head yaw; the camera centre stays.
  const Eigen::Vector3d z0 = nominal.baseToLeftOptical(0, 0).linear().col(2);
  const Eigen::Vector3d z1 = h.baseToLeftOptical(0, 0).linear().col(2);
  EXPECT_NEAR(std::acos(std::min(1.0, z0.dot(z1))), deg2rad(0.3), 1e-9);
  EXPECT_LT(
      (h.baseToLeftOptical(0, 0).translation() - nominal.baseToLeftOptical(0, 0).translation())
          .norm(),
      1e-12);
  const CameraInfo c = e.perturbCamera(testCamera());
  EXPECT_NEAR(c.P(0, 0), 1.02 * 210.0, 1e-9);
  EXPECT_NEAR(c.P(0, 2), 159.5 + 2.0, 1e-9);
  EXPECT_FALSE(CalibrationError().any());
  EXPECT_TRUE(e.any());
}

TEST(SimSensor, WheelRadiusErrorAndBumpsInTheOdometry) {
  OdometryErrorOptions o = OdometryErrorOptions::perfect();
  o.wheel_radius_error = 0.002;
  o.track_width = 0.4;
  OdometryModel m(o, 1);
  for (int k = 0; k < 1000; ++k) m.step(0.01, 0.0, 0.0);  // 10 m straight (true)
  // The base turned 0.002 / 0.4 rad per metre that the odometry missed.
  EXPECT_NEAR(m.pose().theta, -0.05, 1e-9);
  m.bump(0.02, deg2rad(2));
  EXPECT_NEAR(m.pose().theta, -0.05 + deg2rad(2), 1e-9);
  o.bumps = {{5.0, 0.0, 0.0}, {1.0, 0.0, 0.0}};
  EXPECT_THROW(o.validate(), std::invalid_argument);
}

// Through the Simulator on the bundled corridor (320x240, one sample per pixel): the calibration
// error moves what is rendered but not what is recorded, drops leave empty images, bumps jump
// the odometry at their time.
namespace {

struct Corridor {
  World world = loadWorldYaml(
      (std::filesystem::path(EDGELOC_SOURCE_DIR) / "maps" / "mmw4f" / "world.yaml").string());
  CameraInfo left = loadCameraInfoYaml(
      (std::filesystem::path(EDGELOC_SOURCE_DIR) / "calib" / "b21" / "left.yaml").string());
  CameraInfo right = loadCameraInfoYaml(
      (std::filesystem::path(EDGELOC_SOURCE_DIR) / "calib" / "b21" / "right.yaml").string());
  HeadGeometry head = loadHeadYaml(
      (std::filesystem::path(EDGELOC_SOURCE_DIR) / "calib" / "b21" / "head.yaml").string());
  SimulatorOptions opt() const {
    SimulatorOptions o;
    o.render.width = 320;
    o.render.height = 240;
    o.render.supersample = 1;
    return o;
  }
  Scenario scenario(const std::string& extra, const std::string& sensor = "",
                    const std::string& odometry = "") const {
    return parseScenarioYaml(
        "site: mmw4f\nstart: {x: 1.0, y: 1.0, theta_deg: 0}\nsegments:\n  - {straight: 1.0}\n"
        "sensor: {noise_sigma: 0, blur_sigma: 0, exposure_jitter: 0" +
            sensor + "}\nodometry: {perfect: true" + odometry + "}\n" + extra,
        "test");
  }
};

}  // namespace

TEST(SimSensor, SimulatorRendersTheTrueHeadAndRecordsTheNominal) {
  const Corridor c;
  Simulator nominal(c.world, c.scenario(""), c.left, c.right, c.head, c.opt());
  Simulator yawed(c.world, c.scenario("calibration_error: {head_yaw_deg: 1.0, baseline_rel: 0.05}"),
                  c.left, c.right, c.head, c.opt());
  const SimFrame a = nominal.frame(1.0), b = yawed.frame(1.0);
  // The recorded calibration is the nominal one.
  EXPECT_DOUBLE_EQ(yawed.rightInfo().P(0, 3), nominal.rightInfo().P(0, 3));
  // The left image turned by 1 deg about the vertical: the view shifts by fx tan(1 deg) px.
  cv::Mat fa, fb;
  a.left.convertTo(fa, CV_32F);
  b.left.convertTo(fb, CV_32F);
  const cv::Point2d shift = cv::phaseCorrelate(fa, fb);
  const double fx = nominal.leftInfo().P(0, 0);
  EXPECT_NEAR(std::abs(shift.x), fx * std::tan(deg2rad(1.0)), 0.6) << shift;
  EXPECT_NEAR(shift.y, 0.0, 0.6);
}

TEST(SimSensor, SimulatorDropsImagesAndAppliesBumps) {
  const Corridor c;
  Simulator s(
      c.world,
      c.scenario("", ", drop_rate: 0.5", ", bumps: [{time: 0.5, forward: 0.02, yaw_deg: 3}]"),
      c.left, c.right, c.head, c.opt());
  int empty = 0, full = 0;
  for (int k = 0; k < 12; ++k) {
    const SimFrame f = s.frame(0.1 * k);
    for (const cv::Mat* m : {&f.left, &f.right}) (m->empty() ? empty : full) += 1;
    if (k == 4) {
      EXPECT_NEAR(f.state.odom.theta, 0.0, 1e-9);  // t = 0.4 s
    }
    if (k == 5) {
      EXPECT_NEAR(f.state.odom.theta, deg2rad(3), 1e-9);  // the bump at 0.5 s
    }
  }
  EXPECT_GT(empty, 3);
  EXPECT_GT(full, 3);
}
