// The world model of a site: one building floor described in metres (maps/<site>/world.yaml, format
// in maps/README.md). It is the single source of truth for the simulator's 3D scene and for the
// localizer's 2D global map (deriveGlobalMap). ROS-free.
//
// Frames and conventions: the world frame is the map frame (REP-103: x, y on the floor, z up,
// metres, radians). Colours are linear RGB in [0, 1].
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "edgeloc/core/global_map.h"

namespace edgeloc {

/// How a surface looks: a named texture (see knownTextureNames()), a plain colour, or a texture
/// tinted by a colour. `rgb` is always set: the named texture's base colour unless a colour was
/// given in the file.
struct Surface {
  std::string texture;                                   ///< "" for a plain colour
  Eigen::Vector3d rgb = Eigen::Vector3d(0.8, 0.8, 0.8);  ///< [0, 1]
};

/// Texture names a world file may use: plaster, paint, wood, dark_wood, concrete, tiles, carpet,
/// metal, glass, cork, brick, laminate, marble, fabric, paper.
const std::vector<std::string>& knownTextureNames();
/// Base colour of a known texture; throws std::invalid_argument for an unknown name.
Eigen::Vector3d textureBaseColor(const std::string& name);

/// Which face(s) of a wall can be seen (and so give vertical edges and wall faces in the map).
/// Left is the side to the left when walking from `from` to `to`.
enum class WallSide { kBoth, kLeft, kRight, kNone };

/// An opening in a wall (door or passage). Positions are measured along the wall's centre line
/// from `from`. The door frame is a trim of `frame_width` x `frame_depth` on each side of the
/// clear opening, on every visible face, standing proud of the face by `frame_depth`.
struct WallOpening {
  double at = 0.0;               ///< distance from `from` to the start of the clear opening [m]
  double width = 0.9;            ///< clear width [m]
  double height = 2.0;           ///< clear height [m]
  double frame_width = 0.06;     ///< width of the frame trim on each side [m]; 0 = no frame
  double frame_depth = 0.02;     ///< how far the trim stands proud of the wall face [m]
  bool door = true;              ///< true: closed door panel in the opening; false: open passage
  double door_thickness = 0.04;  ///< panel thickness [m] (door only)
  double door_recess = 0.03;     ///< depth of the panel's face behind the wall's left face [m]
  Surface frame_surface;         ///< frame trim
  Surface door_surface;          ///< door panel
  /// A see-through glass pane instead of an opaque panel (door only; the `glass` key): what is
  /// behind shows through, scaled by `glass_transmission`, plus `glass_reflection` x the pane's
  /// own lit surface. Off (the default): the panel is opaque, as before issue 14.
  bool glass = false;
  double glass_transmission = 0.8;  ///< in [0, 1]
  double glass_reflection = 0.1;    ///< in [0, 1]
  /// Start and end of the frame along the wall [m]: at - frame_width, at + width + frame_width.
  double frameStart() const { return at - frame_width; }
  double frameEnd() const { return at + width + frame_width; }
};

/// A straight wall: a slab of `thickness` centred on the segment from-to, `height` tall. Where an
/// end touches another wall (its end or its side), the slab is extended by half that wall's
/// thickness so joined walls close their corners.
struct Wall {
  Eigen::Vector2d from = Eigen::Vector2d::Zero();  ///< [m]
  Eigen::Vector2d to = Eigen::Vector2d::Zero();    ///< [m]
  double thickness = 0.12;                         ///< [m]
  double height = 2.8;                             ///< [m]; default: ceiling height
  WallSide visible = WallSide::kBoth;
  bool baseboard = true;  ///< a baseboard (World::baseboard) runs along the visible faces
  Surface surface;
  std::vector<WallOpening> openings;  ///< sorted by `at`, not overlapping (frames included)

