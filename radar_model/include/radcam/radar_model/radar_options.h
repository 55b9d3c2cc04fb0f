#pragma once

// Every parameter of the statistical traffic radar (docs/radar-model.md), with its unit and its
// default; where a default comes from is said in that document (docs/sensors.md, or an
// assumption). Per-class arrays are indexed by radcam::VehicleClass
// (car, van, truck, truck_trailer, bus).

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "radcam/core/validator.h"
#include "radcam/core/world_state.h"

namespace radcam::radar {

// Radar cross-section of one vehicle class: log-normal in square metres, i.e. normal in dBsm.
struct RcsDistribution {
  double mean_dbsm = 10.0;  // class mean, dBsm (10 log10 of m^2)
  double sigma_dbsm = 2.0;  // spread between vehicles of the class, dB (fixed per vehicle)

  template <class A>
  void Serialize(A* a) {
    a->Visit("mean_dbsm", &mean_dbsm);
    a->Visit("sigma_dbsm", &sigma_dbsm);
  }
};

// Per-class arrays appear in config files as maps by class name (car: ..., bus: ...).
template <class T>
struct PerClass {
  std::array<T, kNumVehicleClasses>* values;
  template <class A>
  void Serialize(A* a) {
    for (int c = 0; c < kNumVehicleClasses; ++c) {
      a->Visit(std::string(ToString(static_cast<VehicleClass>(c))).c_str(), &(*values)[c]);
    }
  }
};

// One scan of a radar that interleaves several (Continental's ARS408: a far scan to 250 m within
// +-9 deg, a near scan to 70 m within +-45 deg and to 20 m within +-60 deg): a sector of the
// field of view with its own reach. Its Pd follows the same law as the radar's, with this range
// in place of max_range_m.
struct ScanSector {
  double max_range_m = 70.0;      // slant range, metres; <= the radar's max_range_m
  double azimuth_fov_deg = 90.0;  // full width, degrees; <= the radar's azimuth_fov_deg

  template <class A>
  void Serialize(A* a) {
    a->Visit("max_range_m", &max_range_m);
    a->Visit("azimuth_fov_deg", &azimuth_fov_deg);
  }
};

struct RadarOptions {
  // --- Field of view (radar frame: x along the boresight, y left, z up) ---
  double min_range_m = 0.5;       // slant range from the radar origin, metres
  double max_range_m = 200.0;     // slant range, metres; Pd drops to 0 beyond it
  double azimuth_fov_deg = 32.0;  // full width, degrees, symmetric about the boresight (+-16)
  // Empty: one scan, max_range_m within azimuth_fov_deg. Otherwise the field of view is the
  // union of these sectors (max_range_m and azimuth_fov_deg then bound them all), and a
  // reflector is seen by the sector of longest reach that holds its azimuth.
  std::vector<ScanSector> scans;

  // --- Output geometry ---
  // false: a 2D traffic radar (range and azimuth only); the reported z is that of the point at
  // the measured range and azimuth lying reflection_height_m above the road (world z = 0).
  // true: the elevation is measured too, with elevation_sigma_deg noise.
  bool output_3d = false;
  // 2D only: report z = 0 in the radar frame (as nuScenes stores its ARS408 detections: x, y
  // from range and azimuth) instead of the reflection plane's height.
  bool zero_z = false;
  double reflection_height_m = 0.5;  // height of the scattering centres above the road, metres

  // --- Measurement noise (applied in polar coordinates) ---
  double range_sigma_m = 0.25;             // metres
  double azimuth_sigma_deg = 0.3;          // degrees
  double elevation_sigma_deg = 1.0;        // degrees, 3D output only
  double velocity_sigma_mps = 0.1;         // on each of vx, vy (radar frame), metres per second
  double radial_velocity_sigma_mps = 0.1;  // on the range rate, metres per second

  // --- Resolution: returns closer than both of these merge into one detection (0 disables) ---
  double range_resolution_m = 0.6;      // metres (c / 2B for the 250 MHz 24 GHz ISM band)
  double azimuth_resolution_deg = 2.0;  // degrees

  // --- Detection probability ---
  // Reflectors slower than this radially (absolute range rate) are not reported, m/s.
  double min_radial_speed_mps = 0.1;
  // SNR margin (dB) = 10 log10(rcs / reference_rcs_m2) - 40 log10(range / max_range_m) + offset,
  // detected when margin + N(0, detection_noise_sigma_db) > 0; the offset makes
  // Pd(max_range_m, reference_rcs_m2) = pd_at_max_range.
  double reference_rcs_m2 = 10.0;         // square metres
  double pd_at_max_range = 0.5;           // probability in (0, 1)
  double detection_noise_sigma_db = 3.0;  // dB, > 0

  // --- Radar cross-section ---
  // Per class (car, van, truck, truck_trailer, bus): the vehicle's mean RCS is fixed for the
  // vehicle (drawn from its id and vehicle_rcs_seed); each scan adds rcs_fluctuation_sigma_db.
  std::array<RcsDistribution, kNumVehicleClasses> rcs_by_class = {{
      {10.0, 2.0},  // car
      {13.0, 2.0},  // van
      {17.0, 2.0},  // truck
      {20.0, 2.0},  // truck_trailer
      {18.0, 2.0},  // bus
  }};
  double rcs_fluctuation_sigma_db = 3.0;  // scan-to-scan, per scattering centre, dB
  std::uint64_t vehicle_rcs_seed = 0;     // seed of the per-vehicle RCS offsets

