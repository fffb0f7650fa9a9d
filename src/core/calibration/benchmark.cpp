#include "edgeloc/core/calibration/benchmark.h"

#include <sstream>
#include <stdexcept>

#include "edgeloc/core/geometry.h"

namespace edgeloc {
namespace calib {

namespace {

std::vector<View> detectAllOrThrow(const std::string& glob, const PatternOptions& pattern,
                                   const Progress& progress) {
  std::vector<std::string> failures;
  const auto files = expandImages(glob);
  auto views = detectViews(files, pattern, &failures, progress);
  if (!failures.empty()) throw std::runtime_error(failures.front());
  return views;
}

}  // namespace

IntrinsicsResult benchIntrinsics(const std::string& glob, const PatternOptions& pattern,
                                 const IntrinsicsOptions& opts, const Progress& progress) {
  return calibrateIntrinsics(detectAllOrThrow(glob, pattern, progress), opts);
}

StereoResult benchStereo(const std::string& left_glob, const std::string& right_glob,
                         const PatternOptions& pattern, const StereoOptions& opts,
                         const Progress& progress) {
  const auto l = detectAllOrThrow(left_glob, pattern, progress);
  const auto r = detectAllOrThrow(right_glob, pattern, progress);
  return calibrateStereo(l, r, opts);
}

std::vector<WheelEyeStation> loadVispEyeInHand(const std::string& image_glob,
                                               const std::string& pose_glob,
                                               const std::string& intrinsics,
                                               const PatternOptions& pattern,
                                               const Progress& progress) {
  const auto images = expandImages(image_glob);
  const auto poses = expandGlob(pose_glob);
  if (images.size() != poses.size()) {
    std::ostringstream o;
    o << image_glob << ": " << images.size() << " images but " << pose_glob << ": " << poses.size()
      << " pose files; they are paired one to one in natural order";
    throw std::runtime_error(o.str());
  }
  const CameraInfo cam = loadIntrinsics(intrinsics);
  std::vector<WheelEyeStation> st;
  for (size_t i = 0; i < images.size(); ++i) {
    View v;
    std::string why;
    if (!detectPattern(images[i], pattern, v, &why)) throw std::runtime_error(why);
    if (cam.width > 0 && (v.width != cam.width || v.height != cam.height)) {
      std::ostringstream o;
      o << images[i] << ": image is " << v.width << "x" << v.height << " but " << intrinsics
        << " is for " << cam.width << "x" << cam.height << "; check --intrinsics";
      throw std::runtime_error(o.str());
    }
    WheelEyeStation s;
    s.name = images[i];
    s.base_T_effector = loadVispPoseYaml(poses[i]);
    s.cam_T_board = estimateBoardPose(v, cam);
    s.board_center = 0.5 * (v.object_points.front() + v.object_points.back());
    s.image_points = v.image_points;
    s.object_points = v.object_points;
    st.push_back(s);
    if (progress)
      progress("[" + std::to_string(i + 1) + "/" + std::to_string(images.size()) + "] " +
               baseName(images[i]) + " + " + baseName(poses[i]) + ": board pose ok");
  }
  return st;
}

PoseError poseError(const Eigen::Isometry3d& e, const Eigen::Isometry3d& ref) {
  PoseError p;
  p.rot_deg = rad2deg(Eigen::AngleAxisd(e.linear().transpose() * ref.linear()).angle());
  p.trans_mm = 1e3 * (e.translation() - ref.translation()).norm();
  return p;
}

SimulatedWheelEye simulateB21WheelEye(const std::vector<double>& pans,
                                      const std::vector<double>& tilts, double pixel_noise,
                                      unsigned seed) {
  SimulatedWheelEye s;
  SyntheticWheelEyeOptions o;
  o.head = nominalB21Head();
  // A camera mounted slightly off its nominal place: the calibration must find it.
  o.head.tilt_to_left_optical =
      o.head.tilt_to_left_optical *
      makeIsometry(0.012, -0.008, 0.015, deg2rad(1.5), deg2rad(-2.0), deg2rad(0.8));
  for (double p : pans)
    for (double t : tilts) o.pan_tilt.emplace_back(p, t);
  o.pixel_noise = pixel_noise;
  o.seed = seed;
  s.truth = o.head.tilt_to_left_optical;
  CameraInfo cam;
  cam.width = 640;
  cam.height = 480;
  cam.K << 525, 0, 319.5, 0, 525, 239.5, 0, 0, 1;
  cam.D.assign(5, 0.0);
  cam.P.leftCols<3>() = cam.K;
  o.camera = cam;
  const auto st = generateSyntheticWheelEye(o);
  WheelEyeOptions wo;
  wo.refine_reprojection = true;  // B is exact here (simulated encoders)
  s.result = calibrateWheelEye(st, wo, &cam);
  s.estimate = s.result.effector_T_cam;
  s.error = poseError(s.estimate, s.truth);
  s.error_visp = poseError(s.result.effector_T_cam_visp, s.truth);
  return s;
}

}  // namespace calib
}  // namespace edgeloc
