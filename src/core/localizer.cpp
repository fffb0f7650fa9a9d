#include "edgeloc/core/localizer.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include "edgeloc/core/fusion.h"

namespace edgeloc {

void LocalizerOptions::validate() const {
  score.validate();
  registration.validate();
  global.validate();
  changes.validate();
  model.validate();
  tracker.validate();
  hypotheses.validate();
  odometry_scale.validate();
  heading_offset.validate();
  auto fin = [](double v, const char* f, bool positive) {
    if (!std::isfinite(v) || (positive ? !(v > 0.0) : !(v >= 0.0)))
      throw std::invalid_argument(std::string("LocalizerOptions.") + f + " must be " +
                                  (positive ? "positive" : ">= 0") + ", got " + std::to_string(v));
  };
  if (!std::isfinite(map_axis_offset))
    throw std::invalid_argument("LocalizerOptions.map_axis_offset must be finite [rad]");
  fin(max_heading_jump, "max_heading_jump", true);
  fin(min_heading_std, "min_heading_std", false);
  fin(lost_score, "lost_score", false);
  fin(lost_sharpness, "lost_sharpness", false);
  fin(lost_search_radius, "lost_search_radius", true);
  fin(lost_search_angle, "lost_search_angle", true);
  fin(initial_pose_search_std, "initial_pose_search_std", true);
  fin(covariance_floor_xy, "covariance_floor_xy", false);
  fin(covariance_floor_theta, "covariance_floor_theta", false);
  fin(sweep_max_travel, "sweep_max_travel", false);
  fin(sweep_max_turn, "sweep_max_turn", false);
  fin(change_min_score, "change_min_score", false);
  fin(view_change_radius, "view_change_radius", true);
  fin(view_change_memory, "view_change_memory", true);
  if (!(view_change_check > 0.0 && view_change_check <= 1.0))
    throw std::invalid_argument("LocalizerOptions.view_change_check must be in (0, 1]");
  if (lost_score > 1.0) throw std::invalid_argument("LocalizerOptions.lost_score must be <= 1");
  if (lost_after < 1) throw std::invalid_argument("LocalizerOptions.lost_after must be >= 1");
  fin(heading_reset_spread, "heading_reset_spread", true);
  if (max_outliers_in_row < 1)
    throw std::invalid_argument("LocalizerOptions.max_outliers_in_row must be >= 1");
  if (min_points < 1) throw std::invalid_argument("LocalizerOptions.min_points must be >= 1");
  if (!(research_growth >= 1.0))
    throw std::invalid_argument("LocalizerOptions.research_growth must be >= 1");
  if (global_confirm_cycles < 1)
    throw std::invalid_argument("LocalizerOptions.global_confirm_cycles must be >= 1 [cycles]");
  if (lookalike_history > 64)
    throw std::invalid_argument("LocalizerOptions.lookalike_history must be <= 64 [views]");
  if (global_check_period < 1)
    throw std::invalid_argument("LocalizerOptions.global_check_period must be >= 1 [cycles]");
  if (!(ambiguous_posterior >= 0.0 && ambiguous_posterior < 1.0))
    throw std::invalid_argument("LocalizerOptions.ambiguous_posterior must be in [0, 1)");
  if (!(switch_posterior > 0.0 && switch_posterior <= 1.0))
    throw std::invalid_argument("LocalizerOptions.switch_posterior must be in (0, 1]");
  if (!(commit_posterior > 0.0 && commit_posterior <= 1.0))
    throw std::invalid_argument("LocalizerOptions.commit_posterior must be in (0, 1]");
  if (!(switch_posterior > ambiguous_posterior))
    throw std::invalid_argument(
        "LocalizerOptions.switch_posterior must be above ambiguous_posterior");
  if (!(min_explained_fraction >= 0.0 && min_explained_fraction <= 1.0))
    throw std::invalid_argument("LocalizerOptions.min_explained_fraction must be in [0, 1]");
}

const char* toString(LocalizerState s) {
  switch (s) {
    case LocalizerState::WaitingForInitialPose:
      return "waiting_for_initial_pose";
    case LocalizerState::GlobalSearch:
      return "global_search";
    case LocalizerState::Tracking:
      return "tracking";
    case LocalizerState::Ambiguous:
      return "ambiguous";
    case LocalizerState::Lost:
      return "lost";
  }
  return "unknown";
}

Localizer::Localizer(const GlobalMap& map, const LocalizerOptions& opt)
    : opt_(opt),
      changes_(map, opt.changes),
      bank_(opt.hypotheses),
      odometry_scale_(opt.odometry_scale),
      heading_offset_(opt.heading_offset) {
  opt_.validate();
  map_ = std::make_shared<const GlobalMap>(map);
  scorer_ = std::make_shared<const FastScorer>(*map_, opt_.score);
  registrar_ = std::make_shared<const Registrar>(map_, scorer_, opt_.registration);
  global_ = std::make_shared<const GlobalSearcher>(map_, registrar_, opt_.global);
  opt_.model.min_heading_std = std::max(opt_.min_heading_std, 1e-6);
  opt_.model.map_axis_offset = opt_.map_axis_offset;
  model_ = std::make_shared<ObservationModel>(map_, opt_.model);
}

namespace {
void checkPose(const Pose2& p, const Eigen::Matrix3d& cov, const char* what) {
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.theta))
    throw std::invalid_argument(std::string(what) + ": the pose is not finite");
  if (!cov.allFinite() || (cov - cov.transpose()).norm() > 1e-9 * (1.0 + cov.norm()) ||
      Eigen::LLT<Eigen::Matrix3d>(cov).info() != Eigen::Success)
    throw std::invalid_argument(std::string(what) +
                                ": the covariance is not finite, symmetric and positive definite");
}
}  // namespace

Pose2 Localizer::toBase(const Pose2& tracked) const {
  return Pose2(tracked.x, tracked.y, wrapAngle(tracked.theta - heading_offset_.offset()));
}

Pose2 Localizer::fromBase(const Pose2& base) const {
  return Pose2(base.x, base.y, wrapAngle(base.theta + heading_offset_.offset()));
}

void Localizer::setInitialPose(const Pose2& p, const Eigen::Matrix3d& cov) {
  checkPose(p, cov, "Localizer::setInitialPose");
  initial_pose_ = p;
  initial_cov_ = cov;
  initial_pending_ = true;
  initial_has_odom_ = false;
  odometry_scale_.breakStretch();
  heading_offset_.breakStretch();
  bank_.clear();
  committed_ = 0;
  outliers_in_row_ = 0;
  state_ = LocalizerState::Tracking;
}

void Localizer::setInitialPose(const Pose2& p, const Eigen::Matrix3d& cov, const Pose2& odom) {
  checkPose(odom, Eigen::Matrix3d::Identity(), "Localizer::setInitialPose (odometry)");
  setInitialPose(p, cov);
  initial_has_odom_ = true;
  initial_odom_ = odom;
}

