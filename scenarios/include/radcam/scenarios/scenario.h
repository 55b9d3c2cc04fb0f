#pragma once

// A scenario: the road, the traffic, the sensor station, the environment and the sampling of one
// episode, fully resolved (no distributions left). docs/scenario.md documents every key.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "radcam/core/camera.h"
#include "radcam/core/camera_effects.h"
#include "radcam/core/config.h"
#include "radcam/core/road.h"
#include "radcam/core/roadside.h"
#include "radcam/core/validator.h"
#include "radcam/core/world_state.h"
#include "radcam/radar_model/radar_options.h"

namespace radcam {

// One vehicle class of the traffic mix. Sizes are drawn per vehicle type variant from normal
// distributions truncated at two standard deviations.
struct VehicleClassSpec {
  double share = 0.0;  // of the flow; the shares of all classes are normalised
  double length_m = 4.6;
  double length_sd_m = 0.35;
  double width_m = 1.82;
  double width_sd_m = 0.07;
  double height_m = 1.48;
  double height_sd_m = 0.08;
  double desired_speed_kmh = 130.0;  // mean of the free-flow speed the drivers want
  double desired_speed_sd_kmh = 18.0;
  double max_speed_kmh = 200.0;  // the vehicle's (or its limiter's) top speed
  // Body colours as "#rrggbb" with relative weights (empty weights: all equal).
  std::vector<std::string> colours = {"#8a8d91", "#1b1c1e", "#e8e8e6",
                                      "#c3c6c8", "#1f3a66", "#8c1c1c"};
  std::vector<double> colour_weights = {30, 25, 18, 12, 9, 6};

  template <class A>
  void Serialize(A* a) {
    a->Visit("share", &share);
    a->Visit("length_m", &length_m);
    a->Visit("length_sd_m", &length_sd_m);
    a->Visit("width_m", &width_m);
    a->Visit("width_sd_m", &width_sd_m);
    a->Visit("height_m", &height_m);
    a->Visit("height_sd_m", &height_sd_m);
    a->Visit("desired_speed_kmh", &desired_speed_kmh);
    a->Visit("desired_speed_sd_kmh", &desired_speed_sd_kmh);
    a->Visit("max_speed_kmh", &max_speed_kmh);
    a->Visit("colours", &colours);
    a->Visit("colour_weights", &colour_weights);
  }
};

struct VehicleClasses {
  VehicleClassSpec car = DefaultCar();
  VehicleClassSpec van = DefaultVan();
  VehicleClassSpec truck = DefaultTruck();
  VehicleClassSpec truck_trailer = DefaultTruckTrailer();
  VehicleClassSpec bus = DefaultBus();

  const VehicleClassSpec& Of(VehicleClass c) const;

  // Defaults: A9 near Munich, ~7.4 % heavy vehicles (docs/sensors.md); sizes after SUMO's
  // defaults and EU limits (width 2.55 m, height 4 m, articulated 16.5 m).
  static VehicleClassSpec DefaultCar();
  static VehicleClassSpec DefaultVan();
  static VehicleClassSpec DefaultTruck();
  static VehicleClassSpec DefaultTruckTrailer();
  static VehicleClassSpec DefaultBus();

  template <class A>
  void Serialize(A* a) {
    a->Visit("car", &car);
    a->Visit("van", &van);
    a->Visit("truck", &truck);
    a->Visit("truck_trailer", &truck_trailer);
    a->Visit("bus", &bus);
  }
};

struct TrafficSpec {
  double flow_forward_veh_h = 2400.0;   // vehicles per hour towards increasing s
  double flow_backward_veh_h = 2400.0;  // vehicles per hour towards decreasing s
  double speed_limit_kmh = 130.0;       // lane speed; desired speeds are relative to it
  double step_length_s = 0.1;           // SUMO step
  double warmup_s = 120.0;              // simulated before the first frame
  int type_variants_per_class = 8;      // vehicle types per class, each with drawn sizes
  VehicleClasses classes;
  // With road.sumo_net_file: the edges each carriageway's flow drives along (SUMO edge ids).
  std::vector<std::string> forward_route;
  std::vector<std::string> backward_route;
  // Car following: empty / negative means SUMO's default.
  std::string car_follow_model;  // e.g. "Krauss", "IDM"
  double tau_s = -1.0;           // desired time headway
  double sigma = -1.0;           // driver imperfection, 0..1
  double accel_mps2 = -1.0;
  double decel_mps2 = -1.0;
  // Parked cars (speed 0, sizes and colours of classes.car) along the outer edge of each
  // carriageway's shoulder, per km of road and side: what a car's radar sees most. They stand
  // in the verge, so the road should have one wide enough (and no outer barrier in the way).
  double parked_per_km = 0.0;

