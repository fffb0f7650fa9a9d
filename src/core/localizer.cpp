#include "edgeloc/core/localizer.h"

#include "edgeloc/core/fusion.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace edgeloc {

void LocalizerOptions::validate() const {
  score.validate();
  registration.validate();
  global.validate();
  changes.validate();
  auto fin = [](double v, const char* f, bool positive) {
    if (!std::isfinite(v) || (positive ? !(v > 0.0) : !(v >= 0.0)))
      throw std::invalid_argument(std::string("LocalizerOptions.") + f + " must be " +
                                  (positive ? "positive" : ">= 0") + ", got " + std::to_string(v));
  };
  if (!std::isfinite(map_axis_offset))
    throw std::invalid_argument("LocalizerOptions.map_axis_offset must be finite [rad]");
  fin(max_heading_jump, "max_heading_jump", true);
  fin(heading_gate, "heading_gate", true);
  fin(min_heading_std, "min_heading_std", false);
  fin(lost_score, "lost_score", false);
  fin(lost_sharpness, "lost_sharpness", false);
  fin(lost_search_radius, "lost_search_radius", true);
  fin(lost_search_angle, "lost_search_angle", true);
  fin(recover_score, "recover_score", false);
  fin(initial_pose_search_std, "initial_pose_search_std", true);
  fin(odom_noise_xy, "odom_noise_xy", false);
  fin(odom_noise_theta, "odom_noise_theta", false);
  fin(odom_noise_theta_per_m, "odom_noise_theta_per_m", false);
  fin(measurement_correlation, "measurement_correlation", true);
  fin(covariance_floor_xy, "covariance_floor_xy", false);
  fin(covariance_floor_theta, "covariance_floor_theta", false);
  fin(innovation_gate, "innovation_gate", true);
  fin(kidnap_drop_ratio, "kidnap_drop_ratio", false);
  fin(challenge_min_level, "challenge_min_level", false);
  fin(challenge_max_incumbent_level, "challenge_max_incumbent_level", false);
  fin(sweep_max_travel, "sweep_max_travel", false);
  fin(sweep_max_turn, "sweep_max_turn", false);
  if (global_confirm_cycles < 1)
    throw std::invalid_argument("LocalizerOptions.global_confirm_cycles must be >= 1 [cycles]");
  if (!(research_growth >= 1.0))
    throw std::invalid_argument("LocalizerOptions.research_growth must be >= 1");
  if (global_check_period < 1)
    throw std::invalid_argument("LocalizerOptions.global_check_period must be >= 1 [cycles]");
  if (challenge_cycles < 1)
    throw std::invalid_argument("LocalizerOptions.challenge_cycles must be >= 1 [cycles]");
  if (score_level_cycles < 1)
    throw std::invalid_argument("LocalizerOptions.score_level_cycles must be >= 1 [cycles]");
  if (max_outliers_in_row < 1)
    throw std::invalid_argument("LocalizerOptions.max_outliers_in_row must be >= 1");
  fin(change_min_score, "change_min_score", false);
  if (lost_score > 1.0) throw std::invalid_argument("LocalizerOptions.lost_score must be <= 1");
  if (recover_score > 1.0)
    throw std::invalid_argument("LocalizerOptions.recover_score must be <= 1");
  if (lost_after < 1) throw std::invalid_argument("LocalizerOptions.lost_after must be >= 1");
  if (min_points < 1) throw std::invalid_argument("LocalizerOptions.min_points must be >= 1");
}

const char* toString(LocalizerState s) {
  switch (s) {
    case LocalizerState::WaitingForInitialPose:
      return "waiting_for_initial_pose";
    case LocalizerState::GlobalSearch:
      return "global_search";
    case LocalizerState::Tracking:
      return "tracking";
    case LocalizerState::Lost:
      return "lost";
  }
  return "unknown";
}

Localizer::Localizer(const GlobalMap& map, const LocalizerOptions& opt)
    : opt_(opt), changes_(map, opt.changes) {
  opt_.validate();
  map_ = std::make_shared<const GlobalMap>(map);
  scorer_ = std::make_shared<const FastScorer>(*map_, opt_.score);
  registrar_ = std::make_shared<const Registrar>(map_, scorer_, opt_.registration);
  global_ = std::make_shared<const GlobalSearcher>(map_, registrar_, opt_.global);
}

void Localizer::setInitialPose(const Pose2& p, const Eigen::Matrix3d& cov) {
  pose_ = p;
  cov_ = cov;
  have_pose_ = true;
  initial_pending_ = true;
  initial_has_odom_ = false;
  tracks_.clear();
  has_challenger_ = false;
  score_mean_ = score_level_ = 0.0;
  score_level_n_ = 0;
  bad_in_row_ = outliers_in_row_ = 0;
  state_ = LocalizerState::Tracking;
}

