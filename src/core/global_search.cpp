#include "edgeloc/core/global_search.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>

#include "edgeloc/core/score_grid.h"

namespace edgeloc {

void GlobalSearchOptions::validate() const {
  auto pos = [](double v, const char* f) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw std::invalid_argument(std::string("GlobalSearchOptions.") + f +
                                  " must be a finite positive number, got " + std::to_string(v));
  };
  pos(resolution, "resolution");
  pos(sigma, "sigma");
  pos(angular_step, "angular_step");
  pos(heading_window, "heading_window");
  pos(distinct_distance, "distinct_distance");
  pos(distinct_angle, "distinct_angle");
  if (depth < 0 || depth > 12)
    throw std::invalid_argument("GlobalSearchOptions.depth must be in 0..12");
  if (!(margin >= 0.0)) throw std::invalid_argument("GlobalSearchOptions.margin must be >= 0 [m]");
  if (!(min_score >= 0.0 && min_score <= 1.0))
    throw std::invalid_argument("GlobalSearchOptions.min_score must be in [0, 1]");
  if (!(candidate_ratio > 0.0 && candidate_ratio <= 1.0))
    throw std::invalid_argument("GlobalSearchOptions.candidate_ratio must be in (0, 1]");
  if (!(ambiguity_ratio > 0.0 && ambiguity_ratio <= 1.0))
    throw std::invalid_argument("GlobalSearchOptions.ambiguity_ratio must be in (0, 1]");
  if (candidate_ratio > ambiguity_ratio)
    throw std::invalid_argument(
        "GlobalSearchOptions.candidate_ratio must not exceed ambiguity_ratio (a rival could be "
        "pruned before it is compared)");
  if (max_hypotheses < 1)
    throw std::invalid_argument("GlobalSearchOptions.max_hypotheses must be at least 1");
  if (!(max_occluded_fraction >= 0.0 && max_occluded_fraction <= 1.0))
    throw std::invalid_argument("GlobalSearchOptions.max_occluded_fraction must be in [0, 1]");
  if (!(lookalike_candidate_ratio > 0.0 && lookalike_candidate_ratio <= candidate_ratio))
    throw std::invalid_argument(
        "GlobalSearchOptions.lookalike_candidate_ratio must be in (0, candidate_ratio]");
  if (lookalike_max_hypotheses < max_hypotheses)
    throw std::invalid_argument(
        "GlobalSearchOptions.lookalike_max_hypotheses must be >= max_hypotheses");
}

SearchRegion SearchRegion::wholeMap(const GlobalMap& map, double margin) {
  const Eigen::Vector4d b = mapExtent(map);
  SearchRegion r;
  r.x_min = b[0] - margin;
  r.y_min = b[1] - margin;
  r.x_max = b[2] + margin;
  r.y_max = b[3] + margin;
  r.angle_centers = {0.0};
  r.angle_half_width = kPi;
  return r;
}

SearchRegion SearchRegion::wholeMapWithHeading(const GlobalMap& map, double margin,
                                               double heading_map, double half_width) {
  SearchRegion r = wholeMap(map, margin);
  r.angle_centers.clear();
  for (int k = 0; k < 4; ++k) r.angle_centers.push_back(wrapAngle(heading_map + k * kPi / 2.0));
  r.angle_half_width = half_width;
  return r;
}

SearchRegion SearchRegion::around(const Pose2& c, double radius, double half_width) {
  SearchRegion r;
  r.x_min = c.x - radius;
  r.x_max = c.x + radius;
  r.y_min = c.y - radius;
  r.y_max = c.y + radius;
  r.angle_centers = {c.theta};
  r.angle_half_width = half_width;
  return r;
}

