#include "radcam/sim/traffic_simulation.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <libsumo/Edge.h>
#include <libsumo/Lane.h>
#include <libsumo/Route.h>
#include <libsumo/Simulation.h>
#include <libsumo/Vehicle.h>

#include "radcam/core/error.h"
#include "radcam/core/file.h"
#include "radcam/core/format.h"
#include "radcam/core/random.h"

namespace radcam {
namespace {

namespace fs = std::filesystem;

std::atomic<bool> g_simulation_alive{false};

// Flow vehicles are named "<flow id>.<index>"; flows are "f<k>". The radcam id is
// (k + 1) * kIdsPerFlow + index, stable whatever the frames at which a vehicle is seen.
constexpr std::uint32_t kIdsPerFlow = 1000000;

const char* SumoVehicleClass(VehicleClass c) {
  switch (c) {
    case VehicleClass::kCar:
      return "passenger";
    case VehicleClass::kVan:
      return "delivery";
    case VehicleClass::kTruck:
      return "truck";
    case VehicleClass::kTruckTrailer:
      return "trailer";
    case VehicleClass::kBus:
      return "coach";
  }
  return "passenger";
}

void WriteFile(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out) throw Error(path.string() + ": cannot write the SUMO input file");
}

std::string ShapeOf(const RoadGeometry& road, double lateral_m, bool reversed) {
  // 10 m spacing keeps the chord error on a 700 m radius below 2 cm.
  std::vector<double> stations = road.SampleStations(10.0);
  if (reversed) std::reverse(stations.begin(), stations.end());
  std::string shape;
  for (double s : stations) {
    const Eigen::Vector2d p = road.PointAt(s, lateral_m);
    shape += (shape.empty() ? "" : " ") + FormatNumber(p.x()) + "," + FormatNumber(p.y());
  }
  return shape;
}

double TruncatedNormal(Rng& rng, double mean, double sd) {
  if (sd == 0) return mean;
  double v;
  do {
    v = rng.Normal(mean, sd);
  } while (std::abs(v - mean) > 2 * sd);
  return v;
}

Eigen::Vector3f HexToLinear(const std::string& hex) {
  Eigen::Vector3f rgb;
  for (int i = 0; i < 3; ++i) {
    const float srgb = std::stoi(hex.substr(1 + 2 * i, 2), nullptr, 16) / 255.0f;
    rgb[i] = srgb <= 0.04045f ? srgb / 12.92f : std::pow((srgb + 0.055f) / 1.055f, 2.4f);
  }
  return rgb;
}

std::string PickColour(const VehicleClassSpec& spec, Rng& rng) {
  double total = 0;
  for (std::size_t i = 0; i < spec.colours.size(); ++i) {
    total += spec.colour_weights.empty() ? 1.0 : spec.colour_weights[i];
  }
  double u = rng.Uniform01() * total;
  for (std::size_t i = 0; i < spec.colours.size(); ++i) {
    const double w = spec.colour_weights.empty() ? 1.0 : spec.colour_weights[i];
    if (u < w) return spec.colours[i];
    u -= w;
  }
  return spec.colours.back();
}

template <class F>
auto Sumo(const char* what, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw Error(std::string("SUMO failed while ") + what + ": " + e.what());
  }
}

}  // namespace

std::uint64_t TrafficSeed(const Scenario& scenario) {
  return DeriveSeed(scenario.sampling.seed, Stream::kTraffic,
                    static_cast<std::uint64_t>(scenario.episode));
}

