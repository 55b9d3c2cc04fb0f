#include "radcam/synth/episode.h"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <functional>
#include <future>
#include <mutex>
#include <optional>
#include <thread>
#include <utility>

#include "radcam/core/error.h"
#include "radcam/core/random.h"
#include "radcam/radar_model/barriers.h"
#include "radcam/sim/traffic_simulation.h"

namespace radcam::synth {
namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// A renderer on a thread of its own, where its GL context is current, doing the jobs given to
// it in order. Two of them render two frames at once: at the small sizes a frame's vertex work
// and set-up run on the thread that draws (llvmpipe spreads only the rasterisation over the
// cores), so one renderer leaves a core idle. Every frame's image depends on its inputs alone,
// so which worker draws it does not change it.
class RenderWorker {
 public:
  using Job = std::function<void(render::Renderer&)>;
  RenderWorker(const RoadGeometry& road, const render::RenderOptions& options,
               const std::vector<RoadsideObject>& roadside) {
    thread_ = std::thread([this, road, options, roadside] { Run(road, options, roadside); });
  }
  ~RenderWorker() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    ready_.notify_one();
    thread_.join();
  }
  RenderWorker(const RenderWorker&) = delete;
  RenderWorker& operator=(const RenderWorker&) = delete;

  // Waits until the renderer is built; rethrows what building it threw.
  void WaitUntilBuilt() { built_.get_future().get(); }
  std::future<void> Submit(Job job) {
    std::promise<void> done;
    std::future<void> f = done.get_future();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      jobs_.emplace_back(std::move(job), std::move(done));
    }
    ready_.notify_one();
    return f;
  }

 private:
  void Run(const RoadGeometry& road, const render::RenderOptions& options,
           const std::vector<RoadsideObject>& roadside) {
    std::optional<render::Renderer> renderer;
    try {
      renderer.emplace(road, options, roadside);
      built_.set_value();
    } catch (...) {
      built_.set_exception(std::current_exception());
    }
    while (true) {
      std::pair<Job, std::promise<void>> job;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        ready_.wait(lock, [this] { return stopping_ || !jobs_.empty(); });
        if (jobs_.empty()) return;
        job = std::move(jobs_.front());
        jobs_.pop_front();
      }
      try {
        if (!renderer) throw Error("render: the renderer could not be built");
        job.first(*renderer);
        job.second.set_value();
      } catch (...) {
        job.second.set_exception(std::current_exception());
      }
    }
  }

  std::promise<void> built_;
  std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<std::pair<Job, std::promise<void>>> jobs_;
  bool stopping_ = false;
  std::thread thread_;
};

}  // namespace

render::RenderOptions RenderOptionsFor(const Scenario& s) {
  render::Preset preset = render::Preset::kDay;
  switch (s.environment.weather) {
    case Weather::kClear:
      preset = render::Preset::kDay;
      break;
    case Weather::kOvercast:
    case Weather::kRain:
      preset = render::Preset::kOvercast;
      break;
    case Weather::kHaze:
      preset = render::Preset::kHaze;
      break;
    case Weather::kFog:
      preset = render::Preset::kFog;
      break;
  }
  render::RenderOptions o = render::WithPreset(render::RenderOptions{}, preset);
  const EnvironmentSpec& env = s.environment;
  o.road_wetness = env.road_wetness;
  o.time_of_day_h = env.time_of_day_h;
  if (env.fog_visibility_m > 0) o.fog_visibility_m = env.fog_visibility_m;
  o.effects = env.effects;
  // Never finer than the camera's own pixels: a stored image at the sensor's resolution is a
  // camera frame already.
  o.supersampling = std::max(
      1, std::min(s.sampling.supersampling, s.station.camera.width_px / s.sampling.image_width_px));
  o.samples = s.sampling.multisampling;
  o.ground_per_pixel = s.sampling.ground_per_pixel;
  o.scenery_seed = DeriveSeed(s.sampling.seed, Stream::kScenery, s.episode);
  return o;
}

std::string FrameId(int episode, int frame) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "e%04d-%06d", episode, frame);
  return buffer;
}

std::vector<RadarRecord> ToRadarRecords(const std::vector<radar::Detection>& detections,
                                        std::vector<std::uint32_t>* vehicle_of) {
  std::vector<RadarRecord> out;
  out.reserve(detections.size());
  for (const radar::Detection& d : detections) {
    RadarRecord r;
    r.position_m = d.position_m;
    r.vx_mps = d.velocity_mps.x();
    r.vy_mps = d.velocity_mps.y();
    r.rcs_dbsm = d.rcs_dbsm;
    r.vr_mps = d.radial_velocity_mps;
    if (d.dynamic_property >= 0) r.dyn_prop = d.dynamic_property;
    out.push_back(r);
    if (vehicle_of) vehicle_of->push_back(d.vehicle_id);
  }
  return out;
}

