#include "radcam/scenarios/scenario.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "radcam/core/error.h"
#include "radcam/core/file.h"
#include "radcam/core/format.h"
#include "radcam/core/rotation.h"

#ifndef RADCAM_SCENARIO_DIR
#error "RADCAM_SCENARIO_DIR must name the folder of the built-in scenarios"
#endif

namespace radcam {
namespace {

Eigen::Matrix3d Rz(double deg) {
  return Eigen::AngleAxisd(deg * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}
Eigen::Matrix3d Ry(double deg) {
  return Eigen::AngleAxisd(deg * M_PI / 180, Eigen::Vector3d::UnitY()).toRotationMatrix();
}
Eigen::Matrix3d Rx(double deg) {
  return Eigen::AngleAxisd(deg * M_PI / 180, Eigen::Vector3d::UnitX()).toRotationMatrix();
}

bool IsHexColour(const std::string& s) {
  if (s.size() != 7 || s[0] != '#') return false;
  for (std::size_t i = 1; i < 7; ++i) {
    if (!std::isxdigit(static_cast<unsigned char>(s[i]))) return false;
  }
  return true;
}

// Checks collect the first problem into *why.
// SUMO's parameters: -1 keeps SUMO's default, anything else must lie in [lo, hi].
void DefaultOr(const Validator& c, const std::string& key, double v, double lo, double hi,
               const char* unit) {
  if (v != -1.0) c.InRange(key, v, lo, hi, std::string(unit).append(" (or -1 for SUMO's default)"));
}

void CheckClass(const Validator& c, const std::string& key, const VehicleClassSpec& v) {
  c.NonNegative(key + ".share", v.share, "");
  c.Positive(key + ".length_m", v.length_m, "metres");
  c.NonNegative(key + ".length_sd_m", v.length_sd_m, "metres");
  c.Positive(key + ".width_m", v.width_m, "metres");
  c.NonNegative(key + ".width_sd_m", v.width_sd_m, "metres");
  c.Positive(key + ".height_m", v.height_m, "metres");
  c.NonNegative(key + ".height_sd_m", v.height_sd_m, "metres");
  if (v.length_m - 2 * v.length_sd_m <= 0 || v.width_m - 2 * v.width_sd_m <= 0 ||
      v.height_m - 2 * v.height_sd_m <= 0) {
    c.Fail(key, ": a size minus two standard deviations must stay > 0 metres");
  }
  c.Positive(key + ".desired_speed_kmh", v.desired_speed_kmh, "km/h");
  c.NonNegative(key + ".desired_speed_sd_kmh", v.desired_speed_sd_kmh, "km/h");
  c.Positive(key + ".max_speed_kmh", v.max_speed_kmh, "km/h");
  if (v.colours.empty()) c.Fail(key + ".colours", " must list at least one colour");
  for (std::size_t i = 0; i < v.colours.size(); ++i) {
    if (!IsHexColour(v.colours[i])) {
      c.Fail(key + ".colours[" + std::to_string(i) + "]",
             " must be \"#rrggbb\", got '" + v.colours[i] + "'");
    }
  }
  if (!v.colour_weights.empty() && v.colour_weights.size() != v.colours.size()) {
    c.Fail(key + ".colour_weights", " has " + std::to_string(v.colour_weights.size()) +
                                        " entries for " + std::to_string(v.colours.size()) +
                                        " colours");
  }
  for (std::size_t i = 0; i < v.colour_weights.size(); ++i) {
    c.NonNegative(key + ".colour_weights[" + std::to_string(i) + "]", v.colour_weights[i], "");
  }
}

void CheckPose(const Validator& c, const std::string& key, const SensorPose& p) {
  c.InRange(key + ".yaw_deg", p.yaw_deg, -90, 90, "degrees");
  c.InRange(key + ".pitch_deg", p.pitch_deg, -60, 89, "degrees");
  c.InRange(key + ".roll_deg", p.roll_deg, -45, 45, "degrees");
  c.InRange(key + ".along_m", p.along_m, -50, 50, "metres");
}

// A sensor on the ego must sit on its hull (a box grown by half a metre for mirrors, roof racks
// and bumpers), and look no further round than a rear-facing radar does.
void CheckMount(const Validator& c, const std::string& key, const MountPose& m,
                const EgoSpec& ego) {
  constexpr double kMargin = 0.5;
  const double x0 = -ego.rear_axle_m - kMargin, x1 = ego.length_m - ego.rear_axle_m + kMargin;
  const double y1 = ego.width_m / 2 + kMargin, z1 = ego.height_m + kMargin;
  auto outside = [&](const char* axis, double v, double lo, double hi) {
    if (!(v >= lo && v <= hi)) {
      c.Fail(key + "." + axis, " is " + FormatNumber(v) +
                                   ", outside the ego's hull grown by 0.5 m (" + FormatNumber(lo) +
                                   " to " + FormatNumber(hi) + " metres in the body frame)");
    }
  };
  outside("x_m", m.x_m, x0, x1);
  outside("y_m", m.y_m, -y1, y1);
  outside("z_m", m.z_m, 0.1, z1);
  c.InRange(key + ".yaw_deg", m.yaw_deg, -180, 180, "degrees");
  c.InRange(key + ".pitch_deg", m.pitch_deg, -60, 89, "degrees");
  c.InRange(key + ".roll_deg", m.roll_deg, -45, 45, "degrees");
}

void ValidateEgo(const Validator& c, const Scenario& s, double road_length_m) {
  const EgoSpec& e = s.ego;
  c.InRange("length_m", e.length_m, 2, 20, "metres");
  c.InRange("width_m", e.width_m, 1, 3, "metres");
  c.InRange("height_m", e.height_m, 1, 4.5, "metres");
  c.InRange("rear_axle_m", e.rear_axle_m, 0, e.length_m, "metres (within the ego's length)");
  c.InRange("desired_speed_kmh", e.desired_speed_kmh, 5, 250, "km/h");
  c.InRange("depart_lane", e.depart_lane, 0, s.road.lanes_per_direction - 1,
            "(a lane of the forward carriageway, 0 the outermost)");
  c.InRange("camera_delay_s", e.camera_delay_s, -0.5, 0.5, "seconds");
  if (!c.ok()) return;
  CheckMount(c, "camera_mount", e.camera_mount, e);
  CheckMount(c, "radar_mount", e.radar_mount, e);
  if (!s.sumo_net_file.empty()) {
    if (s.traffic.forward_route.empty()) {
      c.Fail("enabled",
             ": with sumo_net_file the ego drives traffic.forward_route, which is empty");
    }
    return;
  }
  c.InRange("depart_m", e.depart_m, 0, road_length_m - 10, "metres (on the road)");
  // Where it would be at the last frame if it drove its desired speed throughout: it must not
  // run off the end of the road (SUMO would take it out of the simulation).
  const double travel =
      s.sampling.frames_per_episode * s.sampling.frame_interval_s * e.desired_speed_kmh / 3.6;
  if (e.depart_m + travel + e.length_m > road_length_m) {
    c.Fail("desired_speed_kmh",
           " (" + FormatNumber(e.desired_speed_kmh) + ") over sampling.frames_per_episode x " +
               "sampling.frame_interval_s drives the ego up to " +
               FormatNumber(std::round(travel)) + " m from ego.depart_m " +
               FormatNumber(e.depart_m) + ", beyond the road's end at " +
               FormatNumber(road_length_m) + " m: lengthen road.length_m or shorten the episode");
  }
}

// NOLINTNEXTLINE(readability-function-size): allowlisted
VehicleClassSpec Class(double share, double l, double l_sd, double w, double w_sd, double h,
                       double h_sd, double v, double v_sd, double v_max,
                       std::vector<std::string> colours, std::vector<double> weights) {
  VehicleClassSpec c;
  c.share = share;
  c.length_m = l;
  c.length_sd_m = l_sd;
  c.width_m = w;
  c.width_sd_m = w_sd;
  c.height_m = h;
  c.height_sd_m = h_sd;
  c.desired_speed_kmh = v;
  c.desired_speed_sd_kmh = v_sd;
  c.max_speed_kmh = v_max;
  c.colours = std::move(colours);
  c.colour_weights = std::move(weights);
  return c;
}

}  // namespace

const std::vector<std::pair<Weather, std::string_view>>& EnumNames(Weather) {
  static const std::vector<std::pair<Weather, std::string_view>> names = {
      {Weather::kClear, "clear"},
      {Weather::kOvercast, "overcast"},
      {Weather::kHaze, "haze"},
      {Weather::kFog, "fog"},
      {Weather::kRain, "rain"}};
  return names;
}

// Car colours: roughly the German registrations' mix (grey, black, white, silver, blue, red).
VehicleClassSpec VehicleClasses::DefaultCar() {
  return Class(0.811, 4.6, 0.35, 1.82, 0.07, 1.48, 0.08, 130, 18, 200,
               {"#8a8d91", "#1b1c1e", "#e8e8e6", "#c3c6c8", "#1f3a66", "#8c1c1c"},
               {30, 25, 18, 12, 9, 6});
}
VehicleClassSpec VehicleClasses::DefaultVan() {
  return Class(0.115, 5.6, 0.5, 2.05, 0.08, 2.4, 0.25, 120, 12, 160,
               {"#f2f2f0", "#c3c6c8", "#8a8d91", "#1f3a66"}, {60, 15, 15, 10});
}
// Heavy vehicles are held to 80 km/h but drive at their 90 km/h limiter (buses: 100 km/h).
VehicleClassSpec VehicleClasses::DefaultTruck() {
  return Class(0.025, 9.5, 1.5, 2.5, 0.03, 3.4, 0.3, 85, 4, 90,
               {"#f2f2f0", "#c3c6c8", "#1f3a66", "#8c1c1c", "#2f5f2f"}, {50, 15, 15, 10, 10});
}
VehicleClassSpec VehicleClasses::DefaultTruckTrailer() {
  return Class(0.040, 16.5, 0.9, 2.55, 0.0, 3.9, 0.1, 85, 4, 90,
               {"#f2f2f0", "#c3c6c8", "#1f3a66", "#8c1c1c", "#d9a21b"}, {50, 20, 12, 10, 8});
}
VehicleClassSpec VehicleClasses::DefaultBus() {
  return Class(0.009, 12.8, 1.0, 2.55, 0.0, 3.5, 0.25, 98, 3, 100,
               {"#f2f2f0", "#d9a21b", "#1f3a66", "#8c1c1c"}, {40, 20, 20, 20});
}

const VehicleClassSpec& VehicleClasses::Of(VehicleClass c) const {
  switch (c) {
    case VehicleClass::kCar:
      return car;
    case VehicleClass::kVan:
      return van;
    case VehicleClass::kTruck:
      return truck;
    case VehicleClass::kTruckTrailer:
      return truck_trailer;
    case VehicleClass::kBus:
      return bus;
  }
  return car;
}

CameraModel CameraSpec::Model() const {
  CameraModel m;
  if (fx_px == 0 && fy_px == 0 && cx_px == 0 && cy_px == 0) {
    m = CameraModel::FromFocalLength(focal_length_mm, pixel_size_um, width_px, height_px);
  } else {
    m.width = width_px;
    m.height = height_px;
    m.fx = fx_px;
    m.fy = fy_px;
    m.cx = cx_px;
    m.cy = cy_px;
  }
  m.distortion = Distortion::FromList(distortion);
  return m;
}

bool Scenario::IsValid(std::string* why) const {
  const Validator v;
  Validate(v);
  return v.Report(why);
}

void Scenario::Validate(const Validator& c) const {
  if (name.empty()) c.Fail("name", " must not be empty");
  road.Validate(c.Scope("road"));
  if (!c.ok()) return;
  const RoadGeometry geometry(road);

  const TrafficSpec& t = traffic;
  c.NonNegative("traffic.flow_forward_veh_h", t.flow_forward_veh_h, "vehicles per hour");
  c.NonNegative("traffic.flow_backward_veh_h", t.flow_backward_veh_h, "vehicles per hour");
  if (t.flow_forward_veh_h + t.flow_backward_veh_h <= 0) c.Fail("traffic", ": both flows are zero");
  c.InRange("traffic.speed_limit_kmh", t.speed_limit_kmh, 10, 300, "km/h");
  c.InRange("traffic.step_length_s", t.step_length_s, 0.001, 1.0, "seconds");
  c.NonNegative("traffic.warmup_s", t.warmup_s, "seconds");
  c.InRange("traffic.type_variants_per_class", t.type_variants_per_class, 1, 100, "");
  double share_sum = 0;
  for (int i = 0; i < kNumVehicleClasses; ++i) {
    const auto vc = static_cast<VehicleClass>(i);
    CheckClass(c, "traffic.classes." + std::string(ToString(vc)), t.classes.Of(vc));
    share_sum += t.classes.Of(vc).share;
  }
  if (!(share_sum > 0)) c.Fail("traffic.classes", ": the shares sum to zero");
  DefaultOr(c, "traffic.tau_s", t.tau_s, 0.01, 10, "seconds");
  DefaultOr(c, "traffic.sigma", t.sigma, 0, 1, "");
  DefaultOr(c, "traffic.accel_mps2", t.accel_mps2, 0.1, 20, "m/s^2");
  DefaultOr(c, "traffic.decel_mps2", t.decel_mps2, 0.1, 20, "m/s^2");
  c.InRange("traffic.parked_per_km", t.parked_per_km, 0, 200, "cars per km and side");
  if (t.parked_per_km > 0 && road.verge_width_m < t.classes.car.width_m + 0.3) {
    c.Fail("traffic.parked_per_km",
           " (" + FormatNumber(t.parked_per_km) + ") needs a verge wider than a car: road." +
               "verge_width_m is " + FormatNumber(road.verge_width_m) + " m");
  }

  if (!sumo_net_file.empty()) {
    if (!std::filesystem::is_regular_file(sumo_net_file)) {
      c.Fail("sumo_net_file", " '" + sumo_net_file + "' is not a file");
    }
    if (t.forward_route.empty() && t.backward_route.empty()) {
      c.Fail("traffic.forward_route", ": with sumo_net_file, name the edges of at least one route");
    }
    if (t.forward_route.empty() && t.flow_forward_veh_h > 0) {
      c.Fail("traffic.forward_route",
             " is empty but traffic.flow_forward_veh_h is " + FormatNumber(t.flow_forward_veh_h));
    }
    if (t.backward_route.empty() && t.flow_backward_veh_h > 0) {
      c.Fail("traffic.backward_route",
             " is empty but traffic.flow_backward_veh_h is " + FormatNumber(t.flow_backward_veh_h));
    }
  } else if (!t.forward_route.empty() || !t.backward_route.empty()) {
    c.Fail("traffic.forward_route", ": routes are only for a user network (sumo_net_file)");
  }

  roadside.Validate(c.Scope("roadside"));

  const StationSpec& s = station;
  c.InRange("station.station_m", s.station_m, 0, geometry.length_m(), "metres (the road's length)");
  c.InRange("station.gantry_height_m", s.gantry_height_m, 1, 50, "metres");
  const CameraSpec& cam = s.camera;
  c.InRange("station.camera.width_px", cam.width_px, 16, 16384, "pixels");
  c.InRange("station.camera.height_px", cam.height_px, 16, 16384, "pixels");
  const bool pixels = cam.fx_px != 0 || cam.fy_px != 0 || cam.cx_px != 0 || cam.cy_px != 0;
  if (pixels) {
    c.Positive("station.camera.fx_px", cam.fx_px, "pixels");
    c.Positive("station.camera.fy_px", cam.fy_px, "pixels");
    c.InRange("station.camera.cx_px", cam.cx_px, -0.5, cam.width_px - 0.5, "pixels");
    c.InRange("station.camera.cy_px", cam.cy_px, -0.5, cam.height_px - 0.5, "pixels");
  } else {
    c.Positive("station.camera.focal_length_mm", cam.focal_length_mm, "millimetres");
    c.Positive("station.camera.pixel_size_um", cam.pixel_size_um, "micrometres");
  }
  Distortion::ValidateList(c, "station.camera.distortion", cam.distortion);
  CheckPose(c, "station.camera.pose", cam.pose);
  CheckPose(c, "station.radar.pose", s.radar.pose);
  s.radar.model.Validate(c.Scope("station.radar.model"));
  for (const auto& [key, pose] : {std::pair{"station.camera.pose", cam.pose},
                                  std::pair{"station.radar.pose", s.radar.pose}}) {
    if (s.gantry_height_m + pose.height_m < 0.5) {
      c.Fail(
          std::string(key) + ".height_m",
          " (" + FormatNumber(pose.height_m) + ") puts the sensor less than 0.5 m above the road");
    }
    const double half = road.HalfWidthM() + 20;
    c.InRange(std::string(key) + ".lateral_m", pose.lateral_m, -half, half, "metres");
  }

  if (ego.enabled) ValidateEgo(c.Scope("ego"), *this, geometry.length_m());

  const EnvironmentSpec& env = environment;
  c.InRange("environment.time_of_day_h", env.time_of_day_h, 0, 23.999, "hours");
  if (env.fog_visibility_m != -1.0) {
    c.InRange("environment.fog_visibility_m", env.fog_visibility_m, 10, 1e6,
              "metres (or -1: the weather's)");
  }
  c.InRange("environment.road_wetness", env.road_wetness, 0, 1, "(0: dry, 1: wet)");
  env.effects.Validate(c.Scope("environment"));

  const SamplingSpec& p = sampling;
  c.InRange("sampling.episodes", p.episodes, 1, 1e6, "");
  c.InRange("sampling.frames_per_episode", p.frames_per_episode, 1, 1e7, "");
  c.InRange("sampling.frame_interval_s", p.frame_interval_s, t.step_length_s, 3600,
            "seconds (at least one SUMO step)");
  c.InRange("sampling.image_width_px", p.image_width_px, 16, cam.width_px, "pixels");
  c.InRange("sampling.image_height_px", p.image_height_px, 16, cam.height_px, "pixels");
  c.InRange("sampling.supersampling", p.supersampling, 1, 4, "");
  c.InRange("sampling.multisampling", p.multisampling, 1, 16, "");
}

namespace {

// The viewing frame at the gantry: x along the road in the viewing direction, y left, z up.
Eigen::Isometry3d ViewFrame(const Scenario& s, const SensorPose& pose) {
  const RoadGeometry road(s.road);
  const double heading = road.TravelHeadingDeg(s.station.view, s.station.station_m);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Rz(heading);
  const Eigen::Vector2d base = road.PointAt(s.station.station_m, pose.lateral_m);
  const Eigen::Vector2d forward = T.linear().col(0).head<2>();
  const Eigen::Vector2d xy = base + pose.along_m * forward;
  T.translation() = Eigen::Vector3d(xy.x(), xy.y(), s.station.gantry_height_m + pose.height_m);
  return T;
}

}  // namespace

namespace {

// An ego rig at rest where it departs: the body frame on the forward carriageway's reference
// line at ego.depart_m, along the traffic.
Eigen::Isometry3d NominalEgo(const Scenario& s) {
  const RoadGeometry road(s.road);
  const double at = std::clamp(s.ego.depart_m, 0.0, road.length_m());
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Rz(road.TravelHeadingDeg(Carriageway::kForward, at));
  const Eigen::Vector2d p = road.PointAt(at);
  T.translation() = Eigen::Vector3d(p.x(), p.y(), 0.0);
  return T;
}

}  // namespace

Eigen::Isometry3d Scenario::T_world_camera() const {
  if (ego.enabled) return NominalEgo(*this) * T_ego_camera();
  const SensorPose& pose = station.camera.pose;
  Eigen::Isometry3d T = ViewFrame(*this, pose);
  // Camera axes (x right, y down, z forward) in the viewing frame (x forward, y left, z up).
  Eigen::Matrix3d base;
  base << 0, 0, 1,  //
      -1, 0, 0,     //
      0, -1, 0;
  // Looking down by pitch is a negative rotation about the camera's x (right) axis.
  T.linear() = T.linear() * Rz(pose.yaw_deg) * base * Rx(-pose.pitch_deg) * Rz(pose.roll_deg);
  return T;
}

Eigen::Isometry3d Scenario::T_world_radar() const {
  if (ego.enabled) return NominalEgo(*this) * T_ego_radar();
  const SensorPose& pose = station.radar.pose;
  Eigen::Isometry3d T = ViewFrame(*this, pose);
  // Radar axes (x boresight, y left, z up) start on the viewing frame's; looking down is a
  // positive rotation about y.
  T.linear() = T.linear() * Rz(pose.yaw_deg) * Ry(pose.pitch_deg) * Rx(pose.roll_deg);
  return T;
}

Eigen::Isometry3d Scenario::T_camera_radar() const {
  return T_world_camera().inverse() * T_world_radar();
}

namespace {

Eigen::Isometry3d MountFrame(const MountPose& m) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(m.x_m, m.y_m, m.z_m);
  return T;
}

}  // namespace

Eigen::Isometry3d Scenario::T_ego_camera() const {
  const MountPose& m = ego.camera_mount;
  Eigen::Isometry3d T = MountFrame(m);
  Eigen::Matrix3d base;  // as T_world_camera: camera x right, y down, z forward
  base << 0, 0, 1,       //
      -1, 0, 0,          //
      0, -1, 0;
  T.linear() = Rz(m.yaw_deg) * base * Rx(-m.pitch_deg) * Rz(m.roll_deg);
  return T;
}

Eigen::Isometry3d Scenario::T_ego_radar() const {
  const MountPose& m = ego.radar_mount;
  Eigen::Isometry3d T = MountFrame(m);
  T.linear() = Rz(m.yaw_deg) * Ry(m.pitch_deg) * Rx(m.roll_deg);
  return T;
}

Eigen::Isometry3d Scenario::T_world_ego(const Vehicle& v, double dt_s) const {
  const Eigen::Vector2d forward = v.Forward();
  // The simulation reports the footprint's centre; the body frame sits below the rear axle.
  const Eigen::Vector2d origin =
      v.centre_m.head<2>() + (ego.rear_axle_m - v.length_m / 2 + v.speed_mps * dt_s) * forward;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Rz(v.heading_deg);
  T.translation() = Eigen::Vector3d(origin.x(), origin.y(), v.centre_m.z());
  return T;
}

ScenarioFile ScenarioFile::Open(const std::string& name_or_path) {
  namespace fs = std::filesystem;
  if (fs::is_regular_file(name_or_path))
    return ScenarioFile(ConfigDocument::FromFile(name_or_path));
  const fs::path builtin = fs::path(BuiltinScenarioDir()) / (name_or_path + ".yaml");
  if (name_or_path.find('/') == std::string::npos && fs::is_regular_file(builtin)) {
    return ScenarioFile(ConfigDocument::FromFile(builtin.string()));
  }
  std::string names;
  for (const auto& n : BuiltinScenarioNames()) names += (names.empty() ? "" : ", ") + n;
  throw Error("no scenario file '" + name_or_path + "' and no built-in scenario of that name (" +
              "built-in: " + names + ")");
}

ScenarioFile ScenarioFile::FromString(const std::string& yaml, const std::string& name) {
  return ScenarioFile(ConfigDocument::FromString(yaml, name));
}

void ScenarioFile::Set(const std::string& assignment) { doc_.Override(assignment); }

Scenario ScenarioFile::Episode(int episode) const {
  std::uint64_t seed = 0;
  if (const auto text = doc_.ScalarAt("sampling.seed")) {
    try {
      seed = std::stoull(*text);
    } catch (const std::exception&) {
      // Left to the reader, which names the key and the value.
    }
  }
  Rng rng(DeriveSeed(seed, Stream::kScenarioDraws, static_cast<std::uint64_t>(episode)));
  Scenario s;
  std::vector<DrawnValue> drawn;
  const ConfigDocument resolved = doc_.Resolve(rng, &drawn);
  resolved.Read(&s);
  if (episode < 0 || episode >= s.sampling.episodes) {
    throw Error(doc_.OriginOf("sampling.episodes") + ": episode " + std::to_string(episode) +
                " does not exist (sampling.episodes = " + std::to_string(s.sampling.episodes) +
                ")");
  }
  // A relative network path is relative to the scenario file (or the working folder when the
  // scenario did not come from a file).
  if (!s.sumo_net_file.empty() && std::filesystem::path(s.sumo_net_file).is_relative() &&
      std::filesystem::is_regular_file(doc_.name())) {
    s.sumo_net_file = (std::filesystem::path(doc_.name()).parent_path() / s.sumo_net_file)
                          .lexically_normal()
                          .string();
  }
  const Validator v;
  s.Validate(v);
  if (!v.ok()) resolved.ThrowInvalid(v);
  s.episode = episode;
  s.drawn = std::move(drawn);
  return s;
}

std::string BuiltinScenarioDir() {
  if (const char* dir = std::getenv("RADCAM_SCENARIO_DIR")) return dir;
  return RADCAM_SCENARIO_DIR;
}

std::vector<std::string> BuiltinScenarioNames() { return YamlNamesIn(BuiltinScenarioDir()); }

std::string ToYaml(const Scenario& scenario) {
  Scenario copy = scenario;
  return ToYaml(copy);
}

}  // namespace radcam