  // --- Where the reflection lies ---
  // Scatter of a scattering centre along the vehicle's visible outline, metres, per class.
  std::array<double, kNumVehicleClasses> scatter_sigma_m = {{0.3, 0.4, 0.6, 0.8, 0.6}};

  // --- Multi-detections: scattering centres per vehicle ---
  // A vehicle of length L has 1 + floor((L - single_detection_length_m) /
  // multi_detection_spacing_m) scattering centres (at least 1, at most max_detections_per_vehicle)
  // along its visible side.
  double single_detection_length_m = 6.0;  // metres
  double multi_detection_spacing_m = 4.0;  // metres
  int max_detections_per_vehicle = 4;

  // --- Occlusion ---
  bool occlusion = true;  // shadowing by nearer vehicles reduces Pd by the covered azimuth fraction
  // A nearer vehicle only shadows when its roof is above the line of sight to the middle of the
  // farther vehicle's height (a radar on a gantry sees over cars).
  bool occlusion_uses_height = true;

  // --- False positives (clutter) ---
  double clutter_mean_per_scan = 2.0;              // Poisson mean, detections per scan
  double clutter_static_fraction = 0.5;            // share placed on the static segments, in [0, 1]
  double clutter_rcs_mean_dbsm = 0.0;              // dBsm
  double clutter_rcs_sigma_db = 5.0;               // dB
  double clutter_radial_velocity_sigma_mps = 0.3;  // clutter range rate ~ N(0, this), m/s

  // --- Dynamic property (a Continental ARS408's cluster classification, nuScenes' dyn_prop) ---
  // true: each detection reports 0 moving, 1 stationary, 2 oncoming, 3 stationary candidate or
  // 6 crossing moving, from its motion-compensated velocity (docs/radar-model.md).
  bool dynamic_property = false;
  double stationary_below_mps = 0.5;  // compensated speed under which a reflector is stationary
  // Of the stationary detections, the share reported as candidates (nuScenes scene-0061's
  // RADAR_FRONT after the devkit's filters: 859 of 2,358), in [0, 1].
  double stationary_candidate_share = 0.36;

  // True when every field is in range; otherwise false and *why (if given) names the field as
  // "radar.FIELD" and the bad value.
  bool IsValid(std::string* why) const;
  // The checks behind IsValid, with keys relative to this struct (core/validator.h).
  void Validate(const Validator& v) const;

  template <class A>
  void Serialize(A* a) {
    a->Visit("min_range_m", &min_range_m);
    a->Visit("max_range_m", &max_range_m);
    a->Visit("azimuth_fov_deg", &azimuth_fov_deg);
    a->Visit("scans", &scans);
    a->Visit("output_3d", &output_3d);
    a->Visit("zero_z", &zero_z);
    a->Visit("reflection_height_m", &reflection_height_m);
    a->Visit("range_sigma_m", &range_sigma_m);
    a->Visit("azimuth_sigma_deg", &azimuth_sigma_deg);
    a->Visit("elevation_sigma_deg", &elevation_sigma_deg);
    a->Visit("velocity_sigma_mps", &velocity_sigma_mps);
    a->Visit("radial_velocity_sigma_mps", &radial_velocity_sigma_mps);
    a->Visit("range_resolution_m", &range_resolution_m);
    a->Visit("azimuth_resolution_deg", &azimuth_resolution_deg);
    a->Visit("min_radial_speed_mps", &min_radial_speed_mps);
    a->Visit("reference_rcs_m2", &reference_rcs_m2);
    a->Visit("pd_at_max_range", &pd_at_max_range);
    a->Visit("detection_noise_sigma_db", &detection_noise_sigma_db);
    PerClass<RcsDistribution> rcs{&rcs_by_class};
    a->Visit("rcs_by_class", &rcs);
    a->Visit("rcs_fluctuation_sigma_db", &rcs_fluctuation_sigma_db);
    a->Visit("vehicle_rcs_seed", &vehicle_rcs_seed);
    PerClass<double> scatter{&scatter_sigma_m};
    a->Visit("scatter_sigma_m", &scatter);
    a->Visit("single_detection_length_m", &single_detection_length_m);
    a->Visit("multi_detection_spacing_m", &multi_detection_spacing_m);
    a->Visit("max_detections_per_vehicle", &max_detections_per_vehicle);
    a->Visit("occlusion", &occlusion);
    a->Visit("occlusion_uses_height", &occlusion_uses_height);
    a->Visit("clutter_mean_per_scan", &clutter_mean_per_scan);
    a->Visit("clutter_static_fraction", &clutter_static_fraction);
    a->Visit("clutter_rcs_mean_dbsm", &clutter_rcs_mean_dbsm);
    a->Visit("clutter_rcs_sigma_db", &clutter_rcs_sigma_db);
    a->Visit("clutter_radial_velocity_sigma_mps", &clutter_radial_velocity_sigma_mps);
    a->Visit("dynamic_property", &dynamic_property);
    a->Visit("stationary_below_mps", &stationary_below_mps);
    a->Visit("stationary_candidate_share", &stationary_candidate_share);
  }
};

}  // namespace radcam::radar
