// Walking people for the simulator: each walks a polyline back and forth (or once, or stands) at a
// given speed and is drawn as articulated primitives (tapered torso, spherical head, swinging legs
// and arms), so their edges are short and slanted, unlike the building's. ROS-free, renderer-free.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace edgeloc {
namespace sim {

/// A solid primitive of the dynamic scene. Cylinder: axis along the local +z from 0 to `length`,
/// radius r0 at the base and r1 at the top. Sphere: radius r0 centred at the pose origin.
struct Part {
  enum class Kind { Cylinder, Sphere };
  Kind kind = Kind::Cylinder;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  ///< in the map frame
  double r0 = 0.1, r1 = 0.1, length = 1.0;                 ///< [m]
  double gray = 0.5;                                       ///< albedo 0..1
};

struct PersonSpec {
  /// BackAndForth: walks the path forth and back for ever (with loop: round the closed loop).
  /// Once: walks it once (with loop: once round) and then stands at its end facing the way it
  /// walked, or leaves the scene when `leave`. Stand: stands at path[0] the whole time, facing
  /// path[1] when given.
  enum class Mode { BackAndForth, Once, Stand };
  std::vector<Eigen::Vector2d> path;  ///< at least two points (Stand: one), map frame [m]
  double speed = 1.0;                 ///< walking speed [m/s]
  double start_time = 0.0;            ///< walking starts at this time [s]; stands before
  bool loop = false;                  ///< true: closed loop; false: back and forth
  Mode mode = Mode::BackAndForth;
  bool leave = false;    ///< Once: gone (not drawn) after the walk instead of standing at the end
  double height = 1.70;  ///< [m]
  double shirt = 0.35, trousers = 0.15, skin = 0.7;  ///< albedos 0..1
  /// Throws std::invalid_argument naming the field (prefix gives the scenario key).
  void validate(const std::string& prefix = "person") const;
};

struct PersonState {
  Eigen::Vector2d p = Eigen::Vector2d::Zero();  ///< floor position [m]
  double heading = 0.0;                         ///< walking direction [rad]
  double phase = 0.0;                           ///< gait phase [rad]
  bool moving = false;
  bool visible = true;  ///< false once a `leave` person has finished the walk
};

/// Parses "back_and_forth" | "once" | "stand"; throws std::invalid_argument otherwise.
PersonSpec::Mode personModeFromString(const std::string& s);

/// Where the person is at time t [s].
PersonState personStateAt(const PersonSpec& spec, double t);
/// The articulated body for a state: always the same number of parts, in the same order.
std::vector<Part> personParts(const PersonSpec& spec, const PersonState& s);

}  // namespace sim
}  // namespace edgeloc
