// Line segments of a grey image and their Manhattan groups (thesis ch. 3: vertical lines,
// horizontal lines along the corridor, horizontal lines across the view). ROS-free.
//
// Pixel conventions: 0-based pixel centres, u right, v down. Camera frame: the OpenCV / REP-103
// optical frame (x right, y down, z forward).
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace edgeloc {

/// Line segment detectors that can be selected (docs/perception.md compares them).
enum class LineDetector {
  kFld,      ///< cv::ximgproc::FastLineDetector (Canny + incremental line fits)
  kLsd,      ///< cv::LineSegmentDetector (LSD, von Gioi et al.)
  kEdLines,  ///< cv::ximgproc::EdgeDrawing (EDLines)
  kCanny,    ///< the thesis: Gaussian smoothing, Canny, chains split and fitted by orthogonal
             ///< regression
};
const char* toString(LineDetector d);
/// "fld", "lsd", "edlines", "canny"; throws std::invalid_argument for anything else.
LineDetector lineDetectorFromString(const std::string& name);

/// Pinhole intrinsics of an undistorted (rectified) image.
struct Intrinsics {
  double fx = 0, fy = 0, cx = 0, cy = 0;  ///< [px]
  /// Unit viewing ray of pixel (u, v) in the camera frame.
  Eigen::Vector3d ray(double u, double v) const;
  /// Homogeneous pixel of a direction d in the camera frame (w = 0 for a point at infinity).
  Eigen::Vector3d project(const Eigen::Vector3d& d) const;
};

/// One line segment with its photometric description.
struct Segment {
  /// End points [px], oriented so that p2 - p1 points down the image (dv > 0, or du > 0 when
  /// dv == 0). The orientation does not depend on the image content, so left and right images of
  /// a stereo pair give the same orientation to the same edge.
  Eigen::Vector2d p1 = Eigen::Vector2d::Zero(), p2 = Eigen::Vector2d::Zero();
  double length = 0;    ///< [px]
  double contrast = 0;  ///< |mean grey right - mean grey left| of the edge [grey levels], >= 0
  /// +1 when the side at +normal (normal = (dv, -du) of p2 - p1, i.e. the right side of a vertical
  /// segment) is brighter, -1 when darker.
  int contrast_sign = 0;

  Eigen::Vector2d midpoint() const { return 0.5 * (p1 + p2); }
  /// Unit direction p2 - p1.
  Eigen::Vector2d direction() const;
  /// u [px] of the (extended) segment line at row v [px] (a non-horizontal segment).
  double uAtRow(double v) const;
  /// Unit normal of the plane through the camera centre and the segment (its great circle on the
  /// image sphere), in the camera frame.
  Eigen::Vector3d greatCircleNormal(const Intrinsics& K) const;
};

struct EdgeOptions {
  /// Default: the thesis' detector, the fastest here at equal accuracy (docs/perception.md).
  LineDetector detector = LineDetector::kCanny;
  double min_length_px = 20.0;      ///< shorter segments are dropped [px], > 0
  double min_contrast = 6.0;        ///< weaker edges are dropped [grey levels], >= 0
  double canny_low = 25.0;          ///< Canny hysteresis thresholds (fld, canny) [grey levels]
  double canny_high = 50.0;         ///< >= canny_low
  double smoothing_sigma = 1.0;     ///< Gaussian pre-smoothing for the canny detector [px], >= 0
  double fit_tolerance_px = 1.2;    ///< max point-to-line distance when splitting chains [px], > 0
  double contrast_offset_px = 2.0;  ///< distance of the contrast samples from the edge [px], > 0
  int contrast_samples = 10;        ///< samples along each segment for the contrast, >= 2
  /// canny: moves each fitted segment to the sub-pixel peak of the gradient across it (parabola
  /// through the directional derivative, one slice per pixel along the segment, refitted by
  /// orthogonal regression). Canny's edge pixels are on the integer grid (up to 0.5 px off).
  bool subpixel = true;
  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

/// Detects line segments in a mono8 image (throws std::invalid_argument for an empty or non-mono8
/// image; EdgeStereoProcessor checks its input before calling this).
std::vector<Segment> detectSegments(const cv::Mat& mono8, const EdgeOptions& options);

/// Angle [rad] between a segment and the image line from its midpoint to the vanishing point of
/// the 3D direction d (camera frame); 0 when the segment points at the vanishing point. Sign-free,
/// in [0, pi/2]. Works for vanishing points at infinity.
double angleToVanishingPoint(const Segment& s, const Intrinsics& K, const Eigen::Vector3d& d);
/// Same, from the homogeneous vanishing point vp = K d.
double angleToVanishingPointH(const Segment& s, const Eigen::Vector3d& vp);

/// Manhattan groups.
enum class LineGroup { kVertical = 0, kAlong = 1, kAcross = 2, kNone = 3 };

struct GroupedSegments {
  std::vector<Segment> vertical;  ///< towards the vertical vanishing point
  std::vector<Segment> along;     ///< horizontal, towards the central vanishing point
  std::vector<Segment> across;    ///< horizontal, the other Manhattan axis
  int dropped = 0;                ///< segments in no group
};

/// Segments whose line passes within `tolerance` [rad] of the vanishing point of `up_cam` (the
/// vertical direction in the camera frame).
std::vector<Segment> selectVertical(const std::vector<Segment>& segments, const Intrinsics& K,
                                    const Eigen::Vector3d& up_cam, double tolerance);

/// Assigns each segment to the nearest of the three vanishing directions given as the columns of
/// R_cam_manhattan (column 0 vertical, 1 along, 2 across, camera frame) when its angle to that
/// vanishing point is at most `tolerance` [rad]; the rest are dropped.
GroupedSegments groupSegments(const std::vector<Segment>& segments, const Intrinsics& K,
                              const Eigen::Matrix3d& R_cam_manhattan, double tolerance);

}  // namespace edgeloc
