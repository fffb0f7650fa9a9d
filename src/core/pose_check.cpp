#include "edgeloc/core/pose_check.h"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace edgeloc {

void PoseCheckOptions::validate() const {
  if (!(max_position_error > 0)) throw std::invalid_argument("max_position_error must be > 0");
  if (!(max_heading_error > 0)) throw std::invalid_argument("max_heading_error must be > 0");
  if (!(sigma_factor > 0)) throw std::invalid_argument("sigma_factor must be > 0");
  if (covariance_floor < 0 || heading_floor < 0)
    throw std::invalid_argument("covariance_floor and heading_floor must be >= 0");
  if (settle_time < 0) throw std::invalid_argument("settle_time must be >= 0");
  if (excuse_start < 0 || excuse_duration < 0)
    throw std::invalid_argument("excuse_start and excuse_duration must be >= 0 [s]");
  if (!(confident_sigma >= 0) || !(max_confident_error > 0))
    throw std::invalid_argument("confident_sigma must be >= 0 and max_confident_error > 0 [m]");
}

std::string covarianceProblem(const Eigen::Matrix3d& cov) {
  if (!cov.allFinite()) return "non-finite covariance";
  const double scale = std::max(cov.cwiseAbs().maxCoeff(), 1e-300);
  if ((cov - cov.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale)
    return "covariance not symmetric";
  const double min_eig = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov, Eigen::EigenvaluesOnly)
                             .eigenvalues()
                             .minCoeff();
  if (!(min_eig > 0.0)) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "covariance not positive definite (smallest eigenvalue %g)",
                  min_eig);
    return buf;
  }
  return "";
}

std::string poseProblem(const Pose2& pose, const Eigen::Matrix3d& cov) {
  if (!std::isfinite(pose.x) || !std::isfinite(pose.y)) return "non-finite position";
  if (!std::isfinite(pose.theta)) return "non-finite heading";
  return covarianceProblem(cov);
}

PoseChecker::PoseChecker(const PoseCheckOptions& options) : o_(options) { o_.validate(); }

void PoseChecker::addTruth(double t, const Pose2& pose) {
  if (!std::isfinite(t) || !std::isfinite(pose.x) || !std::isfinite(pose.y) ||
      !std::isfinite(pose.theta)) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "ground truth at t=%.2f is not finite (%g, %g, %g)", t, pose.x,
                  pose.y, pose.theta);
    invalid_truth_.push_back(buf);
    return;  // kept out of the interpolation; counted as a failure by check()
  }
  if (!truth_.empty() && t < truth_.back().first) sorted_ = false;
  truth_.emplace_back(t, pose);
}

void PoseChecker::addEstimate(double t, const Pose2& pose, const Eigen::Matrix3d& cov) {
  est_.push_back({t, pose, cov});
}

