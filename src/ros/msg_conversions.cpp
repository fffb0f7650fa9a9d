#include "edgeloc/ros/msg_conversions.h"

namespace edgeloc {
namespace ros_conv {

edgeloc::EdgePoint toMsg(const FloorPoint& p) {
  edgeloc::EdgePoint m;
  m.x = p.p.x();
  m.y = p.p.y();
  m.covariance = {p.cov(0, 0), p.cov(0, 1), p.cov(1, 0), p.cov(1, 1)};
  m.contrast = p.contrast;
  m.contrast_sign = p.contrast_sign;
  m.length_px = p.length_px;
  m.height_span = p.height_span;
  m.score = p.score;
  m.observations = p.observations;
  return m;
}

FloorPoint fromMsg(const edgeloc::EdgePoint& m) {
  FloorPoint p;
  p.p = Eigen::Vector2d(m.x, m.y);
  p.cov << m.covariance[0], m.covariance[1], m.covariance[2], m.covariance[3];
  p.contrast = m.contrast;
  p.contrast_sign = m.contrast_sign;
  p.length_px = m.length_px;
  p.height_span = m.height_span;
  p.score = m.score;
  p.observations = m.observations;
  return p;
}

edgeloc::FieldOfView toMsg(const ViewCone& v) {
  edgeloc::FieldOfView m;
  m.x = v.origin.x();
  m.y = v.origin.y();
  m.yaw = v.yaw;
  m.half_fov = v.half_fov;
  m.min_depth = v.min_depth;
  m.max_depth = v.max_depth;
  return m;
}

ViewCone fromMsg(const edgeloc::FieldOfView& m) {
  ViewCone v;
  v.origin = Eigen::Vector2d(m.x, m.y);
  v.yaw = m.yaw;
  v.half_fov = m.half_fov;
  v.min_depth = m.min_depth;
  v.max_depth = m.max_depth;
  return v;
}

edgeloc::WallLine toMsg(const WallSegment& w) {
  edgeloc::WallLine m;
  m.ax = w.a.x();
  m.ay = w.a.y();
  m.bx = w.b.x();
  m.by = w.b.y();
  m.normal_x = w.normal.x();
  m.normal_y = w.normal.y();
  m.sigma_normal = w.sigma_normal;
  m.sigma_along = w.sigma_along;
  m.covariance = {w.cov(0, 0), w.cov(0, 1), w.cov(1, 0), w.cov(1, 1)};
  m.length_px = w.length_px;
  m.contrast = w.contrast;
  m.contrast_sign = w.contrast_sign;
  m.group = w.group;
  m.stereo_checked = w.stereo_checked;
  m.disparity_residual_px = w.disparity_residual_px;
  m.observations = w.observations;
  return m;
}

WallSegment fromMsg(const edgeloc::WallLine& m) {
  WallSegment w;
  w.a = Eigen::Vector2d(m.ax, m.ay);
  w.b = Eigen::Vector2d(m.bx, m.by);
  w.normal = Eigen::Vector2d(m.normal_x, m.normal_y);
  w.sigma_normal = m.sigma_normal;
  w.sigma_along = m.sigma_along;
  w.cov << m.covariance[0], m.covariance[1], m.covariance[2], m.covariance[3];
  w.length_px = m.length_px;
  w.contrast = m.contrast;
  w.contrast_sign = m.contrast_sign;
  w.group = m.group;
  w.stereo_checked = m.stereo_checked;
  w.disparity_residual_px = m.disparity_residual_px;
  w.observations = m.observations;
  return w;
}

edgeloc::LocalEdgeMap toMsg(const LocalMap& m, const std::string& frame_id) {
  edgeloc::LocalEdgeMap out;
  out.header.stamp = ros::Time(m.stamp);
  out.header.frame_id = frame_id;
  out.points.reserve(m.points.size());
  for (const auto& p : m.points) out.points.push_back(toMsg(p));
  for (const auto& v : m.views) out.views.push_back(toMsg(v));
  for (const auto& w : m.walls) out.walls.push_back(toMsg(w));
  return out;
}

LocalMap fromMsg(const edgeloc::LocalEdgeMap& m) {
  LocalMap out;
  out.stamp = m.header.stamp.toSec();
  out.points.reserve(m.points.size());
  for (const auto& p : m.points) out.points.push_back(fromMsg(p));
  // A view that is not usable (an old recorder, a hostile message) is dropped: the localizer
  // then has no negative evidence from it, never a wrong one.
  for (const auto& v : m.views)
    if (fromMsg(v).valid()) out.views.push_back(fromMsg(v));
  // The same for a wall segment (non-finite, no length, not a unit normal, no positive std).
  for (const auto& w : m.walls)
    if (fromMsg(w).valid()) out.walls.push_back(fromMsg(w));
  return out;
}

edgeloc::HeadingObservation toMsg(const HeadingObs& h, const std::string& frame_id) {
  edgeloc::HeadingObservation m;
  m.header.stamp = ros::Time(h.stamp);
  m.header.frame_id = frame_id;
  m.heading = h.heading;
  m.variance = h.variance;
  m.camera_roll = h.camera_roll;
  m.camera_pitch = h.camera_pitch;
  m.supporting_lines = h.supporting_lines;
  m.valid = h.valid;
  return m;
}

HeadingObs fromMsg(const edgeloc::HeadingObservation& m) {
  HeadingObs h;
  h.stamp = m.header.stamp.toSec();
  h.heading = m.heading;
  h.variance = m.variance;
  h.camera_roll = m.camera_roll;
  h.camera_pitch = m.camera_pitch;
  h.supporting_lines = m.supporting_lines;
  h.valid = m.valid;
  return h;
}

edgeloc::MatureLocalMap toMsg(const MatureMap& m, const std::string& frame_id) {
  edgeloc::MatureLocalMap out;
  out.header.stamp = ros::Time(m.stamp);
  out.header.frame_id = frame_id;
  out.points.reserve(m.points.size());
  for (const auto& p : m.points) out.points.push_back(toMsg(p));
  out.maps_merged = m.maps_merged;
  out.distance_travelled = m.distance_travelled;
  out.heading = toMsg(m.heading, "");
  for (const auto& v : m.views) out.views.push_back(toMsg(v));
  for (const auto& w : m.walls) out.walls.push_back(toMsg(w));
  return out;
}

MatureMap fromMsg(const edgeloc::MatureLocalMap& m) {
  MatureMap out;
  out.stamp = m.header.stamp.toSec();
  out.points.reserve(m.points.size());
  for (const auto& p : m.points) out.points.push_back(fromMsg(p));
  out.maps_merged = m.maps_merged;
  out.distance_travelled = m.distance_travelled;
  out.heading = fromMsg(m.heading);
  for (const auto& v : m.views)
    if (fromMsg(v).valid()) out.views.push_back(fromMsg(v));
  for (const auto& w : m.walls)
    if (fromMsg(w).valid()) out.walls.push_back(fromMsg(w));
  return out;
}

}  // namespace ros_conv
}  // namespace edgeloc
