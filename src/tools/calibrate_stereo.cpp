// calibrate_stereo: stereo calibration (thesis A.2) from image pairs of a chessboard or circle
// grid; writes left.yaml and right.yaml with R and P for rectification (image_proc). Thin CLI
// over edgeloc::calib (src/core/calibration).
#include <sys/stat.h>

#include <cstdio>
#include <iostream>
#include <stdexcept>

#include "edgeloc/core/calibration/cli.h"
#include "edgeloc/core/calibration/stereo.h"
#include "edgeloc/ros/bag_reader.h"
#include "edgeloc/tools/cli.h"

using namespace edgeloc;
using namespace edgeloc::calib;

// The tool's code. Its entry point run() is called by the main() that CMakeLists.txt generates
// for it (edgeloc_tool_main), so that the tools can be compiled together.
namespace edgeloc_tool_calibrate_stereo {

namespace {

const char* kHelp =
    "Usage: calibrate_stereo --left GLOB --right GLOB [options]\n"
    "  Calibrates each camera (ViSP + plumb_bob refinement), forms A = A2 A1^-1 per pair from the\n"
    "  board poses, averages the pairs robustly (rotation mean, outlier pairs rejected), refines\n"
    "  intrinsics and extrinsics jointly and rectifies (cv::stereoRectify).\n"
    "  Pairs are matched in natural sort order of the two globs.\n"
    "Options:\n"
    "  --left GLOB, --right GLOB   left and right images (quote the globs)\n"
    "  --pattern chessboard|circles  (default chessboard)\n"
    "  --size COLSxROWS    inner corners or circles (default 9x6)\n"
    "  --square M          square size or circle spacing [m] (default 0.025)\n"
    "  --alpha A           rectification: 0 = only valid pixels (default), 1 = all pixels\n"
    "  --no-joint          do not refine the intrinsics jointly (extrinsics only)\n"
    "  --out DIR           output directory (default .): left.yaml, right.yaml\n"
    "  --json              print the result as JSON on stdout (progress on stderr)\n"
    "  --help\n"
    "Exit status: 0 ok, 1 calibration failed, 2 bad arguments.\n";

}  // namespace

int run(int argc, char** argv) {
  // With --json, stdout carries only the one JSON object (ViSP and progress go to stderr).
  PatternOptions pattern;
  StereoOptions opts;
  std::string left_glob, right_glob, out_dir;
  bool json = false;
  std::string pattern_name = "chessboard", size = "9x6";
  pattern.square = 0.025;
  opts.rectify_alpha = 0.0;
  opts.joint_refine = true;
  out_dir = ".";
  edgeloc::cli::Parser p("calibrate_stereo", kHelp);
  p.value("--left", &left_glob)
      .value("--right", &right_glob)
      .value("--pattern", &pattern_name)
      .value("--size", &size)
      .number("--square", &pattern.square)
      .number("--alpha", &opts.rectify_alpha)
      .value("--out", &out_dir)
      .json(&json)
      .flag("--no-joint", &opts.joint_refine, false);
  try {
    if (!p.parse(argc, argv)) return 0;
    if (left_glob.empty() || right_glob.empty())
      throw std::invalid_argument("--left and --right are required");
    pattern.type = parsePatternType(pattern_name);
    parseBoardSize(size, pattern.cols, pattern.rows);
    pattern.validate();
    opts.validate();
  } catch (const std::exception& e) {
    return p.fail(e.what());
  }
  edgeloc::cli::JsonStdout jout(p.jsonRequested());
  p.setJsonStdout(&jout);
  try {
    const auto lf = expandImages(left_glob), rf = expandImages(right_glob);
    if (lf.size() != rf.size())
      throw std::runtime_error(std::to_string(lf.size()) + " left images (" + left_glob + ") but " +
                               std::to_string(rf.size()) + " right images (" + right_glob +
                               "); every left image needs its right image");
    std::vector<View> lv, rv;
    std::vector<std::string> warnings;  // every "warning:" printed, for --json as well
    auto warn = [&](const std::string& w) {
      std::cerr << "warning: " << w << "\n";
      warnings.push_back(w);
    };
    for (size_t i = 0; i < lf.size(); ++i) {
      View l, r;
      std::string wl, wr;
      const bool ol = detectPattern(lf[i], pattern, l, &wl);
      const bool orr = detectPattern(rf[i], pattern, r, &wr);
      std::cerr << "[" << i + 1 << "/" << lf.size() << "] " << baseName(lf[i]) << " + "
                << baseName(rf[i]) << ": " << (ol && orr ? "pattern found in both" : "pair skipped")
                << "\n";
      if (!ol) warn(wl);
      if (!orr) warn(wr);
      if (ol && orr) {
        if (l.width != r.width || l.height != r.height)
          throw std::runtime_error(rf[i] + ": image is " + std::to_string(r.width) + "x" +
                                   std::to_string(r.height) + " but " + lf[i] + " is " +
                                   std::to_string(l.width) + "x" + std::to_string(l.height));
        lv.push_back(l);
        rv.push_back(r);
      }
    }
    std::cerr << "calibrating " << lv.size() << " pairs...\n";
    const StereoResult r = calibrateStereo(lv, rv, opts);
    const auto problems = stereoSanityProblems(r, lv, rv);
    if (!problems.empty()) {
      std::string msg = "refusing to write " + out_dir + "/left.yaml and right.yaml:";
      for (const auto& p : problems) msg += "\n  " + p;
      throw std::runtime_error(msg);
    }
    ::mkdir(out_dir.c_str(), 0755);
    saveCameraInfoYaml(out_dir + "/left.yaml", r.left);
    saveCameraInfoYaml(out_dir + "/right.yaml", r.right);
    for (const auto& w : r.warnings) warn(w);
    for (const auto* ci : {&r.left_intrinsics, &r.right_intrinsics}) {
      const char* side = ci == &r.left_intrinsics ? "left camera: " : "right camera: ";
      for (const auto& w : ci->warnings) warn(side + w);
      for (const auto& s : ci->rejected) std::cerr << "rejected outlier image: " << s << "\n";
    }
    const Eigen::Vector3d t = r.right_T_left.translation();
    if (json) {
      std::vector<std::string> pairs;
      for (const auto& p : r.pairs) {
        Json j;
        j.add("left", p.left)
            .add("right", p.right)
            .add("rot_dev_deg", p.rot_dev_deg)
            .add("trans_dev_mm", p.trans_dev_mm)
            .add("epipolar_px", p.epipolar_px)
            .add("rejected", p.rejected);
        pairs.push_back(j.str());
      }
      Json j;
      j.add("rms_px", r.rms_px)
          .add("epipolar_px", r.epipolar_px)
          .add("baseline_m", r.baseline_m)
          .add("rotation_deg", r.rotation_deg)
          .add("translation_m", std::vector<double>{t.x(), t.y(), t.z()})
          .add("spread_rot_deg", r.spread_rot_deg)
          .add("spread_trans_mm", r.spread_trans_mm)
          .add("pairs_used", r.pairs_used)
          .add("left_rms_px", r.left_intrinsics.rms_px)
          .add("right_rms_px", r.right_intrinsics.rms_px)
          .add("warnings", warnings)
          .addRaw("pairs", jsonArray(pairs))
          .add("left_yaml", out_dir + "/left.yaml")
          .add("right_yaml", out_dir + "/right.yaml");
      jout.print(j.str());
    } else {
      std::printf("per pair: deviation from the robust mean, epipolar error\n");
      for (const auto& p : r.pairs)
        std::printf("  %-20s %-20s %6.3f deg %6.2f mm %6.3f px%s\n", baseName(p.left).c_str(),
                    baseName(p.right).c_str(), p.rot_dev_deg, p.trans_dev_mm, p.epipolar_px,
                    p.rejected ? "  REJECTED" : "");
      std::printf("single cameras: left %.4f px, right %.4f px\n", r.left_intrinsics.rms_px,
                  r.right_intrinsics.rms_px);
      std::printf("stereo RMS %.4f px, mean epipolar error %.4f px over %d pairs\n", r.rms_px,
                  r.epipolar_px, r.pairs_used);
      std::printf(
          "baseline %.2f mm, t = (%.4f, %.4f, %.4f) m, rotation %.3f deg; spread over "
          "pairs %.3f deg / %.2f mm\n",
          1e3 * r.baseline_m, t.x(), t.y(), t.z(), r.rotation_deg, r.spread_rot_deg,
          r.spread_trans_mm);
      std::printf("wrote %s/left.yaml and %s/right.yaml\n", out_dir.c_str(), out_dir.c_str());
    }
    return 0;
  } catch (const std::exception& e) {
    return p.error(edgeloc::cli::kExitFailed, e.what());
  }
}

}  // namespace edgeloc_tool_calibrate_stereo
