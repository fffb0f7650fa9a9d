// The camera sensor model of the simulator: what a real CCD or CMOS camera does to the clean
// renders (docs/simulator.md, "Sensor model"). ROS-free.
//
// Two levels. The original model (the defaults, every shipped scenario): a gain random walk,
// Gaussian blur, additive Gaussian noise and optional lens distortion. The physical model, on
// when any of its options is set (`SensorOptions::realistic()` sets all of them; scenario key
// `sensor: {preset: realistic}`), follows the EMVA 1288 linear camera model:
//   signal [e-]  = clean [DN at the reference exposure] * (t_exp / t_ref) * light(t) * vignette(x)
//                  * electrons_per_dn            (then motion blur and the optics' blur)
//   noise [e-]   = sqrt(signal + read_noise_e^2)  (shot noise, Poisson as Gaussian, plus read
//   noise) output [DN]  = round(gain * (signal + noise) / electrons_per_dn), clipped to 0..255
// with an auto-exposure loop that drives the mean of the previous frame to a target first with
// the exposure time, then with the analog gain (so dim scenes get longer exposures, more motion
// blur, and then more gain, more noise), scene light changes at given times, a left/right gain
// offset, a right-camera trigger jitter and dropped images.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <opencv2/core.hpp>
#include <random>
#include <vector>

#include "edgeloc/core/camera.h"

namespace edgeloc {
namespace sim {

/// A step change of the scene's illumination (a light switched on or off): from `time` [s] on,
/// the light reaching the camera is multiplied by `factor` (relative to the world's lighting).
struct LightEvent {
  double time = 0.0;    ///< [s] since the start of the run
  double factor = 1.0;  ///< > 0; multiplies the illumination from then on
};

struct SensorOptions {
  // --- the original model (defaults unchanged) ---
  double noise_sigma = 2.0;       ///< additive Gaussian noise [grey levels]
  double blur_sigma = 0.6;        ///< Gaussian blur of the optics [px]; 0 disables
  double exposure_jitter = 0.04;  ///< relative frame-to-frame gain change (random walk step)
  double exposure_min = 0.75, exposure_max = 1.25;  ///< limits of the jittered gain
  double gain = 1.0;                                ///< nominal gain of the jitter model
  bool apply_distortion = true;  ///< distort with camera_info D when it is non-zero
  // --- the physical model (all off by default) ---
  double electrons_per_dn = 0.0;  ///< conversion at unity gain [e-/DN]; 0: no shot noise
  double read_noise_e = 0.0;      ///< read (and readout chain) noise [e-]; needs electrons_per_dn
  bool auto_exposure = false;     ///< exposure time and gain follow the scene
  double ae_target = 110.0;       ///< auto-exposure target of the image mean [DN]
  double ae_rate = 0.3;           ///< fraction of the log brightness error corrected per frame
  double exposure_ref = 0.010;    ///< [s] exposure at which the clean render's levels hold
  double exposure_time = 0.010;   ///< [s] start (and, without auto_exposure, fixed) exposure
  double exposure_time_min = 0.0002, exposure_time_max = 0.030;  ///< [s]
  double gain_max = 8.0;           ///< analog gain limit of the auto-exposure (8 = 18 dB)
  bool motion_blur = false;        ///< integrate the camera's motion over the exposure
  double vignetting = 0.0;         ///< relative light loss at the image corners (0..0.9)
  double right_gain_offset = 0.0;  ///< right camera's relative response against the left
  double sync_jitter = 0.0;        ///< [s] std of the right camera's trigger against the left
  double drop_rate = 0.0;          ///< probability that one camera's image is lost (each camera)
  std::vector<LightEvent> light_events;  ///< illumination changes, in time order

  /// True when any option of the physical model is on.
  bool physical() const;
  /// Throws std::invalid_argument naming the field.
  void validate() const;
  /// The realistic preset: a 640x480 CCD on a B21 with auto-exposure (values and their sources
  /// in docs/simulator.md, "Sensor model").
  static SensorOptions realistic();
  /// The illumination factor at time t [s] (product of the events up to t).
  double lightAt(double t) const;
};

/// Exposure, blur, noise, vignetting and lens distortion applied to clean renders of a pair.
class SensorModel {
 public:
  SensorModel(const SensorOptions& opt, uint64_t seed);
  /// Starts the frame exposed at time t [s]: advances the exposure control (from the previous
  /// frame's left image) and draws the frame's random events (drops, trigger jitter).
  void nextFrame(double t = 0.0);
  /// Gain of the original model, or analog gain of the physical model.
  double currentGain() const { return gain_; }
  /// Exposure time of this frame [s] (the fixed `exposure_time` without auto-exposure).
  double exposureTime() const { return exposure_; }
  /// Whether camera 0 (left) or 1 (right) loses this frame's image.
  bool dropped(int camera) const { return dropped_[camera ? 1 : 0]; }
  /// Trigger offset of the right camera in this frame [s].
  double rightDelay() const { return right_delay_; }
  /// Applies the model to one clean image of camera 0 (left) or 1 (right); `info` provides the
  /// distortion (when enabled), `blur_px` the image motion over the exposure [px] (motion blur).
  cv::Mat apply(const cv::Mat& clean, const CameraInfo& info, int camera = 0,
                const cv::Point2d& blur_px = cv::Point2d(0, 0));

 private:
  cv::Mat distort(const cv::Mat& clean, const CameraInfo& info);
  cv::Mat applyOriginal(const cv::Mat& img);
  cv::Mat applyPhysical(const cv::Mat& img, int camera, const cv::Point2d& blur_px);

  SensorOptions opt_;
  std::mt19937_64 rng_;
  cv::RNG cvrng_;
  std::mt19937_64 events_rng_;  ///< drops and jitter (a separate stream: the original is unchanged)
  double gain_ = 1.0;
  double exposure_ = 0.010;
  double light_ = 1.0;
  double last_mean_ = -1.0;  ///< mean of the last left output [DN]; < 0 before the first
  bool dropped_[2] = {false, false};
  double right_delay_ = 0.0;
  cv::Mat noise_;
  cv::Mat vignette_;  ///< per-pixel factor (CV_32F)
  struct DistortionMap {
    const CameraInfo* info;
    cv::Mat map1, map2;
  };
  std::vector<DistortionMap> maps_;  ///< one per camera (left, right)
};

/// The camera_info with a typical plumb_bob barrel distortion of a 74 deg lens (k1, k2) when it
/// has none (it is returned unchanged otherwise): the raw images are then distorted and the
/// replay rectifies them, as on the robot.
CameraInfo withLensDistortion(const CameraInfo& info, double k1 = -0.28, double k2 = 0.08);

/// Image motion [px] of the centre of view over an exposure, for a camera moving from
/// map_T_start to map_T_end (REP-103 optical frames) with focal lengths fx, fy [px]: the point on
/// the optical axis at `depth` [m] at the start, projected at the end. Rotation dominates indoors.
cv::Point2d imageMotion(const Eigen::Isometry3d& map_T_start, const Eigen::Isometry3d& map_T_end,
                        double fx, double fy, double depth = 3.0);

}  // namespace sim
}  // namespace edgeloc
