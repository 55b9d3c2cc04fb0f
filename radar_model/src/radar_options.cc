#include "radcam/radar_model/radar_options.h"

#include <cmath>
#include <cstdio>
#include <string>

#include "radcam/core/format.h"

namespace radcam::radar {
namespace {}  // namespace

bool RadarOptions::IsValid(std::string* why) const {
  const Validator v("radar.");
  Validate(v);
  return v.Report(why);
}

void RadarOptions::Validate(const Validator& v) const {
  // "radar.NAME must be CONDITION UNIT, got VALUE"
  auto check = [&](bool ok, const std::string& name, const char* condition, double value,
                   const char* unit) {
    if (ok && std::isfinite(value)) return true;
    std::string rest = std::string(" must be ") + condition;
    if (*unit) rest += std::string(" ") + unit;
    v.Fail(name, rest + ", got " + FormatNumber(value));
    return false;
  };
  auto positive = [&](const std::string& name, double x, const char* unit) {
    return check(x > 0, name, "> 0", x, unit);
  };
  auto non_negative = [&](const std::string& name, double x, const char* unit) {
    return check(x >= 0, name, ">= 0", x, unit);
  };
  auto finite = [&](const std::string& name, double x, const char* unit) {
    return check(true, name, "finite", x, unit);
  };

  if (output_3d && zero_z) {
    v.Fail("zero_z", " is for a 2D radar: output_3d is true (measure the elevation, or drop it)");
    return;
  }
  if (!non_negative("min_range_m", min_range_m, "metres") ||
      !positive("max_range_m", max_range_m, "metres")) {
    return;
  }
  if (!(min_range_m < max_range_m)) {
    return v.Fail("min_range_m", " must be < " + v.Path("max_range_m") + " (" +
                                     FormatNumber(max_range_m) + " metres), got " +
                                     FormatNumber(min_range_m));
  }
  if (!check(azimuth_fov_deg > 0 && azimuth_fov_deg <= 180, "azimuth_fov_deg", "in (0, 180]",
             azimuth_fov_deg, "degrees")) {
    return;
  }
  for (std::size_t i = 0; i < scans.size(); ++i) {
    const std::string key = "scans[" + std::to_string(i) + "].";
    if (!check(scans[i].max_range_m > min_range_m && scans[i].max_range_m <= max_range_m,
               key + "max_range_m", "in (min_range_m, max_range_m]", scans[i].max_range_m,
               "metres") ||
        !check(scans[i].azimuth_fov_deg > 0 && scans[i].azimuth_fov_deg <= azimuth_fov_deg,
               key + "azimuth_fov_deg", "in (0, azimuth_fov_deg]", scans[i].azimuth_fov_deg,
               "degrees")) {
      return;
    }
  }
  if (!non_negative("reflection_height_m", reflection_height_m, "metres") ||
      !non_negative("range_sigma_m", range_sigma_m, "metres") ||
      !non_negative("azimuth_sigma_deg", azimuth_sigma_deg, "degrees") ||
      !non_negative("elevation_sigma_deg", elevation_sigma_deg, "degrees") ||
      !non_negative("velocity_sigma_mps", velocity_sigma_mps, "m/s") ||
      !non_negative("radial_velocity_sigma_mps", radial_velocity_sigma_mps, "m/s") ||
      !non_negative("range_resolution_m", range_resolution_m, "metres") ||
      !non_negative("azimuth_resolution_deg", azimuth_resolution_deg, "degrees") ||
      !non_negative("min_radial_speed_mps", min_radial_speed_mps, "m/s") ||
      !positive("reference_rcs_m2", reference_rcs_m2, "m^2")) {
    return;
  }
  if (!check(pd_at_max_range > 0 && pd_at_max_range < 1, "pd_at_max_range", "in (0, 1)",
             pd_at_max_range, "")) {
    return;
  }
  if (!positive("detection_noise_sigma_db", detection_noise_sigma_db, "dB")) return;
  for (int c = 0; c < kNumVehicleClasses; ++c) {
    const std::string name(ToString(static_cast<VehicleClass>(c)));
    if (!finite("rcs_by_class[" + name + "].mean_dbsm", rcs_by_class[c].mean_dbsm, "dBsm") ||
        !non_negative("rcs_by_class[" + name + "].sigma_dbsm", rcs_by_class[c].sigma_dbsm, "dB") ||
        !non_negative("scatter_sigma_m[" + name + "]", scatter_sigma_m[c], "metres")) {
      return;
    }
  }
  if (!non_negative("rcs_fluctuation_sigma_db", rcs_fluctuation_sigma_db, "dB") ||
      !non_negative("single_detection_length_m", single_detection_length_m, "metres") ||
      !positive("multi_detection_spacing_m", multi_detection_spacing_m, "metres")) {
    return;
  }
  if (max_detections_per_vehicle < 1 || max_detections_per_vehicle > 64) {
    return v.Fail("max_detections_per_vehicle",
                  " must be in [1, 64], got " + std::to_string(max_detections_per_vehicle));
  }
  // The upper bound keeps a typo (1e9) from hanging a scan.
  if (!check(clutter_mean_per_scan >= 0 && clutter_mean_per_scan <= 10000, "clutter_mean_per_scan",
             "in [0, 10000]", clutter_mean_per_scan, "detections per scan") ||
      !check(clutter_static_fraction >= 0 && clutter_static_fraction <= 1,
             "clutter_static_fraction", "in [0, 1]", clutter_static_fraction, "") ||
      !finite("clutter_rcs_mean_dbsm", clutter_rcs_mean_dbsm, "dBsm") ||
      !non_negative("clutter_rcs_sigma_db", clutter_rcs_sigma_db, "dB") ||
      !non_negative("clutter_radial_velocity_sigma_mps", clutter_radial_velocity_sigma_mps,
                    "m/s") ||
      !non_negative("stationary_below_mps", stationary_below_mps, "m/s") ||
      !check(stationary_candidate_share >= 0 && stationary_candidate_share <= 1,
             "stationary_candidate_share", "in [0, 1]", stationary_candidate_share, "")) {
    return;
  }
}

}  // namespace radcam::radar
