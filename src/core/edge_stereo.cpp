#include "edgeloc/core/edge_stereo.h"

#include <chrono>
#include <cmath>
#include <ctime>
#include <sstream>
#include <stdexcept>

namespace edgeloc {

void EdgeStereoOptions::validate() const {
  edges.validate();
  heading.validate();
  stereo.validate();
  walls.validate();
  if (!(min_image_stddev >= 0))
    throw std::invalid_argument("EdgeStereoOptions.min_image_stddev: must be >= 0 [grey levels]");
}

const char* toString(EdgeStereoStatus s) {
  switch (s) {
    case EdgeStereoStatus::kOk:
      return "ok";
    case EdgeStereoStatus::kEmptyImage:
      return "empty image";
    case EdgeStereoStatus::kWrongType:
      return "wrong image type";
    case EdgeStereoStatus::kSizeMismatch:
      return "size mismatch";
    case EdgeStereoStatus::kBadModel:
      return "bad stereo model";
    case EdgeStereoStatus::kBadTransform:
      return "bad camera transform";
    case EdgeStereoStatus::kBlankImage:
      return "blank image";
  }
  return "?";
}

ViewCone stereoViewCone(const StereoModel& m, const Eigen::Isometry3d& T,
                        const StereoMatchOptions& stereo) {
  ViewCone v;
  const Eigen::Vector3d axis = T.linear().col(2);
  v.origin = T.translation().head<2>();
  v.yaw = std::atan2(axis.y(), axis.x());
  const double lost_px = m.fx * m.baseline / stereo.min_depth;
  const double width = m.width > 0 ? m.width : 2.0 * m.cx;
  const double half_px = std::min(m.cx - lost_px, width - m.cx);
  v.half_fov = half_px > 0.0 && m.fx > 0.0 ? std::atan(half_px / m.fx) : 0.0;
  v.min_depth = stereo.min_depth;
  v.max_depth = stereo.max_depth;
  return v;
}

EdgeStereoProcessor::EdgeStereoProcessor(const EdgeStereoOptions& options) : options_(options) {
  options_.validate();
}

EdgeStereoStatus EdgeStereoProcessor::checkInput(const cv::Mat& left, const cv::Mat& right,
                                                 const StereoModel& m, const Eigen::Isometry3d& T,
                                                 std::string* message) const {
  std::ostringstream os;
  auto fail = [&](EdgeStereoStatus s) {
    if (message) *message = os.str();
    return s;
  };
  const cv::Mat* imgs[2] = {&left, &right};
  const char* names[2] = {"left", "right"};
  for (int k = 0; k < 2; ++k) {
    if (imgs[k]->empty()) {
      os << names[k] << " image is empty (check the camera driver / image_proc output)";
      return fail(EdgeStereoStatus::kEmptyImage);
    }
    if (imgs[k]->type() != CV_8UC1) {
      os << names[k] << " image has OpenCV type " << imgs[k]->type() << " with "
         << imgs[k]->channels() << " channel(s); need mono8 (CV_8UC1): subscribe to image_rect "
         << "(mono), not image_rect_color";
      return fail(EdgeStereoStatus::kWrongType);
    }
  }
  if (left.size() != right.size()) {
    os << "left image is " << left.cols << "x" << left.rows << " but right is " << right.cols << "x"
       << right.rows << " (check that both cameras use the same binning / ROI)";
    return fail(EdgeStereoStatus::kSizeMismatch);
  }
  if (!(m.fx > 0 && m.fy > 0 && m.baseline > 0) || !std::isfinite(m.cx) || !std::isfinite(m.cy)) {
    os << "stereo model unusable (fx " << m.fx << ", fy " << m.fy << ", baseline " << m.baseline
       << " m): check the camera_info P matrices (right P[3] = -fx * baseline)";
    return fail(EdgeStereoStatus::kBadModel);
  }
  if ((m.width > 0 && m.width != left.cols) || (m.height > 0 && m.height != left.rows)) {
    os << "images are " << left.cols << "x" << left.rows << " but camera_info says " << m.width
       << "x" << m.height << " (check the calibration file)";
    return fail(EdgeStereoStatus::kSizeMismatch);
  }
  const Eigen::Matrix3d R = T.linear();
  if (!T.matrix().allFinite() || (R * R.transpose() - Eigen::Matrix3d::Identity()).norm() > 1e-6 ||
      R.determinant() < 0) {
    os << "base_link -> left optical transform is not a finite rigid transform (check tf)";
    return fail(EdgeStereoStatus::kBadTransform);
  }
  for (int k = 0; k < 2; ++k) {
    cv::Scalar mean, sd;
    cv::meanStdDev(*imgs[k], mean, sd);
    if (sd[0] < options_.min_image_stddev) {
      os << names[k] << " image is blank (mean grey " << mean[0] << ", std " << sd[0]
         << "): lens cap, exposure or a dead camera?";
      return fail(EdgeStereoStatus::kBlankImage);
    }
  }
  if (message) message->clear();
  return EdgeStereoStatus::kOk;
}

EdgeStereoResult EdgeStereoProcessor::process(const cv::Mat& left, const cv::Mat& right,
                                              const StereoModel& m,
                                              const Eigen::Isometry3d& T) const {
  auto cpu_ms = []() {
    timespec t;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
  };
  EdgeStereoResult r;
  const auto w0 = std::chrono::steady_clock::now();
  const double t0 = cpu_ms();
  r.status = checkInput(left, right, m, T, &r.message);
  if (!r.ok()) return r;
  const Intrinsics K{m.fx, m.fy, m.cx, m.cy};
  const Eigen::Matrix3d R_base_cam = T.linear();
  const Eigen::Vector3d up = R_base_cam.transpose() * Eigen::Vector3d::UnitZ();

  const std::vector<Segment> ls = detectSegments(left, options_.edges);
  const double t1 = cpu_ms();
  const std::vector<Segment> rs = detectSegments(right, options_.edges);
  const double t2 = cpu_ms();
  r.left_segments = int(ls.size());
  r.right_segments = int(rs.size());

  r.heading = estimateHeading(ls, K, R_base_cam, options_.heading);
  const double t3 = cpu_ms();

  // Vertical groups for matching: with a valid heading, the refined vertical direction (it
  // corrects a slightly wrong tf tilt); otherwise the tf prior with its looser tolerance.
  const bool refined = r.heading.valid;
  const Eigen::Vector3d up_used = refined ? Eigen::Vector3d(r.heading.R_cam_manhattan.col(0)) : up;
  const double vtol =
      refined ? options_.heading.group_tolerance : options_.heading.vertical_tolerance;
  r.left_vertical = selectVertical(ls, K, up_used, vtol);
  r.right_vertical = selectVertical(rs, K, up_used, vtol);
  if (r.heading.supporting_lines > 0)
    r.left_groups =
        groupSegments(ls, K, r.heading.R_cam_manhattan, options_.heading.group_tolerance);
  else {
    r.left_groups.vertical = r.left_vertical;
    r.left_groups.dropped = int(ls.size() - r.left_vertical.size());
  }
  r.matches = matchVerticalSegments(r.left_vertical, r.right_vertical, m, options_.stereo);
  r.floor_points = floorPoints(r.matches, r.left_vertical, T, options_.stereo);
  r.view = stereoViewCone(m, T, options_.stereo);
  mergeEdgePieces(&r.matches, &r.floor_points, options_.stereo);
  dropLimbPairs(&r.matches, &r.floor_points, options_.stereo);
  const double t4 = cpu_ms();
  if (r.heading.supporting_lines > 0) {
    const WallImages images{left, right};  // for the band rule (wall_segments.h)
    r.walls = extractWallSegments(r.left_groups, rs, m, T, options_.walls, &r.wall_stats, &images);
  }
  const double t5 = cpu_ms();
  r.times.edges_left = t1 - t0;
  r.times.edges_right = t2 - t1;
  r.times.vanishing = t3 - t2;
  r.times.matching = t4 - t3;
  r.times.walls = t5 - t4;
  r.times.total = t5 - t0;
  r.times.total_wall =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - w0).count();
  return r;
}

}  // namespace edgeloc
