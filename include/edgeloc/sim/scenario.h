// Scenario files (maps/<site>/scenarios/*.yaml; format in docs/simulator.md): where the robot
// starts, the path it follows (segments), its speed, the pan-tilt commands, the people walking, the
// odometry error, the sensor model, a kidnap event and the seed that makes a run reproducible.
// ROS-free.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "edgeloc/core/camera.h"
#include "edgeloc/core/geometry.h"
#include "edgeloc/core/head.h"
#include "edgeloc/sim/motion.h"
#include "edgeloc/sim/odometry.h"
#include "edgeloc/sim/people.h"
#include "edgeloc/sim/renderer.h"

namespace edgeloc {
namespace sim {

/// A calibration the robot believes that differs from the true one (issue 14): the scene is
/// rendered with the true (perturbed) camera and head, the bag records the nominal calibration.
struct CalibrationError {
  double baseline_rel = 0.0;        ///< true baseline = nominal * (1 + baseline_rel)
  double focal_rel = 0.0;           ///< true fx, fy = nominal * (1 + focal_rel)
  double cx_px = 0.0, cy_px = 0.0;  ///< true principal point offset [px] (rectified image)
  /// Rotation of the true stereo head [rad] about its own centre, about the tilt link's axes.
  double head_roll = 0.0, head_pitch = 0.0, head_yaw = 0.0;
  Eigen::Vector3d head_offset = Eigen::Vector3d::Zero();  ///< [m], tilt link frame
  bool any() const;
  void validate() const;
  /// The true head from the nominal one.
  HeadGeometry perturbHead(const HeadGeometry& nominal) const;
  /// The true (rectified) pinhole from the nominal camera_info.
  CameraInfo perturbCamera(const CameraInfo& nominal) const;
};

struct Scenario {
  std::string name;
  std::string description;
  std::string site;         ///< must match the world's name when given
  uint64_t seed = 1;        ///< every random draw of the run derives from it
  Pose2 start;              ///< true start pose in the map frame
  bool start_known = true;  ///< false: the localizer should start with global localization
  double start_pan = 0.0, start_tilt = 0.0;  ///< [rad]
  MotionLimits motion;
  std::vector<Segment> segments;
  std::vector<PersonSpec> people;
  OdometryErrorOptions odometry;
  SensorOptions sensor;
  CalibrationError calibration_error;
  Kidnap kidnap;
  double camera_rate = 10.0;     ///< [Hz]
  double odom_rate = 10.0;       ///< [Hz]
  bool include_unmapped = true;  ///< draw the world's unmapped furniture
  /// Throws std::invalid_argument naming the key.
  void validate() const;
};

/// The realistic profile of issue 14 on top of a scenario (`simulate --realistic`): the
/// realistic sensor preset (the scenario's light events kept), a calibration error of +0.5 %
/// baseline and 0.3 deg head yaw where the scenario sets none, and odometry faults where it sets
/// none: a 0.1 % wheel-radius error on one side and a bump (1 cm, 1 deg) every 40 s from 20 s.
void applyRealisticProfile(Scenario* sc);

/// Loads a scenario. Throws std::runtime_error "<file>: <key>: <what is wrong>" on a missing or
/// malformed key, an unknown key (typos are errors) or a value out of range.
Scenario loadScenarioYaml(const std::string& path);
/// Same from YAML text; `source` names it in messages.
Scenario parseScenarioYaml(const std::string& text, const std::string& source);

}  // namespace sim
}  // namespace edgeloc
