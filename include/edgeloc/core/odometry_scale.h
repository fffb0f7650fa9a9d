// Online odometry scale: how many true metres the base drives per metre the odometry reports,
// from the registered positions the tracker uses. A wheel a little larger than its nominal
// radius (wear, tyre pressure, load) makes the odometry over- or under-report every metre;
// the Kalman prediction then runs ahead of (or behind) the truth by a little each cycle, and
// the registrations, weighted down for being seen again and again, pull it back only partly:
// a bias along the direction of travel of about 0.75 cm per 1 % of scale error on the
// simulated hallway (docs/benchmarks.md, "Robustness matrix"). The estimate compares, on
// straight stretches, the registered displacement with the odometry's (a constant offset of
// the registrations cancels in the difference): least squares over the stretches, each
// weighted by its length squared (the registration noise does not grow with the length), with
// a prior of scale 1 that weighs as one stretch of prior_length. ROS-free.
#pragma once

#include "edgeloc/core/geometry.h"

namespace edgeloc {

struct OdometryScaleOptions {
  bool enabled = true;       ///< false: scale() is always 1
  double min_stretch = 1.0;  ///< a stretch counts from this much odometry travel [m]
  double max_turn =
      deg2rad(5.0);           ///< the odometry turned this much from the start: new stretch [rad]
  double prior_length = 3.0;  ///< the prior (scale 1) weighs as one stretch this long [m]
  /// |scale - 1| at most; a fix whose stretch ratio is beyond it is not used (a registration
  /// on another door, a carry) [-].
  double max_correction = 0.05;
  /// Throws std::invalid_argument naming the offending field.
  void validate() const;
};

class OdometryScaleEstimator {
 public:
  explicit OdometryScaleEstimator(const OdometryScaleOptions& o = OdometryScaleOptions());

  /// A registered pose (map -> base_link) that the tracker used, and the odometry pose
  /// (odom -> base_link) at its stamp.
  void addFix(const Pose2& registered, const Pose2& odom);
  /// The open stretch ends without counting beyond its last fix (a kidnap, a switch of place,
  /// a new initial pose, a time jump): the next fix starts a new one.
  void breakStretch();

  /// True metres per odometry metre, within 1 +- max_correction; 1 when disabled (nothing is
  /// learnt).
  double scale() const;
  /// Odometry travel [m] that the estimate rests on (the stretches so far, the open one too).
  double support() const;
  const OdometryScaleOptions& options() const { return opt_; }

 private:
  OdometryScaleOptions opt_;
  bool open_ = false;
  Pose2 start_registered_, start_odom_;
  double open_odom_ = 0.0, open_registered_ = 0.0;     ///< the open stretch's last good fix [m]
  double sum_or_ = 0.0, sum_oo_ = 0.0, travel_ = 0.0;  ///< the closed stretches
};

}  // namespace edgeloc
