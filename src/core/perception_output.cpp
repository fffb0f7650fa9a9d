#include "edgeloc/core/perception_output.h"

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
  return m;
}

}  // namespace edgeloc
