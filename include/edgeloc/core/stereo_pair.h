// The edge-stereo step on one pair of image files (tool edge_stereo_pair): images read from disk
// and converted to mono8 with the same encodings and refusals as the nodelet's seam, the two
// camera_info YAML files turned into a StereoModel, the pair rectified when the calibration says
// it is raw, a fixed camera pose in place of tf, and the result as JSON. ROS-free.
#pragma once

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <string>

#include "edgeloc/core/camera.h"
#include "edgeloc/core/edge_stereo.h"

namespace edgeloc {

/// Whether the images still need rectification.
enum class RectifyMode {
  kAuto,       ///< rectify when the camera_info has distortion, R != I or P[:, :3] != K
  kRectified,  ///< the images are already rectified (image_rect): use P only
  kRaw,        ///< always rectify with K, D, R, P
};
const char* toString(RectifyMode m);
/// "auto", "rectified", "raw"; throws std::invalid_argument for anything else.
RectifyMode rectifyModeFromString(const std::string& s);

struct StereoPairOptions {
  EdgeStereoOptions edge_stereo;  ///< the nodelet's options (launch/params/edge_stereo.yaml)
  RectifyMode rectify = RectifyMode::kAuto;
  /// The left optical centre's height above the floor [m], >= 0, and the camera's tilt (pitch,
  /// > 0 looking down) [rad], |tilt| < pi/2: the pose tf would give, for a camera with no roll
  /// whose optical axis is base_link x. They set the gravity prior of the heading and the floor
  /// points' heights; ranges and bearings do not depend on the height.
  double camera_height = 1.0;
  double camera_tilt = 0.0;
  double camera_roll = 0.0;  ///< about the optical axis, REP-103 body roll [rad], |roll| < pi/2
  /// Take tilt and roll from the left image instead (gravityFromImage): for a camera whose pose
  /// nobody measured.
  bool gravity_from_image = false;
  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

/// base_link -> left optical frame transform of StereoPairOptions (maps optical coordinates
/// into base_link): camera at `height` looking along base_link x, pitched down by `tilt` and
/// rolled by `roll` (REP-103 body angles of the camera, as cameraRollPitchFromUp() returns them).
Eigen::Isometry3d levelCameraPose(double height, double tilt, double roll = 0.0);

/// The camera's tilt and roll relative to gravity from one rectified image: the most vertical
/// direction of its Manhattan frame without prior (estimateManhattanFrame), taken as up. False
/// with *why set when no frame is found or its vertical is more than 30 deg from the image's.
bool gravityFromImage(const cv::Mat& mono8, const StereoModel& model, const EdgeOptions& edges,
                      double* tilt, double* roll, std::string* why);

/// Reads an image file as mono8. Accepted: 8-bit grey (as it is), 8-bit BGR / BGRA (converted to
/// grey), 16-bit grey (scaled by 255 / 65535), the encodings the nodelet converts. Returns an
/// empty Mat and sets *error (naming `side` and the file, saying what to check) for a missing or
/// unreadable file and for other types (float depth maps, 2-channel or 16-bit colour images).
cv::Mat loadMono8Image(const std::string& path, const std::string& side, std::string* error);

/// True when `info` describes a raw image (distortion, a rectification rotation other than
/// identity, or P[:, :3] different from K): its image must be rectified before stereo.
bool needsRectification(const CameraInfo& info);

/// A calibrated stereo pair ready for EdgeStereoProcessor.
struct StereoPair {
  cv::Mat left, right;  ///< rectified mono8
  StereoModel model;
  bool rectified_here = false;  ///< true when prepareStereoPair() rectified the images
  double rectify_ms = 0;        ///< CPU time of the rectification [ms] (maps and remap)
};

/// Checks the images against their camera_info (size, calibration, a rectified pair) and rectifies
/// them when `mode` asks for it. Returns an empty string on success, else the reason, worded as
/// the nodelet's (names the side and what to check).
std::string prepareStereoPair(const cv::Mat& left_mono8, const CameraInfo& left_info,
                              const cv::Mat& right_mono8, const CameraInfo& right_info,
                              RectifyMode mode, StereoPair* out);

/// Number of vertical edges that match when left and right are exchanged: a pair given the wrong
/// way round matches next to nothing as given and about as much as a right pair this way.
/// Costs one more matching pass (about 0.05 ms).
int swappedMatchCount(const EdgeStereoResult& r, const StereoModel& model,
                      const StereoMatchOptions& options);

/// One vertical edge of the JSON output (docs/perception.md, "edge_stereo_pair").
struct PairEdge {
  double x_px = 0;         ///< column in the left rectified image at the middle of its rows
  double y_top_px = 0;     ///< rows of the matched part [px], y_top_px < y_bottom_px
  double y_bottom_px = 0;  ///<
  double disparity_px = 0;
  double range_m = 0;       ///< horizontal distance from the left optical centre [m]
  double bearing_rad = 0;   ///< about the vertical, from the optical axis, > 0 to the left [rad]
  double contrast = 0;      ///< left segment's contrast [grey levels]
  int contrast_sign = 0;    ///< see Segment::contrast_sign
  double depth_m = 0;       ///< optical z of the middle point [m]
  double x_m = 0, y_m = 0;  ///< floor point in base_link [m]
  double z_bottom_m = 0, z_top_m = 0;  ///< heights of the ends in base_link [m]
  double sigma_m = 0;                  ///< sqrt of the larger eigenvalue of the xy covariance
  double score = 0;                    ///< 0..10 (eq. 2)
};

/// The edges of a result, in match order.
std::vector<PairEdge> pairEdges(const EdgeStereoResult& r, const Eigen::Isometry3d& base_T_cam);

/// The JSON object printed by edge_stereo_pair --json (one line; keys in docs/perception.md).
std::string edgeStereoPairJson(const EdgeStereoResult& r, const StereoPair& pair,
                               const Eigen::Isometry3d& base_T_cam);

}  // namespace edgeloc
