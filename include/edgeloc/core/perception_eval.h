// Scores the stereo's local edge maps against the world's true vertical edges (issue 4): which
// true edges the left camera sees at an image stamp, a one-to-one matching of the local map's
// points to them within a gate, and precision, recall and position error against range, per frame
// and accumulated over a run. ROS-free.
//
// Visibility of a true edge (a vertical line standing on the floor point e, map frame):
//  - in front of the cameras and inside the stereo pair's horizontal field of view: the point of
//    the edge at the left optical centre's height projects to a column in
//    [fov_margin_px, width - 1 - fov_margin_px] of the rectified left image (P of the camera_info)
//    and, with a baseline > 0, of the right image too (u_right = u_left - fx baseline / depth):
//    an edge only one camera sees cannot be triangulated;
//  - not hidden: the floor segment from the optical centre to e, shortened at e by
//    occlusion_margin (the edge stands on a wall face), crosses no wall of the map;
//  - range = horizontal distance from the optical centre to e.
// A point is correct (precision) when it is matched to a visible true edge at any range, or to an
// optional edge (a "don't care" truth such as an unmapped piece of furniture's corner). Recall
// counts only the visible true edges with range in [min_range, max_range].
#pragma once

#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "edgeloc/core/camera.h"
#include "edgeloc/core/geometry.h"
#include "edgeloc/core/global_map.h"
#include "edgeloc/core/local_map.h"

namespace edgeloc {

struct World;

struct PerceptionEvalOptions {
  double match_gate = 0.10;        ///< a point and a true edge farther apart never match [m], > 0
  double min_range = 1.0;          ///< recall band, horizontal range from the camera [m], >= 0
  double max_range = 4.0;          ///< [m], > min_range
  double fov_margin_px = 2.0;      ///< an edge must project this far inside the image [px], >= 0
  double occlusion_margin = 0.03;  ///< sight line shortened by this at the edge [m], >= 0
  /// Range band of the median error the issue asks for ("at 2 m") [m], band_min < band_max.
  double band_min = 1.75;
  double band_max = 2.25;
  /// A visible edge with another visible true edge nearer than this is "crowded" (a door
  /// frame's trim corners, a door panel beside its frame); recall is also reported for the
  /// others ("isolated"), a diagnostic of what the stereo can separate [m], >= 0.
  double isolation_distance = 0.12;
  /// Throws std::invalid_argument naming the field ("PerceptionEvalOptions.match_gate: ...").
  void validate() const;
};

/// The truth a run is scored against, in the map frame.
struct PerceptionTruth {
  GlobalMap map;  ///< true vertical edges (precision and recall) and walls (occlusion)
  /// Edges that make a point correct but are not required for recall (e.g. corners of furniture
  /// that is in the world but not on the plan; a chair's legs are not its box corners).
  std::vector<Eigen::Vector2d> optional_edges;
};

/// The true edges of a world: deriveGlobalMap(world) without any survey perturbation; with
/// `unmapped_optional`, the footprint corners of the world's unmapped objects become optional
/// edges (their walls do not occlude: a chair or a low shelf does not hide a door frame).
PerceptionTruth perceptionTruthFromWorld(const World& world, bool unmapped_optional = true);

/// Where the left camera was at one image stamp.
struct PerceptionView {
  double stamp = 0.0;                                                      ///< image time [s]
  Pose2 map_to_base;                                                       ///< true base pose (map)
  Eigen::Isometry3d base_to_left_optical = Eigen::Isometry3d::Identity();  ///< maps optical -> base
  CameraInfo left;  ///< the rectified left camera (P, width)
  /// Stereo baseline [m] (the right camera at +x of the left optical frame); 0: left view only.
  double baseline = 0.0;
};

/// One point matched to one true edge.
struct PerceptionMatch {
  int point = -1;      ///< index into the frame's points
  int edge = -1;       ///< index into PerceptionTruth::map.edges, or -1 - i for optional_edges[i]
  double error = 0.0;  ///< distance point - edge [m]
  double range = 0.0;  ///< horizontal range of the edge from the camera [m]
  /// Signed error along the sight line: range of the point - range of the edge [m] (> 0: the
  /// point is too far; a disparity bias shows here).
  double range_error = 0.0;
};

struct PerceptionFrameResult {
  double stamp = 0.0;
  int points = 0;           ///< points in the local map
  int matched_points = 0;   ///< points matched to a visible or optional true edge
  int visible_edges = 0;    ///< visible true edges in the recall band
  int matched_visible = 0;  ///< of those, matched to a point
  std::vector<PerceptionMatch> matches;
  std::vector<int> false_points;            ///< indices of unmatched points
  std::vector<int> visible_edge_indices;    ///< the recall band's edges (indices into map.edges)
  std::vector<double> visible_edge_ranges;  ///< their ranges [m], same order
  /// Same order: no other visible true edge within isolation_distance.
  std::vector<char> visible_edge_isolated;
  std::vector<int> missed_edges;            ///< visible edges in the band without a point
  std::vector<Eigen::Vector2d> points_map;  ///< the points moved into the map with the true pose
  double precision() const { return points ? double(matched_points) / points : 1.0; }
  double recall() const { return visible_edges ? double(matched_visible) / visible_edges : 1.0; }
};

/// Visibility of every true edge from a view: for each edge of truth.map.edges its range [m], or a
/// negative value when it is not visible (outside the field of view, behind the camera, hidden).
std::vector<double> visibleEdgeRanges(const PerceptionTruth& truth, const PerceptionView& view,
                                      const PerceptionEvalOptions& options);

/// Scores one local map (points in base_link at view.stamp). One-to-one matching, nearest pairs
/// first, within match_gate; candidates are the visible true edges (any range) and the optional
/// edges. Throws std::invalid_argument for bad options or a camera without P / width.
PerceptionFrameResult evaluatePerceptionFrame(const PerceptionTruth& truth,
                                              const PerceptionView& view,
                                              const std::vector<Eigen::Vector2d>& points_base,
                                              const PerceptionEvalOptions& options);

/// A run's figures, accumulated frame by frame.
class PerceptionScore {
 public:
  explicit PerceptionScore(const PerceptionEvalOptions& options = {});
  void add(const PerceptionFrameResult& frame);