std::vector<TruthVehicle> ToTruth(const WorldState& world,
                                  const std::vector<render::VehicleVisibility>& visibility) {
  std::vector<TruthVehicle> out;
  out.reserve(world.vehicles.size());
  for (std::size_t i = 0; i < world.vehicles.size(); ++i) {
    const Vehicle& v = world.vehicles[i];
    TruthVehicle t;
    t.id = v.id;
    t.vehicle_class = v.vehicle_class;
    t.centre_m = v.centre_m;
    t.heading_deg = v.heading_deg;
    t.length_m = v.length_m;
    t.width_m = v.width_m;
    t.height_m = v.height_m;
    t.speed_mps = v.speed_mps;
    if (i < visibility.size()) {
      const render::VehicleVisibility& vis = visibility[i];
      if (vis.visible_pixels > 0) {
        t.box_u0 = vis.box.x;
        t.box_v0 = vis.box.y;
        t.box_u1 = vis.box.x + vis.box.width;
        t.box_v1 = vis.box.y + vis.box.height;
      }
      t.visible_fraction = vis.visible_fraction;
    }
    out.push_back(t);
  }
  return out;
}

RigRecord RigFor(const Scenario& s) {
  const CameraModel camera =
      s.station.camera.Model().Rescaled(s.sampling.image_width_px, s.sampling.image_height_px);
  RigRecord rig;
  rig.id = s.episode;
  rig.camera = CameraRecord::From(camera);
  rig.T_camera_radar = s.T_camera_radar().matrix();
  rig.episode = s.episode;
  rig.T_world_camera = s.T_world_camera().matrix();
  rig.T_world_radar = s.T_world_radar().matrix();
  rig.drawn = s.drawn;
  rig.scenario_yaml = ToYaml(s);
  return rig;
}

struct EpisodeGenerator::Impl {
  explicit Impl(const Scenario& s)
      : scenario(s),
        road(s.road),
        camera(s.station.camera.Model().Rescaled(s.sampling.image_width_px,
                                                 s.sampling.image_height_px)),
        T_camera_world(s.T_world_camera().inverse()),
        roadside(PlaceRoadside(road, s.roadside,
                               DeriveSeed(s.sampling.seed, Stream::kRoadside, s.episode))),
        radar(RadarOptionsFor(s), s.T_world_radar(), radar::BarrierSegments(road)),
        workers(MakeWorkers(road, RenderOptionsFor(s), roadside)),
        sim(s),
        episode_seed(DeriveSeed(s.sampling.seed, Stream::kEpisodeFrames, s.episode)) {
    radar.SetRoadside(roadside);
  }
  // Built on their threads while SUMO starts on this one.
  static std::vector<std::unique_ptr<RenderWorker>> MakeWorkers(
      const RoadGeometry& road, const render::RenderOptions& options,
      const std::vector<RoadsideObject>& roadside) {
    std::vector<std::unique_ptr<RenderWorker>> w;
    for (int k = 0; k < kRenderWorkers; ++k) {
      w.push_back(std::make_unique<RenderWorker>(road, options, roadside));
    }
    return w;
  }
  static constexpr int kRenderWorkers = 2;
  static radar::RadarOptions RadarOptionsFor(const Scenario& s) {
    radar::RadarOptions o = s.station.radar.model;
    if (o.vehicle_rcs_seed == 0) {
      o.vehicle_rcs_seed = DeriveSeed(s.sampling.seed, Stream::kVehicleRcs, s.episode);
    }
    return o;
  }
  Scenario scenario;
  RoadGeometry road;
  CameraModel camera;
  Eigen::Isometry3d T_camera_world;
  std::vector<RoadsideObject> roadside;  // what the renderer draws and the radar reflects
  radar::RadarModel radar;
  std::vector<std::unique_ptr<RenderWorker>> workers;
  std::size_t next_worker = 0;  // the one the next frame goes to, in turn
  std::mutex times_mutex;       // the workers add their render times
  TrafficSimulation sim;
  std::uint64_t episode_seed;
  WorldState world;
  int frame = -1;         // the frame Advance() reached
  int advances_left = 0;  // Advance() calls still to come, when the caller said
  // The next frame's traffic and its simulation time (seconds), simulated while this one is
  // made; only that thread touches `sim` until it is collected. Last, so destroyed first.
  std::future<std::pair<WorldState, double>> next;
};