  double length() const { return (to - from).norm(); }
  /// Unit direction from -> to.
  Eigen::Vector2d direction() const { return (to - from).normalized(); }
  /// Unit normal pointing to the left side.
  Eigen::Vector2d leftNormal() const {
    const Eigen::Vector2d d = direction();
    return Eigen::Vector2d(-d.y(), d.x());
  }
  bool leftVisible() const { return visible == WallSide::kBoth || visible == WallSide::kLeft; }
  bool rightVisible() const { return visible == WallSide::kBoth || visible == WallSide::kRight; }
  /// Across-wall extent [o0, o1] of a closed door panel, as offsets along leftNormal() from the
  /// centre line [m] (o0 < o1). The panel's face is door_recess behind the visible face: behind
  /// the left face when only it is visible, behind the right face when only it is, and behind
  /// both faces (the panel fills the middle) when both are.
  Eigen::Vector2d doorPanelOffsets(const WallOpening& o) const {
    const double h = thickness / 2.0;
    if (visible == WallSide::kBoth) return Eigen::Vector2d(-h + o.door_recess, h - o.door_recess);
    if (leftVisible() || !rightVisible())
      return Eigen::Vector2d(h - o.door_recess - o.door_thickness, h - o.door_recess);
    return Eigen::Vector2d(-h + o.door_recess, -h + o.door_recess + o.door_thickness);
  }
};

/// Kinds of box-shaped objects. Mapped objects (World::objects) are part of the building plan;
/// unmapped ones (World::unmapped) are only in the 3D world.
enum class BoxKind { kPillar, kShelf, kCabinet, kNoticeBoard, kBookshelf, kChair, kTable, kBox };
const char* toString(BoxKind k);

/// A box standing on (or, with z > 0, hanging above) the floor.
struct Box {
  BoxKind kind = BoxKind::kBox;
  Eigen::Vector2d center = Eigen::Vector2d::Zero();  ///< footprint centre [m]
  Eigen::Vector2d size = Eigen::Vector2d(0.5, 0.5);  ///< footprint size along its own x, y [m]
  double yaw = 0.0;                                  ///< [rad]
  double z = 0.0;                                    ///< height of the bottom above floor [m]
  double height = 1.0;                               ///< [m]
  Surface surface;
  /// The four footprint corners [m], counter-clockwise.
  std::vector<Eigen::Vector2d> corners() const;
};

/// A ceiling light strip (a bright rectangle on the ceiling) from-to, `width` wide.
struct LightStrip {
  Eigen::Vector2d from = Eigen::Vector2d::Zero();  ///< [m]
  Eigen::Vector2d to = Eigen::Vector2d::Zero();    ///< [m]
  double width = 0.2;                              ///< [m]
  double intensity = 1.0;                          ///< relative brightness [0, 1]
};

/// Floor tiling: a checkerboard of tiles of two colours starting at `origin`: tile_size x
/// tile_size_y rectangles whose first side runs at `angle` from the world's x axis.
struct Floor {
  double tile_size = 0.3;                            ///< [m]; 0 = plain floor of colour a
  double tile_size_y = 0.0;                          ///< [m]; 0 = square tiles (tile_size)
  double angle = 0.0;                                ///< rotation of the tiling [rad]
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();  ///< a tile corner [m]
  double tileSizeY() const { return tile_size_y > 0.0 ? tile_size_y : tile_size; }
  Surface a;
  Surface b;
};

struct Ceiling {
  double height = 2.8;  ///< [m]
  Surface surface;
};

/// A region with its own ceiling height (an atrium, a lower corridor): an axis-aligned rectangle
/// [min, max] on the floor. Where regions overlap, the later one in the list wins.
struct CeilingRegion {
  Eigen::Vector2d min = Eigen::Vector2d::Zero();  ///< [m]
  Eigen::Vector2d max = Eigen::Vector2d::Zero();  ///< [m]
  double height = 2.8;                            ///< [m]
  bool contains(const Eigen::Vector2d& p) const {
    return p.x() >= min.x() && p.x() <= max.x() && p.y() >= min.y() && p.y() <= max.y();
  }
};

/// Brick with mortar joints (`materials.brick`): courses of `brick_height` + `joint`, head
/// joints every `brick_length` + `joint`, staggered by half a brick from course to course
/// (stretcher bond), counted from the floor.
struct BrickMaterial {
  double brick_length = 0.215;  ///< [m] (a metric brick: 215 x 102.5 x 65 mm)
  double brick_height = 0.065;  ///< [m]
  double joint = 0.010;         ///< mortar joint width [m]
  Eigen::Vector3d mortar = Eigen::Vector3d(0.66, 0.64, 0.60);  ///< mortar colour
};

/// Marble with veins (`materials.marble`): thin dark lines meandering by a turbulence function.
struct MarbleMaterial {
  double vein_spacing = 0.25;  ///< mean distance between veins [m]
  double vein_width = 0.004;   ///< [m]
  double vein_depth = 0.45;    ///< how much darker a vein's core is, relative, in (0, 1]
  double turbulence = 1.2;     ///< meander amplitude, in vein spacings, >= 0
};

/// Optional materials (issue 14). Without them brick and marble are the concrete noise pattern in
/// their colour, as before (so existing worlds render unchanged).
struct Materials {
  bool brick_enabled = false;
  BrickMaterial brick;
  bool marble_enabled = false;
  MarbleMaterial marble;
};

struct Baseboard {
  double height = 0.1;  ///< [m]; 0 = none
  double depth = 0.01;  ///< how far it stands proud of the wall face [m]
  Surface surface;
};

struct World {
  std::string name;         ///< site name (e.g. "mmw4f")
  std::string source_path;  ///< the file it was loaded from, "" if built in code
  Floor floor;
  Ceiling ceiling;
  std::vector<CeilingRegion> ceiling_regions;  ///< local ceiling heights (default: ceiling.height)
  Materials materials;
  Baseboard baseboard;
  std::vector<Wall> walls;
  std::vector<Box> objects;   ///< mapped: pillars, shelves, cabinets, notice boards
  std::vector<Box> unmapped;  ///< in the 3D world but not on the building plan
  std::vector<LightStrip> lights;

