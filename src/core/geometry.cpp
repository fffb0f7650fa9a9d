#include "edgeloc/core/geometry.h"

#include <algorithm>

namespace edgeloc {

double wrapAngle(double a) {
  if (!std::isfinite(a)) return a;
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a <= 0.0) a += 2.0 * kPi;
  return a - kPi;
}

double angleDiff(double a, double b) { return wrapAngle(a - b); }

double wrapToManhattan(double a) {
  const double q = kPi / 2.0;
  double r = std::fmod(a, q);
  if (r > q / 2.0) r -= q;
  if (r <= -q / 2.0) r += q;
  return r;
}

int nearestManhattanAxis(double a) {
  const double w = wrapAngle(a);
  int k = static_cast<int>(std::lround(w / (kPi / 2.0)));
  return ((k % 4) + 4) % 4;
}

double resolveManhattanAmbiguity(double h, double predicted) {
  const double base = wrapToManhattan(h);
  const double k = std::round(angleDiff(predicted, base) / (kPi / 2.0));
  return wrapAngle(base + k * kPi / 2.0);
}

Eigen::Matrix2d Pose2::rotation() const {
  const double c = std::cos(theta), s = std::sin(theta);
  Eigen::Matrix2d R;
  R << c, -s, s, c;
  return R;
}

Pose2 Pose2::operator*(const Pose2& o) const {
  const double c = std::cos(theta), s = std::sin(theta);
  return Pose2(x + c * o.x - s * o.y, y + s * o.x + c * o.y, wrapAngle(theta + o.theta));
}

Eigen::Vector2d Pose2::operator*(const Eigen::Vector2d& p) const {
  const double c = std::cos(theta), s = std::sin(theta);
  return Eigen::Vector2d(x + c * p.x() - s * p.y(), y + s * p.x() + c * p.y());
}

Pose2 Pose2::inverse() const {
  const double c = std::cos(theta), s = std::sin(theta);
  return Pose2(-c * x - s * y, s * x - c * y, wrapAngle(-theta));
}

Pose2 Pose2::interpolate(const Pose2& a, const Pose2& b, double t) {
  return Pose2(a.x + t * (b.x - a.x), a.y + t * (b.y - a.y),
               wrapAngle(a.theta + t * angleDiff(b.theta, a.theta)));
}

Pose2 Pose2::fromIsometry(const Eigen::Isometry3d& T) {
  return Pose2(T.translation().x(), T.translation().y(), yawOf(T.rotation()));
}

Eigen::Isometry3d Pose2::toIsometry(double z) const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

double yawOf(const Eigen::Matrix3d& R) { return std::atan2(R(1, 0), R(0, 0)); }

Eigen::Matrix3d rotationRPY(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Isometry3d interpolate(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double t) {
  const Eigen::Quaterniond qa(a.rotation()), qb(b.rotation());
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = qa.slerp(t, qb).toRotationMatrix();
  T.translation() = (1.0 - t) * a.translation() + t * b.translation();
  return T;
}

Eigen::Isometry3d makeIsometry(double x, double y, double z, double roll, double pitch,
                               double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = rotationRPY(roll, pitch, yaw);
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

double pointSegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                            const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double l2 = ab.squaredNorm();
  const double t = l2 > 0.0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

bool segmentCrossesSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                           const Eigen::Vector2d& c, const Eigen::Vector2d& d) {
  auto cross = [](const Eigen::Vector2d& u, const Eigen::Vector2d& v) {
    return u.x() * v.y() - u.y() * v.x();
  };
  const Eigen::Vector2d ab = b - a, cd = d - c;
  const double den = cross(ab, cd);
  if (std::abs(den) < 1e-15) return false;
  const double t = cross(c - a, cd) / den, u = cross(c - a, ab) / den;
  return t > 0.0 && t <= 1.0 && u >= 0.0 && u <= 1.0;
}

}  // namespace edgeloc