EpisodeGenerator::EpisodeGenerator(const Scenario& s, int first_frame, int frames)
    : impl_(std::make_unique<Impl>(s)) {
  for (auto& w : impl_->workers) w->WaitUntilBuilt();
  const auto t0 = Clock::now();
  if (first_frame > 0) impl_->sim.Advance(first_frame * s.sampling.frame_interval_s);
  impl_->frame = first_frame - 1;
  impl_->advances_left = frames;
  times_.sim_s += Since(t0);
}

EpisodeGenerator::~EpisodeGenerator() {
  impl_->workers.clear();  // their last jobs add to times_, which goes before impl_
  if (impl_->next.valid()) impl_->next.wait();  // SUMO may not be closed under a running step
}

std::string EpisodeGenerator::Advance() {
  Impl& m = *impl_;
  const double dt_s = m.scenario.sampling.frame_interval_s;
  if (m.next.valid()) {
    std::pair<WorldState, double> next = m.next.get();
    m.world = std::move(next.first);
    times_.sim_s += next.second;
  } else {
    const auto t0 = Clock::now();
    m.world = m.sim.Advance(dt_s);
    times_.sim_s += Since(t0);
  }
  ++m.frame;
  if (--m.advances_left > 0) {
    m.next = std::async(std::launch::async, [&m, dt_s] {
      const auto t0 = Clock::now();
      WorldState w = m.sim.Advance(dt_s);
      return std::pair<WorldState, double>(std::move(w), Since(t0));
    });
  }
  return FrameId(m.scenario.episode, m.frame);
}

std::future<SynthFrame> EpisodeGenerator::MakeAsync() {
  Impl& m = *impl_;
  const std::uint64_t frame_seed =
      Rng::DeriveSeed(m.episode_seed, static_cast<std::uint64_t>(m.frame));
  // A moving rig: the radar scans at the frame's time from the ego's pose then; the camera
  // exposes camera_delay_s later, when the ego and the traffic have moved on.
  auto world = std::make_shared<const WorldState>(m.world);
  std::shared_ptr<const WorldState> camera_world = world;
  Eigen::Isometry3d T_camera_world = m.T_camera_world, T_world_radar = m.radar.T_world_radar();
  const EgoSpec& ego = m.scenario.ego;
  if (ego.enabled) {
    const Vehicle& body = *m.world.ego;
    T_world_radar = m.scenario.T_world_ego(body) * m.scenario.T_ego_radar();
    const Eigen::Vector2d v = body.Forward() * body.speed_mps;
    m.radar.SetPose(T_world_radar, Eigen::Vector3d(v.x(), v.y(), 0.0));
    camera_world = std::make_shared<const WorldState>(m.world.MovedOn(ego.camera_delay_s));
    T_camera_world =
        (m.scenario.T_world_ego(body, ego.camera_delay_s) * m.scenario.T_ego_camera()).inverse();
  }
  const auto t0 = Clock::now();
  Rng radar_rng(DeriveSeed(frame_seed, Stream::kRadarScan, 0));
  const std::vector<radar::Detection> detections = m.radar.Scan(m.world, radar_rng);
  times_.radar_s += Since(t0);
  auto out = std::make_shared<SynthFrame>();
  if (ego.enabled) {
    out->entry.T_camera_radar = (T_camera_world * T_world_radar).matrix();
    out->entry.T_world_camera = T_camera_world.inverse().matrix();
  }
  out->entry.id = FrameId(m.scenario.episode, m.frame);
  out->entry.time_s = m.world.time_s;
  out->entry.rig_id = m.scenario.episode;
  out->radar = ToRadarRecords(detections, &out->truth.detection_vehicle);
  const std::uint64_t render_seed = DeriveSeed(frame_seed, Stream::kRender, 0);
  RenderWorker& worker = *m.workers[m.next_worker++ % m.workers.size()];
  std::future<void> rendered = worker.Submit([this, &m, out, world, camera_world, T_camera_world,
                                              render_seed](render::Renderer& renderer) {
    const auto start = Clock::now();
    render::RenderResult image =
        renderer.Render(*camera_world, m.camera, T_camera_world, render_seed);
    const double render_s = Since(start);
    out->image = std::move(image.bgr);
    out->truth.vehicles = ToTruth(*world, image.visibility);
    std::lock_guard<std::mutex> lock(m.times_mutex);
    times_.render_s += render_s;
    times_.render_phases += renderer.LastFrameTimings();
    ++times_.frames;
  });
  return std::async(std::launch::deferred, [rendered = std::move(rendered), out]() mutable {
    rendered.get();
    return std::move(*out);
  });
}

SynthFrame EpisodeGenerator::Make() { return MakeAsync().get(); }

}  // namespace radcam::synth
