#include "edgeloc/core/score_grid.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace edgeloc {

namespace {
void requirePositive(double v, const char* name) {
  if (!(v > 0.0) || !std::isfinite(v))
    throw std::invalid_argument(std::string("ScoreGridOptions.") + name +
                                " must be a finite positive number, got " + std::to_string(v));
}

// Adds s * exp(-d^2 / 2 sigma^2) around p to g.
void splat(FloatGrid& g, const Eigen::Vector2d& p, float s, double sigma, double cutoff_sigmas) {
  const double r = cutoff_sigmas * sigma;
  const double res = g.getResolution();
  const int sx = static_cast<int>(g.getSizeX()), sy = static_cast<int>(g.getSizeY());
  const int x0 = std::max(0, static_cast<int>(std::floor((p.x() - r - g.getXMin()) / res)));
  const int x1 = std::min(sx - 1, static_cast<int>(std::floor((p.x() + r - g.getXMin()) / res)));
  const int y0 = std::max(0, static_cast<int>(std::floor((p.y() - r - g.getYMin()) / res)));
  const int y1 = std::min(sy - 1, static_cast<int>(std::floor((p.y() + r - g.getYMin()) / res)));
  const double inv2s2 = 1.0 / (2.0 * sigma * sigma);
  const double r2 = r * r;
  for (int cy = y0; cy <= y1; ++cy) {
    const double dy = g.idx2y(cy) - p.y();
    float* row = g.cellByIndex(0, cy);
    for (int cx = x0; cx <= x1; ++cx) {
      const double dx = g.idx2x(cx) - p.x();
      const double d2 = dx * dx + dy * dy;
      if (d2 > r2) continue;
      row[cx] += static_cast<float>(s * std::exp(-d2 * inv2s2));
    }
  }
}
}  // namespace

void ScoreGridOptions::validate() const {
  requirePositive(resolution, "resolution");
  requirePositive(sigma_global, "sigma_global");
  requirePositive(sigma_local, "sigma_local");
  requirePositive(max_score, "max_score");
  requirePositive(cutoff_sigmas, "cutoff_sigmas");
  requirePositive(fast_resolution, "fast_resolution");
  requirePositive(max_building_size, "max_building_size");
  if (!(margin >= 0.0) || !std::isfinite(margin))
    throw std::invalid_argument("ScoreGridOptions.margin must be >= 0 [m], got " +
                                std::to_string(margin));
  if (resolution > sigma_global)
    throw std::invalid_argument(
        "ScoreGridOptions.resolution must not exceed sigma_global (the Gaussians would not be "
        "resolved)");
}

double ScoreGridOptions::combinedSigma() const {
  return std::sqrt(sigma_global * sigma_global + sigma_local * sigma_local);
}

Eigen::Vector4d mapExtent(const GlobalMap& map) {
  Eigen::Vector4d b(1e300, 1e300, -1e300, -1e300);
  auto add = [&b](const Eigen::Vector2d& p) {
    b[0] = std::min(b[0], p.x());
    b[1] = std::min(b[1], p.y());
    b[2] = std::max(b[2], p.x());
    b[3] = std::max(b[3], p.y());
  };
  for (const auto& e : map.edges) add(e.p);
  for (const auto& w : map.walls) {
    add(w.a);
    add(w.b);
  }
  if (b[0] > b[2]) b = Eigen::Vector4d(-0.5, -0.5, 0.5, 0.5);
  return b;
}

FloatGrid gaussianGrid(const std::vector<Eigen::Vector2d>& points, const std::vector<float>& scores,
                       double sigma, double resolution, double cutoff_sigmas,
                       const Eigen::Vector4d& bounds, double margin) {
  if (points.size() != scores.size())
    throw std::invalid_argument("gaussianGrid: points and scores differ in size");
  const float zero = 0.0f;
  FloatGrid g;
  g.setSize(bounds[0] - margin, bounds[2] + margin, bounds[1] - margin, bounds[3] + margin,
            resolution, &zero);
  for (size_t i = 0; i < points.size(); ++i) splat(g, points[i], scores[i], sigma, cutoff_sigmas);
  return g;
}

