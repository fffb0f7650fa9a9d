// Floor plans as occupancy images (issue 16, item 1): the wall faces of a ROS map_server map
// (YAML + PGM/PNG, as map_saver of gmapping, cartographer and slam_toolbox writes them) or of a
// plain plan image with a scale, extracted as segments for map.yaml; and the other way, the walls
// of a map.yaml written as a map_server map. ROS-free (MRPT loads and holds the grid, OpenCV
// finds the boundary; docs/mapping.md).
//
// Conventions (map_server's, which MRPT's loadFromROSMapServerYAML follows for the pixels):
//   - `origin` is the pose of the lower-left corner of the lower-left pixel [m, m, rad];
//   - image rows run top-down: image row 0 is the top (largest y) row of the grid;
//   - cell (i, j) (i to the right, j upwards) covers [origin + i r, origin + (i + 1) r] in x and
//     likewise in y, its centre at origin + (i + 0.5) r (map_server, rviz; amcl uses i r);
//   - a pixel's occupancy is p = (255 - v) / 255 (p = v / 255 with negate): occupied when
//     p > occupied_thresh, free when p < free_thresh, unknown otherwise.
// A wall face is the boundary between free and occupied cells (never a boundary with unknown
// cells: the far side of an exterior wall is not a face), placed on the cell edges between them.
// Walls are written with the solid on their right walking from a to b, as make_map writes them.
#pragma once

#include <mrpt/maps/COccupancyGridMap2D.h>
#include <cstdint>
#include <string>
#include <vector>

#include "edgeloc/core/global_map.h"

namespace edgeloc {

/// A classified occupancy plan: cells row-major from the bottom row (j = 0 is the lowest y).
struct OccupancyPlan {
  static constexpr int8_t kFree = 0, kOccupied = 1, kUnknown = -1;
  int width = 0, height = 0;                         ///< cells
  double resolution = 0.05;                          ///< cell size [m]
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();  ///< lower-left corner of cell (0, 0) [m]
  double yaw = 0.0;           ///< origin yaw [rad] (map_server's third value)
  std::vector<int8_t> cells;  ///< kFree, kOccupied or kUnknown
  std::string source;         ///< the file it came from (for messages)

