// Online heading offset: the tracked heading minus the base's true heading, from the course over
// ground. A yaw error of the head's calibration on the pan-tilt unit (or of the pan encoder's
// zero) turns the vanishing-point heading and the stereo edges alike, so the registrations still
// place the base right and only the heading is off, in every view: a single view cannot see it.
// The filter adds its own lean (docs/localization.md, "The heading offset"). The course over
// ground shows both: a synchro-drive (or differential) base drives along its own heading, so
// over a straight stretch the rotation that turns the odometry's displacement onto the registered
// one is the truth's rotation odom -> map, while the tracked heading against the odometry's gives
// that rotation plus the offset (averaged over the stretch, each fix weighted by the odometry
// travel since the one before: a wait is one place, and the mean follows an odometry heading
// that drifts along the stretch as the chord does). The difference, per stretch the mean of its
// fixes' (each from the stretch's start, weighted by its length squared), then least squares over
// the stretches, each weighted by its length squared (the registration noise does not grow with
// the length), with a prior of 0 that weighs as one stretch of prior_length, is the offset.
// ROS-free.
#pragma once

#include "edgeloc/core/geometry.h"

namespace edgeloc {

struct HeadingOffsetOptions {
  bool enabled = true;       ///< false: offset() is always 0
  double min_stretch = 1.0;  ///< a stretch counts from this much odometry travel [m]
  double max_turn =
      deg2rad(5.0);  ///< the odometry turned this much from the stretch's start: new one [rad]
  /// The odometry turned this much since the last fix: the base is turning (or slipped), and a
  /// mature map fused across the turn registers centimetres sideways; the stretch ends before
  /// that fix [rad].
  double max_turn_step = deg2rad(0.5);
  double prior_length = 3.0;  ///< the prior (offset 0) weighs as one stretch this long [m]
  /// |offset| at most; a fix whose stretch gives more is not used (a registration on another
  /// door, a slip sideways) [rad].
  double max_offset = deg2rad(3.0);
  /// Throws std::invalid_argument naming the offending field.
  void validate() const;
};

class HeadingOffsetEstimator {
 public:
  explicit HeadingOffsetEstimator(const HeadingOffsetOptions& o = HeadingOffsetOptions());

  /// A registered position (map -> base_link) that the tracker used, with the heading as
  /// tracked after the update (before the offset is removed), and the odometry pose
  /// (odom -> base_link) at its stamp.
  void addFix(const Pose2& registered, const Pose2& odom);
  /// The open stretch ends without counting beyond its last fix (a kidnap, a switch of place,
  /// a new initial pose): the next fix starts a new one.
  void breakStretch();

  /// The tracked heading minus the base's true heading [rad], within +- max_offset; 0 when
  /// disabled.
  double offset() const;
  /// Odometry travel [m] that the estimate rests on (the stretches so far, the open one too).
  double support() const;
  const HeadingOffsetOptions& options() const { return opt_; }

 private:
  HeadingOffsetOptions opt_;
  bool open_ = false, have_last_ = false;
  Pose2 start_registered_, start_odom_, last_odom_;
  /// The open stretch's rotation odom -> map by the tracked headings: the first fix's (rho0_),
  /// and the travel-weighted sum of the later ones' differences from it (and that travel).
  double rho0_ = 0.0, rho_sum_ = 0.0, rho_travel_ = 0.0;
  double open_length_ = 0.0;  ///< the open stretch's length at its last good fix [m]
  double open_offset_ = 0.0;  ///< its offset: the fixes' own, weighted by length^2 [rad]
  double fixes_ll_ = 0.0, fixes_llo_ = 0.0;             ///< those sums: length^2, length^2 * offset
  double sum_ll_ = 0.0, sum_llo_ = 0.0, travel_ = 0.0;  ///< closed: sum L^2, L^2 offset, L
};

}  // namespace edgeloc
