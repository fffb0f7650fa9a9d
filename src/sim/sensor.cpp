#include "edgeloc/sim/sensor.h"

#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>

namespace edgeloc {
namespace sim {

namespace {

void check(double v, double lo, double hi, const char* name, const char* unit) {
  if (!std::isfinite(v) || v < lo || v > hi)
    throw std::invalid_argument(std::string("sensor: ") + name + " must be in [" +
                                std::to_string(lo) + ", " + std::to_string(hi) + "] " + unit);
}

// A normalised line kernel along `d` [px] (bilinear splats of samples along the segment).
cv::Mat lineKernel(const cv::Point2d& d) {
  const double L = std::hypot(d.x, d.y);
  const int half = static_cast<int>(std::ceil(0.5 * std::max(std::abs(d.x), std::abs(d.y)))) + 1;
  cv::Mat k = cv::Mat::zeros(2 * half + 1, 2 * half + 1, CV_32F);
  const int n = std::max(2, static_cast<int>(std::ceil(4.0 * L)) + 1);
  for (int i = 0; i < n; ++i) {
    const double s = static_cast<double>(i) / (n - 1) - 0.5;
    const double x = half + s * d.x, y = half + s * d.y;
    const int x0 = static_cast<int>(std::floor(x)), y0 = static_cast<int>(std::floor(y));
    const double fx = x - x0, fy = y - y0;
    auto add = [&](int r, int c, double w) {
      if (r >= 0 && r < k.rows && c >= 0 && c < k.cols) k.at<float>(r, c) += static_cast<float>(w);
    };
    add(y0, x0, (1 - fx) * (1 - fy));
    add(y0, x0 + 1, fx * (1 - fy));
    add(y0 + 1, x0, (1 - fx) * fy);
    add(y0 + 1, x0 + 1, fx * fy);
  }
  k /= cv::sum(k)[0];
  return k;
}

}  // namespace

bool SensorOptions::physical() const {
  return electrons_per_dn > 0.0 || auto_exposure || motion_blur || vignetting > 0.0 ||
         right_gain_offset != 0.0 || sync_jitter > 0.0 || drop_rate > 0.0 || !light_events.empty();
}

void SensorOptions::validate() const {
  if (noise_sigma < 0.0 || noise_sigma > 50.0)
    throw std::invalid_argument("sensor: noise_sigma must be in [0, 50] grey levels");
  if (blur_sigma < 0.0 || blur_sigma > 5.0)
    throw std::invalid_argument("sensor: blur_sigma must be in [0, 5] px");
  if (exposure_jitter < 0.0 || exposure_jitter > 0.5)
    throw std::invalid_argument("sensor: exposure_jitter must be in [0, 0.5]");
  if (!(exposure_min > 0.0) || !(exposure_min <= gain) || !(gain <= exposure_max))
    throw std::invalid_argument("sensor: need 0 < exposure_min <= gain <= exposure_max");
  check(electrons_per_dn, 0.0, 1e4, "electrons_per_dn", "e-/DN");
  check(read_noise_e, 0.0, 1e4, "read_noise_e", "e-");
  if (read_noise_e > 0.0 && !(electrons_per_dn > 0.0))
    throw std::invalid_argument("sensor: read_noise_e needs electrons_per_dn > 0");
  check(ae_target, 10.0, 245.0, "ae_target", "DN");
  check(ae_rate, 0.01, 1.0, "ae_rate", "");
  check(exposure_ref, 1e-5, 1.0, "exposure_ref", "s");
  check(exposure_time_min, 1e-6, 1.0, "exposure_time_min", "s");
  check(exposure_time_max, exposure_time_min, 1.0, "exposure_time_max", "s");
  check(exposure_time, exposure_time_min, exposure_time_max, "exposure_time", "s");
  check(gain_max, 1.0, 64.0, "gain_max", "");
  check(vignetting, 0.0, 0.9, "vignetting", "");
  check(right_gain_offset, -0.5, 0.5, "right_gain_offset", "");
  check(sync_jitter, 0.0, 0.1, "sync_jitter", "s");
  check(drop_rate, 0.0, 0.5, "drop_rate", "");
  double prev = -1e300;
  for (size_t i = 0; i < light_events.size(); ++i) {
    const std::string k = "light_events[" + std::to_string(i) + "]";
    if (!std::isfinite(light_events[i].time) || light_events[i].time < 0.0)
      throw std::invalid_argument("sensor: " + k + ".time must be >= 0 s");
    if (light_events[i].time < prev)
      throw std::invalid_argument("sensor: " + k + ".time: events must be in time order");
    prev = light_events[i].time;
    if (!std::isfinite(light_events[i].factor) || !(light_events[i].factor >= 0.02) ||
        light_events[i].factor > 50.0)
      throw std::invalid_argument("sensor: " + k + ".factor must be in [0.02, 50]");
  }
}

SensorOptions SensorOptions::realistic() {
  SensorOptions o;
  o.noise_sigma = 0.0;        // replaced by shot and read noise
  o.exposure_jitter = 0.0;    // replaced by the auto-exposure loop
  o.blur_sigma = 0.6;         // optics and the sensor's pixel response
  o.electrons_per_dn = 45.0;  // ~11.5 ke- full well over 255 DN (1/3" VGA interline CCD)
  o.read_noise_e = 30.0;      // CCD read noise plus an analog frame grabber (~0.7 DN)
  o.auto_exposure = true;
  o.ae_target = 110.0;
  o.ae_rate = 0.3;
  o.exposure_ref = 0.010;
  o.exposure_time = 0.010;
  o.exposure_time_min = 0.0002;
  o.exposure_time_max = 0.030;
  o.gain_max = 8.0;  // 18 dB of AGC
  o.motion_blur = true;
  o.vignetting = 0.3;  // a 74 deg lens: light loss at the corners
  o.right_gain_offset = 0.03;
  o.sync_jitter = 0.001;
  o.drop_rate = 0.005;
  return o;
}

double SensorOptions::lightAt(double t) const {
  double f = 1.0;
  for (const LightEvent& e : light_events)
    if (t >= e.time) f *= e.factor;
  return f;
}

SensorModel::SensorModel(const SensorOptions& opt, uint64_t seed)
    : opt_(opt),
      rng_(seed),
      cvrng_(seed ? seed : 1),
      events_rng_(seed ^ 0x9e3779b97f4a7c15ull),
      gain_(opt.gain),
      exposure_(opt.exposure_time) {
  opt_.validate();
}

void SensorModel::nextFrame(double t) {
  if (!opt_.physical() || !opt_.auto_exposure) {
    std::normal_distribution<double> n01(0.0, 1.0);
    // Mean-reverting random walk of the automatic gain (the original model).
    gain_ += opt_.exposure_jitter * n01(rng_) - 0.1 * (gain_ - opt_.gain);
    gain_ = std::max(opt_.exposure_min, std::min(opt_.exposure_max, gain_));
  }
  if (!opt_.physical()) return;
  light_ = opt_.lightAt(t);
  if (opt_.auto_exposure && last_mean_ >= 0.0) {
    // Exposure first, analog gain when the exposure is at its limit (as camera AE does).
    const double ratio = opt_.ae_target / std::max(1.0, last_mean_);
    const double total = exposure_ * gain_ * std::pow(ratio, opt_.ae_rate);
    exposure_ = std::max(opt_.exposure_time_min, std::min(opt_.exposure_time_max, total));
    gain_ = std::max(1.0, std::min(opt_.gain_max, total / exposure_));
  }
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> n01(0.0, 1.0);
  for (bool& d : dropped_) d = opt_.drop_rate > 0.0 && u01(events_rng_) < opt_.drop_rate;
  right_delay_ = opt_.sync_jitter > 0.0 ? opt_.sync_jitter * n01(events_rng_) : 0.0;
}

cv::Mat SensorModel::distort(const cv::Mat& clean, const CameraInfo& info) {
  if (!opt_.apply_distortion || !info.hasDistortion()) return clean;
  DistortionMap* dm = nullptr;
  for (DistortionMap& m : maps_)
    if (m.info == &info && m.map1.size() == clean.size()) dm = &m;
  if (!dm) {
    maps_.push_back(DistortionMap{&info, cv::Mat(), cv::Mat()});
    dm = &maps_.back();
    // For each raw pixel, where it lies in the rectified (rendered) image.
    std::vector<cv::Point2f> raw;
    raw.reserve(static_cast<size_t>(clean.total()));
    for (int r = 0; r < clean.rows; ++r)
      for (int c = 0; c < clean.cols; ++c)
        raw.emplace_back(static_cast<float>(c), static_cast<float>(r));
    cv::Mat K(3, 3, CV_64F), R(3, 3, CV_64F), P(3, 4, CV_64F),
        D(1, static_cast<int>(info.D.size()), CV_64F);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) {
        K.at<double>(r, c) = info.K(r, c);
        R.at<double>(r, c) = info.R(r, c);
      }
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c) P.at<double>(r, c) = info.P(r, c);
    for (size_t i = 0; i < info.D.size(); ++i) D.at<double>(0, static_cast<int>(i)) = info.D[i];
    std::vector<cv::Point2f> rect;
    cv::undistortPoints(raw, rect, K, D, R, P.colRange(0, 3));
    dm->map1.create(clean.size(), CV_32F);
    dm->map2.create(clean.size(), CV_32F);
    for (int r = 0, i = 0; r < clean.rows; ++r)
      for (int c = 0; c < clean.cols; ++c, ++i) {
        dm->map1.at<float>(r, c) = rect[static_cast<size_t>(i)].x;
        dm->map2.at<float>(r, c) = rect[static_cast<size_t>(i)].y;
      }
  }
  cv::Mat d;
  cv::remap(clean, d, dm->map1, dm->map2, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0));
  return d;
}