SumoInputs WriteSumoInputs(const Scenario& scenario, const std::string& dir, std::uint64_t seed) {
  const RoadGeometry road(scenario.road);
  const fs::path folder(dir);
  const double speed_mps = scenario.traffic.speed_limit_kmh / 3.6;
  const int lanes = scenario.road.lanes_per_direction;
  auto centre = [&](Carriageway c) {
    return (road.LanesInnerEdgeOffset(c) + road.LanesOuterEdgeOffset(c)) / 2;
  };
  const Eigen::Vector2d f0 = road.PointAt(0, centre(Carriageway::kForward));
  const Eigen::Vector2d f1 = road.PointAt(road.length_m(), centre(Carriageway::kForward));
  const Eigen::Vector2d b0 = road.PointAt(road.length_m(), centre(Carriageway::kBackward));
  const Eigen::Vector2d b1 = road.PointAt(0, centre(Carriageway::kBackward));

  std::ostringstream nodes;
  nodes << "<nodes>\n";
  for (const auto& [id, p] :
       {std::pair{"f0", f0}, std::pair{"f1", f1}, std::pair{"b0", b0}, std::pair{"b1", b1}}) {
    nodes << "  <node id=\"" << id << "\" x=\"" << FormatNumber(p.x()) << "\" y=\""
          << FormatNumber(p.y()) << "\" type=\"priority\"/>\n";
  }
  nodes << "</nodes>\n";
  WriteFile(folder / "road.nod.xml", nodes.str());

  std::ostringstream edges;
  edges << "<edges>\n";
  edges << "  <edge id=\"" << kForwardEdgeId << "\" from=\"f0\" to=\"f1\" numLanes=\"" << lanes
        << "\" speed=\"" << FormatNumber(speed_mps) << "\" width=\""
        << FormatNumber(scenario.road.lane_width_m) << "\" spreadType=\"center\" shape=\""
        << ShapeOf(road, centre(Carriageway::kForward), false) << "\"/>\n";
  edges << "  <edge id=\"" << kBackwardEdgeId << "\" from=\"b0\" to=\"b1\" numLanes=\"" << lanes
        << "\" speed=\"" << FormatNumber(speed_mps) << "\" width=\""
        << FormatNumber(scenario.road.lane_width_m) << "\" spreadType=\"center\" shape=\""
        << ShapeOf(road, centre(Carriageway::kBackward), true) << "\"/>\n";
  edges << "</edges>\n";
  WriteFile(folder / "road.edg.xml", edges.str());

  std::string net = scenario.sumo_net_file;
  if (net.empty()) {
    net = (folder / "road.net.xml").string();
    const std::string log = (folder / "netconvert.log").string();
    const std::string command =
        "netconvert --node-files " + ShellQuote((folder / "road.nod.xml").string()) +
        " --edge-files " + ShellQuote((folder / "road.edg.xml").string()) + " --output-file " +
        ShellQuote(net) +
        " --offset.disable-normalization true --no-turnarounds true --xml-validation never" +
        " --no-internal-links true --geometry.remove false" +
        (scenario.road.drive_left ? " --lefthand true" : "") + " --seed " +
        std::to_string(seed % 2147483647) + " > " + ShellQuote(log) + " 2>&1";
    const int rc = std::system(command.c_str());
    if (rc != 0 || !fs::exists(net)) {
      throw Error("netconvert failed (exit status " + std::to_string(rc) +
                  ") building the road of " + scenario.name + ": " + ReadFileTail(log, 600));
    }
  }

  // Vehicle types: every class gets type_variants_per_class types with sizes drawn once.
  const TrafficSpec& traffic = scenario.traffic;
  Rng rng(Rng::DeriveSeed(seed, 1));
  double share_sum = 0;
  for (int c = 0; c < kNumVehicleClasses; ++c) {
    share_sum += traffic.classes.Of(static_cast<VehicleClass>(c)).share;
  }
  std::ostringstream routes;
  routes << "<routes>\n  <vTypeDistribution id=\"mix\">\n";
  for (int c = 0; c < kNumVehicleClasses; ++c) {
    const auto vc = static_cast<VehicleClass>(c);
    const VehicleClassSpec& spec = traffic.classes.Of(vc);
    if (spec.share <= 0) continue;
    for (int k = 0; k < traffic.type_variants_per_class; ++k) {
      const double length = TruncatedNormal(rng, spec.length_m, spec.length_sd_m);
      const double width = TruncatedNormal(rng, spec.width_m, spec.width_sd_m);
      const double height = TruncatedNormal(rng, spec.height_m, spec.height_sd_m);
      routes << "    <vType id=\"" << ToString(vc) << "_" << k << "\" vClass=\""
             << SumoVehicleClass(vc) << "\" length=\"" << FormatNumber(length) << "\" width=\""
             << FormatNumber(width) << "\" height=\"" << FormatNumber(height) << "\" maxSpeed=\""
             << FormatNumber(spec.max_speed_kmh / 3.6) << "\" speedFactor=\"normc("
             << FormatNumber(spec.desired_speed_kmh / traffic.speed_limit_kmh) << ","
             << FormatNumber(spec.desired_speed_sd_kmh / traffic.speed_limit_kmh) << ",0.2,3)\"";
      if (!traffic.car_follow_model.empty()) {
        routes << " carFollowModel=\"" << traffic.car_follow_model << "\"";
      }
      if (traffic.tau_s >= 0) routes << " tau=\"" << FormatNumber(traffic.tau_s) << "\"";
      if (traffic.sigma >= 0) routes << " sigma=\"" << FormatNumber(traffic.sigma) << "\"";
      if (traffic.accel_mps2 >= 0)
        routes << " accel=\"" << FormatNumber(traffic.accel_mps2) << "\"";
      if (traffic.decel_mps2 >= 0)
        routes << " decel=\"" << FormatNumber(traffic.decel_mps2) << "\"";
      routes << " probability=\""
             << FormatNumber(spec.share / share_sum / traffic.type_variants_per_class) << "\"/>\n";
    }
  }
  routes << "  </vTypeDistribution>\n";
  auto edges_of = [](const std::vector<std::string>& route, const char* built) {
    if (route.empty()) return std::string(built);
    std::string joined;
    for (const auto& e : route) joined += (joined.empty() ? "" : " ") + e;
    return joined;
  };
  if (traffic.flow_forward_veh_h > 0) {
    routes << "  <route id=\"" << kForwardRouteId << "\" edges=\""
           << edges_of(traffic.forward_route, kForwardEdgeId) << "\"/>\n";
  }
  if (traffic.flow_backward_veh_h > 0) {
    routes << "  <route id=\"" << kBackwardRouteId << "\" edges=\""
           << edges_of(traffic.backward_route, kBackwardEdgeId) << "\"/>\n";
  }
  // Poisson arrivals: SUMO's per-second insertion probability, split over several flows so that
  // each stays at or below 0.5 (a flow inserts at most one vehicle per second).
  int flow_index = 0;
  for (const auto& [route, veh_h] : {std::pair{kForwardRouteId, traffic.flow_forward_veh_h},
                                     std::pair{kBackwardRouteId, traffic.flow_backward_veh_h}}) {
    if (veh_h <= 0) continue;
    const int parts = static_cast<int>(std::ceil(veh_h / 1800.0));
    for (int k = 0; k < parts; ++k) {
      routes << "  <flow id=\"f" << flow_index++ << "\" type=\"mix\" route=\"" << route
             << "\" begin=\"0\" end=\"1e9\" probability=\"" << FormatNumber(veh_h / parts / 3600.0)
             << "\" departLane=\"random\" departSpeed=\"desired\"/>\n";
    }
  }
  // The ego (ego rigs): one vehicle of its own type on the forward route, inserted when the
  // warm-up ends so that it starts in traffic that has filled the road.
  if (scenario.ego.enabled) {
    const EgoSpec& e = scenario.ego;
    routes << "  <vType id=\"" << kEgoVehicleId << "\" vClass=\"passenger\" length=\""
           << FormatNumber(e.length_m) << "\" width=\"" << FormatNumber(e.width_m) << "\" height=\""
           << FormatNumber(e.height_m) << "\" maxSpeed=\""
           << FormatNumber(e.desired_speed_kmh / 3.6) << "\" speedFactor=\"1\"/>\n";
    routes << "  <route id=\"" << kEgoRouteId << "\" edges=\""
           << edges_of(traffic.forward_route, kForwardEdgeId) << "\"/>\n";
    routes << "  <vehicle id=\"" << kEgoVehicleId << "\" type=\"" << kEgoVehicleId << "\" route=\""
           << kEgoRouteId << "\" depart=\"" << FormatNumber(traffic.warmup_s) << "\" departPos=\""
           << FormatNumber(e.depart_m + e.length_m) << "\" departLane=\"" << e.depart_lane
           << "\" departSpeed=\"max\"/>\n";
  }
  routes << "</routes>\n";
  const std::string route_file = (folder / "traffic.rou.xml").string();
  WriteFile(route_file, routes.str());
  return {net, route_file};
}

