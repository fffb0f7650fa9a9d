#include "edgeloc/core/stereo_pair.h"

#include <cmath>
#include <ctime>
#include <filesystem>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "edgeloc/core/calibration/cli.h"
#include "edgeloc/core/geometry.h"

namespace edgeloc {

namespace {

double cpuMs() {
  timespec t;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

std::string typeName(const cv::Mat& m) {
  static const char* depths[] = {"8U", "8S", "16U", "16S", "32S", "32F", "64F", "16F"};
  return std::string(depths[m.depth()]) + "C" + std::to_string(m.channels());
}

}  // namespace

const char* toString(RectifyMode m) {
  switch (m) {
    case RectifyMode::kAuto:
      return "auto";
    case RectifyMode::kRectified:
      return "rectified";
    case RectifyMode::kRaw:
      return "raw";
  }
  return "?";
}

RectifyMode rectifyModeFromString(const std::string& s) {
  if (s == "auto") return RectifyMode::kAuto;
  if (s == "rectified") return RectifyMode::kRectified;
  if (s == "raw") return RectifyMode::kRaw;
  throw std::invalid_argument("rectify mode '" + s + "' is not one of auto, rectified, raw");
}

void StereoPairOptions::validate() const {
  edge_stereo.validate();
  if (!(camera_height >= 0.0 && camera_height < 100.0))
    throw std::invalid_argument("StereoPairOptions.camera_height: must be in [0, 100) [m]");
  if (!(std::abs(camera_tilt) < kPi / 2))
    throw std::invalid_argument("StereoPairOptions.camera_tilt: must be in (-pi/2, pi/2) [rad]");
  if (!(std::abs(camera_roll) < kPi / 2))
    throw std::invalid_argument("StereoPairOptions.camera_roll: must be in (-pi/2, pi/2) [rad]");
}

Eigen::Isometry3d levelCameraPose(double height, double tilt, double roll) {
  // Optical x right = base -y, optical y down = base -z, optical z forward = base x.
  Eigen::Matrix3d level;
  level << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  // Body angles of the camera (x forward, z up): a positive pitch about y turns x towards -z,
  // the camera looks down.
  T.linear() = rotationRPY(roll, tilt, 0.0) * level;
  T.translation() = Eigen::Vector3d(0, 0, height);
  return T;
}

bool gravityFromImage(const cv::Mat& mono8, const StereoModel& m, const EdgeOptions& edges,
                      double* tilt, double* roll, std::string* why) {
  const Intrinsics K{m.fx, m.fy, m.cx, m.cy};
  const ManhattanFrame f =
      estimateManhattanFrame(detectSegments(mono8, edges), K, ManhattanFrameOptions());
  if (!f.valid) {
    *why = "no Manhattan frame in the left image (too few lines in two directions)";
    return false;
  }
  Eigen::Vector3d up = f.R.col(0);  // the most vertical direction
  if (up.y() > 0) up = -up;         // up is -y in the optical frame
  if (-up.y() < std::cos(deg2rad(30.0))) {
    *why = "the most vertical vanishing direction is more than 30 deg from the image's vertical";
    return false;
  }
  const Eigen::Vector2d rp = cameraRollPitchFromUp(up);
  *roll = rp.x();
  *tilt = rp.y();
  return true;
}

cv::Mat loadMono8Image(const std::string& path, const std::string& side, std::string* error) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    *error = side + " image " + path + ": no such file";
    return cv::Mat();
  }
  if (std::filesystem::is_directory(path, ec)) {
    *error = side + " image " + path + ": is a directory, not an image file";
    return cv::Mat();
  }
  cv::Mat img;
  try {
    img = cv::imread(path, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    *error = side + " image " + path + ": cannot be decoded (" + e.what() + ")";
    return cv::Mat();
  }
  if (img.empty()) {
    *error = side + " image " + path +
             ": cannot be read as an image (not a PNG/JPEG/PGM/TIFF file, truncated, or "
             "unreadable)";
    return cv::Mat();
  }
  cv::Mat out;
  if (img.type() == CV_8UC1) return img;
  if (img.type() == CV_8UC3) {
    cv::cvtColor(img, out, cv::COLOR_BGR2GRAY);
    return out;
  }
  if (img.type() == CV_8UC4) {
    cv::cvtColor(img, out, cv::COLOR_BGRA2GRAY);
    return out;
  }
  if (img.type() == CV_16UC1) {
    img.convertTo(out, CV_8U, 255.0 / 65535.0);
    return out;
  }
  *error = side + " image " + path + " has pixel type " + typeName(img) +
           ": edge_stereo_pair needs 8-bit grey, 8-bit BGR/BGRA or 16-bit grey images (a float "
           "image is a depth or disparity map, not a camera image)";
  return cv::Mat();
}

bool needsRectification(const CameraInfo& c) {
  if (c.hasDistortion()) return true;
  if ((c.R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-9) return true;
  const double tol = 1e-6 * std::max(1.0, c.K(0, 0));
  return (c.P.leftCols<3>() - c.K).cwiseAbs().maxCoeff() > tol;
}

std::string prepareStereoPair(const cv::Mat& left, const CameraInfo& li, const cv::Mat& right,
                              const CameraInfo& ri, RectifyMode mode, StereoPair* out) {
  const cv::Mat* imgs[2] = {&left, &right};
  const CameraInfo* infos[2] = {&li, &ri};
  const char* sides[2] = {"left", "right"};
  for (int k = 0; k < 2; ++k) {
    const CameraInfo& c = *infos[k];
    const cv::Mat& im = *imgs[k];
    bool finite = c.K.allFinite() && c.P.allFinite() && c.R.allFinite();
    for (double d : c.D) finite = finite && std::isfinite(d);
    if (!finite)
      return std::string(sides[k]) +
             " camera_info has non-finite values in K, D, R or P: check the calibration file";
    if (!c.isCalibrated() || c.P(0, 0) <= 0.0)
      return std::string(sides[k]) +
             " camera_info is uncalibrated (K or P is zero): give a calibration (calib/*.yaml, "
             "written by calibrate_stereo)";
    if (im.empty()) return std::string(sides[k]) + " image is empty";
    if (im.type() != CV_8UC1)
      return std::string(sides[k]) + " image is not mono8 (type " + typeName(im) + ")";
    if (im.cols != c.width || im.rows != c.height)
      return std::string(sides[k]) + " image is " + std::to_string(im.cols) + "x" +
             std::to_string(im.rows) + " but its camera_info says " + std::to_string(c.width) +
             "x" + std::to_string(c.height) +
             ": check the camera's resolution setting or binning against the calibration";
  }
  if (left.size() != right.size())
    return "left and right images differ in size (" + std::to_string(left.cols) + "x" +
           std::to_string(left.rows) + " vs " + std::to_string(right.cols) + "x" +
           std::to_string(right.rows) + "): both cameras must run at the same resolution";
  try {
    out->model = StereoModel::fromCameraInfos(li, ri);
  } catch (const std::invalid_argument& e) {
    return std::string(e.what());
  }
  const bool rectify =
      mode == RectifyMode::kRaw ||
      (mode == RectifyMode::kAuto && (needsRectification(li) || needsRectification(ri)));
  out->rectified_here = rectify;
  out->rectify_ms = 0;
  if (!rectify) {
    out->left = left;
    out->right = right;
    return "";
  }
  const double t0 = cpuMs();
  cv::Mat* dst[2] = {&out->left, &out->right};
  for (int k = 0; k < 2; ++k) {
    const CameraInfo& c = *infos[k];
    cv::Mat K, R, P, map1, map2;
    cv::eigen2cv(c.K, K);
    cv::eigen2cv(c.R, R);
    const Eigen::Matrix<double, 3, 4> Pe = c.P;
    cv::eigen2cv(Pe, P);
    cv::Mat D(1, static_cast<int>(c.D.size()), CV_64F);
    for (size_t i = 0; i < c.D.size(); ++i) D.at<double>(0, static_cast<int>(i)) = c.D[i];
    try {
      if (c.distortion_model == "equidistant") {
        if (c.D.size() != 4)
          return std::string(sides[k]) +
                 " camera_info: the equidistant model needs 4 distortion coefficients, has " +
                 std::to_string(c.D.size());
        cv::fisheye::initUndistortRectifyMap(K, D, R, P.colRange(0, 3), left.size(), CV_16SC2, map1,
                                             map2);
      } else {
        const size_t n = c.D.size();
        if (n != 0 && n != 4 && n != 5 && n != 8 && n != 12 && n != 14)
          return std::string(sides[k]) + " camera_info: " + std::to_string(n) +
                 " distortion coefficients for " + c.distortion_model +
                 " (OpenCV takes 4, 5, 8, 12 or 14)";
        cv::initUndistortRectifyMap(K, n ? D : cv::Mat(), R, P.colRange(0, 3), left.size(),
                                    CV_16SC2, map1, map2);
      }
      cv::remap(*imgs[k], *dst[k], map1, map2, cv::INTER_LINEAR, cv::BORDER_CONSTANT,
                cv::Scalar(0));
    } catch (const cv::Exception& e) {
      return std::string(sides[k]) + " image: rectification failed (" + e.what() +
             "): check the camera_info's K, D, R and P";
    }
  }
  out->rectify_ms = cpuMs() - t0;
  return "";
}

int swappedMatchCount(const EdgeStereoResult& r, const StereoModel& m,
                      const StereoMatchOptions& options) {
  // Both images share the rectified intrinsics: the given right image's edges play the left ones.
  return static_cast<int>(
      matchVerticalSegments(r.right_vertical, r.left_vertical, m, options).size());
}

std::vector<PairEdge> pairEdges(const EdgeStereoResult& r, const Eigen::Isometry3d& T) {
  std::vector<PairEdge> out;
  const Eigen::Vector2d origin = T.translation().head<2>();
  const Eigen::Vector3d axis = T.linear().col(2);
  const double yaw = std::atan2(axis.y(), axis.x());
  for (size_t i = 0; i < r.matches.size() && i < r.floor_points.size(); ++i) {
    const StereoMatch& m = r.matches[i];
    const VerticalEdgePoint& p = r.floor_points[i];
    PairEdge e;
    const double v_mid = 0.5 * (m.v_top + m.v_bottom);
    e.x_px = m.left >= 0 && m.left < static_cast<int>(r.left_vertical.size())
                 ? r.left_vertical[m.left].uAtRow(v_mid)
                 : std::nan("");
    e.y_top_px = std::min(m.v_top, m.v_bottom);
    e.y_bottom_px = std::max(m.v_top, m.v_bottom);
    e.disparity_px = m.disparity;
    const Eigen::Vector2d d = p.xy - origin;
    e.range_m = d.norm();
    e.bearing_rad = wrapAngle(std::atan2(d.y(), d.x()) - yaw);
    e.contrast = p.contrast;
    e.contrast_sign = p.contrast_sign;
    e.depth_m = p.depth;
    e.x_m = p.xy.x();
    e.y_m = p.xy.y();
    e.z_bottom_m = p.z_bottom;
    e.z_top_m = p.z_top;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(p.covariance);
    e.sigma_m = std::sqrt(std::max(0.0, es.eigenvalues().maxCoeff()));
    e.score = p.score;
    out.push_back(e);
  }
  return out;
}

std::string edgeStereoPairJson(const EdgeStereoResult& r, const StereoPair& pair,
                               const Eigen::Isometry3d& T) {
  using calib::Json;
  Json j;
  j.add("ok", r.ok());
  if (!r.ok()) j.add("error", r.message);
  std::vector<std::string> edges;
  for (const PairEdge& e : pairEdges(r, T)) {
    Json o;
    o.add("x_px", e.x_px)
        .add("y_top_px", e.y_top_px)
        .add("y_bottom_px", e.y_bottom_px)
        .add("disparity_px", e.disparity_px)
        .add("range_m", e.range_m)
        .add("bearing_rad", e.bearing_rad)
        .add("contrast", e.contrast)
        .add("contrast_sign", e.contrast_sign)
        .add("depth_m", e.depth_m)
        .add("x_m", e.x_m)
        .add("y_m", e.y_m)
        .add("z_bottom_m", e.z_bottom_m)
        .add("z_top_m", e.z_top_m)
        .add("sigma_m", e.sigma_m)
        .add("score", e.score);
    edges.push_back(o.str());
  }
  j.addRaw("edges", calib::jsonArray(edges));

  const HeadingEstimate& h = r.heading;
  Json hj;
  hj.add("valid", h.valid);
  if (!h.valid) hj.add("reason", h.reason);
  hj.add("heading_rad", h.valid ? h.heading : std::nan(""))
      .add("std_rad", h.valid ? std::sqrt(h.variance) : std::nan(""))
      .add("camera_roll_rad", h.valid ? h.camera_roll : std::nan(""))
      .add("camera_pitch_rad", h.valid ? h.camera_pitch : std::nan(""))
      .add("supporting_lines", h.supporting_lines)
      .add("vertical_lines", h.vertical_lines)
      .add("along_lines", h.along_lines)
      .add("across_lines", h.across_lines);
  // The frame the groups were made with (valid heading, or the best hypothesis when some lines
  // supported one); absent when no frame was found at all.
  if (h.supporting_lines > 0) {
    const Intrinsics K{pair.model.fx, pair.model.fy, pair.model.cx, pair.model.cy};
    const char* names[3] = {"vertical", "along", "across"};
    Json dirs, vps;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d d = h.R_cam_manhattan.col(k);
      dirs.add(names[k], std::vector<double>{d.x(), d.y(), d.z()});
      const Eigen::Vector3d p = K.project(d);
      // A vanishing point more than 1e5 px away is at infinity for any use: null.
      if (std::abs(p.z()) > 1e-5 && std::abs(p.x() / p.z()) < 1e5 && std::abs(p.y() / p.z()) < 1e5)
        vps.add(names[k], std::vector<double>{p.x() / p.z(), p.y() / p.z()});
      else
        vps.addRaw(names[k], "null");
    }
    hj.addRaw("vanishing_directions", dirs.str());
    hj.addRaw("vanishing_points_px", vps.str());
  }
  j.addRaw("heading", hj.str());

  Json g;
  g.add("vertical", static_cast<int>(r.left_groups.vertical.size()))
      .add("along", static_cast<int>(r.left_groups.along.size()))
      .add("across", static_cast<int>(r.left_groups.across.size()))
      .add("dropped", r.left_groups.dropped);
  j.addRaw("groups", g.str());
  j.add("segments_left", r.left_segments)
      .add("segments_right", r.right_segments)
      .add("vertical_left", static_cast<int>(r.left_vertical.size()))
      .add("vertical_right", static_cast<int>(r.right_vertical.size()));
  Json cam;
  cam.add("width", pair.model.width)
      .add("height", pair.model.height)
      .add("fx", pair.model.fx)
      .add("fy", pair.model.fy)
      .add("cx", pair.model.cx)
      .add("cy", pair.model.cy)
      .add("baseline_m", pair.model.baseline)
      .add("rectified_here", pair.rectified_here);
  j.addRaw("camera", cam.str());
  j.add("ms", r.times.total);
  Json t;
  t.add("edges_left", r.times.edges_left)
      .add("edges_right", r.times.edges_right)
      .add("vanishing", r.times.vanishing)
      .add("matching", r.times.matching)
      .add("total_wall", r.times.total_wall)
      .add("rectify", pair.rectify_ms);
  j.addRaw("times_ms", t.str());
  return j.str();
}

}  // namespace edgeloc
