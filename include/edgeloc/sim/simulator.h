// The simulator: a world scene, a scenario (path, people, odometry error, sensor model) and a
// calibrated stereo head give, at any increasing sequence of times, the true and odometry poses,
// the pan-tilt joints and rendered stereo pairs. ROS-free (the simulate tool writes the bag).
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "edgeloc/core/camera.h"
#include "edgeloc/core/head.h"
#include "edgeloc/core/world.h"
#include "edgeloc/sim/motion.h"
#include "edgeloc/sim/odometry.h"
#include "edgeloc/sim/renderer.h"
#include "edgeloc/sim/scenario.h"
#include "edgeloc/sim/world_scene.h"

namespace edgeloc {
namespace sim {

/// State at one time: truth, odometry and joints.
struct SimState {
  double t = 0.0;       ///< [s] since the start
  RobotState truth;     ///< true base_link pose (map), velocities, pan, tilt
  Pose2 odom;           ///< odometry pose in the odom frame (starts at the identity)
  double odom_v = 0.0;  ///< odometry forward speed [m/s]
  double odom_w = 0.0;  ///< odometry yaw rate [rad/s]
  Eigen::Vector3d odom_cov_diag = Eigen::Vector3d::Zero();  ///< x, y, yaw variances
};

struct SimFrame {
  SimState state;
  cv::Mat left, right;       ///< CV_8UC1 raw images (sensor model applied); empty when dropped
  double exposure = 0.0;     ///< exposure time [s] (sensor model)
  double gain = 1.0;         ///< gain (sensor model)
  double right_delay = 0.0;  ///< the right camera's trigger offset [s]
};

struct SimulatorOptions {
  RenderOptions render;          ///< image size (calibration is scaled to it)
  WorldSceneOptions scene;       ///< scene builder
  double integration_dt = 0.01;  ///< odometry integration step [s]
  void validate() const;
};

class Simulator {
 public:
  /// Throws std::invalid_argument/std::runtime_error naming what is wrong (e.g. a path that goes
  /// through a wall, a site that does not match the world).
  Simulator(const World& world, const Scenario& scenario, const CameraInfo& left,
            const CameraInfo& right, const HeadGeometry& head,
            const SimulatorOptions& opt = SimulatorOptions());
  ~Simulator();

  double duration() const { return path_.duration(); }
  const PathFollower& path() const { return path_; }
  /// Camera infos at the rendered resolution.
  const CameraInfo& leftInfo() const { return left_; }
  const CameraInfo& rightInfo() const { return right_; }
  /// Advances odometry to t [s] (t must not decrease) and returns the state.
  SimState advance(double t);
  /// advance(t), then renders the stereo pair at the robot and head pose of time t (the right
  /// camera at t + the sensor's trigger jitter), with motion blur over the exposure when on.
  SimFrame frame(double t);
  /// The scene's dynamic parts (people) at time t.
  std::vector<Part> peopleParts(double t) const;

 private:
  /// True pose of camera 0 (left) or 1 (right) at time t.
  Eigen::Isometry3d cameraPose(double t, int camera) const;
  Scenario sc_;
  HeadGeometry head_;         ///< the true head (calibration_error applied)
  CameraInfo left_, right_;   ///< the nominal calibration (what the bag records)
  CameraInfo render_camera_;  ///< the true rectified pinhole
  size_t next_bump_ = 0;
  PathFollower path_;
  OdometryModel odom_;
  SensorModel sensor_;
  std::unique_ptr<Renderer> renderer_;
  double t_ = 0.0;
  Pose2 last_path_pose_;
  SimState state_;
};

/// Checks a scenario against a world: the robot's path (sampled every 20 ms), with a
/// clearance radius [m] around base_link, must keep off the solid parts of walls (openings are
/// passable, closed doors are not) and object footprints. Returns "" when fine, else a message
/// naming the obstacle, the time and the position.
std::string checkPathAgainstWalls(const World& world, const PathFollower& path,
                                  double clearance = 0.25);

}  // namespace sim
}  // namespace edgeloc