namespace {

// Size, speed and pose of a SUMO vehicle (call inside Sumo()).
void ReadKinematics(const std::string& sumo_id, Vehicle* v) {
  v->length_m = libsumo::Vehicle::getLength(sumo_id);
  v->width_m = libsumo::Vehicle::getWidth(sumo_id);
  v->height_m = libsumo::Vehicle::getHeight(sumo_id);
  v->speed_mps = libsumo::Vehicle::getSpeed(sumo_id);
  // SUMO reports the front bumper and a compass heading (0 = north, clockwise).
  const libsumo::TraCIPosition front = libsumo::Vehicle::getPosition3D(sumo_id);
  const double compass = libsumo::Vehicle::getAngle(sumo_id) * M_PI / 180;
  v->centre_m = Eigen::Vector3d(front.x - v->length_m / 2 * std::sin(compass),
                                front.y - v->length_m / 2 * std::cos(compass), front.z);
  v->heading_deg = std::remainder(90.0 - compass * 180 / M_PI, 360.0);
}

}  // namespace

Vehicle TrafficSimulation::ReadEgo() const {
  Vehicle v;
  v.id = kEgoId;
  ReadKinematics(kEgoVehicleId, &v);
  return v;
}

std::vector<Vehicle> ParkedCars(const Scenario& scenario, std::uint64_t seed) {
  std::vector<Vehicle> parked;
  const double per_km = scenario.traffic.parked_per_km;
  if (per_km <= 0) return parked;
  const RoadGeometry road(scenario.road);
  const VehicleClassSpec& car = scenario.traffic.classes.car;
  Rng rng(Rng::DeriveSeed(seed, 0x7061726b));  // "park"
  const double mean_gap_m = 1000.0 / per_km;
  auto gap = [&] { return -mean_gap_m * std::log(1.0 - rng.Uniform01()); };
  for (const Carriageway c : {Carriageway::kForward, Carriageway::kBackward}) {
    const double edge = road.ShoulderOuterEdgeOffset(c);
    const double outward = edge < 0 ? -1.0 : 1.0;
    // Poisson along the kerb, but never two cars in one space.
    for (double s = gap(); s < road.length_m(); s += std::max(6.5, gap())) {
      Vehicle v;
      v.id = kParkedIdBase + static_cast<std::uint32_t>(parked.size());
      v.vehicle_class = VehicleClass::kCar;
      v.length_m = TruncatedNormal(rng, car.length_m, car.length_sd_m);
      v.width_m = TruncatedNormal(rng, car.width_m, car.width_sd_m);
      v.height_m = TruncatedNormal(rng, car.height_m, car.height_sd_m);
      const double lateral = edge + outward * (0.3 + v.width_m / 2 + rng.Uniform(0, 0.2));
      const Eigen::Vector2d p = road.PointAt(s, lateral);
      v.centre_m = Eigen::Vector3d(p.x(), p.y(), 0.0);
      v.heading_deg = road.TravelHeadingDeg(c, s);
      v.speed_mps = 0;
      v.colour_rgb = HexToLinear(PickColour(car, rng));
      v.body_variant = static_cast<std::uint32_t>(rng.NextU64() >> 33);
      parked.push_back(v);
    }
  }
  return parked;
}