  template <class A>
  void Serialize(A* a) {
    a->Visit("flow_forward_veh_h", &flow_forward_veh_h);
    a->Visit("flow_backward_veh_h", &flow_backward_veh_h);
    a->Visit("speed_limit_kmh", &speed_limit_kmh);
    a->Visit("step_length_s", &step_length_s);
    a->Visit("warmup_s", &warmup_s);
    a->Visit("type_variants_per_class", &type_variants_per_class);
    a->Visit("classes", &classes);
    a->Visit("forward_route", &forward_route);
    a->Visit("backward_route", &backward_route);
    a->Visit("car_follow_model", &car_follow_model);
    a->Visit("tau_s", &tau_s);
    a->Visit("sigma", &sigma);
    a->Visit("accel_mps2", &accel_mps2);
    a->Visit("decel_mps2", &decel_mps2);
    a->Visit("parked_per_km", &parked_per_km);
  }
};

// Where a sensor sits on the gantry and where it looks, relative to the road at the station:
// the viewing frame has x along the road in the station's viewing direction, y to the left,
// z up. The sensor first looks along x, then turns by yaw (left positive), pitches down by
// pitch, and rolls by roll about its viewing axis (the camera's z, docs/conventions.md).
struct SensorPose {
  double along_m = 0.0;    // offset along the viewing direction from the gantry
  double lateral_m = 0.0;  // from the road's reference line, positive to the left of increasing s
  double height_m = 1.0;   // above the gantry beam (negative: hung below it)
  double yaw_deg = 0.0;
  double pitch_deg = 0.0;  // positive looks down
  double roll_deg = 0.0;

  template <class A>
  void Serialize(A* a) {
    a->Visit("along_m", &along_m);
    a->Visit("lateral_m", &lateral_m);
    a->Visit("height_m", &height_m);
    a->Visit("yaw_deg", &yaw_deg);
    a->Visit("pitch_deg", &pitch_deg);
    a->Visit("roll_deg", &roll_deg);
  }
};

struct CameraSpec {
  int width_px = 1920;  // Basler acA1920-50gc (Sony IMX174)
  int height_px = 1200;
  double focal_length_mm = 25.0;
  double pixel_size_um = 5.86;
  // Intrinsics in pixels instead of the focal length: all four or none (0).
  double fx_px = 0.0;
  double fy_px = 0.0;
  double cx_px = 0.0;
  double cy_px = 0.0;
  std::vector<double> distortion;  // OpenCV k1 k2 p1 p2 [k3], 4 or 5 values; empty: none
  SensorPose pose = {0.0, -4.0, 1.0, 0.0, 6.0, 0.0};

  CameraModel Model() const;

  template <class A>
  void Serialize(A* a) {
    a->Visit("width_px", &width_px);
    a->Visit("height_px", &height_px);
    a->Visit("focal_length_mm", &focal_length_mm);
    a->Visit("pixel_size_um", &pixel_size_um);
    a->Visit("fx_px", &fx_px);
    a->Visit("fy_px", &fy_px);
    a->Visit("cx_px", &cx_px);
    a->Visit("cy_px", &cy_px);
    a->Visit("distortion", &distortion);
    a->Visit("pose", &pose);
  }
};

struct RadarSpec {
  SensorPose pose = {0.0, -3.4, 0.6, 0.0, 1.0, 0.0};
  radar::RadarOptions model;  // docs/radar-model.md

  template <class A>
  void Serialize(A* a) {
    a->Visit("pose", &pose);
    a->Visit("model", &model);
  }
};

struct StationSpec {
  double station_m = 450.0;                  // gantry position along the road reference line
  Carriageway view = Carriageway::kForward;  // the sensors look along this carriageway's traffic
  double gantry_height_m = 8.0;              // top of the gantry beam above the road
  CameraSpec camera;
  RadarSpec radar;

