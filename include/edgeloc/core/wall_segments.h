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
//  - beyond:  the floor is seen going on behind the line: a segment of the other horizontal
//             group, on the floor, starts at most beyond_max_start behind the candidate's line
//             (or crosses it), runs on at least beyond_min behind it along its normal, and
//             meets the line inside the candidate's extent (at least beyond_end_margin from its
//             ends). A wall hides the floor behind its foot, and a line on a plane wall that is
//             parallel to the floor runs along the wall, not away from it; behind a tile edge, a
//             mat's edge or a painted line the floor's other lines go on (the checkerboard's
//             other edge group). Segments of the other group with an end above the horizon are
//             not used (not on the floor).
//  - band:    (with the images) the band of the left image just beyond the line (band_near_px
//             to band_far_px from it, towards the horizon) is matched into the right image under
//             two hypotheses: a vertical surface standing on the line (the wall: its disparity
//             stays near the line's going up) and the floor receding behind it (for a level
//             camera its disparity falls by baseline / camera height px per row); refused when
//             the floor fits better by band_margin and explains the band (its SAD within
//             band_max_fit x 2 x the band's mean horizontal gradient, what image noise alone
//             gives: a person or an object in front fits neither). No verdict (kept) when the band
//             has too little texture along the rows or the hypotheses are too close.
//  - behind:  a candidate not confirmed by stereo (any candidate with behind_checked) whose floor
//             line lies behind another candidate (one that passed the rules above) of the same
//             direction by at most behind_max along that one's normal, overlapping it along the
//             line, is taken for the upper edge of a baseboard (seen from above, a line at height
//             z lands z / (camera height - z) of its range behind the wall) and refused. The
//             stereo check does not clear a baseboard top at range: 8 cm behind the wall at 2.5 m
//             is 1 px of disparity, under stereo_tolerance_px.
#pragma once

#include <Eigen/Geometry>
#include <opencv2/core.hpp>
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
  /// behind rule: also for lines the stereo check confirmed.
  bool behind_checked = true;
  /// beyond rule: refuse a candidate behind which a floor line of the other horizontal group
  /// runs on by at least this along its normal [m], >= 0 (0: no such rule).
  double beyond_min = 0.1;
  /// beyond rule: that line's near end lies at most this behind the candidate's line (or in
  /// front of it: it crosses) [m], >= 0. A wall hides everything behind its foot up to the
  /// horizon, so a floor line there at any distance contradicts it; the bound keeps out the
  /// floor projections of lines high on the wall (shelves, boards: h / (h - z) of their range).
  double beyond_max_start = 0.25;
  /// beyond rule: where it meets the candidate is at least this inside the candidate's floor
  /// extent [m], >= 0 (a corner's other wall, a door jamb's floor line start at the ends).
  double beyond_end_margin = 0.05;
  /// band rule: on (when the images are given) / off.
  bool band_check = true;
  double band_near_px = 3.0;  ///< band from this far beyond the line [px], >= 0
  double band_far_px = 20.0;  ///< to this far [px], > band_near_px
  double band_step_px = 2.0;  ///< sampling step along the line [px], > 0
  int band_min_pixels = 60;   ///< fewer band pixels in both images: no verdict, >= 1
  /// Mean |horizontal grey gradient| in the band below this: no verdict [grey levels / px], >= 0.
  double band_min_texture = 0.5;
  /// Mean disparity difference of the hypotheses below this: no verdict [px], >= 0.
  double band_min_separation_px = 0.8;
  /// Refuse when SAD(floor) * (1 + band_margin) < SAD(wall), >= 0.
  double band_margin = 0.1;
  /// Refuse only when SAD(floor) <= band_max_fit * 2 * mean |horizontal gradient|, > 0.
  double band_max_fit = 2.0;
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
  int candidates = 0;   ///< along + across segments looked at
  int weak = 0;         ///< refused: shorter than min_length_px or weaker than min_contrast
  int horizon = 0;      ///< refused: an end point not below the horizon
  int range = 0;        ///< refused: nothing within [min_range, max_range]
  int length = 0;       ///< refused: clipped floor segment shorter than min_length
  int stereo = 0;       ///< refused: right image disagrees with the floor depth
  int unchecked = 0;    ///< refused by require_stereo (too close to horizontal to check)
  int beyond = 0;       ///< refused: a floor line of the other group runs on behind it
  int band = 0;         ///< refused: the band beyond the line matches as floor, not as a wall
  int band_unsure = 0;  ///< band rule gave no verdict (kept): no texture, hypotheses too close
  int behind = 0;       ///< refused: behind another candidate (baseboard top)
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

/// The rectified mono8 images of the pair (for the band rule). Shallow cv::Mat headers.
struct WallImages {
  cv::Mat left, right;
};

/// The wall segments of one stereo pair. left_groups: the left image's Manhattan groups (along and
/// across are used); right_segments: every segment detected in the right image; model: the
/// rectified pair; base_to_left_optical as for floorPointOfPixel. `stats` (optional) gets the
/// counts of this call added. `images` (optional, mono8, the same size as the
/// model's): without them the band rule is not applied.
std::vector<WallSegment> extractWallSegments(const GroupedSegments& left_groups,
                                             const std::vector<Segment>& right_segments,
                                             const StereoModel& model,
                                             const Eigen::Isometry3d& base_to_left_optical,
                                             const WallSegmentOptions& options,
                                             WallSegmentStats* stats = nullptr,
                                             const WallImages* images = nullptr);

}  // namespace edgeloc