GlobalSearcher::GlobalSearcher(std::shared_ptr<const GlobalMap> map,
                               std::shared_ptr<const Registrar> refiner,
                               const GlobalSearchOptions& opt)
    : map_(std::move(map)), refiner_(std::move(refiner)), opt_(opt) {
  opt_.validate();
  if (!map_) throw std::invalid_argument("GlobalSearcher: map is required");
  std::vector<Eigen::Vector2d> pts;
  std::vector<float> s;
  for (const auto& e : map_->edges) {
    pts.push_back(e.p);
    s.push_back(static_cast<float>(max_value_));
  }
  const double max_size =
      refiner_ ? refiner_->scorer().options().max_building_size : kDefaultMaxBuildingSize;
  checkBuildingSize(*map_, max_size, "the localization parameter max_building_size");
  levels_.resize(opt_.depth + 1);
  levels_[0] = tiledGaussianGrid(pts, s, opt_.sigma, opt_.resolution, 4.0, mapExtent(*map_),
                                 opt_.margin + 4.0 * opt_.sigma);
  const TiledGrid& g = levels_[0];
  x0_ = g.xMin();
  y0_ = g.yMin();
  w_ = g.sizeX();
  h_ = g.sizeY();
  pad_ = (1 << opt_.depth) - 1;
  constexpr int T = TiledGrid::kTile;
  std::vector<float> a(TiledGrid::kTileCells), b(TiledGrid::kTileCells);
  for (int d = 1; d <= opt_.depth; ++d) {
    const int off = 1 << (d - 1);
    const TiledGrid& p = levels_[d - 1];
    TiledGrid& v = levels_[d];
    v = TiledGrid(g.xMin(), g.xMin() + w_ * g.resolution(), g.yMin(),
                  g.yMin() + h_ * g.resolution(), g.resolution());
    // Level d: max over [i, i + 2^d) x [j, j + 2^d) = max of four level d-1 windows. A tile of
    // level d is non-zero only if a level d-1 tile lies at it or up to `off` cells above it.
    const int k = (off + T - 1) / T;
    std::vector<std::pair<int, int>> dest;
    for (const auto& [tx, ty] : p.tileCoords())
      for (int dy = -k; dy <= 0; ++dy)
        for (int dx = -k; dx <= 0; ++dx) dest.emplace_back(tx + dx, ty + dy);
    std::sort(dest.begin(), dest.end());
    dest.erase(std::unique(dest.begin(), dest.end()), dest.end());
    const int lo_t = TiledGrid::floorTile(-pad_);
    const int hx_t = TiledGrid::floorTile(w_ - 1), hy_t = TiledGrid::floorTile(h_ - 1);
    for (const auto& [tx, ty] : dest) {
      if (tx < lo_t || ty < lo_t || tx > hx_t || ty > hy_t) continue;  // never looked up
      const int cx = tx * T, cy = ty * T;
      p.copyWindow(cx, cy, a.data());
      p.copyWindow(cx + off, cy, b.data());
      for (int c = 0; c < TiledGrid::kTileCells; ++c) a[c] = std::max(a[c], b[c]);
      p.copyWindow(cx, cy + off, b.data());
      for (int c = 0; c < TiledGrid::kTileCells; ++c) a[c] = std::max(a[c], b[c]);
      p.copyWindow(cx + off, cy + off, b.data());
      bool any = false;
      for (int c = 0; c < TiledGrid::kTileCells; ++c) {
        a[c] = std::max(a[c], b[c]);
        any = any || a[c] != 0.0f;
      }
      if (any) std::copy(a.begin(), a.end(), v.writableTile(tx, ty));
    }
  }
}

std::size_t GlobalSearcher::memoryBytes() const {
  std::size_t n = 0;
  for (const auto& l : levels_) n += l.memoryBytes();
  return n;
}

inline float GlobalSearcher::lookup(int level, int i, int j) const {
  if (i < -pad_ || j < -pad_ || i >= w_ || j >= h_) return 0.0f;
  return levels_[level].at(i, j);
}

float GlobalSearcher::maxGridValue(int level, int i, int j) const {
  if (level < 0 || level > opt_.depth) return 0.0f;
  return lookup(level, i, j);
}

double GlobalSearcher::leafScore(const std::vector<FloorPoint>& points, const Pose2& pose) const {
  const double res = opt_.resolution;
  const int ox = static_cast<int>(std::floor((pose.x - x0_) / res));
  const int oy = static_cast<int>(std::floor((pose.y - y0_) / res));
  const Eigen::Matrix2d R = pose.rotation();
  double sum = 0, mass = 0;
  for (const auto& p : points) {
    const Eigen::Vector2d r = R * p.p;
    const float s = std::clamp(p.score, 0.0f, 10.0f);
    sum += s * lookup(0, ox + static_cast<int>(std::floor(r.x() / res + 0.5)),
                      oy + static_cast<int>(std::floor(r.y() / res + 0.5)));
    mass += s;
  }
  return mass > 0 ? sum / (mass * max_value_) : 0.0;
}