  template <class A>
  void Serialize(A* a) {
    a->Visit("station_m", &station_m);
    a->Visit("view", &view);
    a->Visit("gantry_height_m", &gantry_height_m);
    a->Visit("camera", &camera);
    a->Visit("radar", &radar);
  }
};

// Where a sensor sits on the ego vehicle, in the ego's body frame: x forward, y left, z up, the
// origin on the road below the middle of the rear axle (the ego frame of nuScenes and aiMotive's
// calibration files). Turned like a station's sensor: first looking along x, then yaw (left
// positive), pitch (down positive), roll about the viewing axis.
struct MountPose {
  double x_m = 0.0;
  double y_m = 0.0;
  double z_m = 1.0;
  double yaw_deg = 0.0;
  double pitch_deg = 0.0;
  double roll_deg = 0.0;

  template <class A>
  void Serialize(A* a) {
    a->Visit("x_m", &x_m);
    a->Visit("y_m", &y_m);
    a->Visit("z_m", &z_m);
    a->Visit("yaw_deg", &yaw_deg);
    a->Visit("pitch_deg", &pitch_deg);
    a->Visit("roll_deg", &roll_deg);
  }
};

// Sensors on a vehicle that SUMO drives through the traffic (docs/scenario.md "Ego rigs"). With
// `enabled` the station's camera and radar keep their intrinsics and radar model but are mounted
// here instead of on the gantry, and each frame's extrinsic chains the ego's poses at the
// radar's and at the camera's time, as nuScenes' sample_data do.
struct EgoSpec {
  bool enabled = false;
  // The ego's hull (a box, metres) and where its body frame's origin is: rear_axle_m ahead of
  // the rear bumper.
  double length_m = 4.9;
  double width_m = 1.9;
  double height_m = 1.6;
  double rear_axle_m = 1.0;
  double desired_speed_kmh = 100.0;  // SUMO drives it at most this fast, in its traffic
  double depart_m = 50.0;            // where it enters its route, metres from the route's start
  int depart_lane = 0;               // 0: the outermost lane
  MountPose camera_mount = {1.7, 0.0, 1.5, 0.0, 0.0, 0.0};
  MountPose radar_mount = {3.4, 0.0, 0.5, 0.0, 0.0, 0.0};
  // The camera's exposure minus the radar scan's time (nuScenes CAM_FRONT vs RADAR_FRONT: 40-52
  // ms). Frames are at the radar's time; the world is moved on to the camera's for the image.
  double camera_delay_s = 0.045;

  template <class A>
  void Serialize(A* a) {
    a->Visit("enabled", &enabled);
    a->Visit("length_m", &length_m);
    a->Visit("width_m", &width_m);
    a->Visit("height_m", &height_m);
    a->Visit("rear_axle_m", &rear_axle_m);
    a->Visit("desired_speed_kmh", &desired_speed_kmh);
    a->Visit("depart_m", &depart_m);
    a->Visit("depart_lane", &depart_lane);
    a->Visit("camera_mount", &camera_mount);
    a->Visit("radar_mount", &radar_mount);
    a->Visit("camera_delay_s", &camera_delay_s);
  }
};

enum class Weather { kClear, kOvercast, kHaze, kFog, kRain };
const std::vector<std::pair<Weather, std::string_view>>& EnumNames(Weather);

// Light, weather and camera effects for the renderer (docs/renderer.md). Like every number in a
// scenario, each may be a distribution, which is how a family of scenes gets varied looks.
struct EnvironmentSpec {
  double time_of_day_h = 13.0;  // local solar time, hours
  Weather weather = Weather::kClear;
  double fog_visibility_m = -1.0;  // meteorological visibility, metres; -1: the weather's
  // 0: a dry road; 1: wet (after rain: darker asphalt mirroring the sky, docs/renderer.md). Its
  // own key rather than part of `rain`, so that a rain dataset made before it stays the same job.
  double road_wetness = 0.0;
  // exposure_ev, noise_sigma, blur_px, vignetting: the renderer's own fields and checks.
  CameraEffects effects;

  template <class A>
  void Serialize(A* a) {
    a->Visit("time_of_day_h", &time_of_day_h);
    a->Visit("weather", &weather);
    a->Visit("fog_visibility_m", &fog_visibility_m);
    a->Visit("road_wetness", &road_wetness);
    effects.Serialize(a);
  }
};

struct SamplingSpec {
  std::uint64_t seed = 0;  // required: everything random follows from it
  int episodes = 1;        // each draws its own values of the scenario's distributions
  int frames_per_episode = 100;
  double frame_interval_s = 1.0;  // simulated time between frames
  int image_width_px = 480;       // stored image size
  int image_height_px = 300;
  // Anti-aliasing, so a stored image looks like a camera frame scaled down (filtered) rather
  // than one sample per pixel: the colour image is rendered at `supersampling` times the stored
  // size per side and box-filtered down (costs its square), each rendered pixel with
  // `multisampling` GL samples (llvmpipe offers up to 4). Noise and blur act on the stored size.
  int supersampling = 1;  // [1, 4]
  int multisampling = 1;  // [1, 16], at most what the GL offers
  // Supersampled (without multisampling), the road, the terrain and the sky are shaded once per
  // stored pixel and only the vehicles, the objects and the edges between surfaces per sample:
  // the same picture within about a grey level at a fraction of the cost (docs/renderer.md,
  // "Ground per pixel"); false: every sample shaded, the images of generator version 3.
  bool ground_per_pixel = true;

