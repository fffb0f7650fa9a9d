#include "edgeloc/ros/map_odom_broadcaster.h"

#include <geometry_msgs/TransformStamped.h>

#include <algorithm>
#include <cmath>

#include "edgeloc/ros/conversions.h"

namespace edgeloc {

bool MapOdomBroadcaster::send(const Pose2& map_T_odom, const ros::Time& stamp,
                              const std::string& map_frame, const std::string& odom_frame) {
  if (!std::isfinite(map_T_odom.x) || !std::isfinite(map_T_odom.y) ||
      !std::isfinite(map_T_odom.theta))
    return false;
  if (std::find(sent_.begin(), sent_.end(), stamp) != sent_.end()) return false;
  sent_[next_++ % sent_.size()] = stamp;
  geometry_msgs::TransformStamped t;
  t.header.stamp = stamp;
  t.header.frame_id = map_frame;
  t.child_frame_id = odom_frame;
  t.transform = ros_conv::toTransform(map_T_odom);
  broadcaster_.sendTransform(t);
  return true;
}

}  // namespace edgeloc