  int frames() const { return frames_; }
  long points() const { return points_; }
  long matchedPoints() const { return matched_points_; }
  long visibleEdges() const { return visible_; }
  long matchedVisible() const { return matched_visible_; }
  double precision() const;  ///< matched points / points (1 when there are no points)
  double recall() const;     ///< matched visible edges / visible edges (1 when none)
  /// Recall of the visible edges with no other visible true edge within isolation_distance.
  double recallIsolated() const;
  long isolatedVisibleEdges() const { return isolated_visible_; }
  /// Median position error of all matches [m] (NaN without matches).
  double medianError() const;
  /// Median error of the matches whose edge range lies in [lo, hi] [m] (NaN without matches),
  /// and how many there were.
  double medianErrorInRange(double lo, double hi, long* count = nullptr) const;
  /// In the options' band [band_min, band_max].
  double medianErrorInBand(long* count = nullptr) const;
  /// Median signed range error (PerceptionMatch::range_error) of the matches whose edge range
  /// lies in [lo, hi] [m] (NaN without matches).
  double medianRangeErrorInRange(double lo, double hi) const;
  /// Recall of the visible edges whose range lies in [lo, hi] (NaN when there are none).
  double recallInRange(double lo, double hi) const;
  /// (range, error) of every match.
  const std::vector<std::pair<double, double>>& errors() const { return errors_; }