  template <class A>
  void Serialize(A* a) {
    a->Required("seed");
    a->Visit("seed", &seed);
    a->Visit("episodes", &episodes);
    a->Visit("frames_per_episode", &frames_per_episode);
    a->Visit("frame_interval_s", &frame_interval_s);
    a->Visit("image_width_px", &image_width_px);
    a->Visit("image_height_px", &image_height_px);
    a->Visit("supersampling", &supersampling);
    a->Visit("multisampling", &multisampling);
    a->Visit("ground_per_pixel", &ground_per_pixel);
  }
};

struct Scenario {
  std::string name;
  std::string description;
  RoadSpec road;
  // A SUMO network of the user's instead of the one built from `road` (relative paths are taken
  // from the scenario file's folder). `road` still describes what the renderer draws and the
  // frame the station is placed in, so the two should agree.
  std::string sumo_net_file;
  TrafficSpec traffic;
  // Street lights, signs and buildings beside the road (core/roadside.h); none by default.
  RoadsideSpec roadside;
  StationSpec station;
  EgoSpec ego;
  EnvironmentSpec environment;
  SamplingSpec sampling;

  // Not in the file: which episode this is and what its distributions drew.
  int episode = 0;
  std::vector<DrawnValue> drawn;

  template <class A>
  void Serialize(A* a) {
    a->Required("name");
    a->Visit("name", &name);
    a->Visit("description", &description);
    a->Visit("road", &road);
    a->Visit("sumo_net_file", &sumo_net_file);
    a->Visit("traffic", &traffic);
    a->Visit("roadside", &roadside);
    a->Visit("station", &station);
    a->Visit("ego", &ego);
    a->Visit("environment", &environment);
    a->Visit("sampling", &sampling);
  }

  // Messages name the dotted key and its value ("traffic.step_length_s must be > 0 ...").
  bool IsValid(std::string* why) const;
  // The checks behind IsValid, with keys relative to this struct (core/validator.h).
  void Validate(const Validator& v) const;

  // Sensor poses in the world frame (x east, y north, z up), and the true extrinsic H. For an ego
  // rig: the poses at the ego's departure point and H of a rig at rest (T_ego_camera^-1
  // T_ego_radar); each frame's own come from EgoBody().
  Eigen::Isometry3d T_world_camera() const;
  Eigen::Isometry3d T_world_radar() const;
  Eigen::Isometry3d T_camera_radar() const;
  // The sensors in the ego's body frame (ego rigs).
  Eigen::Isometry3d T_ego_camera() const;
  Eigen::Isometry3d T_ego_radar() const;
  // The ego's body frame in the world, from the ego vehicle as the simulation reports it, moved
  // on by dt_s seconds at its speed along its heading (the camera's time after the radar's).
  Eigen::Isometry3d T_world_ego(const Vehicle& ego, double dt_s = 0.0) const;
};

// A scenario file with its command-line overrides, from which episodes are drawn.
class ScenarioFile {
 public:
  // A path to a YAML file, or the name of a built-in scenario ("a9-gantry").
  static ScenarioFile Open(const std::string& name_or_path);
  static ScenarioFile FromString(const std::string& yaml, const std::string& name);

  // "key.path=value", as given to --set.
  void Set(const std::string& assignment);

  // Draws, reads and validates episode `episode` (0-based). Throws radcam::Error naming
  // file:line and the key for every problem.
  Scenario Episode(int episode) const;

  const std::string& name() const { return doc_.name(); }

 private:
  explicit ScenarioFile(ConfigDocument doc) : doc_(std::move(doc)) {}
  ConfigDocument doc_;
};

// The built-in scenarios' folder and names.
std::string BuiltinScenarioDir();
std::vector<std::string> BuiltinScenarioNames();

// The fully resolved scenario as YAML, loadable again as it is.
std::string ToYaml(const Scenario& scenario);

}  // namespace radcam
