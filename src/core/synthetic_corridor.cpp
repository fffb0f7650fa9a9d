#include "edgeloc/core/synthetic_corridor.h"

#include <algorithm>
#include <cmath>
#include <random>

namespace edgeloc {

CorridorWorld CorridorWorld::random(unsigned seed, double x_from, double x_to) {
  CorridorWorld w;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> width(0.5, 1.4);
  std::uniform_int_distribution<int> grey(50, 210);
  auto fill = [&](std::vector<double>& xs, std::vector<uint8_t>& gs) {
    int g = grey(rng);
    gs.push_back(uint8_t(g));
    for (double x = x_from + width(rng) * 0.5; x < x_to; x += width(rng)) {
      xs.push_back(x);
      int h;
      do h = grey(rng);
      while (std::abs(h - g) < 35);
      g = h;
      gs.push_back(uint8_t(g));
    }
  };
  fill(w.left_panel_x, w.left_panel_grey);
  fill(w.right_panel_x, w.right_panel_grey);
  return w;
}

std::vector<Eigen::Vector2d> CorridorWorld::verticalEdges() const {
  std::vector<Eigen::Vector2d> out;
  for (double x : left_panel_x) out.emplace_back(x, half_width);
  for (double x : right_panel_x) out.emplace_back(x, -half_width);
  return out;
}

double CorridorWorld::shade(const Eigen::Vector3d& p) const {
  const double eps = 1e-6;
  if (p.z() <= eps) {  // floor with dark tile joints across the corridor
    const double fx = p.x() / tile - std::floor(p.x() / tile);
    return (fx < 0.03) ? 40.0 : 120.0;
  }
  if (p.z() >= ceiling - eps) return 230.0;
  if (p.x() >= end_x - eps) return 150.0;
  if (p.z() < baseboard) return 25.0;
  const bool left = p.y() > 0;
  const auto& xs = left ? left_panel_x : right_panel_x;
  const auto& gs = left ? left_panel_grey : right_panel_grey;
  const size_t i = size_t(std::upper_bound(xs.begin(), xs.end(), p.x()) - xs.begin());
  return gs.empty() ? 128.0 : gs[std::min(i, gs.size() - 1)];
}

cv::Mat renderCorridor(const CorridorWorld& w, const Eigen::Isometry3d& T, const StereoModel& cam,
                       double noise_sigma, unsigned seed, int ss) {
  ss = std::max(1, ss);
  cv::Mat img(cam.height, cam.width, CV_32F);
  const Eigen::Matrix3d R = T.linear();
  const Eigen::Vector3d c = T.translation();
  for (int v = 0; v < cam.height; ++v) {
    float* row = img.ptr<float>(v);
    for (int u = 0; u < cam.width; ++u) {
      double acc = 0;
      for (int a = 0; a < ss; ++a)
        for (int b = 0; b < ss; ++b) {
          const double uu = u - 0.5 + (b + 0.5) / ss, vv = v - 0.5 + (a + 0.5) / ss;
          const Eigen::Vector3d d =
              R * Eigen::Vector3d((uu - cam.cx) / cam.fx, (vv - cam.cy) / cam.fy, 1.0);
          double t = 1e30;
          if (d.y() > 1e-12) t = std::min(t, (w.half_width - c.y()) / d.y());
          if (d.y() < -1e-12) t = std::min(t, (-w.half_width - c.y()) / d.y());
          if (d.z() < -1e-12) t = std::min(t, -c.z() / d.z());
          if (d.z() > 1e-12) t = std::min(t, (w.ceiling - c.z()) / d.z());
          if (d.x() > 1e-12) t = std::min(t, (w.end_x - c.x()) / d.x());
          acc += t < 1e29 ? w.shade(c + t * d) : 0.0;
        }
      row[u] = float(acc / (ss * ss));
    }
  }
  if (noise_sigma > 0) {
    cv::Mat noise(img.size(), CV_32F);
    cv::RNG rng(seed);
    rng.fill(noise, cv::RNG::NORMAL, 0.0, noise_sigma);
    img += noise;
  }
  cv::Mat out;
  img.convertTo(out, CV_8U);
  return out;
}

}  // namespace edgeloc