bool PoseChecker::truthAt(double t, Pose2* out) const {
  if (!sorted_) {
    std::stable_sort(truth_.begin(), truth_.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    sorted_ = true;
  }
  if (truth_.empty() || t < truth_.front().first || t > truth_.back().first) return false;
  auto hi = std::lower_bound(truth_.begin(), truth_.end(), t,
                             [](const auto& a, double v) { return a.first < v; });
  if (hi->first == t) {
    *out = hi->second;
    return true;
  }
  const auto lo = hi - 1;
  if (hi->first - lo->first > 0.5) return false;
  const double s = (t - lo->first) / (hi->first - lo->first);
  *out = Pose2::interpolate(lo->second, hi->second, s);
  return true;
}

PoseCheckResult PoseChecker::check() const {
  PoseCheckResult r;
  r.invalid_truth = static_cast<unsigned>(invalid_truth_.size());
  for (std::size_t i = 0; i < invalid_truth_.size() && r.messages.size() < 5; ++i)
    r.messages.push_back(invalid_truth_[i]);
  if (est_.empty()) {
    r.messages.push_back("no estimates");
    return r;
  }
  const double t0 = std::min_element(est_.begin(), est_.end(), [](const Est& a, const Est& b) {
                      return a.t < b.t;
                    })->t;
  double sum = 0;
  auto note = [&](const std::string& s) {
    if (r.messages.size() < 20) r.messages.push_back(s);
  };
  const double truth0 =
      truth_.empty()
          ? 0.0
          : std::min_element(truth_.begin(), truth_.end(), [](const auto& a, const auto& b) {
              return a.first < b.first;
            })->first;
  for (const Est& e : est_) {
    char buf[256];
    const std::string bad = std::isfinite(e.t) ? poseProblem(e.p, e.cov) : "non-finite stamp";
    if (!bad.empty()) {
      // Never excused: a non-finite or impossible pose must not be published at all.
      ++r.invalid_estimates;
      std::snprintf(buf, sizeof buf, "t=%.2f: invalid estimate: %s (pose %g, %g, %g)", e.t,
                    bad.c_str(), e.p.x, e.p.y, e.p.theta);
      note(buf);
      continue;
    }
    Pose2 truth;
    if (!truthAt(e.t, &truth)) continue;
    if (o_.confident_sigma > 0) {
      const double sxy = std::sqrt(std::max(e.cov(0, 0), e.cov(1, 1)));
      const double pe = (e.p.translation() - truth.translation()).norm();
      if (sxy < o_.confident_sigma && pe > o_.max_confident_error) {
        ++r.confident_failures;  // never excused: a tight covariance on a wrong pose
        std::snprintf(buf, sizeof buf,
                      "t=%.2f: confidently wrong: %.3f m off with sigma %.3f m (< %.3f m)", e.t, pe,
                      sxy, o_.confident_sigma);
        note(buf);
      }
    }
    if (e.t - t0 < o_.settle_time) continue;
    const double since_truth = e.t - truth0;
    if (since_truth >= o_.excuse_start && since_truth < o_.excuse_start + o_.excuse_duration) {
      ++r.excused;
      continue;
    }
    ++r.checked;
    const Eigen::Vector2d d = e.p.translation() - truth.translation();
    const double dth = angleDiff(e.p.theta, truth.theta);
    const double pe = d.norm();
    sum += pe;
    r.max_position_error = std::max(r.max_position_error, pe);
    r.max_heading_error = std::max(r.max_heading_error, std::abs(dth));
    if (pe > o_.max_position_error) {
      ++r.position_failures;
      std::snprintf(buf, sizeof buf, "t=%.2f: position error %.3f m > %.3f m", e.t, pe,
                    o_.max_position_error);
      note(buf);
    }
    if (std::abs(dth) > o_.max_heading_error) {
      ++r.heading_failures;
      std::snprintf(buf, sizeof buf, "t=%.2f: heading error %.2f deg > %.2f deg", e.t,
                    rad2deg(std::abs(dth)), rad2deg(o_.max_heading_error));
      note(buf);
    }
    const Eigen::Matrix2d S = e.cov.topLeftCorner<2, 2>() + o_.covariance_floor *
                                                                o_.covariance_floor *
                                                                Eigen::Matrix2d::Identity();
    const double m2 = d.dot(S.inverse() * d);
    const double sth = std::sqrt(std::max(0.0, e.cov(2, 2)) + o_.heading_floor * o_.heading_floor);
    if (!(m2 <= o_.sigma_factor * o_.sigma_factor) || std::abs(dth) > o_.sigma_factor * sth) {
      ++r.covariance_failures;
      std::snprintf(buf, sizeof buf,
                    "t=%.2f: error (%.3f m, %.2f deg) outside %.0f sigma of its covariance "
                    "(Mahalanobis %.2f, heading sigma %.2f deg)",
                    e.t, pe, rad2deg(dth), o_.sigma_factor, std::sqrt(m2), rad2deg(sth));
      note(buf);
    }
  }
  if (r.checked) r.mean_position_error = sum / r.checked;
  if (r.checked < o_.min_poses)
    note("only " + std::to_string(r.checked) + " poses could be checked against ground truth");
  return r;
}

}  // namespace edgeloc
