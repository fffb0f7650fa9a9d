// Robot motion for the simulator: a synchro-drive B21 following a scenario path (straight runs,
// turns in place, waypoints, waits) with acceleration ramps, a pan-tilt unit with rate-limited
// joints, and a kidnap event that carries the robot without the wheels turning. ROS-free. Frames:
// the "path" frame is where segments are integrated; before a kidnap it is the map frame.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "edgeloc/core/geometry.h"

namespace edgeloc {
namespace sim {

/// One scenario segment. Exactly one kind; the others keep their defaults.
struct Segment {
  enum class Kind { Straight, Turn, Goto, Wait, Ptu };
  Kind kind = Kind::Wait;
  double distance = 0.0;  ///< Straight: signed distance along the heading [m]
  double angle = 0.0;     ///< Turn: relative heading change [rad], CCW positive
  Eigen::Vector2d target = Eigen::Vector2d::Zero();  ///< Goto: waypoint in the path frame [m]
  double duration = 0.0;                             ///< Wait: standing time [s]
  double pan = 0.0;                                  ///< Ptu: pan target [rad]
  double tilt = 0.0;      ///< Ptu: tilt target [rad] (positive looks down)
  bool ptu_wait = false;  ///< Ptu: the robot stands still until the head has arrived
  double speed = 0.0;     ///< Straight/Goto: overrides the scenario speed when > 0 [m/s]
};

struct MotionLimits {
  double speed = 0.15;              ///< cruise speed [m/s] (thesis: 0.15)
  double accel = 0.3;               ///< linear acceleration [m/s^2]
  double angular_speed = 0.5;       ///< turn rate [rad/s]
  double angular_accel = 1.0;       ///< [rad/s^2]
  double ptu_rate = 0.8;            ///< pan and tilt joint speed [rad/s]
  double pan_limit = deg2rad(159);  ///< |pan| limit [rad] (PTU-46: +-159 deg)
  double tilt_min = deg2rad(-47);   ///< [rad] (looks up)
  double tilt_max = deg2rad(31);    ///< [rad] (looks down)
  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

/// Kidnap: at `time` [s] the robot is carried by `displacement` (x forward, y left [m], theta
/// [rad], expressed in the robot frame at that moment); odometry does not see it.
struct Kidnap {
  bool enabled = false;
  double time = 0.0;
  Pose2 displacement;
};

/// The true state of the robot at one time.
struct RobotState {
  double t = 0.0;     ///< [s] since the start of the run
  Pose2 pose;         ///< true base_link pose in the map frame
  Pose2 path_pose;    ///< pose in the path frame (equal to `pose` before a kidnap)
  double v = 0.0;     ///< forward speed [m/s]
  double w = 0.0;     ///< yaw rate [rad/s]
  double pan = 0.0;   ///< [rad]
  double tilt = 0.0;  ///< [rad]
  double pan_rate = 0.0, tilt_rate = 0.0;  ///< [rad/s]
};

/// Precomputes the motion of a scenario and answers state queries at any time.
class PathFollower {
 public:
  PathFollower(const Pose2& start, double start_pan, double start_tilt,
               const std::vector<Segment>& segments, const MotionLimits& limits,
               const Kidnap& kidnap = Kidnap());
  /// Time at which the last segment ends [s].
  double duration() const { return duration_; }
  /// The kidnap event (a carry, not a motion: no wall check across it).
  const Kidnap& kidnap() const { return kidnap_; }
  /// True state at time t [s] (clamped to [0, duration]).
  RobotState stateAt(double t) const;
  /// Map-frame poses sampled every dt [s] (for wall checks and plots).
  std::vector<Pose2> sampledPoses(double dt = 0.05) const;
  /// Total distance driven (excluding the kidnap) [m].
  double pathLength() const { return length_; }

 private:
  struct Piece {
    double t0 = 0, t1 = 0;
    Pose2 start;                // path frame
    double dist = 0;            // signed linear distance
    double angle = 0;           // signed rotation
    double vmax = 0, amax = 0;  // profile for |dist| or |angle|
  };
  struct HeadMove {
    double t0, pan0, tilt0, pan1, tilt1, tp, tt;  // start, from, to, durations per joint
  };
  std::vector<Piece> pieces_;
  std::vector<HeadMove> head_;
  double start_pan_ = 0, start_tilt_ = 0;
  MotionLimits lim_;
  Kidnap kidnap_;
  Pose2 kidnap_transform_;  // map <- path after the kidnap
  double duration_ = 0, length_ = 0;
};

/// Trapezoidal profile: position and velocity at time t into a move of |total| with vmax, amax.
/// Returns the duration through `duration`.
double profileDuration(double total, double vmax, double amax);
void profileAt(double total, double vmax, double amax, double t, double* pos, double* vel);

}  // namespace sim
}  // namespace edgeloc
