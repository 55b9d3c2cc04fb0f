#pragma once

// The static structures of a road as RadarModel's clutter segments.

#include <vector>

#include "radcam/core/road.h"
#include "radcam/radar_model/radar_model.h"

namespace radcam::radar {

// The guardrails of the road in world x, y: the outer barriers at VergeOuterEdgeOffset of each
// carriageway (when spec().outer_barriers) and the median barrier on the reference line, lateral 0
// (when spec().median_barrier), as chords between reference-line stations at most max_spacing_m
// apart (metres, > 0; throws radcam::Error otherwise).
std::vector<Segment2d> BarrierSegments(const RoadGeometry& road, double max_spacing_m = 5.0);

}  // namespace radcam::radar
