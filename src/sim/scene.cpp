#include "edgeloc/sim/scene.h"

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace edgeloc {
namespace sim {

namespace {

// The fixtures' downward lobe: a constant part (diffuser, reflections) and a cosine part.
constexpr double kLobeConstant = 0.3, kLobeCosine = 0.7;

/// Band-limited noise: sum of octaves of smoothed white noise, zero mean, unit-ish std.
cv::Mat fractalNoise(int w, int h, double base_scale_px, int octaves, cv::RNG& rng) {
  cv::Mat acc = cv::Mat::zeros(h, w, CV_32F);
  double amp = 1.0, scale = std::max(1.0, base_scale_px), total = 0.0;
  for (int o = 0; o < octaves; ++o) {
    const int sw = std::max(2, static_cast<int>(std::ceil(w / scale)) + 1);
    const int sh = std::max(2, static_cast<int>(std::ceil(h / scale)) + 1);
    cv::Mat small(sh, sw, CV_32F);
    rng.fill(small, cv::RNG::NORMAL, 0.0, 1.0);
    cv::Mat big;
    cv::resize(small, big, cv::Size(w, h), 0, 0, cv::INTER_CUBIC);
    acc += amp * big;
    total += amp * amp;
    amp *= 0.5;
    scale = std::max(1.0, scale / 2.0);
  }
  return acc / std::sqrt(total);
}

}  // namespace

cv::Mat makeTexture(Pattern pattern, int px_w, int px_h, double ppm, double albedo, uint64_t seed) {
  px_w = std::max(2, px_w);
  px_h = std::max(2, px_h);
  cv::RNG rng(seed ? seed : 1);
  const double base = albedo * 255.0;
  cv::Mat f(px_h, px_w, CV_32F, cv::Scalar(base));
  switch (pattern) {
    case Pattern::Plaster:
      f += 6.0 * fractalNoise(px_w, px_h, 0.4 * ppm, 4, rng);
      break;
    case Pattern::Concrete: {
      f += 10.0 * fractalNoise(px_w, px_h, 0.25 * ppm, 5, rng);
      cv::Mat speck(px_h, px_w, CV_32F);
      rng.fill(speck, cv::RNG::NORMAL, 0.0, 5.0);
      f += speck;
      break;
    }
    case Pattern::Wood: {
      // Grain runs along v (rows): stretched noise plus growth rings.
      cv::Mat n = fractalNoise(std::max(2, px_w / 8), px_h, 0.5 * ppm, 3, rng);
      cv::Mat grain;
      cv::resize(n, grain, cv::Size(px_w, px_h), 0, 0, cv::INTER_LINEAR);
      for (int r = 0; r < px_h; ++r)
        for (int c = 0; c < px_w; ++c)
          f.at<float>(r, c) +=
              12.0f * std::sin(c * 0.9f / std::max(1.0, 0.01 * ppm) + 4.0f * grain.at<float>(r, c));
      break;
    }
    case Pattern::Tiles: {
      // 0.30 m floor tiles with dark grout and per-tile shade.
      f += 5.0 * fractalNoise(px_w, px_h, 0.1 * ppm, 3, rng);
      const double tile = 0.30 * ppm;
      const int grout = std::max(1, static_cast<int>(std::round(0.006 * ppm)));
      for (int r = 0; r < px_h; ++r)
        for (int c = 0; c < px_w; ++c) {
          const int tr = static_cast<int>(r / tile), tc = static_cast<int>(c / tile);
          const uint32_t hsh = static_cast<uint32_t>(tr * 73856093u ^ tc * 19349663u ^ seed);
          f.at<float>(r, c) += static_cast<float>((hsh % 17) - 8.0);
          if (std::fmod(r, tile) < grout || std::fmod(c, tile) < grout) f.at<float>(r, c) *= 0.6f;
        }
      break;
    }
    case Pattern::Carpet: {
      cv::Mat speck(px_h, px_w, CV_32F);
      rng.fill(speck, cv::RNG::NORMAL, 0.0, 14.0);
      f += speck + 8.0 * fractalNoise(px_w, px_h, 0.2 * ppm, 3, rng);
      break;
    }
    case Pattern::Ceiling: {
      // 0.6 m acoustic panels with a thin frame and pitted surface.
      cv::Mat speck(px_h, px_w, CV_32F);
      rng.fill(speck, cv::RNG::NORMAL, 0.0, 6.0);
      f += speck;
      const double panel = 0.6 * ppm;
      const int frame = std::max(1, static_cast<int>(std::round(0.015 * ppm)));
      for (int r = 0; r < px_h; ++r)
        for (int c = 0; c < px_w; ++c)
          if (std::fmod(r, panel) < frame || std::fmod(c, panel) < frame) f.at<float>(r, c) *= 0.8f;
      break;
    }
  }
  cv::Mat out;
  f.convertTo(out, CV_8U);
  return out;
}

void shadeTexture(TexturedQuad& q, const std::vector<SceneLight>& lights, double ambient,
                  double exposure) {
  if (q.texture.empty()) return;
  const Eigen::Vector3d n = q.u.cross(q.v).normalized();
  // Irradiance on a coarse grid, then resized (shading is smooth).
  const int gw = std::max(2, std::min(q.texture.cols, static_cast<int>(q.width * 8) + 2));
  const int gh = std::max(2, std::min(q.texture.rows, static_cast<int>(q.height * 8) + 2));
  cv::Mat g(gh, gw, CV_32F);
  for (int r = 0; r < gh; ++r)
    for (int c = 0; c < gw; ++c) {
      const double a = q.width * c / (gw - 1),
                   b = q.height * (1.0 - static_cast<double>(r) / (gh - 1));
      const Eigen::Vector3d p = q.origin + a * q.u + b * q.v;
      double e = ambient;
      for (const SceneLight& l : lights) {
        const Eigen::Vector3d d = l.p - p;
        const double d2 = std::max(0.05, d.squaredNorm());
        const double cosn = n.dot(d) / std::sqrt(d2);
        if (cosn <= 0.0) continue;
        // Ceiling fixtures emit mostly downwards: radiant intensity I (a + b cos t) / (a + b / 2),
        // t the angle between the fixture's downward axis and the direction to the point
        // (-d / |d|, so cos t = d.z / |d|), normalised to the flux of an isotropic lamp of
        // intensity I into the lower half-space (the mean of cos t over it is 1/2).
        const double down = std::max(0.0, d.z() / std::sqrt(d2));
        e += l.intensity * cosn * (kLobeConstant + kLobeCosine * down) /
             (kLobeConstant + 0.5 * kLobeCosine) / d2;
      }
      g.at<float>(r, c) = static_cast<float>(std::min(1.6, e * exposure));
    }
  cv::Mat gain;
  cv::resize(g, gain, q.texture.size(), 0, 0, cv::INTER_LINEAR);
  cv::Mat f;
  q.texture.convertTo(f, CV_32F);
  f = f.mul(gain);
  f.convertTo(q.texture, CV_8U);
}

TexturedQuad wallQuad(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double z0, double z1) {
  TexturedQuad q;
  const Eigen::Vector2d d = b - a;
  q.origin = Eigen::Vector3d(a.x(), a.y(), z0);
  q.width = d.norm();
  q.height = z1 - z0;
  // Facing the left of a->b: normal = u x v must point left; with v = +z, u = -(a->b)...
  // so run the quad from b to a.
  q.origin = Eigen::Vector3d(b.x(), b.y(), z0);
  q.u = Eigen::Vector3d(-d.x(), -d.y(), 0.0).normalized();
  q.v = Eigen::Vector3d::UnitZ();
  return q;
}

TexturedQuad horizontalQuad(double x0, double y0, double x1, double y1, double z, bool facing_up) {
  TexturedQuad q;
  q.width = std::abs(x1 - x0);
  q.height = std::abs(y1 - y0);
  const double xa = std::min(x0, x1), ya = std::min(y0, y1), yb = std::max(y0, y1);
  if (facing_up) {
    q.origin = Eigen::Vector3d(xa, ya, z);
    q.u = Eigen::Vector3d::UnitX();
    q.v = Eigen::Vector3d::UnitY();
  } else {
    q.origin = Eigen::Vector3d(xa, yb, z);
    q.u = Eigen::Vector3d::UnitX();
    q.v = -Eigen::Vector3d::UnitY();
  }
  return q;
}

}  // namespace sim
}  // namespace edgeloc
