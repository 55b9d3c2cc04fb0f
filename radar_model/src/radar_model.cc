#include "radcam/radar_model/radar_model.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "radcam/core/error.h"
#include "radcam/core/flat_radar.h"
#include "radcam/core/rigid.h"

namespace radcam::radar {
namespace {

constexpr double kDegToRad = M_PI / 180.0;
constexpr double kRadToDeg = 180.0 / M_PI;

double NormalCdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

// Inverse of NormalCdf by bisection; called once per model, so exactness beats speed.
double NormalQuantile(double p) {
  double lo = -40.0, hi = 40.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (NormalCdf(mid) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// A standard normal variate that is a pure function of (seed, id): Box-Muller on two SplitMix64
// outputs. Gives each vehicle the same RCS offset in every scan without per-vehicle state.
double HashedNormal(std::uint64_t seed, std::uint64_t id) {
  const std::uint64_t a = Rng::DeriveSeed(seed, 2 * id);
  const std::uint64_t b = Rng::DeriveSeed(seed, 2 * id + 1);
  const double u1 = static_cast<double>((a >> 11) + 1) * 0x1.0p-53;  // (0, 1]
  const double u2 = static_cast<double>(b >> 11) * 0x1.0p-53;        // [0, 1)
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

// Poisson variate (Knuth's product of uniforms), in chunks of mean <= 30 so exp(-mean) stays
// representable; a sum of Poisson variates is Poisson with the summed mean.
int Poisson(double mean, Rng& rng) {
  int n = 0;
  double remaining = mean;
  while (remaining > 0) {
    const double chunk = std::min(remaining, 30.0);
    remaining -= chunk;
    const double limit = std::exp(-chunk);
    double product = rng.Uniform01();
    while (product > limit) {
      ++n;
      product *= rng.Uniform01();
    }
  }
  return n;
}

double Sign(double x) { return x < 0 ? -1.0 : 1.0; }

// A vehicle as the scan sees it: footprint, visible outline, azimuth extent, occlusion.
struct Target {
  const Vehicle* vehicle = nullptr;
  // Its RCS per scattering centre, mean and spread over objects (dBsm, dB), and the id its
  // detections report (0 for roadside structures: they are not vehicles of the ground truth).
  double rcs_mean_dbsm = 0, rcs_sigma_db = 0;
  std::uint32_t reported_id = 0;
  Eigen::Vector2d centre, forward, left, to_radar;  // world x y
  double half_length = 0, half_width = 0;
  // The footprint edges facing the radar as a polyline (1 to 3 points).
  Eigen::Vector2d outline[3];
  int outline_points = 0;
  Eigen::Vector2d near_point;
  double near_distance = 0;  // ground distance from the radar to near_point, metres
  bool in_front = false;     // all corners ahead of the radar (x > 0 in the radar frame)
  double azimuth_lo = 0, azimuth_hi = 0;  // radar frame, radians, at half the vehicle's height
  double occluded_fraction = 0;
};

// A detected scattering centre (or a merged group of them), before measurement noise.
struct Return {
  double range_m, azimuth_rad, elevation_rad;
  double rcs_m2;
  Eigen::Vector3d velocity_radar;  // m/s
  double radial_mps;
  std::uint32_t vehicle_id;
};

}  // namespace

double Detection::AzimuthDeg() const {
  return std::atan2(position_m.y(), position_m.x()) * kRadToDeg;
}

RadarModel::RadarModel(const RadarOptions& options, const Eigen::Isometry3d& T_world_radar,
                       std::vector<Segment2d> static_segments_world)
    : options_(options), static_segments_world_(std::move(static_segments_world)) {
  std::string why;
  if (!options_.IsValid(&why)) throw Error(why);
  snr_offset_db_ = options_.detection_noise_sigma_db * NormalQuantile(options_.pd_at_max_range);
  for (std::size_t i = 0; i < static_segments_world_.size(); ++i) {
    const auto& [a, b] = static_segments_world_[i];
    if (!a.allFinite() || !b.allFinite()) {
      throw Error("radar static segment " + std::to_string(i) + " is not finite");
    }
  }
  SetPose(T_world_radar);
}

void RadarModel::SetRoadside(const std::vector<RoadsideObject>& objects) {
  roadside_.clear();
  roadside_.reserve(objects.size());
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const RoadsideObject& o = objects[i];
    if (!o.centre_m.allFinite() || !(o.length_m > 0) || !(o.width_m > 0) || !(o.height_m > 0) ||
        !std::isfinite(o.heading_deg) || !std::isfinite(o.rcs_dbsm)) {
      throw Error("radar roadside object " + std::to_string(i) + " (" +
                  std::string(ToString(o.kind)) + ") has a non-finite or empty box");
    }
    RoadsideTarget t;
    t.box.id = 0xE0000000u + static_cast<std::uint32_t>(i);
    // Its scatter along the outline: a facade spreads like a truck's side, a post like a car.
    t.box.vehicle_class =
        o.kind == RoadsideKind::kBuilding ? VehicleClass::kTruck : VehicleClass::kCar;
    t.box.centre_m = Eigen::Vector3d(o.centre_m.x(), o.centre_m.y(), 0.0);
    t.box.heading_deg = o.heading_deg;
    t.box.length_m = o.length_m;
    t.box.width_m = o.width_m;
    t.box.height_m = o.height_m;
    t.box.speed_mps = 0;
    t.rcs_dbsm = o.rcs_dbsm;
    roadside_.push_back(t);
  }
}

void RadarModel::SetPose(const Eigen::Isometry3d& T_world_radar,
                         const Eigen::Vector3d& velocity_world_mps) {
  // Checked and re-orthonormalised, so that rounding in a configured pose does not drift.
  T_world_radar_ = ToRigidTransform(T_world_radar.matrix(), "T_world_radar");
  T_radar_world_ = T_world_radar_.inverse(Eigen::Isometry);
  if (!velocity_world_mps.allFinite()) throw Error("radar velocity is not finite");
  velocity_world_mps_ = velocity_world_mps;

  // Static segments, cut into pieces of at most 1 m; the pieces in view carry the clutter.
  static_pieces_.clear();
  double total = 0;
  for (const auto& [a, b] : static_segments_world_) {
    const int pieces = std::max(1, static_cast<int>(std::ceil((b - a).norm() / 1.0)));
    for (int k = 0; k < pieces; ++k) {
      const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(k) / pieces);
      const Eigen::Vector2d q = a + (b - a) * (static_cast<double>(k + 1) / pieces);
      auto in_view = [&](const Eigen::Vector2d& w) {
        return InFieldOfView(T_radar_world_ *
                             Eigen::Vector3d(w.x(), w.y(), options_.reflection_height_m));
      };
      if ((q - p).norm() > 0 && in_view(p) && in_view(q)) {
        total += (q - p).norm();
        static_pieces_.push_back({p, q, total});
      }
    }
  }
}

bool RadarModel::InFieldOfView(const Eigen::Vector3d& p) const {
  const double range = p.norm();
  return range >= options_.min_range_m && range <= ReachM(std::atan2(p.y(), p.x()));
}

double RadarModel::ReachM(double azimuth_rad) const {
  const double az = std::abs(azimuth_rad);
  if (!(az <= 0.5 * options_.azimuth_fov_deg * kDegToRad)) return 0.0;
  if (options_.scans.empty()) return options_.max_range_m;
  double reach = 0.0;
  for (const ScanSector& s : options_.scans) {
    if (az <= 0.5 * s.azimuth_fov_deg * kDegToRad) reach = std::max(reach, s.max_range_m);
  }
  return reach;
}

double RadarModel::PlaneElevation(double range_m, double azimuth_rad, bool* reachable) const {
  return radcam::PlaneElevation(T_world_radar_, options_.reflection_height_m, range_m, azimuth_rad,
                                reachable);
}

Eigen::Vector3d RadarModel::PointFromPolar(double range_m, double azimuth_rad,
                                           double elevation_rad) const {
  if (!options_.output_3d && options_.zero_z) {
    return {range_m * std::cos(azimuth_rad), range_m * std::sin(azimuth_rad), 0.0};
  }
  const double el = options_.output_3d ? elevation_rad : PlaneElevation(range_m, azimuth_rad);
  return range_m * Eigen::Vector3d(std::cos(el) * std::cos(azimuth_rad),
                                   std::cos(el) * std::sin(azimuth_rad), std::sin(el));
}

double RadarModel::DetectionProbability(double range_m, double rcs_m2, double azimuth_rad) const {
  const double reach = ReachM(azimuth_rad);
  if (!(range_m >= options_.min_range_m && range_m <= reach) || !(rcs_m2 > 0)) return 0.0;
  const double margin_db = 10.0 * std::log10(rcs_m2 / options_.reference_rcs_m2) -
                           40.0 * std::log10(range_m / reach) + snr_offset_db_;
  return NormalCdf(margin_db / options_.detection_noise_sigma_db);
}

double RadarModel::MeanDetectionProbability(double range_m, VehicleClass vehicle_class) const {
  if (!(range_m >= options_.min_range_m && range_m <= options_.max_range_m)) return 0.0;
  const RcsDistribution& rcs = options_.rcs_by_class[static_cast<int>(vehicle_class)];
  const double margin_db = rcs.mean_dbsm - 10.0 * std::log10(options_.reference_rcs_m2) -
                           40.0 * std::log10(range_m / options_.max_range_m) + snr_offset_db_;
  const double sigma_db =
      std::sqrt(std::pow(options_.detection_noise_sigma_db, 2) + std::pow(rcs.sigma_dbsm, 2) +
                std::pow(options_.rcs_fluctuation_sigma_db, 2));
  return NormalCdf(margin_db / sigma_db);
}

int RadarModel::ScatteringCentres(double length_m) const {
  if (!(length_m > options_.single_detection_length_m)) return 1;
  const double extra = std::floor((length_m - options_.single_detection_length_m) /
                                  options_.multi_detection_spacing_m);
  return static_cast<int>(
      std::min<double>(1.0 + extra, static_cast<double>(options_.max_detections_per_vehicle)));
}

Detection RadarModel::MakeClutter(Rng& rng) const {
  const double half_fov = 0.5 * options_.azimuth_fov_deg * kDegToRad;
  const double rmin = options_.min_range_m, rmax = options_.max_range_m;
  Detection d;
  d.vehicle_id = 0;
  bool placed = false;
  if (!static_pieces_.empty() && rng.Uniform01() < options_.clutter_static_fraction) {
    // On a static structure, uniform over its length in view, with the measurement noise.
    const double total = static_pieces_.back().cumulative_length_m;
    for (int attempt = 0; attempt < 16 && !placed; ++attempt) {
      const double u = rng.Uniform01() * total;
      const auto it = std::upper_bound(
          static_pieces_.begin(), static_pieces_.end(), u,
          [](double value, const Piece& piece) { return value < piece.cumulative_length_m; });
      const Piece& piece = it == static_pieces_.end() ? static_pieces_.back() : *it;
      const Eigen::Vector2d w = piece.a + rng.Uniform01() * (piece.b - piece.a);
      const Eigen::Vector3d p =
          T_radar_world_ * Eigen::Vector3d(w.x(), w.y(), options_.reflection_height_m);
      const double r = p.norm() + rng.Normal(0.0, options_.range_sigma_m);
      const double az =
          std::atan2(p.y(), p.x()) + rng.Normal(0.0, options_.azimuth_sigma_deg * kDegToRad);
      const double el =
          std::asin(std::clamp(p.z() / p.norm(), -1.0, 1.0)) +
          (options_.output_3d ? rng.Normal(0.0, options_.elevation_sigma_deg * kDegToRad) : 0.0);
      if (r < rmin || r > ReachM(az)) continue;
      d.position_m = PointFromPolar(r, az, el);
      placed = true;
    }
  }
  if (!placed) {
    // Uniform over the field of view's area: azimuth uniform, range with density ~ r, on the
    // reflection plane in both outputs (clutter has no true elevation to measure); ranges too
    // short to reach the plane (under the radar's height) are drawn again.
    double az = 0, r = rmax, el = 0;
    // With scan sectors, over their union: points beyond the sector at their azimuth are drawn
    // again too.
    for (int attempt = 0; attempt < 64; ++attempt) {
      az = rng.Uniform(-half_fov, half_fov);
      r = std::sqrt(rng.Uniform01() * (rmax * rmax - rmin * rmin) + rmin * rmin);
      bool reachable = false;
      el = PlaneElevation(r, az, &reachable);
      if (reachable && r <= ReachM(az)) break;
    }
    // Through PointFromPolar, as every other detection: a 2D radar (zero_z) stores z = 0.
    d.position_m = PointFromPolar(r, az, el);
  }
  d.rcs_dbsm = rng.Normal(options_.clutter_rcs_mean_dbsm, options_.clutter_rcs_sigma_db);
  // Clutter is static (or slowly moving) in the world: a moving radar sees minus its own
  // velocity along the line of sight, and its motion-compensated velocity only the noise.
  const double own = rng.Normal(0.0, options_.clutter_radial_velocity_sigma_mps);
  const Eigen::Vector2d direction = d.position_m.head<2>().normalized();
  d.velocity_mps = own * direction;
  const Eigen::Vector3d v_radar = T_radar_world_.linear() * velocity_world_mps_;
  d.radial_velocity_mps = own - v_radar.dot(d.position_m.normalized());
  return d;
}

namespace {

// The ARS408-style class of a detection from its motion-compensated velocity. Which stationary
// ones are "candidates" is not physics the model has: a share of them, picked by a hash of the
// detection's own measured values, so that no draw of the scan's random stream moves.
int DynamicProperty(const Detection& d, const RadarOptions& o) {
  const double speed = d.velocity_mps.norm();
  if (speed < o.stationary_below_mps) {
    std::uint64_t h = 0x9e3779b97f4a7c15ull;
    for (double v : {d.position_m.x(), d.position_m.y(), d.rcs_dbsm}) {
      std::uint64_t bits = 0;
      std::memcpy(&bits, &v, sizeof(bits));
      h = (h ^ bits) * 0xbf58476d1ce4e5b9ull;
      h ^= h >> 31;
    }
    const double u = static_cast<double>(h >> 11) * 0x1.0p-53;
    return u < o.stationary_candidate_share ? 3 : 1;  // stationary candidate : stationary
  }
  const Eigen::Vector2d los = d.position_m.head<2>().normalized();
  const double along = d.velocity_mps.dot(los);  // > 0: moving away
  if (std::abs(along) < 0.5 * speed) return 6;   // crossing moving: mostly across the line of sight
  return along < 0 ? 2 : 0;                      // oncoming : moving
}

// Where the radar is, as every phase of a scan uses it.
struct ScanGeometry {
  Eigen::Isometry3d T_radar_world;
  Eigen::Vector3d radar_world;                               // the radar's position, world frame
  Eigen::Vector3d radar_velocity = Eigen::Vector3d::Zero();  // world frame, m/s
  Eigen::Vector2d radar_ground;                              // its foot on the road plane
  double radar_height = 0;                                   // metres above the road plane
  double max_ground = 0;  // ground distance of the maximum range at reflection height
};

// Phase 1: the vehicles that can matter (their nearest point within the maximum range), with the
// footprint outline that faces the radar and their azimuth extent.
std::vector<Target> FindTargets(const RadarOptions& o, const WorldState& world,
                                const std::vector<RoadsideTarget>& roadside,
                                const ScanGeometry& g) {
  std::vector<Target> targets;
  targets.reserve(world.vehicles.size() + roadside.size());
  const std::size_t n_vehicles = world.vehicles.size();
  for (std::size_t i = 0; i < n_vehicles + roadside.size(); ++i) {
    Target t;
    if (i < n_vehicles) {
      const Vehicle& v = world.vehicles[i];
      if (v.id == 0) {
        throw Error("radar scan: vehicle id 0 is reserved for clutter (vehicle " +
                    std::to_string(i) + " of the world state)");
      }
      const RcsDistribution& rcs = o.rcs_by_class[static_cast<int>(v.vehicle_class)];
      t.vehicle = &v;
      t.rcs_mean_dbsm = rcs.mean_dbsm;
      t.rcs_sigma_db = rcs.sigma_dbsm;
      t.reported_id = v.id;
    } else {
      const RoadsideTarget& r = roadside[i - n_vehicles];
      t.vehicle = &r.box;
      t.rcs_mean_dbsm = r.rcs_dbsm;  // the object's own draw already
      t.rcs_sigma_db = 0;
      t.reported_id = 0;
    }
    const Vehicle& v = *t.vehicle;
    t.centre = v.centre_m.head<2>();
    t.forward = v.Forward();
    t.left = v.Left();
    t.half_length = 0.5 * std::max(0.0, v.length_m);
    t.half_width = 0.5 * std::max(0.0, v.width_m);
    t.to_radar = g.radar_ground - t.centre;
    const double lx = t.to_radar.dot(t.forward), ly = t.to_radar.dot(t.left);
    t.near_point = t.centre + t.forward * std::clamp(lx, -t.half_length, t.half_length) +
                   t.left * std::clamp(ly, -t.half_width, t.half_width);
    t.near_distance = (t.near_point - g.radar_ground).norm();
    if (!(t.near_distance <= g.max_ground)) continue;

    const Eigen::Vector2d fl = t.forward * t.half_length, lw = t.left * t.half_width;
    const Eigen::Vector2d corners[4] = {t.centre + fl + lw, t.centre - fl + lw, t.centre - fl - lw,
                                        t.centre + fl - lw};
    // Edge i runs from corner i to corner i+1: left side, rear, right side, front.
    const bool visible[4] = {(ly > t.half_width), (lx < -t.half_length), (ly < -t.half_width),
                             (lx > t.half_length)};
    int first = -1, count = 0;
    for (int i = 0; i < 4; ++i) count += visible[i];
    for (int i = 0; i < 4 && count > 0; ++i) {
      if (visible[i] && !visible[(i + 3) % 4]) first = i;
    }
    if (count > 0 && first >= 0) {
      t.outline_points = count + 1;
      for (int k = 0; k <= count; ++k) t.outline[k] = corners[(first + k) % 4];
    } else {  // the radar is above the footprint: no edge faces it
      t.outline_points = 1;
      t.outline[0] = t.near_point;
    }

    t.in_front = true;
    double lo = 1e9, hi = -1e9;
    for (const Eigen::Vector2d& c : corners) {
      const Eigen::Vector3d p =
          g.T_radar_world * Eigen::Vector3d(c.x(), c.y(), v.centre_m.z() + 0.5 * v.height_m);
      if (p.x() <= 0) t.in_front = false;
      const double az = std::atan2(p.y(), p.x());
      lo = std::min(lo, az);
      hi = std::max(hi, az);
    }
    t.azimuth_lo = lo;
    t.azimuth_hi = hi;
    targets.push_back(t);
  }
  return targets;
}

// Phase 2: occlusion, the share of each vehicle's azimuth extent that nearer vehicles cover.
void Occlude(const RadarOptions& o, double radar_height, std::vector<Target>* targets) {
  if (!o.occlusion || targets->size() < 2) return;
  std::vector<int> order(targets->size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    return (*targets)[a].near_distance < (*targets)[b].near_distance;
  });
  std::vector<std::pair<double, double>> covered;
  for (std::size_t k = 1; k < order.size(); ++k) {
    Target& target = (*targets)[order[k]];
    if (!target.in_front) continue;
    const double width = target.azimuth_hi - target.azimuth_lo;
    const double sight_height = target.vehicle->centre_m.z() + 0.5 * target.vehicle->height_m;
    covered.clear();
    for (std::size_t j = 0; j < k; ++j) {
      const Target& blocker = (*targets)[order[j]];
      if (!blocker.in_front || !(blocker.near_distance < target.near_distance)) continue;
      const double lo = std::max(blocker.azimuth_lo, target.azimuth_lo);
      const double hi = std::min(blocker.azimuth_hi, target.azimuth_hi);
      if (hi < lo) continue;
      if (o.occlusion_uses_height && target.near_distance > 0) {
        // Height of the line of sight above the road where it passes the nearer vehicle.
        const double ray = radar_height + (sight_height - radar_height) *
                                              (blocker.near_distance / target.near_distance);
        const double roof = blocker.vehicle->centre_m.z() + blocker.vehicle->height_m;
        if (ray >= roof) continue;
      }
      covered.emplace_back(lo, hi);
    }
    if (covered.empty()) continue;
    if (width <= 1e-12) {  // a point target: hidden when any shadow holds it
      target.occluded_fraction = 1.0;
      continue;
    }
    std::sort(covered.begin(), covered.end());
    double sum = 0, start = covered[0].first, end = covered[0].second;
    for (std::size_t j = 1; j < covered.size(); ++j) {
      if (covered[j].first > end) {
        sum += end - start;
        start = covered[j].first;
        end = covered[j].second;
      } else {
        end = std::max(end, covered[j].second);
      }
    }
    sum += end - start;
    target.occluded_fraction = std::clamp(sum / width, 0.0, 1.0);
  }
}

// Phase 3: the scattering centres of each vehicle, their RCS in this scan and the detection
// draw (its random draws in this order: scatter, RCS fluctuation, detection, per centre).
std::vector<Return> DrawReturns(const RadarModel& model, const ScanGeometry& g,
                                const std::vector<Target>& targets, Rng& rng) {
  const RadarOptions& o = model.options();
  std::vector<Return> returns;
  const Eigen::Matrix3d R_radar_world = g.T_radar_world.linear();
  for (const Target& t : targets) {
    const Vehicle& v = *t.vehicle;
    const int cls = static_cast<int>(v.vehicle_class);
    const double sigma_scatter = o.scatter_sigma_m[cls];
    const double vehicle_rcs_dbsm =
        t.rcs_mean_dbsm + t.rcs_sigma_db * HashedNormal(o.vehicle_rcs_seed, v.id);
    const Eigen::Vector3d velocity_world(v.speed_mps * t.forward.x(), v.speed_mps * t.forward.y(),
                                         0.0);
    const int centres = model.ScatteringCentres(v.length_m);
    const double side = Sign(t.to_radar.dot(t.left));    // the long side nearer the radar
    const double end = Sign(t.to_radar.dot(t.forward));  // the end nearer the radar
    for (int k = 0; k < centres; ++k) {
      Eigen::Vector2d point;
      if (k == 0) {
        // On the visible outline, around the middle of the silhouette the radar sees: across
        // the line of sight, the outline runs monotonically from one edge of the silhouette to
        // the other, so a point drawn across the silhouette maps to one point of the outline.
        // (The point nearest to the radar would be a corner for any view not straight on.)
        point = t.near_point;
        if (t.outline_points > 1) {
          const Eigen::Vector2d los = (t.centre - g.radar_ground).normalized();
          const Eigen::Vector2d across(-los.y(), los.x());
          auto c = [&](int i) { return (t.outline[i] - g.radar_ground).dot(across); };
          const double c0 = c(0), c1 = c(t.outline_points - 1);
          const double lo = std::min(c0, c1), hi = std::max(c0, c1);
          const double target =
              std::clamp(0.5 * (c0 + c1) + rng.Normal(0.0, sigma_scatter), lo, hi);
          for (int i = 0; i + 1 < t.outline_points; ++i) {
            const double a = c(i), b = c(i + 1);
            if ((target - a) * (target - b) <= 0 || i + 2 == t.outline_points) {
              const double f = b == a ? 0.0 : std::clamp((target - a) / (b - a), 0.0, 1.0);
              point = t.outline[i] + f * (t.outline[i + 1] - t.outline[i]);
              break;
            }
          }
        }
      } else {  // further along the visible long side
        const double along =
            std::clamp(k * v.length_m / centres + rng.Normal(0.0, sigma_scatter), 0.0, v.length_m);
        point = t.centre + side * t.half_width * t.left + end * (t.half_length - along) * t.forward;
      }
      const Eigen::Vector3d p_world(point.x(), point.y(), v.centre_m.z() + o.reflection_height_m);
      const Eigen::Vector3d p = g.T_radar_world * p_world;
      const double range = p.norm();
      const double azimuth = std::atan2(p.y(), p.x());
      if (range < o.min_range_m || range > model.ReachM(azimuth)) continue;
      // The range rate a moving radar measures: the target's velocity relative to its own.
      const double radial =
          (velocity_world - g.radar_velocity).dot((p_world - g.radar_world) / range);
      if (std::abs(radial) < o.min_radial_speed_mps) continue;
      const double rcs_dbsm = vehicle_rcs_dbsm + rng.Normal(0.0, o.rcs_fluctuation_sigma_db);
      const double rcs_m2 = std::pow(10.0, rcs_dbsm / 10.0);
      const double pd =
          model.DetectionProbability(range, rcs_m2, azimuth) * (1.0 - t.occluded_fraction);
      if (!(rng.Uniform01() < pd)) continue;
      returns.push_back({range, azimuth, std::asin(std::clamp(p.z() / range, -1.0, 1.0)), rcs_m2,
                         R_radar_world * velocity_world, radial, t.reported_id});
    }
  }
  return returns;
}

// Phase 4: returns closer than the resolution in both range and azimuth merge (power-weighted).
std::vector<Return> MergeReturns(const RadarOptions& o, std::vector<Return> returns) {
  std::sort(returns.begin(), returns.end(),
            [](const Return& a, const Return& b) { return a.range_m < b.range_m; });
  std::vector<Return> merged;
  merged.reserve(returns.size());
  std::vector<char> used(returns.size(), 0);
  const double res_az = o.azimuth_resolution_deg * kDegToRad;
  for (std::size_t i = 0; i < returns.size(); ++i) {
    if (used[i]) continue;
    Return sum = returns[i];
    double weight = sum.rcs_m2, strongest = sum.rcs_m2;
    sum.range_m *= weight;
    sum.azimuth_rad *= weight;
    sum.elevation_rad *= weight;
    sum.velocity_radar *= weight;
    sum.radial_mps *= weight;
    for (std::size_t j = i + 1;
         j < returns.size() && returns[j].range_m - returns[i].range_m < o.range_resolution_m;
         ++j) {
      if (used[j] || !(std::abs(returns[j].azimuth_rad - returns[i].azimuth_rad) < res_az)) {
        continue;
      }
      used[j] = 1;
      const Return& r = returns[j];
      sum.range_m += r.rcs_m2 * r.range_m;
      sum.azimuth_rad += r.rcs_m2 * r.azimuth_rad;
      sum.elevation_rad += r.rcs_m2 * r.elevation_rad;
      sum.velocity_radar += r.rcs_m2 * r.velocity_radar;
      sum.radial_mps += r.rcs_m2 * r.radial_mps;
      weight += r.rcs_m2;
      if (r.rcs_m2 > strongest) {
        strongest = r.rcs_m2;
        sum.vehicle_id = r.vehicle_id;
      }
    }
    sum.range_m /= weight;
    sum.azimuth_rad /= weight;
    sum.elevation_rad /= weight;
    sum.velocity_radar /= weight;
    sum.radial_mps /= weight;
    sum.rcs_m2 = weight;
    merged.push_back(sum);
  }
  return merged;
}

}  // namespace

std::vector<Detection> RadarModel::Scan(const WorldState& world, Rng& rng) const {
  const RadarOptions& o = options_;
  ScanGeometry g;
  g.T_radar_world = T_radar_world_;
  g.radar_world = T_world_radar_.translation();
  g.radar_velocity = velocity_world_mps_;
  g.radar_ground = g.radar_world.head<2>();
  g.radar_height = g.radar_world.z();
  const double height_drop = std::abs(o.reflection_height_m - g.radar_height);
  g.max_ground =
      std::sqrt(std::max(0.0, o.max_range_m * o.max_range_m - height_drop * height_drop));
  std::vector<Target> targets = FindTargets(o, world, roadside_, g);
  Occlude(o, g.radar_height, &targets);
  const std::vector<Return> merged = MergeReturns(o, DrawReturns(*this, g, targets, rng));

  // 5. Measurement noise in polar coordinates; what the noise pushes out of view is not reported.
  std::vector<Detection> detections;
  detections.reserve(merged.size() + static_cast<std::size_t>(2 * o.clutter_mean_per_scan + 4));
  for (const Return& r : merged) {
    const double range = r.range_m + rng.Normal(0.0, o.range_sigma_m);
    const double azimuth = r.azimuth_rad + rng.Normal(0.0, o.azimuth_sigma_deg * kDegToRad);
    const double elevation =
        o.output_3d ? r.elevation_rad + rng.Normal(0.0, o.elevation_sigma_deg * kDegToRad) : 0.0;
    Detection d;
    d.velocity_mps =
        r.velocity_radar.head<2>() + Eigen::Vector2d(rng.Normal(0.0, o.velocity_sigma_mps),
                                                     rng.Normal(0.0, o.velocity_sigma_mps));
    d.radial_velocity_mps = r.radial_mps + rng.Normal(0.0, o.radial_velocity_sigma_mps);
    if (range < o.min_range_m || range > ReachM(azimuth)) continue;
    d.position_m = PointFromPolar(range, azimuth, elevation);
    d.rcs_dbsm = 10.0 * std::log10(r.rcs_m2);
    d.vehicle_id = r.vehicle_id;
    detections.push_back(d);
  }

  // 6. Clutter.
  const int clutter = Poisson(o.clutter_mean_per_scan, rng);
  for (int i = 0; i < clutter; ++i) detections.push_back(MakeClutter(rng));

  if (o.dynamic_property) {
    for (Detection& d : detections) d.dynamic_property = DynamicProperty(d, o);
  }

  // By range, then azimuth: nothing about the truth.
  std::sort(detections.begin(), detections.end(), [](const Detection& a, const Detection& b) {
    const double ra = a.RangeM(), rb = b.RangeM();
    if (ra != rb) return ra < rb;
    return a.position_m.y() < b.position_m.y();
  });
  return detections;
}

}  // namespace radcam::radar
