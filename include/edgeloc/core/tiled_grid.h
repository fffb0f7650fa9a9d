// A sparse float grid for the score grids of big buildings: the cell geometry of an MRPT
// CDynamicGrid (cell (cx, cy) centred at x_min + (cx + 0.5) res, x_min rounded to a multiple of
// res as CDynamicGrid::setSize does), stored as 32 x 32-cell tiles that exist only where a value
// was written; every other cell reads 0. Memory follows the cells the edges' Gaussians touch, not
// the map's bounding box (issue 13: a dense 1 cm grid of a 200 m floor is 1.6 GB). Cell indices
// may be negative (the branch-and-bound max grids extend below the base grid). Values and the
// bilinear sample are bit-identical to the dense grid's (test/core/tiled_grid_test.cpp).
// ROS-free.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace edgeloc {

class TiledGrid {
 public:
  static constexpr int kTileBits = 5;
  static constexpr int kTile = 1 << kTileBits;  ///< cells per tile side
  static constexpr int kTileCells = kTile * kTile;

  TiledGrid() = default;
  /// The geometry CDynamicGrid::setSize(x_min, x_max, y_min, y_max, resolution) gives; no tile.
  TiledGrid(double x_min, double x_max, double y_min, double y_max, double resolution);
  TiledGrid(TiledGrid&&) = default;
  TiledGrid& operator=(TiledGrid&&) = default;

  double xMin() const { return x_min_; }
  double yMin() const { return y_min_; }
  double resolution() const { return res_; }
  /// Cells of the dense grid this one stands for (CDynamicGrid's getSizeX / getSizeY).
  int sizeX() const { return sx_; }
  int sizeY() const { return sy_; }
  double idx2x(int cx) const { return x_min_ + (cx + 0.5) * res_; }
  double idx2y(int cy) const { return y_min_ + (cy + 0.5) * res_; }

  /// Value of a cell; 0 where no tile was allocated.
  float at(int cx, int cy) const {
    const float* t = tile(floorTile(cx), floorTile(cy));
    return t ? t[(cx & (kTile - 1)) + ((cy & (kTile - 1)) << kTileBits)] : 0.0f;
  }
  /// The cell, allocating its tile (zero-filled) when needed.
  float& cell(int cx, int cy);
  /// The 32 x 32 values of tile (tx, ty), row-major, or nullptr when it does not exist.
  const float* tile(int tx, int ty) const;
  /// Tile (tx, ty) for writing, allocated (zero-filled) when needed.
  float* writableTile(int tx, int ty);
  /// Copies the 32 x 32 cells [cx0, cx0 + 32) x [cy0, cy0 + 32) into out (row-major; 0 where
  /// no tile exists).
  void copyWindow(int cx0, int cy0, float* out) const;
  /// Tile coordinates of the allocated tiles, in allocation order.
  const std::vector<std::pair<int, int>>& tileCoords() const { return coords_; }

  /// Adds s * exp(-d^2 / 2 sigma^2) around p (cut at cutoff_sigmas sigma) to the cells inside
  /// [0, sizeX) x [0, sizeY), exactly as the dense splat does.
  void splat(double px, double py, float s, double sigma, double cutoff_sigmas);
  /// Bilinear sample at (x, y) [m]: cell values at cell centres, 0 outside [0, size); the same
  /// arithmetic as sampleBilinear() on a dense grid.
  float sampleBilinear(double x, double y) const;

  std::size_t tileCount() const { return coords_.size(); }
  /// Bytes held (tiles and index).
  std::size_t memoryBytes() const;

  static int floorTile(int c) { return c >= 0 ? c >> kTileBits : ~((~c) >> kTileBits); }

 private:
  static std::uint64_t key(int tx, int ty) {
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(tx)) << 32) |
           static_cast<std::uint32_t>(ty);
  }
  std::size_t slot(std::uint64_t k) const {
    return static_cast<std::size_t>((k * 0x9E3779B97F4A7C15ull) >> shift_);
  }
  void grow();

  double x_min_ = 0, y_min_ = 0, res_ = 1.0;
  int sx_ = 0, sy_ = 0;
  // Open addressing with linear probing; ids_ -1 = empty slot.
  std::vector<std::uint64_t> keys_;
  std::vector<std::int32_t> ids_;
  int shift_ = 64;
  std::vector<std::unique_ptr<float[]>> tiles_;
  std::vector<std::pair<int, int>> coords_;
};

}  // namespace edgeloc
