// Builds the simulator's 3D scene (scene.h) from a site's World (core/world.h): textured wall
// faces split at openings, door panels recessed in their openings, reveals, door frame trims,
// baseboards, a tiled floor, a panelled ceiling with light strips, mapped and unmapped objects
// (bookshelves with shelves and books, chairs and tables with legs). Lighting from the light strips
// is baked into the textures. ROS-free.
#pragma once

#include <cstdint>

#include "edgeloc/core/world.h"
#include "edgeloc/sim/scene.h"

namespace edgeloc {
namespace sim {

struct WorldSceneOptions {
  double texels_per_metre = 64.0;  ///< texture resolution [1/m]
  double max_quad_length = 3.0;    ///< long faces are split into pieces of at most this [m]
  double ambient = 0.35;           ///< light that reaches every surface (relative)
  double light_gain = 0.27;        ///< point-light intensity per metre of light strip
  double light_spacing = 0.6;    ///< light strips are sampled into point lights this far apart [m]
  double exposure = 1.0;         ///< overall brightness of the baked shading
  uint64_t seed = 1;             ///< texture seed
  bool include_unmapped = true;  ///< draw World::unmapped (furniture that is not on the plan)
  /// Throws std::invalid_argument naming the field.
  void validate() const;
};

/// Mean albedo of a surface (luminance of its colour) [0..1].
double surfaceGray(const Surface& s);

Scene buildWorldScene(const World& world, const WorldSceneOptions& opt = WorldSceneOptions());

}  // namespace sim
}  // namespace edgeloc
