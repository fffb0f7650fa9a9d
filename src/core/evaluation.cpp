// Trajectory evaluation against ground truth (thesis Table 4).
#include "edgeloc/core/evaluation.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "edgeloc/core/pose_check.h"

namespace edgeloc {

void EvaluationOptions::validate() const {
  if (!(good_fix_threshold > 0.0) || !std::isfinite(good_fix_threshold))
    throw std::invalid_argument("EvaluationOptions.good_fix_threshold must be > 0 [m]");
  if (!(lost_threshold > 0.0) || !std::isfinite(lost_threshold))
    throw std::invalid_argument("EvaluationOptions.lost_threshold must be > 0 [m]");
  if (!(table_spacing > 0.0) || !std::isfinite(table_spacing))
    throw std::invalid_argument("EvaluationOptions.table_spacing must be > 0 [m]");
  if (!(max_interpolation_gap > 0.0))
    throw std::invalid_argument("EvaluationOptions.max_interpolation_gap must be > 0 [s]");
  if (!region.empty() &&
      (region.size() != 4 ||
       !std::all_of(region.begin(), region.end(), [](double v) { return std::isfinite(v); }) ||
       !(region[0] < region[2]) || !(region[1] < region[3])))
    throw std::invalid_argument(
        "EvaluationOptions.region must be empty or x0, y0, x1, y1 with x0 < x1, y0 < y1 [m]");
}

Trajectory2 sortedTrajectory(Trajectory2 traj, const std::string& what) {
  for (std::size_t i = 0; i < traj.size(); ++i) {
    const auto& s = traj[i];
    if (!std::isfinite(s.t) || !std::isfinite(s.pose.x) || !std::isfinite(s.pose.y) ||
        !std::isfinite(s.pose.theta))
      throw std::invalid_argument(what + "[" + std::to_string(i) + "] is not finite");
  }
  std::stable_sort(traj.begin(), traj.end(),
                   [](const StampedPose2& a, const StampedPose2& b) { return a.t < b.t; });
  // Duplicate stamps (e.g. a republished pose): keep the last one.
  Trajectory2 out;
  for (const auto& s : traj) {
    if (!out.empty() && out.back().t == s.t)
      out.back() = s;
    else
      out.push_back(s);
  }
  return out;
}

bool interpolateTrajectory(const Trajectory2& traj, double t, double max_gap, Pose2* out) {
  if (traj.empty() || t < traj.front().t || t > traj.back().t) return false;
  const auto it = std::lower_bound(traj.begin(), traj.end(), t,
                                   [](const StampedPose2& s, double v) { return s.t < v; });
  if (it->t == t) {
    *out = it->pose;
    return true;
  }
  const auto prev = it - 1;
  const double dt = it->t - prev->t;
  if (dt > max_gap) return false;
  *out = Pose2::interpolate(prev->pose, it->pose, (t - prev->t) / dt);
  return true;
}

Trajectory2 alignOdometry(const Trajectory2& truth, const Trajectory2& odometry, double max_gap) {
  Trajectory2 out;
  if (truth.empty() || odometry.empty()) return out;
  const double t0 = std::max(truth.front().t, odometry.front().t);
  Pose2 truth0, odom0;
  if (!interpolateTrajectory(truth, t0, max_gap, &truth0) ||
      !interpolateTrajectory(odometry, t0, max_gap, &odom0))
    return out;
  const Pose2 align = truth0 * odom0.inverse();
  for (const auto& s : odometry)
    if (s.t >= t0) out.push_back({s.t, align * s.pose});
  if (out.empty() || out.front().t > t0) out.insert(out.begin(), {t0, truth0});
  return out;
}

EvaluationResult evaluateTrajectory(const Trajectory2& truth_in, const Trajectory2& odometry_in,
                                    const Trajectory2& estimates_in,
                                    const EvaluationOptions& options) {
  options.validate();
  const Trajectory2 truth = sortedTrajectory(truth_in, "truth");
  const Trajectory2 odometry = sortedTrajectory(odometry_in, "odometry");
  // Invalid estimates are failures of the run, not of the evaluation: count them, keep the rest.
  Trajectory2 valid_estimates;
  std::size_t invalid = 0;
  std::string first_invalid;
  for (std::size_t i = 0; i < estimates_in.size(); ++i) {
    const StampedPose2& e = estimates_in[i];
    std::string bad;
    if (!std::isfinite(e.t))
      bad = "non-finite stamp";
    else if (e.has_covariance)
      bad = poseProblem(e.pose, e.covariance);
    else if (!std::isfinite(e.pose.x) || !std::isfinite(e.pose.y))
      bad = "non-finite position";
    else if (!std::isfinite(e.pose.theta))
      bad = "non-finite heading";
    if (bad.empty()) {
      valid_estimates.push_back(e);
      continue;
    }
    if (invalid++ == 0) {
      std::ostringstream os;
      os << "estimate at t=" << std::fixed << std::setprecision(3) << e.t << ": " << bad;
      first_invalid = os.str();
    }
  }
  const Trajectory2 estimates = sortedTrajectory(valid_estimates, "estimates");
  if (truth.size() < 2)
    throw std::invalid_argument(
        "evaluateTrajectory: the ground truth needs at least 2 poses, got " +
        std::to_string(truth.size()));
  const double gap = options.max_interpolation_gap;
  const Trajectory2 odom = alignOdometry(truth, odometry, gap);

  // Cumulative distance along the truth.
  std::vector<double> cum(truth.size(), 0.0);
  for (std::size_t i = 1; i < truth.size(); ++i)
    cum[i] = cum[i - 1] + (truth[i].pose.translation() - truth[i - 1].pose.translation()).norm();
  auto distanceAt = [&](double t) {
    const auto it = std::lower_bound(truth.begin(), truth.end(), t,
                                     [](const StampedPose2& s, double v) { return s.t < v; });
    if (it == truth.begin()) return 0.0;
    if (it == truth.end()) return cum.back();
    const std::size_t i = static_cast<std::size_t>(it - truth.begin());
    const double f = (t - truth[i - 1].t) / (truth[i].t - truth[i - 1].t);
    return cum[i - 1] + f * (cum[i] - cum[i - 1]);
  };

  EvaluationResult r;
  EvaluationSummary& s = r.summary;
  s.invalid_estimates = invalid;
  s.first_invalid = first_invalid;
  s.start_time = odom.empty() ? truth.front().t : odom.front().t;
  const double d_start = distanceAt(s.start_time);
  double sum = 0.0, sum2 = 0.0, sum_h = 0.0, sum_l = 0.0, sum_rl = 0.0;
  for (const auto& e : estimates) {
    EvaluationRow row;
    row.t = e.t;
    if (!interpolateTrajectory(truth, e.t, gap, &row.truth)) {
      ++s.skipped;
      continue;
    }
    row.estimate = e.pose;
    row.distance = std::max(0.0, distanceAt(e.t) - d_start);
    row.position_error = (e.pose.translation() - row.truth.translation()).norm();
    row.heading_error = angleDiff(e.pose.theta, row.truth.theta);
    row.lateral_error = -std::sin(row.truth.theta) * (e.pose.x - row.truth.x) +
                        std::cos(row.truth.theta) * (e.pose.y - row.truth.y);
    const auto& box = options.region;
    row.in_region = box.size() == 4 && row.truth.x >= box[0] && row.truth.y >= box[1] &&
                    row.truth.x <= box[2] && row.truth.y <= box[3];
    if (interpolateTrajectory(odom, e.t, gap, &row.odometry)) {
      row.has_odometry = true;
      row.odometry_position_error = (row.odometry.translation() - row.truth.translation()).norm();
      row.odometry_heading_error = angleDiff(row.odometry.theta, row.truth.theta);
    }
    sum += row.position_error;
    sum2 += row.position_error * row.position_error;
    sum_h += std::abs(row.heading_error);
    s.max_position_error = std::max(s.max_position_error, row.position_error);
    s.max_heading_error = std::max(s.max_heading_error, std::abs(row.heading_error));
    sum_l += std::abs(row.lateral_error);
    s.max_lateral_error = std::max(s.max_lateral_error, std::abs(row.lateral_error));
    if (row.in_region) {
      ++s.region_cycles;
      sum_rl += std::abs(row.lateral_error);
      s.region_max_position_error = std::max(s.region_max_position_error, row.position_error);
      s.region_max_lateral_error =
          std::max(s.region_max_lateral_error, std::abs(row.lateral_error));
    }
    if (row.position_error > options.lost_threshold) ++s.lost_cycles;
    if (std::isnan(s.time_to_first_good_fix) && row.position_error < options.good_fix_threshold &&
        e.t >= s.start_time)
      s.time_to_first_good_fix = e.t - s.start_time;
    r.rows.push_back(row);
  }
  s.cycles = r.rows.size();
  if (s.cycles > 0) {
    const double n = static_cast<double>(s.cycles);
    s.mean_position_error = sum / n;
    s.rms_position_error = std::sqrt(sum2 / n);
    s.mean_heading_error = sum_h / n;
    s.mean_lateral_error = sum_l / n;
    if (s.region_cycles > 0) s.region_mean_lateral_error = sum_rl / double(s.region_cycles);
    s.distance_travelled = r.rows.back().distance;
  }
  // Odometry error over the whole common span (not only at the estimates).
  if (!odom.empty()) {
    double last_t = -std::numeric_limits<double>::infinity();
    s.odometry_max_error = 0.0;
    for (const auto& o : odom) {
      Pose2 t;
      if (!interpolateTrajectory(truth, o.t, gap, &t)) continue;
      const double err = (o.pose.translation() - t.translation()).norm();
      s.odometry_max_error = std::max(s.odometry_max_error, err);
      if (o.t > last_t) {
        last_t = o.t;
        s.odometry_final_error = err;
      }
    }
    if (std::isinf(last_t)) s.odometry_max_error = std::numeric_limits<double>::quiet_NaN();
  }
  // Table rows: the first cycle at or past each multiple of table_spacing.
  double next = 0.0;
  for (const auto& row : r.rows) {
    if (row.distance + 1e-9 >= next) {
      r.table.push_back(row);
      next =
          (std::floor((row.distance + 1e-9) / options.table_spacing) + 1.0) * options.table_spacing;
    }
  }
  return r;
}

namespace {
std::string num(double v, int prec) {
  if (!std::isfinite(v)) return "null";
  std::ostringstream os;
  os << std::fixed << std::setprecision(prec) << v;
  return os.str();
}
}  // namespace

std::string formatEvaluationTable(const EvaluationResult& r, bool per_cycle) {
  std::ostringstream os;
  os << "distance [m]  time [s]  odometry error [m]  localized error [m]  odom heading [deg]  "
        "loc heading [deg]\n";
  for (const auto& row : per_cycle ? r.rows : r.table) {
    os << std::setw(12) << num(row.distance, 2) << "  " << std::setw(8)
       << num(row.t - r.summary.start_time, 1) << "  " << std::setw(18)
       << (row.has_odometry ? num(row.odometry_position_error, 3) : "-") << "  " << std::setw(19)
       << num(row.position_error, 3) << "  " << std::setw(18)
       << (row.has_odometry ? num(rad2deg(row.odometry_heading_error), 2) : "-") << "  "
       << std::setw(17) << num(rad2deg(row.heading_error), 2) << "\n";
  }
  const auto& s = r.summary;
  os << "cycles " << s.cycles << " (skipped " << s.skipped << "), distance "
     << num(s.distance_travelled, 2) << " m\n"
     << "position error: mean " << num(s.mean_position_error, 3) << " m, rms "
     << num(s.rms_position_error, 3) << " m, max " << num(s.max_position_error, 3) << " m\n"
     << "heading error: mean " << num(rad2deg(s.mean_heading_error), 2) << " deg, max "
     << num(rad2deg(s.max_heading_error), 2) << " deg\n"
     << "lateral error: mean " << num(s.mean_lateral_error, 3) << " m, max "
     << num(s.max_lateral_error, 3) << " m\n";
  if (s.region_cycles > 0)
    os << "in the region: " << s.region_cycles << " cycles, lateral error mean "
       << num(s.region_mean_lateral_error, 3) << " m, max " << num(s.region_max_lateral_error, 3)
       << " m, position error max " << num(s.region_max_position_error, 3) << " m\n";
  os << "odometry error: final " << num(s.odometry_final_error, 3) << " m, max "
     << num(s.odometry_max_error, 3) << " m\n"
     << "time to first good fix: " << num(s.time_to_first_good_fix, 2) << " s; lost cycles "
     << s.lost_cycles << "\n";
  if (s.invalid_estimates > 0)
    os << "INVALID: " << s.invalid_estimates << " estimate(s) with non-finite values or a "
       << "covariance that is not positive definite (first: " << s.first_invalid << ")\n";
  return os.str();
}

std::string evaluationJson(const EvaluationResult& r) {
  const auto& s = r.summary;
  std::ostringstream os;
  os << "{\"cycles\": " << s.cycles << ", \"skipped\": " << s.skipped
     << ", \"mean_position_error_m\": " << num(s.mean_position_error, 6)
     << ", \"rms_position_error_m\": " << num(s.rms_position_error, 6)
     << ", \"max_position_error_m\": " << num(s.max_position_error, 6)
     << ", \"mean_heading_error_deg\": " << num(rad2deg(s.mean_heading_error), 6)
     << ", \"max_heading_error_deg\": " << num(rad2deg(s.max_heading_error), 6)
     << ", \"mean_lateral_error_m\": " << num(s.mean_lateral_error, 6)
     << ", \"max_lateral_error_m\": " << num(s.max_lateral_error, 6)
     << ", \"region_cycles\": " << s.region_cycles
     << ", \"region_max_position_error_m\": " << num(s.region_max_position_error, 6)
     << ", \"region_mean_lateral_error_m\": " << num(s.region_mean_lateral_error, 6)
     << ", \"region_max_lateral_error_m\": " << num(s.region_max_lateral_error, 6)
     << ", \"odometry_final_error_m\": " << num(s.odometry_final_error, 6)
     << ", \"odometry_max_error_m\": " << num(s.odometry_max_error, 6)
     << ", \"distance_travelled_m\": " << num(s.distance_travelled, 6)
     << ", \"time_to_first_good_fix_s\": " << num(s.time_to_first_good_fix, 6)
     << ", \"lost_cycles\": " << s.lost_cycles << ", \"invalid_estimates\": " << s.invalid_estimates
     << "}";
  return os.str();
}

std::string evaluationCsv(const EvaluationResult& r) {
  std::ostringstream os;
  os << "t,distance,truth_x,truth_y,truth_theta,est_x,est_y,est_theta,position_error,"
        "heading_error,odom_x,odom_y,odom_theta,odom_position_error,odom_heading_error,"
        "lateral_error\n";
  os << std::setprecision(10);
  for (const auto& row : r.rows) {
    // The stamp in fixed notation with microseconds: 10 significant digits of an epoch stamp
    // (1.7e9 s) are whole seconds.
    os << std::fixed << std::setprecision(6) << row.t << std::defaultfloat << std::setprecision(10)
       << "," << row.distance << "," << row.truth.x << "," << row.truth.y << "," << row.truth.theta
       << "," << row.estimate.x << "," << row.estimate.y << "," << row.estimate.theta << ","
       << row.position_error << "," << row.heading_error << ",";
    if (row.has_odometry)
      os << row.odometry.x << "," << row.odometry.y << "," << row.odometry.theta << ","
         << row.odometry_position_error << "," << row.odometry_heading_error << ",";
    else
      os << ",,,,,";
    os << row.lateral_error << "\n";
  }
  return os.str();
}

}  // namespace edgeloc
