// Intrinsic calibration of one camera: ViSP's vpCalibration (virtual visual servoing, without and
// then with its one-coefficient radial model), then a final Levenberg-Marquardt refinement of the
// full plumb_bob model (k1, k2, p1, p2, k3) with OpenCV's calibrateCamera starting from ViSP's
// result. ROS-free; no OpenCV or ViSP type in this header.
//
// ViSP -> plumb_bob. vpCameraParameters holds px, py, u0, v0 and two radial coefficients:
//   kud (undistorted -> distorted):  u = u0 + px x (1 + kud r^2), v = v0 + py y (1 + kud r^2),
//        r^2 = x^2 + y^2 with (x, y) = (X/Z, Y/Z) the ideal normalised coordinates;
//   kdu (distorted -> undistorted):  x = (u - u0)/px (1 + kdu rd^2), rd^2 from the pixel.
// plumb_bob maps ideal -> distorted as u = fx x (1 + k1 r^2 + k2 r^4 + k3 r^6) + tangential + cx,
// so ViSP's forward model is plumb_bob exactly with fx = px, fy = py, cx = u0, cy = v0,
// D = [kud, 0, 0, 0, 0]. kdu has no plumb_bob counterpart (it is ViSP's separate approximation of
// the inverse; ROS inverts plumb_bob iteratively) and is dropped.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "edgeloc/core/calibration/pattern.h"
#include "edgeloc/core/camera.h"

namespace edgeloc {
namespace calib {

/// ViSP's perspective camera with its one-coefficient radial model.
struct VispCamera {
  double px = 0, py = 0, u0 = 0, v0 = 0;  ///< [px]
  double kud = 0;                         ///< undistorted -> distorted
  double kdu = 0;                         ///< distorted -> undistorted
  bool with_distortion = false;
};

/// Exact conversion of ViSP's forward (kud) model to camera_info (plumb_bob, D = [kud,0,0,0,0]).
CameraInfo cameraInfoFromVisp(const VispCamera& cam, int width, int height,
                              const std::string& name = "camera");
/// Projects a point in the camera frame [m] with ViSP's model (vpMeterPixelConversion).
Eigen::Vector2d projectVisp(const VispCamera& cam, const Eigen::Vector3d& p);
/// Projects a point in the camera frame [m] with camera_info's K and plumb_bob D (raw image).
Eigen::Vector2d projectPlumbBob(const CameraInfo& info, const Eigen::Vector3d& p);

enum class FinalModel { None, VispRadial, PlumbBob };
/// Parses "none", "visp" or "plumb_bob"; throws std::invalid_argument otherwise.
FinalModel parseFinalModel(const std::string& s);

struct IntrinsicsOptions {
  FinalModel model = FinalModel::PlumbBob;  ///< model written to camera_info
  double init_focal_px = 0.0;               ///< [px] initial px = py for ViSP; 0: image width
  bool reject_outliers = true;
  /// An image is an outlier when its RMS exceeds outlier_factor x the median image RMS and
  /// outlier_min_px.
  double outlier_factor = 3.0;
  double outlier_min_px = 0.5;  ///< [px]
  int min_images = 3;
  double min_coverage = 0.5;   ///< warn when the views touch less of the image (fraction)
  double min_tilt_deg = 15.0;  ///< [deg] warn when no view tilts the board more than this
  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
};

struct ImageResidual {
  std::string name;
  double rms_px = 0;       ///< [px] final model
  double rms_visp_px = 0;  ///< [px] ViSP model with distortion
  double tilt_deg = 0;     ///< [deg] angle between board normal and optical axis
  bool rejected = false;
  Eigen::Isometry3d cam_T_board = Eigen::Isometry3d::Identity();  ///< final model
};

struct IntrinsicsResult {
  CameraInfo camera;              ///< final model (K, D, R = I, P = [K|0])
  VispCamera visp_nodist, visp;   ///< ViSP without / with distortion
  double rms_visp_nodist_px = 0;  ///< [px] ViSP, no distortion (used images)
  double rms_visp_px = 0;         ///< [px] ViSP, with distortion (used images)
  double rms_px = 0;              ///< [px] final model, used images
  double rms_all_px = 0;          ///< [px] final model before outlier rejection, all images
  int images_used = 0;
  std::vector<ImageResidual> per_image;  ///< every input view, in input order
  std::vector<std::string> rejected;     ///< names of outlier images
  std::vector<std::string> warnings;     ///< coverage / tilt warnings
  double coverage = 0;                   ///< fraction of image cells the board touched
  double max_tilt_deg = 0;               ///< [deg]
};

/// Calibrates from detected views (all of the same image size). Throws std::runtime_error with
/// a message naming the view when the input is unusable (sizes differ, too few views, ViSP fails).
IntrinsicsResult calibrateIntrinsics(const std::vector<View>& views, const IntrinsicsOptions& opts);

/// RMS reprojection error [px] of a view with a camera_info model and a board pose.
double viewRms(const View& v, const CameraInfo& cam, const Eigen::Isometry3d& cam_T_board);

/// Writes ViSP's camera XML (vpXmlParserCamera) with both ViSP models of `r`.
void saveVispCameraXml(const std::string& path, const IntrinsicsResult& r,
                       const std::string& camera_name);
/// Reads a camera from ViSP's XML (first camera; with distortion when present) or a
/// camera_info YAML (by extension .xml / .yaml|.yml). Throws std::runtime_error naming the file.
CameraInfo loadIntrinsics(const std::string& path);

}  // namespace calib
}  // namespace edgeloc