  /// Axis-aligned bounds of walls and objects (min x, min y, max x, max y) [m].
  Eigen::Vector4d bounds() const;
  /// The ceiling height over a floor point: the last ceiling region containing it, else
  /// ceiling.height [m].
  double ceilingHeightAt(const Eigen::Vector2d& p) const;
  /// The default height of a wall: the highest ceiling over its slab's footprint (sampled every
  /// 5 cm along both faces and the centre line), so its top meets every ceiling it runs under [m].
  double defaultWallHeight(const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                           double thickness) const;
  /// Checks the consistency rules of the loader (sizes, openings inside their wall and not
  /// overlapping, finite numbers); throws std::runtime_error naming the key (e.g.
  /// "walls[3].openings[1].width") and what is wrong.
  void validate() const;
};

/// Loads and validates maps/<site>/world.yaml. A malformed or inconsistent file (missing keys,
/// negative sizes, openings outside the wall or overlapping, unknown texture names or keys,
/// non-finite numbers, a duplicate key, a building larger than max_building_size [m] in x or y)
/// throws std::runtime_error whose message names the file, the key with its index and what is
/// wrong; nothing is half-loaded.
World loadWorldYaml(const std::string& path, double max_building_size = kDefaultMaxBuildingSize);
/// Parses a world from YAML text; `source_name` is used in messages.
World parseWorldYaml(const std::string& text, const std::string& source_name,
                     double max_building_size = kDefaultMaxBuildingSize);

/// Options of the global-map derivation.
struct GlobalMapOptions {
  /// Corners closer than this are merged into one edge (convex corners win) [m].
  double merge_distance = 0.04;
  /// A ring vertex is a vertical edge when the boundary turns by more than this [rad].
  double min_corner_angle = 0.35;
  void validate() const;  ///< throws std::invalid_argument naming the bad field
};

/// Derives the thesis' 2D global map from a world: the footprints of walls (split at their
/// openings), door frame trims on visible faces, closed door panels and mapped objects are
/// united; every corner of that outline on a visible face becomes a vertical edge (so edges lie on
/// the visible wall face, door frames at face + frame depth), and every outline segment on a
/// visible face becomes a wall. Unmapped objects are skipped.
GlobalMap deriveGlobalMap(const World& world, const GlobalMapOptions& options = {});

/// How a surveyed building plan differs from the building.
struct SurveyPerturbation {
  double noise_sigma = 0.0;       ///< Gaussian noise on every edge and wall end, per axis [m]
  double missing_fraction = 0.0;  ///< fraction of edges dropped, in [0, 1)
  double extra_fraction = 0.0;    ///< extra edges (not in the world) added on wall faces, >= 0
  std::uint32_t seed = 1;
  void validate() const;  ///< throws std::invalid_argument naming the bad field
};

/// Perturbs a global map as a survey would: round(missing_fraction * N) edges removed,
/// round(extra_fraction * N) spurious edges (source "extra") placed at random on wall segments,
/// and noise on the rest. Wall ends that coincide stay coincident. Deterministic for a seed.
GlobalMap perturbGlobalMap(const GlobalMap& map, const SurveyPerturbation& p);

}  // namespace edgeloc
