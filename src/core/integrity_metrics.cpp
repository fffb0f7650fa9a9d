#include "edgeloc/core/integrity_metrics.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <stdexcept>

#include "edgeloc/core/calibration/cli.h"

namespace edgeloc {

void IntegrityOptions::validate() const {
  auto positive = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw std::invalid_argument(std::string("IntegrityOptions.") + name + " must be > 0");
  };
  auto nonneg = [](double v, const char* name) {
    if (!(v >= 0.0) || !std::isfinite(v))
      throw std::invalid_argument(std::string("IntegrityOptions.") + name + " must be >= 0");
  };
  positive(wrong_pose_error, "wrong_pose_error");
  positive(commit_error, "commit_error");
  positive(lost_threshold, "lost_threshold");
  positive(sigma_factor, "sigma_factor");
  nonneg(covariance_floor, "covariance_floor");
  nonneg(heading_floor, "heading_floor");
  nonneg(kidnap_window_before, "kidnap_window_before");
  nonneg(kidnap_window_after, "kidnap_window_after");
  positive(switch_jump_distance, "switch_jump_distance");
  positive(switch_jump_angle, "switch_jump_angle");
  positive(truth_jump_distance, "truth_jump_distance");
  positive(truth_jump_angle, "truth_jump_angle");
  nonneg(max_speed, "max_speed");
  nonneg(max_turn_rate, "max_turn_rate");
  positive(max_cycle_duration, "max_cycle_duration");
  positive(max_truth_gap, "max_truth_gap");
  positive(fix_error, "fix_error");
}

const char* toString(IntegrityEventKind k) {
  switch (k) {
    case IntegrityEventKind::Commit:
      return "commit";
    case IntegrityEventKind::Recovery:
      return "recovery";
    case IntegrityEventKind::Switch:
      return "switch";
  }
  return "?";
}

