// Scenario files (maps/<site>/scenarios/*.yaml; format in docs/simulator.md): where the robot
// starts, the path it follows (segments), its speed, the pan-tilt commands, the people walking, the
// odometry error, the sensor model, a kidnap event and the seed that makes a run reproducible.
// ROS-free.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "edgeloc/core/geometry.h"
#include "edgeloc/sim/motion.h"
#include "edgeloc/sim/odometry.h"
#include "edgeloc/sim/people.h"
#include "edgeloc/sim/renderer.h"

namespace edgeloc {
namespace sim {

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
  Kidnap kidnap;
  double camera_rate = 10.0;     ///< [Hz]
  double odom_rate = 10.0;       ///< [Hz]
  bool include_unmapped = true;  ///< draw the world's unmapped furniture
  /// Throws std::invalid_argument naming the key.
  void validate() const;
};

/// Loads a scenario. Throws std::runtime_error "<file>: <key>: <what is wrong>" on a missing or
/// malformed key, an unknown key (typos are errors) or a value out of range.
Scenario loadScenarioYaml(const std::string& path);
/// Same from YAML text; `source` names it in messages.
Scenario parseScenarioYaml(const std::string& text, const std::string& source);

}  // namespace sim
}  // namespace edgeloc
