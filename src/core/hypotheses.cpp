#include "edgeloc/core/hypotheses.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>

namespace edgeloc {

void HypothesisBankOptions::validate() const {
  auto bad = [](const char* f, const char* what) {
    throw std::invalid_argument(std::string("HypothesisBankOptions.") + f + " " + what);
  };
  if (max_hypotheses < 1) bad("max_hypotheses", "must be >= 1");
  if (!(prune_log_ratio > 0.0) || !std::isfinite(prune_log_ratio))
    bad("prune_log_ratio", "must be > 0 [nats]");
  if (!(kidnap_prior > 0.0 && kidnap_prior < 1.0)) bad("kidnap_prior", "must be in (0, 1)");
  if (!(prune_log_ratio > -std::log(kidnap_prior)))
    bad("prune_log_ratio", "must exceed -log(kidnap_prior): a new place would be dropped at once");
  if (!(evidence_distance > 0.0) || !std::isfinite(evidence_distance))
    bad("evidence_distance", "must be > 0 [m]");
  if (!(evidence_turn > 0.0) || !std::isfinite(evidence_turn))
    bad("evidence_turn", "must be > 0 [rad]");
  if (!(min_evidence_weight > 0.0 && min_evidence_weight <= 1.0))
    bad("min_evidence_weight", "must be in (0, 1]");
  if (!(merged_view_weight > 0.0 && merged_view_weight <= 1.0))
    bad("merged_view_weight", "must be in (0, 1]");
  if (!(merge_distance > 0.0) || !std::isfinite(merge_distance))
    bad("merge_distance", "must be > 0 [m]");
  if (!(merge_angle > 0.0) || !std::isfinite(merge_angle)) bad("merge_angle", "must be > 0 [rad]");
  if (fault_tolerance > 8)
    bad("fault_tolerance", "must be in [0, 8] (map errors a decision survives)");
}

HypothesisBank::HypothesisBank(const HypothesisBankOptions& opt) : opt_(opt) { opt_.validate(); }

double HypothesisBank::kidnapLogWeight() const { return std::log(opt_.kidnap_prior); }

double HypothesisBank::evidenceWeight(const Pose2& d) const {
  const double w = std::hypot(d.x, d.y) / opt_.evidence_distance +
                   std::abs(wrapAngle(d.theta)) / opt_.evidence_turn;
  return std::isfinite(w) ? std::clamp(w, opt_.min_evidence_weight, 1.0) : opt_.min_evidence_weight;
}

namespace {
bool samePlace(const Pose2& a, const Pose2& b, const HypothesisBankOptions& o) {
  return std::hypot(a.x - b.x, a.y - b.y) <= o.merge_distance &&
         std::abs(angleDiff(a.theta, b.theta)) <= o.merge_angle;
}
double logSumExp(double a, double b) {
  const double m = std::max(a, b);
  if (!std::isfinite(m)) return m;
  return m + std::log(std::exp(a - m) + std::exp(b - m));
}
}  // namespace

std::uint32_t HypothesisBank::add(const PoseTracker& t, double log_weight, bool renew,
                                  std::uint32_t keep) {
  // During a standstill: as far above the base as the best is (the merged view that follows
  // replaces what the standstill gave; the place was not weighed on it yet).
  const int top = best();
  const auto baseFor = [&](double w) {
    return top >= 0 && std::isfinite(h_[top].standstill_base) && std::isfinite(h_[top].log_weight)
               ? w + h_[top].standstill_base - h_[top].log_weight
               : w;
  };
  for (auto& h : h_)
    if (samePlace(h.track.pose(), t.pose(), opt_)) {
      if (renew && h.id != keep && log_weight > h.log_weight) {
        // A carry since the last check may have brought the robot here as well as to a new
        // place: what the place's earlier views said against it was said before the carry.
        // It starts afresh at the new place's weight, its tracker kept.
        const std::uint32_t id = h.id;
        PlaceHypothesis fresh;
        fresh.track = h.track;
        fresh.id = id;
        fresh.log_weight = log_weight;
        fresh.standstill_base = baseFor(log_weight);
        h = std::move(fresh);
        for (auto* books : {&exclusive_, &exclusive_base_})
          for (auto it = books->begin(); it != books->end();)
            it = it->first.first == id || it->first.second == id ? books->erase(it) : ++it;
      }
      return h.id;
    }
  PlaceHypothesis h;
  h.track = t;
  h.log_weight = log_weight;
  h.standstill_base = baseFor(log_weight);
  h.id = next_id_++;
  h_.push_back(h);
  return h.id;
}

int HypothesisBank::find(std::uint32_t id) const {
  for (std::size_t i = 0; i < h_.size(); ++i)
    if (h_[i].id == id) return static_cast<int>(i);
  return -1;
}

int HypothesisBank::best() const {
  int b = -1;
  for (std::size_t i = 0; i < h_.size(); ++i)
    if (b < 0 || h_[i].log_weight > h_[b].log_weight) b = static_cast<int>(i);
  return b;
}

void HypothesisBank::normalize(std::uint32_t keep) {
  // Non-finite weights (an impossible pose) go first, unless kept.
  h_.erase(std::remove_if(h_.begin(), h_.end(),
                          [&](const PlaceHypothesis& h) {
                            return h.id != keep && !std::isfinite(h.log_weight);
                          }),
           h_.end());
  // Merge: the better-weighted track survives with the summed weight.
  std::sort(h_.begin(), h_.end(), [](const PlaceHypothesis& a, const PlaceHypothesis& b) {
    return a.log_weight > b.log_weight;
  });
  std::vector<PlaceHypothesis> kept;
  for (auto& h : h_) {
    bool merged = false;
    for (auto& k : kept)
      if (samePlace(k.track.pose(), h.track.pose(), opt_)) {
        k.log_weight = logSumExp(k.log_weight, h.log_weight);
        k.standstill_base = logSumExp(k.standstill_base, h.standstill_base);
        if (h.id == keep) {  // the kept identity survives the merge
          const double w = k.log_weight, base = k.standstill_base;
          k = h;
          k.log_weight = w;
          k.standstill_base = base;
        }
        merged = true;
        break;
      }
    if (!merged) kept.push_back(h);
  }
  h_ = std::move(kept);
  if (h_.empty()) return;
  double top = -std::numeric_limits<double>::infinity();
  for (const auto& h : h_) top = std::max(top, h.log_weight);
  if (!std::isfinite(top)) top = 0.0;
  for (auto& h : h_) {
    h.log_weight = std::isfinite(h.log_weight) ? h.log_weight - top : -1e9;
    h.standstill_base = std::isfinite(h.standstill_base) ? h.standstill_base - top : -1e9;
  }
  // A place stays while its odds against the best, with the best's lead reduced by what map
  // errors could explain (faultMargin), are above -prune_log_ratio: a twin that only a map
  // error puts behind must live on to be weighed.
  const std::uint32_t top_id = h_.front().id;  // sorted best first
  std::vector<PlaceHypothesis> out;
  for (const auto& h : h_)
    if (h.id == keep || h.log_weight >= -opt_.prune_log_ratio ||
        (std::isfinite(h.log_weight) && h.log_weight + positionExcess(top_id, h.id) -
                                                positionExcess(h.id, top_id) +
                                                faultMargin(top_id, h.id) >=
                                            -opt_.prune_log_ratio))
      out.push_back(h);
  // Beyond max_hypotheses: the least likely go (sorted best first already), never `keep`.
  while (out.size() > opt_.max_hypotheses) {
    std::size_t drop = out.size() - 1;
    if (out[drop].id == keep && drop > 0) --drop;
    out.erase(out.begin() + static_cast<std::ptrdiff_t>(drop));
  }
  h_ = std::move(out);
  // The books of pairs whose hypotheses are gone (pruned, or merged into another identity).
  for (auto* books : {&exclusive_, &exclusive_base_})
    for (auto it = books->begin(); it != books->end();)
      it = find(it->first.first) < 0 || find(it->first.second) < 0 ? books->erase(it) : ++it;
}

void HypothesisBank::beginStandstill() {
  for (auto& h : h_) {
    h.standstill_base = h.log_weight;
    h.matched_base = h.matched_total;
    h.missed_base = h.missed;
  }
  exclusive_base_ = exclusive_;
}

void HypothesisBank::recordEvidence(double weight, bool accumulate) {
  if (!std::isfinite(weight) || weight < 0.0) weight = 0.0;
  if (!accumulate) exclusive_ = exclusive_base_;
  const auto usable = [](const PlaceHypothesis& h) {
    return std::isfinite(h.log_weight) && h.last.possible &&
           h.last.point_gain.size() == h.last.point_edge.size();
  };
  for (auto& h : h_) {
    if (!accumulate) h.missed = h.missed_base;
    if (!usable(h)) continue;
    for (int e : h.last.missed_edges) h.missed[e] += -weight * h.last.miss_term;
  }
  if (opt_.fault_tolerance == 0) return;
  for (const auto& a : h_) {
    if (!usable(a)) continue;
    const std::size_t n = a.last.point_edge.size();
    for (const auto& b : h_) {
      if (&a == &b || !usable(b) || b.last.point_edge.size() != n) continue;
      std::unordered_map<int, EdgeBook>* book = nullptr;
      const bool have_var = a.last.point_var.size() == n && a.last.position_var > 0.0;
      for (std::size_t j = 0; j < n; ++j) {
        const int e = a.last.point_edge[j];
        if (e < 0) continue;
        // b explains the point as well (or better) with its own part of the map: no error of
        // the map is needed for a to explain it; b sees it behind a wall: a missing edge at b
        // would not explain it either, and the wall term is the plan's walls, not its edges.
        const double gb = b.last.point_gain[j];
        const double excess = a.last.point_gain[j] - std::max(gb, 0.0);
        if (!(excess > 0.0)) continue;
        if (!book) book = &exclusive_[{a.id, b.id}];
        EdgeBook& eb = (*book)[e];
        if (b.last.point_edge[j] >= 0 && gb > 0.0) {
          // Both explain it: the excess is how close each plan puts an edge.
          const double v = have_var ? a.last.point_var[j] / a.last.position_var : 0.0;
          eb.weight += weight;
          eb.excess += weight * excess;
          eb.sightings += weight * (1.0 + (std::isfinite(v) ? v : 0.0));
        } else {
          eb.presence += weight * excess;
        }
      }
    }
  }
}

double HypothesisBank::faultMargin(std::uint32_t a, std::uint32_t b) const {
  const unsigned k = opt_.fault_tolerance;
  if (k == 0) return 0.0;
  const int ib = find(b);
  std::vector<double> items;
  if (const auto it = exclusive_.find({a, b}); it != exclusive_.end())
    for (const auto& [edge, v] : it->second) items.push_back(v.item());
  if (ib >= 0)
    for (const auto& [edge, v] : h_[ib].missed) items.push_back(v);
  const std::size_t top = std::min<std::size_t>(k, items.size());
  std::partial_sort(items.begin(), items.begin() + static_cast<std::ptrdiff_t>(top), items.end(),
                    std::greater<double>());
  double m = 0.0;
  for (std::size_t i = 0; i < top; ++i) m += std::isfinite(items[i]) ? items[i] : 0.0;
  return m;
}

bool LeadBook::add(const ViewEvaluation& a, const ViewEvaluation& b, double weight) {
  if (!a.possible || !b.possible || !std::isfinite(a.log_likelihood) ||
      !std::isfinite(b.log_likelihood) || !std::isfinite(weight) || weight <= 0.0)
    return false;
  lead += weight * (a.log_likelihood - b.log_likelihood);
  const std::size_t n = a.point_gain.size();
  if (a.point_edge.size() == n && b.point_gain.size() == n)
    for (std::size_t j = 0; j < n; ++j)
      if (a.point_edge[j] >= 0) {
        const double excess = a.point_gain[j] - std::max(b.point_gain[j], 0.0);
        if (excess > 0.0 && std::isfinite(excess)) a_excess[a.point_edge[j]] += weight * excess;
      }
  if (b.miss_term < 0.0)
    for (int e : b.missed_edges) b_missed[e] += -weight * b.miss_term;
  ++views;
  return true;
}

double HypothesisBank::robustLead(const LeadBook& book) const {
  if (!(book.lead > 0.0)) return 0.0;
  const unsigned k = opt_.fault_tolerance;
  if (k == 0) return book.lead;
  std::vector<double> items;
  for (const auto* m : {&book.a_excess, &book.b_missed})
    for (const auto& [edge, v] : *m) items.push_back(v);
  const std::size_t top = std::min<std::size_t>(k, items.size());
  std::partial_sort(items.begin(), items.begin() + static_cast<std::ptrdiff_t>(top), items.end(),
                    std::greater<double>());
  double forgive = 0.0;
  for (std::size_t i = 0; i < top; ++i) forgive += items[i];
  return std::max(0.0, book.lead - forgive);
}

double HypothesisBank::robustViewLead(const ViewEvaluation& a, const ViewEvaluation& b) const {
  if (!b.possible || !std::isfinite(b.log_likelihood))
    return a.possible && std::isfinite(a.log_likelihood) ? std::numeric_limits<double>::infinity()
                                                         : 0.0;
  LeadBook book;
  book.add(a, b);
  return robustLead(book);
}

double HypothesisBank::EdgeBook::position() const {
  if (!(weight > 0.0)) return 0.0;
  return excess * std::min(1.0, sightings / (weight * weight));
}

double HypothesisBank::positionExcess(std::uint32_t a, std::uint32_t b) const {
  if (opt_.fault_tolerance == 0) return 0.0;
  const auto it = exclusive_.find({a, b});
  if (it == exclusive_.end()) return 0.0;
  double over = 0.0;
  for (const auto& [edge, v] : it->second) over += v.excess - v.position();
  return std::isfinite(over) ? over : 0.0;
}

double HypothesisBank::robustLogOdds(std::size_t i, std::size_t j) const {
  double d = h_[j].log_weight - h_[i].log_weight;
  if (!std::isfinite(d)) return d;
  d += positionExcess(h_[i].id, h_[j].id) - positionExcess(h_[j].id, h_[i].id);
  // Forgiving map errors can take i's lead away (parity), not turn it into j's.
  return std::min(d + faultMargin(h_[i].id, h_[j].id), std::max(d, 0.0));
}

double HypothesisBank::robustPosterior(std::size_t i) const {
  if (i >= h_.size()) return 0.0;
  if (!std::isfinite(h_[i].log_weight)) return 0.0;
  double sum = 1.0;
  for (std::size_t j = 0; j < h_.size(); ++j)
    if (j != i) {
      const double o = robustLogOdds(i, j);
      if (std::isfinite(o) || o > 0.0) sum += std::exp(std::min(o, 700.0));
    }
  return 1.0 / sum;
}

double HypothesisBank::posterior(std::size_t i) const {
  if (i >= h_.size()) return 0.0;
  double top = -std::numeric_limits<double>::infinity();
  for (const auto& h : h_) top = std::max(top, h.log_weight);
  double sum = 0.0;
  for (const auto& h : h_) sum += std::exp(h.log_weight - top);
  return sum > 0.0 ? std::exp(h_[i].log_weight - top) / sum : 0.0;
}

Rivalry HypothesisBank::rivalry(std::uint32_t id, double min_posterior) const {
  Rivalry r;
  const int c = find(id);
  if (c < 0) return r;
  const Pose2& p0 = h_[c].track.pose();
  // Plain shares: the decisions (commit, switch) use the robust posterior, but a rival's share
  // of the published state keeps its prior (a kidnap is rare): a margin that forgives a map
  // error on one side would otherwise make every place the kidnap check adds look as likely.
  std::vector<double> share(h_.size(), 0.0);
  for (std::size_t i = 0; i < h_.size(); ++i) share[i] = posterior(i);
  r.posterior = share[c];
  double wsum = 0.0;
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero(), spread = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < h_.size(); ++i) {
    const double w = share[i];
    const Pose2& p = h_[i].track.pose();
    if (static_cast<int>(i) != c) {
      if (w > r.rival_posterior) {
        r.rival_posterior = w;
        r.rival_distance = std::hypot(p.x - p0.x, p.y - p0.y);
        r.rival_angle = angleDiff(p.theta, p0.theta);
      }
      if (w < min_posterior) continue;
      ++r.rivals;
    }
    const Eigen::Vector3d d(p.x - p0.x, p.y - p0.y, angleDiff(p.theta, p0.theta));
    m += w * h_[i].track.covariance();
    wsum += w;
    spread += d * d.transpose();
  }
  r.covariance = (wsum > 0.0 ? Eigen::Matrix3d(m / wsum) : h_[c].track.covariance()) + spread;
  return r;
}

}  // namespace edgeloc
