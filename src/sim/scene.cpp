#include "edgeloc/sim/scene.h"

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace edgeloc {
namespace sim {

namespace {

// The fixtures' downward lobe: a constant part (diffuser, reflections) and a cosine part.
constexpr double kLobeConstant = 0.3, kLobeCosine = 0.7;
constexpr double kPiMarble = 3.14159265358979323846;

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

// A hash of integer lattice coordinates and a seed, uniform in [-1, 1].
double latticeValue(int64_t i, int64_t j, uint64_t seed) {
  uint64_t h = seed * 0x9E3779B97F4A7C15ull;
  h ^= static_cast<uint64_t>(i) * 0xBF58476D1CE4E5B9ull;
  h = (h ^ (h >> 31)) * 0x94D049BB133111EBull;
  h ^= static_cast<uint64_t>(j) * 0xD6E8FEB86659FD93ull;
  h = (h ^ (h >> 29)) * 0xBF58476D1CE4E5B9ull;
  h ^= h >> 32;
  return static_cast<double>(h & 0xFFFFFFull) / static_cast<double>(0xFFFFFF) * 2.0 - 1.0;
}

// Value noise of the plane (smoothstep between lattice values), continuous everywhere.
double valueNoise(double x, double y, uint64_t seed) {
  const double fx = std::floor(x), fy = std::floor(y);
  const int64_t i = static_cast<int64_t>(fx), j = static_cast<int64_t>(fy);
  const double a = x - fx, b = y - fy;
  const double sa = a * a * (3 - 2 * a), sb = b * b * (3 - 2 * b);
  const double v00 = latticeValue(i, j, seed), v10 = latticeValue(i + 1, j, seed),
               v01 = latticeValue(i, j + 1, seed), v11 = latticeValue(i + 1, j + 1, seed);
  return (1 - sb) * ((1 - sa) * v00 + sa * v10) + sb * ((1 - sa) * v01 + sa * v11);
}

// Fractal sum of value noise (4 octaves, gain 0.5), roughly in [-1, 1].
double fbm(double x, double y, uint64_t seed) {
  double acc = 0.0, amp = 0.5, f = 1.0;
  for (int o = 0; o < 4; ++o) {
    acc += amp * valueNoise(x * f, y * f, seed + 101 * o);
    amp *= 0.5;
    f *= 2.0;
  }
  return acc / 0.9375;
}

// Length of [x0, x1] covered by the joints [k p, k p + w] (all integers k), over x1 - x0.
double jointCoverage(double x0, double x1, double p, double w) {
  auto cum = [p, w](double x) {
    const double k = std::floor(x / p);
    return k * w + std::min(x - k * p, w);
  };
  return x1 > x0 ? std::max(0.0, std::min(1.0, (cum(x1) - cum(x0)) / (x1 - x0))) : 0.0;
}

}  // namespace

TexelFrame texelFrameOf(const TexturedQuad& q, int px_w, int px_h) {
  TexelFrame f;
  const Eigen::Vector3d u = q.u.normalized(), v = q.v.normalized();
  f.s0 = q.origin.dot(u);
  f.ds = q.width / std::max(1, px_w);
  f.t0 = q.origin.dot(v) + q.height;
  f.dt = q.height / std::max(1, px_h);
  return f;
}

cv::Mat makeBrickTexture(int px_w, int px_h, const TexelFrame& f, double albedo,
                         const BrickMaterial& m, uint64_t seed) {
  px_w = std::max(2, px_w);
  px_h = std::max(2, px_h);
  const double course = m.brick_height + m.joint, period = m.brick_length + m.joint;
  const double mortar = std::max(
      0.0, std::min(1.0, 0.299 * m.mortar.x() + 0.587 * m.mortar.y() + 0.114 * m.mortar.z()));
  cv::Mat out(px_h, px_w, CV_8U);
  for (int r = 0; r < px_h; ++r) {
    const double t = f.t0 - (r + 0.5) * f.dt;
    const double bed = jointCoverage(t - 0.5 * f.dt, t + 0.5 * f.dt, course, m.joint);
    const int64_t k = static_cast<int64_t>(std::floor(t / course));
    const double shift = (k & 1) ? 0.5 * period : 0.0;
    for (int c = 0; c < px_w; ++c) {
      const double s = f.s0 + (c + 0.5) * f.ds + shift;
      const double head = jointCoverage(s - 0.5 * f.ds, s + 0.5 * f.ds, period, m.joint);
      const double mf = bed + head - bed * head;
      const int64_t b = static_cast<int64_t>(std::floor(s / period));
      // Each brick its own shade (+-10 %), a fine grain (+-4 %, 1 cm) on brick and mortar.
      const double shade = 1.0 + 0.10 * latticeValue(k, b, seed);
      const double grain = 1.0 + 0.04 * valueNoise(s / 0.01, t / 0.01, seed + 7);
      const double g = ((1.0 - mf) * albedo * shade + mf * mortar) * grain * 255.0;
      out.at<uint8_t>(r, c) = cv::saturate_cast<uint8_t>(g);
    }
  }
  return out;
}

cv::Mat makeMarbleTexture(int px_w, int px_h, const TexelFrame& f, double albedo,
                          const MarbleMaterial& m, uint64_t seed) {
  px_w = std::max(2, px_w);
  px_h = std::max(2, px_h);
  const double angle = 0.35 + 0.8 * (0.5 + 0.5 * latticeValue(17, 23, seed));  // 20-66 deg
  const double ca = std::cos(angle), sa = std::sin(angle);
  const double sp = m.vein_spacing, scale = 1.0 / (1.5 * sp);  // noise features ~1.5 spacings
  auto phase = [&](double s, double t) {
    return kPiMarble * (s * ca + t * sa) / sp +
           kPiMarble * m.turbulence * fbm(s * scale, t * scale, seed);
  };
  // A vein is exp(-(d / hw)^2) deep at distance d from its centre line, hw half its width (its
  // full width at 1/e is vein_width), widened to at least half a texel with the same area.
  const double texel = std::max(f.ds, f.dt), hw0 = 0.5 * m.vein_width;
  const double w = std::sqrt(hw0 * hw0 + 0.25 * texel * texel);
  const double depth = m.vein_depth * hw0 / w;
  const double h = 0.5 * texel;
  cv::Mat out(px_h, px_w, CV_8U);
  for (int r = 0; r < px_h; ++r) {
    const double t = f.t0 - (r + 0.5) * f.dt;
    for (int c = 0; c < px_w; ++c) {
      const double s = f.s0 + (c + 0.5) * f.ds;
      const double ph = phase(s, t);
      const double gs = (phase(s + h, t) - phase(s - h, t)) / (2 * h);
      const double gt = (phase(s, t + h) - phase(s, t - h)) / (2 * h);
      const double grad = std::max(1e-6, std::sqrt(gs * gs + gt * gt));
      // Distance to the nearest zero line of sin(phase): |phase - n pi| / |grad phase|.
      const double psi = ph - kPiMarble * std::round(ph / kPiMarble);
      const double d = std::abs(psi) / grad;
      const double vein = depth * std::exp(-(d / w) * (d / w));
      const double cloud = 1.0 + 0.03 * fbm(s / (0.5 * sp), t / (0.5 * sp), seed + 3);
      out.at<uint8_t>(r, c) = cv::saturate_cast<uint8_t>(albedo * cloud * (1.0 - vein) * 255.0);
    }
  }
  return out;
}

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
