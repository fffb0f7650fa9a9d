// Stereo extrinsic calibration (thesis A.2): per pair, the left and right board poses give
// A = A2 A1^-1 (left optical -> right optical); the pairs are averaged robustly (chordal rotation
// mean, outlier pairs rejected), then refined jointly (intrinsics and extrinsics, OpenCV's
// stereoCalibrate LM from that start) and rectified (cv::stereoRectify, as ROS's
// camera_calibration does). ROS-free.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "edgeloc/core/calibration/intrinsics.h"

namespace edgeloc {
namespace calib {

struct StereoOptions {
  IntrinsicsOptions intrinsics;
  bool joint_refine = true;
  /// A pair is an outlier when its rotation or translation deviates from the robust mean by
  /// more than outlier_factor x the median deviation and the floors below.
  double outlier_factor = 3.0;
  double outlier_min_rot_deg = 0.5;    ///< [deg]
  double outlier_min_trans_m = 0.003;  ///< [m]
  double rectify_alpha = 0.0;  ///< cv::stereoRectify alpha: 0 valid pixels only, 1 all pixels
  void validate() const;
};

struct PairResidual {
  std::string left, right;
  double rot_dev_deg = 0;   ///< [deg] from the robust mean
  double trans_dev_mm = 0;  ///< [mm] from the robust mean
  double epipolar_px = 0;   ///< [px] mean epipolar error with the final model
  bool rejected = false;
};

struct StereoResult {
  IntrinsicsResult left_intrinsics, right_intrinsics;
  Eigen::Isometry3d right_T_left = Eigen::Isometry3d::Identity();       ///< X_r = A X_l (final)
  Eigen::Isometry3d right_T_left_mean = Eigen::Isometry3d::Identity();  ///< robust mean of pairs
  double baseline_m = 0;                                                ///< [m] |t|
  double rotation_deg = 0;     ///< [deg] angle of the relative rotation
  double spread_rot_deg = 0;   ///< [deg] RMS deviation of used pairs from the mean
  double spread_trans_mm = 0;  ///< [mm]
  double rms_px = 0;           ///< [px] joint reprojection RMS (both cameras, used pairs)
  double epipolar_px = 0;      ///< [px] mean epipolar error (used pairs, both images)
  int pairs_used = 0;
  std::vector<PairResidual> pairs;
  std::vector<std::string> warnings;
  CameraInfo left, right;  ///< with R and P for rectification
};

/// left[i] and right[i] are the same board seen at the same time. Throws std::runtime_error
/// naming the pair when the input is unusable.
StereoResult calibrateStereo(const std::vector<View>& left, const std::vector<View>& right,
                             const StereoOptions& opts);

/// Checks made before a stereo calibration is written: a baseline of at least min_baseline_m
/// (the same images given for both cameras give ~0), the right camera on the right (right P(0,3)
/// = -fx * baseline < 0; left and right swapped give > 0), finite matrices, and left and right
/// views that are not the same detections. Returns one message per problem (empty: sane), each
/// saying what to check.
std::vector<std::string> stereoSanityProblems(const StereoResult& r, const std::vector<View>& left,
                                              const std::vector<View>& right,
                                              double min_baseline_m = 0.005);

/// Mean rotation (chordal L2: SVD projection of the sum) of rotation matrices.
Eigen::Matrix3d meanRotation(const std::vector<Eigen::Matrix3d>& Rs);
/// Angle [rad] of R_a^T R_b.
double rotationAngle(const Eigen::Matrix3d& Ra, const Eigen::Matrix3d& Rb);

}  // namespace calib
}  // namespace edgeloc
