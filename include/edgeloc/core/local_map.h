// Local edge maps: the vertical edges of one stereo pair (LocalMap) and several of them fused
// with odometry (MatureMap), as floor points (FloorPoint) in base_link [m]. The core twins of
// msg/EdgePoint.msg, msg/LocalEdgeMap.msg, msg/MatureLocalMap.msg and
// msg/HeadingObservation.msg (converted in edgeloc_ros at one seam). ROS-free. The names differ
// from the messages on purpose: generated message types live in namespace edgeloc too.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <vector>

namespace edgeloc {

struct FloorPoint {
  Eigen::Vector2d p = Eigen::Vector2d::Zero();               ///< floor position [m] in base_link
  Eigen::Matrix2d cov = Eigen::Matrix2d::Identity() * 1e-4;  ///< covariance of p [m^2]
  float contrast = 0.0f;      ///< mean grey step across the edge [0..255]
  int8_t contrast_sign = 0;   ///< +1 brighter to the right, -1 darker
  float length_px = 0.0f;     ///< segment length in the left image [px]
  float height_span = 0.0f;   ///< vertical extent of the edge [m]
  float score = 10.0f;        ///< thesis eq. 2 score, 0..10
  uint32_t observations = 1;  ///< local maps in which it was seen
};

/// Where a stereo pair could see vertical edges, on the floor in base_link: the stereo field of
/// view of the left camera (both images) between the matcher's depth limits. A map edge inside
/// it that is not hidden by a wall should have been seen (negative evidence for the localizer).
struct ViewCone {
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();  ///< camera position on the floor [m]
  double yaw = 0.0;                                  ///< optical axis on the floor [rad]
  double half_fov = 0.0;   ///< half the horizontal stereo field of view [rad]
  double min_depth = 0.0;  ///< [m] along the axis
  double max_depth = 0.0;  ///< [m] along the axis
  bool valid() const;      ///< finite, 0 < half_fov < pi/2, 0 <= min_depth < max_depth
  /// True when floor point p [m, same frame] lies inside, shrunk by margins [rad], [m].
  bool contains(const Eigen::Vector2d& p, double angle_margin = 0.0,
                double depth_margin = 0.0) const;
};

/// A wall seen where it meets the floor (issue 17): a floor-wall junction line of the left image
/// (baseboard bottom) put on the floor plane z = 0 of base_link through the camera's pose, from
/// the camera's height and tilt alone (wall_segments.h). The localizer matches it against the
/// map's wall faces (ObservationModel::matchWalls).
struct WallSegment {
  Eigen::Vector2d a = Eigen::Vector2d::Zero();  ///< floor end point [m] in base_link
  Eigen::Vector2d b = Eigen::Vector2d::Zero();  ///< the other end [m]
  /// Unit normal of the line on the floor, pointing away from the camera (into the wall).
  Eigen::Vector2d normal = Eigen::Vector2d::UnitX();
  double sigma_normal = 0.01;  ///< std of the line's position along `normal` at its middle [m]
  double sigma_along = 0.1;    ///< std of each end point along the line [m]
  /// Covariance of the middle point [m^2]: sigma_normal^2 n n^T + sigma_along^2 t t^T.
  Eigen::Matrix2d cov = Eigen::Matrix2d::Identity() * 1e-4;
  float length_px = 0.0f;    ///< segment length in the left image [px]
  float contrast = 0.0f;     ///< mean grey step across the line [0..255]
  int8_t contrast_sign = 0;  ///< Segment::contrast_sign of the left segment
  uint8_t group = 0;         ///< LineGroup of the left segment: 1 along, 2 across
  /// True when the right image confirmed the floor depth (an oblique line, see
  /// WallSegmentOptions::stereo_min_angle); false when the line was too close to horizontal.
  bool stereo_checked = false;
  float disparity_residual_px = 0.0f;  ///< measured - floor-predicted disparity when checked [px]
  uint32_t observations = 1;           ///< local maps in which it was seen
  Eigen::Vector2d midpoint() const { return 0.5 * (a + b); }
  /// Finite, a != b, unit normal, positive finite stds (a message from an old recorder or a
  /// hostile one may hold anything).
  bool valid() const;
  double length() const { return (b - a).norm(); }  ///< [m]
};

struct LocalMap {
  double stamp = 0.0;  ///< image time [s]
  std::vector<FloorPoint> points;
  std::vector<ViewCone> views;  ///< the pair's view (one; empty when unknown)
  /// Floor-wall junctions seen by the pair (issue 17).
  std::vector<WallSegment> walls;
};

struct HeadingObs {
  double stamp = 0.0;         ///< image time [s]
  double heading = 0.0;       ///< base_link heading relative to the nearest Manhattan axis [rad]
  double variance = 0.0;      ///< [rad^2]
  double camera_roll = 0.0;   ///< [rad]
  double camera_pitch = 0.0;  ///< [rad]
  uint32_t supporting_lines = 0;
  bool valid = false;
};

struct MatureMap {
  double stamp = 0.0;              ///< stamp of the newest local map [s]
  std::vector<FloorPoint> points;  ///< in base_link at `stamp`
  uint32_t maps_merged = 0;
  double distance_travelled = 0.0;  ///< [m]
  HeadingObs heading;               ///< closest valid heading to `stamp` (valid = false if none)
  std::vector<ViewCone> views;      ///< views of the fused local maps, in base_link at `stamp`
  /// Wall segments of the fused local maps moved into base_link at `stamp`, each kept as it was
  /// seen (not merged across maps: the localizer takes all sightings of one map wall as one
  /// measurement, ObservationModel::matchWalls).
  std::vector<WallSegment> walls;
};

}  // namespace edgeloc
