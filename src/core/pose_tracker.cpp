#include "edgeloc/core/pose_tracker.h"

#include <Eigen/LU>
#include <cmath>
#include <stdexcept>
#include <string>

namespace edgeloc {

void PoseTrackerOptions::validate() const {
  auto check = [](double v, const char* f, bool positive) {
    if (!std::isfinite(v) || (positive ? !(v > 0.0) : !(v >= 0.0)))
      throw std::invalid_argument(std::string("PoseTrackerOptions.") + f + " must be " +
                                  (positive ? "positive" : ">= 0") + ", got " + std::to_string(v));
  };
  check(odom_noise_xy, "odom_noise_xy", false);
  check(odom_noise_xy_rw, "odom_noise_xy_rw", false);
  check(odom_noise_theta, "odom_noise_theta", false);
  check(odom_noise_theta_per_m, "odom_noise_theta_per_m", false);
  check(measurement_correlation, "measurement_correlation", true);
  check(measurement_floor_xy, "measurement_floor_xy", false);
  check(innovation_gate, "innovation_gate", true);
  check(heading_gate, "heading_gate", true);
}

PoseTracker::PoseTracker(const Pose2& pose, const Eigen::Matrix3d& cov, const Pose2& odom)
    : pose_(pose), odom_(odom), cov_(0.5 * (cov + cov.transpose())) {}

void PoseTracker::reset(const Pose2& pose, const Eigen::Matrix3d& cov, const Pose2& odom) {
  *this = PoseTracker(pose, cov, odom);
}

namespace {
Pose2 scaledDelta(const Pose2& from, const Pose2& to, double scale) {
  const Pose2 d = from.inverse() * to;
  return Pose2(d.x * scale, d.y * scale, d.theta);
}
}  // namespace

Pose2 PoseTracker::predictedPose(const Pose2& odom, double scale) const {
  return pose_ * scaledDelta(odom_, odom, scale);
}

Eigen::Matrix3d PoseTracker::predictedCovariance(const Pose2& odom, const PoseTrackerOptions& o,
                                                 double scale) const {
  const Pose2 delta = scaledDelta(odom_, odom, scale);
  const double dist = std::hypot(delta.x, delta.y);
  const double c = std::cos(pose_.theta), s = std::sin(pose_.theta);
  const double dx = c * delta.x - s * delta.y, dy = s * delta.x + c * delta.y;
  Eigen::Matrix3d J = Eigen::Matrix3d::Identity();
  J(0, 2) = -dy;
  J(1, 2) = dx;
  Eigen::Matrix3d q = Eigen::Matrix3d::Zero();
  q(0, 0) = q(1, 1) =
      std::pow(o.odom_noise_xy * dist, 2) + o.odom_noise_xy_rw * o.odom_noise_xy_rw * dist;
  q(2, 2) = std::pow(o.odom_noise_theta * std::abs(delta.theta), 2) +
            std::pow(o.odom_noise_theta_per_m * dist, 2);
  return J * cov_ * J.transpose() + q;
}

void PoseTracker::predict(const Pose2& odom, const PoseTrackerOptions& o, double scale) {
  cov_ = predictedCovariance(odom, o, scale);
  pose_ = predictedPose(odom, scale);
  odom_ = odom;
}

bool PoseTracker::update(const Pose2& measured, const Eigen::Matrix3d& cov,
                         const PoseTrackerOptions& o, double* innovation, double independence) {
  Eigen::Matrix3d R = cov;
  R.topLeftCorner<2, 2>() *= o.measurement_correlation;
  R(0, 0) += o.measurement_floor_xy * o.measurement_floor_xy;
  R(1, 1) += o.measurement_floor_xy * o.measurement_floor_xy;
  const Eigen::Vector3d nu(measured.x - pose_.x, measured.y - pose_.y,
                           angleDiff(measured.theta, pose_.theta));
  // The gate judges the registration on its own noise; the update weighs it by how much of it
  // is new.
  const double d2 = nu.dot((cov_ + R).inverse() * nu);
  if (innovation) *innovation = d2;
  if (!std::isfinite(d2) || d2 > o.innovation_gate) return false;
  // x and y only: the heading of a registration is the vanishing point's where there is one,
  // an observation of each image's own lines.
  if (std::isfinite(independence) && independence > 0.0 && independence < 1.0) {
    const double f = 1.0 / std::sqrt(independence);
    R.topRows<2>() *= f;
    R.leftCols<2>() *= f;
  }
  const Eigen::Matrix3d S_inv = (cov_ + R).inverse();
  const Eigen::Matrix3d K = cov_ * S_inv;
  const Eigen::Vector3d dx = K * nu;
  const Eigen::Matrix3d IK = Eigen::Matrix3d::Identity() - K;
  pose_ = Pose2(pose_.x + dx(0), pose_.y + dx(1), wrapAngle(pose_.theta + dx(2)));
  cov_ = IK * cov_ * IK.transpose() + K * R * K.transpose();  // Joseph form: stays SPD
  cov_ = 0.5 * (cov_ + cov_.transpose());
  return true;
}

bool PoseTracker::updateHeading(double heading, double variance, const PoseTrackerOptions& o,
                                double* innovation) {
  const double nu = angleDiff(heading, pose_.theta);
  const double s = cov_(2, 2) + variance;
  const double d2 = nu * nu / s;
  if (innovation) *innovation = d2;
  if (!std::isfinite(d2) || d2 > o.heading_gate) return false;
  const Eigen::Vector3d k = cov_.col(2) / s;
  pose_ = Pose2(pose_.x + k(0) * nu, pose_.y + k(1) * nu, wrapAngle(pose_.theta + k(2) * nu));
  Eigen::Matrix3d c = cov_ - k * cov_.row(2);
  cov_ = 0.5 * (c + c.transpose());
  return true;
}

bool PoseTracker::updateScalar(double residual, const Eigen::RowVector3d& H, double variance,
                               const PoseTrackerOptions& o, double* innovation,
                               double independence) {
  if (!(independence > 0.0)) independence = 1.0;
  const double r = o.measurement_correlation * variance / std::min(independence, 1.0);
  const double s = (H * cov_ * H.transpose())(0, 0) + r;
  const double nu = -residual;
  const double d2 = nu * nu / s;
  if (innovation) *innovation = d2;
  if (!std::isfinite(d2) || !H.allFinite() || !(s > 0.0) || d2 > o.heading_gate) return false;
  const Eigen::Vector3d k = cov_ * H.transpose() / s;
  pose_ = Pose2(pose_.x + k(0) * nu, pose_.y + k(1) * nu, wrapAngle(pose_.theta + k(2) * nu));
  Eigen::Matrix3d c = (Eigen::Matrix3d::Identity() - k * H) * cov_;
  cov_ = 0.5 * (c + c.transpose());
  return true;
}

}  // namespace edgeloc