void Localizer::setInitialPose(const Pose2& p, const Eigen::Matrix3d& cov, const Pose2& odom) {
  setInitialPose(p, cov);
  initial_has_odom_ = true;
  initial_odom_ = odom;
}

void Localizer::requestGlobalLocalization() {
  have_pose_ = false;
  initial_pending_ = false;
  tracks_.clear();
  has_challenger_ = false;
  score_mean_ = score_level_ = 0.0;
  score_level_n_ = 0;
  confirm_count_ = 0;
  sweep_valid_ = false;
  bad_in_row_ = outliers_in_row_ = 0;
  state_ = LocalizerState::GlobalSearch;
}

bool Localizer::headingUsable(const HeadingObs& h, double predicted, double* resolved,
                              double predicted_var) const {
  if (!h.valid || !std::isfinite(h.heading)) return false;
  const double r = resolveManhattanAmbiguity(h.heading + opt_.map_axis_offset, predicted);
  const double nu = angleDiff(r, predicted);
  if (std::abs(nu) > opt_.max_heading_jump) return false;
  if (predicted_var >= 0.0) {
    const double hvar = std::max(h.variance, opt_.min_heading_std * opt_.min_heading_std);
    if (nu * nu / (predicted_var + hvar) > opt_.heading_gate) return false;
  }
  *resolved = r;
  return true;
}

RegistrationResult Localizer::registerNear(const MatureMap& m, const Pose2& predicted,
                                           double predicted_var) const {
  double h = 0.0;
  if (!headingUsable(m.heading, predicted.theta, &h, predicted_var))
    return registrar_->register3D(m.points, predicted);
  const double hvar = std::max(m.heading.variance, opt_.min_heading_std * opt_.min_heading_std);
  return registrar_->register2D(m.points, predicted, h, hvar);
}

GlobalSearchResult Localizer::globalLocalize(const std::vector<FloorPoint>& points,
                                             const HeadingObs& heading) const {
  const SearchRegion region =
      heading.valid ? SearchRegion::wholeMapWithHeading(*map_, opt_.global.margin,
                                                        heading.heading + opt_.map_axis_offset,
                                                        opt_.global.heading_window)
                    : SearchRegion::wholeMap(*map_, opt_.global.margin);
  return global_->search(points, region);
}

void Localizer::accept(LocalizationResult& r, const Pose2& odom) {
  pose_ = r.pose;
  odom_ = odom;
  cov_ = r.covariance;
  // The published covariance adds the systematic error no filtering removes (the same edges
  // seen with the same range bias cycle after cycle); the filter keeps its own.
  r.covariance(0, 0) += opt_.covariance_floor_xy * opt_.covariance_floor_xy;
  r.covariance(1, 1) += opt_.covariance_floor_xy * opt_.covariance_floor_xy;
  r.covariance(2, 2) += opt_.covariance_floor_theta * opt_.covariance_floor_theta;
  have_pose_ = true;
  r.pose_valid = true;
  correction_.update(r.stamp, r.pose, odom);
  r.map_to_odom = correction_.mapToOdom();
}