cv::Mat SensorModel::apply(const cv::Mat& clean, const CameraInfo& info, int camera,
                           const cv::Point2d& blur_px) {
  const cv::Mat img = distort(clean, info);
  return opt_.physical() ? applyPhysical(img, camera, blur_px) : applyOriginal(img);
}

cv::Mat SensorModel::applyOriginal(const cv::Mat& img) {
  cv::Mat f;
  img.convertTo(f, CV_16S, gain_);
  if (opt_.blur_sigma > 0.0) cv::GaussianBlur(f, f, cv::Size(0, 0), opt_.blur_sigma);
  if (opt_.noise_sigma > 0.0) {
    // A noise field twice the image size, regenerated rarely; each frame uses a random window of
    // it (per-pixel noise at a fraction of the cost of drawing it anew).
    const int W = 2 * f.cols, H = 2 * f.rows;
    if (noise_.cols != W || noise_.rows != H || cvrng_.uniform(0, 50) == 0) {
      noise_.create(H, W, CV_16S);
      cvrng_.fill(noise_, cv::RNG::NORMAL, 0.0, opt_.noise_sigma);
    }
    const int x = cvrng_.uniform(0, W - f.cols), y = cvrng_.uniform(0, H - f.rows);
    f += noise_(cv::Rect(x, y, f.cols, f.rows));
  }
  cv::Mat out;
  f.convertTo(out, CV_8U);
  return out;
}