TiledGrid tiledGaussianGrid(const std::vector<Eigen::Vector2d>& points,
                            const std::vector<float>& scores, double sigma, double resolution,
                            double cutoff_sigmas, const Eigen::Vector4d& bounds, double margin) {
  if (points.size() != scores.size())
    throw std::invalid_argument("tiledGaussianGrid: points and scores differ in size");
  TiledGrid g(bounds[0] - margin, bounds[2] + margin, bounds[1] - margin, bounds[3] + margin,
              resolution);
  for (size_t i = 0; i < points.size(); ++i)
    g.splat(points[i].x(), points[i].y(), scores[i], sigma, cutoff_sigmas);
  return g;
}

FloatGrid toDense(const TiledGrid& t) {
  const float zero = 0.0f;
  FloatGrid g;
  const double r = t.resolution();
  g.setSize(t.xMin(), t.xMin() + t.sizeX() * r, t.yMin(), t.yMin() + t.sizeY() * r, r, &zero);
  for (const auto& [tx, ty] : t.tileCoords()) {
    const float* v = t.tile(tx, ty);
    for (int j = 0; j < TiledGrid::kTile; ++j)
      for (int i = 0; i < TiledGrid::kTile; ++i) {
        const int cx = tx * TiledGrid::kTile + i, cy = ty * TiledGrid::kTile + j;
        if (cx < 0 || cy < 0 || cx >= static_cast<int>(g.getSizeX()) ||
            cy >= static_cast<int>(g.getSizeY()))
          continue;
        *g.cellByIndex(cx, cy) = v[i + j * TiledGrid::kTile];
      }
  }
  return g;
}

FloatGrid globalScoreGrid(const GlobalMap& map, const ScoreGridOptions& opt) {
  opt.validate();
  std::vector<Eigen::Vector2d> pts;
  std::vector<float> s;
  for (const auto& e : map.edges) {
    pts.push_back(e.p);
    s.push_back(static_cast<float>(opt.max_score));
  }
  return gaussianGrid(pts, s, opt.sigma_global, opt.resolution, opt.cutoff_sigmas, mapExtent(map),
                      opt.margin);
}

FloatGrid localScoreGrid(const std::vector<FloorPoint>& points, const ScoreGridOptions& opt) {
  opt.validate();
  std::vector<Eigen::Vector2d> pts;
  std::vector<float> s;
  Eigen::Vector4d b(-0.5, -0.5, 0.5, 0.5);
  for (const auto& p : points) {
    pts.push_back(p.p);
    s.push_back(std::clamp(p.score, 0.0f, static_cast<float>(opt.max_score)));
    b[0] = std::min(b[0], p.p.x());
    b[1] = std::min(b[1], p.p.y());
    b[2] = std::max(b[2], p.p.x());
    b[3] = std::max(b[3], p.p.y());
  }
  return gaussianGrid(pts, s, opt.sigma_local, opt.resolution, opt.cutoff_sigmas, b,
                      opt.cutoff_sigmas * opt.sigma_local);
}

