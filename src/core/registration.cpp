#include "edgeloc/core/registration.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace edgeloc {

void RegistrationOptions::validate() const {
  auto pos = [](double v, const char* f) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw std::invalid_argument(std::string("RegistrationOptions.") + f +
                                  " must be a finite positive number, got " + std::to_string(v));
  };
  pos(window_xy, "window_xy");
  pos(step_initial, "step_initial");
  pos(step_final, "step_final");
  pos(window_theta, "window_theta");
  pos(step_theta_initial, "step_theta_initial");
  pos(step_theta_final, "step_theta_final");
  pos(cov_step_xy, "cov_step_xy");
  pos(cov_step_theta, "cov_step_theta");
  pos(cov_log_floor, "cov_log_floor");
  pos(cov_floor_theta, "cov_floor_theta");
  pos(cov_max_std_xy, "cov_max_std_xy");
  pos(cov_max_std_theta, "cov_max_std_theta");
  pos(peak_ring_sigmas, "peak_ring_sigmas");
  if (step_final > step_initial)
    throw std::invalid_argument("RegistrationOptions.step_final must not exceed step_initial");
  if (step_theta_final > step_theta_initial)
    throw std::invalid_argument(
        "RegistrationOptions.step_theta_final must not exceed step_theta_initial");
  if (max_iterations < 1)
    throw std::invalid_argument("RegistrationOptions.max_iterations must be at least 1");
  if (restarts < 0) throw std::invalid_argument("RegistrationOptions.restarts must be >= 0");
}

bool segmentCrossesWalls(const std::vector<MapWall>& walls, const Eigen::Vector2d& a,
                         const Eigen::Vector2d& b) {
  if ((b - a).squaredNorm() == 0.0) return false;
  for (const auto& w : walls)
    if (segmentCrossesSegment(a, b, w.a, w.b)) return true;
  return false;
}

Registrar::Registrar(std::shared_ptr<const GlobalMap> map, std::shared_ptr<const FastScorer> scorer,
                     const RegistrationOptions& opt)
    : map_(std::move(map)), scorer_(std::move(scorer)), opt_(opt) {
  opt_.validate();
  if (!map_ || !scorer_) throw std::invalid_argument("Registrar: map and scorer are required");
  if (opt_.cov_step_xy < 2.0 * scorer_->options().fast_resolution - 1e-12)
    throw std::invalid_argument(
        "RegistrationOptions.cov_step_xy must be at least two cells of the fast grid "
        "(ScoreGridOptions.fast_resolution): a bilinear surface is flat inside a cell");
}

RegistrationResult Registrar::register2D(const std::vector<FloorPoint>& points,
                                         const Pose2& predicted, double heading,
                                         double heading_variance) const {
  return climb(points, predicted, true, heading, heading_variance);
}

RegistrationResult Registrar::register3D(const std::vector<FloorPoint>& points,
                                         const Pose2& predicted) const {
  return climb(points, predicted, false, predicted.theta, 0.0);
}

RegistrationResult Registrar::climb(const std::vector<FloorPoint>& points, const Pose2& predicted,
                                    bool fix_theta, double heading, double heading_variance) const {
  RegistrationResult r;
  r.heading_fixed = fix_theta;
  const Pose2 center(predicted.x, predicted.y, fix_theta ? heading : predicted.theta);
  const double eps = 1e-9;
  auto inside = [&](double dx, double dy, double dt) {
    return std::abs(dx) <= opt_.window_xy + eps && std::abs(dy) <= opt_.window_xy + eps &&
           (fix_theta || std::abs(dt) <= opt_.window_theta + eps);
  };
  // A candidate is admissible when its correction from the prediction crosses no wall.
  auto admissible = [&](const Pose2& p) {
    if (segmentCrossesWalls(map_->walls, predicted.translation(), p.translation())) {
      ++r.rejected_wall;
      return false;
    }
    return true;
  };
  auto eval = [&](const Pose2& p) {
    ++r.evaluations;
    return scorer_->score(points, p);
  };
  Pose2 best = center;
  double best_s = admissible(center) ? eval(center) : -1.0;
  if (opt_.coarse_lattice) {
    const int nxy = static_cast<int>(std::floor(opt_.window_xy / opt_.step_initial + eps));
    const int nt =
        fix_theta ? 0
                  : static_cast<int>(std::floor(opt_.window_theta / opt_.step_theta_initial + eps));
    for (int it = -nt; it <= nt; ++it)
      for (int iy = -nxy; iy <= nxy; ++iy)
        for (int ix = -nxy; ix <= nxy; ++ix) {
          if (ix == 0 && iy == 0 && it == 0) continue;
          const Pose2 c(center.x + ix * opt_.step_initial, center.y + iy * opt_.step_initial,
                        wrapAngle(center.theta + it * opt_.step_theta_initial));
          if (!admissible(c)) continue;
          const double s = eval(c);
          if (s > best_s) {
            best_s = s;
            best = c;
          }
        }
  }
  if (best_s < 0.0) {  // nothing admissible (prediction itself refused): stay at the prediction
    r.pose = center;
    r.score = scorer_->score(points, center);
    r.covariance = covariance(points, center, fix_theta, heading_variance);
    return r;
  }
  double step = opt_.step_initial, tstep = opt_.step_theta_initial;
  int restarts_left = opt_.restarts;
  double round_start = best_s;
  while (r.iterations < opt_.max_iterations) {
    Pose2 nb_best = best;
    double nb_s = best_s;
    for (int dt = fix_theta ? 0 : -1; dt <= (fix_theta ? 0 : 1); ++dt)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          if (dx == 0 && dy == 0 && dt == 0) continue;
          const Pose2 c(best.x + dx * step, best.y + dy * step, wrapAngle(best.theta + dt * tstep));
          if (!inside(c.x - center.x, c.y - center.y, angleDiff(c.theta, center.theta))) continue;
          if (!admissible(c)) continue;
          const double s = eval(c);
          if (s > nb_s) {
            nb_s = s;
            nb_best = c;
          }
        }
    if (nb_s > best_s) {
      best = nb_best;
      best_s = nb_s;
      ++r.iterations;
      continue;
    }
    if (step <= opt_.step_final + eps && (fix_theta || tstep <= opt_.step_theta_final + eps)) {
      // Iterated hill climbing: restart from the optimum with a medium step while it helps.
      if (restarts_left-- <= 0 || best_s <= round_start) break;
      round_start = best_s;
      step = opt_.step_initial / 2.0;
      tstep = opt_.step_theta_initial / 2.0;
      continue;
    }
    step = std::max(opt_.step_final, step / 2.0);
    tstep = std::max(opt_.step_theta_final, tstep / 2.0);
  }
  r.pose = best;
  r.score = best_s;
  r.at_window_edge = std::abs(best.x - center.x) >= opt_.window_xy - opt_.step_final / 2 ||
                     std::abs(best.y - center.y) >= opt_.window_xy - opt_.step_final / 2 ||
                     (!fix_theta && std::abs(angleDiff(best.theta, center.theta)) >=
                                        opt_.window_theta - opt_.step_theta_final / 2);
  r.covariance = covariance(points, best, fix_theta, heading_variance);
  r.peak_sharpness = peakSharpness(points, best);
  return r;
}

