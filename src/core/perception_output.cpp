#include "edgeloc/core/perception_output.h"

#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "edgeloc/core/geometry.h"

namespace edgeloc {

HeadingObs toHeadingObs(const HeadingEstimate& h, double stamp) {
  HeadingObs o;
  o.stamp = stamp;
  o.valid = h.valid;
  o.heading = h.valid ? h.heading : 0.0;
  o.variance = h.variance;
  o.camera_roll = h.camera_roll;
  o.camera_pitch = h.camera_pitch;
  o.supporting_lines = static_cast<uint32_t>(std::max(0, h.supporting_lines));
  return o;
}

LocalMap toLocalMap(const EdgeStereoResult& r, double stamp) {
  LocalMap m;
  m.stamp = stamp;
  m.points.reserve(r.floor_points.size());
  for (const VerticalEdgePoint& v : r.floor_points) {
    FloorPoint p;
    p.p = v.xy;
    p.cov = v.covariance;
    p.contrast = static_cast<float>(v.contrast);
    p.contrast_sign = static_cast<int8_t>(v.contrast_sign);
    p.length_px = static_cast<float>(v.length_px);
    p.height_span = static_cast<float>(v.height_span);
    p.score = static_cast<float>(v.score);
    p.observations = 1;
    m.points.push_back(p);
  }
  if (r.view.valid()) m.views.push_back(r.view);
  m.walls = r.walls;
  return m;
}

cv::Mat drawEdgeStereoDebug(const cv::Mat& left, const EdgeStereoResult& res) {
  cv::Mat bgr;
  cv::cvtColor(left, bgr, cv::COLOR_GRAY2BGR);
  auto draw = [&](const std::vector<Segment>& s, const cv::Scalar& c, int w) {
    for (const auto& g : s)
      cv::line(bgr, cv::Point2d(g.p1.x(), g.p1.y()), cv::Point2d(g.p2.x(), g.p2.y()), c, w,
               cv::LINE_AA);
  };
  draw(res.left_groups.vertical, cv::Scalar(0, 0, 255), 1);
  draw(res.left_groups.along, cv::Scalar(0, 255, 0), 1);
  draw(res.left_groups.across, cv::Scalar(255, 128, 0), 1);
  for (const auto& m : res.matches) {
    if (m.left < 0 || m.left >= static_cast<int>(res.left_vertical.size())) continue;
    const Segment& s = res.left_vertical[m.left];
    cv::line(bgr, cv::Point2d(s.p1.x(), s.p1.y()), cv::Point2d(s.p2.x(), s.p2.y()),
             cv::Scalar(0, 255, 255), 2, cv::LINE_AA);
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.2fm", m.mid.z());
    cv::putText(bgr, buf, cv::Point2d(s.p1.x() + 3, s.p1.y() + 12), cv::FONT_HERSHEY_PLAIN, 0.9,
                cv::Scalar(0, 255, 255));
  }
  char buf[96];
  if (res.heading.valid)
    std::snprintf(buf, sizeof buf, "heading %.2f deg (+-%.2f), %d lines",
                  rad2deg(res.heading.heading), rad2deg(std::sqrt(res.heading.variance)),
                  res.heading.supporting_lines);
  else
    std::snprintf(buf, sizeof buf, "no heading: %s", res.heading.reason.c_str());
  cv::putText(bgr, buf, cv::Point(8, 20), cv::FONT_HERSHEY_SIMPLEX, 0.55, cv::Scalar(255, 255, 255),
              1, cv::LINE_AA);
  return bgr;
}

}  // namespace edgeloc