double referenceScore(const FloatGrid& global, const std::vector<FloorPoint>& points,
                      const Pose2& map_T_base, const ScoreGridOptions& opt) {
  if (points.empty() || global.getSizeX() == 0) return 0.0;
  const double res = global.getResolution();
  // Local grid aligned with the global cells, covering the transformed points.
  std::vector<Eigen::Vector2d> q;
  double mass = 0.0;
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (const auto& p : points) {
    q.push_back(map_T_base * p.p);
    mass += std::clamp(p.score, 0.0f, static_cast<float>(opt.max_score));
    x0 = std::min(x0, q.back().x());
    y0 = std::min(y0, q.back().y());
    x1 = std::max(x1, q.back().x());
    y1 = std::max(y1, q.back().y());
  }
  if (mass <= 0.0) return 0.0;
  const double r = opt.cutoff_sigmas * opt.sigma_local + 2 * res;
  const int cx0 = static_cast<int>(std::floor((x0 - r - global.getXMin()) / res));
  const int cy0 = static_cast<int>(std::floor((y0 - r - global.getYMin()) / res));
  const int cx1 = static_cast<int>(std::ceil((x1 + r - global.getXMin()) / res));
  const int cy1 = static_cast<int>(std::ceil((y1 + r - global.getYMin()) / res));
  const float zero = 0.0f;
  FloatGrid local;
  local.setSize(global.getXMin() + cx0 * res, global.getXMin() + cx1 * res,
                global.getYMin() + cy0 * res, global.getYMin() + cy1 * res, res, &zero);
  for (size_t i = 0; i < q.size(); ++i)
    splat(local, q[i], std::clamp(points[i].score, 0.0f, static_cast<float>(opt.max_score)),
          opt.sigma_local, opt.cutoff_sigmas);
  double sum = 0.0;
  const int gsx = static_cast<int>(global.getSizeX()), gsy = static_cast<int>(global.getSizeY());
  for (int ly = 0; ly < static_cast<int>(local.getSizeY()); ++ly) {
    const int gy = cy0 + ly;
    if (gy < 0 || gy >= gsy) continue;
    const float* lrow = local.cellByIndex(0, ly);
    const float* grow = global.cellByIndex(0, gy);
    for (int lx = 0; lx < static_cast<int>(local.getSizeX()); ++lx) {
      const int gx = cx0 + lx;
      if (gx < 0 || gx >= gsx) continue;
      sum += static_cast<double>(lrow[lx]) * grow[gx];
    }
  }
  // A perfect match of one point of score s: sum_c M g_g(c) s g_l(c) = M s K, with
  // K = 2 pi sg^2 sl^2 / ((sg^2 + sl^2) res^2).
  const double sg2 = opt.sigma_global * opt.sigma_global, sl2 = opt.sigma_local * opt.sigma_local;
  const double K = 2.0 * kPi * sg2 * sl2 / ((sg2 + sl2) * res * res);
  return sum / (K * opt.max_score * mass);
}

float sampleBilinear(const FloatGrid& g, double x, double y) {
  const double res = g.getResolution();
  const double fx = (x - g.getXMin()) / res - 0.5, fy = (y - g.getYMin()) / res - 0.5;
  const int sx = static_cast<int>(g.getSizeX()), sy = static_cast<int>(g.getSizeY());
  if (!(fx > -1.0 && fy > -1.0 && fx < sx && fy < sy)) return 0.0f;
  const int ix = static_cast<int>(std::floor(fx)), iy = static_cast<int>(std::floor(fy));
  const float ax = static_cast<float>(fx - ix), ay = static_cast<float>(fy - iy);
  auto v = [&](int cx, int cy) -> float {
    if (cx < 0 || cy < 0 || cx >= sx || cy >= sy) return 0.0f;
    return *g.cellByIndex(cx, cy);
  };
  return (1 - ay) * ((1 - ax) * v(ix, iy) + ax * v(ix + 1, iy)) +
         ay * ((1 - ax) * v(ix, iy + 1) + ax * v(ix + 1, iy + 1));
}

FastScorer::FastScorer(const GlobalMap& map, const ScoreGridOptions& opt) : opt_(opt) {
  opt_.validate();
  std::vector<Eigen::Vector2d> pts;
  std::vector<float> s;
  for (const auto& e : map.edges) {
    pts.push_back(e.p);
    s.push_back(static_cast<float>(opt_.max_score));
  }
  checkBuildingSize(map, opt_.max_building_size, "the localization parameter max_building_size");
  grid_ = tiledGaussianGrid(pts, s, opt_.combinedSigma(), opt_.fast_resolution, opt_.cutoff_sigmas,
                            mapExtent(map), opt_.margin);
}

double FastScorer::score(const std::vector<FloorPoint>& points, const Pose2& T) const {
  double sum = 0.0, mass = 0.0;
  const float maxs = static_cast<float>(opt_.max_score);
  for (const auto& p : points) {
    const float s = std::clamp(p.score, 0.0f, maxs);
    const Eigen::Vector2d q = T * p.p;
    sum += s * grid_.sampleBilinear(q.x(), q.y());
    mass += s;
  }
  return mass > 0.0 ? sum / (mass * opt_.max_score) : 0.0;
}

}  // namespace edgeloc