bool Localizer::challengeTracking(const MatureMap& m, const Pose2& odom, double score,
                                  LocalizationResult& r) {
  if (!opt_.kidnap_check) return false;
  const GlobalSearchOptions& g = opt_.global;
  if (has_challenger_) {
    const Pose2 pred = challenger_.pose * (challenger_.odom.inverse() * odom);
    const RegistrationResult rr = registerNear(m, pred);
    challenger_.pose = rr.pose;
    challenger_.odom = odom;
    // A cycle with too few edges to tell places apart counts for neither; otherwise the
    // challenger must lead on every cycle.
    if (m.points.size() < opt_.challenge_min_points) return false;
    challenger_.evidence += rr.score;
    incumbent_evidence_ += score;
    if (rr.score * g.ambiguity_ratio <= score) {
      has_challenger_ = false;
      return false;
    }
    challenge_scores_.push_back(rr.score);
    incumbent_scores_.push_back(score);
    if (challenge_scores_.size() > opt_.challenge_cycles)
      challenge_scores_.erase(challenge_scores_.begin());
    if (incumbent_scores_.size() > opt_.challenge_cycles)
      incumbent_scores_.erase(incumbent_scores_.begin());
    if (++challenge_done_ < opt_.challenge_cycles) return false;
    // It led on every cycle. Leading alone is weak evidence in a poor view, where every pose
    // explains little and a few false edges decide; a real kidnap shows an ordinary view of
    // another place, which the right pose explains about as well as normal tracking does. So
    // its mean over the last challenge_cycles cycles must reach that level (the mean, not each
    // cycle: a right pose's single cycles scatter, 1 in 10 below 0.75 of the level on the
    // hallway bag, while the mean of several holds).
    auto mean = [](const std::vector<double>& v) {
      double sum = 0.0;
      for (const double x : v) sum += x;
      return v.empty() ? 0.0 : sum / static_cast<double>(v.size());
    };
    const double level = score_level_ > 0.0 ? mean(challenge_scores_) / score_level_ : 1.0;
    const double incumbent_level =
        score_level_ > 0.0 ? mean(incumbent_scores_) / score_level_ : 0.0;
    // The tracked pose must have failed too: a look-alike place that only explains a good view a
    // little better is no kidnap.
    std::ostringstream why;
    if (incumbent_level >= opt_.challenge_max_incumbent_level)
      why << "the tracked pose still scores " << incumbent_level
          << " of the normal level (challenge_max_incumbent_level "
          << opt_.challenge_max_incumbent_level << ")";
    else if (level < opt_.challenge_min_level)
      why << "scores only " << level << " of the normal level (challenge_min_level "
          << opt_.challenge_min_level << ")";
    if (!why.str().empty()) {
      if (challenge_done_ == opt_.challenge_cycles) ++diag_.held_challengers;
      std::ostringstream os;
      os << r.message << "; a pose " << std::hypot(rr.pose.x - r.pose.x, rr.pose.y - r.pose.y)
         << " m away leads (" << challenge_done_ << " cycles) but " << why.str() << ": not adopted";
      r.message = os.str();
      return false;
    }
    has_challenger_ = false;
    // The challenger kept leading: the robot was carried (or the track had slipped).
    std::ostringstream os;
    os << "kidnap detected: a pose " << std::hypot(rr.pose.x - r.pose.x, rr.pose.y - r.pose.y)
       << " m away led over " << challenge_done_ << " cycles (score sum " << challenger_.evidence
       << " vs " << incumbent_evidence_ << ", recent mean " << level
       << " of the normal level); switched to it";
    r.pose = rr.pose;
    r.covariance = rr.covariance;
    r.score = rr.score;
    r.peak_sharpness = rr.peak_sharpness;
    r.heading_used = rr.heading_fixed;
    r.kidnap_detected = r.recovered = true;
    r.message = os.str();
    ++diag_.kidnaps;
    ++diag_.lost_events;
    ++diag_.recoveries;
    score_mean_ = rr.score;
    since_check_ = 0;
    return true;
  }
  if (m.points.size() < opt_.challenge_min_points) return false;
  const bool drop = score_mean_ > 0.0 && score < opt_.kidnap_drop_ratio * score_mean_;
  // The running mean follows normal cycles only, so a lasting drop keeps triggering checks.
  if (!drop) {
    score_mean_ = score_mean_ > 0.0 ? 0.9 * score_mean_ + 0.1 * score : score;
    // The normal level: the plain mean of the first cycles, then an exponential one.
    score_level_n_ = std::min(score_level_n_ + 1, opt_.score_level_cycles);
    score_level_ += (score - score_level_) / score_level_n_;
  }
  if (!drop && ++since_check_ < opt_.global_check_period) return false;
  since_check_ = 0;
  ++diag_.kidnap_checks;
  const GlobalSearchResult gr = globalLocalize(m.points, m.heading);
  if (!gr.found) return false;
  for (const auto& h : gr.hypotheses) {
    if (h.score * g.ambiguity_ratio <= score) break;  // best first: nothing clearly better
    const bool distinct =
        std::hypot(h.pose.x - r.pose.x, h.pose.y - r.pose.y) > g.distinct_distance ||
        std::abs(angleDiff(h.pose.theta, r.pose.theta)) > g.distinct_angle;
    if (!distinct) continue;
    has_challenger_ = true;
    challenger_ = {h.pose, odom, h.score};
    challenge_scores_.assign(1, h.score);
    incumbent_scores_.assign(1, score);
    incumbent_evidence_ = score;
    challenge_done_ = 1;
    ++diag_.challengers;
    break;
  }
  return false;
}

