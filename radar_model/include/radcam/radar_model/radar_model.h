#pragma once

// A statistical object-level traffic radar (docs/radar-model.md): field of view, detection
// probability from range and radar cross-section, occlusion, measurement noise, resolution
// merging, several detections on long vehicles, and clutter. It takes a WorldState, never a
// simulator handle, and draws every random number from the Rng it is given.

#include <cstdint>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "radcam/core/random.h"
#include "radcam/core/roadside.h"
#include "radcam/core/world_state.h"
#include "radcam/radar_model/radar_options.h"

namespace radcam::radar {

struct Detection {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();    // radar frame, metres
  Eigen::Vector2d velocity_mps = Eigen::Vector2d::Zero();  // vx, vy in the radar frame, m/s
  double radial_velocity_mps = 0.0;  // range rate, m/s (negative when approaching)
  double rcs_dbsm = 0.0;             // radar cross-section, dBsm (10 log10 of m^2)
  std::uint32_t vehicle_id = 0;      // Vehicle::id that caused it; 0 = clutter (ground truth)
  int dynamic_property = -1;         // RadarOptions::dynamic_property's code; -1: not reported

  double RangeM() const { return position_m.norm(); }
  double AzimuthDeg() const;  // atan2(y, x), degrees, positive to the left
};

// A static line segment in world coordinates (x, y, metres), e.g. a guardrail.
using Segment2d = std::pair<Eigen::Vector2d, Eigen::Vector2d>;

// A roadside structure as a scan sees it: a box that reflects, occludes and is occluded like a
// parked vehicle of its size, with the object's own RCS per scattering centre.
struct RoadsideTarget {
  Vehicle box;  // speed 0; the id only numbers it, detections on it report vehicle_id 0
  double rcs_dbsm = 0;
};

class RadarModel {
 public:
  // T_world_radar maps radar-frame points into the world (x east, y north, z up, road at z = 0).
  // static_segments_world are where part of the clutter appears. Throws radcam::Error for invalid
  // options, a pose that is not rigid, or a non-finite segment.
  RadarModel(const RadarOptions& options, const Eigen::Isometry3d& T_world_radar,
             std::vector<Segment2d> static_segments_world = {});

  // One scan of the world, sorted by range (then azimuth): the order says nothing about which
  // detections are clutter. Throws radcam::Error for a vehicle with id 0 (reserved for clutter).
  std::vector<Detection> Scan(const WorldState& world, Rng& rng) const;
  std::vector<Detection> Scan(const WorldState& world, std::uint64_t seed) const {
    Rng rng(seed);
    return Scan(world, rng);
  }

  // The configured curve: probability that a reflector whose RCS in this scan is rcs_m2 at slant
  // range range_m is detected, without occlusion; 0 outside [min_range_m, max_range_m]. With
  // scan sectors (RadarOptions::scans) at that azimuth (radar frame, radians; 0: the boresight),
  // the reach of the longest sector holding it in place of max_range_m, and 0 outside them all.
  double DetectionProbability(double range_m, double rcs_m2, double azimuth_rad = 0) const;
  // Slant range (metres) to which the radar sees at this azimuth (radians): max_range_m within
  // the field of view, or the longest scan sector's holding it; 0 outside the field of view.
  double ReachM(double azimuth_rad) const;
  // The same averaged over the class's RCS distribution and the scan-to-scan fluctuation (all
  // normal in dB, so the average is again a normal CDF), for one scattering centre.
  double MeanDetectionProbability(double range_m, VehicleClass vehicle_class) const;
  // Number of scattering centres (candidate detections) of a vehicle of this length.
  int ScatteringCentres(double length_m) const;

  // Moves the radar (a rig on a vehicle): its pose and its velocity in the world, m/s. Range
  // rates are then relative to it; the reported vx, vy stay the targets' own (motion
  // compensated, as nuScenes' vx_comp, vy_comp). Throws radcam::Error for a pose that is not
  // rigid or a non-finite velocity.
  void SetPose(const Eigen::Isometry3d& T_world_radar,
               const Eigen::Vector3d& velocity_world_mps = Eigen::Vector3d::Zero());

  // The street lights, signs and buildings that reflect beside the vehicles of every scan
  // (core/roadside.h): their detections report vehicle_id 0, like clutter, since they are not
  // vehicles of the ground truth. Replaces any set before.
  void SetRoadside(const std::vector<RoadsideObject>& objects);

  const RadarOptions& options() const { return options_; }
  const Eigen::Isometry3d& T_world_radar() const { return T_world_radar_; }

 private:
  struct Piece {  // a piece of a static segment inside the field of view, world x y
    Eigen::Vector2d a, b;
    double cumulative_length_m;  // including this piece
  };

  bool InFieldOfView(const Eigen::Vector3d& p_radar) const;
  // Elevation (radians) of the point at this range and azimuth on the reflection plane; where the
  // plane is out of reach, that of the ray's closest approach, and *reachable (if given) false.
  double PlaneElevation(double range_m, double azimuth_rad, bool* reachable = nullptr) const;
  // The radar-frame point at measured range and azimuth (and, in 3D, elevation) as reported.
  Eigen::Vector3d PointFromPolar(double range_m, double azimuth_rad, double elevation_rad) const;
  Detection MakeClutter(Rng& rng) const;

  RadarOptions options_;
  std::vector<Segment2d> static_segments_world_;
  Eigen::Vector3d velocity_world_mps_ = Eigen::Vector3d::Zero();
  Eigen::Isometry3d T_world_radar_;
  Eigen::Isometry3d T_radar_world_;
  std::vector<Piece> static_pieces_;
  std::vector<RoadsideTarget> roadside_;
  double snr_offset_db_ = 0.0;
};

}  // namespace radcam::radar
