// Retroactive pose update (thesis step 8): the pose found for the mature local map's stamp
// t(n-1) and the odometry at t(n-1) give the correction map -> odom, which holds for every later
// odometry pose, so the robot never stops to localize. ROS-free; the Localization nodelet
// republishes the latest correction on a timer.
#pragma once

#include "edgeloc/core/geometry.h"

namespace edgeloc {

/// map_T_odom = map_T_base(t) * inverse(odom_T_base(t)).
Pose2 mapToOdom(const Pose2& map_T_base, const Pose2& odom_T_base);

/// Holds the latest map -> odom correction and applies it to later odometry.
class RetroactiveCorrection {
 public:
  /// Stores the correction from a registration at `stamp` [s]. Corrections older than the
  /// current one are ignored (returns false).
  bool update(double stamp, const Pose2& map_T_base, const Pose2& odom_T_base);
  /// map -> base_link now, from the odometry now.
  Pose2 mapToBase(const Pose2& odom_T_base_now) const { return map_T_odom_ * odom_T_base_now; }
  const Pose2& mapToOdom() const { return map_T_odom_; }
  double stamp() const { return stamp_; }
  bool valid() const { return valid_; }
  void reset() { *this = RetroactiveCorrection(); }

 private:
  Pose2 map_T_odom_;
  double stamp_ = 0.0;
  bool valid_ = false;
};

}  // namespace edgeloc
