// Synthetic scenes for tests and benchmarks: Manhattan and corridor maps, views of them with
// noise, drop-outs and clutter. ROS-free; never used by the nodelets.
#pragma once

#include <functional>
#include <random>
#include <vector>

#include "edgeloc/core/geometry.h"
#include "edgeloc/core/global_map.h"
#include "edgeloc/core/local_map.h"

namespace edgeloc {
namespace synthetic {

/// A straight corridor along x from 0 to `length`, walls at y = 0 and y = width, with end walls;
/// door frames (pairs of edges 0.9 m apart) at random places on both walls and a few pillars.
/// `point_symmetric`: the edges are mirrored through the centre (a 180 deg turn maps the map
/// onto itself), the symmetric case global localization must flag.
GlobalMap corridor(double length, double width, unsigned seed, bool point_symmetric = false);
/// A Manhattan floor of width x height [m]: 8 m blocks of rooms between 2 m corridors, walls with
/// door gaps (edges at every wall end), random pillars.
GlobalMap manhattan(double width, double height, unsigned seed);

struct ViewOptions {
  double min_range = 1.0, max_range = 4.0;  ///< [m]
  double fov = deg2rad(60.0);               ///< full field of view [rad]
  double noise = 0.015;                     ///< std of the point position [m]
  double dropout = 0.1;                     ///< probability a visible edge is missed
  int clutter = 2;                          ///< points that are not on the map, in view
  double score_min = 6.0, score_max = 10.0;
};
/// The map's edges visible from `map_T_base` (range, field of view, no wall in between), in
/// base_link, with noise, drop-outs and clutter.
std::vector<FloorPoint> view(const GlobalMap& map, const Pose2& map_T_base, const ViewOptions& opt,
                             std::mt19937& rng);
/// The view cone of `view` in base_link (camera at the origin looking along x): the depth limit
/// is max_range * cos(fov / 2), so every map edge inside it is also inside view()'s range.
ViewCone viewCone(const ViewOptions& opt);
/// The wide view of the tests: 100 deg, 1..5 m (a head that looks around more than one camera).
ViewOptions wideView();
/// view() as a mature map with two copies of viewCone() (three fused local maps).
MatureMap matureView(const GlobalMap& map, const Pose2& map_T_base, const ViewOptions& opt,
                     std::mt19937& rng, double stamp = 0.0);
/// Gives `m` a vanishing-point heading: the Manhattan heading of `map_T_base` plus `bias` [rad],
/// variance std^2 [rad^2], at m's stamp.
void addHeading(MatureMap& m, const Pose2& map_T_base, double bias = deg2rad(0.3),
                double std = deg2rad(0.5));
/// A random pose in the bounding box of `map`, 0.3 m or more from every wall, where `inside`
/// holds (when given: the building's free space, e.g. ObservationModel::isFree; without it a
/// pose may lie outside the building), from which at least `min_points` edges are visible;
/// false when none was found in `tries`.
bool randomPose(const GlobalMap& map, const ViewOptions& opt, std::mt19937& rng, int min_points,
                Pose2* pose, int tries = 2000,
                const std::function<bool(const Eigen::Vector2d&)>& inside = {});

}  // namespace synthetic
}  // namespace edgeloc
