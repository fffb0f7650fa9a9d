// edge_stereo_pair: the EdgeStereo step (EdgeStereoProcessor, the nodelet's core) on one pair of
// image files with their camera_info YAML, without a bag or a ROS master. Thin shell over
// edgeloc/core/stereo_pair.h; the JSON keys are documented in docs/perception.md.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <vector>

#include "edgeloc/core/calibration/cli.h"
#include "edgeloc/core/cli_args.h"
#include "edgeloc/core/geometry.h"
#include "edgeloc/core/perception_output.h"
#include "edgeloc/core/stereo_pair.h"
#include "edgeloc/tools/cli.h"

using namespace edgeloc;

// The tool's code. Its entry point run() is called by the main() that CMakeLists.txt generates
// for it (edgeloc_tool_main), so that the tools can be compiled together.
namespace edgeloc_tool_edge_stereo_pair {

namespace {

const char* kHelp =
    "Usage: edge_stereo_pair --left L.png --right R.png (--calib DIR | --calib-left left.yaml\n"
    "                        --calib-right right.yaml) [options]\n"
    "  Runs the EdgeStereo step on one stereo pair: edges in the three Manhattan groups, the\n"
    "  heading from the vanishing point, stereo on the vertical edges, their ranges and bearings.\n"
    "  The images are rectified first when the camera_info YAML describes a raw camera\n"
    "  (distortion, R != I or P != K), as image_proc would.\n"
    "Options:\n"
    "  --left FILE, --right FILE      the pair (8-bit grey, 8-bit colour or 16-bit grey images)\n"
    "  --calib DIR                    DIR/left.yaml and DIR/right.yaml (camera_info YAML)\n"
    "  --calib-left F, --calib-right F  the two camera_info YAML files\n"
    "  --rectify auto|rectified|raw   auto (default): rectify when the calibration is raw;\n"
    "                                 rectified: the images are image_rect already (P is used);\n"
    "                                 raw: always rectify with K, D, R, P\n"
    "  --camera-height M              left optical centre above the floor (default 1.0) [m]\n"
    "  --tilt RAD, --roll RAD         camera pitch (> 0 looking down) and roll (default 0)\n"
    "                                 [rad]: the gravity prior of the heading, as tf gives it\n"
    "                                 on the robot; --tilt auto takes both from the left image\n"
    "                                 (its most vertical vanishing direction)\n"
    "  --min-depth M, --max-depth M   matched depth range (default 1.0, 4.0, as the nodelet) [m]\n"
    "  --detector canny|fld|lsd|edlines  line detector (default canny)\n"
    "  --json                         print one JSON object on stdout (keys: docs/perception.md)\n"
    "  --debug-image OUT.png          the nodelet's debug image: edge groups, matches, depths\n"
    "  --repeat N                     run the step N times, report the median time (default 1)\n"
    "  --help\n"
    "Exit status: 0 ok, 1 input refused (files, calibration, images), 2 bad arguments.\n";

}  // namespace

int run(int argc, char** argv) {
  std::string left_path, right_path, left_yaml, right_yaml, debug_path;
  std::string calib_dir, rectify = "auto", tilt, detector;
  bool json = false;
  int repeat = 1;
  StereoPairOptions opt;
  cli::Parser p("edge_stereo_pair", kHelp);
  p.value("--left", &left_path)
      .value("--right", &right_path)
      .value("--calib", &calib_dir)
      .value("--calib-left", &left_yaml)
      .value("--calib-right", &right_yaml)
      .value("--rectify", &rectify)
      .number("--camera-height", &opt.camera_height)
      .value("--tilt", &tilt)
      .number("--roll", &opt.camera_roll)
      .number("--min-depth", &opt.edge_stereo.stereo.min_depth)
      .number("--max-depth", &opt.edge_stereo.stereo.max_depth)
      .value("--detector", &detector)
      .value("--debug-image", &debug_path)
      .count("--repeat", &repeat, 1, 10000)
      .json(&json);
  try {
    if (!p.parse(argc, argv)) return 0;
    if (left_path.empty() || right_path.empty())
      throw std::invalid_argument("--left and --right are required");
    if (p.given("--calib") && (p.given("--calib-left") || p.given("--calib-right")))
      throw std::invalid_argument("give either --calib DIR or --calib-left and --calib-right");
    if (p.given("--calib")) {
      const std::filesystem::path dir = calib_dir;
      left_yaml = (dir / "left.yaml").string();
      right_yaml = (dir / "right.yaml").string();
    } else if (!p.given("--calib-left") || !p.given("--calib-right")) {
      throw std::invalid_argument(
          "a calibration is required: --calib DIR (left.yaml, right.yaml) or --calib-left and "
          "--calib-right");
    }
    opt.rectify = rectifyModeFromString(rectify);
    if (tilt == "auto")
      opt.gravity_from_image = true;
    else if (p.given("--tilt"))
      opt.camera_tilt = parseNumber("--tilt", tilt);
    if (opt.gravity_from_image && p.given("--roll"))
      throw std::invalid_argument("--tilt auto takes the roll from the image too: drop --roll");
    if (p.given("--detector")) opt.edge_stereo.edges.detector = lineDetectorFromString(detector);
    opt.validate();
  } catch (const std::exception& e) {
    return p.fail(e.what());
  }
  cv::setNumThreads(1);  // the step's cost on one core, as the benchmark measures it

  CameraInfo li, ri;
  try {
    li = loadCameraInfoYaml(left_yaml);
    ri = loadCameraInfoYaml(right_yaml);
  } catch (const std::exception& e) {
    return p.error(cli::kExitFailed, std::string("calibration refused: ") + e.what());
  }
  std::string err;
  const cv::Mat left = loadMono8Image(left_path, "left", &err);
  if (left.empty()) return p.error(cli::kExitFailed, err);
  const cv::Mat right = loadMono8Image(right_path, "right", &err);
  if (right.empty()) return p.error(cli::kExitFailed, err);

  StereoPair pair;
  err = prepareStereoPair(left, li, right, ri, opt.rectify, &pair);
  if (!err.empty()) return p.error(cli::kExitFailed, err);

  double gravity_ms = 0;
  if (opt.gravity_from_image) {
    const double t0 = static_cast<double>(cv::getTickCount());
    std::string why;
    if (!gravityFromImage(pair.left, pair.model, opt.edge_stereo.edges, &opt.camera_tilt,
                          &opt.camera_roll, &why))
      return p.error(cli::kExitFailed, "--tilt auto: " + why + "; give --tilt and --roll instead");
    gravity_ms = (static_cast<double>(cv::getTickCount()) - t0) * 1e3 / cv::getTickFrequency();
  }
  const Eigen::Isometry3d T = levelCameraPose(opt.camera_height, opt.camera_tilt, opt.camera_roll);
  const EdgeStereoProcessor processor(opt.edge_stereo);
  EdgeStereoResult res;
  std::vector<double> ms;
  for (int k = 0; k < repeat; ++k) {
    res = processor.process(pair.left, pair.right, pair.model, T);
    ms.push_back(res.times.total);
  }
  if (!res.ok()) return p.error(cli::kExitFailed, res.message);
  std::sort(ms.begin(), ms.end());
  res.times.total = ms[ms.size() / 2];

  if (!debug_path.empty()) {
    bool written = false;
    try {
      written = cv::imwrite(debug_path, drawEdgeStereoDebug(pair.left, res));
    } catch (const cv::Exception&) {
      written = false;
    }
    if (!written)
      return p.error(cli::kExitFailed, "cannot write the debug image " + debug_path +
                                           " (check the directory and the extension, e.g. .png)");
  }
  // Left and right exchanged: few matches as given, many with the sides exchanged.
  const int swapped = swappedMatchCount(res, pair.model, opt.edge_stereo.stereo);
  if (swapped >= 3 && swapped >= 3 * std::max(1, static_cast<int>(res.matches.size())))
    return p.error(cli::kExitFailed,
                   "the left and right images look swapped: " + std::to_string(swapped) +
                       " vertical edges match with the two exchanged, " +
                       std::to_string(res.matches.size()) +
                       " as given (the right camera sits on the left's +x side; check "
                       "--left/--right and --calib-left/--calib-right)");
  if (res.matches.empty() && res.left_vertical.size() >= 5)
    std::cerr << "edge_stereo_pair: " << res.left_vertical.size() << " left and "
              << res.right_vertical.size()
              << " right vertical edges but no match: check that --left and --right are not "
                 "swapped (the right camera sits on the left's +x side), that the pair is "
                 "rectified (--rectify), and the depth range (--min-depth, --max-depth)\n";

  if (json) {
    std::string j = edgeStereoPairJson(res, pair, T);
    // The camera pose used in place of tf.
    calib::Json pose;
    pose.add("height_m", opt.camera_height)
        .add("tilt_rad", opt.camera_tilt)
        .add("roll_rad", opt.camera_roll)
        .add("from_image", opt.gravity_from_image)
        .add("ms", gravity_ms);
    j.insert(j.size() - 1, ", \"camera_pose\": " + pose.str());
    std::cout << j << std::endl;
    return 0;
  }
  if (opt.gravity_from_image)
    std::printf("camera tilt %.2f deg, roll %.2f deg from the left image (%.1f ms)\n",
                rad2deg(opt.camera_tilt), rad2deg(opt.camera_roll), gravity_ms);
  std::printf(
      "%d + %d segments; groups: %zu vertical, %zu along, %zu across; %zu / %zu vertical "
      "edges left / right%s\n",
      res.left_segments, res.right_segments, res.left_groups.vertical.size(),
      res.left_groups.along.size(), res.left_groups.across.size(), res.left_vertical.size(),
      res.right_vertical.size(), pair.rectified_here ? " (rectified here)" : "");
  if (res.heading.valid)
    std::printf("heading %.2f deg (+- %.2f), camera roll %.2f deg, pitch %.2f deg, %d lines\n",
                rad2deg(res.heading.heading), rad2deg(std::sqrt(res.heading.variance)),
                rad2deg(res.heading.camera_roll), rad2deg(res.heading.camera_pitch),
                res.heading.supporting_lines);
  else
    std::printf("no heading: %s\n", res.heading.reason.c_str());
  std::printf("%zu vertical edges matched\n", res.matches.size());
  std::printf("   x_px   rows         disp_px  range_m  bearing_deg  contrast  height_m\n");
  for (const PairEdge& e : pairEdges(res, T))
    std::printf("%7.1f  %5.1f-%5.1f  %7.2f  %7.3f  %11.2f  %8.1f  %8.2f\n", e.x_px, e.y_top_px,
                e.y_bottom_px, e.disparity_px, e.range_m, rad2deg(e.bearing_rad), e.contrast,
                e.z_top_m - e.z_bottom_m);
  std::printf("step %.2f ms (CPU, one core; rectification %.2f ms)\n", res.times.total,
              pair.rectify_ms);
  return 0;
}

}  // namespace edgeloc_tool_edge_stereo_pair
