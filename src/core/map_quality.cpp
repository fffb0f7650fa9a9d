#include "edgeloc/core/map_quality.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <string>
#include <tuple>
#include <utility>

namespace edgeloc {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void requirePositive(double v, const char* field, const char* unit) {
  if (!(v > 0.0) || !std::isfinite(v))
    throw std::invalid_argument(std::string("MapQualityOptions.") + field +
                                " must be a finite positive number " + unit + ", got " +
                                std::to_string(v));
}

// The q-quantile (0..1) of the values, linear between the sorted values (numpy's default).
double quantile(std::vector<double> v, double q) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

// The nearest edge of `edges` to p: index and distance (-1, NaN when there is none).
std::pair<long, double> nearest(const std::vector<MapEdge>& edges, const Eigen::Vector2d& p) {
  long best = -1;
  double d_best = kNaN;
  for (std::size_t i = 0; i < edges.size(); ++i) {
    const double d = (edges[i].p - p).norm();
    if (std::isfinite(d) && (best < 0 || d < d_best)) {
      best = static_cast<long>(i);
      d_best = d;
    }
  }
  return {best, d_best};
}

MapQualityReport evaluate(const GlobalMap& learned, const GlobalMap& truth,
                          const std::vector<ViewCone>* views, const MapQualityOptions& opt) {
  opt.validate();
  MapQualityReport r;
  r.learned_edges = learned.edges.size();
  r.truth_edges = truth.edges.size();
  r.views_given = views != nullptr;
  if (views) {
    r.views = static_cast<std::size_t>(
        std::count_if(views->begin(), views->end(), [](const ViewCone& v) { return v.valid(); }));
    r.truth_seen = seenTrueEdges(truth, *views, opt);
  } else {
    r.truth_seen.assign(truth.edges.size(), 1);
  }
  r.seen_truth_edges =
      static_cast<std::size_t>(std::count(r.truth_seen.begin(), r.truth_seen.end(), 1));

  // One to one, greedy by distance: every pair within the gate, the closest first.
  struct Pair {
    double d;
    std::size_t l, t;
  };
  std::vector<Pair> pairs;
  for (std::size_t l = 0; l < learned.edges.size(); ++l)
    for (std::size_t t = 0; t < truth.edges.size(); ++t) {
      const double d = (learned.edges[l].p - truth.edges[t].p).norm();
      if (std::isfinite(d) && d <= opt.match_gate) pairs.push_back({d, l, t});
    }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) {
    if (a.d != b.d) return a.d < b.d;
    if (a.l != b.l) return a.l < b.l;
    return a.t < b.t;
  });
  std::vector<char> l_used(learned.edges.size(), 0), t_used(truth.edges.size(), 0);
  std::vector<double> errors;
  for (const Pair& p : pairs) {
    if (l_used[p.l] || t_used[p.t]) continue;
    l_used[p.l] = t_used[p.t] = 1;
    r.matches.push_back({p.l, p.t, p.d, r.truth_seen[p.t] != 0});
    errors.push_back(p.d);
    if (r.truth_seen[p.t]) ++r.matched_seen;
  }
  r.matched = r.matches.size();

  for (std::size_t l = 0; l < learned.edges.size(); ++l) {
    if (l_used[l]) continue;
    MapQualityFalsePositive fp;
    fp.learned = l;
    fp.p = learned.edges[l].p;
    std::tie(fp.nearest_truth, fp.nearest_truth_distance) = nearest(truth.edges, fp.p);
    r.false_positives.push_back(fp);
  }
  for (std::size_t t = 0; t < truth.edges.size(); ++t) {
    if (t_used[t] || !r.truth_seen[t]) continue;
    MapQualityMiss m;
    m.truth = t;
    m.p = truth.edges[t].p;
    std::tie(m.nearest_learned, m.nearest_learned_distance) = nearest(learned.edges, m.p);
    r.missed.push_back(m);
  }

  r.precision = r.learned_edges ? static_cast<double>(r.matched) / r.learned_edges : kNaN;
  r.recall = r.seen_truth_edges ? static_cast<double>(r.matched_seen) / r.seen_truth_edges : kNaN;
  if (errors.empty()) {
    r.error_median = r.error_mean = r.error_max = r.error_p90 = kNaN;
  } else {
    r.error_median = quantile(errors, 0.5);
    r.error_p90 = quantile(errors, 0.9);
    r.error_mean = std::accumulate(errors.begin(), errors.end(), 0.0) / errors.size();
    r.error_max = *std::max_element(errors.begin(), errors.end());
  }
  return r;
}

}  // namespace

void MapQualityOptions::validate() const {
  requirePositive(match_gate, "match_gate", "[m]");
  if (!(min_range >= 0.0) || !std::isfinite(min_range))
    throw std::invalid_argument(
        "MapQualityOptions.min_range must be a finite number >= 0 [m], got " +
        std::to_string(min_range));
  requirePositive(max_range, "max_range", "[m]");
  if (!(max_range > min_range))
    throw std::invalid_argument("MapQualityOptions.max_range (" + std::to_string(max_range) +
                                ") must be greater than min_range (" + std::to_string(min_range) +
                                ") [m]");
  if (!(sight_margin >= 0.0) || !std::isfinite(sight_margin) || sight_margin >= 0.5)
    throw std::invalid_argument("MapQualityOptions.sight_margin must be in [0, 0.5) [m], got " +
                                std::to_string(sight_margin));
}

ViewCone viewInMap(const ViewCone& v, const Pose2& map_T_base) {
  ViewCone w = v;
  w.origin = map_T_base * v.origin;
  w.yaw = wrapAngle(v.yaw + map_T_base.theta);
  return w;
}

std::vector<char> seenTrueEdges(const GlobalMap& truth, const std::vector<ViewCone>& views,
                                const MapQualityOptions& opt) {
  opt.validate();
  std::vector<char> seen(truth.edges.size(), 0);
  for (const ViewCone& v : views) {
    if (!v.valid()) continue;
    for (std::size_t i = 0; i < truth.edges.size(); ++i) {
      if (seen[i]) continue;
      const Eigen::Vector2d& e = truth.edges[i].p;
      const Eigen::Vector2d d = e - v.origin;
      const double range = d.norm();
      if (!(range >= opt.min_range && range <= opt.max_range)) continue;
      if (!v.contains(e)) continue;
      // The sight line stops sight_margin short of the edge: an edge at a wall's end or on
      // its face stays visible; an edge behind a wall does not.
      const Eigen::Vector2d end =
          range > opt.sight_margin ? Eigen::Vector2d(e - d * (opt.sight_margin / range)) : v.origin;
      if (truth.crossesWall(v.origin, end)) continue;
      seen[i] = 1;
    }
  }
  return seen;
}

MapQualityReport evaluateMapQuality(const GlobalMap& learned, const GlobalMap& truth,
                                    const MapQualityOptions& options) {
  return evaluate(learned, truth, nullptr, options);
}

MapQualityReport evaluateMapQuality(const GlobalMap& learned, const GlobalMap& truth,
                                    const std::vector<ViewCone>& views,
                                    const MapQualityOptions& options) {
  return evaluate(learned, truth, &views, options);
}

}  // namespace edgeloc