Eigen::Matrix3d Localizer::predictCovariance(const Pose2& odom) const {
  // First-order propagation through pose composition p' = p * delta: the Jacobian wrt p moves
  // the heading uncertainty into x, y by the lever arm of the increment (in the map frame).
  const Pose2 delta = odom_.inverse() * odom;
  const double dist = std::hypot(delta.x, delta.y);
  const double c = std::cos(pose_.theta), s = std::sin(pose_.theta);
  const double dx = c * delta.x - s * delta.y, dy = s * delta.x + c * delta.y;
  Eigen::Matrix3d J = Eigen::Matrix3d::Identity();
  J(0, 2) = -dy;
  J(1, 2) = dx;
  Eigen::Matrix3d q = Eigen::Matrix3d::Zero();
  q(0, 0) = q(1, 1) = std::pow(opt_.odom_noise_xy * dist, 2);
  q(2, 2) = std::pow(opt_.odom_noise_theta * std::abs(delta.theta), 2) +
            std::pow(opt_.odom_noise_theta_per_m * dist, 2);
  return J * cov_ * J.transpose() + q;
}

void Localizer::deadReckon(const Pose2& predicted, const Pose2& odom, LocalizationResult& r) {
  r.pose = predicted;
  r.covariance = predictCovariance(odom);
  ++diag_.dead_reckoning;
  accept(r, odom);
}

// Searches the whole map (or continues gathering evidence on held hypotheses). True when a
// unique pose was committed to.
bool Localizer::runGlobal(const MatureMap& mature, const Pose2& odom, LocalizationResult& r) {
  const GlobalSearchOptions& g = opt_.global;
  r.global_search_run = true;
  // At a standstill the mature maps of a head sweep are merged into one wide view (the fuser
  // keeps only the last few local maps); moving on starts the view afresh.
  const Pose2 since = sweep_odom_.inverse() * odom;
  const bool standing = sweep_valid_ && std::hypot(since.x, since.y) < opt_.sweep_max_travel &&
                        std::abs(since.theta) < opt_.sweep_max_turn;
  if (standing && opt_.sweep_merge)
    sweep_points_ = fusePointSets({sweep_points_, mature.points}, MapFuserOptions());
  else
    sweep_points_ = mature.points;
  if (!standing) {
    sweep_odom_ = odom;
    sweep_valid_ = true;
  }
  MatureMap m = mature;
  m.points = sweep_points_;
  if (!tracks_.empty() &&
      static_cast<double>(m.points.size()) >= opt_.research_growth * searched_points_)
    tracks_.clear();  // a much wider view than the hypotheses came from: search it afresh
  // Standing still, a new mature map is the old view widened (a head sweep), not an independent
  // look: summing scores would count the same edges again, and the held hypotheses came from a
  // narrower view. The current map is searched afresh instead (a few ms).
  if (!tracks_.empty() && standing) tracks_.clear();
  if (!tracks_.empty()) {
    // Evidence: every hypothesis moves with odometry and is registered locally.
    double best_score = 0.0;
    for (auto& t : tracks_) {
      const Pose2 pred = t.pose * (t.odom.inverse() * odom);
      const RegistrationResult rr = registerNear(m, pred);
      t.pose = rr.pose;
      t.odom = odom;
      t.evidence += rr.score;
      best_score = std::max(best_score, rr.score);
    }
    std::sort(tracks_.begin(), tracks_.end(),
              [](const Track& a, const Track& b) { return a.evidence > b.evidence; });
    if (best_score < g.min_score) tracks_.clear();  // all hypotheses died: search afresh
  }
  const bool fresh = tracks_.empty();
  if (fresh) {
    ++diag_.global_searches;
    searched_points_ = m.points.size();
    const GlobalSearchResult gr = globalLocalize(m.points, m.heading);
    if (!gr.found) {
      r.message = "global search found no pose scoring above global.min_score";
      return false;
    }
    for (const auto& h : gr.hypotheses)
      if (h.score >= g.candidate_ratio * gr.score) tracks_.push_back({h.pose, odom, h.score});
  }
  r.hypotheses = static_cast<int>(tracks_.size());
  const bool few = fresh && m.points.size() < opt_.global_commit_points;
  const bool unique = !few && (tracks_.size() == 1 ||
                               tracks_[1].evidence < g.ambiguity_ratio * tracks_[0].evidence);
  // A unique result must repeat at the same place (moved with odometry) on
  // global_confirm_cycles cycles in a row: one lucky look at a look-alike place does not commit.
  bool confirmed = false;
  if (unique) {
    const Pose2 prev = confirm_pose_ * (confirm_odom_.inverse() * odom);
    const bool same = confirm_count_ > 0 &&
                      (prev.translation() - tracks_[0].pose.translation()).norm() <= 0.3 &&
                      std::abs(angleDiff(prev.theta, tracks_[0].pose.theta)) <= deg2rad(5.0);
    confirm_count_ = same ? confirm_count_ + 1 : 1;
    confirm_pose_ = tracks_[0].pose;
    confirm_odom_ = odom;
    confirmed = confirm_count_ >= opt_.global_confirm_cycles;
  } else {
    confirm_count_ = 0;
  }
  if (!confirmed) {
    r.ambiguous = true;
    r.pose = tracks_[0].pose;
    ++diag_.ambiguous_cycles;
    std::ostringstream os;
    if (unique)
      os << "unique pose, confirming (" << confirm_count_ << " of " << opt_.global_confirm_cycles
         << " cycles)";
    else if (few)
      os << tracks_.size() << " hypotheses from only " << m.points.size()
         << " edges (global_commit_points " << opt_.global_commit_points << "): gathering evidence";
    else
      os << tracks_.size() << " hypotheses score alike (best " << tracks_[0].evidence << ", second "
         << tracks_[1].evidence << "): gathering evidence";
    r.message = os.str();
    return false;
  }
  // Commit: a final registration of the winner gives score and covariance.
  const Pose2 winner = tracks_[0].pose;
  tracks_.clear();
  confirm_count_ = 0;
  const RegistrationResult rr = registerNear(m, winner);
  r.pose = rr.pose;
  r.score = rr.score;
  r.covariance = rr.covariance;
  r.peak_sharpness = rr.peak_sharpness;
  r.iterations += rr.iterations;
  r.heading_used = rr.heading_fixed;
  return true;
}

