// A synthetic Manhattan corridor with known geometry, rendered by ray casting: test and benchmark
// input for the edge-stereo perception until the simulator's rendered bags exist (any pair of
// mono8 cv::Mat can be fed to EdgeStereoProcessor instead). ROS-free.
//
// World frame: x along the corridor, y left, z up (REP-103). Walls at y = +-half_width, floor z =
// 0, ceiling z = ceiling. Each wall is a sequence of panels of different grey levels: the panel
// boundaries are the vertical edges (from the baseboard top to the ceiling). The floor has dark
// tile joints across the corridor every `tile` metres (horizontal lines across the view); the
// baseboards and the wall/floor and wall/ceiling junctions give horizontal lines along it.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "edgeloc/core/camera.h"

namespace edgeloc {

struct CorridorWorld {
  double half_width = 1.1;               ///< [m]
  double ceiling = 2.6;                  ///< [m]
  double baseboard = 0.12;               ///< baseboard height [m]
  double tile = 0.6;                     ///< floor tile size [m]
  double end_x = 40.0;                   ///< end wall of the corridor [m]
  std::vector<double> left_panel_x;      ///< panel boundaries on the wall y = +half_width [m]
  std::vector<uint8_t> left_panel_grey;  ///< grey of panel i (before boundary i), size + 1
  std::vector<double> right_panel_x;     ///< panel boundaries on the wall y = -half_width [m]
  std::vector<uint8_t> right_panel_grey;

  /// Panels with random widths (0.5 to 1.4 m) and grey levels (adjacent panels differ by at least
  /// 35 grey levels) from x_from to x_to [m]; reproducible for a seed.
  static CorridorWorld random(unsigned seed, double x_from = -2.0, double x_to = 30.0);
  /// World (x, y) [m] of every vertical edge (panel boundary).
  std::vector<Eigen::Vector2d> verticalEdges() const;
  /// Grey level of a world point on the walls, floor, ceiling or end wall.
  double shade(const Eigen::Vector3d& p) const;
};

/// Renders a mono8 image of the corridor seen from a camera (T_world_cam: camera optical frame ->
/// world) with the pinhole model of `cam`; `supersample`^2 rays per pixel; additive Gaussian noise
/// of noise_sigma grey levels (seeded).
cv::Mat renderCorridor(const CorridorWorld& world, const Eigen::Isometry3d& T_world_cam,
                       const StereoModel& cam, double noise_sigma = 2.0, unsigned seed = 1,
                       int supersample = 3);

}  // namespace edgeloc
