// Calibration patterns (chessboard, symmetric circle grid), their detection in images with
// OpenCV's detectors, and the views (2D-3D correspondences) every calibration stage consumes.
// ROS-free; no OpenCV or ViSP type in this header.
#pragma once

#include <Eigen/Core>
#include <Eigen/StdVector>
#include <functional>
#include <string>
#include <vector>

namespace edgeloc {
namespace calib {

enum class PatternType { Chessboard, Circles };

/// Parses "chessboard" or "circles"; throws std::invalid_argument otherwise.
PatternType parsePatternType(const std::string& s);
std::string patternTypeName(PatternType t);

struct PatternOptions {
  PatternType type = PatternType::Chessboard;
  int cols = 9;           ///< inner corners (chessboard) or circles along x
  int rows = 6;           ///< inner corners (chessboard) or circles along y
  double square = 0.025;  ///< [m] square size or distance between circle centres
  /// Largest half size [px] of cornerSubPix's window (chessboard): 5 = an 11x11 window,
  /// reduced to stay within half the corner spacing.
  int subpix_window = 5;
  /// Throws std::invalid_argument naming the bad field.
  void validate() const;
  /// Board points [m] in the board frame (z = 0), row-major, x along cols: the order in
  /// which detectPattern returns image points.
  std::vector<Eigen::Vector3d> objectPoints() const;
};

/// Parses "9x6" into cols and rows; throws std::invalid_argument naming the text.
void parseBoardSize(const std::string& s, int& cols, int& rows);

/// One image of the pattern: pixel coordinates (0-based, centre of the top-left pixel at (0,0))
/// of the board points and the points themselves.
struct View {
  std::string name;                            ///< image path or label (used in messages)
  int width = 0;                               ///< [px]
  int height = 0;                              ///< [px]
  std::vector<Eigen::Vector2d> image_points;   ///< [px]
  std::vector<Eigen::Vector3d> object_points;  ///< [m], board frame
};

/// Detects the pattern in one image file. Chessboard: cv::findChessboardCorners then
/// cv::cornerSubPix; circles: cv::findCirclesGrid (symmetric; blob centroids are sub-pixel).
/// Points are put in a canonical order (first point towards the top-left of the image) so that
/// two cameras seeing the same board agree. Returns false and fills `why` with a message that
/// names the image and what to check; throws std::runtime_error when the file cannot be read.
bool detectPattern(const std::string& image_path, const PatternOptions& opts, View& view,
                   std::string* why);

/// Detects the pattern in each file. Images without the pattern are left out and their messages
/// appended to `failures`; `progress` (optional) is called with one line per image.
std::vector<View> detectViews(const std::vector<std::string>& files, const PatternOptions& opts,
                              std::vector<std::string>* failures,
                              const std::function<void(const std::string&)>& progress = {});

/// Expands a glob ("dir/left*.jpg") or a directory (all .png/.jpg/.jpeg/.pgm/.ppm/.bmp/.tif
/// inside) into a naturally sorted list of files. Throws std::runtime_error when nothing matches.
std::vector<std::string> expandImages(const std::string& glob_or_dir);
/// Expands a glob of any files (sorted); throws std::runtime_error when nothing matches.
std::vector<std::string> expandGlob(const std::string& glob);

/// Natural order ("img2" < "img10"), used to sort every expanded glob.
bool naturalLess(const std::string& a, const std::string& b);
/// File name without directory.
std::string baseName(const std::string& path);

}  // namespace calib
}  // namespace edgeloc
