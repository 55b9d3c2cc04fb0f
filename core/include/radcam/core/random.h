#pragma once

#include <cstdint>
#include <random>

namespace radcam {

// The named random streams: every seed radcam derives from a user's seed is
// DeriveSeed(seed, Stream::k..., index), so each stream has its own line of seeds and no two
// streams can meet whatever the indices (episodes, frames, epochs). Never reorder or reuse a
// value: it would change every dataset and model (bump kGeneratorVersion in dataset.h if you must).
enum class Stream : std::uint64_t {
  // generate, per episode
  kScenarioDraws = 1,  // the scenario file's distributions
  kTraffic = 2,        // SUMO's seed and the drawn vehicle types
  kVehicleRcs = 3,     // each vehicle's RCS offset (radar_model)
  kScenery = 4,        // trees, bushes and other scenery
  kEpisodeFrames = 5,  // the frames of the episode; index then frame: DeriveSeed(that, f)
  // generate, per frame (from the frame's seed)
  kRadarScan = 6,
  kRender = 7,  // image noise and anything else random in the renderer
  // train
  kInitialisation = 8,  // network weights, per stage
  kTrainSamples = 9,    // the fixed training samples
  kValSamples = 10,     // the validation samples
  kShuffle = 11,        // per epoch
  kRedraw = 12,         // fresh training decalibrations per epoch (index: the stage, coarse 0)
  // eval
  kEvalSamples = 13,         // random protocol, per frame
  kEvalDecalibrations = 14,  // static and temporal protocols
  // train, per training frame
  kCameraTurns = 15,  // TrainOptions::camera_turn_deg
  // train, per training sample
  kDetectionDropout = 16,  // TrainOptions::detection_dropout
  // train, per stage, then per epoch: DeriveSeed(DeriveSeed(seed, this, stage), epoch)
  kNetworkDropout = 17,  // the head's dropout masks (torch's generator)
  // inference, per input: the cascade's restarts (train::CascadeModel::set_restarts)
  kRestarts = 18,
  // generate, per episode: street lights, signs and buildings (core/roadside.h)
  kRoadside = 19,
};

// A seed for index `index` of stream `stream` under `seed`.
std::uint64_t DeriveSeed(std::uint64_t seed, Stream stream, std::uint64_t index);

// A seeded random source whose sequence is the same on every platform and standard library:
// std::mt19937_64's output is fixed by the standard, but std::*_distribution are not, so the
// transforms to uniform and normal variates are our own.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}

  // An independent seed for a sub-stream (an episode, a frame, a worker), so that the draws of
  // one part do not depend on how many draws another part made. Across radcam's components use
  // the named form above; this one numbers the parts inside one stream.
  static std::uint64_t DeriveSeed(std::uint64_t seed, std::uint64_t stream);

  std::uint64_t NextU64() { return engine_(); }
  // Uniform on [0, 1), 53 random bits.
  double Uniform01();
  // Uniform on [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform01(); }
  // Normal with the given mean and standard deviation (Marsaglia's polar method).
  double Normal(double mean, double stddev);

 private:
  std::mt19937_64 engine_;
  bool has_spare_normal_ = false;
  double spare_normal_ = 0.0;
};

}  // namespace radcam
