// From the perception result (edge_stereo.h) to the map-side types (local_map.h): the local
// edge map and the heading observation that MapFusion and Localization consume. ROS-free.
#pragma once

#include "edgeloc/core/edge_stereo.h"
#include "edgeloc/core/local_map.h"

namespace edgeloc {

/// The heading estimate of one image, stamped.
HeadingObs toHeadingObs(const HeadingEstimate& h, double stamp);
/// The floor points of one stereo pair as a local map (one observation each).
LocalMap toLocalMap(const EdgeStereoResult& r, double stamp);

}  // namespace edgeloc
