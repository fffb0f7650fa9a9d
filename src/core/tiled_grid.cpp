#include "edgeloc/core/tiled_grid.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace edgeloc {

TiledGrid::TiledGrid(double x_min, double x_max, double y_min, double y_max, double resolution) {
  if (!(resolution > 0.0) || !std::isfinite(resolution))
    throw std::invalid_argument("TiledGrid: resolution must be a finite positive number");
  // CDynamicGrid::setSize: bounds rounded to whole cells (mrpt::round: the current rounding
  // mode, half to even).
  auto rnd = [](double v) -> double { return std::nearbyint(v); };
  const double lim = 1e9;  // cells: beyond this int indices overflow
  for (double v : {x_min, x_max, y_min, y_max})
    if (!std::isfinite(v) || std::abs(v / resolution) > lim)
      throw std::invalid_argument("TiledGrid: bounds must be finite and within 1e9 cells");
  x_min_ = resolution * rnd(x_min / resolution);
  y_min_ = resolution * rnd(y_min / resolution);
  const double x_max_r = resolution * rnd(x_max / resolution);
  const double y_max_r = resolution * rnd(y_max / resolution);
  res_ = resolution;
  sx_ = std::max(0, static_cast<int>(rnd((x_max_r - x_min_) / res_)));
  sy_ = std::max(0, static_cast<int>(rnd((y_max_r - y_min_) / res_)));
}

const float* TiledGrid::tile(int tx, int ty) const {
  if (ids_.empty()) return nullptr;
  const std::uint64_t k = key(tx, ty);
  const std::size_t mask = ids_.size() - 1;
  for (std::size_t s = slot(k);; s = (s + 1) & mask) {
    const std::int32_t id = ids_[s];
    if (id < 0) return nullptr;
    if (keys_[s] == k) return tiles_[static_cast<std::size_t>(id)].get();
  }
}

void TiledGrid::grow() {
  const std::size_t cap = ids_.empty() ? 64 : ids_.size() * 2;
  keys_.assign(cap, 0);
  ids_.assign(cap, -1);
  shift_ = 64;
  for (std::size_t c = cap; c > 1; c >>= 1) --shift_;
  const std::size_t mask = cap - 1;
  for (std::size_t id = 0; id < coords_.size(); ++id) {
    const std::uint64_t k = key(coords_[id].first, coords_[id].second);
    std::size_t s = slot(k);
    while (ids_[s] >= 0) s = (s + 1) & mask;
    keys_[s] = k;
    ids_[s] = static_cast<std::int32_t>(id);
  }
}

float& TiledGrid::cell(int cx, int cy) {
  const std::size_t off =
      static_cast<std::size_t>((cx & (kTile - 1)) + ((cy & (kTile - 1)) << kTileBits));
  return writableTile(floorTile(cx), floorTile(cy))[off];
}

void TiledGrid::copyWindow(int cx0, int cy0, float* out) const {
  // The window overlaps at most 2 x 2 tiles; copy row pieces tile by tile.
  const int tx0 = floorTile(cx0), ty0 = floorTile(cy0);
  for (int ty = ty0; ty <= floorTile(cy0 + kTile - 1); ++ty)
    for (int tx = tx0; tx <= floorTile(cx0 + kTile - 1); ++tx) {
      const float* t = tile(tx, ty);
      const int x_lo = std::max(cx0, tx * kTile), x_hi = std::min(cx0 + kTile, (tx + 1) * kTile);
      const int y_lo = std::max(cy0, ty * kTile), y_hi = std::min(cy0 + kTile, (ty + 1) * kTile);
      for (int y = y_lo; y < y_hi; ++y) {
        float* dst = out + (y - cy0) * kTile + (x_lo - cx0);
        if (t) {
          const float* src = t + (y - ty * kTile) * kTile + (x_lo - tx * kTile);
          std::copy(src, src + (x_hi - x_lo), dst);
        } else {
          std::fill(dst, dst + (x_hi - x_lo), 0.0f);
        }
      }
    }
}

float* TiledGrid::writableTile(int tx, int ty) {
  if (const float* t = tile(tx, ty)) return const_cast<float*>(t);
  if (2 * (coords_.size() + 1) > ids_.size()) grow();
  const std::uint64_t k = key(tx, ty);
  const std::size_t mask = ids_.size() - 1;
  std::size_t s = slot(k);
  while (ids_[s] >= 0) s = (s + 1) & mask;
  keys_[s] = k;
  ids_[s] = static_cast<std::int32_t>(tiles_.size());
  tiles_.emplace_back(new float[kTileCells]());
  coords_.emplace_back(tx, ty);
  return tiles_.back().get();
}

void TiledGrid::splat(double px, double py, float s, double sigma, double cutoff_sigmas) {
  // The dense splat of score_grid.cpp, cell for cell.
  const double r = cutoff_sigmas * sigma;
  const double res = res_;
  const int x0 = std::max(0, static_cast<int>(std::floor((px - r - x_min_) / res)));
  const int x1 = std::min(sx_ - 1, static_cast<int>(std::floor((px + r - x_min_) / res)));
  const int y0 = std::max(0, static_cast<int>(std::floor((py - r - y_min_) / res)));
  const int y1 = std::min(sy_ - 1, static_cast<int>(std::floor((py + r - y_min_) / res)));
  const double inv2s2 = 1.0 / (2.0 * sigma * sigma);
  const double r2 = r * r;
  for (int cy = y0; cy <= y1; ++cy) {
    const double dy = idx2y(cy) - py;
    for (int cx = x0; cx <= x1; ++cx) {
      const double dx = idx2x(cx) - px;
      const double d2 = dx * dx + dy * dy;
      if (d2 > r2) continue;
      cell(cx, cy) += static_cast<float>(s * std::exp(-d2 * inv2s2));
    }
  }
}

float TiledGrid::sampleBilinear(double x, double y) const {
  const double fx = (x - x_min_) / res_ - 0.5, fy = (y - y_min_) / res_ - 0.5;
  const int sx = sx_, sy = sy_;
  if (!(fx > -1.0 && fy > -1.0 && fx < sx && fy < sy)) return 0.0f;
  const int ix = static_cast<int>(std::floor(fx)), iy = static_cast<int>(std::floor(fy));
  const float ax = static_cast<float>(fx - ix), ay = static_cast<float>(fy - iy);
  auto v = [&](int cx, int cy) -> float {
    if (cx < 0 || cy < 0 || cx >= sx || cy >= sy) return 0.0f;
    return at(cx, cy);
  };
  return (1 - ay) * ((1 - ax) * v(ix, iy) + ax * v(ix + 1, iy)) +
         ay * ((1 - ax) * v(ix, iy + 1) + ax * v(ix + 1, iy + 1));
}

std::size_t TiledGrid::memoryBytes() const {
  return tiles_.size() * (kTileCells * sizeof(float) + sizeof(std::unique_ptr<float[]>)) +
         coords_.capacity() * sizeof(std::pair<int, int>) +
         ids_.size() * (sizeof(std::int32_t) + sizeof(std::uint64_t));
}

}  // namespace edgeloc
