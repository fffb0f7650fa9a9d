// Counts per-frame problems by kind and logs each kind at most once per `period` with its
// count, so a nodelet that skips bad frames says what is wrong without flooding the log.
#pragma once

#include <ros/ros.h>

#include <map>
#include <string>

namespace edgeloc {

class ProblemCounter {
 public:
  explicit ProblemCounter(std::string component, double period = 5.0)
      : component_(std::move(component)), period_(period) {}

  /// Records one problem of `kind` with its message; logs a warning when this kind has not
  /// been logged for `period` wall seconds.
  void report(const std::string& kind, const std::string& message) {
    Entry& e = entries_[kind];
    ++e.count;
    const ros::WallTime now = ros::WallTime::now();
    if (e.count == 1 || (now - e.last_log).toSec() >= period_) {
      ROS_WARN_STREAM(component_ << ": " << message << " [" << kind << ", " << e.count
                                 << " frame(s) skipped so far]");
      e.last_log = now;
    }
  }
  unsigned long count(const std::string& kind) const {
    auto it = entries_.find(kind);
    return it == entries_.end() ? 0 : it->second.count;
  }
  unsigned long total() const {
    unsigned long n = 0;
    for (const auto& e : entries_) n += e.second.count;
    return n;
  }
  const std::string& component() const { return component_; }

 private:
  struct Entry {
    unsigned long count = 0;
    ros::WallTime last_log;
  };
  std::string component_;
  double period_;
  std::map<std::string, Entry> entries_;
};

/// Runs a nodelet's initialisation; a failure is logged with NODELET_FATAL-level severity and
/// rethrown (nodelet's loader hides the message otherwise).
template <class F>
void initOrDie(const std::string& name, F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    ROS_FATAL_STREAM(name << ": initialisation failed: " << e.what());
    throw;
  }
}

}  // namespace edgeloc
