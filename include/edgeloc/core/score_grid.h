// Gaussian score grids of the thesis (eq. 1 for the global map, eq. 2 scores on the local map
// points) and the product match of eq. 6, in two forms:
//  - the reference: rasterise the transformed local map with the same Gaussians into a grid
//    aligned with the global grid, multiply cell by cell, sum;
//  - the fast equivalent: sample a global grid blurred with the combined sigma
//    sqrt(sigma_global^2 + sigma_local^2) at the transformed local points (bilinear).
// The product of two Gaussians integrates to a Gaussian of the combined sigma, so both are
// proportional; the grids add overlapping Gaussians (a cell holds the sum of the Gaussians of all
// edges) so that the equivalence is exact up to discretisation. Values are 0..max_score except
// where edges are closer than about two sigmas, where they add up. Both scores are normalised to
// the fraction of the local score mass that is matched (1 for a perfect match of every point).
// The reference grids are MRPT float grids (mrpt::containers::CDynamicGrid<float>), dense over the
// map's extent; the fast scorer's grid is a TiledGrid (tiled_grid.h) with the same cells, holding
// only the tiles the Gaussians touch, so its memory follows the edges, not the bounding box.
// ROS-free.
#pragma once

#include <mrpt/containers/CDynamicGrid.h>

#include <Eigen/Core>
#include <vector>

#include "edgeloc/core/geometry.h"
#include "edgeloc/core/global_map.h"
#include "edgeloc/core/local_map.h"
#include "edgeloc/core/tiled_grid.h"

namespace edgeloc {

using FloatGrid = mrpt::containers::CDynamicGrid<float>;

struct ScoreGridOptions {
  double resolution = 0.01;       ///< eq. 1 grid cell [m] (reference score and display)
  double sigma_global = 0.05;     ///< Gaussian of a map vertical edge [m]
  double sigma_local = 0.05;      ///< Gaussian of a local map point [m]
  double max_score = 10.0;        ///< peak of a Gaussian (thesis: 10)
  double cutoff_sigmas = 4.0;     ///< Gaussians are drawn out to this many sigmas
  double margin = 1.0;            ///< grid margin around the map bounds [m]
  double fast_resolution = 0.01;  ///< cell of the blurred grid of the fast score [m]
  /// Largest building accepted [m]: the longer side of the map's bounding box. A map beyond it
  /// is refused naming the stray coordinate (a typo or a unit error; issue 13).
  double max_building_size = kDefaultMaxBuildingSize;
  /// Throws std::invalid_argument naming the offending field.
  void validate() const;
  /// sqrt(sigma_global^2 + sigma_local^2) [m]
  double combinedSigma() const;
};

/// Axis-aligned bounds (min x, min y, max x, max y) of a map's edges and walls [m]; a unit box
/// around the origin for an empty map.
Eigen::Vector4d mapExtent(const GlobalMap& map);

/// A float grid covering `bounds` (+ margin) with value(c) = sum_i s_i exp(-|c - p_i|^2 / 2
/// sigma^2), the cell value taken at the cell centre.
FloatGrid gaussianGrid(const std::vector<Eigen::Vector2d>& points, const std::vector<float>& scores,
                       double sigma, double resolution, double cutoff_sigmas,
                       const Eigen::Vector4d& bounds, double margin);
/// The same cells and values as gaussianGrid(), stored sparsely (only tiles a Gaussian touches).
TiledGrid tiledGaussianGrid(const std::vector<Eigen::Vector2d>& points,
                            const std::vector<float>& scores, double sigma, double resolution,
                            double cutoff_sigmas, const Eigen::Vector4d& bounds, double margin);
/// A dense copy of a tiled grid (tests and display of small maps).
FloatGrid toDense(const TiledGrid& g);

/// Thesis eq. 1: every map vertical edge contributes a Gaussian of peak max_score.
FloatGrid globalScoreGrid(const GlobalMap& map, const ScoreGridOptions& opt);
/// The mature local map rasterised in base_link with sigma_local and the points' eq. 2 scores
/// (for display; the ROS side converts it to an OccupancyGrid).
FloatGrid localScoreGrid(const std::vector<FloorPoint>& points, const ScoreGridOptions& opt);

/// Reference product match (eq. 6): the local points moved by map_T_base are rasterised into a
/// grid aligned with `global` (same cells) and multiplied with it cell by cell. Returns the
/// normalised value (sum of products divided by what a perfect match of every point gives).
double referenceScore(const FloatGrid& global, const std::vector<FloorPoint>& points,
                      const Pose2& map_T_base, const ScoreGridOptions& opt);

/// Bilinear sample of a float grid at (x, y) [m] (cell values at cell centres; 0 outside).
float sampleBilinear(const FloatGrid& g, double x, double y);

/// The fast score: a global grid blurred with the combined sigma, sampled bilinearly.
class FastScorer {
 public:
  FastScorer() = default;
  FastScorer(const GlobalMap& map, const ScoreGridOptions& opt);

  /// Normalised score 0..1 of the points moved by map_T_base.
  double score(const std::vector<FloorPoint>& points, const Pose2& map_T_base) const;
  /// Per-point blurred value 0..max_score at a map position [m].
  float at(const Eigen::Vector2d& p) const { return grid_.sampleBilinear(p.x(), p.y()); }
  const TiledGrid& grid() const { return grid_; }
  const ScoreGridOptions& options() const { return opt_; }
  bool empty() const { return grid_.sizeX() == 0; }
  std::size_t memoryBytes() const { return grid_.memoryBytes(); }

 private:
  ScoreGridOptions opt_;
  TiledGrid grid_;
};

}  // namespace edgeloc