TrafficSimulation::TrafficSimulation(const Scenario& scenario)
    : scenario_(scenario),
      road_(scenario.road),
      seed_(TrafficSeed(scenario)),
      parked_(ParkedCars(scenario, seed_)) {
  if (g_simulation_alive.exchange(true)) {
    throw Error("a SUMO simulation is already running in this process (libsumo allows one)");
  }
  try {
    std::string pattern = (fs::temp_directory_path() / "radcam-sumo-XXXXXX").string();
    if (!::mkdtemp(pattern.data())) throw Error("cannot create a work folder for SUMO: " + pattern);
    work_dir_ = pattern;
    const SumoInputs inputs = WriteSumoInputs(scenario_, work_dir_, seed_);
    const std::vector<std::string> args = {"-n",
                                           inputs.net_file,
                                           "-r",
                                           inputs.route_file,
                                           "--step-length",
                                           FormatNumber(scenario_.traffic.step_length_s),
                                           "--seed",
                                           std::to_string(seed_ % 2147483647),
                                           "--xml-validation",
                                           "never",
                                           "--no-step-log",
                                           "true",
                                           "--no-warnings",
                                           "true",
                                           "--duration-log.disable",
                                           "true",
                                           "--time-to-teleport",
                                           "-1",
                                           "--collision.action",
                                           "warn",
                                           "--error-log",
                                           (fs::path(work_dir_) / "sumo-errors.log").string()};
    Sumo("loading the network", [&] { libsumo::Simulation::load(args); });
    Sumo("warming up", [&] { libsumo::Simulation::step(scenario_.traffic.warmup_s); });
    if (scenario_.ego.enabled) WaitForEgo();
  } catch (...) {
    if (libsumo::Simulation::isLoaded()) libsumo::Simulation::close();
    if (!work_dir_.empty() && !std::getenv("RADCAM_KEEP_SUMO_FILES")) {
      std::error_code ec;
      fs::remove_all(work_dir_, ec);
    }
    g_simulation_alive = false;
    throw;
  }
}