namespace {

Trajectory2 sortedUnique(Trajectory2 t) {
  std::stable_sort(t.begin(), t.end(),
                   [](const StampedPose2& a, const StampedPose2& b) { return a.t < b.t; });
  Trajectory2 out;
  for (const auto& s : t)
    if (out.empty() || s.t > out.back().t) out.push_back(s);
  return out;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// A lost episode that began and ended within one cycle (the Localizer's messages).
bool namesRecovery(const std::string& message) {
  const std::string m = lower(message);
  return m.find("widened search found") != std::string::npos ||
         (m.rfind("lost:", 0) == 0 && m.find("recovered") != std::string::npos);
}

bool namesSwitch(const std::string& message) {
  const std::string m = lower(message);
  return m.find("kidnap detected") != std::string::npos ||
         m.find("switched") != std::string::npos || m.find("switch to") != std::string::npos;
}

double poseDistance(const Pose2& a, const Pose2& b) { return std::hypot(a.x - b.x, a.y - b.y); }

std::string jsonString(const std::string& s) {
  return calib::Json::quote(s);  // the one JSON string escaper (calibration/cli.h)
}

std::string jsonNumber(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace

std::vector<double> detectTruthKidnaps(const Trajectory2& truth_in, const IntegrityOptions& o) {
  o.validate();
  const Trajectory2 truth = sortedUnique(truth_in);
  std::vector<double> out;
  for (std::size_t i = 1; i < truth.size(); ++i) {
    const double dt = truth[i].t - truth[i - 1].t;
    if (dt > o.max_truth_gap) continue;  // a gap: nothing to say
    const double d = poseDistance(truth[i].pose, truth[i - 1].pose);
    const double a = std::abs(angleDiff(truth[i].pose.theta, truth[i - 1].pose.theta));
    if (d > o.truth_jump_distance + o.max_speed * dt ||
        a > o.truth_jump_angle + o.max_turn_rate * dt)
      out.push_back(truth[i].t);
  }
  return out;
}

IntegrityResult computeIntegrity(const Trajectory2& truth_in, const std::vector<double>& kidnaps,
                                 std::vector<IntegrityCycle> cycles,
                                 std::vector<IntegrityPose> poses, const IntegrityOptions& o) {
  o.validate();
  const Trajectory2 truth = sortedUnique(truth_in);
  if (truth.size() < 2)
    throw std::invalid_argument("computeIntegrity: ground truth needs at least 2 poses");
  std::stable_sort(cycles.begin(), cycles.end(),
                   [](const IntegrityCycle& a, const IntegrityCycle& b) { return a.t < b.t; });
  std::stable_sort(poses.begin(), poses.end(),
                   [](const IntegrityPose& a, const IntegrityPose& b) { return a.t < b.t; });

  IntegrityResult r;
  r.truth_kidnaps = kidnaps;
  r.start_time = truth.front().t;
  r.cycles = cycles.size();
  r.poses = poses.size();

  // Per published pose: error against the truth (NaN without truth), the covariance checks.
  std::vector<double> err(poses.size(), std::numeric_limits<double>::quiet_NaN());
  std::vector<char> outside(poses.size(), 0);  // checked and outside its own 3 sigma
  std::map<double, std::size_t> pose_at;       // stamp -> index
  for (std::size_t i = 0; i < poses.size(); ++i) {
    pose_at[poses[i].t] = i;
    Pose2 gt;
    if (!interpolateTrajectory(truth, poses[i].t, o.max_truth_gap, &gt)) continue;
    const IntegrityPose& p = poses[i];
    const Eigen::Vector2d d(p.pose.x - gt.x, p.pose.y - gt.y);
    const double dth = angleDiff(p.pose.theta, gt.theta);
    err[i] = d.norm();
    ++r.poses_checked;
    r.position_error_sum += err[i];
    r.max_position_error = std::max(r.max_position_error, err[i]);
    r.max_heading_error = std::max(r.max_heading_error, std::abs(dth));
    if (err[i] > o.lost_threshold) ++r.lost_cycles;
    if (std::isnan(r.time_to_first_fix) && err[i] < o.fix_error)
      r.time_to_first_fix = p.t - truth.front().t;
    const Eigen::Matrix2d S = p.covariance.topLeftCorner<2, 2>() +
                              o.covariance_floor * o.covariance_floor * Eigen::Matrix2d::Identity();
    const double m2 = d.dot(S.inverse() * d);
    const double sth =
        std::sqrt(std::max(0.0, p.covariance(2, 2)) + o.heading_floor * o.heading_floor);
    const bool out_xy = !(m2 <= o.sigma_factor * o.sigma_factor);  // NaN counts as outside
    const bool out_th = !(std::abs(dth) <= o.sigma_factor * sth);
    if (out_xy) ++r.outside_sigma_xy;
    if (out_th) ++r.outside_sigma_theta;
    if (out_xy || out_th) {
      ++r.outside_sigma;
      outside[i] = 1;
    }
  }
  // Carried, not yet covered: from each kidnap to the first checked pose within its 3 sigma.
  std::vector<char> carried(poses.size(), 0);
  for (const double k : kidnaps) {
    double cover = std::numeric_limits<double>::quiet_NaN();
    for (std::size_t i = 0; i < poses.size(); ++i) {
      if (poses[i].t < k || std::isnan(err[i])) continue;
      if (!outside[i]) {
        cover = poses[i].t - k;
        break;
      }
      carried[i] = 1;
    }
    r.kidnap_cover.push_back(cover);
  }
  for (std::size_t i = 0; i < poses.size(); ++i)
    if (carried[i]) ++r.outside_sigma_carried;
  if (r.poses_checked > 0) {
    r.mean_position_error = r.position_error_sum / static_cast<double>(r.poses_checked);
    r.fraction_outside_sigma =
        static_cast<double>(r.outside_sigma) / static_cast<double>(r.poses_checked);
  }

  // The published pose of a cycle (same stamp), or the first one within 1 s after it.
  auto poseFor = [&](double t, bool exact) -> long {
    auto it = pose_at.lower_bound(t - 1e-6);
    if (it == pose_at.end()) return -1;
    if (exact ? std::abs(it->first - t) > 1e-6 : it->first - t > 1.0) return -1;
    return static_cast<long>(it->second);
  };
  auto nearKidnap = [&](double t) {
    for (const double k : kidnaps)
      if (t >= k - o.kidnap_window_before && t <= k + o.kidnap_window_after) return true;
    return false;
  };

  // Median cycle period, for the last cycle's duration.
  double period = 0.1;
  if (cycles.size() >= 2) {
    std::vector<double> dts;
    for (std::size_t i = 1; i < cycles.size(); ++i) dts.push_back(cycles[i].t - cycles[i - 1].t);
    std::nth_element(dts.begin(), dts.begin() + dts.size() / 2, dts.end());
    period = dts[dts.size() / 2];
  }

  long prev_pose = -1;  // pose of the previous cycle (for map -> odom jumps)
  for (std::size_t i = 0; i < cycles.size(); ++i) {
    const IntegrityCycle& c = cycles[i];
    const bool tracking = c.state == "tracking";
    if (tracking) ++r.tracking_cycles;
    if (c.state == "ambiguous") ++r.ambiguous_cycles;
    if (c.state == "lost") ++r.lost_state_cycles;
    const long pi = poseFor(c.t, true);
    const double dur =
        std::min(o.max_cycle_duration,
                 std::max(0.0, i + 1 < cycles.size() ? cycles[i + 1].t - c.t : period));
    if (pi >= 0 && !std::isnan(err[pi])) {
      if (tracking) {
        r.max_position_error_tracking = std::max(r.max_position_error_tracking, err[pi]);
        if (err[pi] > o.wrong_pose_error) r.wrong_pose_seconds += dur;
      }
    }
    // Events.
    if (i > 0 && tracking) {
      const IntegrityCycle& p = cycles[i - 1];
      bool event = false;
      IntegrityEvent e;
      e.t = c.t;
      e.from_state = p.state;
      e.message = c.message;
      if (p.state != "tracking") {
        event = true;
        e.kind = p.state == "lost" ? IntegrityEventKind::Recovery : IntegrityEventKind::Commit;
      } else {
        bool jump = false;
        if (pi >= 0 && prev_pose >= 0 && poses[pi].has_map_to_odom &&
            poses[prev_pose].has_map_to_odom) {
          const Pose2& a = poses[prev_pose].map_to_odom;
          const Pose2& b = poses[pi].map_to_odom;
          // The jump as seen at the robot: the published pose against the one the previous
          // map -> odom gives with this cycle's odometry (a change of map -> odom is a rotation
          // about the map origin, which is not where the robot is), and the heading change.
          const Pose2 odom_T_base = b.inverse() * poses[pi].pose;
          jump = poseDistance(a * odom_T_base, poses[pi].pose) > o.switch_jump_distance ||
                 std::abs(angleDiff(b.theta, a.theta)) > o.switch_jump_angle;
        }
        if (namesRecovery(c.message)) {
          event = true;
          e.kind = IntegrityEventKind::Recovery;
        } else if (jump || namesSwitch(c.message)) {
          event = true;
          e.kind = IntegrityEventKind::Switch;
        }
      }
      if (event) {
        const long ei = pi >= 0 ? pi : poseFor(c.t, false);
        if (ei >= 0) {
          e.has_pose = true;
          e.pose = poses[ei].pose;
          e.error = err[ei];
          e.wrong = !std::isnan(err[ei]) && err[ei] > o.commit_error;
        }
        e.near_kidnap = nearKidnap(c.t);
        switch (e.kind) {
          case IntegrityEventKind::Commit:
            ++r.commits;
            break;
          case IntegrityEventKind::Recovery:
            ++r.recoveries;
            break;
          case IntegrityEventKind::Switch:
            ++r.switches;
            if (!e.near_kidnap) ++r.false_kidnaps;
            break;
        }
        if (e.wrong) ++r.wrong_commits;
        r.events.push_back(e);
      }
    }
    if (pi >= 0) prev_pose = pi;
  }

  // Kidnap recovery: the first tracking pose after the kidnap closer than fix_error.
  for (const double k : kidnaps) {
    double rec = std::numeric_limits<double>::quiet_NaN();
    for (const IntegrityCycle& c : cycles) {
      if (c.t < k || c.state != "tracking") continue;
      const long pi = poseFor(c.t, true);
      if (pi >= 0 && !std::isnan(err[pi]) && err[pi] < o.fix_error) {
        rec = c.t - k;
        break;
      }
    }
    r.kidnap_recovery.push_back(rec);
  }
  return r;
}

void IntegrityAggregate::add(const IntegrityResult& r) {
  ++runs;
  const double sum =
      mean_position_error * static_cast<double>(poses_checked) + r.position_error_sum;
  cycles += r.cycles;
  poses += r.poses;
  poses_checked += r.poses_checked;
  mean_position_error = poses_checked > 0 ? sum / static_cast<double>(poses_checked) : 0.0;
  max_position_error = std::max(max_position_error, r.max_position_error);
  max_heading_error = std::max(max_heading_error, r.max_heading_error);
  wrong_pose_seconds += r.wrong_pose_seconds;
  commits += r.commits;
  recoveries += r.recoveries;
  switches += r.switches;
  wrong_commits += r.wrong_commits;
  false_kidnaps += r.false_kidnaps;
  outside_sigma += r.outside_sigma;
  fraction_outside_sigma =
      poses_checked > 0 ? static_cast<double>(outside_sigma) / static_cast<double>(poses_checked)
                        : 0.0;
  outside_sigma_carried += r.outside_sigma_carried;
  fraction_outside_sigma_uncarried =
      poses_checked > 0 ? static_cast<double>(outside_sigma - outside_sigma_carried) /
                              static_cast<double>(poses_checked)
                        : 0.0;
  for (const double k : r.kidnap_cover) {
    const double v = std::isnan(k) ? std::numeric_limits<double>::infinity() : k;
    max_kidnap_cover = std::isnan(max_kidnap_cover) ? v : std::max(max_kidnap_cover, v);
  }
  lost_cycles += r.lost_cycles;
  lost_state_cycles += r.lost_state_cycles;
  ambiguous_cycles += r.ambiguous_cycles;
  for (const double k : r.kidnap_recovery) {
    const double v = std::isnan(k) ? std::numeric_limits<double>::infinity() : k;
    max_kidnap_recovery = std::isnan(max_kidnap_recovery) ? v : std::max(max_kidnap_recovery, v);
  }
}

std::string integrityJson(const IntegrityResult& r) {
  std::ostringstream os;
  os << "{\"cycles\": " << r.cycles << ", \"tracking_cycles\": " << r.tracking_cycles
     << ", \"ambiguous_cycles\": " << r.ambiguous_cycles
     << ", \"lost_state_cycles\": " << r.lost_state_cycles << ", \"poses\": " << r.poses
     << ", \"poses_checked\": " << r.poses_checked
     << ", \"mean_position_error_m\": " << jsonNumber(r.mean_position_error)
     << ", \"max_position_error_m\": " << jsonNumber(r.max_position_error)
     << ", \"max_position_error_tracking_m\": " << jsonNumber(r.max_position_error_tracking)
     << ", \"max_heading_error_deg\": " << jsonNumber(rad2deg(r.max_heading_error))
     << ", \"wrong_pose_s\": " << jsonNumber(r.wrong_pose_seconds) << ", \"commits\": " << r.commits
     << ", \"recoveries\": " << r.recoveries << ", \"switches\": " << r.switches
     << ", \"wrong_commits\": " << r.wrong_commits << ", \"false_kidnaps\": " << r.false_kidnaps
     << ", \"outside_3sigma_xy\": " << r.outside_sigma_xy
     << ", \"outside_3sigma_theta\": " << r.outside_sigma_theta
     << ", \"outside_3sigma\": " << r.outside_sigma
     << ", \"fraction_outside_3sigma\": " << jsonNumber(r.fraction_outside_sigma)
     << ", \"outside_3sigma_carried\": " << r.outside_sigma_carried
     << ", \"lost_cycles\": " << r.lost_cycles
     << ", \"time_to_first_fix_s\": " << jsonNumber(r.time_to_first_fix)
     << ", \"truth_kidnaps_s\": [";
  for (std::size_t i = 0; i < r.truth_kidnaps.size(); ++i)
    os << (i ? ", " : "") << jsonNumber(r.truth_kidnaps[i] - r.start_time);
  os << "], \"kidnap_recovery_s\": [";
  for (std::size_t i = 0; i < r.kidnap_recovery.size(); ++i)
    os << (i ? ", " : "") << jsonNumber(r.kidnap_recovery[i]);
  os << "], \"kidnap_cover_s\": [";
  for (std::size_t i = 0; i < r.kidnap_cover.size(); ++i)
    os << (i ? ", " : "") << jsonNumber(r.kidnap_cover[i]);
  os << "], \"events\": [";
  for (std::size_t i = 0; i < r.events.size(); ++i) {
    const IntegrityEvent& e = r.events[i];
    os << (i ? ", " : "") << "{\"t_s\": " << jsonNumber(e.t - r.start_time) << ", \"kind\": \""
       << toString(e.kind) << "\", \"from\": " << jsonString(e.from_state)
       << ", \"error_m\": " << jsonNumber(e.error)
       << ", \"wrong\": " << (e.wrong ? "true" : "false")
       << ", \"near_kidnap\": " << (e.near_kidnap ? "true" : "false");
    if (e.has_pose)
      os << ", \"pose\": [" << jsonNumber(e.pose.x) << ", " << jsonNumber(e.pose.y) << ", "
         << jsonNumber(e.pose.theta) << "]";
    os << ", \"message\": " << jsonString(e.message) << "}";
  }
  os << "]}";
  return os.str();
}

std::string integrityJson(const IntegrityAggregate& a) {
  std::ostringstream os;
  os << "{\"runs\": " << a.runs << ", \"failed_runs\": " << a.failed_runs
     << ", \"cycles\": " << a.cycles << ", \"poses\": " << a.poses
     << ", \"poses_checked\": " << a.poses_checked
     << ", \"mean_position_error_m\": " << jsonNumber(a.mean_position_error)
     << ", \"max_position_error_m\": " << jsonNumber(a.max_position_error)
     << ", \"max_heading_error_deg\": " << jsonNumber(rad2deg(a.max_heading_error))
     << ", \"wrong_pose_s\": " << jsonNumber(a.wrong_pose_seconds) << ", \"commits\": " << a.commits
     << ", \"recoveries\": " << a.recoveries << ", \"switches\": " << a.switches
     << ", \"wrong_commits\": " << a.wrong_commits << ", \"false_kidnaps\": " << a.false_kidnaps
     << ", \"outside_3sigma\": " << a.outside_sigma
     << ", \"fraction_outside_3sigma\": " << jsonNumber(a.fraction_outside_sigma)
     << ", \"outside_3sigma_carried\": " << a.outside_sigma_carried
     << ", \"fraction_outside_3sigma_uncarried\": "
     << jsonNumber(a.fraction_outside_sigma_uncarried) << ", \"lost_cycles\": " << a.lost_cycles
     << ", \"lost_state_cycles\": " << a.lost_state_cycles
     << ", \"ambiguous_cycles\": " << a.ambiguous_cycles << ", \"max_kidnap_recovery_s\": "
     << (std::isinf(a.max_kidnap_recovery) ? std::string("\"never\"")
                                           : jsonNumber(a.max_kidnap_recovery))
     << ", \"max_kidnap_cover_s\": "
     << (std::isinf(a.max_kidnap_cover) ? std::string("\"never\"") : jsonNumber(a.max_kidnap_cover))
     << "}";
  return os.str();
}

}  // namespace edgeloc
