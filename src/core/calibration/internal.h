// Conversions shared by the calibration sources (private to src/core/calibration).
#pragma once

#include <visp3/core/vpHomogeneousMatrix.h>

#include <fcntl.h>
#include <unistd.h>
#include <Eigen/Geometry>
#include <cstdio>
#include <iostream>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>
#include <vector>

#include "edgeloc/core/calibration/pattern.h"

namespace edgeloc {
namespace calib {

inline Eigen::Isometry3d isoFromVp(const vpHomogeneousMatrix& M) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) T.matrix()(r, c) = M[r][c];
  return T;
}

inline vpHomogeneousMatrix vpFromIso(const Eigen::Isometry3d& T) {
  vpHomogeneousMatrix M;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) M[r][c] = T.matrix()(r, c);
  return M;
}

inline Eigen::Isometry3d isoFromRt(const cv::Mat& rvec, const cv::Mat& tvec) {
  cv::Mat Rm;
  cv::Rodrigues(rvec, Rm);
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
  cv::cv2eigen(Rm, R);
  cv::cv2eigen(tvec.reshape(1, 3), t);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = t;
  return T;
}

inline void rtFromIso(const Eigen::Isometry3d& T, cv::Mat& rvec, cv::Mat& tvec) {
  cv::Mat Rm;
  Eigen::Matrix3d R = T.linear();
  cv::eigen2cv(R, Rm);
  cv::Rodrigues(Rm, rvec);
  tvec = (cv::Mat_<double>(3, 1) << T.translation().x(), T.translation().y(), T.translation().z());
}

inline void toCv(const std::vector<View>& views, std::vector<std::vector<cv::Point3f>>& obj,
                 std::vector<std::vector<cv::Point2f>>& img) {
  obj.clear();
  img.clear();
  for (const View& v : views) {
    obj.emplace_back();
    img.emplace_back();
    for (const auto& p : v.object_points)
      obj.back().emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()),
                              static_cast<float>(p.z()));
    for (const auto& p : v.image_points)
      img.back().emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()));
  }
}

/// Runs f with the process's stdout sent to /dev/null (ViSP prints its residuals there).
template <class F>
inline auto silenced(F f) -> decltype(f()) {
  std::fflush(stdout);
  std::cout.flush();
  const int saved = ::dup(1);
  const int devnull = ::open("/dev/null", O_WRONLY);
  if (saved >= 0 && devnull >= 0) ::dup2(devnull, 1);
  struct Restore {
    int saved, devnull;
    ~Restore() {
      std::cout.flush();
      std::fflush(stdout);
      if (saved >= 0) {
        ::dup2(saved, 1);
        ::close(saved);
      }
      if (devnull >= 0) ::close(devnull);
    }
  } restore{saved, devnull};
  return f();
}

}  // namespace calib
}  // namespace edgeloc
