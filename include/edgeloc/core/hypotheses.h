// HypothesisBank: the places the robot may be, compared over time (a multi-hypothesis tracker,
// a bank of EKFs). Each hypothesis is a PoseTracker moved by the same odometry, refined by its
// own registration, and weighted by the accumulated log-likelihood of the views under the
// observation model. New places (from global searches) enter with a prior that kidnaps are rare,
// so a switch needs evidence over several views that a single view cannot give. Weights are
// kept normalised (the best at 0 nats); hypotheses far less likely than the best are dropped,
// hypotheses at the same place merged. The posterior of a hypothesis is its share of the
// weights. ROS-free.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <map>
#include <unordered_map>
#include <utility>
#include <vector>

#include "edgeloc/core/geometry.h"
#include "edgeloc/core/observation_model.h"
#include "edgeloc/core/pose_tracker.h"

namespace edgeloc {

/// a's lead over b over views both were weighed on, with the items a map error could explain
/// booked per map edge (HypothesisBank::robustLead): a's gain on points matched to an edge
/// beyond b's, b's missed penalty on an edge.
struct LeadBook {
  double lead = 0.0;  ///< sum of weight * (a.log_likelihood - b.log_likelihood) [nats]
  std::unordered_map<int, double> a_excess, b_missed;
  int views = 0;
  /// Books one view (skipped, false, when either is impossible there).
  bool add(const ViewEvaluation& a, const ViewEvaluation& b, double weight = 1.0);
};

struct HypothesisBankOptions {
  unsigned max_hypotheses = 8;  ///< the least likely beyond this are dropped, >= 1
  /// A hypothesis less likely than the best by more than this is dropped [nats], > 0 (16 nats:
  /// 1e-7 of the best); above -log(kidnap_prior), so that a new place lives to be weighed.
  double prune_log_ratio = 16.0;
  /// Prior probability that the robot was carried to another place since the last global
  /// check (about a second): the initial weight of a new place relative to the best held one,
  /// (0, 1). A carry that leaves the tracked place unexplained is found faster, by the lost
  /// state, where new places enter at the best one's weight.
  double kidnap_prior = 1e-5;
  /// How much independent evidence a view adds. Consecutive mature maps share their local maps,
  /// and a place that looks like another from here looks like it from 3 cm further on too: the
  /// structure of the view, which tells places apart, is new only as far as the robot has moved
  /// or turned. A view's log-likelihood is weighted by
  ///   clamp(travel / evidence_distance + |turn| / evidence_turn, min_evidence_weight, 1)
  /// with the odometry since the previous view.
  double evidence_distance = 0.5;        ///< [m] of travel per independent view, > 0
  double evidence_turn = deg2rad(30.0);  ///< [rad] of turn per independent view, > 0
  double min_evidence_weight = 0.05;     ///< standing still (new images, same view) (0, 1]
  /// The most a merged standstill view (a head sweep) may weigh; it holds all the evidence of
  /// the standstill and replaces what the standstill's earlier views gave instead of adding
  /// to it (beginStandstill). It weighs
  /// min_evidence_weight per cycle standing plus its pan range / evidence_turn, up to this
  /// (0, 1].
  double merged_view_weight = 1.0;
  /// Closer hypotheses are one place [m], > 0: within the registration's window (0.3 m), where
  /// their registrations converge anyway.
  double merge_distance = 0.25;
  double merge_angle = deg2rad(10.0);  ///< and turned by less than this [rad], > 0
  /// Integrity against the map's own errors: the number of map errors a decision must survive,
  /// >= 0. A surveyed plan misses real edges and has spurious ones, and the same error is seen
  /// at every view of a stretch: a place whose lead over a rival rests on one map edge (its
  /// points matched there and unexplained at the rival, or an expected edge the rival keeps
  /// missing) is as likely a map error as the right place. Commits, switches and pruning use
  /// the posterior with each lead reduced by the evidence of the fault_tolerance map edges that
  /// carry most of it (robustPosterior); the published state's rivalry keeps plain posteriors.
  /// 0: plain posteriors everywhere.
  unsigned fault_tolerance = 1;
  /// Throws std::invalid_argument naming the offending field.
  void validate() const;
};

struct PlaceHypothesis {
  PoseTracker track;
  double log_weight = 0.0;  ///< accumulated, normalised so that the best is 0 [nats]
  std::uint32_t id = 0;     ///< stable while the hypothesis lives
  unsigned age = 0;         ///< cycles weighed
  unsigned bad_in_row = 0;  ///< cycles in a row without a good registration
  unsigned good_in_row = 0;
  unsigned best_in_row = 0;    ///< cycles in a row as the most likely place
  double matched_total = 0.0;  ///< points explained over its cycles (evidence-weighted)
  /// Running mean (weight 0.3 on the newest) of the fraction of each view's points explained.
  double explained = 1.0;
  double last_score = 0.0;  ///< the last registration's normalised score
  /// Vanishing-point headings refused by the tracker's gate in a row, and the range of their
  /// innovations (heading - predicted) [rad] (LocalizerOptions::heading_reset_after).
  unsigned heading_refused_in_row = 0;
  double refused_lo = 0.0, refused_hi = 0.0;
  /// The alternative a refused vanishing-point heading stands for (an odometry bump the
  /// prediction missed): the newest refused heading relative to the tracked one [rad], until a
  /// heading used sides with the prediction or the heading-free registration does, and the
  /// position that heading would have driven the place to since, relative to the tracked
  /// position [m], until a registration measures the position. Both go into the published
  /// covariance as one rank-one spread (Localizer::publish). unresolved_nearest: of the
  /// headings refused since the question opened, the one nearest the prediction [rad], which a
  /// heading used must be nearer the prediction than to resolve it.
  double unresolved_heading = 0.0;
  double unresolved_nearest = 0.0;
  Eigen::Vector2d unresolved_offset = Eigen::Vector2d::Zero();
  void clearUnresolved() {
    unresolved_heading = unresolved_nearest = 0.0;
    unresolved_offset.setZero();
  }
  ViewEvaluation last;  ///< the last view's evaluation
  /// Per map edge (index): the evidence-weighted penalty of its expected, unmatched sightings,
  /// -sum w log(1 - p_d) [nats] >= 0: what the place would regain were that edge spurious.
  std::unordered_map<int, double> missed;
  /// At a standstill the merged view replaces only its own evidence: the weight, points
  /// explained and missed penalties the hypothesis had when the standstill began (or when it
  /// was added during it), to which each merged view is added (HypothesisBank::beginStandstill).
  double standstill_base = 0.0;
  double matched_base = 0.0;
  std::unordered_map<int, double> missed_base;
};

/// Where a hypothesis stands against the others.
struct Rivalry {
  double posterior = 1.0;        ///< of the hypothesis asked about
  double rival_posterior = 0.0;  ///< the most probable other hypothesis
  double rival_distance = 0.0;   ///< its distance [m]
  double rival_angle = 0.0;      ///< its heading difference [rad]
  int rivals = 0;                ///< others with posterior >= the threshold asked for
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  ///< see HypothesisBank::rivalry
};

class HypothesisBank {
 public:
  explicit HypothesisBank(const HypothesisBankOptions& opt = HypothesisBankOptions());