double GlobalSearcher::occludedFraction(const std::vector<FloorPoint>& points,
                                        const Pose2& pose) const {
  int matched = 0, occluded = 0;
  for (const auto& p : points) {
    const Eigen::Vector2d q = pose * p.p;
    const double v = refiner_ ? refiner_->scorer().at(q) / refiner_->scorer().options().max_score
                              : leafScore({p}, pose);
    if (v < 0.5) continue;
    ++matched;
    const Eigen::Vector2d a = pose.translation();
    const Eigen::Vector2d d = q - a;
    const double len = d.norm();
    if (len < 0.2) continue;
    if (segmentCrossesWalls(map_->walls, a, a + d * ((len - 0.1) / len))) ++occluded;
  }
  return matched > 0 ? static_cast<double>(occluded) / matched : 0.0;
}

GlobalSearchResult GlobalSearcher::search(const std::vector<FloorPoint>& points,
                                          const SearchRegion& region, bool wide) const {
  GlobalSearchResult out;
  const double ratio = wide ? opt_.lookalike_candidate_ratio : opt_.candidate_ratio;
  const int max_hypotheses = wide ? opt_.lookalike_max_hypotheses : opt_.max_hypotheses;
  if (points.empty()) return out;
  const double res = opt_.resolution;
  // Angles.
  std::vector<double> angles;
  if (region.angle_half_width >= kPi - 1e-9) {
    const int n = std::max(1, static_cast<int>(std::ceil(2 * kPi / opt_.angular_step)));
    for (int k = 0; k < n; ++k) angles.push_back(wrapAngle(k * 2 * kPi / n));
  } else {
    const int m = static_cast<int>(std::ceil(region.angle_half_width / opt_.angular_step - 1e-9));
    for (double c : region.angle_centers)
      for (int k = -m; k <= m; ++k) angles.push_back(wrapAngle(c + k * opt_.angular_step));
  }
  // Rotated points in cell offsets, per angle.
  const int np = static_cast<int>(points.size());
  std::vector<float> w(np);
  double mass = 0;
  for (int j = 0; j < np; ++j) {
    w[j] = std::clamp(points[j].score, 0.0f, 10.0f);
    mass += w[j];
  }
  if (mass <= 0) return out;
  const double norm = 1.0 / (mass * max_value_);
  std::vector<std::vector<int>> cx(angles.size(), std::vector<int>(np)),
      cy(angles.size(), std::vector<int>(np));
  for (std::size_t a = 0; a < angles.size(); ++a) {
    const double c = std::cos(angles[a]), s = std::sin(angles[a]);
    for (int j = 0; j < np; ++j) {
      const Eigen::Vector2d& p = points[j].p;
      cx[a][j] = static_cast<int>(std::floor((c * p.x() - s * p.y()) / res + 0.5));
      cy[a][j] = static_cast<int>(std::floor((s * p.x() + c * p.y()) / res + 0.5));
    }
  }
  // Robot cells: position = corner + (o + 0.5) res.
  const int ox0 = std::max(0, static_cast<int>(std::ceil((region.x_min - x0_) / res - 0.5)));
  const int ox1 = std::min(w_ - 1, static_cast<int>(std::floor((region.x_max - x0_) / res - 0.5)));
  const int oy0 = std::max(0, static_cast<int>(std::ceil((region.y_min - y0_) / res - 0.5)));
  const int oy1 = std::min(h_ - 1, static_cast<int>(std::floor((region.y_max - y0_) / res - 0.5)));
  if (ox0 > ox1 || oy0 > oy1) return out;

  struct Cand {
    int a, ox, oy, d;
    float score;
  };
  auto bound = [&](int a, int ox, int oy, int d) -> float {
    ++out.nodes;
    const int* px = cx[a].data();
    const int* py = cy[a].data();
    const TiledGrid& v = levels_[d];
    double sum = 0;
    for (int j = 0; j < np; ++j) {
      const int i = ox + px[j], k = oy + py[j];
      if (i < -pad_ || k < -pad_ || i >= w_ || k >= h_) continue;
      sum += w[j] * v.at(i, k);
    }
    return static_cast<float>(sum * norm);
  };
  const int D = opt_.depth;
  std::vector<Cand> top;
  // Candidates bounded below candidate_ratio * min_score are never descended (the threshold
  // below never falls under it): not kept, so memory follows the places near edges, not the
  // map's area.
  const double floor_score = ratio * opt_.min_score;
  for (std::size_t a = 0; a < angles.size(); ++a)
    for (int oy = oy0; oy <= oy1; oy += (1 << D))
      for (int ox = ox0; ox <= ox1; ox += (1 << D)) {
        const float sc = bound(static_cast<int>(a), ox, oy, D);
        if (static_cast<double>(sc) >= floor_score)
          top.push_back({static_cast<int>(a), ox, oy, D, sc});
      }
  auto by_score = [](const Cand& a, const Cand& b) { return a.score > b.score; };
  std::sort(top.begin(), top.end(), by_score);

  double best = 0.0;
  std::vector<Cand> leaves;
  auto threshold = [&]() { return std::max(ratio * opt_.min_score, ratio * best); };
  std::function<void(std::vector<Cand>&)> descend = [&](std::vector<Cand>& cands) {
    for (const Cand& c : cands) {
      if (c.score < threshold()) break;
      if (c.d == 0) {
        ++out.leaves;
        leaves.push_back(c);
        if (c.score > best) best = c.score;
        if (leaves.size() > 20000) {
          const double t = threshold();
          leaves.erase(std::remove_if(leaves.begin(), leaves.end(),
                                      [t](const Cand& l) { return l.score < t; }),
                       leaves.end());
        }
        continue;
      }
      const int half = 1 << (c.d - 1);
      std::vector<Cand> kids;
      kids.reserve(4);
      for (int b = 0; b < 2; ++b)
        for (int a = 0; a < 2; ++a) {
          const int ox = c.ox + a * half, oy = c.oy + b * half;
          if (ox > ox1 || oy > oy1) continue;
          kids.push_back({c.a, ox, oy, c.d - 1, bound(c.a, ox, oy, c.d - 1)});
        }
      std::sort(kids.begin(), kids.end(), by_score);
      descend(kids);
    }
  };
  descend(top);

  // Distinct hypotheses from the kept leaves.
  std::sort(leaves.begin(), leaves.end(), by_score);
  auto distinct = [&](const Pose2& p, const std::vector<Hypothesis>& hs) {
    for (const auto& h : hs)
      if (opt_.samePlace(p, h.pose)) return false;
    return true;
  };
  std::vector<Hypothesis> raw;
  const double t = threshold();
  for (const Cand& c : leaves) {
    if (c.score < t) break;
    const Pose2 p(x0_ + (c.ox + 0.5) * res, y0_ + (c.oy + 0.5) * res, angles[c.a]);
    if (!distinct(p, raw)) continue;
    raw.push_back({p, c.score});
    if (static_cast<int>(raw.size()) >= 2 * max_hypotheses) break;
  }
  // Refinement, the wall constraint, and a second clustering (refinement may merge).
  std::vector<Hypothesis> refined;
  for (auto h : raw) {
    if (refiner_) {
      const RegistrationResult r = refiner_->register3D(points, h.pose);
      h.pose = r.pose;
      h.score = r.score;
    }
    if (occludedFraction(points, h.pose) > opt_.max_occluded_fraction) continue;
    refined.push_back(h);
  }
  std::sort(refined.begin(), refined.end(),
            [](const Hypothesis& a, const Hypothesis& b) { return a.score > b.score; });
  for (const auto& h : refined) {
    if (!distinct(h.pose, out.hypotheses)) continue;
    out.hypotheses.push_back(h);
    if (static_cast<int>(out.hypotheses.size()) >= max_hypotheses) break;
  }
  if (out.hypotheses.empty() || out.hypotheses[0].score < opt_.min_score) return out;
  out.found = true;
  out.pose = out.hypotheses[0].pose;
  out.score = out.hypotheses[0].score;
  out.ambiguous = out.hypotheses.size() > 1 &&
                  out.hypotheses[1].score >= opt_.ambiguity_ratio * out.hypotheses[0].score;
  return out;
}

}  // namespace edgeloc
