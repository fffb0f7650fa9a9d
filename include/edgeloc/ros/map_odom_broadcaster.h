// map -> odom on tf (REP-105) for the nodelets that correct the odometry (Localization,
// Mapping): a non-finite correction is never sent, and never the same stamp twice (under sim
// time a tf timer fires more than once at one ros::Time::now() when /clock advances by more
// than its period in one step, on a loaded machine or a fast replay, and every tf listener then
// prints TF_REPEATED_DATA for odom).
#pragma once

#include <ros/time.h>
#include <tf2_ros/transform_broadcaster.h>

#include <array>
#include <cstddef>
#include <string>

#include "edgeloc/core/geometry.h"

namespace edgeloc {

class MapOdomBroadcaster {
 public:
  /// Sends map_frame -> odom_frame = map_T_odom at `stamp`; false when not sent (non-finite, or
  /// this stamp was among the last few sent).
  bool send(const Pose2& map_T_odom, const ros::Time& stamp, const std::string& map_frame,
            const std::string& odom_frame);

 private:
  std::array<ros::Time, 8> sent_{};  ///< the last stamps broadcast
  std::size_t next_ = 0;
  tf2_ros::TransformBroadcaster broadcaster_;
};

}  // namespace edgeloc
