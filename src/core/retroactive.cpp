#include "edgeloc/core/retroactive.h"

namespace edgeloc {

Pose2 mapToOdom(const Pose2& map_T_base, const Pose2& odom_T_base) {
  return map_T_base * odom_T_base.inverse();
}

bool RetroactiveCorrection::update(double stamp, const Pose2& map_T_base,
                                   const Pose2& odom_T_base) {
  if (valid_ && stamp < stamp_) return false;
  map_T_odom_ = edgeloc::mapToOdom(map_T_base, odom_T_base);
  stamp_ = stamp;
  valid_ = true;
  return true;
}

}  // namespace edgeloc
