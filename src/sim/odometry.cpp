#include "edgeloc/sim/odometry.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace edgeloc {
namespace sim {

void OdometryErrorOptions::validate() const {
  auto check = [](double v, double lo, double hi, const std::string& name) {
    if (!std::isfinite(v) || v < lo || v > hi)
      throw std::invalid_argument(std::string("odometry: ") + name + " must be in [" +
                                  std::to_string(lo) + ", " + std::to_string(hi) + "]");
  };
  check(scale_error, -0.5, 0.5, "scale_error");
  check(turn_scale_error, -0.5, 0.5, "turn_scale_error");
  check(heading_bias, -0.5, 0.5, "heading_bias");
  check(trans_noise, 0.0, 1.0, "trans_noise");
  check(rot_noise, 0.0, 1.0, "rot_noise");
  check(rot_noise_turn, 0.0, 1.0, "rot_noise_turn");
  check(slip_rate, 0.0, 100.0, "slip_rate");
  check(slip_max, 0.0, 2.0, "slip_max");
  check(slip_yaw_max, 0.0, 1.0, "slip_yaw_max");
  check(wheel_radius_error, -0.1, 0.1, "wheel_radius_error");
  check(track_width, 0.05, 5.0, "track_width");
  double prev = -1e300;
  for (size_t i = 0; i < bumps.size(); ++i) {
    const std::string k = "bumps[" + std::to_string(i) + "]";
    check(bumps[i].time, 0.0, 1e7, (k + ".time").c_str());
    if (bumps[i].time < prev)
      throw std::invalid_argument("odometry: " + k + ".time: bumps must be in time order");
    prev = bumps[i].time;
    check(bumps[i].forward, -1.0, 1.0, (k + ".forward").c_str());
    check(bumps[i].yaw, -0.8, 0.8, (k + ".yaw_deg").c_str());
  }
  check(cov_xy_per_m, 0.0, 10.0, "cov_xy_per_m");
  check(cov_yaw_per_m, 0.0, 10.0, "cov_yaw_per_m");
}

OdometryErrorOptions OdometryErrorOptions::perfect() {
  OdometryErrorOptions o;
  o.scale_error = o.turn_scale_error = o.heading_bias = 0.0;
  o.trans_noise = o.rot_noise = o.rot_noise_turn = 0.0;
  o.slip_rate = o.slip_max = o.slip_yaw_max = 0.0;
  return o;
}

OdometryModel::OdometryModel(const OdometryErrorOptions& opt, uint64_t seed, const Pose2& start)
    : opt_(opt), rng_(seed), pose_(start) {
  opt_.validate();
}

void OdometryModel::step(double ds, double dy, double dth) {
  std::normal_distribution<double> n01(0.0, 1.0);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const double ads = std::hypot(ds, dy), adth = std::abs(dth);
  double s = ds * (1.0 + opt_.scale_error), l = dy * (1.0 + opt_.scale_error);
  double th = dth * (1.0 + opt_.turn_scale_error) + yawDriftPerMetre() * ads;
  if (ads > 0.0 && opt_.trans_noise > 0.0) s += opt_.trans_noise * std::sqrt(ads) * n01(rng_);
  const double var_th =
      opt_.rot_noise * opt_.rot_noise * ads + opt_.rot_noise_turn * opt_.rot_noise_turn * adth;
  if (var_th > 0.0) th += std::sqrt(var_th) * n01(rng_);
  if (ads > 0.0 && opt_.slip_rate > 0.0 && u01(rng_) < opt_.slip_rate * ads) {
    ++slips_;
    s += opt_.slip_max * (2.0 * u01(rng_) - 1.0) * (ds >= 0 ? 1.0 : -1.0);
    th += opt_.slip_yaw_max * (2.0 * u01(rng_) - 1.0);
  }
  // Integrate on the mid-point heading (exact for arcs to second order).
  const double mid = pose_.theta + 0.5 * th;
  pose_.x += s * std::cos(mid) - l * std::sin(mid);
  pose_.y += s * std::sin(mid) + l * std::cos(mid);
  pose_.theta = wrapAngle(pose_.theta + th);
  distance_ += ads;
}

double OdometryModel::yawDriftPerMetre() const {
  // Right wheels larger by e: they roll (1 + e/2) and the left (1 - e/2) of the distance, the
  // base turns e / track per metre to the left; the odometry, which assumes equal wheels,
  // misses that turn: it sees -e / track per metre relative to the truth.
  return opt_.heading_bias - opt_.wheel_radius_error / opt_.track_width;
}

void OdometryModel::bump(double forward, double yaw) {
  pose_.x += forward * std::cos(pose_.theta);
  pose_.y += forward * std::sin(pose_.theta);
  pose_.theta = wrapAngle(pose_.theta + yaw);
}

Eigen::Vector3d OdometryModel::covarianceDiagonal() const {
  return Eigen::Vector3d(1e-6 + opt_.cov_xy_per_m * distance_, 1e-6 + opt_.cov_xy_per_m * distance_,
                         1e-6 + opt_.cov_yaw_per_m * distance_);
}

}  // namespace sim
}  // namespace edgeloc