LocalizationResult Localizer::update(const MatureMap& m, const Pose2& odom) {
  LocalizationResult r;
  r.stamp = m.stamp;
  ++diag_.cycles;
  const bool enough = m.points.size() >= opt_.min_points;

  if (state_ == LocalizerState::WaitingForInitialPose && !initial_pending_) {
    if (!opt_.global_on_start) {
      r.state = state_;
      r.message = "waiting for an initial pose";
      return r;
    }
    state_ = LocalizerState::GlobalSearch;
  }

  if (state_ == LocalizerState::GlobalSearch) {
    if (!enough) {
      r.state = state_;
      r.message = "global search needs at least min_points edges";
      return r;
    }
    if (runGlobal(m, odom, r)) {
      state_ = LocalizerState::Tracking;
      bad_in_row_ = outliers_in_row_ = 0;
      r.recovered = true;
      ++diag_.recoveries;
      accept(r, odom);
      r.message = "global search committed to a unique pose";
    }
    r.state = state_;
    return r;
  }

  // Tracking (or lost, which searches more widely): predict with odometry.
  Pose2 predicted = pose_ * (odom_.inverse() * odom);
  bool wide_initial = false;
  if (initial_pending_) {
    predicted = initial_has_odom_ ? pose_ * (initial_odom_.inverse() * odom) : pose_;
    odom_ = odom;
    pose_ = predicted;
    wide_initial = std::sqrt(std::max(cov_(0, 0), cov_(1, 1))) > opt_.initial_pose_search_std;
    initial_pending_ = false;
  }
  const Eigen::Matrix3d P = predictCovariance(odom);
  // While tracking, the vanishing-point heading must agree with the odometry prediction (the
  // heading-only update below applies the same gate to its innovation).
  const bool tracking = state_ == LocalizerState::Tracking && !wide_initial;
  const double predicted_var = tracking ? P(2, 2) : -1.0;
  double heading = 0.0;
  const bool heading_seen = headingUsable(m.heading, predicted.theta, &heading);
  const bool heading_ok =
      heading_seen && headingUsable(m.heading, predicted.theta, &heading, predicted_var);
  if (enough && heading_seen && !heading_ok) ++diag_.headings_refused;

  if (!enough) {
    if (heading_seen) {  // thesis Fig. 17: correct the heading alone
      const double hvar = std::max(m.heading.variance, opt_.min_heading_std * opt_.min_heading_std);
      const double nu = angleDiff(heading, predicted.theta);
      const double s = P(2, 2) + hvar;
      r.innovation = nu * nu / s;
      Pose2 p = predicted;
      Eigen::Matrix3d c = P;
      if (!opt_.fuse_odometry) {
        p.theta = heading;
        c.row(2).setZero();
        c.col(2).setZero();
        c(2, 2) = hvar;
      } else if (r.innovation <= opt_.heading_gate) {
        // Scalar Kalman update of theta (x, y follow through their correlation with theta).
        const Eigen::Vector3d k = P.col(2) / s;
        p = Pose2(p.x + k(0) * nu, p.y + k(1) * nu, wrapAngle(p.theta + k(2) * nu));
        c = P - k * P.row(2);
      }
      r.outlier = opt_.fuse_odometry && r.innovation > opt_.heading_gate;
      if (r.outlier) ++diag_.outliers;
      r.pose = p;
      r.covariance = 0.5 * (c + c.transpose());
      accept(r, odom);
      r.heading_used = r.heading_only = !r.outlier;
      ++diag_.heading_only;
      r.message = r.outlier
                      ? "no usable vertical edges; heading disagrees with odometry: odometry only"
                      : "no usable vertical edges: heading-only correction";
    } else {
      deadReckon(predicted, odom, r);
      r.message = "no usable vertical edges and no heading: odometry only";
    }
    r.state = state_;
    return r;
  }

  if (tracking) {
    const RegistrationResult rr = registerNear(m, predicted, predicted_var);
    diag_.wall_rejections += rr.rejected_wall;
    r.iterations = rr.iterations;
    bool good = rr.score >= opt_.lost_score && rr.peak_sharpness >= opt_.lost_sharpness &&
                !rr.at_window_edge;
    // This cycle on odometry alone; the kidnap check may still replace the pose.
    auto odometryOnly = [&](const std::string& why) {
      deadReckon(predicted, odom, r);
      r.score = rr.score;
      r.peak_sharpness = rr.peak_sharpness;
      r.state = state_;
      r.message = why;
      if (challengeTracking(m, odom, rr.score, r)) {
        bad_in_row_ = outliers_in_row_ = 0;
        accept(r, odom);
      }
      return r;
    };
    Pose2 pose = rr.pose;
    Eigen::Matrix3d cov = rr.covariance;
    if (good && opt_.fuse_odometry) {
      // Extended Kalman update: the registration is a measurement of the pose, the odometry
      // prediction the prior; gross outliers (a jump onto another door) are gated out.
      // Only x, y: the heading comes from one image's vanishing point, independent per cycle.
      Eigen::Matrix3d R = rr.covariance;
      R.topLeftCorner<2, 2>() *= opt_.measurement_correlation;
      const Eigen::Vector3d nu(rr.pose.x - predicted.x, rr.pose.y - predicted.y,
                               angleDiff(rr.pose.theta, predicted.theta));
      const Eigen::Matrix3d S_inv = (P + R).inverse();
      r.innovation = nu.dot(S_inv * nu);
      if (!std::isfinite(r.innovation) || r.innovation > opt_.innovation_gate) {
        ++diag_.outliers;
        r.outlier = true;
        if (++outliers_in_row_ < opt_.max_outliers_in_row)
          return odometryOnly(
              "registration disagrees with odometry (gated out): odometry only this cycle");
        // The prediction itself is no longer believed: lost at once.
        good = false;
        bad_in_row_ = std::max(bad_in_row_, opt_.lost_after - 1);
      } else {
        const Eigen::Matrix3d K = P * S_inv;
        const Eigen::Vector3d dx = K * nu;
        const Eigen::Matrix3d IK = Eigen::Matrix3d::Identity() - K;
        pose = Pose2(predicted.x + dx(0), predicted.y + dx(1), wrapAngle(predicted.theta + dx(2)));
        cov = IK * P * IK.transpose() + K * R * K.transpose();  // Joseph form: stays SPD
      }
    }
    if (good) {
      bad_in_row_ = outliers_in_row_ = 0;
      r.pose = pose;
      r.covariance = cov;
      r.score = rr.score;
      r.peak_sharpness = rr.peak_sharpness;
      r.heading_used = rr.heading_fixed;
      r.message = "tracking";
      ++diag_.tracked;
      const bool switched = challengeTracking(m, odom, rr.score, r);
      accept(r, odom);
      if (!switched && opt_.detect_changes && rr.score >= opt_.change_min_score)
        changes_.update(m.points, rr.pose);
      r.state = state_;
      return r;
    }
    ++diag_.bad_cycles;
    if (++bad_in_row_ < opt_.lost_after) {
      std::ostringstream os;
      os << "registration rejected (";
      if (rr.score < opt_.lost_score)
        os << "score " << rr.score << " < lost_score " << opt_.lost_score;
      else if (rr.peak_sharpness < opt_.lost_sharpness)
        os << "flat peak: sharpness " << rr.peak_sharpness << " < lost_sharpness "
           << opt_.lost_sharpness;
      else
        os << "optimum on the search window's edge";
      os << "): odometry only this cycle";
      return odometryOnly(os.str());
    }
    state_ = LocalizerState::Lost;
    ++diag_.lost_events;
  }

  // Lost (or a vague initial pose): widened search around the prediction, then global.
  ++diag_.widened_searches;
  has_challenger_ = false;
  const double radius = wide_initial ? std::max(opt_.lost_search_radius,
                                                3.0 * std::sqrt(std::max(cov_(0, 0), cov_(1, 1))))
                                     : opt_.lost_search_radius;
  const SearchRegion region = heading_ok
                                  ? SearchRegion::around(Pose2(predicted.x, predicted.y, heading),
                                                         radius, opt_.global.heading_window)
                                  : SearchRegion::around(predicted, radius, opt_.lost_search_angle);
  const GlobalSearchResult wr = global_->search(m.points, region);
  if (wr.found && !wr.ambiguous && wr.score >= opt_.recover_score) {
    const RegistrationResult rr = registerNear(m, wr.pose);
    r.pose = rr.pose;
    r.covariance = rr.covariance;
    r.score = rr.score;
    r.peak_sharpness = rr.peak_sharpness;
    r.heading_used = rr.heading_fixed;
    r.iterations = rr.iterations;
    r.recovered = state_ == LocalizerState::Lost;
    if (r.recovered) ++diag_.recoveries;
    state_ = LocalizerState::Tracking;
    bad_in_row_ = outliers_in_row_ = 0;
    accept(r, odom);
    r.state = state_;
    r.message = "widened search found the pose";
    return r;
  }
  if (opt_.global_when_lost) {
    state_ = LocalizerState::GlobalSearch;
    tracks_.clear();
    confirm_count_ = 0;
    sweep_valid_ = false;
    if (runGlobal(m, odom, r)) {
      state_ = LocalizerState::Tracking;
      bad_in_row_ = outliers_in_row_ = 0;
      r.recovered = true;
      ++diag_.recoveries;
      accept(r, odom);
      r.message = "lost: global search recovered the pose";
    }
    r.state = state_;
    return r;
  }
  deadReckon(predicted, odom, r);
  r.state = state_;
  r.message = "lost: widened search failed, odometry only";
  return r;
}

