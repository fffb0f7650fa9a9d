// Shared by the rostest nodes: wait (wall time, the bag plays in sim time) until `done`, which
// reads state a subscriber callback writes under `m`, holds; and whether the bag has ended.
#pragma once

#include <ros/master.h>
#include <ros/ros.h>

#include <functional>
#include <mutex>

namespace edgeloc_test {

/// True once done() holds (checked under `m` every `poll` seconds), false after `seconds` or
/// when ROS shuts down. `before`, when given, runs before each check, outside the lock.
inline bool waitFor(double seconds, std::mutex& m, const std::function<bool()>& done,
                    double poll = 0.05, const std::function<void()>& before = {}) {
  const ros::WallTime start = ros::WallTime::now();
  while (ros::ok() && (ros::WallTime::now() - start).toSec() < seconds) {
    if (before) before();
    {
      std::lock_guard<std::mutex> l(m);
      if (done()) return true;
    }
    ros::WallDuration(poll).sleep();
  }
  if (before) before();
  std::lock_guard<std::mutex> l(m);
  return done();
}

/// The end of the rostests' bag: rosbag play (--clock) publishes /clock until its bag has
/// ended, then leaves; this asks the master. ended() holds once /clock has had no publisher for
/// `grace` wall seconds (the stack's last frames still on their way through it) after it had
/// one, and at once when it never had one here: so it tells the end only to a caller that has
/// had the bag's messages (every caller's condition asks for them; its end may have been seen
/// before, by an earlier test of the node). A looped bag (--loop) never ends here. Call from the
/// test's thread, not under a lock that a callback takes (it is a call to the master).
class BagEnd {
 public:
  explicit BagEnd(double grace = 1.0) : grace_(grace) {}

  bool ended() {
    ros::master::V_TopicInfo topics;
    if (!ros::master::getTopics(topics)) return false;  // no answer: undecided
    bool clock = false;
    for (const auto& t : topics) clock = clock || t.name == "/clock";
    if (clock) {
      seen_ = true;
      gone_ = ros::WallTime();
      return false;
    }
    if (!seen_) return true;
    const ros::WallTime now = ros::WallTime::now();
    if (gone_.isZero()) gone_ = now;
    return (now - gone_).toSec() >= grace_;
  }

 private:
  double grace_;
  bool seen_ = false;
  ros::WallTime gone_;
};

}  // namespace edgeloc_test