  void clear() {
    h_.clear();
    exclusive_.clear();
  }
  bool empty() const { return h_.empty(); }
  std::size_t size() const { return h_.size(); }
  std::vector<PlaceHypothesis>& hypotheses() { return h_; }
  const std::vector<PlaceHypothesis>& hypotheses() const { return h_; }

  /// Adds a place with log weight `log_weight` (relative to the best held, which is at 0). A
  /// place within the merge distance of a held one is not added; the id of the held one is
  /// returned then. With `renew`, a held place less likely than log_weight starts afresh at it:
  /// the weight, the books with every other place, its points and views counted are reset,
  /// its tracker and id kept (a place proposed under the kidnap prior: a carry since the last
  /// check could have brought the robot to it, whatever its views before the carry said).
  /// The place `keep` (an id: the committed one) is never renewed.
  std::uint32_t add(const PoseTracker& t, double log_weight, bool renew = false,
                    std::uint32_t keep = 0);
  /// A new place's weight under the kidnap prior: log(kidnap_prior).
  double kidnapLogWeight() const;
  /// The weight of a view after the odometry increment `delta` (see evidence_distance).
  double evidenceWeight(const Pose2& delta) const;

  /// Index of the hypothesis with this id, -1 when gone.
  int find(std::uint32_t id) const;
  /// Index of the most likely hypothesis (-1 when empty).
  int best() const;
  /// Normalises (the best at 0), merges hypotheses at the same place (weights summed, the
  /// better-weighted track kept), drops those below -prune_log_ratio and, beyond
  /// max_hypotheses, the least likely; the hypothesis `keep` (an id) is never dropped.
  void normalize(std::uint32_t keep);
  /// Posterior of hypothesis i (its share of exp(log_weight)).
  double posterior(std::size_t i) const;
  /// The hypothesis `id` against the others (plain posteriors). `covariance`: around its pose, an
  /// envelope of every hypothesis whose posterior is at least `min_posterior`: their
  /// posterior-weighted mean covariance plus d d^T for each such rival at offset d (x, y, theta),
  /// so that every rival lies within one sigma of the published pose, whatever its weight.
  Rivalry rivalry(std::uint32_t id, double min_posterior) const;
  /// A standstill begins: what every hypothesis holds now (weight, points explained, the
  /// books of recordEvidence) becomes the base that each merged standstill view is added to,
  /// so that the view replaces what earlier views of the same standstill gave, not what the
  /// drive before it gave.
  void beginStandstill();
  /// Books the view each hypothesis has just been weighed on (its `last`; one view for all,
  /// weighed with `weight`): per map edge, the missed penalties, and for every ordered pair
  /// (a, b) the gain of a's points matched to that edge beyond what b explains of the same
  /// points. `accumulate` false: the view replaces what was booked since beginStandstill (a
  /// merged standstill view).
  void recordEvidence(double weight, bool accumulate);
  /// How much of a's lead over b (log-weight difference) fault_tolerance map errors could
  /// explain [nats], >= 0: the sum of the largest booked items, each one map edge: a's gain on
  /// it beyond b (an edge missing from b's part of the plan) or b's missed penalty on it (a
  /// spurious edge in b's part).
  double faultMargin(std::uint32_t a, std::uint32_t b) const;
  /// Of a's lead over b, what the position of the same map edges gave beyond what their
  /// survey errors allow [nats], >= 0. Where both places explain a point, a's excess gain
  /// comes from how close each plan puts an edge; that plan error is one error however often
  /// the edge is seen, so per (pair, map edge) the booked excess counts for at most
  /// 1 + point_var / position_var sightings (ViewEvaluation), not for every view. Twins whose
  /// plans differ only by centimetres of survey noise then stay alike. 0 with fault_tolerance 0.
  double positionExcess(std::uint32_t a, std::uint32_t b) const;
  /// a's lead over b on one view both were weighed on (a.log_likelihood - b.log_likelihood),
  /// reduced as faultMargin reduces a booked lead: by the fault_tolerance largest items of
  /// that view (a's gain on a point beyond b's, b's missed penalty on a map edge), down to 0
  /// [nats], >= 0. The weight a place found late (a look-alike) starts with below the place
  /// it resembles: what a few map errors could give is not held against it.
  double robustViewLead(const ViewEvaluation& a, const ViewEvaluation& b) const;
  /// The same over several views (LeadBook): items summed per map edge across the views.
  double robustLead(const LeadBook& book) const;
  /// Posterior of hypothesis i with every lead corrected by positionExcess and then reduced by
  /// faultMargin; equal to posterior(i) with fault_tolerance 0.
  double robustPosterior(std::size_t i) const;
  const HypothesisBankOptions& options() const { return opt_; }
  /// Live tuning (Localizer::setOptions): validated, then in force from the next view, new
  /// place and normalize; the hypotheses and the booked evidence are kept.
  void setOptions(const HypothesisBankOptions& o) {
    o.validate();
    opt_ = o;
  }

 private:
  /// Log-odds of j against i corrected by positionExcess, with i's lead then reduced by
  /// faultMargin(i, j), down to parity.
  double robustLogOdds(std::size_t i, std::size_t j) const;
  /// Per (pair, map edge): what a's points matched to the edge gained beyond b.
  struct EdgeBook {
    double presence = 0.0;   ///< on points b does not explain [nats]
    double weight = 0.0;     ///< evidence weight of the views with a position excess
    double excess = 0.0;     ///< weighted excess on points b explains too [nats]
    double sightings = 0.0;  ///< weighted effective sightings (1 + point_var / position_var)
    /// The position excess that counts: excess * min(1, sightings / weight^2).
    double position() const;
    double item() const { return presence + position(); }
  };

  HypothesisBankOptions opt_;
  std::vector<PlaceHypothesis> h_;
  /// (a id, b id) -> map edge -> a's gain beyond b on the points matched to it [nats].
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::unordered_map<int, EdgeBook>> exclusive_;
  decltype(exclusive_) exclusive_base_;  ///< exclusive_ when the standstill began
  std::uint32_t next_id_ = 1;
};

}  // namespace edgeloc
