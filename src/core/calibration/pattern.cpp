#include "edgeloc/core/calibration/pattern.h"

#include <glob.h>
#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace edgeloc {
namespace calib {

PatternType parsePatternType(const std::string& s) {
  if (s == "chessboard") return PatternType::Chessboard;
  if (s == "circles") return PatternType::Circles;
  throw std::invalid_argument("pattern: '" + s + "' is not 'chessboard' or 'circles'");
}

std::string patternTypeName(PatternType t) {
  return t == PatternType::Chessboard ? "chessboard" : "circles";
}

void PatternOptions::validate() const {
  if (cols < 2 || rows < 2)
    throw std::invalid_argument("pattern.size: need at least 2x2 points, got " +
                                std::to_string(cols) + "x" + std::to_string(rows));
  if (!(square > 0.0) || square > 10.0)
    throw std::invalid_argument("pattern.square: must be in (0, 10] m");
  if (subpix_window < 1 || subpix_window > 50)
    throw std::invalid_argument("pattern.subpix_window: must be in [1, 50] px");
}

std::vector<Eigen::Vector3d> PatternOptions::objectPoints() const {
  std::vector<Eigen::Vector3d> p;
  p.reserve(static_cast<size_t>(cols * rows));
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) p.emplace_back(c * square, r * square, 0.0);
  return p;
}

void parseBoardSize(const std::string& s, int& cols, int& rows) {
  const auto x = s.find_first_of("xX");
  try {
    if (x == std::string::npos) throw std::invalid_argument("");
    size_t n1 = 0, n2 = 0;
    const std::string a = s.substr(0, x), b = s.substr(x + 1);
    cols = std::stoi(a, &n1);
    rows = std::stoi(b, &n2);
    if (n1 != a.size() || n2 != b.size()) throw std::invalid_argument("");
  } catch (const std::exception&) {
    throw std::invalid_argument("size: '" + s + "' is not COLSxROWS (e.g. 9x6)");
  }
  if (cols < 2 || rows < 2) throw std::invalid_argument("size: '" + s + "' needs at least 2x2");
}

bool naturalLess(const std::string& a, const std::string& b) {
  size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (std::isdigit(static_cast<unsigned char>(a[i])) &&
        std::isdigit(static_cast<unsigned char>(b[j]))) {
      size_t i2 = i, j2 = j;
      while (i2 < a.size() && std::isdigit(static_cast<unsigned char>(a[i2]))) ++i2;
      while (j2 < b.size() && std::isdigit(static_cast<unsigned char>(b[j2]))) ++j2;
      std::string na = a.substr(i, i2 - i), nb = b.substr(j, j2 - j);
      na.erase(0, std::min(na.find_first_not_of('0'), na.size() - 1));
      nb.erase(0, std::min(nb.find_first_not_of('0'), nb.size() - 1));
      if (na.size() != nb.size()) return na.size() < nb.size();
      if (na != nb) return na < nb;
      i = i2;
      j = j2;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i;
      ++j;
    }
  }
  return a.size() - i < b.size() - j;
}

std::string baseName(const std::string& path) {
  const auto p = path.find_last_of('/');
  return p == std::string::npos ? path : path.substr(p + 1);
}

