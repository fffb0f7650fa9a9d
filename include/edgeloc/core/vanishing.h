// Vanishing points and Manhattan frames from line segments. ROS-free.
//
// Two estimators share one least-squares refinement:
//  - estimateHeading(): the thesis' heading from the central vanishing point (eq. 3, 4),
//  generalised
//    to any camera pose: the camera rotation relative to base_link at the image stamp (pan, tilt,
//    gravity) is a prior; one degree of freedom (the yaw of the Manhattan frame) is searched
//    exhaustively over hypotheses from single segments, then the full frame is refined.
//  - estimateManhattanFrame(): no prior at all (York Urban benchmark); RANSAC over segment triplets
//    with orthogonality (two segments give one vanishing direction, a third gives the second on
//    the great circle orthogonal to it), then the same refinement.
//
// The refinement minimises, over a rotation R, the robust (Huber) sum of squared distances [px]
// between each inlier segment's end points and the line from its midpoint to its vanishing point
// K R e_k, each whitened by line_noise_px * sqrt(30 px / length), plus an optional gravity prior.
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "edgeloc/core/edges.h"

namespace edgeloc {

/// A Manhattan frame seen by a camera.
struct ManhattanFrame {
  bool valid = false;
  /// Columns: the three vanishing directions in the camera frame (right-handed, unit).
  /// For estimateManhattanFrame: column 0 the most vertical (largest |y|), column 1 the one
  /// nearest the optical axis (largest |z|) of the other two, column 2 the third.
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  std::array<int, 3> support{{0, 0, 0}};  ///< inlier segments per direction
  double score = 0;                       ///< RANSAC score of the winning hypothesis
  /// Covariance of a small rotation w (R_true = exp([w]x) R, camera frame) [rad^2].
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();
  /// The three vanishing directions, same order as R, each refined on its own inliers when
  /// ManhattanFrameOptions::refine_each_direction is set (unit columns, not exactly orthogonal:
  /// real buildings and lenses are not); equal to R otherwise.
  Eigen::Matrix3d directions = Eigen::Matrix3d::Identity();
};

struct ManhattanFrameOptions {
  int ransac_iterations = 1000;  ///< hypotheses (segment triplets), > 0
  double inlier_tolerance =
      0.035;  ///< angle of a segment to its vanishing point [rad] (2 deg), > 0
  double refine_tolerance = 0.026;  ///< inlier angle during refinement [rad] (1.5 deg), > 0
  int refine_iterations = 10;       ///< Gauss-Newton iterations, >= 0
  double line_noise_px = 0.5;       ///< end-point noise of a 30 px segment [px], > 0
  unsigned seed = 1;                ///< random seed (results are reproducible)
  /// After the orthogonal refinement, refine each direction on its own inlier segments (same
  /// end-point residuals, Huber, 2 degrees of freedom each) into ManhattanFrame::directions;
  /// R stays the orthogonal frame. York Urban, tuned on the even half, held out on the odd one:
  /// docs/perception.md.
  bool refine_each_direction = true;
  /// Weight each segment's residual by its contrast as well as its length (end-point noise
  /// scaled by sqrt(contrast_ref / contrast), contrast_ref = 30 grey levels, in both the
  /// orthogonal and the per-direction refinement).
  bool weight_by_contrast = false;
  /// refine_each_direction: each direction is held to the orthogonal frame's by a prior of this
  /// standard deviation [rad], > 0 (a direction with few lines stays near the frame).
  double direction_prior_sigma = 0.05;
  /// refine_each_direction: each segment's squared angle to its vanishing point weighs as its
  /// length to this power, in [0, 3]; 3 is the end-point noise model of the orthogonal
  /// refinement (end-point noise independent of the length).
  double direction_length_exponent = 1.0;
  /// refine_each_direction: inlier angle of a segment to its direction [rad], > 0.
  double direction_tolerance = 0.0175;
  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

/// Manhattan frame without any prior orientation. valid is false when fewer than 2 segments per
/// direction on two directions support the best hypothesis.
ManhattanFrame estimateManhattanFrame(const std::vector<Segment>& segments, const Intrinsics& K,
                                      const ManhattanFrameOptions& options);

/// Refines a frame R0 (columns = vanishing directions, camera frame). When up_prior is given, the
/// residual (R e0 - up_prior) / up_prior_sigma [rad] is added (column 0 is then the vertical one).
ManhattanFrame refineManhattanFrame(const std::vector<Segment>& segments, const Intrinsics& K,
                                    const Eigen::Matrix3d& R0, double tolerance, int iterations,
                                    double line_noise_px, const Eigen::Vector3d* up_prior = nullptr,
                                    double up_prior_sigma = 0.0);

struct HeadingOptions {
  double vertical_tolerance = 0.07;  ///< vertical gating with the tf prior [rad] (4 deg), > 0
  double group_tolerance = 0.035;    ///< grouping / inlier angle after refinement [rad], > 0
  double min_horizon_angle = 0.05;   ///< lines closer than this to the horizon do not vote [rad]
  int min_supporting_lines = 8;      ///< inliers of all three groups, >= 2
  int min_horizontal_lines = 3;      ///< inliers of the two horizontal groups, >= 1
  /// Fraction of the length of the non-vertical segments that must support the frame, [0, 1].
  double min_inlier_fraction = 0.3;
  double max_heading_std = 0.035;        ///< larger standard deviations are "no heading" [rad]
  double gravity_prior_sigma = 0.017;    ///< trust in the tf gravity direction [rad], > 0
  double max_gravity_correction = 0.07;  ///< larger corrections are "no heading" [rad], > 0
  double heading_std_floor = 0.002;      ///< added to the statistical std (model error) [rad]
  double line_noise_px = 0.5;            ///< see ManhattanFrameOptions [px], > 0
  int refine_iterations = 6;             ///< >= 0
  /// The heading from the along direction refined on its own lines (the non-orthogonal final
  /// step of ManhattanFrameOptions::refine_each_direction, 1 deg gate, length-weighted, 0.05 rad
  /// prior towards the frame) instead of the orthogonal frame's. Off: the simulator's figures and
  /// the localizer were measured without it (docs/perception.md).
  bool refine_along_alone = false;
  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

/// Heading of base_link from one image.
struct HeadingEstimate {
  bool valid = false;
  std::string reason;  ///< why not valid (empty when valid)
  /// Yaw of base_link relative to the nearest Manhattan axis [rad], in (-pi/4, pi/4]: with a
  /// corridor along the map x axis it is the robot's map yaw modulo pi/2.
  double heading = 0;
  double variance = 0;       ///< of heading [rad^2]
  double camera_roll = 0;    ///< camera roll relative to gravity, about its optical axis [rad]
  double camera_pitch = 0;   ///< camera pitch relative to gravity, > 0 looking down [rad]
  int supporting_lines = 0;  ///< inlier segments of the three groups
  int vertical_lines = 0, along_lines = 0, across_lines = 0;
  double inlier_fraction = 0;  ///< see HeadingOptions::min_inlier_fraction
  /// Columns: up, along (the central vanishing direction, z > 0), across; camera frame.
  Eigen::Matrix3d R_cam_manhattan = Eigen::Matrix3d::Identity();
};

/// Heading from the segments of one image. R_base_cam rotates camera-frame vectors into
/// base_link (base_link z must be up, i.e. a gravity-aligned base; pass the rotation relative to
/// a gravity-aligned frame otherwise). The camera's roll, pitch and pan come from it, so a tilted
/// or panned camera still yields the base heading.
HeadingEstimate estimateHeading(const std::vector<Segment>& segments, const Intrinsics& K,
                                const Eigen::Matrix3d& R_base_cam, const HeadingOptions& options);

/// Camera roll and pitch [rad] (REP-103 body axes x forward = optical z, y left, z up) from the
/// up direction in the optical frame.
Eigen::Vector2d cameraRollPitchFromUp(const Eigen::Vector3d& up_cam);

/// Sign-free angle [rad] between two directions, in [0, pi/2].
double axisAngle(const Eigen::Vector3d& a, const Eigen::Vector3d& b);
/// Errors [rad] of three estimated directions (columns of est) against three true ones (columns
/// of truth): the permutation of est minimising the summed sign-free angles is used; result[k] is
/// the error of truth column k.
std::array<double, 3> manhattanFrameErrors(const Eigen::Matrix3d& est,
                                           const Eigen::Matrix3d& truth);

}  // namespace edgeloc
