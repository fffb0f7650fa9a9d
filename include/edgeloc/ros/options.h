// The parameter keys of each core component, read by the nodelets (from the parameter server)
// and by the offline runner localize_bag (from launch/params/*.yaml) with one function each, so
// both run with the same configuration. Keys and defaults are documented in launch/params/.
#pragma once

#include "edgeloc/core/edge_stereo.h"
#include "edgeloc/core/fusion.h"
#include "edgeloc/core/localizer.h"
#include "edgeloc/core/mapper.h"
#include "edgeloc/ros/param_reader.h"

namespace edgeloc {

/// Reads and validates (throws std::invalid_argument naming the parameter). Keys that are not
/// set keep their value in `start` (the defaults, or the running options for live tuning).
EdgeStereoOptions loadEdgeStereoOptions(ParamReader& p, const EdgeStereoOptions& start = {});
MapFuserOptions loadMapFuserOptions(ParamReader& p, const MapFuserOptions& start = {});
LocalizerOptions loadLocalizerOptions(ParamReader& p, const LocalizerOptions& start = {});
/// launch/params/mapping.yaml (build_map; issue 16).
MapperOptions loadMapperOptions(ParamReader& p, const MapperOptions& start = {});

/// Keys in the same files that only the ROS shells read (frames, queues, tf timing): the
/// offline runner marks them as known.
void allowRosKeys(ParamReader& p);

}  // namespace edgeloc