bool detectPattern(const std::string& image_path, const PatternOptions& opts, View& view,
                   std::string* why) {
  opts.validate();
  const cv::Mat img = cv::imread(image_path, cv::IMREAD_GRAYSCALE);
  if (img.empty())
    throw std::runtime_error(image_path + ": cannot read the image (missing file or not an image)");
  view = View();
  view.name = image_path;
  view.width = img.cols;
  view.height = img.rows;
  const cv::Size size(opts.cols, opts.rows);
  std::vector<cv::Point2f> pts;
  bool found = false;
  if (opts.type == PatternType::Chessboard) {
    found = cv::findChessboardCorners(img, size, pts,
                                      cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE);
    // The refinement window must not reach the neighbouring corners of small or far boards.
    double spacing = 1e9;
    for (int r = 0; found && r < opts.rows; ++r)
      for (int c = 0; c + 1 < opts.cols; ++c)
        spacing = std::min(spacing, static_cast<double>(cv::norm(pts[r * opts.cols + c + 1] -
                                                                 pts[r * opts.cols + c])));
    const int win = std::max(2, std::min(opts.subpix_window, static_cast<int>(spacing / 2) - 1));
    if (found)
      cv::cornerSubPix(img, pts, cv::Size(win, win), cv::Size(-1, -1),
                       cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 30, 0.01));
  } else {
    found = cv::findCirclesGrid(img, size, pts, cv::CALIB_CB_SYMMETRIC_GRID);
  }
  if (!found || static_cast<int>(pts.size()) != opts.cols * opts.rows) {
    if (why)
      *why = image_path + ": no " + std::to_string(opts.cols) + "x" + std::to_string(opts.rows) +
             " " + patternTypeName(opts.type) + " found; check --pattern and --size (" +
             (opts.type == PatternType::Chessboard ? "inner corners" : "circles") +
             ", cols x rows) and that the whole board is in view and in focus";
    return false;
  }
  // Canonical order: the first point towards the top-left. Reversing a row-major grid is the
  // board turned by 180 deg, which maps the point grid onto itself.
  const cv::Point2f d = pts.back() - pts.front();
  if (d.x + d.y < 0) std::reverse(pts.begin(), pts.end());
  for (const auto& p : pts) view.image_points.emplace_back(p.x, p.y);
  view.object_points = opts.objectPoints();
  return true;
}

std::vector<View> detectViews(const std::vector<std::string>& files, const PatternOptions& opts,
                              std::vector<std::string>* failures,
                              const std::function<void(const std::string&)>& progress) {
  std::vector<View> out;
  for (size_t i = 0; i < files.size(); ++i) {
    View v;
    std::string why;
    const bool ok = detectPattern(files[i], opts, v, &why);
    if (ok) out.push_back(v);
    if (!ok && failures) failures->push_back(why);
    if (progress)
      progress("[" + std::to_string(i + 1) + "/" + std::to_string(files.size()) + "] " +
               baseName(files[i]) + ": " +
               (ok ? std::to_string(v.image_points.size()) + " points" : "pattern NOT found"));
  }
  return out;
}

std::vector<std::string> expandGlob(const std::string& pattern) {
  glob_t g;
  std::vector<std::string> out;
  if (::glob(pattern.c_str(), 0, nullptr, &g) == 0)
    for (size_t i = 0; i < g.gl_pathc; ++i) out.emplace_back(g.gl_pathv[i]);
  globfree(&g);
  std::sort(out.begin(), out.end(), naturalLess);
  if (out.empty()) throw std::runtime_error(pattern + ": no file matches");
  return out;
}

std::vector<std::string> expandImages(const std::string& glob_or_dir) {
  struct stat st;
  if (::stat(glob_or_dir.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) {
    std::vector<std::string> out;
    for (const char* ext :
         {"png", "jpg", "jpeg", "pgm", "ppm", "bmp", "tif", "tiff", "PNG", "JPG"}) {
      glob_t g;
      const std::string p = glob_or_dir + "/*." + ext;
      if (::glob(p.c_str(), 0, nullptr, &g) == 0)
        for (size_t i = 0; i < g.gl_pathc; ++i) out.emplace_back(g.gl_pathv[i]);
      globfree(&g);
    }
    std::sort(out.begin(), out.end(), naturalLess);
    out.erase(std::unique(out.begin(), out.end()), out.end());
    if (out.empty()) throw std::runtime_error(glob_or_dir + ": directory holds no image files");
    return out;
  }
  return expandGlob(glob_or_dir);
}

}  // namespace calib
}  // namespace edgeloc
