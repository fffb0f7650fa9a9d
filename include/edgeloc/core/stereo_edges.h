// Stereo on vertical edges only (thesis ch. 4) and their floor points (the local edge map's
// input, eq. 2). ROS-free.
//
// Matching, on a rectified pair: a left vertical segment's end points bound the rows of its match
// (row overlap, and one end on the same row), and the nearest depth (min_depth) bounds its
// disparity (the search also covers depths beyond max_depth, so that a far edge is not matched to a
// wrong neighbour inside the range; matches outside [min_depth, max_depth] are dropped after the
// uniqueness tests); candidates must have a similar image orientation, a similar contrast and the
// same contrast sign. Each candidate gets a cost
//   angle_diff / max_angle_diff + contrast_diff / max_contrast_diff + (1 - overlap_fraction);
// candidates are all right segments that pass the geometric gates (sign, rows, overlap,
// orientation, disparity); the best one is accepted only when its contrast passes
// max_contrast_diff and the second best costs at least ambiguity_margin more,
// and only when no other left segment chose the same right segment (both are dropped otherwise).
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "edgeloc/core/camera.h"
#include "edgeloc/core/edges.h"

namespace edgeloc {

struct StereoMatchOptions {
  double min_depth = 1.0;         ///< [m], > 0
  double max_depth = 4.0;         ///< [m], > min_depth
  double max_angle_diff = 0.035;  ///< image orientation difference [rad] (2 deg), > 0
  /// |c_left - c_right| / max(c_left, c_right) must not exceed this, in (0, 1].
  double max_contrast_diff = 0.4;
  double min_overlap_fraction = 0.5;  ///< row overlap / shorter segment, (0, 1]
  double min_overlap_px = 15.0;       ///< row overlap [px], > 0
  /// Shorter left or right segments are not matched [px], > 0. A 1 m tall edge at 4 m is
  /// f / 4 px long (125 px at f = 500 px); short vertical segments are mostly far, repetitive
  /// edges near the vanishing point, which give wrong matches.
  double min_segment_px = 40.0;
  /// Left segments of weaker contrast are not matched [grey levels], >= 0 (they still count as
  /// right-image candidates). The edge detector's own threshold serves the vanishing point,
  /// which wants every line; stereo wants edges that stand out from texture.
  double min_contrast = 0.0;
  /// At least one end of the two segments must lie on the same row within this [px], >= 0: an
  /// edge ends where the object (floor, door top, image border) ends, which is the same row in a
  /// rectified pair; an occluder may move one end, rarely both.
  double max_end_row_diff_px = 6.0;
  /// Matches whose 3D vertical extent is shorter are dropped [m], >= 0: door frames, pillars and
  /// corners are tall; short matched pieces are mostly far repetitive texture matched wrongly.
  double min_height_span = 0.3;
  double ambiguity_margin = 0.3;  ///< cost gap to the second candidate, >= 0
  /// Floor points of one stereo pair that are disjoint in height (pieces of an edge split by an
  /// occluder) and whose difference is within this many sigma of their summed covariances are
  /// one edge (mergeEdgePieces), >= 0; 0 = no merging.
  double merge_sigma = 3.0;
  /// People's limbs (dropLimbPairs): two floor points of opposite contrast sign whose
  /// horizontal distance lies in [limb_min_width, limb_max_width], both shorter than
  /// limb_max_height and side by side in height, are a thin short bar (a leg or an arm: 0.08 to
  /// 0.15 m wide, under 0.9 m) rather than a building's edge (door frames, pillars, cabinets and
  /// boards are taller or wider); both are dropped. limb_max_width 0 disables the rule [m].
  double limb_max_width = 0.25;
  double limb_min_width = 0.06;  ///< [m], >= 0, < limb_max_width when enabled
  double limb_max_height = 0.9;  ///< [m], > 0
  double pixel_noise_px = 0.3;   ///< std of a fitted edge's column [px], > 0
  /// Floor-point score, a Gaussian in the missing height support:
  /// score = 10 exp(-0.5 (max(0, score_full_height - height_span) / score_height_sigma)^2).
  double score_full_height = 1.0;   ///< height span that scores 10 [m], > 0
  double score_height_sigma = 0.4;  ///< [m], > 0
  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

/// One matched vertical edge.
struct StereoMatch {
  int left = -1, right = -1;                      ///< indices into the left / right segment vectors
  double disparity = 0;                           ///< at the middle of the row overlap [px]
  double v_top = 0, v_bottom = 0;                 ///< row overlap [px]
  Eigen::Vector3d top = Eigen::Vector3d::Zero();  ///< left optical frame [m]
  Eigen::Vector3d bottom = Eigen::Vector3d::Zero();          ///< left optical frame [m]
  Eigen::Vector3d mid = Eigen::Vector3d::Zero();             ///< left optical frame [m]
  Eigen::Matrix3d mid_covariance = Eigen::Matrix3d::Zero();  ///< of mid [m^2]
  double cost = 0;
};

/// A vertical edge on the floor plane of base_link.
struct VerticalEdgePoint {
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();          ///< base_link x, y [m]
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();  ///< of xy [m^2]
  double contrast = 0;                                   ///< left segment's contrast [grey levels]
  int contrast_sign = 0;                                 ///< see Segment::contrast_sign
  double length_px = 0;                                  ///< left segment length [px]
  double height_span = 0;          ///< z extent of the matched part in base_link [m]
  double z_bottom = 0, z_top = 0;  ///< base_link z of the ends [m]
  double depth = 0;                ///< optical z of the mid point [m]
  double score = 0;                ///< 0..10, see StereoMatchOptions
};

/// Matches left to right vertical segments (rectified pair of `model`).
std::vector<StereoMatch> matchVerticalSegments(const std::vector<Segment>& left,
                                               const std::vector<Segment>& right,
                                               const StereoModel& model,
                                               const StereoMatchOptions& options);

/// Floor points of the matches; base_to_left_optical maps left optical coordinates into base_link.
std::vector<VerticalEdgePoint> floorPoints(const std::vector<StereoMatch>& matches,
                                           const std::vector<Segment>& left,
                                           const Eigen::Isometry3d& base_to_left_optical,
                                           const StereoMatchOptions& options);

/// One point per vertical edge: an edge broken into pieces (a door edge split at its handle, an
/// edge partly hidden by a person's leg) gives one match per piece, all at the same place. Points
/// disjoint in height (overlap at most 5 cm) and within merge_sigma of their summed covariances
/// (squared Mahalanobis distance <= merge_sigma^2) are merged, longest height span first:
/// position and covariance information-weighted, z range the union, score recomputed from the
/// merged height span. The kept match takes the union of the rows and 3D ends; `matches` and
/// `points` stay parallel (merged-away entries leave both).
void mergeEdgePieces(std::vector<StereoMatch>* matches, std::vector<VerticalEdgePoint>* points,
                     const StereoMatchOptions& options);

/// Drops the thin short bars of StereoMatchOptions::limb_max_width (a pair of points of opposite
/// contrast sign, limb_min_width to limb_max_width apart, both under limb_max_height, whose
/// height ranges overlap by at least half the shorter one); nothing when limb_max_width is 0.
/// `matches` and `points` stay parallel. Returns the number of points dropped.
int dropLimbPairs(std::vector<StereoMatch>* matches, std::vector<VerticalEdgePoint>* points,
                  const StereoMatchOptions& options);

}  // namespace edgeloc
