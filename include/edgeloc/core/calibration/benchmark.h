// The calibration benchmark on the real public data (see ../shared/data/README.md) and on a
// simulated B21 pan-tilt calibration. Shared by the calib_benchmark tool and the gtests so that
// both report the same figures. ROS-free.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "edgeloc/core/calibration/intrinsics.h"
#include "edgeloc/core/calibration/stereo.h"
#include "edgeloc/core/calibration/wheel_eye.h"

namespace edgeloc {
namespace calib {

using Progress = std::function<void(const std::string&)>;

/// Intrinsics on `glob` (e.g. DIR/calib/opencv_chessboard_stereo/left*.jpg). Throws
/// std::runtime_error when an image lacks the pattern.
IntrinsicsResult benchIntrinsics(const std::string& glob, const PatternOptions& pattern,
                                 const IntrinsicsOptions& opts, const Progress& progress = {});

StereoResult benchStereo(const std::string& left_glob, const std::string& right_glob,
                         const PatternOptions& pattern, const StereoOptions& opts,
                         const Progress& progress = {});

/// Eye-in-hand on ViSP's layout: images `image_glob`, vpPoseVector files `pose_glob` (paired in
/// natural order), intrinsics file (ViSP XML or camera_info YAML).
std::vector<WheelEyeStation> loadVispEyeInHand(const std::string& image_glob,
                                               const std::string& pose_glob,
                                               const std::string& intrinsics,
                                               const PatternOptions& pattern,
                                               const Progress& progress = {});

/// Error of an estimated X against a reference: rotation [deg] and translation [mm].
struct PoseError {
  double rot_deg = 0, trans_mm = 0;
};
PoseError poseError(const Eigen::Isometry3d& estimate, const Eigen::Isometry3d& reference);

/// The simulated B21 case: truth X = nominal tilt_to_left_optical perturbed by (dx, dy, dz) [m]
/// and (droll, dpitch, dyaw) [rad]; stations on a pan x tilt grid; returns the error of X.
struct SimulatedWheelEye {
  Eigen::Isometry3d truth, estimate;
  PoseError error;       ///< final estimate (reprojection refinement)
  PoseError error_visp;  ///< ViSP's AX=XB solution alone
  WheelEyeResult result;
};
SimulatedWheelEye simulateB21WheelEye(const std::vector<double>& pans,
                                      const std::vector<double>& tilts, double pixel_noise,
                                      unsigned seed);

}  // namespace calib
}  // namespace edgeloc
