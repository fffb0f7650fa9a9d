// EdgeStereoProcessor: the core object of the EdgeStereo nodelet (thesis ch. 3 and 4). From one
// rectified mono8 stereo pair and the camera pose at the image stamp it gives
//  - the left image's segments in the three Manhattan groups (vertical, along, across),
//  - the heading observation from the central vanishing point (or "no heading"),
//  - the vertical-edge stereo matches and their floor points in base_link.
// ROS-free; never throws on bad sensor input (it returns a status and a message instead).
#pragma once

#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "edgeloc/core/camera.h"
#include "edgeloc/core/edges.h"
#include "edgeloc/core/local_map.h"
#include "edgeloc/core/stereo_edges.h"
#include "edgeloc/core/vanishing.h"
#include "edgeloc/core/wall_segments.h"

namespace edgeloc {

struct EdgeStereoOptions {
  EdgeOptions edges;
  HeadingOptions heading;
  StereoMatchOptions stereo;
  /// Floor-wall junctions put on the floor (issue 17, part 1); carried in the local map only.
  WallSegmentOptions walls;
  /// Images whose grey-level standard deviation is below this are rejected as blank (lens cap,
  /// all black, saturated) [grey levels], >= 0.
  double min_image_stddev = 2.0;
  /// Throws std::invalid_argument naming the field (e.g. "EdgeOptions.min_length_px: ...").
  void validate() const;
};

enum class EdgeStereoStatus {
  kOk = 0,
  kEmptyImage,    ///< an image is empty
  kWrongType,     ///< an image is not mono8 (CV_8UC1)
  kSizeMismatch,  ///< left/right sizes differ, or differ from the StereoModel
  kBadModel,      ///< StereoModel unusable (fx, fy, baseline <= 0)
  kBadTransform,  ///< base_to_left_optical not finite or not a rotation
  kBlankImage,    ///< uniform image (all black / saturated / covered)
};
const char* toString(EdgeStereoStatus s);

/// Time of each stage [ms]: CPU time of the calling thread (what the step costs on one core,
/// independent of other load on the machine); total_wall is the wall-clock time of process().
struct EdgeStereoTimes {
  double edges_left = 0, edges_right = 0, vanishing = 0, matching = 0, total = 0;
  double walls = 0;  ///< wall segments (issue 17), included in total
  double total_wall = 0;
};

struct EdgeStereoResult {
  EdgeStereoStatus status = EdgeStereoStatus::kOk;
  std::string message;  ///< what went wrong and what to check (empty when ok)
  bool ok() const { return status == EdgeStereoStatus::kOk; }

  /// Left-image groups (for the debug image). With a valid heading they use the refined frame;
  /// without one, `vertical` uses the tf gravity prior and along/across use the best frame
  /// hypothesis, if any.
  GroupedSegments left_groups;
  std::vector<Segment> left_vertical, right_vertical;  ///< inputs of the matcher
  HeadingEstimate heading;
  std::vector<StereoMatch> matches;             ///< indices refer to left_vertical / right_vertical
  std::vector<VerticalEdgePoint> floor_points;  ///< one per match, same order
  int left_segments = 0, right_segments = 0;    ///< detected before grouping
  /// Where this pair could see vertical edges (stereo field of view between the matcher's depth
  /// limits), on the floor in base_link; not valid when the input was refused.
  ViewCone view;
  /// Floor-wall junctions on the floor in base_link (wall_segments.h); empty without along /
  /// across groups (no Manhattan frame found in the left image).
  std::vector<WallSegment> walls;
  WallSegmentStats wall_stats;  ///< what each rule did to this pair's candidates
  EdgeStereoTimes times;
};

/// The stereo field of view of a rectified pair on the floor: the left camera's optical axis
/// projected on the base_link floor plane, the horizontal half-angle both images see at the
/// nearest matched depth (the right image loses fx * baseline / min_depth columns on the left
/// side; the cone is taken symmetric, i.e. the narrower side), depths from the matcher.
ViewCone stereoViewCone(const StereoModel& model, const Eigen::Isometry3d& base_to_left_optical,
                        const StereoMatchOptions& stereo);

class EdgeStereoProcessor {
 public:
  /// Throws std::invalid_argument (options.validate()).
  explicit EdgeStereoProcessor(const EdgeStereoOptions& options);
  const EdgeStereoOptions& options() const { return options_; }

  /// left_mono8 / right_mono8: rectified images of `model`. base_to_left_optical: left optical
  /// frame -> base_link at the image stamp (maps optical coordinates into base_link), base_link
  /// z up. Never throws for bad images; see EdgeStereoResult::status.
  EdgeStereoResult process(const cv::Mat& left_mono8, const cv::Mat& right_mono8,
                           const StereoModel& model,
                           const Eigen::Isometry3d& base_to_left_optical) const;

  /// Input check alone (status kOk and an empty message when the input is usable).
  EdgeStereoStatus checkInput(const cv::Mat& left, const cv::Mat& right, const StereoModel& model,
                              const Eigen::Isometry3d& base_to_left_optical,
                              std::string* message) const;

 private:
  EdgeStereoOptions options_;
};

}  // namespace edgeloc