// ----------------------------------------------------------------------------------------------
namespace synthetic {

namespace {
void addWall(GlobalMap& g, Eigen::Vector2d a, Eigen::Vector2d b) {
  MapWall w;
  w.a = a;
  w.b = b;
  g.walls.push_back(w);
}
void addEdge(GlobalMap& g, Eigen::Vector2d p, const char* src) {
  MapEdge e;
  e.p = p;
  e.source = src;
  g.edges.push_back(e);
}
// A wall from a to b (axis-aligned) with door gaps; edges at each wall piece end.
void wallWithDoors(GlobalMap& g, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                   std::mt19937& rng, double door_prob_per_m) {
  const double len = (b - a).norm();
  const Eigen::Vector2d u = (b - a) / len;
  std::uniform_real_distribution<double> U(0.0, 1.0);
  double s = 0.0, piece_start = 0.0;
  while (s + 1.5 < len) {
    s += 0.5 + 2.0 * U(rng);
    if (s + 1.4 > len) break;
    if (U(rng) < door_prob_per_m * 2.5) {
      addWall(g, a + u * piece_start, a + u * s);
      addEdge(g, a + u * s, "door_frame");
      addEdge(g, a + u * (s + 0.9), "door_frame");
      piece_start = s + 0.9;
      s += 0.9;
    }
  }
  addWall(g, a + u * piece_start, b);
}
}  // namespace

GlobalMap corridor(double length, double width, unsigned seed, bool point_symmetric) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  GlobalMap g;
  g.name = point_symmetric ? "synthetic_symmetric_corridor" : "synthetic_corridor";
  addWall(g, {0, 0}, {length, 0});
  addWall(g, {0, width}, {length, width});
  addWall(g, {0, 0}, {0, width});
  addWall(g, {length, 0}, {length, width});
  addEdge(g, {0, 0}, "corner");
  addEdge(g, {0, width}, "corner");
  addEdge(g, {length, 0}, "corner");
  addEdge(g, {length, width}, "corner");
  std::vector<Eigen::Vector2d> pts;
  for (int side = 0; side < 2; ++side) {
    double x = 0.3 + 1.5 * U(rng);
    const double lim = point_symmetric ? length / 2.0 : length - 1.2;
    while (x + 0.9 < lim) {
      const double y = side == 0 ? 0.0 : width;
      pts.push_back({x, y});
      pts.push_back({x + 0.9, y});
      x += 0.9 + 0.5 + 2.0 * U(rng);
    }
  }
  // Pillars and cabinets standing proud of the walls (two visible corners each).
  const int extras = static_cast<int>(length / 3.0);
  for (int i = 0; i < extras; ++i) {
    const double x = 0.3 + ((point_symmetric ? length / 2.0 : length) - 0.9) * U(rng);
    const bool south = U(rng) < 0.5;
    const double y = south ? 0.2 : width - 0.2;
    pts.push_back({x, y});
    pts.push_back({x + 0.3 + 0.5 * U(rng), y});
  }
  for (const auto& p : pts) {
    addEdge(g, p, "door_frame");
    if (point_symmetric) addEdge(g, Eigen::Vector2d(length, width) - p, "door_frame");
  }
  return g;
}

