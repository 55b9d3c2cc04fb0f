#include "radcam/radar_model/barriers.h"

#include <cmath>
#include <cstdio>
#include <string>

#include "radcam/core/error.h"

namespace radcam::radar {

std::vector<Segment2d> BarrierSegments(const RoadGeometry& road, double max_spacing_m) {
  if (!(max_spacing_m > 0) || !std::isfinite(max_spacing_m)) {
    char value[32];
    std::snprintf(value, sizeof(value), "%.10g", max_spacing_m);
    throw Error(std::string("radar barrier max_spacing_m must be > 0 metres, got ") + value);
  }
  std::vector<double> laterals;
  if (road.spec().outer_barriers) {
    laterals.push_back(road.VergeOuterEdgeOffset(Carriageway::kForward));
    laterals.push_back(road.VergeOuterEdgeOffset(Carriageway::kBackward));
  }
  if (road.spec().median_barrier) laterals.push_back(0.0);
  const std::vector<double> stations = road.SampleStations(max_spacing_m);
  std::vector<Segment2d> segments;
  for (const double lateral : laterals) {
    for (std::size_t i = 1; i < stations.size(); ++i) {
      segments.emplace_back(road.PointAt(stations[i - 1], lateral),
                            road.PointAt(stations[i], lateral));
    }
  }
  return segments;
}

}  // namespace radcam::radar