cv::Mat SensorModel::applyPhysical(const cv::Mat& img, int camera, const cv::Point2d& blur_px) {
  // Unity-gain signal [DN]: the clean render holds at the reference exposure and full light.
  const double scale =
      (exposure_ / opt_.exposure_ref) * light_ * (camera == 1 ? 1.0 + opt_.right_gain_offset : 1.0);
  cv::Mat f;
  img.convertTo(f, CV_32F, scale);
  if (opt_.vignetting > 0.0) {
    if (vignette_.size() != f.size()) {
      vignette_.create(f.size(), CV_32F);
      const double cx = 0.5 * (f.cols - 1), cy = 0.5 * (f.rows - 1);
      const double rc2 = cx * cx + cy * cy;
      for (int r = 0; r < f.rows; ++r)
        for (int c = 0; c < f.cols; ++c)
          vignette_.at<float>(r, c) = static_cast<float>(
              1.0 - opt_.vignetting * ((c - cx) * (c - cx) + (r - cy) * (r - cy)) / rc2);
    }
    f = f.mul(vignette_);
  }
  if (opt_.motion_blur && std::hypot(blur_px.x, blur_px.y) >= 0.25)
    cv::filter2D(f, f, -1, lineKernel(blur_px), cv::Point(-1, -1), 0, cv::BORDER_REPLICATE);
  if (opt_.blur_sigma > 0.0) cv::GaussianBlur(f, f, cv::Size(0, 0), opt_.blur_sigma);
  const bool shot = opt_.electrons_per_dn > 0.0;
  if (shot || opt_.noise_sigma > 0.0) {
    // A unit normal field twice the image size, regenerated now and then; each image uses a
    // random window of it.
    const int W = 2 * f.cols, H = 2 * f.rows;
    if (noise_.cols != W || noise_.rows != H || noise_.type() != CV_32F ||
        cvrng_.uniform(0, 50) == 0) {
      noise_.create(H, W, CV_32F);
      cvrng_.fill(noise_, cv::RNG::NORMAL, 0.0, 1.0);
    }
    auto window = [&] {
      const int x = cvrng_.uniform(0, W - f.cols), y = cvrng_.uniform(0, H - f.rows);
      return noise_(cv::Rect(x, y, f.cols, f.rows));
    };
    if (shot) {
      // Shot noise variance = signal [e-], read noise added in quadrature; in DN at unity gain.
      const double k = opt_.electrons_per_dn;
      const double full_well = 255.0 * k;  // the ADC's range at unity gain
      cv::Mat sd;
      cv::max(f, 0.0, sd);
      cv::min(sd, full_well / k, sd);
      sd = sd * (1.0 / k) + (opt_.read_noise_e * opt_.read_noise_e) / (k * k);
      cv::sqrt(sd, sd);
      f += sd.mul(window());
    }
    f *= gain_;
    if (opt_.noise_sigma > 0.0) f += opt_.noise_sigma * window();
  } else {
    f *= gain_;
  }
  cv::Mat out;
  f.convertTo(out, CV_8U);  // rounds and clips: 8-bit quantisation and saturation
  if (camera == 0) last_mean_ = cv::mean(out)[0];
  return out;
}

CameraInfo withLensDistortion(const CameraInfo& info, double k1, double k2) {
  if (info.hasDistortion()) return info;
  CameraInfo c = info;
  c.distortion_model = "plumb_bob";
  c.D = {k1, k2, 0.0, 0.0, 0.0};
  return c;
}

cv::Point2d imageMotion(const Eigen::Isometry3d& map_T_start, const Eigen::Isometry3d& map_T_end,
                        double fx, double fy, double depth) {
  const Eigen::Vector3d X = map_T_start * Eigen::Vector3d(0.0, 0.0, depth);
  const Eigen::Vector3d q = map_T_end.inverse() * X;
  if (!(q.z() > 1e-6)) return cv::Point2d(0, 0);
  return cv::Point2d(fx * q.x() / q.z(), fy * q.y() / q.z());
}

}  // namespace sim
}  // namespace edgeloc
