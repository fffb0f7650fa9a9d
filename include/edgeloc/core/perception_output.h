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
/// The debug image of the EdgeStereo nodelet and of edge_stereo_pair (bgr8): the left image with
/// the three edge groups (vertical red, along green, across blue), the matched vertical edges
/// (yellow, thick) labelled with their depth, and the heading or the reason there is none.
cv::Mat drawEdgeStereoDebug(const cv::Mat& left_mono8, const EdgeStereoResult& r);

}  // namespace edgeloc
