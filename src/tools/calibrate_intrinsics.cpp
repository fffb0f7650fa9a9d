// calibrate_intrinsics: intrinsic calibration of one camera from images of a chessboard or a
// symmetric circle grid (ViSP vpCalibration, then a full plumb_bob refinement). Thin CLI over
// edgeloc::calib (src/core/calibration).
#include <sys/stat.h>

#include <cstdio>
#include <iostream>
#include <stdexcept>

#include "edgeloc/core/calibration/cli.h"
#include "edgeloc/core/calibration/intrinsics.h"
#include "edgeloc/ros/bag_reader.h"
#include "edgeloc/tools/cli.h"

using namespace edgeloc;
using namespace edgeloc::calib;

// The tool's code. Its entry point run() is called by the main() that CMakeLists.txt generates
// for it (edgeloc_tool_main), so that the tools can be compiled together.
namespace edgeloc_tool_calibrate_intrinsics {

namespace {

const char* kHelp =
    "Usage: calibrate_intrinsics --images GLOB|DIR [options]\n"
    "  Intrinsic calibration: OpenCV pattern detection (sub-pixel), ViSP vpCalibration (virtual\n"
    "  visual servoing without then with ViSP's radial model), then a Levenberg-Marquardt\n"
    "  refinement of the full plumb_bob model (k1 k2 p1 p2 k3) from ViSP's result.\n"
    "Options:\n"
    "  --images GLOB|DIR     images (quote the glob), or a directory of images\n"
    "  --pattern chessboard|circles   (default chessboard; circles = symmetric grid)\n"
    "  --size COLSxROWS      inner corners or circles (default 9x6)\n"
    "  --square M            square size or circle spacing [m] (default 0.025)\n"
    "  --model plumb_bob|visp|none   model written to camera_info (default plumb_bob)\n"
    "  --out DIR             output directory (default .): camera.yaml (camera_info, as\n"
    "                        camera_calibration_parsers), camera.xml (ViSP, both ViSP models)\n"
    "  --camera-name NAME    camera_name in the files (default camera)\n"
    "  --no-reject           keep outlier images\n"
    "  --json                print the result as JSON on stdout (progress stays on stderr)\n"
    "  --help\n"
    "Exit status: 0 ok, 1 calibration failed, 2 bad arguments.\n";

}  // namespace

int run(int argc, char** argv) {
  // With --json, stdout carries only the one JSON object (ViSP and progress go to stderr).
  PatternOptions pattern;
  IntrinsicsOptions opts;
  std::string images, out_dir, name;
  bool json = false;
  std::string pattern_name = "chessboard", size = "9x6", model = "plumb_bob";
  pattern.square = 0.025;
  opts.reject_outliers = true;
  out_dir = ".";
  name = "camera";
  edgeloc::cli::Parser p("calibrate_intrinsics", kHelp);
  p.value("--images", &images)
      .value("--pattern", &pattern_name)
      .value("--size", &size)
      .number("--square", &pattern.square)
      .value("--model", &model)
      .value("--out", &out_dir)
      .value("--camera-name", &name)
      .json(&json)
      .flag("--no-reject", &opts.reject_outliers, false);
  try {
    if (!p.parse(argc, argv)) return 0;
    if (images.empty()) throw std::invalid_argument("--images is required");
    pattern.type = parsePatternType(pattern_name);
    parseBoardSize(size, pattern.cols, pattern.rows);
    opts.model = parseFinalModel(model);
    pattern.validate();
    opts.validate();
  } catch (const std::exception& e) {
    return p.fail(e.what());
  }
  edgeloc::cli::JsonStdout jout(p.jsonRequested());
  p.setJsonStdout(&jout);
  try {
    const auto files = expandImages(images);
    std::vector<std::string> failures;
    const auto views = detectViews(files, pattern, &failures,
                                   [](const std::string& s) { std::cerr << s << "\n"; });
    for (const auto& f : failures) std::cerr << "warning: " << f << "\n";
    if (static_cast<int>(views.size()) < opts.min_images)
      throw std::runtime_error("pattern found in " + std::to_string(views.size()) + " of " +
                               std::to_string(files.size()) + " images, need at least " +
                               std::to_string(opts.min_images) +
                               (failures.empty() ? "" : "; first failure: " + failures.front()));
    std::cerr << "calibrating with ViSP (" << views.size() << " images)...\n";
    IntrinsicsResult r = calibrateIntrinsics(views, opts);
    r.camera.camera_name = name;
    ::mkdir(out_dir.c_str(), 0755);
    saveCameraInfoYaml(out_dir + "/camera.yaml", r.camera);
    saveVispCameraXml(out_dir + "/camera.xml", r, name);
    for (const auto& w : r.warnings) std::cerr << "warning: " << w << "\n";
    for (const auto& s : r.rejected) std::cerr << "rejected outlier image: " << s << "\n";
    if (json) {
      std::vector<std::string> per;
      for (const auto& p : r.per_image) {
        Json j;
        j.add("image", p.name)
            .add("rms_px", p.rms_px)
            .add("rms_visp_px", p.rms_visp_px)
            .add("tilt_deg", p.tilt_deg)
            .add("rejected", p.rejected);
        per.push_back(j.str());
      }
      Json j;
      j.add("rms_px", r.rms_px)
          .add("rms_all_px", r.rms_all_px)
          .add("rms_visp_px", r.rms_visp_px)
          .add("rms_visp_nodist_px", r.rms_visp_nodist_px)
          .add("fx", r.camera.K(0, 0))
          .add("fy", r.camera.K(1, 1))
          .add("cx", r.camera.K(0, 2))
          .add("cy", r.camera.K(1, 2))
          .add("D", r.camera.D)
          .add("visp_px", r.visp.px)
          .add("visp_py", r.visp.py)
          .add("visp_u0", r.visp.u0)
          .add("visp_v0", r.visp.v0)
          .add("visp_kud", r.visp.kud)
          .add("visp_kdu", r.visp.kdu)
          .add("images_used", r.images_used)
          .add("images_total", static_cast<int>(files.size()))
          .add("rejected", r.rejected)
          .add("not_detected", failures)
          .add("coverage", r.coverage)
          .add("max_tilt_deg", r.max_tilt_deg)
          .add("warnings", r.warnings)
          .addRaw("per_image", jsonArray(per))
          .add("camera_info", out_dir + "/camera.yaml")
          .add("visp_xml", out_dir + "/camera.xml");
      jout.print(j.str());
    } else {
      std::printf("per image RMS [px] (final model / ViSP with distortion):\n");
      for (const auto& p : r.per_image)
        std::printf("  %-40s %.4f / %.4f  tilt %5.1f deg%s\n", baseName(p.name).c_str(), p.rms_px,
                    p.rms_visp_px, p.tilt_deg, p.rejected ? "  REJECTED" : "");
      std::printf(
          "ViSP without distortion: %.4f px; with distortion (kud %.5f, kdu %.5f): %.4f px\n",
          r.rms_visp_nodist_px, r.visp.kud, r.visp.kdu, r.rms_visp_px);
      std::printf("final model: RMS %.4f px over %d images (all images: %.4f px)\n", r.rms_px,
                  r.images_used, r.rms_all_px);
      std::printf("fx %.3f fy %.3f cx %.3f cy %.3f D [", r.camera.K(0, 0), r.camera.K(1, 1),
                  r.camera.K(0, 2), r.camera.K(1, 2));
      for (size_t i = 0; i < r.camera.D.size(); ++i)
        std::printf("%s%.6f", i ? ", " : "", r.camera.D[i]);
      std::printf("]\nwrote %s/camera.yaml and %s/camera.xml\n", out_dir.c_str(), out_dir.c_str());
    }
    return 0;
  } catch (const std::exception& e) {
    return p.error(edgeloc::cli::kExitFailed, e.what());
  }
}

}  // namespace edgeloc_tool_calibrate_intrinsics