void Localizer::enterSearch(LocalizerState s) {
  state_ = s;
  odometry_scale_.breakStretch();
  heading_offset_.breakStretch();
  sweep_valid_ = false;
  merging_ = false;
  searched_points_ = 0;
  since_check_ = 0;
  outliers_in_row_ = 0;
  lookalike_checked_.clear();
  if (s == LocalizerState::GlobalSearch) {
    bank_.clear();
    committed_ = 0;
  }
}

void Localizer::requestGlobalLocalization() {
  initial_pending_ = false;
  initial_wide_ = false;
  enterSearch(LocalizerState::GlobalSearch);
}

bool Localizer::headingUsable(const HeadingObs& h, double predicted, double* resolved,
                              double predicted_var) const {
  if (!h.valid || !std::isfinite(h.heading)) return false;
  const double r = resolveManhattanAmbiguity(h.heading + opt_.map_axis_offset, predicted);
  const double nu = angleDiff(r, predicted);
  if (std::abs(nu) > opt_.max_heading_jump) return false;
  if (predicted_var >= 0.0) {
    const double hvar = std::max(h.variance, opt_.min_heading_std * opt_.min_heading_std);
    if (nu * nu / (predicted_var + hvar) > opt_.tracker.heading_gate) return false;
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
                                             const HeadingObs& heading, bool wide) const {
  const SearchRegion region =
      heading.valid ? SearchRegion::wholeMapWithHeading(*map_, opt_.global.margin,
                                                        heading.heading + opt_.map_axis_offset,
                                                        opt_.global.heading_window)
                    : SearchRegion::wholeMap(*map_, opt_.global.margin);
  return global_->search(points, region, wide);
}

Localizer::Step Localizer::refine(PlaceHypothesis& h, const MatureMap& m, bool gate_heading,
                                  double independence) {
  Step s = refineEdges(h, m, gate_heading, independence);
  updateWalls(h, m, independence, &s);
  settleUnresolved(h, s);
  return s;
}

void Localizer::settleUnresolved(PlaceHypothesis& h, const Step& s) const {
  // A registration that was used measured the position: whichever heading was right, the
  // place is where the edges put it.
  if (s.good) h.unresolved_offset.setZero();
  const bool heading_used = (s.good && s.reg.heading_fixed) || s.heading_only;
  if (h.unresolved_heading == 0.0 || !s.heading_seen || s.heading_refused || !heading_used) return;
  // A heading within the gate resolves the question only if it is nearer the prediction than
  // the refused alternative: a weak vanishing point (few lines, a wide variance) near the
  // alternative passes the gate too, and then the bump is still unresolved.
  const double nu = angleDiff(s.heading, s.predicted_heading);
  if (std::abs(nu) <= std::abs(angleDiff(nu, h.unresolved_nearest))) {
    h.clearUnresolved();
  } else {
    h.unresolved_heading = angleDiff(s.heading, h.track.pose().theta);
    if (std::abs(h.unresolved_heading) < std::abs(h.unresolved_nearest))
      h.unresolved_nearest = h.unresolved_heading;
  }
}

void Localizer::updateWalls(PlaceHypothesis& h, const MatureMap& m, double independence, Step* s) {
  // Issue 17: each wall face that the view's floor-wall junctions see is a measurement of the
  // pose along its normal, so the across-corridor position (and through the lever arm the
  // heading) is held where no vertical edge is in view. Matched at the pose the edges gave.
  if (!opt_.model.use_walls || m.walls.empty() || !opt_.fuse_odometry) return;
  const Eigen::Vector2d cam = m.views.empty() ? Eigen::Vector2d::Zero() : m.views.back().origin;
  const Pose2 p0 = h.track.pose();
  const std::vector<WallMatch> matches = model_->matchWalls(m.walls, cam, p0, h.track.covariance());
  for (const WallMatch& w : matches) {
    // The residual at the pose the walls before moved the state to: r(p) = r(p0) + H (p - p0).
    const Pose2 p = h.track.pose();
    const Eigen::Vector3d dp(p.x - p0.x, p.y - p0.y, angleDiff(p.theta, p0.theta));
    const double r = w.residual + (w.jacobian * dp)(0, 0);
    if (h.track.updateScalar(r, w.jacobian, w.variance, opt_.tracker, nullptr, independence))
      ++s->walls_used;
    else
      ++s->walls_gated;
  }
}

Localizer::Step Localizer::refineEdges(PlaceHypothesis& h, const MatureMap& m, bool gate_heading,
                                       double independence) {
  Step s;
  const Pose2 pred = h.track.pose();
  const double pvar = gate_heading ? h.track.covariance()(2, 2) : -1.0;
  double heading = 0.0;
  const bool seen = headingUsable(m.heading, pred.theta, &heading);
  const bool ok = seen && headingUsable(m.heading, pred.theta, &heading, pvar);
  s.heading_refused = seen && !ok;
  s.heading_seen = seen;
  s.heading = heading;
  s.predicted_heading = pred.theta;
  if (s.heading_refused) {
    // The published pose covers the newest refused heading; whether a heading used resolves
    // the question is judged against the one nearest the prediction of those refused since it
    // opened: a wild one (clutter 20 deg off) must not hide a bump's 5 deg (settleUnresolved).
    const double nu = angleDiff(heading, pred.theta);
    h.unresolved_heading = nu;
    if (h.unresolved_nearest == 0.0 || std::abs(nu) < std::abs(h.unresolved_nearest))
      h.unresolved_nearest = nu;
  }
  const double hvar = std::max(m.heading.variance, opt_.min_heading_std * opt_.min_heading_std);
  if (m.points.size() < opt_.min_points) {
    // Thesis Fig. 17: no usable edges, the heading alone corrects theta (gated by the update).
    if (!seen) return s;
    if (!opt_.fuse_odometry) {
      Eigen::Matrix3d c = h.track.covariance();
      c.row(2).setZero();
      c.col(2).setZero();
      c(2, 2) = hvar;
      const Pose2 p = h.track.pose();
      h.track.reset(Pose2(p.x, p.y, heading), c, h.track.odom());
      s.heading_only = true;
    } else {
      s.heading_only = h.track.updateHeading(heading, hvar, opt_.tracker, &s.innovation);
      s.heading_outlier = !s.heading_only;
    }
    return s;
  }
  s.registered = true;
  if (s.heading_refused && gate_heading && opt_.heading_reset_after > 0 && opt_.fuse_odometry &&
      headingReset(h, m, heading, hvar)) {
    s.heading_refused = false;
    s.heading_reset = true;
    ++diag_.heading_resets;
  } else if (!s.heading_refused) {
    h.heading_refused_in_row = 0;
  }
  if (opt_.fuse_odometry && h.unresolved_offset.squaredNorm() > 0.0) {
    // The edges are back after a stretch driven on an unresolved heading: the position the
    // other heading gives is as possible as the tracked one, so the tracker's position covers
    // it from now on, and a registration there is an observation, not an outlier. The heading
    // stays as it is: the vanishing point alone does not decide it (headingReset does).
    Eigen::Matrix3d c = h.track.covariance();
    c.topLeftCorner<2, 2>() += h.unresolved_offset * h.unresolved_offset.transpose();
    h.track.reset(h.track.pose(), c, h.track.odom());
    h.unresolved_offset.setZero();
  }
  s.reg = registerNear(m, h.track.pose(), gate_heading ? h.track.covariance()(2, 2) : -1.0);
  s.good = goodRegistration(s.reg);
  if (!s.good) return s;
  if (!opt_.fuse_odometry) {
    h.track.reset(s.reg.pose, s.reg.covariance, h.track.odom());
  } else if (!h.track.update(s.reg.pose, s.reg.covariance, opt_.tracker, &s.innovation,
                             independence)) {
    s.outlier = true;  // a jump onto another door: this cycle on odometry alone
    s.good = false;
  }
  return s;
}

bool Localizer::goodRegistration(const RegistrationResult& r) const {
  return r.score >= opt_.lost_score && r.peak_sharpness >= opt_.lost_sharpness && !r.at_window_edge;
}

bool Localizer::headingReset(PlaceHypothesis& h, const MatureMap& m, double heading, double hvar) {
  const Pose2 pred = h.track.pose();
  const double nu = angleDiff(heading, pred.theta);
  if (h.heading_refused_in_row == 0) {
    h.refused_lo = h.refused_hi = nu;
  } else {
    h.refused_lo = std::min(h.refused_lo, nu);
    h.refused_hi = std::max(h.refused_hi, nu);
  }
  ++h.heading_refused_in_row;
  if (h.refused_hi - h.refused_lo > opt_.heading_reset_spread) {
    // They disagree among themselves: start counting again from this one.
    h.heading_refused_in_row = 1;
    h.refused_lo = h.refused_hi = nu;
  }
  if (h.heading_refused_in_row < opt_.heading_reset_after) return false;
  // Corroborated by the view's vertical edges, heading free: a registration that the
  // vanishing point did not steer must land on the same heading.
  const RegistrationResult free = registrar_->register3D(m.points, pred);
  if (!goodRegistration(free)) return false;
  const double tol = 3.0 * std::sqrt(hvar + std::max(free.covariance(2, 2), 0.0));
  if (!(std::abs(angleDiff(free.pose.theta, heading)) <= tol)) {
    // The edges side with the prediction: the vanishing point is the one off (clutter at
    // another angle), and the published heading need not cover it any more.
    const double tol_pred =
        3.0 * std::sqrt(h.track.covariance()(2, 2) + std::max(free.covariance(2, 2), 0.0));
    if (std::abs(angleDiff(free.pose.theta, pred.theta)) <= tol_pred) h.clearUnresolved();
    return false;
  }
  // The prediction's heading is not believed: its variance covers the disagreement.
  Eigen::Matrix3d c = h.track.covariance();
  c(2, 2) += nu * nu;
  h.track.reset(pred, c, h.track.odom());
  h.heading_refused_in_row = 0;
  h.clearUnresolved();
  return true;
}

Localizer::Step Localizer::advance(const MatureMap& m, const Pose2& odom, bool gate_heading,
                                   bool accumulate) {
  Step committed_step;
  // Every place moved by the odometry and weighed on the view first: the weight of the view
  // depends on what the places explain of it (viewChange).
  std::vector<ViewEvaluation> evs(bank_.size());
  std::vector<char> gone(bank_.size(), 0);
  const double scale = odometry_scale_.scale();
  for (std::size_t i = 0; i < bank_.size(); ++i) {
    PlaceHypothesis& h = bank_.hypotheses()[i];
    const Eigen::Vector2d from = h.track.pose().translation();
    h.track.predict(odom, opt_.tracker, scale);
    // The unresolved alternative drives the same odometry on its own heading.
    if (h.unresolved_heading != 0.0)
      h.unresolved_offset += (Eigen::Rotation2Dd(h.unresolved_heading).toRotationMatrix() -
                              Eigen::Matrix2d::Identity()) *
                             (h.track.pose().translation() - from);
    // Odometry moves every place alike; a place that it drives through a wall is no place.
    if (h.id != committed_ && !model_->motionAllowed(from, h.track.pose().translation())) {
      h.log_weight = -std::numeric_limits<double>::infinity();
      ++diag_.impossible;
      gone[i] = 1;
      continue;
    }
    // The predictive likelihood: the view at the predicted pose with its uncertainty, before
    // the registration fits the pose to this very view.
    evs[i] = model_->evaluate(m, h.track.pose(), h.track.covariance());
  }
  const Pose2 delta = last_odom_.inverse() * odom;
  double weight = accumulate ? bank_.evidenceWeight(delta) : mergedViewWeight();
  const bool standing = std::hypot(delta.x, delta.y) < opt_.sweep_max_travel &&
                        std::abs(wrapAngle(delta.theta)) < opt_.sweep_max_turn;
  const double change = viewChange(m, odom, evs, standing);
  view_changed_ = standing && change >= opt_.view_change_check;
  if (view_changed_) ++diag_.view_changes;
  if (accumulate && standing) weight = std::max(weight, std::min(change, 1.0));
  last_weight_ = weight;
  for (std::size_t i = 0; i < bank_.size(); ++i) {
    if (gone[i]) continue;
    PlaceHypothesis& h = bank_.hypotheses()[i];
    const bool mine = h.id == committed_;
    const ViewEvaluation& ev = evs[i];
    const Step s = refine(h, m, gate_heading, weight);
    h.last = ev;
    ++h.age;
    if (!ev.possible) {
      if (!mine) {
        h.log_weight = -std::numeric_limits<double>::infinity();
        ++diag_.impossible;
        continue;
      }
      h.log_weight += bank_.kidnapLogWeight();  // as unlikely as a kidnap
    } else {
      const double ll = weight * ev.log_likelihood;
      h.log_weight = accumulate ? h.log_weight + ll : h.standstill_base + ll;
    }
    // Independent evidence: a point seen again from 3 cm further on is not a new point.
    h.matched_total =
        accumulate ? h.matched_total + weight * ev.matched : h.matched_base + ev.matched;
    if (ev.points > 0)
      h.explained =
          h.age > 1 ? 0.7 * h.explained + 0.3 * ev.explainedFraction() : ev.explainedFraction();
    if (s.registered) {
      h.last_score = s.reg.score;
      if (s.good && ev.possible) {
        ++h.good_in_row;
        h.bad_in_row = 0;
      } else {
        h.good_in_row = 0;
        if (!s.outlier) ++h.bad_in_row;
      }
    }
    if (mine) committed_step = s;
  }
  bank_.recordEvidence(weight, accumulate);
  bank_.normalize(committed_);
  const int best = bank_.best();
  for (std::size_t i = 0; i < bank_.size(); ++i) {
    PlaceHypothesis& h = bank_.hypotheses()[i];
    h.best_in_row = static_cast<int>(i) == best ? h.best_in_row + 1 : 0;
  }
  return committed_step;
}

double Localizer::viewChange(const MatureMap& m, const Pose2& odom,
                             const std::vector<ViewEvaluation>& evaluations, bool count) {
  if (!opt_.view_change_evidence) {
    recent_views_.clear();
    return 0.0;
  }
  while (!recent_views_.empty() &&
         !(std::abs(m.stamp - recent_views_.front().stamp) <= opt_.view_change_memory))
    recent_views_.pop_front();
  RecentView now;
  now.stamp = m.stamp;
  now.points.reserve(m.points.size());
  for (const FloorPoint& fp : m.points) now.points.push_back(odom * fp.p);
  std::size_t fresh = 0;
  const double r2 = opt_.view_change_radius * opt_.view_change_radius;
  const bool remembered = count && !recent_views_.empty();
  for (std::size_t i = 0; remembered && i < now.points.size(); ++i) {
    // Structure: a map edge explains the point at some held place (people and clutter that
    // no place explains do not make a view new).
    bool structure = false;
    for (const ViewEvaluation& e : evaluations)
      if (e.possible && i < e.point_edge.size() && e.point_edge[i] >= 0) {
        structure = true;
        break;
      }
    if (!structure) continue;
    bool seen = false;
    for (const RecentView& v : recent_views_) {
      for (const Eigen::Vector2d& q : v.points)
        if ((q - now.points[i]).squaredNorm() <= r2) {
          seen = true;
          break;
        }
      if (seen) break;
    }
    if (!seen) ++fresh;
  }
  const double fraction = now.points.empty()
                              ? 0.0
                              : static_cast<double>(fresh) / static_cast<double>(now.points.size());
  recent_views_.push_back(std::move(now));
  return fraction;
}

double Localizer::mergedViewWeight() const {
  // As much as the standstill is new: min_evidence_weight per cycle standing, plus the pan
  // range the views cover (a head sweep shows new parts of the building) per evidence_turn.
  const HypothesisBankOptions& o = bank_.options();
  double lo = 0.0, hi = 0.0;
  for (std::size_t i = 0; i < sweep_views_.size(); ++i) {
    const double d = angleDiff(sweep_views_[i].yaw, sweep_views_.front().yaw);
    lo = std::min(lo, d);
    hi = std::max(hi, d);
  }
  const double w =
      o.min_evidence_weight * static_cast<double>(sweep_cycles_) + (hi - lo) / o.evidence_turn;
  return std::clamp(w, o.min_evidence_weight, o.merged_view_weight);
}

namespace {
/// A place proposed by a search: its tracker starts at 5 cm and 2 deg.
Eigen::Matrix3d newPlaceCovariance() {
  Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
  c(0, 0) = c(1, 1) = 0.05 * 0.05;
  c(2, 2) = std::pow(deg2rad(2.0), 2);
  return c;
}
}  // namespace

void Localizer::seed(const MatureMap& m, const Pose2& odom, const SearchRegion* region,
                     NewPlace how) {
  if (m.points.size() < opt_.min_points) return;
  const GlobalSearchResult gr =
      region ? global_->search(m.points, *region) : globalLocalize(m.points, m.heading);
  if (region)
    ++diag_.widened_searches;
  else
    ++diag_.global_searches;
  searched_points_ = std::max(searched_points_, m.points.size());
  if (!gr.found) return;
  addPlaces(gr, m, odom, how, false, nullptr);
}

int Localizer::addPlaces(const GlobalSearchResult& gr, const MatureMap& view, const Pose2& odom,
                         NewPlace how, bool skip_held, double* nearest) {
  const int top = bank_.best();
  const double base = top >= 0 ? bank_.hypotheses()[top].log_weight : 0.0;
  const Pose2 best_pose = top >= 0 ? bank_.hypotheses()[top].track.pose() : Pose2();
  // Against the best: as likely, less what this view says against the new place beyond what
  // fault_tolerance map errors could give (its earlier views are unknown: the benefit of the
  // doubt). At a standstill the next merged view weighs every place on all of it: at par.
  const bool weigh = how == NewPlace::AgainstBest && top >= 0 && !merging_;
  // The best's side of every lead: evaluated once, not once per new place.
  const std::vector<ViewEvaluation> best_views =
      weigh ? viewsAt(best_pose, view, odom) : std::vector<ViewEvaluation>();
  const auto held = [&](const Pose2& p) {
    for (const PlaceHypothesis& k : bank_.hypotheses())
      if (opt_.global.samePlace(p, k.track.pose())) return true;
    return false;
  };
  const Eigen::Matrix3d cov0 = newPlaceCovariance();
  int added = 0;
  if (nearest) *nearest = std::numeric_limits<double>::infinity();
  for (const Hypothesis& g : gr.hypotheses) {
    if (!model_->isFree(g.pose.translation())) {
      ++diag_.impossible;
      continue;
    }
    if (skip_held && held(g.pose)) continue;
    double w = how == NewPlace::KidnapPrior ? bank_.kidnapLogWeight() : base;
    if (how == NewPlace::KidnapPrior && top >= 0) {
      // Carried since the last check: this view came after the carry and counts for the new
      // place as it counted for the others (with the view's evidence weight).
      const ViewEvaluation now = model_->evaluate(view, g.pose, cov0);
      const double ll_best = bank_.hypotheses()[top].last.log_likelihood;
      if (!now.possible) continue;
      const double lead = last_weight_ * (now.log_likelihood - ll_best);
      if (std::isfinite(lead)) w += lead;
    }
    if (weigh) {
      const double lead = leadOverViews(best_views, g.pose, view, odom);
      if (!std::isfinite(lead)) continue;
      w -= lead;
    }
    const std::size_t before = bank_.size();
    // Under the kidnap prior a held place is renewed: the carry may have come after its views.
    bank_.add(PoseTracker(g.pose, cov0, odom), w, how == NewPlace::KidnapPrior, committed_);
    if (bank_.size() == before) continue;
    ++added;
    ++diag_.places_added;
    if (nearest)
      *nearest = std::min(*nearest, std::hypot(g.pose.x - best_pose.x, g.pose.y - best_pose.y));
  }
  return added;
}

std::vector<ViewEvaluation> Localizer::viewsAt(const Pose2& pose, const MatureMap& view,
                                               const Pose2& odom) const {
  // The past views at the pose odometry puts the place at then; views older than 4 x
  // lookalike_history x evidence_distance of travel are left out (odometry drift): impossible.
  std::vector<ViewEvaluation> out;
  out.reserve(past_views_.size() + 1);
  out.push_back(model_->evaluate(view, pose));
  const double reach =
      past_travel_ - 4.0 * opt_.lookalike_history * bank_.options().evidence_distance;
  for (const PastView& v : past_views_) {
    ViewEvaluation e;
    e.possible = false;
    if (v.travel >= reach) e = model_->evaluate(v.map, pose * (odom.inverse() * v.odom));
    out.push_back(std::move(e));
  }
  return out;
}

double Localizer::leadOverViews(const std::vector<ViewEvaluation>& best, const Pose2& other,
                                const MatureMap& view, const Pose2& odom) const {
  LeadBook book;
  const ViewEvaluation now = model_->evaluate(view, other);
  if (!now.possible || !std::isfinite(now.log_likelihood))
    return std::numeric_limits<double>::infinity();
  book.add(best.front(), now);
  // A place whose path back runs inside a wall or out of the building could not have been
  // followed there (a tracked place is dropped when it does); a view the best's own path back
  // misses (drift, or too old) is skipped.
  for (std::size_t i = 0; i < past_views_.size() && i + 1 < best.size(); ++i) {
    if (!best[i + 1].possible) continue;
    const PastView& v = past_views_[i];
    const ViewEvaluation e = model_->evaluate(v.map, other * (odom.inverse() * v.odom));
    if (!e.possible) return std::numeric_limits<double>::infinity();
    book.add(best[i + 1], e);
  }
  return bank_.robustLead(book);
}

void Localizer::rememberView(const MatureMap& m, const Pose2& odom) {
  if (opt_.lookalike_history == 0) {
    past_views_.clear();
    return;
  }
  if (have_last_odom_) {
    const Pose2 d = last_odom_.inverse() * odom;
    if (std::isfinite(d.x) && std::isfinite(d.y)) past_travel_ += std::hypot(d.x, d.y);
  }
  if (m.points.size() < opt_.min_points) return;
  if (!past_views_.empty()) {
    const Pose2 d = past_views_.back().odom.inverse() * odom;
    const HypothesisBankOptions& o = bank_.options();
    if (std::hypot(d.x, d.y) < o.evidence_distance && std::abs(d.theta) < o.evidence_turn) return;
  }
  past_views_.push_back({m, odom, past_travel_});
  while (past_views_.size() > opt_.lookalike_history) past_views_.pop_front();
}

SearchRegion Localizer::initialRegion(const Pose2& odom) const {
  const double radius = std::max(opt_.lost_search_radius,
                                 3.0 * std::sqrt(std::max(initial_cov_(0, 0), initial_cov_(1, 1))));
  const Pose2 p = fromBase(initial_has_odom_ ? initial_pose_ * (initial_odom_.inverse() * odom)
                                             : initial_pose_);
  return SearchRegion::around(p, radius, opt_.lost_search_angle);
}

bool Localizer::holdLookalikes(int index, const MatureMap& view, const Pose2& odom,
                               double min_posterior, LocalizationResult& r) {
  if (!opt_.lookalike_check || index < 0 || index >= static_cast<int>(bank_.size())) return false;
  const PlaceHypothesis& h = bank_.hypotheses()[index];
  if (h.id == committed_ || view.points.size() < opt_.min_points ||
      std::find(lookalike_checked_.begin(), lookalike_checked_.end(), h.id) !=
          lookalike_checked_.end())
    return false;
  lookalike_checked_.push_back(h.id);
  // A vague initial pose bounds where the robot can be: its look-alikes are searched there.
  const GlobalSearchResult gr = initial_wide_
                                    ? global_->search(view.points, initialRegion(odom), true)
                                    : globalLocalize(view.points, view.heading, true);
  ++diag_.lookalike_searches;
  double nearest = 0.0;
  const int added = addPlaces(gr, view, odom, NewPlace::AgainstBest, true, &nearest);
  diag_.lookalikes_added += static_cast<std::uint64_t>(added);
  // Held: they compete from now on. The decision waits only if they make it doubtful.
  const double post = bank_.robustPosterior(static_cast<std::size_t>(index));
  if (added == 0 || post >= min_posterior) return false;
  std::ostringstream os;
  os << "the most likely place has " << added << " look-alike place(s) in the map (nearest "
     << nearest << " m away; its posterior " << post
     << " with them): held until the views tell them apart";
  r.message = os.str();
  r.hypotheses = static_cast<int>(bank_.size());
  return true;
}

void Localizer::publish(const PlaceHypothesis& h, const Step& s, const Pose2& odom,
                        LocalizationResult& r) {
  const Rivalry rv = bank_.rivalry(h.id, opt_.ambiguous_posterior);
  r.pose = toBase(h.track.pose());
  r.covariance = rv.rivals > 0 ? rv.covariance : h.track.covariance();
  // The published covariance adds the systematic error no filtering removes (the same edges
  // seen with the same range bias cycle after cycle); the filter keeps its own.
  r.covariance(0, 0) += opt_.covariance_floor_xy * opt_.covariance_floor_xy;
  r.covariance(1, 1) += opt_.covariance_floor_xy * opt_.covariance_floor_xy;
  r.covariance(2, 2) += opt_.covariance_floor_theta * opt_.covariance_floor_theta;
  // A vanishing-point heading the gate refused is either wrong (clutter at another angle) or
  // right with the prediction off (an odometry bump, until heading_reset_after): until a
  // heading used sides with the prediction, or the edges do, the filter cannot tell, and the
  // published pose covers both, through a blind stretch too (no edges, no vanishing point:
  // nothing resolves it): the heading, and the position the other heading drove to since.
  const Eigen::Vector3d alt(h.unresolved_offset.x(), h.unresolved_offset.y(), h.unresolved_heading);
  r.covariance += alt * alt.transpose();
  state_ = rv.rivals > 0 ? LocalizerState::Ambiguous : LocalizerState::Tracking;
  r.state = state_;
  r.ambiguous = rv.rivals > 0;
  if (r.ambiguous) ++diag_.ambiguous_cycles;
  r.posterior = rv.posterior;
  r.rival_posterior = rv.rival_posterior;
  r.rival_distance = rv.rival_distance;
  r.odometry_scale = odometry_scale_.scale();
  r.heading_offset = heading_offset_.offset();
  r.hypotheses = static_cast<int>(bank_.size());
  r.view = h.last;
  r.score = s.reg.score;
  r.peak_sharpness = s.reg.peak_sharpness;
  r.iterations = s.reg.iterations;
  r.heading_used = (s.good && s.reg.heading_fixed) || s.heading_only;
  r.heading_only = s.heading_only;
  r.outlier = s.outlier || s.heading_outlier;
  r.innovation = s.innovation;
  r.walls_used = s.walls_used;
  r.pose_valid = true;
  correction_.update(r.stamp, r.pose, odom);
  r.map_to_odom = correction_.mapToOdom();
  if (r.ambiguous) {
    std::ostringstream os;
    os << "; ambiguous: " << rv.rivals << " rival place(s), the nearest probable one "
       << rv.rival_distance << " m away (posterior " << rv.rival_posterior << " against "
       << rv.posterior << ")";
    r.message += os.str();
  }
}

int Localizer::committable(const MatureMap& current, const MatureMap& view, LocalizationResult& r) {
  const int b = bank_.best();
  if (b < 0) return -1;
  const PlaceHypothesis& h = bank_.hypotheses()[b];
  // Robust: the lead must not rest on what a few map errors would give (fault_tolerance).
  const double post = bank_.robustPosterior(b);
  const unsigned confirm = h.id == committed_ ? 1u : opt_.global_confirm_cycles;
  std::ostringstream os;
  if (post < opt_.commit_posterior)
    os << bank_.size() << " places, the most likely at posterior " << post << " (commit_posterior "
       << opt_.commit_posterior << "): gathering evidence";
  else if (h.best_in_row < confirm)
    os << "most likely place confirming (" << h.best_in_row << " of " << confirm << " cycles)";
  else if (view.points.size() < opt_.min_points)
    os << "most likely place waits for a view of at least min_points (" << opt_.min_points
       << ") edges to be checked on";
  else if (h.matched_total < opt_.global_commit_points)
    os << "most likely place explains only " << h.matched_total
       << " points so far (global_commit_points " << opt_.global_commit_points << ")";
  else if (const ViewEvaluation now = model_->evaluate(current, h.track.pose());
           now.explainedFraction() < opt_.min_explained_fraction) {
    // On this cycle's mature map (a merged standstill view keeps every stray point).
    os << "most likely place explains only " << now.matched << " of " << now.points
       << " points (min_explained_fraction " << opt_.min_explained_fraction << ")";
    ++diag_.commits_refused;
  } else {
    return b;
  }
  r.message = os.str();
  return -1;
}

void Localizer::onTracking(const MatureMap& m, const Pose2& odom, LocalizationResult& r) {
  const Step s = advance(m, odom, true, true);
  int c = bank_.find(committed_);
  if (c < 0) {  // cannot happen (never pruned); search rather than publish anything
    enterSearch(LocalizerState::GlobalSearch);
    r.state = state_;
    r.message = "tracked hypothesis vanished: global search";
    return;
  }
  if (s.heading_refused && s.registered) ++diag_.headings_refused;
  if (s.outlier) {
    ++diag_.outliers;
    ++outliers_in_row_;
  } else if (s.good) {
    outliers_in_row_ = 0;
    ++diag_.tracked;
  } else if (s.registered) {
    ++diag_.bad_cycles;
  } else if (s.heading_only || s.heading_outlier) {
    ++diag_.heading_only;
    if (s.heading_outlier) ++diag_.outliers;
  } else {
    ++diag_.dead_reckoning;
  }
  // Kidnap check: other places found by a global search compete from now on. Periodically, and
  // at once when the tracked place fails to register or explains less than
  // min_explained_fraction of the view.
  const PlaceHypothesis& cur = bank_.hypotheses()[c];
  const bool poor = (s.registered && !s.good) ||
                    cur.last.explainedFraction() < opt_.min_explained_fraction || view_changed_;
  if (opt_.kidnap_check && m.points.size() >= opt_.min_points &&
      (++since_check_ >= opt_.global_check_period || poor)) {
    since_check_ = 0;
    ++diag_.kidnap_checks;
    r.global_search_run = true;
    seed(m, odom, nullptr, NewPlace::KidnapPrior);
    bank_.normalize(committed_);
    c = bank_.find(committed_);
  }
  // Another place clearly more likely over the views so far: it replaces the tracked one.
  const int b = bank_.best();
  if (b != c && b >= 0) {
    const PlaceHypothesis& w = bank_.hypotheses()[b];
    // A place that still explains the views is not left on likelihood alone (a surveyed map's
    // errors are the same at every view of a stretch): the state stays ambiguous, with a
    // covariance that covers the rival, until the tracked place fails to explain them.
    const bool failing = bank_.hypotheses()[c].explained < opt_.min_explained_fraction;
    if (bank_.robustPosterior(b) >= opt_.switch_posterior && w.good_in_row >= 1 && failing &&
        w.explained >= opt_.min_explained_fraction) {
      const Pose2 old = bank_.hypotheses()[c].track.pose();
      committed_ = w.id;
      std::ostringstream os;
      os << "kidnap detected: a place "
         << std::hypot(w.track.pose().x - old.x, w.track.pose().y - old.y)
         << " m away became more likely (posterior " << bank_.robustPosterior(b) << " after "
         << w.age << " views); switched to it";
      r.message = os.str();
      r.kidnap_detected = r.recovered = true;
      odometry_scale_.breakStretch();
      heading_offset_.breakStretch();
      ++diag_.kidnaps;
      ++diag_.lost_events;
      ++diag_.recoveries;
      outliers_in_row_ = 0;
      Step sw;
      sw.good = true;
      sw.reg.score = w.last_score;
      publish(w, sw, odom, r);
      return;
    }
  }
  PlaceHypothesis& h = bank_.hypotheses()[c];
  if (h.bad_in_row >= opt_.lost_after || outliers_in_row_ >= opt_.max_outliers_in_row) {
    std::ostringstream os;
    os << "lost: "
       << (outliers_in_row_ >= opt_.max_outliers_in_row ? outliers_in_row_ : h.bad_in_row)
       << (outliers_in_row_ >= opt_.max_outliers_in_row
               ? " registrations in a row disagree with odometry"
               : " bad registrations in a row")
       << "; searching around the last pose" << (opt_.global_when_lost ? " and globally" : "");
    // The prediction is no longer believed: the lost place's tracker restarts from a vague
    // prior, so that a registration near it may correct it; searches add the places around.
    Eigen::Matrix3d vague = Eigen::Matrix3d::Zero();
    vague(0, 0) = vague(1, 1) = std::pow(opt_.lost_search_radius / 3.0, 2);
    vague(2, 2) = std::pow(opt_.lost_search_angle / 3.0, 2);
    h.track.reset(h.track.pose(), vague, h.track.odom());
    h.good_in_row = 0;
    enterSearch(LocalizerState::Lost);
    ++diag_.lost_events;
    r.state = state_;
    r.message = os.str();
    r.hypotheses = static_cast<int>(bank_.size());
    return;
  }
  r.message = s.good      ? "tracking"
              : s.outlier ? "registration disagrees with odometry (gated out): odometry only"
              : s.registered
                  ? "registration rejected (score, flat peak or window edge): odometry only"
              : s.heading_only ? "no usable vertical edges: heading-only correction"
              : s.heading_outlier
                  ? "no usable vertical edges; heading disagrees with odometry: odometry only"
                  : "no usable vertical edges: odometry only";
  publish(h, s, odom, r);
  // The odometry scale and the heading offset learn from the registrations the tracker used, on
  // an unrivalled place: the registered position, and the heading as tracked (before the offset).
  if (state_ == LocalizerState::Tracking && s.good) {
    odometry_scale_.addFix(s.reg.pose, odom);
    heading_offset_.addFix(Pose2(s.reg.pose.x, s.reg.pose.y, h.track.pose().theta), odom);
  }
  if (state_ == LocalizerState::Tracking && s.good && opt_.detect_changes &&
      s.reg.score >= opt_.change_min_score)
    changes_.update(m.points, s.reg.pose);
}

void Localizer::onSearching(const MatureMap& mature, const Pose2& odom, LocalizationResult& r) {
  // At a standstill the mature maps of a head sweep are merged into one wide view (the fuser
  // keeps only the last few local maps) and weighed afresh each cycle: it holds all the evidence
  // of the standstill, so summing would count the same edges again. It replaces what the
  // standstill's earlier views gave, on top of what the drive before it gave
  // (HypothesisBank::beginStandstill). Moving on starts afresh.
  const Pose2 since = sweep_odom_.inverse() * odom;
  const bool standing = sweep_valid_ && std::hypot(since.x, since.y) < opt_.sweep_max_travel &&
                        std::abs(since.theta) < opt_.sweep_max_turn;
  if (standing && opt_.sweep_merge) {
    ++sweep_cycles_;
    sweep_points_ = fusePointSets({sweep_points_, mature.points}, MapFuserOptions());
    sweep_views_.insert(sweep_views_.end(), mature.views.begin(), mature.views.end());
    if (sweep_views_.size() > 48) sweep_views_.erase(sweep_views_.begin(), sweep_views_.end() - 48);
  } else {
    sweep_cycles_ = 1;
    sweep_points_ = mature.points;
    sweep_views_ = mature.views;
  }
  if (!standing) {
    sweep_odom_ = odom;
    sweep_valid_ = true;
  }
  MatureMap m = mature;
  m.points = sweep_points_;
  m.views = sweep_views_;
  const bool merged = standing && opt_.sweep_merge;
  if (merged && !merging_) bank_.beginStandstill();
  merging_ = merged;

  // New places: a fresh search when the bank is empty, the view widened, at a standstill, and
  // every global_check_period cycles (then under the kidnap prior).
  const bool grown =
      static_cast<double>(m.points.size()) >=
      opt_.research_growth * static_cast<double>(std::max<std::size_t>(1, searched_points_));
  const bool fresh = bank_.empty() || merged || grown;
  if (m.points.size() >= opt_.min_points && (fresh || ++since_check_ >= opt_.global_check_period)) {
    since_check_ = 0;
    r.global_search_run = true;
    // A place a later search finds while no pose is committed is no kidnap: one the earlier
    // searches missed (a narrow view, a few edges missing from the plan).
    const NewPlace w = fresh ? NewPlace::AtPar : NewPlace::AgainstBest;
    const int c = bank_.find(committed_);
    if (state_ == LocalizerState::Lost && c >= 0) {
      const PlaceHypothesis& h = bank_.hypotheses()[c];
      double heading = 0.0;
      const SearchRegion region =
          headingUsable(m.heading, h.track.pose().theta, &heading)
              ? SearchRegion::around(Pose2(h.track.pose().x, h.track.pose().y, heading),
                                     opt_.lost_search_radius, opt_.global.heading_window)
              : SearchRegion::around(h.track.pose(), opt_.lost_search_radius,
                                     opt_.lost_search_angle);
      seed(m, odom, &region, w);
    }
    if (initial_wide_) {
      const SearchRegion region = initialRegion(odom);
      seed(m, odom, &region, w);
    } else if (state_ == LocalizerState::GlobalSearch || opt_.global_when_lost) {
      seed(m, odom, nullptr, w);
    }
  }
  // Standing, the merged view holds all the standstill's evidence: it replaces what the
  // standstill gave so far.
  advance(m, odom, false, !merged);
  r.hypotheses = static_cast<int>(bank_.size());
  int b = committable(mature, m, r);
  if (b >= 0 && holdLookalikes(b, m, odom, opt_.commit_posterior, r)) b = -1;

  if (b < 0) {
    r.state = state_;
    r.ambiguous = bank_.size() > 1;
    if (r.ambiguous) ++diag_.ambiguous_cycles;
    const int best = bank_.best();
    if (best >= 0) {
      r.pose = toBase(bank_.hypotheses()[best].track.pose());
      r.posterior = bank_.posterior(best);
    }
    if (r.message.empty())
      r.message = m.points.size() < opt_.min_points ? "search needs at least min_points edges"
                                                    : "global search found no place";
    return;
  }
  const bool was_lost = state_ == LocalizerState::Lost;
  const PlaceHypothesis& h = bank_.hypotheses()[b];
  const bool same = h.id == committed_;
  committed_ = h.id;
  initial_wide_ = false;
  r.recovered = true;
  ++diag_.recoveries;
  Step st;
  st.good = true;
  st.reg.score = h.last_score;
  r.message = same       ? "the tracked place explains the views again"
              : was_lost ? "lost: search recovered the pose"
                         : "global search committed to the most likely place";
  sweep_valid_ = false;
  merging_ = false;
  since_check_ = 0;
  outliers_in_row_ = 0;
  publish(h, st, odom, r);
}

LocalizationResult Localizer::update(const MatureMap& m, const Pose2& odom) {
  LocalizationResult r;
  r.stamp = m.stamp;
  ++diag_.cycles;
  // Nothing non-finite gets in: such a cycle is refused whole and the state is kept.
  if (!std::isfinite(odom.x) || !std::isfinite(odom.y) || !std::isfinite(odom.theta) ||
      !std::isfinite(m.stamp)) {
    ++diag_.refused_inputs;
    r.state = state_;
    r.message = "odometry or stamp not finite: cycle refused (check the odometry driver's tf)";
    return r;
  }
  MatureMap clean;
  const MatureMap* in = &m;
  const auto finitePoint = [](const FloorPoint& p) { return p.p.allFinite() && p.cov.allFinite(); };
  if (!std::all_of(m.points.begin(), m.points.end(), finitePoint) ||
      !std::isfinite(m.heading.heading) || !std::isfinite(m.heading.variance)) {
    ++diag_.refused_inputs;
    clean = m;
    clean.points.clear();
    for (const auto& p : m.points)
      if (finitePoint(p)) clean.points.push_back(p);
    if (!std::isfinite(clean.heading.heading) || !std::isfinite(clean.heading.variance))
      clean.heading.valid = false;
    in = &clean;
  }
  return step(*in, odom, r);
}

LocalizationResult Localizer::step(const MatureMap& m, const Pose2& odom, LocalizationResult& r) {
  if (state_ == LocalizerState::WaitingForInitialPose && !initial_pending_) {
    if (!opt_.global_on_start) {
      r.state = state_;
      r.message = "waiting for an initial pose";
      return r;
    }
    enterSearch(LocalizerState::GlobalSearch);
  }
  if (initial_pending_) {
    initial_pending_ = false;
    bank_.clear();
    committed_ = 0;
    const Pose2 p = fromBase(initial_has_odom_ ? initial_pose_ * (initial_odom_.inverse() * odom)
                                               : initial_pose_);
    initial_wide_ =
        std::sqrt(std::max(initial_cov_(0, 0), initial_cov_(1, 1))) > opt_.initial_pose_search_std;
    if (initial_wide_) {
      enterSearch(LocalizerState::Lost);  // a vague pose: search the region it gives
    } else {
      committed_ = bank_.add(PoseTracker(p, initial_cov_, odom), 0.0);
      state_ = LocalizerState::Tracking;
      since_check_ = 0;
      outliers_in_row_ = 0;
    }
  }
  if (!have_last_odom_) last_odom_ = odom;
  if (state_ == LocalizerState::Tracking || state_ == LocalizerState::Ambiguous)
    onTracking(m, odom, r);
  else
    onSearching(m, odom, r);
  rememberView(m, odom);
  last_odom_ = odom;
  have_last_odom_ = true;
  r.state = state_;
  if (r.pose_valid &&
      (!std::isfinite(r.pose.x) || !std::isfinite(r.pose.y) || !std::isfinite(r.pose.theta) ||
       !r.covariance.allFinite() || !std::isfinite(r.map_to_odom.x) ||
       !std::isfinite(r.map_to_odom.y) || !std::isfinite(r.map_to_odom.theta))) {
    r.pose_valid = false;  // defence in depth: nothing non-finite is published
    ++diag_.refused_inputs;
    r.message += "; result not finite: not published";
  }
  return r;
}

// Live tuning: see the header for what is live and what is refused, and why.
void Localizer::setOptions(const LocalizerOptions& opt) {
  LocalizerOptions n = opt;
  n.validate();
  n.model.min_heading_std = std::max(n.min_heading_std, 1e-6);  // as the constructor
  n.model.map_axis_offset = n.map_axis_offset;
  struct Field {
    const char* key;
    double now, next;  // bools, ints and unsigneds compare exactly as doubles too
  };
  const auto fixed = [](const char* why, std::initializer_list<Field> fields) {
    for (const Field& f : fields)
      if (!(f.now == f.next))
        throw std::invalid_argument(std::string("LocalizerOptions.") + f.key +
                                    " is not live-tunable (" + why +
                                    "): restart the localization with the new value");
  };
#define EDGELOC_F(part, field) \
  Field{#part "." #field, double(opt_.part.field), double(n.part.field)}
  fixed(
      "the score grids are built from it",
      {EDGELOC_F(score, resolution), EDGELOC_F(score, sigma_global), EDGELOC_F(score, sigma_local),
       EDGELOC_F(score, max_score), EDGELOC_F(score, cutoff_sigmas), EDGELOC_F(score, margin),
       EDGELOC_F(score, fast_resolution), EDGELOC_F(score, max_building_size)});
  fixed("the registrar is shared with the global search and its grid pyramid",
        {EDGELOC_F(registration, window_xy), EDGELOC_F(registration, step_initial),
         EDGELOC_F(registration, step_final), EDGELOC_F(registration, window_theta),
         EDGELOC_F(registration, step_theta_initial), EDGELOC_F(registration, step_theta_final),
         EDGELOC_F(registration, coarse_lattice), EDGELOC_F(registration, max_iterations),
         EDGELOC_F(registration, cov_step_xy), EDGELOC_F(registration, cov_step_theta),
         EDGELOC_F(registration, restarts), EDGELOC_F(registration, cov_log_floor),
         EDGELOC_F(registration, cov_floor_theta), EDGELOC_F(registration, cov_max_std_xy),
         EDGELOC_F(registration, cov_max_std_theta), EDGELOC_F(registration, peak_ring_sigmas)});
  fixed(
      "the global search's grid pyramid is built from it",
      {EDGELOC_F(global, resolution), EDGELOC_F(global, sigma), EDGELOC_F(global, depth),
       EDGELOC_F(global, angular_step), EDGELOC_F(global, heading_window),
       EDGELOC_F(global, margin), EDGELOC_F(global, min_score), EDGELOC_F(global, candidate_ratio),
       EDGELOC_F(global, ambiguity_ratio), EDGELOC_F(global, distinct_distance),
       EDGELOC_F(global, distinct_angle), EDGELOC_F(global, max_hypotheses),
       EDGELOC_F(global, max_occluded_fraction), EDGELOC_F(global, lookalike_candidate_ratio),
       EDGELOC_F(global, lookalike_max_hypotheses)});
  fixed("the map-change detector keeps its own",
        {EDGELOC_F(changes, unexplained_gate), EDGELOC_F(changes, association_gate),
         EDGELOC_F(changes, min_observations), EDGELOC_F(changes, promote_after),
         EDGELOC_F(changes, forget_after)});
  fixed("the estimate is learnt under it",
        {EDGELOC_F(odometry_scale, enabled), EDGELOC_F(odometry_scale, min_stretch),
         EDGELOC_F(odometry_scale, max_turn), EDGELOC_F(odometry_scale, prior_length),
         EDGELOC_F(odometry_scale, max_correction), EDGELOC_F(heading_offset, enabled),
         EDGELOC_F(heading_offset, min_stretch), EDGELOC_F(heading_offset, max_turn),
         EDGELOC_F(heading_offset, max_turn_step), EDGELOC_F(heading_offset, prior_length),
         EDGELOC_F(heading_offset, max_offset)});
  fixed("the free-space grid is built from it",
        {EDGELOC_F(model, robot_radius), EDGELOC_F(model, door_close_radius),
         EDGELOC_F(model, free_space_resolution)});
#undef EDGELOC_F
  // Validated above: neither setter throws, so nothing is half-applied.
  model_->setOptions(n.model);
  bank_.setOptions(n.hypotheses);
  opt_ = n;
}

}  // namespace edgeloc
