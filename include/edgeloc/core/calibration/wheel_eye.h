// Wheel-eye (hand-eye) calibration AX = XB (thesis A.3) for cameras on the B21's pan-tilt unit,
// solved with ViSP's vpHandEyeCalibration:
//   B: base_link -> ptu_tilt_link from the pan/tilt angles and link dimensions (HeadGeometry),
//      or any robot's base -> effector pose (ViSP's vpPoseVector files);
//   A: camera -> board from images of a fixed board (vpPose on the detected pattern);
//   X: ptu_tilt_link -> left camera optical frame (HeadGeometry::tilt_to_left_optical).
// The motion is checked first: turning about one axis only (pan alone) is degenerate. ROS-free.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "edgeloc/core/calibration/pattern.h"
#include "edgeloc/core/camera.h"
#include "edgeloc/core/head.h"

namespace edgeloc {
namespace calib {

struct WheelEyeStation {
  std::string name;
  Eigen::Isometry3d base_T_effector = Eigen::Isometry3d::Identity();  ///< B side (rMe)
  Eigen::Isometry3d cam_T_board = Eigen::Isometry3d::Identity();      ///< A side (cMo)
  /// Centre of the board points [m] in the board frame. A rectangular grid detected in reverse
  /// order gives cam_T_board turned 180 deg about the board normal through this point;
  /// calibrateWheelEye undoes such flips (the rotation angle of A_ij must equal that of B_ij).
  Eigen::Vector3d board_center = Eigen::Vector3d::Zero();
  /// Optional: the detected board points, for the joint reprojection refinement.
  std::vector<Eigen::Vector2d> image_points;   ///< [px]
  std::vector<Eigen::Vector3d> object_points;  ///< [m], board frame
};

struct WheelEyeOptions {
  int min_stations = 3;
  double min_motion_deg = 2.0;        ///< [deg] relative rotations below this carry no axis
  double min_axis_spread_deg = 10.0;  ///< [deg] largest angle between two motion axes
  /// After ViSP's AX=XB solution, refine X and the board pose in the base frame jointly by
  /// Levenberg-Marquardt on the reprojection error of all stations (needs a camera and the
  /// stations' image points; the statistically efficient estimate under pixel noise when B is
  /// exact, e.g. pan-tilt encoders through a kinematic model). Off by default: it trusts B
  /// fully, and on a real arm with pose errors it can move X away (see docs/calibration.md).
  bool refine_reprojection = false;
  void validate() const;
};

struct MotionCheck {
  bool ok = false;
  std::string message;         ///< why not, and which motions to add
  double axis_spread_deg = 0;  ///< [deg]
  int motions_with_axis = 0;
};

/// Checks the stations before solving (count, rotation-axis spread of the relative motions).
MotionCheck checkMotion(const std::vector<WheelEyeStation>& stations, const WheelEyeOptions& opts);

struct StationResidual {
  std::string name;
  double rot_deg = 0;   ///< [deg] board pose in the base frame vs the mean over stations
  double trans_mm = 0;  ///< [mm]
};

struct WheelEyeResult {
  Eigen::Isometry3d effector_T_cam = Eigen::Isometry3d::Identity();       ///< X (eMc), final
  Eigen::Isometry3d effector_T_cam_visp = Eigen::Isometry3d::Identity();  ///< ViSP's AX=XB
  bool refined = false;            ///< effector_T_cam comes from the reprojection refinement
  double reprojection_rms_px = 0;  ///< [px] final X and board pose, all stations (if refined)
  Eigen::Isometry3d base_T_board = Eigen::Isometry3d::Identity();  ///< mean board pose
  std::vector<StationResidual> residuals;
  double residual_rotation_deg = 0;    ///< [deg] mean over stations
  double residual_translation_mm = 0;  ///< [mm] mean over stations
  int stations_used = 0;
  int board_flips = 0;  ///< stations whose board order was reversed (undone)
  MotionCheck motion;
};

/// Makes the board frames of all stations consistent (see WheelEyeStation::board_center);
/// returns the number of stations whose board pose was flipped.
int resolveBoardFlips(std::vector<WheelEyeStation>& stations);

/// Throws std::runtime_error with checkMotion's message when the motion is degenerate, or when
/// ViSP's solver fails.
WheelEyeResult calibrateWheelEye(const std::vector<WheelEyeStation>& stations,
                                 const WheelEyeOptions& opts, const CameraInfo* camera = nullptr);

/// Board pose camera -> board from a view with vpPose (Dementhon/Lagrange then virtual visual
/// servoing); image points are undistorted with the camera's plumb_bob model first.
Eigen::Isometry3d estimateBoardPose(const View& view, const CameraInfo& cam);

/// Pan-tilt pose file: one line per image, `<image> <pan> <tilt>` with angles in [rad],
/// whitespace separated; '#' starts a comment; blank lines are ignored. Image names are
/// relative to the file's directory unless absolute.
struct PanTiltRecord {
  std::string image;
  double pan = 0, tilt = 0;  ///< [rad]
  int line = 0;
};
/// Throws std::runtime_error naming the file and line of a malformed entry.
std::vector<PanTiltRecord> loadPanTiltFile(const std::string& path);

/// Reads a vpPoseVector YAML file as ViSP writes it (rows: 6, cols: 1, data: [[tx],[ty],[tz],
/// [tux],[tuy],[tuz]], t [m], theta-u [rad]). Throws std::runtime_error naming the file.
Eigen::Isometry3d loadVispPoseYaml(const std::string& path);
/// theta-u vector [rad] of a rotation.
Eigen::Vector3d thetaU(const Eigen::Matrix3d& R);

/// URDF joint snippet for X (parent ptu_tilt_link -> child left camera optical frame).
std::string urdfJointSnippet(const Eigen::Isometry3d& effector_T_cam,
                             const std::string& parent = "ptu_tilt_link",
                             const std::string& child = "left_camera_optical_frame");

/// Synthetic pan-tilt calibration with known X: a board fixed in base_link, seen by the left
/// camera of `head` (whose tilt_to_left_optical is the truth) at each (pan, tilt) station,
/// projected with `camera` (plumb_bob) plus Gaussian pixel noise, board poses re-estimated with
/// estimateBoardPose. Stations where the board is not entirely in view are skipped.
struct SyntheticWheelEyeOptions {
  HeadGeometry head = nominalB21Head();
  CameraInfo camera;  ///< default (empty): 640x480, f = 525 px, no distortion
  /// 9x6 inner corners, 50 mm squares (a 0.40 x 0.25 m grid).
  PatternOptions board = [] {
    PatternOptions p;
    p.square = 0.05;
    return p;
  }();
  double board_distance = 0.9;  ///< [m] from the camera at pan = tilt = 0
  Eigen::Isometry3d base_T_board =
      Eigen::Isometry3d::Identity();      ///< default: board_distance ahead
  std::vector<Eigen::Vector2d> pan_tilt;  ///< [rad] stations (pan, tilt)
  double pixel_noise = 0.3;               ///< [px] standard deviation
  unsigned seed = 1;
};
std::vector<WheelEyeStation> generateSyntheticWheelEye(const SyntheticWheelEyeOptions& opts);

}  // namespace calib
}  // namespace edgeloc
