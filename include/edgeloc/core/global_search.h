// Global localization from an unknown pose: an exact search over x, y, theta of a region (by
// default the whole map) for the pose that maximises the fast product-match score, by
// multi-resolution branch and bound over precomputed max grids (as Cartographer's
// FastCorrelativeScanMatcher): level d holds, per cell, the maximum of the base grid over the
// 2^d x 2^d cells above it, so a candidate covering 2^d x 2^d translations is bounded by one
// lookup per point. Leaves within a ratio of the best are kept and clustered into distinct
// hypotheses (separated by more than a distance or an angle), which are refined by hill
// climbing; when the two best score alike the result is flagged ambiguous (corridors are
// symmetric). A hypothesis whose matched edges would be seen through a wall is refused.
// The max grids are TiledGrids (tiled_grid.h): only the tiles within reach of an edge exist, so
// memory follows the edges, not the map's bounding box (issue 13). ROS-free.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <memory>
#include <vector>

#include "edgeloc/core/geometry.h"
#include "edgeloc/core/global_map.h"
#include "edgeloc/core/local_map.h"
#include "edgeloc/core/registration.h"
#include "edgeloc/core/tiled_grid.h"

namespace edgeloc {

struct GlobalSearchOptions {
  double resolution = 0.05;               ///< branch-and-bound base cell [m]
  double sigma = 0.08;                    ///< Gaussian of the base grid [m]
  int depth = 6;                          ///< levels above the base (top cell 2^depth cells)
  double angular_step = deg2rad(1.0);     ///< [rad]
  double heading_window = deg2rad(3.0);   ///< +- around each Manhattan heading when given [rad]
  double margin = 0.5;                    ///< map margin searched [m]
  double min_score = 0.25;                ///< normalised score below which nothing is reported
  double candidate_ratio = 0.7;           ///< leaves kept within this ratio of the best
  double ambiguity_ratio = 0.85;          ///< second / best at or above this: ambiguous
  double distinct_distance = 1.0;         ///< hypotheses farther apart are distinct [m]
  double distinct_angle = deg2rad(10.0);  ///< or turned by more than this [rad]
  int max_hypotheses = 6;                 ///< distinct hypotheses refined and reported
  double max_occluded_fraction = 0.5;     ///< matched edges seen through walls, at most
  /// The wide search of a view's look-alikes (search(..., wide = true)), run before the
  /// Localizer commits to a place: leaves within this ratio of the best are kept, (0,
  /// candidate_ratio]. A place short of a few edges of the plan (a map error) scores well below
  /// the best where the plan is complete, and must still be proposed.
  double lookalike_candidate_ratio = 0.4;
  int lookalike_max_hypotheses = 16;  ///< and this many reported, >= max_hypotheses
  /// Throws std::invalid_argument naming the offending field.
  void validate() const;
  /// a and b are one place for the search: within distinct_distance and distinct_angle.
  bool samePlace(const Pose2& a, const Pose2& b) const {
    return (a.translation() - b.translation()).norm() <= distinct_distance &&
           std::abs(angleDiff(a.theta, b.theta)) <= distinct_angle;
  }
};

/// What the search covers: a translation box and angle intervals.
struct SearchRegion {
  double x_min = 0, y_min = 0, x_max = 0, y_max = 0;  ///< robot positions [m]
  std::vector<double> angle_centers;                  ///< [rad]
  double angle_half_width = kPi;                      ///< [rad]; pi = the full circle
  /// The whole map, all headings.
  static SearchRegion wholeMap(const GlobalMap& map, double margin);
  /// The whole map at the four Manhattan headings of a heading observation: heading_map (the
  /// observation plus the map axis offset) + k pi/2, each +- half_width.
  static SearchRegion wholeMapWithHeading(const GlobalMap& map, double margin, double heading_map,
                                          double half_width);
  /// A box of half-width `radius` around `center`, all headings or +- half_width around theta.
  static SearchRegion around(const Pose2& center, double radius, double half_width);
};

struct Hypothesis {
  Pose2 pose;
  double score = 0.0;  ///< normalised fast score after refinement
};

struct GlobalSearchResult {
  bool found = false;
  Pose2 pose;
  double score = 0.0;
  bool ambiguous = false;
  std::vector<Hypothesis> hypotheses;  ///< distinct, best first
  std::int64_t nodes = 0;              ///< bound evaluations
  std::int64_t leaves = 0;
};

class GlobalSearcher {
 public:
  /// `refiner` (optional) hill-climbs each hypothesis on the fine grid.
  GlobalSearcher(std::shared_ptr<const GlobalMap> map, std::shared_ptr<const Registrar> refiner,
                 const GlobalSearchOptions& opt = GlobalSearchOptions());

  /// wide: the look-alike search (lookalike_candidate_ratio, lookalike_max_hypotheses).
  GlobalSearchResult search(const std::vector<FloorPoint>& points, const SearchRegion& region,
                            bool wide = false) const;
  /// The branch-and-bound score of a pose (base grid, nearest cell), for tests.
  double leafScore(const std::vector<FloorPoint>& points, const Pose2& pose) const;
  /// Fraction of the well-matched points whose sight line from the robot crosses a wall.
  double occludedFraction(const std::vector<FloorPoint>& points, const Pose2& pose) const;
  const GlobalSearchOptions& options() const { return opt_; }
  std::size_t memoryBytes() const;
  /// Max grid `level`, cell (i, j) (0 outside [-pad, w) x [-pad, h)), and the base grid's size
  /// and padding: for the equivalence test with the dense grids.
  float maxGridValue(int level, int i, int j) const;
  int baseWidth() const { return w_; }
  int baseHeight() const { return h_; }
  int padding() const { return pad_; }

 private:
  float lookup(int level, int i, int j) const;
  std::shared_ptr<const GlobalMap> map_;
  std::shared_ptr<const Registrar> refiner_;
  GlobalSearchOptions opt_;
  double x0_ = 0, y0_ = 0;  ///< corner of cell (0, 0) [m]
  int w_ = 0, h_ = 0, pad_ = 0;
  double max_value_ = 10.0;
  /// Level d, cell (i, j) for i, j in [-pad, w) x [-pad, h): max of the base over
  /// [i, i + 2^d) x [j, j + 2^d); absent tiles are 0.
  std::vector<TiledGrid> levels_;
};

}  // namespace edgeloc