TrafficSimulation::~TrafficSimulation() {
  try {
    if (libsumo::Simulation::isLoaded()) libsumo::Simulation::close();
  } catch (...) {
    // Closing is best effort: the process state is gone with the simulation either way.
  }
  if (!std::getenv("RADCAM_KEEP_SUMO_FILES")) {
    std::error_code ec;
    fs::remove_all(work_dir_, ec);
  }
  g_simulation_alive = false;
}

double TrafficSimulation::time_s() const { return libsumo::Simulation::getTime(); }

// SUMO inserts a vehicle only where there is room, and inserts the vehicles of one edge in the
// order they are due: where traffic backs up to the road's start (a slow car's platoon), the
// flow's next vehicles wait there and the ego, due after them, waits too, however free its own
// place is. It waits a minute of simulated time for that; then the flow's vehicles still waiting
// to enter the ego's edge are dropped (they never entered the road) and the ego tries its place,
// the other lanes and places further along, in a fixed order, so that the same scenario and seed
// still give the same episode. Only an episode whose ego could not depart is changed, and it
// says so.
void TrafficSimulation::WaitForEgo() {
  const double step = scenario_.traffic.step_length_s;
  auto inserted_within = [&](double seconds) {
    for (double waited = 0; waited <= seconds; waited += step) {
      const std::vector<std::string> ids =
          Sumo("reading the vehicles", [] { return libsumo::Vehicle::getIDList(); });
      if (std::find(ids.begin(), ids.end(), kEgoVehicleId) != ids.end()) return true;
      Sumo("waiting for the ego", [&] { libsumo::Simulation::step(time_s() + step); });
    }
    return false;
  };
  const EgoSpec& e = scenario_.ego;
  if (inserted_within(60.0)) return;
  int dropped = 0;
  auto drop_waiting_flow = [&] {
    Sumo("dropping the flow's waiting vehicles", [&] {
      for (const std::string& id : libsumo::Simulation::getPendingVehicles()) {
        if (id != kEgoVehicleId && libsumo::Vehicle::getRouteID(id) == kForwardRouteId) {
          libsumo::Vehicle::remove(id);
          ++dropped;
        }
      }
    });
  };
  const std::string edge =
      Sumo("reading the ego's route", [] { return libsumo::Route::getEdges(kEgoRouteId).front(); });
  const int lanes = Sumo("reading the lanes", [&] { return libsumo::Edge::getLaneNumber(edge); });
  const double edge_m =
      Sumo("reading the lanes", [&] { return libsumo::Lane::getLength(edge + "_0"); });
  for (double ahead_m = 0; ahead_m <= 1000.0; ahead_m += 50.0) {
    const double front_m = e.depart_m + ahead_m + e.length_m;
    if (front_m >= edge_m) break;
    for (int k = 0; k < lanes; ++k) {
      const int lane = (e.depart_lane + k) % lanes;
      drop_waiting_flow();
      if (ahead_m > 0 || k > 0) {
        Sumo("moving the ego's departure", [&] {
          libsumo::Vehicle::remove(kEgoVehicleId);
          libsumo::Vehicle::add(kEgoVehicleId, kEgoRouteId, kEgoVehicleId, "now",
                                std::to_string(lane), FormatNumber(front_m), "max");
        });
      }
      if (inserted_within(10.0)) {
        std::fprintf(stderr,
                     "%s: episode %d: the ego could not depart for 60 s (traffic queued at the "
                     "road's start); %d of the flow's waiting vehicles dropped, the ego departed "
                     "%s m beyond ego.depart_m on lane %d\n",
                     scenario_.name.c_str(), scenario_.episode, dropped,
                     FormatNumber(ahead_m).c_str(), lane);
        return;
      }
    }
  }
  throw Error(scenario_.name + ": SUMO could not insert the ego vehicle at ego.depart_m " +
              FormatNumber(e.depart_m) + " on lane ego.depart_lane " +
              std::to_string(e.depart_lane) +
              " within 60 s of the warm-up's end, nor on any lane up to 1 km further");
}

