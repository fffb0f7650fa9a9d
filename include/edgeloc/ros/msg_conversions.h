// The one seam between the core's local-map types (edgeloc/core/local_map.h) and the package's
// messages. Every function here has a round-trip test in test/ros/msg_conversions_test.cpp.
#pragma once

#include <edgeloc/EdgePoint.h>
#include <edgeloc/FieldOfView.h>
#include <edgeloc/HeadingObservation.h>
#include <edgeloc/LocalEdgeMap.h>
#include <edgeloc/MatureLocalMap.h>
#include <edgeloc/WallLine.h>

#include "edgeloc/core/local_map.h"

namespace edgeloc {
namespace ros_conv {

edgeloc::EdgePoint toMsg(const FloorPoint& p);
FloorPoint fromMsg(const edgeloc::EdgePoint& m);

edgeloc::FieldOfView toMsg(const ViewCone& v);
ViewCone fromMsg(const edgeloc::FieldOfView& m);

/// stamp and frame go into the header; the core keeps the stamp only.
edgeloc::WallLine toMsg(const WallSegment& w);
WallSegment fromMsg(const edgeloc::WallLine& m);

edgeloc::LocalEdgeMap toMsg(const LocalMap& m, const std::string& frame_id);
LocalMap fromMsg(const edgeloc::LocalEdgeMap& m);

edgeloc::HeadingObservation toMsg(const HeadingObs& h, const std::string& frame_id);
HeadingObs fromMsg(const edgeloc::HeadingObservation& m);

edgeloc::MatureLocalMap toMsg(const MatureMap& m, const std::string& frame_id);
MatureMap fromMsg(const edgeloc::MatureLocalMap& m);

}  // namespace ros_conv
}  // namespace edgeloc
