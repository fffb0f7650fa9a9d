// What the simulator's tests share: the ideal pinhole they render with (square pixels, principal
// point at the centre, no distortion), a camera pose looking along a heading, and the error
// message of a malformed scenario, render options of the camera's size.
#pragma once

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>
#include <string>

#include "edgeloc/core/camera.h"
#include "edgeloc/sim/scenario.h"

namespace edgeloc {
namespace sim {

inline CameraInfo testCamera(int w = 320, int h = 240, double f = 210.0) {
  CameraInfo c;
  c.width = w;
  c.height = h;
  c.K << f, 0, (w - 1) / 2.0, 0, f, (h - 1) / 2.0, 0, 0, 1;
  c.P.setZero();
  c.P.block<3, 3>(0, 0) = c.K;
  c.D.assign(5, 0.0);
  return c;
}

/// Optical frame at (x, y, z) looking along world +x rotated by yaw [rad], REP-103 optical axes.
inline Eigen::Isometry3d opticalPose(double x, double y, double z, double yaw) {
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d(std::sin(yaw), -std::cos(yaw), 0);  // x right
  R.col(1) = Eigen::Vector3d(0, 0, -1);                          // y down
  R.col(2) = Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0);   // z forward
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

/// Render options of the camera's size (the defaults otherwise).
inline RenderOptions optionsFor(const CameraInfo& c) {
  RenderOptions ro;
  ro.width = c.width;
  ro.height = c.height;
  return ro;
}

/// The message parseScenarioYaml throws for `text` ("" when it parses).
inline std::string errorOf(const std::string& text) {
  try {
    parseScenarioYaml(text, "test.yaml");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace sim
}  // namespace edgeloc
