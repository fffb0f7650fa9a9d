// Geometry of a stereo head on a pan-tilt unit (the B21's PTU-46), the chain the URDF, the
// simulator and the wheel-eye calibration share:
//   base_link -> ptu_base_link            (fixed: base_to_ptu)
//   ptu_base_link -> ptu_pan_link         (revolute about +z by pan [rad], CCW seen from above)
//   ptu_pan_link -> ptu_tilt_link         (fixed pan_to_tilt, then revolute about +y by tilt [rad];
//                                          REP-103: positive tilt turns the head down)
//   ptu_tilt_link -> left_camera_optical  (fixed: tilt_to_left_optical, the wheel-eye X)
//   left -> right optical                 (+x by baseline [m], rectified pair)
// ROS-free. Stored as YAML (calib/<robot>/head.yaml): each transform as {xyz: [m], rpy: [rad]}.
#pragma once

#include <Eigen/Geometry>
#include <string>

namespace edgeloc {

struct HeadGeometry {
  Eigen::Isometry3d base_to_ptu = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d pan_to_tilt = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d tilt_to_left_optical = Eigen::Isometry3d::Identity();
  double baseline = 0.2;  ///< [m]

  /// base_link -> ptu_tilt_link for the given joint angles [rad].
  Eigen::Isometry3d baseToTilt(double pan, double tilt) const;
  /// base_link -> left camera optical frame for the given joint angles [rad].
  Eigen::Isometry3d baseToLeftOptical(double pan, double tilt) const;
  /// base_link -> right camera optical frame.
  Eigen::Isometry3d baseToRightOptical(double pan, double tilt) const;
  /// Throws std::invalid_argument naming the field when unusable.
  void validate() const;
};

/// A nominal B21 head: PTU 1.10 m above the floor, cameras 0.10 m above the tilt axis, looking
/// forward, 0.20 m baseline, the left camera 0.10 m left of the centre line.
HeadGeometry nominalB21Head();

/// Throws std::runtime_error naming the file and key on malformed input.
HeadGeometry loadHeadYaml(const std::string& path);
void saveHeadYaml(const std::string& path, const HeadGeometry& head);

/// xyz + rpy helpers for YAML and URDF (rpy as URDF: R = Rz(y) Ry(p) Rx(r)).
Eigen::Vector3d rpyOf(const Eigen::Matrix3d& R);

}  // namespace edgeloc
