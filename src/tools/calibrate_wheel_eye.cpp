// calibrate_wheel_eye: AX=XB (thesis A.3) for a camera on the B21's pan-tilt unit (or any
// robot, with ViSP's pose files), solved with vpHandEyeCalibration and refined on the
// reprojection error. Thin CLI over edgeloc::calib (src/core/calibration).
#include <sys/stat.h>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <stdexcept>

#include "edgeloc/core/calibration/cli.h"
#include "edgeloc/core/calibration/intrinsics.h"
#include "edgeloc/core/calibration/wheel_eye.h"
#include "edgeloc/core/geometry.h"
#include "edgeloc/ros/bag_reader.h"
#include "edgeloc/tools/cli.h"

using namespace edgeloc;
using namespace edgeloc::calib;

// The tool's code. Its entry point run() is called by the main() that CMakeLists.txt generates
// for it (edgeloc_tool_main), so that the tools can be compiled together.
namespace edgeloc_tool_calibrate_wheel_eye {

namespace {

const char* kHelp =
    "Usage: calibrate_wheel_eye --intrinsics camera.xml|camera.yaml\n"
    "                           (--pan-tilt FILE | --images GLOB --poses GLOB) [options]\n"
    "  Camera -> pan-tilt (or effector) extrinsics X from AX=XB: A from board poses in the\n"
    "  images (fixed board), B from the pan-tilt angles through the head geometry or from\n"
    "  ViSP vpPoseVector files. The motion is checked first (pan alone is degenerate).\n"
    "Inputs:\n"
    "  --pan-tilt FILE     one line per image: '<image> <pan> <tilt>', angles [rad], '#' "
    "comments;\n"
    "                      image paths relative to FILE's directory\n"
    "  --head head.yaml    link dimensions for the pan-tilt chain (default: nominal B21)\n"
    "  --images GLOB --poses GLOB   ViSP's layout: images and one vpPoseVector YAML per image\n"
    "                      (base -> effector, t [m] then theta-u [rad]), paired in natural order\n"
    "  --intrinsics FILE   ViSP camera XML or camera_info YAML (distortion is undone)\n"
    "Options:\n"
    "  --pattern chessboard|circles, --size COLSxROWS (9x6), --square M (0.025)\n"
    "  --refine, --no-refine   after ViSP's AX=XB, refine X and the board pose jointly on the\n"
    "                      reprojection error (trusts B exactly). Default: on with --pan-tilt\n"
    "                      (encoder angles), off with --poses (a robot arm's pose errors)\n"
    "  --out DIR           output directory (default .): head.yaml (tilt_to_left_optical = X),\n"
    "                      wheel_eye_joint.urdf (joint snippet), eMc.yaml (vpPoseVector)\n"
    "  --json              print the result as JSON on stdout (progress on stderr)\n"
    "  --help\n"
    "Exit status: 0 ok, 1 calibration failed or degenerate motion, 2 bad arguments.\n";

}  // namespace

int run(int argc, char** argv) {
  // With --json, stdout carries only the one JSON object (ViSP and progress go to stderr).
  PatternOptions pattern;
  WheelEyeOptions opts;
  std::string intrinsics, pan_tilt, images, poses, head_file, out_dir;
  bool json = false;
  std::string pattern_name = "chessboard", size = "9x6";
  bool refine = false, no_refine = false;
  pattern.square = 0.025;
  out_dir = ".";
  edgeloc::cli::Parser p("calibrate_wheel_eye", kHelp);
  p.value("--intrinsics", &intrinsics)
      .value("--pan-tilt", &pan_tilt)
      .value("--head", &head_file)
      .value("--images", &images)
      .value("--poses", &poses)
      .value("--pattern", &pattern_name)
      .value("--size", &size)
      .number("--square", &pattern.square)
      .value("--out", &out_dir)
      .json(&json)
      .flag("--no-refine", &no_refine)
      .flag("--refine", &refine);
  try {
    if (!p.parse(argc, argv)) return 0;
    if (intrinsics.empty()) throw std::invalid_argument("--intrinsics is required");
    if (pan_tilt.empty() == (images.empty() || poses.empty()))
      throw std::invalid_argument("give either --pan-tilt FILE or both --images and --poses");
    pattern.type = parsePatternType(pattern_name);
    parseBoardSize(size, pattern.cols, pattern.rows);
    if (refine && no_refine)
      throw std::invalid_argument("--refine and --no-refine exclude each other");
    // Pan-tilt encoders through the head model give exact B: refine by default there.
    opts.refine_reprojection = refine || (!pan_tilt.empty() && !no_refine);
    pattern.validate();
    opts.validate();
  } catch (const std::exception& e) {
    return p.fail(e.what());
  }
  edgeloc::cli::JsonStdout jout(p.jsonRequested());
  p.setJsonStdout(&jout);
  try {
    const CameraInfo cam = loadIntrinsics(intrinsics);
    HeadGeometry head = head_file.empty() ? nominalB21Head() : loadHeadYaml(head_file);
    std::vector<std::string> files;
    std::vector<Eigen::Isometry3d> B;
    if (!pan_tilt.empty()) {
      for (const auto& rec : loadPanTiltFile(pan_tilt)) {
        files.push_back(rec.image);
        B.push_back(head.baseToTilt(rec.pan, rec.tilt));
      }
    } else {
      files = expandImages(images);
      const auto pf = expandGlob(poses);
      if (files.size() != pf.size())
        throw std::runtime_error(std::to_string(files.size()) + " images (" + images + ") but " +
                                 std::to_string(pf.size()) + " pose files (" + poses +
                                 "); they are paired one to one in natural order");
      for (const auto& p : pf) B.push_back(loadVispPoseYaml(p));
    }
    std::vector<WheelEyeStation> st;
    for (size_t i = 0; i < files.size(); ++i) {
      View v;
      std::string why;
      if (!detectPattern(files[i], pattern, v, &why)) {
        std::cerr << "[" << i + 1 << "/" << files.size() << "] " << baseName(files[i])
                  << ": skipped\nwarning: " << why << "\n";
        continue;
      }
      if (cam.width > 0 && (v.width != cam.width || v.height != cam.height))
        throw std::runtime_error(files[i] + ": image is " + std::to_string(v.width) + "x" +
                                 std::to_string(v.height) + " but " + intrinsics + " is for " +
                                 std::to_string(cam.width) + "x" + std::to_string(cam.height) +
                                 "; check --intrinsics");
      WheelEyeStation s;
      s.name = files[i];
      s.base_T_effector = B[i];
      s.cam_T_board = estimateBoardPose(v, cam);
      s.board_center = 0.5 * (v.object_points.front() + v.object_points.back());
      s.image_points = v.image_points;
      s.object_points = v.object_points;
      st.push_back(s);
      std::cerr << "[" << i + 1 << "/" << files.size() << "] " << baseName(files[i])
                << ": board at " << s.cam_T_board.translation().norm() << " m\n";
    }
    if (st.size() < files.size() && static_cast<int>(st.size()) < opts.min_stations)
      throw std::runtime_error("pattern found in only " + std::to_string(st.size()) + " of " +
                               std::to_string(files.size()) +
                               " images; check --pattern, --size and --square");
    const WheelEyeResult r = calibrateWheelEye(st, opts, &cam);
    head.tilt_to_left_optical = r.effector_T_cam;
    ::mkdir(out_dir.c_str(), 0755);
    saveHeadYaml(out_dir + "/head.yaml", head);
    {
      std::ofstream f(out_dir + "/wheel_eye_joint.urdf");
      if (!f) throw std::runtime_error(out_dir + "/wheel_eye_joint.urdf: cannot write");
      f << urdfJointSnippet(r.effector_T_cam);
    }
    const Eigen::Vector3d t = r.effector_T_cam.translation(),
                          tu = thetaU(r.effector_T_cam.linear());
    {
      std::ofstream f(out_dir + "/eMc.yaml");
      if (!f) throw std::runtime_error(out_dir + "/eMc.yaml: cannot write");
      f.precision(10);
      f << "rows: 6\ncols: 1\ndata:\n";
      for (double x : {t.x(), t.y(), t.z(), tu.x(), tu.y(), tu.z()}) f << "  - [" << x << "]\n";
    }
    const Eigen::Vector3d tv = r.effector_T_cam_visp.translation(),
                          tuv = thetaU(r.effector_T_cam_visp.linear());
    if (json) {
      std::vector<std::string> per;
      for (const auto& s : r.residuals) {
        Json j;
        j.add("station", s.name).add("rotation_deg", s.rot_deg).add("translation_mm", s.trans_mm);
        per.push_back(j.str());
      }
      Json j;
      j.add("translation_m", std::vector<double>{t.x(), t.y(), t.z()})
          .add("thetau_rad", std::vector<double>{tu.x(), tu.y(), tu.z()})
          .add("rpy_rad", std::vector<double>{rpyOf(r.effector_T_cam.linear()).x(),
                                              rpyOf(r.effector_T_cam.linear()).y(),
                                              rpyOf(r.effector_T_cam.linear()).z()})
          .add("visp_translation_m", std::vector<double>{tv.x(), tv.y(), tv.z()})
          .add("visp_thetau_rad", std::vector<double>{tuv.x(), tuv.y(), tuv.z()})
          .add("refined", r.refined)
          .add("reprojection_rms_px", r.reprojection_rms_px)
          .add("residual_rotation_deg", r.residual_rotation_deg)
          .add("residual_translation_mm", r.residual_translation_mm)
          .add("stations_used", r.stations_used)
          .add("board_flips", r.board_flips)
          .add("axis_spread_deg", r.motion.axis_spread_deg)
          .addRaw("per_station", jsonArray(per))
          .add("head_yaml", out_dir + "/head.yaml")
          .add("urdf", out_dir + "/wheel_eye_joint.urdf");
      jout.print(j.str());
    } else {
      std::printf("per station residual (board pose in the base frame vs the mean):\n");
      for (const auto& s : r.residuals)
        std::printf("  %-40s %7.3f deg %7.2f mm\n", baseName(s.name).c_str(), s.rot_deg,
                    s.trans_mm);
      std::printf("mean residual %.3f deg, %.2f mm over %d stations (axis spread %.1f deg)\n",
                  r.residual_rotation_deg, r.residual_translation_mm, r.stations_used,
                  r.motion.axis_spread_deg);
      std::printf("ViSP AX=XB: t = (%.5f, %.5f, %.5f) m, theta-u = (%.5f, %.5f, %.5f) rad\n",
                  tv.x(), tv.y(), tv.z(), tuv.x(), tuv.y(), tuv.z());
      if (r.refined)
        std::printf(
            "refined   : t = (%.5f, %.5f, %.5f) m, theta-u = (%.5f, %.5f, %.5f) rad, "
            "reprojection %.3f px\n",
            t.x(), t.y(), t.z(), tu.x(), tu.y(), tu.z(), r.reprojection_rms_px);
      std::printf("wrote %s/head.yaml, %s/wheel_eye_joint.urdf, %s/eMc.yaml\n", out_dir.c_str(),
                  out_dir.c_str(), out_dir.c_str());
    }
    return 0;
  } catch (const std::exception& e) {
    return p.error(edgeloc::cli::kExitFailed, e.what());
  }
}

}  // namespace edgeloc_tool_calibrate_wheel_eye
