#pragma once

// A 2D traffic radar measures range and azimuth, not elevation. radcam's own 2D radar reports
// the point at that range and azimuth on the plane its reflections lie in; nuScenes (and radcam
// with zero_z) stores z = 0 in the radar frame instead. Lowered or projected from the radar's
// own height such a detection lands metres from its vehicle, so whoever needs it in 3D (a
// network trained on the plane's points, the refinement) puts it back on a plane from the
// radar's pose over the road (world z = 0).

#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace radcam {

// The elevation, radians, at which the ray of slant range `range_m` and azimuth `azimuth_rad`
// (radar frame) from a radar at T_world_radar meets the plane height_m above the road: of the
// two, the one nearest the radar's boresight plane with |elevation| <= 90 degrees. Out of reach
// (*reachable false, if given): the ray's closest approach to the plane. 0 for a zero range.
double PlaneElevation(const Eigen::Isometry3d& T_world_radar, double height_m, double range_m,
                      double azimuth_rad, bool* reachable = nullptr);

// Whether a frame's detections are a flat radar's: at least one, every z exactly 0.
bool AllFlat(const std::vector<Eigen::Vector3d>& points_radar);

// A flat detection (x, y from the slant range and azimuth, z = 0) at its range and azimuth on the
// plane height_m above the road, radar frame, metres.
Eigen::Vector3d OnPlane(const Eigen::Vector3d& flat, const Eigen::Isometry3d& T_world_radar,
                        double height_m);
std::vector<Eigen::Vector3d> OnPlane(const std::vector<Eigen::Vector3d>& flat,
                                     const Eigen::Isometry3d& T_world_radar, double height_m);

}  // namespace radcam