double Registrar::peakSharpness(const std::vector<FloorPoint>& points, const Pose2& pose) const {
  const double peak = scorer_->score(points, pose);
  if (peak <= 0.0) return 0.0;
  const double rad = opt_.peak_ring_sigmas * scorer_->options().combinedSigma();
  double ring = 0.0;
  for (int k = 0; k < 8; ++k) {
    const double a = k * kPi / 4.0;
    ring += scorer_->score(
        points, Pose2(pose.x + rad * std::cos(a), pose.y + rad * std::sin(a), pose.theta));
  }
  return std::clamp(1.0 - ring / 8.0 / peak, 0.0, 1.0);
}

Eigen::Matrix3d Registrar::covariance(const std::vector<FloorPoint>& points, const Pose2& pose,
                                      bool heading_fixed, double heading_variance) const {
  const double maxs = scorer_->options().max_score;
  const double epsl = opt_.cov_log_floor;
  // Robust negative log score: each point is an observation of the map's Gaussians.
  auto cost = [&](const Eigen::Vector3d& d) {
    const Pose2 p(pose.x + d[0], pose.y + d[1], pose.theta + d[2]);
    double c = 0.0;
    for (const auto& e : points) {
      const double w = std::clamp(static_cast<double>(e.score) / maxs, 0.0, 1.0);
      c -= w * std::log(epsl + scorer_->at(p * e.p) / maxs);
    }
    return c;
  };
  const int n = heading_fixed ? 2 : 3;
  const Eigen::Vector3d h(opt_.cov_step_xy, opt_.cov_step_xy, opt_.cov_step_theta);
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  const double f0 = cost(Eigen::Vector3d::Zero());
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d ei = Eigen::Vector3d::Zero();
    ei[i] = h[i];
    H(i, i) = (cost(ei) - 2 * f0 + cost(-ei)) / (h[i] * h[i]);
    for (int j = i + 1; j < n; ++j) {
      Eigen::Vector3d ej = Eigen::Vector3d::Zero();
      ej[j] = h[j];
      H(i, j) = H(j, i) =
          (cost(ei + ej) - cost(ei - ej) - cost(-ei + ej) + cost(-ei - ej)) / (4 * h[i] * h[j]);
    }
  }
  // Positive definite inverse with caps for unconstrained directions; theta is scaled by 1 m
  // so that the eigen-decomposition mixes comparable units.
  const Eigen::Vector3d cap(opt_.cov_max_std_xy, opt_.cov_max_std_xy, opt_.cov_max_std_theta);
  const double min_cap = cap.head(n).minCoeff();
  const double lam_min = 1.0 / (min_cap * min_cap * 1e4);
  auto inverse_pd = [lam_min](const auto& Hn) {
    using M = std::decay_t<decltype(Hn)>;
    Eigen::SelfAdjointEigenSolver<M> es(Hn);
    auto inv = es.eigenvalues().eval();
    for (int i = 0; i < inv.size(); ++i) inv[i] = inv[i] > lam_min ? 1.0 / inv[i] : 1.0 / lam_min;
    return M(es.eigenvectors() * inv.asDiagonal() * es.eigenvectors().transpose());
  };
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  if (n == 2)
    C.topLeftCorner<2, 2>() = inverse_pd(Eigen::Matrix2d(H.topLeftCorner<2, 2>()));
  else
    C = inverse_pd(H);
  for (int i = 0; i < n; ++i)
    if (C(i, i) > cap[i] * cap[i]) {
      const double s = cap[i] / std::sqrt(C(i, i));
      C.row(i) *= s;
      C.col(i) *= s;
    }
  if (heading_fixed) C(2, 2) = std::max(heading_variance, 0.0);
  const double res = scorer_->options().fast_resolution;
  C(0, 0) += res * res;
  C(1, 1) += res * res;
  C(2, 2) += opt_.cov_floor_theta * opt_.cov_floor_theta;
  return C;
}

}  // namespace edgeloc
