#pragma once

// One episode of a scenario made into dataset frames: SUMO's traffic (sim/), the camera image
// (render/) and the radar scan (radar_model/) of each frame, with the ground truth. What
// `radcam generate`, `radcam demo` and bench/generate run.

#include <future>
#include <memory>
#include <string>
#include <vector>

#include "radcam/core/dataset.h"
#include "radcam/core/world_state.h"
#include "radcam/radar_model/radar_model.h"
#include "radcam/render/render_options.h"
#include "radcam/render/renderer.h"
#include "radcam/scenarios/scenario.h"

namespace radcam::synth {

// Pure conversions, testable without SUMO or GL.
// The renderer's options for a scenario's environment, anti-aliasing and scenery seed.
render::RenderOptions RenderOptionsFor(const Scenario& s);
// "e0003-000042": episode and frame, sorted as generated.
std::string FrameId(int episode, int frame);
// A scan as dataset records; *vehicle_of gets each detection's vehicle id (0: clutter).
std::vector<RadarRecord> ToRadarRecords(const std::vector<radar::Detection>& detections,
                                        std::vector<std::uint32_t>* vehicle_of);
// The world's vehicles as ground truth, with their visible boxes from the render.
std::vector<TruthVehicle> ToTruth(const WorldState& world,
                                  const std::vector<render::VehicleVisibility>& visibility);
// The rig an episode's frames are taken with (camera at the stored size, true extrinsic, poses).
RigRecord RigFor(const Scenario& s);

struct SynthFrame {
  FrameEntry entry;
  cv::Mat image;
  std::vector<RadarRecord> radar;
  FrameTruth truth;
};

// Wall time per stage over the frames made so far, seconds.
struct StageTimes {
  double sim_s = 0, render_s = 0, radar_s = 0;
  render::FrameTimings render_phases;  // render_s by phase, summed over the frames
  long frames = 0;                     // frames made (skipped ones are simulated, not counted)
};

class EpisodeGenerator {
 public:
  // Starts the episode's simulation; the first Advance() reaches frame `first_frame`, so a
  // window or a resumed run sees exactly the traffic an uninterrupted run saw. With `frames`
  // (the Advance() calls to come, 0: not said), each Advance() but the last starts simulating
  // the next frame on another thread, beside the current frame's Make(): the same SUMO steps in
  // the same order, so the same data, while the renderer leaves a core idle.
  EpisodeGenerator(const Scenario& s, int first_frame, int frames = 0);
  ~EpisodeGenerator();

  // Simulates up to the next frame and returns its id.
  std::string Advance();
  // Renders and scans the frame Advance() reached (skip it for frames a resumed run has).
  SynthFrame Make();
  // The same, the rendering on one of two renderers of their own threads, in turn: with the
  // frame before still rendering, the next can be advanced and start too. Get the frames in
  // order; the generator must outlive them.
  std::future<SynthFrame> MakeAsync();
  // Complete once every frame made has been got.
  const StageTimes& times() const { return times_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  StageTimes times_;
};

}  // namespace radcam::synth
