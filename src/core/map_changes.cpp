#include "edgeloc/core/map_changes.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace edgeloc {

void MapChangeOptions::validate() const {
  if (!(unexplained_gate > 0.0) || !std::isfinite(unexplained_gate))
    throw std::invalid_argument("MapChangeOptions.unexplained_gate must be positive [m]");
  if (!(association_gate > 0.0) || !std::isfinite(association_gate))
    throw std::invalid_argument("MapChangeOptions.association_gate must be positive [m]");
  if (min_observations < 1)
    throw std::invalid_argument("MapChangeOptions.min_observations must be at least 1");
  if (promote_after < 1)
    throw std::invalid_argument("MapChangeOptions.promote_after must be at least 1");
  if (forget_after < 1)
    throw std::invalid_argument("MapChangeOptions.forget_after must be at least 1");
}

MapChangeDetector::MapChangeDetector(const GlobalMap& map, const MapChangeOptions& opt)
    : map_(map), opt_(opt) {
  opt_.validate();
}

void MapChangeDetector::reset() {
  changes_.clear();
  cycle_ = 0;
}

double MapChangeDetector::distanceToMap(const Eigen::Vector2d& p) const {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& e : map_.edges) best = std::min(best, (e.p - p).norm());
  return best;
}

void MapChangeDetector::update(const std::vector<FloorPoint>& points, const Pose2& map_T_base) {
  ++cycle_;
  std::vector<char> seen(changes_.size(), 0);
  for (const auto& fp : points) {
    if (fp.observations < opt_.min_observations) continue;
    const Eigen::Vector2d q = map_T_base * fp.p;
    if (distanceToMap(q) <= opt_.unexplained_gate) continue;
    int best = -1;
    double bd = opt_.association_gate;
    for (std::size_t i = 0; i < changes_.size(); ++i) {
      const double d = (changes_[i].p - q).norm();
      if (d <= bd) {
        bd = d;
        best = static_cast<int>(i);
      }
    }
    if (best < 0) {
      changes_.push_back({q, 1, cycle_, opt_.promote_after <= 1});
      seen.push_back(1);
      continue;
    }
    MapChange& c = changes_[best];
    if (seen[best]) continue;  // one sighting per cycle
    seen[best] = 1;
    c.p += (q - c.p) / static_cast<double>(c.sightings + 1);
    ++c.sightings;
    c.last_cycle = cycle_;
    if (c.sightings >= opt_.promote_after) c.promoted = true;
  }
  changes_.erase(std::remove_if(changes_.begin(), changes_.end(),
                                [&](const MapChange& c) {
                                  return !c.promoted && cycle_ - c.last_cycle >= opt_.forget_after;
                                }),
                 changes_.end());
}

std::vector<MapChange> MapChangeDetector::promoted() const {
  std::vector<MapChange> out;
  for (const auto& c : changes_)
    if (c.promoted) out.push_back(c);
  return out;
}

GlobalMap MapChangeDetector::withChanges() const {
  GlobalMap g = map_;
  for (const auto& c : changes_)
    if (c.promoted) {
      MapEdge e;
      e.p = c.p;
      e.source = "detected_change";
      g.edges.push_back(e);
    }
  return g;
}

}  // namespace edgeloc
