// edge_stereo_pair (issue 15): the core of the tool (stereo_pair.h) and the tool itself, on
//  - a rendered corridor pair with known vertical edges (exact checks, no simulator),
//  - the real rectified pairs of a room with doors (../shared/data/real_stereo/rtabmap_room,
//    no depth ground truth: door frames found, door widths, consistency between the two pairs),
//  - the real raw chessboard pairs with their calibration (rectification: corner rows agree),
//  - bad input (missing files, sizes, uncalibrated or malformed YAML, encodings, swapped sides).
// Real data from EDGELOC_DATA_DIR (default ../shared/data); a missing directory fails the test.
#include "edgeloc/core/stereo_pair.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <sys/wait.h>
#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "edgeloc/core/geometry.h"
#include "edgeloc/core/synthetic_corridor.h"
#include "test_util.h"

using namespace edgeloc;
namespace fs = std::filesystem;

namespace {

using edgeloc::test::dataDir;

std::string roomDir() { return dataDir() + "/real_stereo/rtabmap_room"; }
std::string tool() { return std::string(EDGELOC_TOOL_DIR) + "/edge_stereo_pair"; }

struct ToolRun {
  int status = -1;  ///< exit status
  std::string out;  ///< stdout
  std::string err;  ///< stderr
};

// Runs the tool with `args` (already quoted where needed).
ToolRun runTool(const std::string& args) {
  static int n = 0;
  const fs::path errf = fs::temp_directory_path() /
                        ("esp_err_" + std::to_string(::getpid()) + "_" + std::to_string(n++));
  const std::string cmd = tool() + " " + args + " 2>" + errf.string();
  ToolRun r;
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  size_t k;
  while ((k = std::fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, k);
  const int st = ::pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  std::ifstream e(errf);
  r.err.assign(std::istreambuf_iterator<char>(e), std::istreambuf_iterator<char>());
  fs::remove(errf);
  return r;
}

std::string q(const std::string& s) { return "'" + s + "'"; }

// A fresh temporary directory for one test.
fs::path tempDir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("edge_stereo_pair_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

CameraInfo rectifiedInfo(const StereoModel& m, bool right) {
  CameraInfo c;
  c.camera_name = right ? "right" : "left";
  c.width = m.width;
  c.height = m.height;
  c.D.assign(5, 0.0);
  c.K << m.fx, 0, m.cx, 0, m.fy, m.cy, 0, 0, 1;
  c.P.leftCols<3>() = c.K;
  if (right) c.P(0, 3) = -m.fx * m.baseline;
  return c;
}

StereoModel corridorModel() {
  StereoModel m;
  m.fx = m.fy = 500;
  m.cx = 319.5;
  m.cy = 239.5;
  m.width = 640;
  m.height = 480;
  m.baseline = 0.2;
  return m;
}

// The rendered corridor pair of the synthetic tests: camera 1.2 m high, tilted 0.1 rad down,
// robot at (2, 0.1) heading -6 deg in a corridor 2.2 m wide.
struct CorridorPair {
  CorridorWorld world = CorridorWorld::random(15);
  StereoModel model = corridorModel();
  Eigen::Isometry3d world_base = makeIsometry(2.0, 0.1, 0, 0, 0, deg2rad(-6.0));
  double height = 1.2, tilt = 0.1;
  cv::Mat left, right;
  CorridorPair() {
    const Eigen::Isometry3d wl = world_base * levelCameraPose(height, tilt);
    Eigen::Isometry3d wr = wl;
    wr.translate(Eigen::Vector3d(model.baseline, 0, 0));
    left = renderCorridor(world, wl, model, 2.0, 1, 2);
    right = renderCorridor(world, wr, model, 2.0, 2, 2);
  }
  // Writes the pair and its calibration into `dir` (left.png, right.png, left.yaml, right.yaml).
  void write(const fs::path& dir) const {
    cv::imwrite((dir / "left.png").string(), left);
    cv::imwrite((dir / "right.png").string(), right);
    saveCameraInfoYaml((dir / "left.yaml").string(), rectifiedInfo(model, false));
    saveCameraInfoYaml((dir / "right.yaml").string(), rectifiedInfo(model, true));
  }
  // Distance [m] from a base_link floor point to the nearest true vertical edge.
  double truthDistance(double x, double y) const {
    const Eigen::Vector3d w = world_base * Eigen::Vector3d(x, y, 0);
    double best = 1e9;
    for (const auto& e : world.verticalEdges()) best = std::min(best, (e - w.head<2>()).norm());
    return best;
  }
};

YAML::Node parseJson(const std::string& s) { return YAML::Load(s); }

}  // namespace

TEST(StereoPair, OptionsValidateNamesField) {
  StereoPairOptions o;
  EXPECT_NO_THROW(o.validate());
  o.camera_tilt = 2.0;
  try {
    o.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("camera_tilt"), std::string::npos);
  }
  o = StereoPairOptions();
  o.edge_stereo.stereo.max_depth = 0.5;  // below min_depth
  EXPECT_THROW(o.validate(), std::invalid_argument);
  EXPECT_EQ(rectifyModeFromString("raw"), RectifyMode::kRaw);
  EXPECT_THROW(rectifyModeFromString("maybe"), std::invalid_argument);
}

TEST(StereoPair, LevelCameraPose) {
  const Eigen::Isometry3d T = levelCameraPose(1.5, 0.0);
  // Optical z (forward) is base x, optical x (right) is base -y, optical y (down) is base -z.
  EXPECT_TRUE((T.linear().col(2) - Eigen::Vector3d::UnitX()).norm() < 1e-12);
  EXPECT_TRUE((T.linear().col(0) + Eigen::Vector3d::UnitY()).norm() < 1e-12);
  EXPECT_TRUE((T.linear().col(1) + Eigen::Vector3d::UnitZ()).norm() < 1e-12);
  EXPECT_DOUBLE_EQ(T.translation().z(), 1.5);
  // Tilted down: the optical axis points below the horizon.
  EXPECT_LT(levelCameraPose(1.5, 0.2).linear().col(2).z(), -0.19);
  // Tilt and roll are the body angles cameraRollPitchFromUp() reads back.
  const Eigen::Isometry3d Tr = levelCameraPose(1.0, 0.15, -0.08);
  const Eigen::Vector2d rp =
      cameraRollPitchFromUp(Tr.linear().transpose() * Eigen::Vector3d::UnitZ());
  EXPECT_NEAR(rp.x(), -0.08, 1e-12);
  EXPECT_NEAR(rp.y(), 0.15, 1e-12);
}

TEST(StereoPair, NeedsRectification) {
  const StereoModel m = corridorModel();
  CameraInfo c = rectifiedInfo(m, true);
  EXPECT_FALSE(needsRectification(c));
  c.D[0] = -0.2;
  EXPECT_TRUE(needsRectification(c));
  c = rectifiedInfo(m, false);
  c.P(0, 2) += 3.0;  // a new camera matrix after rectification
  EXPECT_TRUE(needsRectification(c));
}

// The whole tool on a rendered pair: every edge it reports is a true panel boundary, at the
// range and bearing the geometry gives.
TEST(StereoPair, SyntheticPairExact) {
  const CorridorPair c;
  const fs::path dir = tempDir("synthetic");
  c.write(dir);
  const std::string args = "--left " + q((dir / "left.png").string()) + " --right " +
                           q((dir / "right.png").string()) + " --calib " + q(dir.string()) +
                           " --camera-height 1.2 --tilt 0.1 --json --debug-image " +
                           q((dir / "debug.png").string());
  const ToolRun r = runTool(args);
  ASSERT_EQ(r.status, 0) << r.err;
  const YAML::Node j = parseJson(r.out);
  ASSERT_TRUE(j["ok"].as<bool>());
  EXPECT_FALSE(j["camera"]["rectified_here"].as<bool>());
  EXPECT_NEAR(j["camera"]["baseline_m"].as<double>(), 0.2, 1e-9);
  EXPECT_GT(j["ms"].as<double>(), 0.0);
  ASSERT_TRUE(j["heading"]["valid"].as<bool>()) << r.out;
  EXPECT_NEAR(rad2deg(j["heading"]["heading_rad"].as<double>()), -6.0, 0.3);
  EXPECT_NEAR(j["heading"]["camera_pitch_rad"].as<double>(), 0.1, deg2rad(0.3));
  ASSERT_TRUE(j["heading"]["vanishing_directions"]["along"].IsSequence());
  EXPECT_GT(j["groups"]["along"].as<int>(), 0);
  const YAML::Node edges = j["edges"];
  ASSERT_GE(edges.size(), 3u) << r.out;
  int good = 0;
  for (const auto& e : edges) {
    const double range = e["range_m"].as<double>(), bearing = e["bearing_rad"].as<double>();
    const double x = range * std::cos(bearing), y = range * std::sin(bearing);
    EXPECT_NEAR(x, e["x_m"].as<double>(), 1e-6);
    EXPECT_NEAR(y, e["y_m"].as<double>(), 1e-6);
    const double d = c.truthDistance(x, y);
    good += d < 0.03;
    // The column and disparity are those of the triangulated point.
    const double disp = e["disparity_px"].as<double>();
    EXPECT_NEAR(e["depth_m"].as<double>(), c.model.fx * c.model.baseline / disp, 0.02);
    EXPECT_LT(e["y_top_px"].as<double>(), e["y_bottom_px"].as<double>());
    EXPECT_GE(e["x_px"].as<double>(), 0.0);
    EXPECT_LT(e["x_px"].as<double>(), 640.0);
    EXPECT_GT(e["contrast"].as<double>(), 0.0);
  }
  EXPECT_EQ(good, static_cast<int>(edges.size())) << r.out;
  const cv::Mat dbg = cv::imread((dir / "debug.png").string(), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(dbg.type(), CV_8UC3);
  EXPECT_EQ(dbg.cols, 640);
  // The tilt taken from the image instead of given.
  const ToolRun a = runTool("--left " + q((dir / "left.png").string()) + " --right " +
                            q((dir / "right.png").string()) + " --calib " + q(dir.string()) +
                            " --camera-height 1.2 --tilt auto --json");
  ASSERT_EQ(a.status, 0) << a.err;
  const YAML::Node ja = parseJson(a.out);
  EXPECT_TRUE(ja["camera_pose"]["from_image"].as<bool>());
  EXPECT_NEAR(ja["camera_pose"]["tilt_rad"].as<double>(), 0.1, deg2rad(0.3));
  EXPECT_NEAR(ja["camera_pose"]["roll_rad"].as<double>(), 0.0, deg2rad(0.3));
  ASSERT_TRUE(ja["heading"]["valid"].as<bool>());
  EXPECT_NEAR(rad2deg(ja["heading"]["heading_rad"].as<double>()), -6.0, 0.3);
  const ToolRun h = runTool("--help");
  EXPECT_EQ(h.status, 0);
  EXPECT_NE(h.out.find("--calib-left"), std::string::npos);
  fs::remove_all(dir);
}

// Bad input: every refusal has exit status 1 (2 for bad arguments) and a message that says what
// is wrong.
TEST(StereoPair, RefusesBadInput) {
  const CorridorPair c;
  const fs::path dir = tempDir("bad");
  c.write(dir);
  const std::string L = q((dir / "left.png").string()), R = q((dir / "right.png").string());
  const std::string calib = " --calib " + q(dir.string());
  auto expectRefused = [&](const std::string& args, int status, const std::string& words) {
    const ToolRun r = runTool(args);
    EXPECT_EQ(r.status, status) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(words), std::string::npos) << args << "\n" << r.err;
  };
  // Arguments.
  expectRefused("--left " + L, 2, "--left and --right are required");
  expectRefused("--left " + L + " --right " + R, 2, "a calibration is required");
  expectRefused("--left " + L + " --right " + R + calib + " --max-depth 0.5", 2, "max_depth");
  expectRefused("--left " + L + " --right " + R + calib + " --rectify sometimes", 2, "rectify");
  expectRefused("--left " + L + " --right " + R + calib + " --bogus", 2, "unknown option");
  expectRefused("--left " + L + " --right " + R + calib + " --tilt auto --roll 0.1", 2,
                "drop --roll");
  expectRefused("--left " + L + " --right " + R + calib + " --tilt steep", 2, "--tilt");
  // Files.
  expectRefused("--left " + q((dir / "nope.png").string()) + " --right " + R + calib, 1,
                "left image " + (dir / "nope.png").string() + ": no such file");
  {
    std::ofstream f(dir / "text.png");
    f << "not an image";
  }
  expectRefused("--left " + L + " --right " + q((dir / "text.png").string()) + calib, 1,
                "cannot be read as an image");
  expectRefused("--left " + L + " --right " + R + " --calib " + q((dir / "none").string()), 1,
                "cannot open camera_info file");
  // Sizes.
  cv::imwrite((dir / "small.png").string(), c.right(cv::Rect(0, 0, 320, 240)).clone());
  expectRefused("--left " + L + " --right " + q((dir / "small.png").string()) + calib, 1,
                "right image is 320x240 but its camera_info says 640x480");
  // Encodings: a float image (a depth map) is refused; 16-bit grey and colour are converted.
  cv::Mat f32;
  c.right.convertTo(f32, CV_32F);
  cv::imwrite((dir / "float.tiff").string(), f32);
  expectRefused("--left " + L + " --right " + q((dir / "float.tiff").string()) + calib, 1,
                "pixel type 32FC1");
  cv::Mat bgr, w16;
  cv::cvtColor(c.right, bgr, cv::COLOR_GRAY2BGR);
  c.right.convertTo(w16, CV_16U, 257.0);
  cv::imwrite((dir / "bgr.png").string(), bgr);
  cv::imwrite((dir / "w16.png").string(), w16);
  EXPECT_EQ(runTool("--left " + L + " --right " + q((dir / "bgr.png").string()) + calib).status, 0);
  EXPECT_EQ(runTool("--left " + q((dir / "w16.png").string()) + " --right " + R + calib).status, 0);
  // Calibration: uncalibrated, malformed, not a rectified pair.
  {
    std::ofstream f(dir / "uncal.yaml");
    f << "image_width: 640\nimage_height: 480\ncamera_matrix: {rows: 3, cols: 3, data: [0, 0, 0, "
         "0, 0, 0, 0, 0, 0]}\ndistortion_model: plumb_bob\ndistortion_coefficients: {rows: 1, "
         "cols: 5, data: [0, 0, 0, 0, 0]}\n";
  }
  const std::string RY = " --calib-right " + q((dir / "right.yaml").string());
  const std::string LY = " --calib-left " + q((dir / "left.yaml").string());
  expectRefused(
      "--left " + L + " --right " + R + " --calib-left " + q((dir / "uncal.yaml").string()) + RY, 1,
      "uncalibrated");
  {
    std::ofstream f(dir / "broken.yaml");
    f << "image_width: 640\nimage_height: [480\ncamera_matrix: {rows: 3\n";
  }
  expectRefused(
      "--left " + L + " --right " + R + " --calib-left " + q((dir / "broken.yaml").string()) + RY,
      1, "not valid YAML");
  // The left calibration given for both sides: zero baseline, not a stereo pair.
  expectRefused(
      "--left " + L + " --right " + R + LY + " --calib-right " + q((dir / "left.yaml").string()), 1,
      "P[0][3] must be -fx * baseline");
  // A blank image (lens cap).
  cv::imwrite((dir / "black.png").string(), cv::Mat(480, 640, CV_8UC1, cv::Scalar(0)));
  expectRefused("--left " + q((dir / "black.png").string()) + " --right " + R + calib, 1,
                "left image is blank");
  // Swapped sides: refused, with what to check.
  expectRefused("--left " + R + " --right " + L + calib, 1, "look swapped");
  fs::remove_all(dir);
}

// Rectification of a raw pair: OpenCV's real chessboard pairs with the project's calibration of
// them (calib/opencv_sample). After rectification the corners of the board lie on the same rows
// in both images.
TEST(StereoPair, RectifiesRealRawPair) {
  const std::string d = dataDir() + "/calib/opencv_chessboard_stereo";
  ASSERT_TRUE(fs::exists(d + "/left01.jpg")) << d << " (set EDGELOC_DATA_DIR)";
  const std::string calib = std::string(EDGELOC_SOURCE_DIR) + "/calib/opencv_sample";
  const CameraInfo li = loadCameraInfoYaml(calib + "/left.yaml");
  const CameraInfo ri = loadCameraInfoYaml(calib + "/right.yaml");
  ASSERT_TRUE(needsRectification(li));
  double sum_raw = 0, sum_rect = 0;
  int n = 0;
  for (const char* k : {"01", "03", "06", "12"}) {
    std::string err;
    const cv::Mat L = loadMono8Image(d + "/left" + k + ".jpg", "left", &err);
    const cv::Mat R = loadMono8Image(d + "/right" + k + ".jpg", "right", &err);
    ASSERT_FALSE(L.empty() || R.empty()) << err;
    StereoPair p;
    ASSERT_EQ(prepareStereoPair(L, li, R, ri, RectifyMode::kAuto, &p), "");
    EXPECT_TRUE(p.rectified_here);
    EXPECT_NEAR(p.model.baseline, 0.0832, 0.001);
    std::vector<cv::Point2f> cl, cr, rl, rr;
    const cv::Size board(9, 6);
    if (!cv::findChessboardCorners(p.left, board, cl) ||
        !cv::findChessboardCorners(p.right, board, cr) ||
        !cv::findChessboardCorners(L, board, rl) || !cv::findChessboardCorners(R, board, rr))
      continue;
    const cv::TermCriteria tc(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 30, 0.01);
    for (auto* v : {&cl, &cr})
      cv::cornerSubPix(v == &cl ? p.left : p.right, *v, {5, 5}, {-1, -1}, tc);
    for (auto* v : {&rl, &rr}) cv::cornerSubPix(v == &rl ? L : R, *v, {5, 5}, {-1, -1}, tc);
    for (size_t i = 0; i < cl.size(); ++i) {
      sum_rect += std::abs(cl[i].y - cr[i].y);
      sum_raw += std::abs(rl[i].y - rr[i].y);
      ++n;
      // Disparity positive: the board is in front of both cameras.
      EXPECT_GT(cl[i].x - cr[i].x, 0.0f);
    }
  }
  ASSERT_GT(n, 100) << "the board was found in too few pairs";
  std::printf("mean row difference of the corners: raw %.3f px, rectified %.3f px (%d corners)\n",
              sum_raw / n, sum_rect / n, n);
  EXPECT_LT(sum_rect / n, 0.5);
  EXPECT_GT(sum_raw / n, 2.0 * (sum_rect / n));
}

// The real rectified pairs of a room with double doors (RTAB-Map test data, BSD-3-Clause; no
// depth ground truth). The door wall is 7 to 10 m from the camera, beyond the robot's 4 m, so
// the depth range is opened to 12 m. With a 0.12 m baseline a pixel of disparity is about
// 1 m of range there: the checks are what a wrong matcher or a wrong calibration would break.
namespace {

struct RoomEdge {
  double x, y, range, bearing, height, x_px;
};

std::vector<RoomEdge> roomEdges(const std::string& left, const std::string& right, std::string* err,
                                bool* ok) {
  const std::string d = roomDir();
  const ToolRun r = runTool("--left " + q(d + "/" + left) + " --right " + q(d + "/" + right) +
                            " --calib " + q(d) + " --max-depth 12 --json");
  *err = r.err;
  *ok = r.status == 0;
  std::vector<RoomEdge> out;
  if (!*ok) return out;
  for (const auto& e : parseJson(r.out)["edges"])
    out.push_back({e["x_m"].as<double>(), e["y_m"].as<double>(), e["range_m"].as<double>(),
                   e["bearing_rad"].as<double>(),
                   e["z_top_m"].as<double>() - e["z_bottom_m"].as<double>(),
                   e["x_px"].as<double>()});
  return out;
}

}  // namespace

TEST(StereoPair, RealRoomPairs) {
  ASSERT_TRUE(fs::exists(roomDir() + "/left_50.jpg")) << roomDir() << " (set EDGELOC_DATA_DIR)";
  std::array<double, 2> door_span{{0, 0}};
  int k = 0;
  for (const char* n : {"50", "60"}) {
    std::string err;
    bool ok = false;
    const std::vector<RoomEdge> edges =
        roomEdges(std::string("left_") + n + ".jpg", std::string("right_") + n + ".jpg", &err, &ok);
    ASSERT_TRUE(ok) << err;
    ASSERT_GE(edges.size(), 8u) << "pair " << n;
    // Everything matched is in the room: in front of the camera, between the door wall (7 to
    // 10 m) and the cart in front of it (about 6 m), no edge beyond the door wall.
    int in_room = 0;
    for (const auto& e : edges) {
      EXPECT_GT(e.x, 0.0);
      in_room += e.range > 5.0 && e.range < 10.5;
    }
    EXPECT_GE(in_room, static_cast<int>(edges.size()) - 1) << "pair " << n;
    // The door frames: the tallest vertical edges (the frame left of the double door and the
    // wall corner right of the glazed door run from the floor to the transom, more than 2 m).
    std::vector<RoomEdge> tall;
    for (const auto& e : edges)
      if (e.height > 2.0) tall.push_back(e);
    ASSERT_GE(tall.size(), 2u) << "pair " << n << ": door frames not found";
    std::sort(tall.begin(), tall.end(),
              [](const RoomEdge& a, const RoomEdge& b) { return a.height > b.height; });
    const double span = std::hypot(tall[0].x - tall[1].x, tall[0].y - tall[1].y);
    std::printf("pair %s: %zu edges, door frames at %.2f m and %.2f m, %.2f m apart\n", n,
                edges.size(), tall[0].range, tall[1].range, span);
    // Between them: the two leaves of the double door and the glazed door, three doors of
    // 0.9 to 1.2 m.
    EXPECT_GT(span, 3 * 0.9 - 0.3) << "pair " << n;
    EXPECT_LT(span, 3 * 1.2 + 0.3) << "pair " << n;
    door_span[k++] = span;
    // Swapped images: refused.
    const std::string d = roomDir();
    const ToolRun s =
        runTool("--left " + q(d + "/right_" + n + ".jpg") + " --right " +
                q(d + "/left_" + n + ".jpg") + " --calib " + q(d) + " --max-depth 12");
    EXPECT_EQ(s.status, 1);
    EXPECT_NE(s.err.find("look swapped"), std::string::npos) << s.err;
    // The left image of one pair with the right one of the other: next to nothing matches.
    const std::vector<RoomEdge> mixed = roomEdges(
        std::string("left_") + n + ".jpg",
        std::string("right_") + (std::string(n) == "50" ? "60" : "50") + ".jpg", &err, &ok);
    EXPECT_LE(mixed.size(), 2u) << "pair " << n << " mixed";
  }
  // The camera moved between the two pairs; the distance between the two door frames did not.
  EXPECT_NEAR(door_span[0], door_span[1], 0.3);
}

// The heading on the real pairs, with the camera's tilt and roll taken from the image (nobody
// measured the hand-held camera's pose): the camera turns between the two pairs; the turn the
// vanishing point gives must match the change of bearing of the farthest door frame (the wall
// corner right of the glazed door, 9 to 10 m away, where the camera's few decimetres of travel
// move the bearing by well under a degree).
TEST(StereoPair, RealRoomHeadingFollowsTheDoorFrame) {
  ASSERT_TRUE(fs::exists(roomDir() + "/left_50.jpg")) << roomDir() << " (set EDGELOC_DATA_DIR)";
  std::array<double, 2> heading{{0, 0}}, bearing{{0, 0}}, range{{0, 0}};
  int k = 0;
  for (const char* n : {"50", "60"}) {
    const std::string d = roomDir();
    const ToolRun r = runTool("--left " + q(d + "/left_" + n + ".jpg") + " --right " +
                              q(d + "/right_" + n + ".jpg") + " --calib " + q(d) +
                              " --max-depth 12 --tilt auto --json");
    ASSERT_EQ(r.status, 0) << r.err;
    const YAML::Node j = parseJson(r.out);
    ASSERT_TRUE(j["camera_pose"]["from_image"].as<bool>());
    EXPECT_LT(std::abs(j["camera_pose"]["tilt_rad"].as<double>()), deg2rad(10.0));
    EXPECT_LT(std::abs(j["camera_pose"]["roll_rad"].as<double>()), deg2rad(3.0));
    ASSERT_TRUE(j["heading"]["valid"].as<bool>()) << "pair " << n << ": " << r.out;
    heading[k] = j["heading"]["heading_rad"].as<double>();
    // The tallest edge: the wall corner.
    double best = 0;
    for (const auto& e : j["edges"]) {
      const double h = e["z_top_m"].as<double>() - e["z_bottom_m"].as<double>();
      if (h > best) {
        best = h;
        bearing[k] = e["bearing_rad"].as<double>();
        range[k] = e["range_m"].as<double>();
      }
    }
    EXPECT_GT(best, 3.0) << "pair " << n;
    ++k;
  }
  std::printf("heading %.2f -> %.2f deg, wall corner bearing %.2f -> %.2f deg at %.2f / %.2f m\n",
              rad2deg(heading[0]), rad2deg(heading[1]), rad2deg(bearing[0]), rad2deg(bearing[1]),
              range[0], range[1]);
  EXPECT_GT(std::abs(rad2deg(heading[1] - heading[0])), 3.0);  // the camera did turn
  EXPECT_NEAR(rad2deg(heading[1] - heading[0]), -rad2deg(bearing[1] - bearing[0]), 1.5);
  EXPECT_NEAR(range[0], range[1], 0.5);
}
