// Camera models shared by perception, simulation and calibration. ROS-free.
// CameraInfo mirrors sensor_msgs/CameraInfo and reads/writes the camera_calibration_parsers YAML
// format (the file ROS camera drivers and image_proc load) with yaml-cpp.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace edgeloc {

struct CameraInfo {
  std::string camera_name;
  int width = 0;   ///< [px]
  int height = 0;  ///< [px]
  std::string distortion_model = "plumb_bob";
  std::vector<double> D;                            ///< distortion coefficients
  Eigen::Matrix3d K = Eigen::Matrix3d::Zero();      ///< intrinsics of the raw image
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  ///< rectification rotation
  Eigen::Matrix<double, 3, 4> P = Eigen::Matrix<double, 3, 4>::Zero();  ///< projection (rectified)

  /// True when K is set (an uncalibrated camera_info has K = 0).
  bool isCalibrated() const { return K(0, 0) > 0.0 && K(1, 1) > 0.0; }
  /// True when all distortion coefficients are zero (an image_rect stream).
  bool hasDistortion() const;
  /// Throws std::invalid_argument naming the field when the model is unusable.
  void validate() const;
};

/// Loads a camera_calibration_parsers YAML file (image_width, image_height, camera_name,
/// camera_matrix, distortion_model, distortion_coefficients, rectification_matrix,
/// projection_matrix). Throws std::runtime_error naming the file and key on malformed input.
CameraInfo loadCameraInfoYaml(const std::string& path);
/// Writes the same format. Throws std::runtime_error when the file cannot be written.
void saveCameraInfoYaml(const std::string& path, const CameraInfo& info);

/// A rectified stereo pair: both images share fx, fy, cx, cy; the right camera sits `baseline`
/// metres along +x of the left optical frame (REP-103 optical frame: x right, y down, z forward).
struct StereoModel {
  double fx = 0, fy = 0, cx = 0, cy = 0;  ///< [px]
  double baseline = 0;                    ///< [m], > 0
  int width = 0, height = 0;              ///< [px]

  /// From the rectified projection matrices of the left and right camera_info
  /// (right P(0,3) = -fx * baseline). Throws std::invalid_argument when they do not form a
  /// rectified pair (different sizes or intrinsics, zero baseline).
  static StereoModel fromCameraInfos(const CameraInfo& left, const CameraInfo& right);
  /// Point in the left optical frame [m] from a left pixel (u, v) and disparity d = uL - uR [px].
  Eigen::Vector3d triangulate(double u, double v, double disparity) const;
  /// Disparity [px] of a point at depth z [m].
  double disparityAt(double z) const { return fx * baseline / z; }
};

}  // namespace edgeloc
