#include "edgeloc/core/heading_offset.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace edgeloc {

void HeadingOffsetOptions::validate() const {
  auto pos = [](double v, const char* f) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw std::invalid_argument(std::string("HeadingOffsetOptions.") + f +
                                  " must be a finite positive number, got " + std::to_string(v));
  };
  pos(min_stretch, "min_stretch");
  pos(max_turn, "max_turn");
  pos(max_turn_step, "max_turn_step");
  pos(prior_length, "prior_length");
  pos(max_offset, "max_offset");
  if (max_offset >= deg2rad(30.0))
    throw std::invalid_argument(
        "HeadingOffsetOptions.max_offset must be below 30 deg (0.5236 rad), got " +
        std::to_string(max_offset));
}

HeadingOffsetEstimator::HeadingOffsetEstimator(const HeadingOffsetOptions& o) : opt_(o) {
  opt_.validate();
}

void HeadingOffsetEstimator::addFix(const Pose2& registered, const Pose2& odom) {
  if (!opt_.enabled) return;
  const bool turning =
      have_last_ && std::abs(angleDiff(odom.theta, last_odom_.theta)) > opt_.max_turn_step;
  have_last_ = true;
  if (turning) {
    if (open_) breakStretch();
    last_odom_ = odom;
    return;
  }
  if (!open_ || std::abs(angleDiff(odom.theta, start_odom_.theta)) > opt_.max_turn) {
    breakStretch();
    open_ = true;
    start_registered_ = registered;
    start_odom_ = last_odom_ = odom;
    rho0_ = wrapAngle(registered.theta - odom.theta);
    rho_sum_ = rho_travel_ = fixes_ll_ = fixes_llo_ = 0.0;
    return;
  }
  const double w = (odom.translation() - last_odom_.translation()).norm();
  rho_sum_ += w * angleDiff(wrapAngle(registered.theta - odom.theta), rho0_);
  rho_travel_ += w;
  last_odom_ = odom;
  const Eigen::Vector2d dv_odom = odom.translation() - start_odom_.translation();
  const Eigen::Vector2d dv_reg = registered.translation() - start_registered_.translation();
  const double length = dv_odom.norm();
  if (length < opt_.min_stretch) return;  // the travel since the start is at least the length
  // The displacements' rotation odom -> map (the truth's), against the headings'.
  const double course =
      angleDiff(std::atan2(dv_reg.y(), dv_reg.x()), std::atan2(dv_odom.y(), dv_odom.x()));
  const double offset = wrapAngle(rho0_ + rho_sum_ / rho_travel_ - course);
  if (!(std::abs(offset) <= opt_.max_offset)) return;  // a jump sideways: not this fix
  // Each fix's chord from the start is an estimate whose noise is the two ends' registrations:
  // averaged over the stretch's fixes, each weighted by its length squared, one fix's error at
  // the end (a turn beginning, a door) does not decide it.
  fixes_ll_ += length * length;
  fixes_llo_ += length * length * offset;
  open_length_ = length;
  open_offset_ = fixes_llo_ / fixes_ll_;
}

void HeadingOffsetEstimator::breakStretch() {
  sum_ll_ += open_length_ * open_length_;
  sum_llo_ += open_length_ * open_length_ * open_offset_;
  travel_ += open_length_;
  open_length_ = open_offset_ = 0.0;
  open_ = false;
}

double HeadingOffsetEstimator::offset() const {
  const double w0 = opt_.prior_length * opt_.prior_length;
  const double l2 = open_length_ * open_length_;
  return std::clamp((sum_llo_ + l2 * open_offset_) / (w0 + sum_ll_ + l2), -opt_.max_offset,
                    opt_.max_offset);
}

double HeadingOffsetEstimator::support() const { return travel_ + open_length_; }

}  // namespace edgeloc
