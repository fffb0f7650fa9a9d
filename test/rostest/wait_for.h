// Shared by the rostest nodes: wait (wall time, the bag plays in sim time) until `done`, which
// reads state a subscriber callback writes under `m`, holds.
#pragma once

#include <ros/ros.h>

#include <functional>
#include <mutex>

namespace edgeloc_test {

/// True once done() holds (checked under `m` every `poll` seconds), false after `seconds` or
/// when ROS shuts down.
inline bool waitFor(double seconds, std::mutex& m, const std::function<bool()>& done,
                    double poll = 0.05) {
  const ros::WallTime start = ros::WallTime::now();
  while (ros::ok() && (ros::WallTime::now() - start).toSec() < seconds) {
    {
      std::lock_guard<std::mutex> l(m);
      if (done()) return true;
    }
    ros::WallDuration(poll).sleep();
  }
  std::lock_guard<std::mutex> l(m);
  return done();
}

}  // namespace edgeloc_test