 private:
  PerceptionEvalOptions o_;
  int frames_ = 0;
  long points_ = 0, matched_points_ = 0, visible_ = 0, matched_visible_ = 0;
  long isolated_visible_ = 0, isolated_matched_ = 0;
  std::vector<std::pair<double, double>> errors_;        ///< (range, error) per match
  std::vector<std::pair<double, double>> range_errors_;  ///< (range, range_error) per match
  std::vector<std::pair<double, bool>> visible_ranges_;  ///< (range, matched) per visible edge
};

/// The image contrast of a true vertical edge (issue 15, item 4: is a missed edge a weak one?).
/// The edge's vertical line from z_min to z_max (map frame, height above the floor) is projected
/// into the left image in steps of z_step; at each projected point inside the image the grey
/// levels at +-offset_px across the column (bilinear) give one |step|, as the edge detector's
/// contrast samples do (EdgeOptions::contrast_offset_px). The edge's contrast is the largest
/// median |step| over any run of window_m of the line (the stereo keeps edges of >= 0.3 m of
/// height support), so a 0.6 m cabinet corner below a wall of the same shade counts by its lit
/// part. Ground truth only: whatever is in front of the edge in the image (a person) is measured.
struct EdgeContrastOptions {
  double offset_px = 2.0;  ///< distance of the samples from the projected column [px], > 0
  double z_min = 0.0;      ///< lowest point of the line [m]
  double z_max = 2.5;      ///< highest (the ceiling, or the tallest edge) [m], > z_min
  double z_step = 0.02;    ///< [m], > 0
  double window_m = 0.3;   ///< [m], >= z_step
  /// Throws std::invalid_argument naming the field ("EdgeContrastOptions.offset_px: ...").
  void validate() const;
};

/// Contrast [grey levels] of the true edge at map point `edge` in the rectified left image
/// `left_mono8` (CV_8UC1, the view's camera), or -1 when less than one window of the line is in
/// front of the camera and inside the image (with offset_px of margin). Throws
/// std::invalid_argument for bad options, a camera without P / width, or an image that is not
/// CV_8UC1.
double trueEdgeImageContrast(const cv::Mat& left_mono8, const PerceptionView& view,
                             const Eigen::Vector2d& edge, const EdgeContrastOptions& options = {});

// ---------------------------------------------------------------------------------------------
// Wall segments (issue 17, part 1) against the true wall faces (PerceptionTruth::map.walls: every
// visible face of the world's outline, door frames and panels included). Each segment, moved into
// the map with the true pose, is compared with the faces parallel to it (within max_angle) that
// it overlaps along their line; the nearest one along its normal is its face. The error is the
// signed distance of the segment's middle from that face's line, along the face normal that
// points away from the camera (> 0: the segment lies behind the face, as a baseboard top would;
// a baseboard's foot is `depth` in front of it, < 0). The range is the horizontal distance from
// the left optical centre to the segment's middle.
struct WallEvalOptions {
  double gate = 0.05;         ///< correct: |error| within this [m], > 0
  double search_gate = 0.30;  ///< a face farther than this is no face of the segment [m], >= gate
  double max_angle = 0.1;     ///< segment and face directions differ by at most this [rad], > 0
  double min_overlap = 0.0;   ///< the overlap along the face must exceed this [m], >= 0
  double band_min = 1.75;     ///< band of the median error "at 2 m" [m], < band_max
  double band_max = 2.25;
  /// Throws std::invalid_argument naming the field ("WallEvalOptions.gate: ...").
  void validate() const;
};

struct WallSegmentMatch {
  int segment = -1;      ///< index into the frame's segments
  int wall = -1;         ///< index into truth.map.walls, -1: no face within search_gate
  double error = 0.0;    ///< signed, see above [m] (0 without a face)
  double range = 0.0;    ///< [m]
  double overlap = 0.0;  ///< along the face [m]
  bool correct = false;  ///< |error| <= gate
};

struct WallFrameResult {
  double stamp = 0.0;
  int segments = 0;
  int correct = 0;
  std::vector<WallSegmentMatch> matches;  ///< one per segment, same order
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> segments_map;  ///< a, b in the map
  double precision() const { return segments ? double(correct) / segments : 1.0; }
};

/// Scores one image's wall segments (base_link at view.stamp). Throws std::invalid_argument for
/// bad options or a camera without P / width.
WallFrameResult evaluateWallFrame(const PerceptionTruth& truth, const PerceptionView& view,
                                  const std::vector<WallSegment>& walls_base,
                                  const WallEvalOptions& options);

/// A run's wall figures, accumulated frame by frame.
class WallScore {
 public:
  explicit WallScore(const WallEvalOptions& options = {});
  void add(const WallFrameResult& frame);
  int frames() const { return frames_; }
  long segments() const { return long(all_.size()); }
  long correct() const;
  double precision() const;  ///< correct / segments (NaN without segments)
  /// Of the segments whose range lies in [lo, hi] [m]; *count gets their number.
  double precisionInRange(double lo, double hi, long* count = nullptr) const;
  /// Median |error| of the segments with a face (within search_gate) and range in [lo, hi] [m]
  /// (NaN when none); *count gets their number.
  double medianAbsErrorInRange(double lo, double hi, long* count = nullptr) const;
  /// Median signed error, same selection [m].
  double medianErrorInRange(double lo, double hi) const;
  const WallEvalOptions& options() const { return o_; }
  const std::vector<WallSegmentMatch>& matches() const { return all_; }

 private:
  WallEvalOptions o_;
  int frames_ = 0;
  std::vector<WallSegmentMatch> all_;
};

}  // namespace edgeloc