WorldState TrafficSimulation::Advance(double dt_s) {
  if (!(dt_s >= 0)) throw Error("TrafficSimulation::Advance: dt must be >= 0 seconds");
  const double step = scenario_.traffic.step_length_s;
  const double target = time_s() + std::round(dt_s / step) * step;
  Sumo("stepping", [&] { libsumo::Simulation::step(target); });
  return Current();
}

WorldState TrafficSimulation::Current() const {
  return Sumo("reading the vehicles", [&] {
    WorldState world;
    world.time_s = libsumo::Simulation::getTime();
    const std::vector<std::string> ids = libsumo::Vehicle::getIDList();
    world.vehicles.reserve(ids.size());
    for (const std::string& sumo_id : ids) {
      Vehicle v;
      if (sumo_id == kEgoVehicleId) {
        world.ego = ReadEgo();
        continue;
      }
      const std::size_t dot = sumo_id.find('.');
      if (sumo_id.size() < 2 || sumo_id[0] != 'f' || dot == std::string::npos) {
        throw Error("unexpected vehicle id '" + sumo_id + "' (radcam names its flows f<k>)");
      }
      v.id = static_cast<std::uint32_t>(std::stoul(sumo_id.substr(1, dot - 1)) + 1) * kIdsPerFlow +
             static_cast<std::uint32_t>(std::stoul(sumo_id.substr(dot + 1)));
      const std::string type = libsumo::Vehicle::getTypeID(sumo_id);
      auto it = class_of_type_.find(type);
      if (it == class_of_type_.end()) {
        const auto cls = VehicleClassFromString(type.substr(0, type.rfind('_')));
        if (!cls) throw Error("vehicle type '" + type + "' has no radcam class");
        it = class_of_type_.emplace(type, *cls).first;
      }
      v.vehicle_class = it->second;
      ReadKinematics(sumo_id, &v);
      // Appearance from the vehicle's own id, not from when it was first seen.
      Rng look(Rng::DeriveSeed(seed_, HashText(sumo_id)));
      v.colour_rgb = HexToLinear(PickColour(scenario_.traffic.classes.Of(v.vehicle_class), look));
      v.body_variant = static_cast<std::uint32_t>(look.NextU64() >> 33);
      world.vehicles.push_back(v);
    }
    world.vehicles.insert(world.vehicles.end(), parked_.begin(), parked_.end());
    if (scenario_.ego.enabled && !world.ego) {
      throw Error(scenario_.name + ": the ego vehicle left the simulation at t = " +
                  FormatNumber(world.time_s) + " s (the end of its route?)");
    }
    return world;
  });
}

}  // namespace radcam