  int8_t at(int i, int j) const { return cells[static_cast<std::size_t>(j) * width + i]; }
  int8_t& at(int i, int j) { return cells[static_cast<std::size_t>(j) * width + i]; }
  /// The map-frame point of grid coordinates (u, v) [cells] (corner of cell (0, 0) at 0, 0).
  Eigen::Vector2d toMap(double u, double v) const;
  std::size_t count(int8_t value) const;
};

/// How a plain plan image (no map_server YAML) is read and thresholded. For a map_server YAML the
/// YAML's own negate and thresholds are used.
struct PlanImageOptions {
  double resolution = 0.05;                          ///< cell size [m]; required > 0
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();  ///< lower-left corner of the image [m]
  bool negate = false;                               ///< white is occupied (map_server's negate)
  double occupied_thresh = 0.65;  ///< occupancy p above it is occupied, in (0, 1]
  double free_thresh = 0.196;     ///< occupancy p below it is free, in [0, occupied_thresh)
  void validate() const;          ///< throws std::invalid_argument naming the bad field
};

/// The wall-face extraction (extractWallFaces). Defaults suit 0.02-0.05 m plans of buildings.
struct PlanImportOptions {
  /// Occupied blobs with fewer cells than this are dropped first (pixel noise, specks) [cells].
  int despeckle_cells = 4;
  /// Douglas-Peucker tolerance splitting a boundary into straight runs [cells].
  double fit_tolerance_cells = 1.0;
  /// A segment within this angle of the plan's dominant axes (the estimated orientation plus
  /// multiples of 90 deg) is snapped onto them [rad].
  double snap_tolerance = 5.0 * 3.14159265358979323846 / 180.0;
  /// Collinear pieces (same direction and free side) merge when their lines are closer than this
  /// [cells] along the normal and the gap between them is at most merge_gap_cells [cells].
  double merge_offset_cells = 0.75;
  double merge_gap_cells = 1.0;
  /// Segments shorter than this are dropped [m].
  double min_length = 0.10;
  void validate() const;  ///< throws std::invalid_argument naming the bad field
};

/// What extractWallFaces found, for the tools' summaries.
struct PlanImportResult {
  std::vector<MapWall> walls;      ///< solid on the right walking from a to b [m, map frame]
  double dominant_angle = 0.0;     ///< estimated plan orientation, in [-pi/4, pi/4) [rad]
  std::size_t boundary_cells = 0;  ///< free/occupied cell edges on the boundary
  std::size_t raw_segments = 0;    ///< straight runs before snapping and merging
  std::size_t snapped = 0;         ///< segments snapped onto the dominant axes
  std::size_t dropped_short = 0;   ///< segments shorter than min_length dropped
  std::size_t despeckled = 0;      ///< occupied blobs dropped as specks
};

/// Loads a map_server map (YAML + image) with MRPT's loadFromROSMapServerYAML. The YAML is
/// checked first, so a malformed one is refused with std::runtime_error naming the file, the
/// field and what to check (missing image, resolution <= 0, thresholds, an unknown mode, ...).
OccupancyPlan loadMapServerPlan(const std::string& yaml_path);
/// Loads a plain plan image (PGM, PNG, ...) at the given scale: its pixels are read with MRPT's
/// CImage and thresholded as loadFromROSMapServerYAML does (not with loadFromBitmapFile, which
/// quantises them to 8-bit log-odds first).
OccupancyPlan loadPlanImage(const std::string& image_path, const PlanImageOptions& options);
/// Classifies an MRPT grid (cell values: 1 free, 0 occupied): occupied below 1 - occupied_thresh,
/// free above 1 - free_thresh. The grid's own xMin, yMin are taken as origin.
OccupancyPlan planFromGrid(const mrpt::maps::COccupancyGridMap2D& grid, double occupied_thresh,
                           double free_thresh);

/// The wall faces of a plan (docs/mapping.md):
///  1. occupied blobs smaller than despeckle_cells are dropped;
///  2. the contours of the occupied region (OpenCV findContours, pixel centres) are split into
///     straight runs by Douglas-Peucker (on contour indices, so a one-pixel wall traced on both
///     sides stays two runs);
///  3. each run is fitted by least squares to its free/occupied cell edges (the treads facing
///     along the axis nearest its normal), so a face lies on the boundary between the cells,
///     never on a cell centre; parallel levels a cell apart are separated;
///  4. the dominant orientation is estimated (length-weighted median of the runs' angles modulo
///     90 deg); on a grid-aligned plan every face is one row or column of cell edges; faces within
///     snap_tolerance of the axes are snapped to them;
///  5. collinear pieces are merged, faces shorter than min_length dropped.
/// Throws std::runtime_error naming plan.source when the plan has no free/occupied boundary (an
/// empty plan) or no face of min_length.
PlanImportResult extractWallFaces(const OccupancyPlan& plan, const PlanImportOptions& options = {});

/// map_to_plan: how the walls of a map.yaml are drawn as a map_server map.
struct PlanExportOptions {
  double resolution = 0.05;      ///< cell size [m]
  double margin = 0.5;           ///< border around the map's bounds [m]
  double wall_thickness = 0.10;  ///< occupied band drawn behind each face [m]
  /// true: the band lies on the right of a -> b (the solid side, as make_map and plan_to_map
  /// write walls), so its free/occupied boundary is the face itself; false: centred on the face.
  bool solid_on_right = true;
  /// Free space: what the faces see. A ray from every point of a face along its free normal
  /// marks cells free up to this distance or the first occupied cell; the rest is unknown [m].
  double free_band = 30.0;
  void validate() const;  ///< throws std::invalid_argument naming the bad field
};

/// The walls rasterised as a plan (map_server's trinary convention): a cell is occupied when its
/// centre lies in a wall's band. The grid frame is makeWallGrid's (origin a multiple of the
/// resolution). Throws std::invalid_argument for a map without walls.
OccupancyPlan rasterisePlan(const GlobalMap& map, const PlanExportOptions& options = {});
/// The plan as an MRPT grid (free 1, occupied 0, unknown 0.5), e.g. for display.
mrpt::maps::COccupancyGridMap2D planToGrid(const OccupancyPlan& plan);
/// Writes YAML_PATH and the PGM beside it (the YAML's stem + ".pgm"), as map_saver does:
/// occupied 0, free 254, unknown 205; negate 0, occupied_thresh 0.65, free_thresh 0.196, mode
/// trinary; origin [x, y, yaw]. Returns the image path. Throws std::runtime_error on I/O errors.
std::string saveMapServerPlan(const OccupancyPlan& plan, const std::string& yaml_path);

/// How imported wall faces are matched against true ones (compareWalls).
struct WallMatchOptions {
  double max_distance = 0.05;  ///< a face piece within this of a true face covers it [m]
  double max_angle = 5.0 * 3.14159265358979323846 / 180.0;  ///< and within this angle [rad]
  double coverage = 0.9;     ///< a true face is recovered when covered over this fraction
  double min_length = 0.10;  ///< true faces at least this long make the "long" figures [m]
  double step = 0.005;       ///< sampling step along the faces [m]
  void validate() const;     ///< throws std::invalid_argument naming the bad field
};

struct WallMatchResult {
  std::size_t true_faces = 0, recovered = 0;      ///< all true faces
  std::size_t true_long = 0, recovered_long = 0;  ///< true faces >= min_length
  std::size_t imported = 0, spurious = 0;  ///< imported faces; those mostly off every true face
  double max_distance = 0, median_distance = 0;  ///< normal distance, over recovered faces [m]
  std::size_t beyond_2cm = 0;                    ///< recovered faces farther than 0.02 m
  double max_angle = 0;                          ///< angle error, over recovered faces [rad]
  std::vector<std::size_t> missed;               ///< indices of true faces not recovered
  std::vector<std::size_t> spurious_faces;       ///< indices of the spurious imported faces
  std::vector<double> face_distance;  ///< per true face: its distance [m], -1 when missed
  double recall() const { return true_faces ? double(recovered) / true_faces : 1.0; }
  double recallLong() const { return true_long ? double(recovered_long) / true_long : 1.0; }
  double precision() const { return imported ? 1.0 - double(spurious) / imported : 1.0; }
};

/// Matches `imported` faces against `truth` (same orientation convention: solid on the right).
/// A true face's distance is the largest normal distance from its covered points to the
/// nearest covering imported face; its angle error that face's angle to it.
WallMatchResult compareWalls(const std::vector<MapWall>& truth,
                             const std::vector<MapWall>& imported,
                             const WallMatchOptions& options = {});

}  // namespace edgeloc