GlobalMap manhattan(double width, double height, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  GlobalMap g;
  g.name = "synthetic_manhattan";
  const double block = 8.0, corr = 2.0, pitch = block + corr;
  addWall(g, {0, 0}, {width, 0});
  addWall(g, {0, height}, {width, height});
  addWall(g, {0, 0}, {0, height});
  addWall(g, {width, 0}, {width, height});
  for (double bx = corr; bx + block <= width - corr + 1e-9; bx += pitch)
    for (double by = corr; by + block <= height - corr + 1e-9; by += pitch) {
      const Eigen::Vector2d c00(bx, by), c10(bx + block, by), c11(bx + block, by + block),
          c01(bx, by + block);
      for (const auto& c : {c00, c10, c11, c01}) addEdge(g, c, "corner");
      wallWithDoors(g, c00, c10, rng, 0.3);
      wallWithDoors(g, c10, c11, rng, 0.3);
      wallWithDoors(g, c11, c01, rng, 0.3);
      wallWithDoors(g, c01, c00, rng, 0.3);
    }
  // Pillars in the corridors.
  const int pillars = static_cast<int>(width * height / 40.0);
  for (int i = 0; i < pillars; ++i) {
    const double x = width * U(rng), y = height * U(rng);
    const double fx = std::fmod(x, pitch), fy = std::fmod(y, pitch);
    if (fx < corr || fy < corr) addEdge(g, {x, y}, "pillar");
  }
  return g;
}

