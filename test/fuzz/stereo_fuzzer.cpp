// libFuzzer: one image-to-local-map step, EdgeStereoProcessor::process() on a fuzzed small mono8
// stereo pair (byte 0: width 16..111 px, byte 1: height 16..79 px, byte 2: pan, byte 3: tilt,
// then the left and the right image, the input repeated to fill them). It must never throw,
// and every floor point it returns must be finite with a finite covariance.
#include <opencv2/core.hpp>

#include "edgeloc/core/edge_stereo.h"
#include "fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 5 || size > 40000) return 0;
  static const edgeloc::EdgeStereoProcessor proc{edgeloc::EdgeStereoOptions()};
  const int w = 16 + data[0] % 96, h = 16 + data[1] % 64;
  const double pan = (data[2] - 128) / 128.0 * 1.5, tilt = (data[3] - 128) / 128.0 * 0.5;
  const std::uint8_t* px = data + 4;
  const std::size_t n = size - 4;
  cv::Mat left(h, w, CV_8UC1), right(h, w, CV_8UC1);
  for (int i = 0; i < w * h; ++i) {
    left.data[i] = px[i % n];
    right.data[i] = px[(w * h + i) % n];
  }
  edgeloc::StereoModel m;
  m.fx = m.fy = 0.8 * w;
  m.cx = w / 2.0;
  m.cy = h / 2.0;
  m.baseline = 0.2;
  m.width = w;
  m.height = h;
  // Optical (z forward, x right, y down) to base_link (x forward, y left, z up), 1.2 m up,
  // turned by the pan-tilt unit.
  Eigen::Matrix3d R;
  R << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(pan, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitY()))
                   .toRotationMatrix() *
               R;
  T.translation() = Eigen::Vector3d(0.0, 0.0, 1.2);
  edgeloc::EdgeStereoResult r;
  try {
    r = proc.process(left, right, m, T);
  } catch (const std::exception& e) {
    edgeloc_fuzz::finding(std::string("EdgeStereoProcessor::process threw: ") + e.what());
  }
  for (const auto& p : r.floor_points)
    if (!p.xy.allFinite() || !p.covariance.allFinite() || !std::isfinite(p.depth))
      edgeloc_fuzz::finding("a non-finite floor point");
  if (r.heading.valid && (!std::isfinite(r.heading.heading) || !std::isfinite(r.heading.variance)))
    edgeloc_fuzz::finding("a non-finite heading");
  return 0;
}
