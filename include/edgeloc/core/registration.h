// Registration of the mature local map on the global map (thesis step 7): iterated hill climbing
// of the fast product-match score over x, y from the odometry-predicted pose (window +-30 cm,
// step 8 cm halved to 1 cm, 8 neighbours) with the heading from the vanishing point, or over
// x, y, theta with 26 neighbours when no valid heading is available. The climb starts from the
// best pose of a coarse lattice (the initial step) over the window, so that a match farther than
// the Gaussians reach is still found. Walls are a physical constraint: a candidate whose
// correction from the prediction crosses a wall is never accepted. The pose covariance comes
// from the Hessian of the robust negative log score around the optimum, floored by the grid
// resolution. ROS-free.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "edgeloc/core/geometry.h"
#include "edgeloc/core/global_map.h"
#include "edgeloc/core/local_map.h"
#include "edgeloc/core/score_grid.h"

namespace edgeloc {

struct RegistrationOptions {
  double window_xy = 0.30;                   ///< search half-width around the prediction [m]
  double step_initial = 0.08;                ///< first hill-climbing step [m]
  double step_final = 0.01;                  ///< last step [m]
  double window_theta = deg2rad(6.0);        ///< half-width in theta for the 3D search [rad]
  double step_theta_initial = deg2rad(2.0);  ///< [rad]
  double step_theta_final = deg2rad(0.25);   ///< [rad]
  bool coarse_lattice = true;                ///< start from the best lattice pose of the window
  int max_iterations = 500;                  ///< hill-climbing moves at most
  /// Finite-difference step of the Hessian [m]; at least two cells of the fast grid, since a
  /// bilinear surface is flat inside a cell.
  double cov_step_xy = 0.04;
  double cov_step_theta = deg2rad(1.0);  ///< [rad]
  int restarts = 2;             ///< climbs restarted from the optimum with a medium step (iterated)
  double cov_log_floor = 0.05;  ///< eps of -log(eps + value / max) per point [-]
  double cov_floor_theta = deg2rad(0.25);  ///< std floor of theta [rad]
  double cov_max_std_xy = 2.0;             ///< std cap for unconstrained directions [m]
  double cov_max_std_theta = 0.5;          ///< [rad]
  double peak_ring_sigmas = 2.0;           ///< radius of the peak-shape ring [combined sigmas]
  /// Throws std::invalid_argument naming the offending field.
  void validate() const;
};

struct RegistrationResult {
  Pose2 pose;                                                ///< map -> base_link [m, rad]
  double score = 0.0;                                        ///< normalised fast score 0..1
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();  ///< x, y, theta
  int iterations = 0;                                        ///< hill-climbing moves
  int evaluations = 0;                                       ///< score evaluations
  int rejected_wall = 0;        ///< candidates refused by the wall constraint
  bool at_window_edge = false;  ///< optimum on the border of the window
  double peak_sharpness = 0.0;  ///< 1 - mean(score on a ring) / peak, 0 flat .. 1 sharp
  bool heading_fixed = false;   ///< true for the 2D (x, y) search
};

/// True when the segment a-b properly crosses one of the walls.
bool segmentCrossesWalls(const std::vector<MapWall>& walls, const Eigen::Vector2d& a,
                         const Eigen::Vector2d& b);

class Registrar {
 public:
  Registrar(std::shared_ptr<const GlobalMap> map, std::shared_ptr<const FastScorer> scorer,
            const RegistrationOptions& opt = RegistrationOptions());

  /// 2D search over x, y with theta fixed to `heading` [rad], around `predicted`.
  RegistrationResult register2D(const std::vector<FloorPoint>& points, const Pose2& predicted,
                                double heading, double heading_variance) const;
  /// 3D search over x, y, theta around `predicted`.
  RegistrationResult register3D(const std::vector<FloorPoint>& points,
                                const Pose2& predicted) const;
  /// Covariance from the score surface at `pose` (theta from heading_variance when fixed).
  Eigen::Matrix3d covariance(const std::vector<FloorPoint>& points, const Pose2& pose,
                             bool heading_fixed, double heading_variance) const;
  /// Peak shape at `pose`, see RegistrationResult::peak_sharpness.
  double peakSharpness(const std::vector<FloorPoint>& points, const Pose2& pose) const;

  const RegistrationOptions& options() const { return opt_; }
  const FastScorer& scorer() const { return *scorer_; }

 private:
  RegistrationResult climb(const std::vector<FloorPoint>& points, const Pose2& predicted,
                           bool fix_theta, double heading, double heading_variance) const;
  std::shared_ptr<const GlobalMap> map_;
  std::shared_ptr<const FastScorer> scorer_;
  RegistrationOptions opt_;
};

}  // namespace edgeloc
