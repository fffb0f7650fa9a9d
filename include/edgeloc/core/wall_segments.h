// Wall observations from the floor-wall junction (issue 17, part 1; thesis Fig. 24): the
// horizontal segments of the left image (the along and across Manhattan groups) that lie where a
// wall meets the floor, put on the floor plane z = 0 of base_link by intersecting the viewing
// rays of their end points with it, from the camera's pose in base_link alone (its height and
// tilt; no matching needed). ROS-free.
//
// A candidate is refused, in this order (each rule is counted in WallSegmentStats):
//  - horizon: a ray of an end point does not point below the horizon by min_depression;
//  - range:   no part of its floor line lies within [min_range, max_range] of the camera (the
//             rest is clipped to that band: a baseboard along the corridor runs to the vanishing
//             point);
//  - length:  the clipped floor segment is shorter than min_length (floor tile edges are broken
//             at every tile by the checkerboard's alternating contrast);
//  - stereo:  an oblique line (at least stereo_min_angle from the image rows) must have a right-
//             image segment at the disparity the floor predicts (within stereo_tolerance_px at the
//             rows they share): a baseboard top, a door's lower edge or a shelf's lower edge is
//             above the floor and nearer than the floor puts it. A line closer to horizontal
//             cannot be checked this way (a row shift does not move it); it passes unchecked
//             unless require_stereo.
//  - behind:  a candidate not confirmed by stereo whose floor line lies behind another candidate
//             (one that passed the rules above) of the same direction by at most behind_max along
//             that one's normal, overlapping it along the line, is taken for the upper edge of a
//             baseboard (seen from above, a line at height z lands z / (camera height - z) of its
//             range behind the wall) and refused.
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "edgeloc/core/camera.h"
#include "edgeloc/core/edges.h"
#include "edgeloc/core/local_map.h"

namespace edgeloc {

struct WallSegmentOptions {
  bool enabled = true;  ///< false: no wall segments at all
  double min_depression =
      0.02;                     ///< end-point rays must point this far below the horizon [rad], > 0
  double min_range = 0.5;       ///< floor band kept, horizontal range from the camera [m], >= 0
  double max_range = 4.0;       ///< [m], > min_range
  double min_length = 0.4;      ///< shorter clipped floor segments are refused [m], >= 0
  double min_length_px = 25.0;  ///< shorter image segments are refused [px], >= 0
  double min_contrast = 8.0;    ///< weaker segments are refused [grey levels], >= 0
  /// Lines at least this far from the image rows are checked against the right image [rad], in
  /// (0, pi/2].
  double stereo_min_angle = 0.17;
  double stereo_tolerance_px = 1.5;     ///< |measured - floor disparity| allowed [px], > 0
  double stereo_max_angle_diff = 0.05;  ///< left/right line orientation difference [rad], > 0
  double stereo_min_overlap_px = 10.0;  ///< rows the left and right segments share [px], > 0
  bool require_stereo = false;          ///< true: refuse lines the stereo check cannot judge
  /// Refuse unchecked lines lying behind another candidate of the same direction by at most this
  /// along its normal [m], >= 0 (0: no such rule).
  double behind_max = 0.3;
  double pixel_noise_px = 0.5;  ///< std of a fitted line across itself [px], > 0
  double tilt_sigma = 0.003;    ///< std of the camera's tilt (tf, pan-tilt unit) [rad], >= 0
  double height_sigma = 0.003;  ///< std of the camera's height above the floor [m], >= 0
  /// std of an end point along the line [m], >= 0: segments end where the detector breaks them,
  /// at occluders or at the image border, not where the wall ends.
  double end_sigma = 0.15;
  /// Throws std::invalid_argument naming the field ("WallSegmentOptions.max_range: ...").
  void validate() const;
};

/// What each rule did to one image's candidates (the along and across segments).
struct WallSegmentStats {
  int candidates = 0;  ///< along + across segments looked at
  int weak = 0;        ///< refused: shorter than min_length_px or weaker than min_contrast
  int horizon = 0;     ///< refused: an end point not below the horizon
  int range = 0;       ///< refused: nothing within [min_range, max_range]
  int length = 0;      ///< refused: clipped floor segment shorter than min_length
  int stereo = 0;      ///< refused: right image disagrees with the floor depth
  int unchecked = 0;   ///< refused by require_stereo (too close to horizontal to check)
  int behind = 0;      ///< refused: behind another candidate (baseboard top)
  int accepted = 0;
  int accepted_checked = 0;  ///< of the accepted, confirmed by the right image
  WallSegmentStats& operator+=(const WallSegmentStats& o);
};

/// The floor point (z = 0 of base_link) [m] of the left-image pixel (u, v): the viewing ray
/// through `base_to_left_optical` (maps optical coordinates into base_link) intersected with the
/// floor. False (and *p untouched) when the ray does not point below the horizon by at least
/// min_depression [rad].
bool floorPointOfPixel(const Intrinsics& K, const Eigen::Isometry3d& base_to_left_optical, double u,
                       double v, double min_depression, Eigen::Vector2d* p);

/// The wall segments of one stereo pair. left_groups: the left image's Manhattan groups (along and
/// across are used); right_segments: every segment detected in the right image; model: the
/// rectified pair; base_to_left_optical as for floorPointOfPixel. `stats` (optional) gets the
/// counts of this call added.
std::vector<WallSegment> extractWallSegments(const GroupedSegments& left_groups,
                                             const std::vector<Segment>& right_segments,
                                             const StereoModel& model,
                                             const Eigen::Isometry3d& base_to_left_optical,
                                             const WallSegmentOptions& options,
                                             WallSegmentStats* stats = nullptr);

}  // namespace edgeloc
