// calib_benchmark: runs the calibration suite on the real public data and on a simulated B21
// pan-tilt calibration, and prints the figures against the project's targets.
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <stdexcept>

#include "edgeloc/core/calibration/benchmark.h"
#include "edgeloc/core/calibration/cli.h"
#include "edgeloc/core/geometry.h"
#include "edgeloc/tools/cli.h"

using namespace edgeloc;
using namespace edgeloc::calib;

// The tool's code. Its entry point run() is called by the main() that CMakeLists.txt generates
// for it (edgeloc_tool_main), so that the tools can be compiled together.
namespace edgeloc_tool_calib_benchmark {

namespace {

const char* kHelp =
    "Usage: calib_benchmark --data DIR [--json] [--quiet]\n"
    "  Runs the calibration suite on DIR (the shared data directory holding calib/...):\n"
    "  OpenCV's 13 chessboard pairs (9x6, 25 mm): left intrinsics and stereo;\n"
    "  ViSP's circle grid (6x6, 34 mm); ViSP's Franka eye-in-hand data (9x6, 23.6 mm) against the\n"
    "  published eMc; a simulated B21 pan-tilt calibration (0.3 px noise) and its degenerate\n"
    "  pan-only variant, which must be refused.\n"
    "  Prints one line per figure with its target; exits 1 when a target is missed.\n"
    "  --json   print one JSON object instead of the table\n"
    "  --quiet  no progress lines (progress goes to stderr)\n";

struct Row {
  std::string name;
  double value;
  double target;  // value must be <= target
  std::string unit;
};

}  // namespace

int run(int argc, char** argv) {
  std::string data;
  bool json = false, quiet = false;
  edgeloc::cli::Parser p("calib_benchmark", kHelp);
  p.value("--data", &data).json(&json).flag("--quiet", &quiet);
  try {
    if (!p.parse(argc, argv)) return 0;
    if (data.empty()) throw std::invalid_argument("--data DIR is required");
  } catch (const std::exception& e) {
    return p.fail(e.what());
  }
  try {
    const std::string dir = data + "/calib/";
    Progress progress;
    if (!quiet) progress = [](const std::string& s) { std::cerr << s << "\n"; };
    std::vector<Row> rows;
    Json out;

    // 1. Left intrinsics on OpenCV's chessboard sample.
    PatternOptions cb;
    cb.cols = 9;
    cb.rows = 6;
    cb.square = 0.025;
    IntrinsicsOptions io;
    const auto left = benchIntrinsics(dir + "opencv_chessboard_stereo/left*.jpg", cb, io, progress);
    rows.push_back(
        {"opencv left intrinsics rms (plumb_bob, used images)", left.rms_px, 0.40, "px"});
    rows.push_back(
        {"opencv left intrinsics rms (plumb_bob, all 13 images)", left.rms_all_px, 0.40, "px"});
    Json jl;
    jl.add("rms_px", left.rms_px)
        .add("rms_all_px", left.rms_all_px)
        .add("rms_visp_px", left.rms_visp_px)
        .add("rms_visp_nodist_px", left.rms_visp_nodist_px)
        .add("fx", left.camera.K(0, 0))
        .add("fy", left.camera.K(1, 1))
        .add("cx", left.camera.K(0, 2))
        .add("cy", left.camera.K(1, 2))
        .add("D", left.camera.D)
        .add("images_used", left.images_used)
        .add("rejected", left.rejected);
    out.addRaw("opencv_left_intrinsics", jl.str());

    // 2. ViSP's circle grid.
    PatternOptions ci;
    ci.type = PatternType::Circles;
    ci.cols = 6;
    ci.rows = 6;
    ci.square = 0.034;
    const auto circ = benchIntrinsics(dir + "visp_circles/circles-*.jpg", ci, io, progress);
    rows.push_back({"visp circles intrinsics rms (plumb_bob)", circ.rms_px, 0.30, "px"});
    Json jc;
    jc.add("rms_px", circ.rms_px)
        .add("rms_all_px", circ.rms_all_px)
        .add("rms_visp_px", circ.rms_visp_px)
        .add("rms_visp_nodist_px", circ.rms_visp_nodist_px)
        .add("fx", circ.camera.K(0, 0))
        .add("fy", circ.camera.K(1, 1))
        .add("cx", circ.camera.K(0, 2))
        .add("cy", circ.camera.K(1, 2))
        .add("images_used", circ.images_used)
        .add("rejected", circ.rejected);
    out.addRaw("visp_circles_intrinsics", jc.str());

    // 3. Stereo on OpenCV's pairs.
    StereoOptions so;
    const auto st = benchStereo(dir + "opencv_chessboard_stereo/left*.jpg",
                                dir + "opencv_chessboard_stereo/right*.jpg", cb, so, progress);
    rows.push_back({"opencv stereo rms (joint)", st.rms_px, 0.45, "px"});
    rows.push_back({"opencv stereo mean epipolar error", st.epipolar_px, 0.40, "px"});
    Json js;
    js.add("rms_px", st.rms_px)
        .add("epipolar_px", st.epipolar_px)
        .add("baseline_m", st.baseline_m)
        .add("baseline_squares", st.baseline_m / cb.square)
        .add("rotation_deg", st.rotation_deg)
        .add("spread_rot_deg", st.spread_rot_deg)
        .add("spread_trans_mm", st.spread_trans_mm)
        .add("pairs_used", st.pairs_used)
        .add("warnings", st.warnings);
    out.addRaw("opencv_stereo", js.str());

    // 4. ViSP's Franka eye-in-hand data against the published eMc.
    PatternOptions fb;
    fb.cols = 9;
    fb.rows = 6;
    fb.square = 0.0236;
    const auto stations =
        loadVispEyeInHand(dir + "visp_eye_in_hand/franka_image-*.png",
                          dir + "visp_eye_in_hand/franka_pose_rPe_*.yaml",
                          dir + "visp_eye_in_hand/franka_camera.xml", fb, progress);
    const CameraInfo fcam = loadIntrinsics(dir + "visp_eye_in_hand/franka_camera.xml");
    const auto he = calibrateWheelEye(stations, WheelEyeOptions(), &fcam);
    WheelEyeOptions wr;
    wr.refine_reprojection = true;
    const auto her = calibrateWheelEye(stations, wr, &fcam);
    Eigen::Isometry3d ref = Eigen::Isometry3d::Identity();
    const Eigen::Vector3d tu(0.00178, 0.00917, 1.58178);
    ref.linear() = Eigen::AngleAxisd(tu.norm(), tu.normalized()).matrix();
    ref.translation() = Eigen::Vector3d(0.05772, -0.03392, -0.04228);
    // The published eMc is ViSP's AX=XB solution: compare ours (same solver) with it, and
    // report how far the reprojection refinement moves it.
    const PoseError fe = poseError(he.effector_T_cam_visp, ref);
    const PoseError fr = poseError(her.effector_T_cam, ref);
    rows.push_back({"franka eMc (ViSP AX=XB) rotation vs published", fe.rot_deg, 0.05, "deg"});
    rows.push_back({"franka eMc (ViSP AX=XB) translation vs published", fe.trans_mm, 0.5, "mm"});
    const Eigen::Vector3d t = he.effector_T_cam_visp.translation(),
                          r = thetaU(he.effector_T_cam_visp.linear());
    const Eigen::Vector3d tr = her.effector_T_cam.translation(),
                          rr = thetaU(her.effector_T_cam.linear());
    Json jf;
    jf.add("translation_m", std::vector<double>{t.x(), t.y(), t.z()})
        .add("thetau_rad", std::vector<double>{r.x(), r.y(), r.z()})
        .add("error_rotation_deg", fe.rot_deg)
        .add("error_translation_mm", fe.trans_mm)
        .add("refined_translation_m", std::vector<double>{tr.x(), tr.y(), tr.z()})
        .add("refined_thetau_rad", std::vector<double>{rr.x(), rr.y(), rr.z()})
        .add("refined_vs_published_rotation_deg", fr.rot_deg)
        .add("refined_vs_published_translation_mm", fr.trans_mm)
        .add("refined_reprojection_rms_px", her.reprojection_rms_px)
        .add("refined_residual_rotation_deg", her.residual_rotation_deg)
        .add("refined_residual_translation_mm", her.residual_translation_mm)
        .add("residual_rotation_deg", he.residual_rotation_deg)
        .add("residual_translation_mm", he.residual_translation_mm)
        .add("stations_used", he.stations_used);
    out.addRaw("franka_eye_in_hand", jf.str());

    // 5. Simulated B21 pan-tilt calibration, 0.3 px noise; and the degenerate pan-only case.
    const auto sim = simulateB21WheelEye({-0.25, -0.125, 0.0, 0.125, 0.25},
                                         {-0.3, -0.15, 0.0, 0.15, 0.3}, 0.3, 7);
    rows.push_back({"simulated B21 X rotation error", sim.error.rot_deg, 0.1, "deg"});
    rows.push_back({"simulated B21 X translation error", sim.error.trans_mm, 2.0, "mm"});
    bool refused = false;
    std::string refusal;
    try {
      simulateB21WheelEye({-0.4, -0.2, 0.0, 0.2, 0.4}, {0.0}, 0.3, 7);
    } catch (const std::runtime_error& e) {
      refused = true;
      refusal = e.what();
    }
    rows.push_back({"simulated B21 pan-only refused (0 = yes)", refused ? 0.0 : 1.0, 0.0, ""});
    Json jsim;
    jsim.add("error_rotation_deg", sim.error.rot_deg)
        .add("visp_only_error_rotation_deg", sim.error_visp.rot_deg)
        .add("visp_only_error_translation_mm", sim.error_visp.trans_mm)
        .add("reprojection_rms_px", sim.result.reprojection_rms_px)
        .add("error_translation_mm", sim.error.trans_mm)
        .add("residual_rotation_deg", sim.result.residual_rotation_deg)
        .add("residual_translation_mm", sim.result.residual_translation_mm)
        .add("stations_used", sim.result.stations_used)
        .add("pan_only_refused", refused)
        .add("pan_only_message", refusal);
    out.addRaw("simulated_b21", jsim.str());

    bool all_ok = true;
    std::string missed;  // "name value unit > target; ..."
    int n_missed = 0;
    for (const auto& row : rows) {
      if (row.value <= row.target) continue;
      all_ok = false;
      char buf[64];
      std::snprintf(buf, sizeof buf, " %.4g %s > %.2f", row.value, row.unit.c_str(), row.target);
      missed += (n_missed++ ? "; " : "") + row.name + buf;
    }
    out.add("all_targets_met", all_ok);
    // A missed target fails the run (exit 1): said on stderr, and as "error" in the JSON.
    const std::string failure = all_ok ? ""
                                       : std::to_string(n_missed) + " of " +
                                             std::to_string(rows.size()) +
                                             " targets missed: " + missed;
    if (!all_ok) out.add("error", "calib_benchmark: " + failure);
    if (json) {
      std::cout << out.str() << "\n";
    } else {
      for (const auto& row : rows)
        std::printf("%-58s %9.4f %-3s (target <= %.2f) %s\n", row.name.c_str(), row.value,
                    row.unit.c_str(), row.target, row.value <= row.target ? "PASS" : "FAIL");
      std::printf(
          "left: fx %.2f fy %.2f cx %.2f cy %.2f, %d images used, ViSP %.3f px (no "
          "distortion %.3f px)\n",
          left.camera.K(0, 0), left.camera.K(1, 1), left.camera.K(0, 2), left.camera.K(1, 2),
          left.images_used, left.rms_visp_px, left.rms_visp_nodist_px);
      for (const auto& s : left.rejected) std::printf("left: rejected %s\n", s.c_str());
      std::printf("circles: ViSP %.3f px (no distortion %.3f px), %d images used\n",
                  circ.rms_visp_px, circ.rms_visp_nodist_px, circ.images_used);
      std::printf(
          "stereo: baseline %.2f mm (%.3f squares), rotation %.3f deg, spread %.3f deg / "
          "%.2f mm over %d pairs\n",
          1e3 * st.baseline_m, st.baseline_m / cb.square, st.rotation_deg, st.spread_rot_deg,
          st.spread_trans_mm, st.pairs_used);
      std::printf(
          "franka: eMc t = (%.5f, %.5f, %.5f) m, thetau = (%.5f, %.5f, %.5f) rad; mean "
          "residual %.3f deg, %.2f mm over %d stations\n",
          t.x(), t.y(), t.z(), r.x(), r.y(), r.z(), he.residual_rotation_deg,
          he.residual_translation_mm, he.stations_used);
      std::printf(
          "franka refined (reprojection LM): t = (%.5f, %.5f, %.5f) m, %.3f deg / %.2f mm "
          "from published, reprojection %.3f px\n",
          tr.x(), tr.y(), tr.z(), fr.rot_deg, fr.trans_mm, her.reprojection_rms_px);
      std::printf(
          "simulated B21: %d stations, ViSP AX=XB alone %.3f deg / %.2f mm, refined "
          "%.3f deg / %.2f mm\n",
          sim.result.stations_used, sim.error_visp.rot_deg, sim.error_visp.trans_mm,
          sim.error.rot_deg, sim.error.trans_mm);
      std::printf("pan-only: %s\n", refusal.c_str());
    }
    if (!all_ok) std::cerr << "calib_benchmark: " << failure << "\n";
    return all_ok ? 0 : 1;
  } catch (const std::exception& e) {
    return p.error(edgeloc::cli::kExitFailed, e.what());
  }
}

}  // namespace edgeloc_tool_calib_benchmark
