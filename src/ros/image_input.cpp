#include "edgeloc/ros/image_input.h"

#include <cv_bridge/cv_bridge.h>
#include <sensor_msgs/image_encodings.h>

#include <cmath>
#include <cstdint>
#include <opencv2/imgproc.hpp>

namespace edgeloc {
namespace ros_conv {

CameraInfo fromMsg(const sensor_msgs::CameraInfo& m) {
  CameraInfo c;
  c.width = static_cast<int>(m.width);
  c.height = static_cast<int>(m.height);
  c.distortion_model = m.distortion_model.empty() ? "plumb_bob" : m.distortion_model;
  c.D = m.D;
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) {
      c.K(r, k) = m.K[r * 3 + k];
      c.R(r, k) = m.R[r * 3 + k];
    }
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 4; ++k) c.P(r, k) = m.P[r * 4 + k];
  // An all-zero R (some drivers) means identity.
  if (c.R.isZero()) c.R.setIdentity();
  return c;
}

sensor_msgs::CameraInfo toMsg(const CameraInfo& c) {
  sensor_msgs::CameraInfo m;
  m.width = static_cast<uint32_t>(c.width);
  m.height = static_cast<uint32_t>(c.height);
  m.distortion_model = c.distortion_model;
  m.D = c.D;
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) {
      m.K[r * 3 + k] = c.K(r, k);
      m.R[r * 3 + k] = c.R(r, k);
    }
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 4; ++k) m.P[r * 4 + k] = c.P(r, k);
  return m;
}

bool toMono8(const sensor_msgs::ImageConstPtr& img, cv::Mat* out, std::string* error) {
  namespace enc = sensor_msgs::image_encodings;
  const std::string& e = img->encoding;
  // Sizes first: cv_bridge wraps the buffer as it is, so a short buffer would be read past.
  if (img->width == 0 || img->height == 0) {
    *error = "empty image (" + std::to_string(img->width) + "x" + std::to_string(img->height) + ")";
    return false;
  }
  if (img->width > 100000 || img->height > 100000) {
    *error =
        "impossible image size " + std::to_string(img->width) + "x" + std::to_string(img->height);
    return false;
  }
  int bytes_per_pixel = 0;
  try {
    if (enc::isColor(e) || enc::isMono(e) || enc::hasAlpha(e) || e == "8UC1")
      bytes_per_pixel = enc::numChannels(e) * (enc::bitDepth(e) / 8);
  } catch (const std::exception&) {
    bytes_per_pixel = 0;  // unknown encoding: refused below
  }
  if (bytes_per_pixel > 0) {
    const std::uint64_t row = static_cast<std::uint64_t>(img->width) * bytes_per_pixel;
    if (img->step < row || img->data.size() < static_cast<std::uint64_t>(img->step) * img->height) {
      *error = "image data do not match its size: " + std::to_string(img->width) + "x" +
               std::to_string(img->height) + " " + e + " needs step >= " + std::to_string(row) +
               " and " + std::to_string(static_cast<std::uint64_t>(img->step) * img->height) +
               " bytes, got step " + std::to_string(img->step) + " and " +
               std::to_string(img->data.size()) + " bytes (a truncated or corrupt message)";
      return false;
    }
  }
  try {
    if (e == enc::MONO8) {
      *out = cv_bridge::toCvShare(img, enc::MONO8)->image;  // shares the message's buffer
      return true;
    }
    if (e == "8UC1") {
      // A single-channel 8-bit image without a colour meaning: used as mono8 as it is
      // (cv_bridge refuses to "convert" 8UC1 to mono8).
      *out = cv_bridge::toCvShare(img)->image;
      return true;
    }
    if (e == enc::BGR8 || e == enc::RGB8 || e == enc::BGRA8 || e == enc::RGBA8 ||
        e == enc::MONO16) {
      *out = cv_bridge::toCvCopy(img, enc::MONO8)->image;
      return true;
    }
  } catch (const cv_bridge::Exception& ex) {
    *error = "cannot convert image with encoding '" + e + "' to mono8: " + ex.what();
    return false;
  }
  *error = "unsupported image encoding '" + e +
           "': edgeloc needs mono8, 8UC1, mono16, bgr8, rgb8, bgra8 or rgba8 (for Bayer images "
           "run image_proc/debayer first)";
  return false;
}

}  // namespace ros_conv

std::string prepareStereoInput(const sensor_msgs::ImageConstPtr& left,
                               const sensor_msgs::CameraInfoConstPtr& left_info,
                               const sensor_msgs::ImageConstPtr& right,
                               const sensor_msgs::CameraInfoConstPtr& right_info,
                               StereoInput* out) {
  const CameraInfo li = ros_conv::fromMsg(*left_info), ri = ros_conv::fromMsg(*right_info);
  for (const auto* side : {"left", "right"}) {
    const CameraInfo& c = std::string(side) == "left" ? li : ri;
    const sensor_msgs::Image& im = std::string(side) == "left" ? *left : *right;
    bool finite = c.K.allFinite() && c.P.allFinite() && c.R.allFinite();
    for (double d : c.D) finite = finite && std::isfinite(d);
    if (!finite)
      return std::string(side) +
             " camera_info has non-finite values in K, D, R or P: check the calibration file "
             "the camera driver loads";
    if (!c.isCalibrated() || c.P(0, 0) <= 0.0)
      return std::string(side) +
             " camera_info is uncalibrated (K or P is zero): load a calibration (calib/*.yaml, "
             "written by calibrate_stereo) in the camera driver";
    if (static_cast<int>(im.width) != c.width || static_cast<int>(im.height) != c.height)
      return std::string(side) + " image is " + std::to_string(im.width) + "x" +
             std::to_string(im.height) + " but its camera_info says " + std::to_string(c.width) +
             "x" + std::to_string(c.height) +
             ": check the camera's resolution setting or binning against the calibration";
  }
  if (left->width != right->width || left->height != right->height)
    return "left and right images differ in size (" + std::to_string(left->width) + "x" +
           std::to_string(left->height) + " vs " + std::to_string(right->width) + "x" +
           std::to_string(right->height) + "): both cameras must run at the same resolution";
  try {
    out->stereo = StereoModel::fromCameraInfos(li, ri);
  } catch (const std::invalid_argument& e) {
    return std::string(e.what());
  }
  std::string err;
  if (!ros_conv::toMono8(left, &out->left, &err)) return "left: " + err;
  if (!ros_conv::toMono8(right, &out->right, &err)) return "right: " + err;
  out->stamp = left->header.stamp.toSec();
  return "";
}

}  // namespace edgeloc