std::vector<FloorPoint> view(const GlobalMap& map, const Pose2& T, const ViewOptions& opt,
                             std::mt19937& rng) {
  std::normal_distribution<double> N(0.0, opt.noise);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::vector<FloorPoint> out;
  const Pose2 inv = T.inverse();
  auto make = [&](const Eigen::Vector2d& pb, double s) {
    FloorPoint fp;
    fp.p = pb + Eigen::Vector2d(N(rng), N(rng));
    fp.cov = Eigen::Matrix2d::Identity() * std::max(opt.noise * opt.noise, 1e-6);
    fp.score = static_cast<float>(s);
    fp.observations = 3;
    return fp;
  };
  for (const auto& e : map.edges) {
    const Eigen::Vector2d pb = inv * e.p;
    const double r = pb.norm();
    if (r < opt.min_range || r > opt.max_range) continue;
    if (std::abs(std::atan2(pb.y(), pb.x())) > opt.fov / 2) continue;
    const Eigen::Vector2d a = T.translation();
    const Eigen::Vector2d d = e.p - a;
    if (segmentCrossesWalls(map.walls, a, a + d * ((d.norm() - 0.05) / d.norm()))) continue;
    if (U(rng) < opt.dropout) continue;
    out.push_back(make(pb, opt.score_min + (opt.score_max - opt.score_min) * U(rng)));
  }
  for (int i = 0; i < opt.clutter; ++i) {
    const double r = opt.min_range + (opt.max_range - opt.min_range) * U(rng);
    const double b = (U(rng) - 0.5) * opt.fov;
    out.push_back(make(Eigen::Vector2d(r * std::cos(b), r * std::sin(b)),
                       opt.score_min + (opt.score_max - opt.score_min) * U(rng) * 0.5));
  }
  std::shuffle(out.begin(), out.end(), rng);
  return out;
}

bool randomPose(const GlobalMap& map, const ViewOptions& opt, std::mt19937& rng, int min_points,
                Pose2* pose, int tries) {
  const Eigen::Vector4d b = mapExtent(map);
  std::uniform_real_distribution<double> X(b[0] + 0.3, b[2] - 0.3), Y(b[1] + 0.3, b[3] - 0.3),
      A(-kPi, kPi);
  ViewOptions clean = opt;
  clean.dropout = 0.0;
  clean.clutter = 0;
  clean.noise = 0.0;
  for (int t = 0; t < tries; ++t) {
    const Pose2 p(X(rng), Y(rng), A(rng));
    bool near_wall = false;
    for (const auto& w : map.walls) {
      const Eigen::Vector2d ab = w.b - w.a;
      const double s = std::clamp((p.translation() - w.a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
      if ((w.a + s * ab - p.translation()).norm() < 0.3) {
        near_wall = true;
        break;
      }
    }
    if (near_wall) continue;
    if (static_cast<int>(view(map, p, clean, rng).size()) >= min_points) {
      *pose = p;
      return true;
    }
  }
  return false;
}

}  // namespace synthetic
}  // namespace edgeloc
