// Stereo input checks at the ROS seam: camera_info -> core CameraInfo, image encodings to mono8
// (zero-copy for mono8), size and calibration checks. Each check returns a message that names
// the problem and what to check, so the nodelet can log it (throttled), count it and skip the
// frame.
#pragma once

#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>

#include <opencv2/core.hpp>
#include <string>

#include "edgeloc/core/camera.h"

namespace edgeloc {
namespace ros_conv {

CameraInfo fromMsg(const sensor_msgs::CameraInfo& m);
sensor_msgs::CameraInfo toMsg(const CameraInfo& c);

/// Converts an image to mono8: mono8 and 8UC1 are shared without a copy, bgr8/rgb8/bgra8/rgba8 and
/// mono16 are converted. Returns false with a message for other encodings (e.g. Bayer: run
/// image_proc's debayer, or 32FC1 depth images on the wrong topic).
bool toMono8(const sensor_msgs::ImageConstPtr& img, cv::Mat* out, std::string* error);

}  // namespace ros_conv

struct StereoInput {
  cv::Mat left, right;  ///< mono8
  StereoModel stereo;
  double stamp = 0.0;
};

/// Checks one synchronised stereo frame and fills `out`. Returns an empty string when usable,
/// otherwise the reason (uncalibrated camera_info, size mismatch, non-rectified pair, bad
/// encoding), naming the topic side ("left"/"right") and what to check.
std::string prepareStereoInput(const sensor_msgs::ImageConstPtr& left,
                               const sensor_msgs::CameraInfoConstPtr& left_info,
                               const sensor_msgs::ImageConstPtr& right,
                               const sensor_msgs::CameraInfoConstPtr& right_info, StereoInput* out);

}  // namespace edgeloc
