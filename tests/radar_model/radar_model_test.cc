#include "radcam/radar_model/radar_model.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "radcam/core/error.h"
#include "radcam/core/format.h"
#include "radcam/core/random.h"
#include "radcam/core/road.h"
#include "radcam/radar_model/barriers.h"

namespace radcam::radar {
namespace {

constexpr double kDeg = M_PI / 180.0;

// A radar 8 m above the road at the world origin looking east (+x), level.
Eigen::Isometry3d LevelRadar(double height_m = 8.0) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(0, 0, height_m);
  return T;
}

// The same on a gantry: yawed 2 degrees left, pitched 4 degrees down, rolled 1 degree.
Eigen::Isometry3d GantryRadar() {
  Eigen::Isometry3d T = LevelRadar();
  T.linear() = (Eigen::AngleAxisd(2 * kDeg, Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(4 * kDeg, Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(1 * kDeg, Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  return T;
}

// A vehicle driving west (towards a radar at the origin looking east) at 25 m/s.
Vehicle Oncoming(std::uint32_t id, double x_m, double y_m, VehicleClass c = VehicleClass::kCar) {
  Vehicle v;
  v.id = id;
  v.vehicle_class = c;
  v.centre_m = Eigen::Vector3d(x_m, y_m, 0);
  v.heading_deg = 180;
  v.speed_mps = 25;
  switch (c) {  // SUMO's default sizes (docs/sensors.md)
    case VehicleClass::kCar:
      v.length_m = 5.0, v.width_m = 1.8, v.height_m = 1.5;
      break;
    case VehicleClass::kVan:
      v.length_m = 6.5, v.width_m = 2.16, v.height_m = 2.86;
      break;
    case VehicleClass::kTruck:
      v.length_m = 7.1, v.width_m = 2.4, v.height_m = 2.4;
      break;
    case VehicleClass::kTruckTrailer:
      v.length_m = 16.5, v.width_m = 2.55, v.height_m = 4.0;
      break;
    case VehicleClass::kBus:
      v.length_m = 12.0, v.width_m = 2.5, v.height_m = 3.4;
      break;
  }
  return v;
}

// A car-class reflector of negligible size: its reflection is its centre at reflection height.
Vehicle PointTarget(std::uint32_t id, double x_m, double y_m) {
  Vehicle v = Oncoming(id, x_m, y_m);
  v.length_m = v.width_m = 1e-3;
  return v;
}

// Ground position of the point reflection_height_m above the road at this slant range and
// azimuth from LevelRadar(8).
Eigen::Vector2d GroundFromPolar(double range_m, double azimuth_deg, double reflection_m = 0.5) {
  const double drop = 8.0 - reflection_m;
  const double ground = std::sqrt(range_m * range_m - drop * drop);
  return ground * Eigen::Vector2d(std::cos(azimuth_deg * kDeg), std::sin(azimuth_deg * kDeg));
}

// A point's slant range and azimuth in the radar frame.
struct Polar {
  double range_m, azimuth_deg, elevation_deg;
};
Polar ToPolar(const Eigen::Isometry3d& T_world_radar, const Eigen::Vector3d& world) {
  const Eigen::Vector3d p = T_world_radar.inverse() * world;
  return {p.norm(), std::atan2(p.y(), p.x()) / kDeg, std::asin(p.z() / p.norm()) / kDeg};
}

RadarOptions FixedRcsOptions() {  // every car exactly 10 dBsm in every scan
  RadarOptions o;
  for (auto& rcs : o.rcs_by_class) rcs.sigma_dbsm = 0;
  o.rcs_fluctuation_sigma_db = 0;
  o.clutter_mean_per_scan = 0;
  return o;
}

// Eight lanes of mixed traffic ahead of the radar, both directions, SUMO's sizes.
WorldState Highway(std::uint64_t seed, int vehicles, double x_lo = 10, double x_hi = 260) {
  Rng rng(seed);
  WorldState world;
  const VehicleClass classes[] = {
      VehicleClass::kCar,   VehicleClass::kCar,          VehicleClass::kCar, VehicleClass::kVan,
      VehicleClass::kTruck, VehicleClass::kTruckTrailer, VehicleClass::kBus};
  for (int i = 0; i < vehicles; ++i) {
    const int lane = static_cast<int>(rng.Uniform(0, 8));
    const double y = (lane < 4 ? -1 : 1) * (2.0 + 3.75 * (lane % 4 + 0.5));
    Vehicle v = Oncoming(static_cast<std::uint32_t>(i + 1), rng.Uniform(x_lo, x_hi), y,
                         classes[static_cast<int>(rng.Uniform(0, 7))]);
    v.heading_deg = y < 0 ? 0 : 180;  // traffic keeps right
    v.speed_mps = rng.Uniform(20, 36);
    world.vehicles.push_back(v);
  }
  return world;
}

// --- The configured detection curve ---------------------------------------------------------

// Pd(r, rcs) = Phi((10 log10(rcs/10) - 40 log10(r/200)) / 3 dB): checked against its closed
// form and its calibration point.
GTEST_TEST(RadarModel, DetectionProbabilityIsTheConfiguredCurve) {
  const RadarModel model(RadarOptions{}, LevelRadar());
  EXPECT_NEAR(model.DetectionProbability(200, 10), 0.5, 1e-12);
  EXPECT_NEAR(model.DetectionProbability(100, 10),
              0.5 * std::erfc(-40 * std::log10(2.0) / 3 / std::sqrt(2.0)), 1e-12);
  EXPECT_NEAR(model.DetectionProbability(200, 100), 0.5 * std::erfc(-10 / 3.0 / std::sqrt(2.0)),
              1e-12);
  EXPECT_EQ(model.DetectionProbability(200.01, 1e6), 0.0);
  EXPECT_EQ(model.DetectionProbability(0.49, 1e6), 0.0);
  // Averaged over the class: a 10 dBsm median car is still detected half the time at 200 m.
  EXPECT_NEAR(model.MeanDetectionProbability(200, VehicleClass::kCar), 0.5, 1e-12);
  EXPECT_GT(model.MeanDetectionProbability(200, VehicleClass::kTruckTrailer), 0.9);

  RadarOptions o;
  o.pd_at_max_range = 0.8;
  EXPECT_NEAR(RadarModel(o, LevelRadar()).DetectionProbability(200, 10), 0.8, 1e-9);
}

// Point targets at random ranges, one per scan: the detection rate in each 10 m range bin matches
// the model's Pd averaged over the ranges drawn in that bin, within 4.5 binomial standard
// deviations (18 bins x 2 settings: the chance of a false failure is below 1e-3).
GTEST_TEST(RadarModel, DetectionRateAgainstRangeFollowsTheConfiguredCurve) {
  const RadarOptions fixed = FixedRcsOptions();
  RadarOptions spread;  // default per-vehicle RCS spread and scan-to-scan fluctuation
  spread.clutter_mean_per_scan = 0;
  for (const bool is_fixed : {true, false}) {
    const RadarOptions& o = is_fixed ? fixed : spread;
    const RadarModel model(o, LevelRadar());
    const int bins = 18, scans = 36000;
    std::vector<double> expected(bins, 0), variance(bins, 0), detected(bins, 0), drawn(bins, 0);
    Rng placement(11), rng(12);
    for (int i = 0; i < scans; ++i) {
      const double range = placement.Uniform(19.0, 199.0);
      const double azimuth = placement.Uniform(-10, 10);
      const Eigen::Vector2d g = GroundFromPolar(range, azimuth);
      WorldState world;
      world.vehicles.push_back(PointTarget(static_cast<std::uint32_t>(i + 1), g.x(), g.y()));
      const double pd = is_fixed ? model.DetectionProbability(range, 10.0)
                                 : model.MeanDetectionProbability(range, VehicleClass::kCar);
      const int bin = std::min(bins - 1, static_cast<int>((range - 19.0) / 10.0));
      expected[bin] += pd;
      variance[bin] += pd * (1 - pd);
      drawn[bin] += 1;
      detected[bin] += static_cast<double>(model.Scan(world, rng).size());
    }
    for (int b = 0; b < bins; ++b) {
      EXPECT_NEAR(detected[b], expected[b], 4.5 * std::sqrt(variance[b]) + 1)
          << "bin " << 19 + 10 * b << ".." << 29 + 10 * b << " m, "
          << (is_fixed ? "fixed" : "spread") << " RCS";
    }
    // The curve is not flat: near targets are seen far more often than far ones.
    EXPECT_GT(detected[0] / drawn[0], 0.95);
    EXPECT_LT(detected[bins - 1] / drawn[bins - 1], 0.7);
    std::cout << (is_fixed ? "fixed" : "spread") << " RCS: rate 19-29 m " << detected[0] / drawn[0]
              << ", 189-199 m " << detected[bins - 1] / drawn[bins - 1] << "\n";
  }
}

// A 10 m^2 car 1 m inside the maximum range (4 range sigmas, so noise hardly pushes it out):
// model Pd(199 m) = 0.5116; 6000 scans give a standard error of 0.0065.
GTEST_TEST(RadarModel, TenSquareMetreCarAtMaximumRangeIsDetectedHalfTheTime) {
  const RadarModel model(FixedRcsOptions(), LevelRadar());
  const double range = 199.0;
  const Eigen::Vector2d g = GroundFromPolar(range, 3.0);
  WorldState world;
  world.vehicles.push_back(PointTarget(1, g.x(), g.y()));
  Rng rng(5);
  const int scans = 6000;
  int detected = 0;
  for (int i = 0; i < scans; ++i) detected += static_cast<int>(model.Scan(world, rng).size());
  const double rate = static_cast<double>(detected) / scans;
  const double pd = model.DetectionProbability(range, 10.0);
  std::cout << "Pd at " << range << " m: measured " << rate << ", model " << pd << "\n";
  EXPECT_NEAR(rate, 0.5, 0.05);
  EXPECT_NEAR(rate, pd, 4 * std::sqrt(pd * (1 - pd) / scans));
}

// --- Field of view --------------------------------------------------------------------------

GTEST_TEST(RadarModel, NothingIsReportedOutsideRangeAndFieldOfView) {
  RadarOptions o;
  o.clutter_mean_per_scan = 6;
  const Eigen::Isometry3d T = GantryRadar();
  // The road's guardrails and median barrier, 1.2 km long: most of them outside the view.
  const RadarModel model(o, T, BarrierSegments(RoadGeometry{RoadSpec{}}));
  Rng rng(3);
  int vehicle_detections = 0, clutter = 0;
  for (int scan = 0; scan < 400; ++scan) {
    // Traffic from behind the gantry to far beyond the maximum range.
    const WorldState world = Highway(100 + scan, 120, -100, 400);
    std::map<std::uint32_t, const Vehicle*> by_id;
    for (const Vehicle& v : world.vehicles) by_id[v.id] = &v;
    for (const Detection& d : model.Scan(world, rng)) {
      ASSERT_GE(d.RangeM(), o.min_range_m - 1e-9);
      ASSERT_LE(d.RangeM(), o.max_range_m + 1e-9);
      ASSERT_LE(std::abs(d.AzimuthDeg()), 0.5 * o.azimuth_fov_deg + 1e-9);
      if (d.vehicle_id == 0) {
        ++clutter;
        continue;
      }
      ++vehicle_detections;
      // The vehicle that caused it is (at least partly) within range: its nearest point is.
      const Vehicle& v = *by_id.at(d.vehicle_id);
      const double reach = std::hypot(v.length_m, v.width_m);
      EXPECT_LE(ToPolar(T, v.centre_m).range_m, o.max_range_m + reach);
      EXPECT_LE(std::abs(ToPolar(T, v.centre_m).azimuth_deg),
                0.5 * o.azimuth_fov_deg + reach / std::max(1.0, v.centre_m.x() - reach) / kDeg);
    }
  }
  EXPECT_GT(vehicle_detections, 400 * 10);
  EXPECT_GT(clutter, 400 * 4);
}

// An ARS408's scans (a far one to 250 m within +-9 deg, a near one to 70 m within +-45 deg and
// to 20 m within +-60 deg): a reflector is seen by the sector of longest reach that holds its
// azimuth, with that sector's reach in the detection law, and nothing (clutter neither) lies
// beyond the sector at its azimuth. The reference Pd is that of a one-scan radar of the sector's
// reach and width.
GTEST_TEST(RadarModel, ScanSectorsSeeFarOnTheBoresightAndWideOnlyNear) {
  RadarOptions o = FixedRcsOptions();
  o.max_range_m = 250;
  o.azimuth_fov_deg = 120;
  o.scans = {{250, 18}, {70, 90}, {20, 120}};
  o.min_radial_speed_mps = 0;
  ASSERT_TRUE(o.IsValid(nullptr));
  const Eigen::Isometry3d T = LevelRadar(o.reflection_height_m);  // slant range = ground distance
  const RadarModel model(o, T, {});
  EXPECT_EQ(model.ReachM(0), 250);
  EXPECT_EQ(model.ReachM(-8.9 * kDeg), 250);
  EXPECT_EQ(model.ReachM(9.1 * kDeg), 70);
  EXPECT_EQ(model.ReachM(-44.9 * kDeg), 70);
  EXPECT_EQ(model.ReachM(45.1 * kDeg), 20);
  EXPECT_EQ(model.ReachM(59.9 * kDeg), 20);
  EXPECT_EQ(model.ReachM(-60.1 * kDeg), 0);

  RadarOptions near = FixedRcsOptions(), far = FixedRcsOptions();
  near.max_range_m = 70, near.azimuth_fov_deg = 90;
  far.max_range_m = 250, far.azimuth_fov_deg = 18;
  const RadarModel near_model(near, T, {}), far_model(far, T, {});
  for (double r : {5.0, 40.0, 69.0}) {
    EXPECT_DOUBLE_EQ(model.DetectionProbability(r, 10, 30 * kDeg),
                     near_model.DetectionProbability(r, 10));
    EXPECT_DOUBLE_EQ(model.DetectionProbability(r, 10, 0), far_model.DetectionProbability(r, 10));
  }
  EXPECT_EQ(model.DetectionProbability(100, 1e4, 30 * kDeg), 0);

  // Detection rates of a 10 m^2 point target over 400 scans at (range, azimuth).
  auto rate = [&](double range_m, double azimuth_deg) {
    WorldState world;
    world.vehicles.push_back(PointTarget(1, range_m * std::cos(azimuth_deg * kDeg),
                                         range_m * std::sin(azimuth_deg * kDeg)));
    Rng rng(7);
    int seen = 0;
    for (int scan = 0; scan < 400; ++scan) seen += !model.Scan(world, rng).empty();
    return seen / 400.0;
  };
  EXPECT_GT(rate(150, 0), 0.9);  // far scan: Pd(150 m) ~ 0.999 for 10 m^2 at a 250 m reach
  EXPECT_EQ(rate(150, 30), 0);   // beyond the near scan's 70 m
  EXPECT_GT(rate(60, 30), 0.6);  // Pd(60 of 70 m) = Phi(2.7 / 3) ~ 0.8
  EXPECT_GT(rate(15, 55), 0.9);  // the near scan's widest part
  EXPECT_EQ(rate(30, 55), 0);

  o.clutter_mean_per_scan = 20;
  const RadarModel cluttered(o, T, {});
  Rng rng(9);
  int beyond_near = 0, wide = 0, total = 0;
  for (int scan = 0; scan < 500; ++scan) {
    for (const Detection& d : cluttered.Scan(WorldState{}, rng)) {
      ++total;
      ASSERT_LE(d.RangeM(), cluttered.ReachM(d.AzimuthDeg() * kDeg) + 1e-6)
          << d.RangeM() << " m at " << d.AzimuthDeg() << " deg";
      beyond_near += d.RangeM() > 70;
      wide += std::abs(d.AzimuthDeg()) > 45;
    }
  }
  EXPECT_GT(total, 9000);
  EXPECT_GT(beyond_near, 0.1 * total);  // the far sector's area: ~ 18/360 * 250^2 of the union
  EXPECT_GT(wide, 0.002 * total);

  o.scans[1].max_range_m = 300;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("radar.scans[1].max_range_m"), std::string::npos) << why;
  EXPECT_NE(why.find("300"), std::string::npos) << why;
}

// --- Measurement noise ----------------------------------------------------------------------

// Point targets, no scatter, all within range and well inside the field of view: the standard
// deviation of (measured - true) range and azimuth over ~20000 detections has a relative sampling
// error of 1/sqrt(2 N) = 0.5 %, so 5 % is 10 standard errors; the means are within 4.
GTEST_TEST(RadarModel, RangeAndAzimuthNoiseMatchTheConfiguration) {
  for (const bool output_3d : {false, true}) {
    RadarOptions o = FixedRcsOptions();
    for (double& s : o.scatter_sigma_m) s = 0;
    o.output_3d = output_3d;
    const Eigen::Isometry3d T = GantryRadar();
    const RadarModel model(o, T);
    WorldState world;
    std::map<std::uint32_t, Polar> truth;
    for (int i = 0; i < 10; ++i) {  // 40..130 m, azimuths -11..11 degrees, 10 m apart in range
      const double x = 40 + 10 * i, y = std::tan((-11 + 2.4 * i) * kDeg) * x;
      world.vehicles.push_back(PointTarget(i + 1, x, y));
      truth[i + 1] = ToPolar(T, Eigen::Vector3d(x, y, o.reflection_height_m));
    }
    Rng rng(21);
    double n = 0, sr = 0, sr2 = 0, sa = 0, sa2 = 0, se = 0, se2 = 0;
    for (int scan = 0; scan < 2000; ++scan) {
      for (const Detection& d : model.Scan(world, rng)) {
        const Polar& t = truth.at(d.vehicle_id);
        const double dr = d.RangeM() - t.range_m, da = d.AzimuthDeg() - t.azimuth_deg;
        const double de = std::asin(d.position_m.z() / d.RangeM()) / kDeg - t.elevation_deg;
        n += 1;
        sr += dr, sr2 += dr * dr, sa += da, sa2 += da * da, se += de, se2 += de * de;
      }
    }
    ASSERT_GT(n, 19000);
    const double range_sd = std::sqrt(sr2 / n - (sr / n) * (sr / n));
    const double azimuth_sd = std::sqrt(sa2 / n - (sa / n) * (sa / n));
    std::cout << (output_3d ? "3D" : "2D") << ": " << n << " detections, range sd " << range_sd
              << " m, azimuth sd " << azimuth_sd << " deg";
    EXPECT_NEAR(range_sd, o.range_sigma_m, 0.05 * o.range_sigma_m);
    EXPECT_NEAR(azimuth_sd, o.azimuth_sigma_deg, 0.05 * o.azimuth_sigma_deg);
    EXPECT_NEAR(sr / n, 0.0, 4 * o.range_sigma_m / std::sqrt(n));
    EXPECT_NEAR(sa / n, 0.0, 4 * o.azimuth_sigma_deg / std::sqrt(n));
    if (output_3d) {
      const double elevation_sd = std::sqrt(se2 / n - (se / n) * (se / n));
      std::cout << ", elevation sd " << elevation_sd << " deg";
      EXPECT_NEAR(elevation_sd, o.elevation_sigma_deg, 0.05 * o.elevation_sigma_deg);
    }
    std::cout << "\n";
  }
}

// 2D output: every vehicle and clutter point, mapped back to the world, lies at the reflection
// height (tilted, rolled radar); 3D output spreads it with the elevation noise.
GTEST_TEST(RadarModel, TwoDimensionalOutputLiesOnTheReflectionPlane) {
  RadarOptions o;
  o.clutter_mean_per_scan = 3;
  const Eigen::Isometry3d T = GantryRadar();
  const WorldState world = Highway(4, 60);
  Rng rng(8);
  int count = 0;
  for (const Detection& d : RadarModel(o, T).Scan(world, rng)) {
    EXPECT_NEAR((T * d.position_m).z(), o.reflection_height_m, 1e-6);
    ++count;
  }
  EXPECT_GT(count, 20);
  o.output_3d = true;
  double sum = 0, sum2 = 0, n = 0;
  for (const Detection& d : RadarModel(o, T).Scan(world, rng)) {
    if (d.vehicle_id == 0) continue;
    const double z = (T * d.position_m).z();
    sum += z, sum2 += z * z, n += 1;
  }
  ASSERT_GT(n, 20);
  EXPECT_GT(std::sqrt(sum2 / n - (sum / n) * (sum / n)), 0.1);  // ~1 deg at 100 m = 1.7 m
}

// --- Where the reflection lies ----------------------------------------------------------------

// A car on the boresight 60 m out, seen from the front (oncoming) or the rear (driving away),
// reflects from the face towards the radar, 2.5 m nearer than its centre; the mean range over
// ~2000 detections has a standard error of 0.006 m (0.25 m range noise; the 0.3 m scatter along
// the face changes the range by under 1 mm).
GTEST_TEST(RadarModel, ReflectionsLieOnTheFaceTowardsTheRadar) {
  RadarOptions o;
  o.clutter_mean_per_scan = 0;
  const Eigen::Isometry3d T = LevelRadar();
  const RadarModel model(o, T);
  for (const double heading : {180.0, 0.0}) {
    Vehicle car = Oncoming(1, 60, 0);
    car.heading_deg = heading;
    WorldState world;
    world.vehicles.push_back(car);
    Rng rng(31);
    double sum = 0, n = 0;
    for (int i = 0; i < 2000; ++i) {
      for (const Detection& d : model.Scan(world, rng)) sum += d.RangeM(), n += 1;
    }
    ASSERT_GT(n, 1900);
    const double face = ToPolar(T, Eigen::Vector3d(57.5, 0, 0.5)).range_m;
    EXPECT_NEAR(sum / n, face, 0.03) << "heading " << heading;
  }
}

// Seen slightly from the side, the reflection still centres on the silhouette (the rear face
// seen almost head-on), not on the footprint corner nearest to the radar: a car 100 m ahead and
// 4 m to the right has its detections, on average, within 0.15 m of its centre line, where the
// near corner is 0.9 m off it.
GTEST_TEST(RadarModel, ReflectionsCentreOnTheSilhouetteNotTheNearCorner) {
  RadarOptions o;
  o.clutter_mean_per_scan = 0;
  o.azimuth_sigma_deg = 0;
  const RadarModel model(o, LevelRadar());
  for (const double side : {-4.0, 4.0}) {
    Vehicle car = Oncoming(1, 100, side);
    car.heading_deg = 0;  // driving away: the radar sees its rear
    WorldState world;
    world.vehicles.push_back(car);
    Rng rng(8);
    double sum = 0, n = 0;
    for (int i = 0; i < 2000; ++i) {
      for (const Detection& d : model.Scan(world, rng)) sum += d.position_m.y(), n += 1;
    }
    ASSERT_GT(n, 1500);
    // Scatter sd 0.3 m over ~2000 draws: the mean is within 0.01 m of where the model aims.
    EXPECT_NEAR(sum / n, side, 0.15) << "car at y = " << side;
  }
}

// --- Multi-detections ------------------------------------------------------------------------

// One vehicle per scan, 30..150 m, in one of the lanes: cars give at most one detection (one
// scattering centre), trucks with trailers (SUMO's 16.5 m "trailer") three scattering centres.
GTEST_TEST(RadarModel, CarsGiveAboutOneDetectionTrucksWithTrailersSeveral) {
  RadarOptions o;
  o.clutter_mean_per_scan = 0;
  const RadarModel model(o, GantryRadar());
  EXPECT_EQ(model.ScatteringCentres(5.0), 1);
  EXPECT_EQ(model.ScatteringCentres(12.0), 2);
  EXPECT_EQ(model.ScatteringCentres(16.5), 3);
  EXPECT_EQ(model.ScatteringCentres(40.0), 4);  // max_detections_per_vehicle
  const Eigen::Isometry3d T = GantryRadar();
  std::map<VehicleClass, double> mean, expected;
  for (const VehicleClass c : {VehicleClass::kCar, VehicleClass::kTruckTrailer}) {
    Rng placement(41), rng(42);
    const int scans = 3000;
    double detections = 0;
    for (int i = 0; i < scans; ++i) {
      const double x = placement.Uniform(30, 150);
      const double y = std::tan(placement.Uniform(-9, 9) * kDeg) * x;
      WorldState world;
      const Vehicle v = Oncoming(static_cast<std::uint32_t>(i + 1), x, y, c);
      world.vehicles.push_back(v);
      detections += static_cast<double>(model.Scan(world, rng).size());
      // Expected: centres times the class Pd at the front face (the farther centres of a trailer
      // are at most 11 m further, where its Pd is still above 0.99).
      const double front = ToPolar(T, Eigen::Vector3d(x - v.length_m / 2, y, 0.5)).range_m;
      expected[c] += model.ScatteringCentres(v.length_m) * model.MeanDetectionProbability(front, c);
    }
    mean[c] = detections / scans;
    expected[c] /= scans;
    std::cout << ToString(c) << ": " << mean[c] << " detections per vehicle (model " << expected[c]
              << ")\n";
  }
  // Standard errors: car sqrt(0.03 / 3000) = 0.003, trailer smaller; tolerance 0.03 also covers
  // the approximation of the expected value.
  EXPECT_NEAR(mean[VehicleClass::kCar], expected[VehicleClass::kCar], 0.03);
  EXPECT_LE(mean[VehicleClass::kCar], 1.0);
  EXPECT_NEAR(mean[VehicleClass::kTruckTrailer], expected[VehicleClass::kTruckTrailer], 0.03);
  EXPECT_GT(mean[VehicleClass::kTruckTrailer], 2.5 * mean[VehicleClass::kCar]);
}

// Two point targets 60 m out, 0.5 m apart across the beam (0.5 degree, less than the 2 degree
// resolution) give one detection per scan; 8 m apart (7.6 degrees) they give two.
GTEST_TEST(RadarModel, ReturnsWithinOneResolutionCellMerge) {
  RadarOptions o = FixedRcsOptions();
  const RadarModel model(o, LevelRadar());
  for (const double separation : {0.5, 8.0}) {
    WorldState world;
    world.vehicles.push_back(PointTarget(1, 60, -separation / 2));
    world.vehicles.push_back(PointTarget(2, 60, separation / 2));
    Rng rng(51);
    std::size_t most = 0, total = 0;
    std::map<std::uint32_t, int> ids;
    for (int i = 0; i < 500; ++i) {
      const auto detections = model.Scan(world, rng);
      most = std::max(most, detections.size());
      total += detections.size();
      for (const Detection& d : detections) ++ids[d.vehicle_id];
    }
    if (separation < 1) {
      EXPECT_EQ(most, 1u);
      EXPECT_GT(total, 495u);
      // The id is that of the stronger return; equal RCS, so either vehicle.
      EXPECT_EQ(ids.count(0), 0u);
    } else {
      EXPECT_EQ(most, 2u);
      EXPECT_GT(total, 990u);
      EXPECT_GT(ids[1], 495);
      EXPECT_GT(ids[2], 495);
    }
  }
}

// --- Velocity --------------------------------------------------------------------------------

GTEST_TEST(RadarModel, VehiclesBelowTheMinimumRadialSpeedAreNotReported) {
  RadarOptions o = FixedRcsOptions();
  const RadarModel model(o, LevelRadar());
  Vehicle stopped = Oncoming(1, 50, 0);
  stopped.speed_mps = 0;
  // Moving across the line of sight (a point, so that its reflection is where its centre is).
  Vehicle crossing = PointTarget(2, 50, 10);
  crossing.heading_deg = std::atan2(10.0, 50.0) / kDeg + 90;
  crossing.speed_mps = 20;
  Vehicle slow = Oncoming(3, 50, -10);  // 0.3 m/s straight at the radar
  slow.heading_deg = std::atan2(10.0, -50.0) / kDeg;
  slow.speed_mps = 0.3;
  WorldState world;
  world.vehicles = {stopped, crossing, slow};
  Rng rng(61);
  int slow_seen = 0;
  for (int i = 0; i < 200; ++i) {
    for (const Detection& d : model.Scan(world, rng)) {
      ASSERT_EQ(d.vehicle_id, 3u);
      ++slow_seen;
      // Range rate of an approaching reflector is negative: -0.3 m/s times the cosine of the
      // depression angle, plus 0.1 m/s noise.
      EXPECT_NEAR(d.radial_velocity_mps, -0.3 * 50.99 / std::hypot(50.99, 7.5), 0.6);
    }
  }
  EXPECT_GT(slow_seen, 190);
}

// An oncoming vehicle on the boresight at 25 m/s, level radar 8 m up, 60 m out, 3000 vehicles:
// vx = -25 m/s and vy = 0 (noise 0.1 m/s, standard error 0.002), range rate -25 times the cosine
// of the depression angle to the front face (noise 0.1 m/s); RCS mean 10 dBsm for cars, 20 for
// trucks with trailers (per-vehicle 2 dB and scan 3 dB spread: standard error 0.07 dB, tolerance
// 0.3 dB).
GTEST_TEST(RadarModel, DetectionsCarryVelocityAndClassRcs) {
  RadarOptions o;
  o.clutter_mean_per_scan = 0;
  const RadarModel model(o, LevelRadar());
  for (const VehicleClass c : {VehicleClass::kCar, VehicleClass::kTruckTrailer}) {
    Rng rng(17);
    double n = 0, vx = 0, vy = 0, radial = 0, rcs = 0;
    const double front_m = 60 - 0.5 * Oncoming(1, 60, 0, c).length_m;  // ground distance
    const double depression = std::atan2(7.5, front_m);
    for (int i = 0; i < 3000; ++i) {
      WorldState world;
      world.vehicles.push_back(Oncoming(static_cast<std::uint32_t>(i + 1), 60, 0, c));
      for (const Detection& d : model.Scan(world, rng)) {
        // The front face only (a trailer has two more scattering centres further back).
        if (d.RangeM() > std::hypot(front_m, 7.5) + 1.5) continue;
        n += 1, vx += d.velocity_mps.x(), vy += d.velocity_mps.y();
        radial += d.radial_velocity_mps, rcs += d.rcs_dbsm;
      }
    }
    ASSERT_GT(n, 2900);
    EXPECT_NEAR(vx / n, -25.0, 0.01);
    EXPECT_NEAR(vy / n, 0.0, 0.01);
    EXPECT_NEAR(radial / n, -25.0 * std::cos(depression), 0.01);
    EXPECT_NEAR(rcs / n, o.rcs_by_class[static_cast<int>(c)].mean_dbsm, 0.3) << ToString(c);
  }
}

// --- A radar on a moving vehicle -------------------------------------------------------------

// A radar 0.5 m up on a car driving north-east at 20 m/s, yawed 10 degrees left of its heading:
// a parked car (speed 0) anywhere in view has a range rate of minus the radar's velocity along
// the line of sight, computed here from the reported position alone; its motion-compensated
// velocity is zero. A car driving along with the radar at the same speed has range rate zero
// and reports its own velocity. Static clutter, too, moves at minus the radar's speed.
GTEST_TEST(RadarModel, MovingRadarSeesStaticThingsAtMinusItsOwnSpeed) {
  RadarOptions o = FixedRcsOptions();
  o.min_radial_speed_mps = 0;  // a car's radar reports static things
  o.range_sigma_m = o.azimuth_sigma_deg = o.velocity_sigma_mps = o.radial_velocity_sigma_mps = 0;
  o.azimuth_fov_deg = 100;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(100, 50, 0.5);
  const double heading = 45 * kDeg;
  T.linear() = Eigen::AngleAxisd(heading + 10 * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d v_radar = 20 * Eigen::Vector3d(std::cos(heading), std::sin(heading), 0);
  RadarModel model(o, LevelRadar());
  model.SetPose(T, v_radar);
  const Eigen::Matrix3d R_radar_world = T.linear().transpose();
  Rng rng(3);
  int parked = 0, along = 0;
  for (int i = 0; i < 200; ++i) {
    WorldState world;
    const double r = 15 + 0.3 * i, az = (-40 + 0.4 * i) * kDeg + heading + 10 * kDeg;
    Vehicle still = PointTarget(1, 100 + r * std::cos(az), 50 + r * std::sin(az));
    still.speed_mps = 0;
    Vehicle with =
        PointTarget(2, 100 + (r + 3) * std::cos(az + 0.1), 50 + (r + 3) * std::sin(az + 0.1));
    with.heading_deg = 45;
    with.speed_mps = 20;
    world.vehicles = {still, with};
    for (const Detection& d : model.Scan(world, rng)) {
      const Eigen::Vector3d los = d.position_m.normalized();  // radar frame
      const double expected = -(R_radar_world * v_radar).dot(los);
      if (d.vehicle_id == 1) {
        ++parked;
        EXPECT_NEAR(d.radial_velocity_mps, expected, 1e-6) << i;
        EXPECT_NEAR(d.velocity_mps.norm(), 0.0, 1e-9) << i;
      } else if (d.vehicle_id == 2) {
        ++along;
        EXPECT_NEAR(d.radial_velocity_mps, 0.0, 1e-6) << i;
        EXPECT_NEAR(d.velocity_mps.norm(), 20.0, 1e-6) << i;
      }
    }
  }
  EXPECT_GT(parked, 150);
  EXPECT_GT(along, 150);

  o.clutter_mean_per_scan = 5;
  o.clutter_radial_velocity_sigma_mps = 0;
  RadarModel cluttered(o, T);
  cluttered.SetPose(T, v_radar);
  int clutter = 0;
  for (int i = 0; i < 50; ++i) {
    for (const Detection& d : cluttered.Scan(WorldState{}, rng)) {
      ++clutter;
      EXPECT_NEAR(d.radial_velocity_mps, -(R_radar_world * v_radar).dot(d.position_m.normalized()),
                  1e-6);
    }
  }
  EXPECT_GT(clutter, 150);
}

// A moving car's ARS408 classifies each cluster (nuScenes' dyn_prop) from its motion-compensated
// velocity: static things stationary (1) or, for a share of them, stationary candidates (3);
// traffic ahead moving (0), traffic towards the car oncoming (2), traffic across it crossing
// (6). Turning the classification on changes nothing else of the scan.
GTEST_TEST(RadarModel, DynamicPropertyFollowsTheCompensatedVelocity) {
  RadarOptions o = FixedRcsOptions();
  o.min_radial_speed_mps = 0;
  o.azimuth_fov_deg = 100;
  o.clutter_mean_per_scan = 3;
  o.clutter_radial_velocity_sigma_mps = 0.05;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();  // at the origin, looking east, 15 m/s
  T.translation() = Eigen::Vector3d(0, 0, 0.5);
  const Eigen::Vector3d v_radar(15, 0, 0);
  RadarOptions on = o;
  on.dynamic_property = true;
  RadarModel plain(o, T), classified(on, T);
  plain.SetPose(T, v_radar);
  classified.SetPose(T, v_radar);
  std::map<std::uint32_t, std::map<int, int>> codes;  // vehicle id -> code -> count
  int static_clutter = 0, candidates = 0;
  for (int i = 0; i < 300; ++i) {
    WorldState world;
    const double x = 20 + 0.2 * i;
    Vehicle parked = PointTarget(1, x, 6);
    parked.speed_mps = 0;
    Vehicle ahead = PointTarget(2, x + 5, -2);
    ahead.heading_deg = 0;  // away from the radar, 10 m/s
    ahead.speed_mps = 10;
    Vehicle oncoming = PointTarget(3, x + 10, 4);  // heading 180, 25 m/s
    Vehicle crossing = PointTarget(4, x + 15, -8);
    crossing.heading_deg = 90;
    crossing.speed_mps = 8;
    world.vehicles = {parked, ahead, oncoming, crossing};
    Rng a(100 + i), b(100 + i);
    const std::vector<Detection> without = plain.Scan(world, a), with = classified.Scan(world, b);
    ASSERT_EQ(without.size(), with.size()) << i;
    for (std::size_t k = 0; k < with.size(); ++k) {
      EXPECT_EQ(without[k].position_m, with[k].position_m);
      EXPECT_EQ(without[k].velocity_mps, with[k].velocity_mps);
      EXPECT_EQ(without[k].rcs_dbsm, with[k].rcs_dbsm);
      EXPECT_EQ(without[k].dynamic_property, -1);
      ++codes[with[k].vehicle_id][with[k].dynamic_property];
      if (with[k].vehicle_id == 0) {
        EXPECT_TRUE(with[k].dynamic_property == 1 || with[k].dynamic_property == 3);
        ++static_clutter;
        candidates += with[k].dynamic_property == 3;
      }
    }
  }
  auto only = [&](std::uint32_t id, std::vector<int> allowed) {
    int n = 0;
    for (const auto& [code, count] : codes[id]) {
      EXPECT_NE(std::find(allowed.begin(), allowed.end(), code), allowed.end())
          << "vehicle " << id << " got code " << code << " " << count << " times";
      n += count;
    }
    EXPECT_GT(n, 200) << "vehicle " << id;
  };
  only(1, {1, 3});
  only(2, {0});
  only(3, {2});
  only(4, {6});
  // The share of candidates among the static detections is the option's (0.36).
  const double parked_share = codes[1][3] / static_cast<double>(codes[1][1] + codes[1][3]);
  EXPECT_NEAR(parked_share, 0.36, 0.08);
  ASSERT_GT(static_clutter, 500);
  EXPECT_NEAR(candidates / static_cast<double>(static_clutter), 0.36, 0.06);
}

// nuScenes' radar stores no elevation: with zero_z every detection has z = 0 in the radar frame
// and x, y from its range and azimuth; zero_z with a 3D radar is refused, naming the key.
GTEST_TEST(RadarModel, ZeroZReportsTheDetectionsFlatInTheRadarFrame) {
  RadarOptions o = FixedRcsOptions();
  o.zero_z = true;
  o.range_sigma_m = o.azimuth_sigma_deg = 0;
  const RadarModel model(o, GantryRadar());
  Rng rng(5);
  const WorldState world = Highway(9, 40);
  int n = 0;
  for (const Detection& d : model.Scan(world, rng)) {
    ++n;
    EXPECT_EQ(d.position_m.z(), 0.0);
    // The slant range of the reflection, kept as the distance in the plane.
    const Vehicle* v = nullptr;
    for (const Vehicle& w : world.vehicles) v = w.id == d.vehicle_id ? &w : v;
    ASSERT_NE(v, nullptr);
    const Eigen::Vector3d centre =
        GantryRadar().inverse() * (v->centre_m + Eigen::Vector3d(0, 0, 0.5));
    EXPECT_NEAR(d.position_m.norm(), centre.norm(), 0.5 * v->length_m + 2.0);
  }
  EXPECT_GT(n, 20);
  // Its clutter too, over the field of view as on static structures (the first was 3D, 6 m
  // below a gantry's 2D radar, until 2026-12-25).
  RadarOptions cluttered = o;
  cluttered.clutter_mean_per_scan = 30;
  cluttered.clutter_static_fraction = 0;
  int clutter = 0;
  for (const Detection& d : RadarModel(cluttered, GantryRadar()).Scan(Highway(0, 40), rng)) {
    ++clutter;
    EXPECT_EQ(d.position_m.z(), 0.0);
  }
  EXPECT_GT(clutter, 10);
  o.output_3d = true;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("radar.zero_z"), std::string::npos) << why;
}

// --- Clutter ---------------------------------------------------------------------------------

// Empty road, Poisson clutter: the mean count over 4000 scans has a standard error of
// sqrt(3 / 4000) = 0.027 (tolerance 0.11); the variance equals the mean for a Poisson count
// (standard error sqrt((m + 2 m^2) / n) = 0.072, tolerance 0.3). A mean of 100 checks the
// chunked sampler (standard error 0.16, tolerance 0.65).
GTEST_TEST(RadarModel, ClutterCountPerScanHasTheConfiguredMean) {
  for (const double mean : {3.0, 100.0}) {
    RadarOptions o;
    o.clutter_mean_per_scan = mean;
    const int scans = 4000;
    const RadarModel model(o, GantryRadar(),
                           {{Eigen::Vector2d(0, -21), Eigen::Vector2d(500, -21)}});
    Rng rng(71);
    double sum = 0, sum2 = 0, rcs = 0, radial2 = 0;
    for (int i = 0; i < scans; ++i) {
      const auto detections = model.Scan(WorldState{}, rng);
      for (const Detection& d : detections) {
        ASSERT_EQ(d.vehicle_id, 0u);
        rcs += d.rcs_dbsm;
        radial2 += d.radial_velocity_mps * d.radial_velocity_mps;
        // (vx, vy) is the range rate along the line of sight.
        EXPECT_NEAR(d.velocity_mps.dot(d.position_m.head<2>().normalized()), d.radial_velocity_mps,
                    1e-9);
      }
      const double k = static_cast<double>(detections.size());
      sum += k, sum2 += k * k;
    }
    const double m = sum / scans, var = sum2 / scans - m * m;
    std::cout << "clutter mean " << mean << ": measured mean " << m << ", variance " << var << "\n";
    EXPECT_NEAR(m, mean, 4 * std::sqrt(mean / scans));
    if (mean < 10) {
      EXPECT_NEAR(var, mean, 4 * std::sqrt((mean + 2 * mean * mean) / scans));
    }
    // Attributes: RCS ~ N(0 dBsm, 5 dB), range rate ~ N(0, 0.3 m/s); at least 12000 clutter
    // points, standard errors 0.05 dB and 0.7 %.
    EXPECT_NEAR(rcs / sum, o.clutter_rcs_mean_dbsm, 0.2);
    EXPECT_NEAR(std::sqrt(radial2 / sum), o.clutter_radial_velocity_sigma_mps,
                0.04 * o.clutter_radial_velocity_sigma_mps);
  }
}

// Without measurement noise, clutter "on static structures" lies exactly on the guardrail and the
// rest spreads over the field of view; the share on the rail is clutter_static_fraction (0.5;
// 8000 clutter points: standard error 0.0056, tolerance 0.025).
GTEST_TEST(RadarModel, ClutterLiesOnStaticStructuresAndOverTheFieldOfView) {
  RadarOptions o;
  o.clutter_mean_per_scan = 4;
  o.range_sigma_m = 0;
  o.azimuth_sigma_deg = 0;
  const Eigen::Isometry3d T = GantryRadar();
  const double rail_y = -21;
  const RadarModel model(o, T, {{Eigen::Vector2d(-50, rail_y), Eigen::Vector2d(900, rail_y)}});
  Rng rng(81);
  double on_rail = 0, total = 0, far_from_rail = 0;
  while (total < 8000) {
    for (const Detection& d : model.Scan(WorldState{}, rng)) {
      const Eigen::Vector3d w = T * d.position_m;
      EXPECT_NEAR(w.z(), o.reflection_height_m, 1e-6);
      total += 1;
      const double distance = std::abs(w.y() - rail_y);
      on_rail += distance < 1e-6;
      far_from_rail += distance > 1.0;
    }
  }
  EXPECT_NEAR(on_rail / total, 0.5, 0.025);
  EXPECT_GT(far_from_rail / total, 0.45);
}

// --- Occlusion -------------------------------------------------------------------------------

// A car 80 m ahead (Pd ~ 1), behind a 4 m truck 70 m ahead: the 8 m high radar's line of sight to
// the car's middle passes the truck at 1.7 m, below its roof. Straight behind it the car is never
// seen; with the truck 1.5 m to the side, partly; a 1.5 m car in the truck's place is below the
// line of sight and hides nothing unless height is ignored. 2000 scans per case: standard errors
// below 0.011, the compared rates differ by more than 0.2.
GTEST_TEST(RadarModel, OccludedVehiclesAreDetectedLessOftenThanUnoccluded) {
  auto rate = [](const RadarOptions& o, const std::vector<Vehicle>& blockers) {
    const RadarModel model(o, LevelRadar());
    WorldState world;
    world.vehicles.push_back(Oncoming(1, 80, 0));
    for (const Vehicle& b : blockers) world.vehicles.push_back(b);
    Rng rng(91);
    int seen = 0;
    for (int i = 0; i < 2000; ++i) {
      for (const Detection& d : model.Scan(world, rng)) seen += d.vehicle_id == 1;
    }
    return seen / 2000.0;
  };
  RadarOptions o;
  o.clutter_mean_per_scan = 0;
  const Vehicle truck_ahead = Oncoming(2, 70, 0, VehicleClass::kTruckTrailer);
  const Vehicle truck_aside = Oncoming(2, 70, 1.5, VehicleClass::kTruckTrailer);
  const Vehicle car_ahead = Oncoming(2, 70, 0);
  const double unoccluded = rate(o, {});
  const double hidden = rate(o, {truck_ahead});
  const double partly = rate(o, {truck_aside});
  const double behind_car = rate(o, {car_ahead});
  RadarOptions flat = o;
  flat.occlusion_uses_height = false;
  const double behind_car_flat = rate(flat, {car_ahead});
  RadarOptions off = o;
  off.occlusion = false;
  const double hidden_off = rate(off, {truck_ahead});
  std::cout << "car at 80 m: unoccluded " << unoccluded << ", behind truck " << hidden
            << ", truck 1.5 m aside " << partly << ", behind car " << behind_car
            << " (height ignored: " << behind_car_flat << "), occlusion off " << hidden_off << "\n";
  EXPECT_GT(unoccluded, 0.97);
  EXPECT_EQ(hidden, 0.0);
  EXPECT_LT(partly, unoccluded - 0.2);
  // The truck 1.5 m aside covers the car's azimuth extent (level radar: atan2(y, x) of the
  // corners) from atan2(1.5 - 1.275, 70 + 8.25) to atan2(0.9, 80 - 2.5), a fraction f = 0.376 of
  // its +-atan2(0.9, 77.5): Pd (1 - f) with Pd ~ 1, standard error 0.011, tolerance 0.045.
  const double car_half = std::atan2(0.9, 77.5);
  const double f = (car_half - std::atan2(1.5 - 1.275, 78.25)) / (2 * car_half);
  EXPECT_NEAR(partly, unoccluded * (1 - f), 0.045);
  EXPECT_NEAR(behind_car, unoccluded, 0.04);
  EXPECT_LT(behind_car_flat, 0.05);
  EXPECT_NEAR(hidden_off, unoccluded, 0.04);
}

// --- Static structures -------------------------------------------------------------------------

GTEST_TEST(RadarModel, BarrierSegmentsFollowTheRoadsGuardrails) {
  RoadSpec spec;
  spec.alignment = Alignment::kArc;
  spec.curve_radius_m = 900;
  spec.length_m = 600;
  const RoadGeometry road(spec);
  const auto segments = BarrierSegments(road, 10.0);
  const std::size_t chords = road.SampleStations(10.0).size() - 1;
  ASSERT_EQ(segments.size(), 3 * chords);
  std::map<long, int> laterals;
  for (const auto& [a, b] : segments) {
    // Stations 10 m apart on the reference line: chords up to (900 + 21) / 900 longer outside.
    EXPECT_LE((b - a).norm(), 10.0 * (900.0 + 21.0) / 900.0 + 1e-9);
    const double la = road.StationAndOffset(a).second, lb = road.StationAndOffset(b).second;
    EXPECT_NEAR(la, lb, 1e-4);  // StationAndOffset is exact to ~1e-6 m
    EXPECT_NEAR(la, std::lround(la), 1e-4);
    ++laterals[std::lround(la)];
  }
  const long outer = std::lround(road.VergeOuterEdgeOffset(Carriageway::kBackward));  // 21 m
  EXPECT_EQ(laterals[outer], static_cast<int>(chords));
  EXPECT_EQ(laterals[-outer], static_cast<int>(chords));
  EXPECT_EQ(laterals[0], static_cast<int>(chords));
  spec.outer_barriers = false;
  EXPECT_EQ(BarrierSegments(RoadGeometry(spec), 10.0).size(), chords);
  EXPECT_THROW(BarrierSegments(road, 0.0), Error);
}

// --- Determinism and ordering ------------------------------------------------------------------

GTEST_TEST(RadarModel, SameSeedSameDetectionsOtherSeedOtherDetections) {
  const RadarModel model(RadarOptions{}, GantryRadar(),
                         {{Eigen::Vector2d(0, -21), Eigen::Vector2d(500, -21)}});
  const WorldState world = Highway(9, 150);
  const auto a = model.Scan(world, 1234), b = model.Scan(world, 1234), c = model.Scan(world, 1235);
  ASSERT_GT(a.size(), 30u);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].position_m, b[i].position_m);
    EXPECT_EQ(a[i].velocity_mps, b[i].velocity_mps);
    EXPECT_EQ(a[i].radial_velocity_mps, b[i].radial_velocity_mps);
    EXPECT_EQ(a[i].rcs_dbsm, b[i].rcs_dbsm);
    EXPECT_EQ(a[i].vehicle_id, b[i].vehicle_id);
  }
  bool differ = a.size() != c.size();
  for (std::size_t i = 0; i < std::min(a.size(), c.size()) && !differ; ++i) {
    differ = a[i].position_m != c[i].position_m;
  }
  EXPECT_TRUE(differ);
}

// Sorted by range; clutter is interleaved with vehicle detections, and ids are not in order.
GTEST_TEST(RadarModel, SortOrderDoesNotLeakTruth) {
  RadarOptions o;
  o.clutter_mean_per_scan = 3;
  const RadarModel model(o, GantryRadar());
  Rng rng(99);
  int clutter_not_last = 0, ids_out_of_order = 0;
  for (int scan = 0; scan < 200; ++scan) {
    const auto detections = model.Scan(Highway(scan, 80), rng);
    for (std::size_t i = 1; i < detections.size(); ++i) {
      ASSERT_LE(detections[i - 1].RangeM(), detections[i].RangeM());
    }
    bool seen_clutter = false, vehicle_after_clutter = false, unordered = false;
    for (std::size_t i = 0; i < detections.size(); ++i) {
      if (detections[i].vehicle_id == 0) seen_clutter = true;
      if (detections[i].vehicle_id != 0 && seen_clutter) vehicle_after_clutter = true;
      if (i > 0 && detections[i].vehicle_id != 0 && detections[i - 1].vehicle_id != 0 &&
          detections[i].vehicle_id < detections[i - 1].vehicle_id) {
        unordered = true;
      }
    }
    clutter_not_last += vehicle_after_clutter;
    ids_out_of_order += unordered;
  }
  EXPECT_GT(clutter_not_last, 100);
  EXPECT_GT(ids_out_of_order, 150);
}

// --- Validation --------------------------------------------------------------------------------

GTEST_TEST(RadarModel, InvalidParametersGiveErrorsNamingTheParameterAndValue) {
  std::string why;
  EXPECT_TRUE(RadarOptions{}.IsValid(&why)) << why;
  struct Case {
    std::function<void(RadarOptions&)> change;
    std::string message;
  };
  const std::vector<Case> cases = {
      {[](RadarOptions& o) { o.max_range_m = -5; }, "radar.max_range_m must be > 0 metres, got -5"},
      {[](RadarOptions& o) { o.min_range_m = -1; },
       "radar.min_range_m must be >= 0 metres, got -1"},
      {[](RadarOptions& o) { o.min_range_m = 250; },
       "radar.min_range_m must be < radar.max_range_m (200 metres), got 250"},
      {[](RadarOptions& o) { o.azimuth_fov_deg = 190; },
       "radar.azimuth_fov_deg must be in (0, 180] degrees, got 190"},
      {[](RadarOptions& o) { o.azimuth_fov_deg = 0; },
       "radar.azimuth_fov_deg must be in (0, 180] degrees, got 0"},
      {[](RadarOptions& o) { o.pd_at_max_range = 1.5; },
       "radar.pd_at_max_range must be in (0, 1), got 1.5"},
      {[](RadarOptions& o) { o.pd_at_max_range = -0.1; },
       "radar.pd_at_max_range must be in (0, 1), got -0.1"},
      {[](RadarOptions& o) { o.range_sigma_m = NAN; },
       "radar.range_sigma_m must be >= 0 metres, got nan"},
      {[](RadarOptions& o) { o.azimuth_sigma_deg = -0.3; },
       "radar.azimuth_sigma_deg must be >= 0 degrees, got -0.3"},
      {[](RadarOptions& o) { o.reference_rcs_m2 = 0; },
       "radar.reference_rcs_m2 must be > 0 m^2, got 0"},
      {[](RadarOptions& o) { o.detection_noise_sigma_db = 0; },
       "radar.detection_noise_sigma_db must be > 0 dB, got 0"},
      {[](RadarOptions& o) { o.min_radial_speed_mps = -0.1; },
       "radar.min_radial_speed_mps must be >= 0 m/s, got -0.1"},
      {[](RadarOptions& o) { o.rcs_by_class[2].sigma_dbsm = -2; },
       "radar.rcs_by_class[truck].sigma_dbsm must be >= 0 dB, got -2"},
      {[](RadarOptions& o) { o.scatter_sigma_m[3] = INFINITY; },
       "radar.scatter_sigma_m[truck_trailer] must be >= 0 metres, got inf"},
      {[](RadarOptions& o) { o.multi_detection_spacing_m = 0; },
       "radar.multi_detection_spacing_m must be > 0 metres, got 0"},
      {[](RadarOptions& o) { o.max_detections_per_vehicle = 0; },
       "radar.max_detections_per_vehicle must be in [1, 64], got 0"},
      {[](RadarOptions& o) { o.clutter_mean_per_scan = -1; },
       "radar.clutter_mean_per_scan must be in [0, 10000] detections per scan, got -1"},
      {[](RadarOptions& o) { o.clutter_static_fraction = 1.2; },
       "radar.clutter_static_fraction must be in [0, 1], got 1.2"},
  };
  for (const Case& c : cases) {
    RadarOptions o;
    c.change(o);
    why.clear();
    EXPECT_FALSE(o.IsValid(&why));
    EXPECT_EQ(why, c.message);
    try {
      RadarModel model(o, LevelRadar());
      ADD_FAILURE() << "no error for: " << c.message;
    } catch (const Error& e) {
      EXPECT_EQ(std::string(e.what()), c.message);
    }
  }
  Eigen::Isometry3d scaled = LevelRadar();
  scaled.linear() *= 1.1;
  try {
    RadarModel model(RadarOptions{}, scaled);
    ADD_FAILURE() << "no error for a scaled pose";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("T_world_radar: rotation is not orthonormal"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(
      RadarModel(RadarOptions{}, LevelRadar(), {{Eigen::Vector2d(0, 0), Eigen::Vector2d(NAN, 1)}}),
      Error);
  WorldState world;
  world.vehicles = {Oncoming(1, 50, 0), Oncoming(0, 60, 0)};
  try {
    RadarModel(RadarOptions{}, LevelRadar()).Scan(world, 1);
    ADD_FAILURE() << "no error for vehicle id 0";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "radar scan: vehicle id 0 is reserved for clutter (vehicle 1 of the world state)");
  }
}

// --- Golden output ---------------------------------------------------------------------------

// Every field of every detection of a few scans of dense traffic (occlusion, merging, several
// detections per vehicle, clutter on the barriers), as printed text, hashed. A change to the
// scan that moves any detection, or the order of its random draws, changes the hash: such a
// change must be deliberate, and comes with a new generator version (core/random.h) and this
// value updated. Tied to this platform's libm (Debian 12, x86-64).
GTEST_TEST(RadarModel, GoldenScansOfDenseTraffic) {
  const RadarModel model(RadarOptions{}, GantryRadar(), BarrierSegments(RoadGeometry{RoadSpec{}}));
  std::string text;
  std::size_t detections = 0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    for (const Detection& d : model.Scan(Highway(seed, 150), seed)) {
      char line[200];
      std::snprintf(line, sizeof(line), "%.6f %.6f %.6f %.6f %.6f %.6f %.6f %u\n", d.position_m.x(),
                    d.position_m.y(), d.position_m.z(), d.velocity_mps.x(), d.velocity_mps.y(),
                    d.radial_velocity_mps, d.rcs_dbsm, d.vehicle_id);
      text += line;
      ++detections;
    }
  }
  EXPECT_EQ(detections, 261u);
  EXPECT_EQ(HashText(text), 13891883105273951058ull) << text.substr(0, 400);
}

// --- Roadside structures -----------------------------------------------------------------------

// A radar 0.5 m up on a car at the origin driving east at 10 m/s. A street light at (30, -6)
// reflects where it stands, as a static thing (range rate minus the car's speed along the line
// of sight, no motion-compensated velocity), and reports no vehicle; a building across the road
// ahead hides a car behind it, which is seen once the building is gone.
GTEST_TEST(RadarModel, RoadsideObjectsReflectAndOccludeAsStaticStructures) {
  RadarOptions o = FixedRcsOptions();
  o.min_radial_speed_mps = 0;
  o.range_sigma_m = o.azimuth_sigma_deg = o.velocity_sigma_mps = o.radial_velocity_sigma_mps = 0;
  o.azimuth_fov_deg = 100;
  o.zero_z = true;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(0, 0, 0.5);
  const Eigen::Vector3d v_radar(10, 0, 0);
  RadarModel model(o, T);
  model.SetPose(T, v_radar);
  RoadsideObject pole;
  pole.kind = RoadsideKind::kPole;
  pole.centre_m = Eigen::Vector2d(30, -6);
  pole.length_m = pole.width_m = 0.25;
  pole.rcs_dbsm = 15;  // well above the detection threshold at 30 m
  RoadsideObject building;
  building.kind = RoadsideKind::kBuilding;
  building.centre_m = Eigen::Vector2d(60, 0);
  building.heading_deg = 90;  // its length across the line of sight
  building.length_m = 30;
  building.width_m = 10;
  building.height_m = 12;
  building.rcs_dbsm = 15;
  WorldState world;
  Vehicle behind = PointTarget(7, 90, 0);
  behind.length_m = 4.5, behind.width_m = 1.8;
  world.vehicles = {behind};

  auto count = [&](const RadarModel& m, int* at_pole, int* on_building, int* vehicle) {
    Rng rng(11);
    *at_pole = *on_building = *vehicle = 0;
    for (int scan = 0; scan < 50; ++scan) {
      for (const Detection& d : m.Scan(world, rng)) {
        const Eigen::Vector3d w = T * d.position_m;
        if (d.vehicle_id == 7) {
          ++*vehicle;
          continue;
        }
        EXPECT_EQ(d.vehicle_id, 0u);
        if ((w.head<2>() - pole.centre_m).norm() < 0.5) {
          ++*at_pole;
          EXPECT_NEAR(d.radial_velocity_mps, -v_radar.dot(d.position_m.normalized()), 1e-6);
          EXPECT_NEAR(d.velocity_mps.norm(), 0.0, 1e-9);
        } else if (std::abs(w.x() - 55) < 0.5) {
          ++*on_building;  // on its face towards the radar
        }
      }
    }
  };
  int at_pole = 0, on_building = 0, vehicle = 0;
  count(model, &at_pole, &on_building, &vehicle);
  EXPECT_EQ(at_pole, 0);
  EXPECT_GT(vehicle, 40);  // nothing in its way yet

  model.SetRoadside({pole, building});
  count(model, &at_pole, &on_building, &vehicle);
  EXPECT_GT(at_pole, 45);
  EXPECT_GT(on_building, 45);
  EXPECT_EQ(vehicle, 0);

  model.SetRoadside({pole});
  count(model, &at_pole, &on_building, &vehicle);
  EXPECT_GT(at_pole, 45);
  EXPECT_EQ(on_building, 0);
  EXPECT_GT(vehicle, 40);

  pole.length_m = 0;
  EXPECT_THROW(model.SetRoadside({pole}), Error);
}

}  // namespace
}  // namespace radcam::radar
