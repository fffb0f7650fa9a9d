#include "edgeloc/core/odometry_scale.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace edgeloc {

void OdometryScaleOptions::validate() const {
  auto pos = [](double v, const char* f) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw std::invalid_argument(std::string("OdometryScaleOptions.") + f +
                                  " must be a finite positive number, got " + std::to_string(v));
  };
  pos(min_stretch, "min_stretch");
  pos(max_turn, "max_turn");
  pos(prior_length, "prior_length");
  pos(max_correction, "max_correction");
  if (max_correction >= 0.5)
    throw std::invalid_argument("OdometryScaleOptions.max_correction must be below 0.5, got " +
                                std::to_string(max_correction));
}

OdometryScaleEstimator::OdometryScaleEstimator(const OdometryScaleOptions& o) : opt_(o) {
  opt_.validate();
}

void OdometryScaleEstimator::addFix(const Pose2& registered, const Pose2& odom) {
  if (!opt_.enabled) return;
  if (!open_ || std::abs(angleDiff(odom.theta, start_odom_.theta)) > opt_.max_turn) {
    breakStretch();
    open_ = true;
    start_registered_ = registered;
    start_odom_ = odom;
    return;
  }
  const double d_odom = (odom.translation() - start_odom_.translation()).norm();
  if (d_odom < opt_.min_stretch) return;
  const double d_reg = (registered.translation() - start_registered_.translation()).norm();
  if (!(std::abs(d_reg / d_odom - 1.0) <= opt_.max_correction)) return;  // not this fix
  open_odom_ = d_odom;
  open_registered_ = d_reg;
}

void OdometryScaleEstimator::breakStretch() {
  sum_or_ += open_odom_ * open_registered_;
  sum_oo_ += open_odom_ * open_odom_;
  travel_ += open_odom_;
  open_odom_ = open_registered_ = 0.0;
  open_ = false;
}

double OdometryScaleEstimator::scale() const {
  const double w0 = opt_.prior_length * opt_.prior_length;
  const double num = w0 + sum_or_ + open_odom_ * open_registered_;
  const double den = w0 + sum_oo_ + open_odom_ * open_odom_;
  return std::clamp(num / den, 1.0 - opt_.max_correction, 1.0 + opt_.max_correction);
}

double OdometryScaleEstimator::support() const { return travel_ + open_odom_; }

}  // namespace edgeloc
