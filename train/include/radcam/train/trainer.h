#pragma once

// Training of one stage or the whole cascade (docs/method.md): samples from radcam datasets, Adam,
// reduce-on-plateau, early stopping, checkpoints every epoch, CSV logs and learning curves.

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "radcam/train/compute.h"
#include "radcam/train/network_options.h"
#include "radcam/train/sample.h"
#include "radcam/train/world.h"

namespace radcam::train {

// Enums are named by EnumNames (for the config archive and the CLI alike), defined in
// src/options.cc, torch-free.
enum class LossFunction { kEuclidean, kGeodesic };
enum class Device { kCpu, kCuda };
enum class Stage { kCoarse, kFine, kCascade };
enum class StopReason { kEpochs, kEarlyStop, kBudget };
const std::vector<std::pair<LossFunction, std::string_view>>& EnumNames(LossFunction);
const std::vector<std::pair<Device, std::string_view>>& EnumNames(Device);
const std::vector<std::pair<Stage, std::string_view>>& EnumNames(Stage);
const std::vector<std::pair<StopReason, std::string_view>>& EnumNames(StopReason);

struct TrainOptions {
  int epochs = 100;  // at most; early stopping usually ends sooner
  int batch_size = 16;
  double learning_rate = 0.002;  // Adam
  double lr_factor = 0.2;        // reduce on plateau ...
  int lr_patience_epochs = 5;    // ... after this many epochs without validation improvement
  int early_stop_epochs = 10;    // stop after this many epochs without improvement
  // An epoch whose validation loss exceeds this many times the best so far is a divergence (a
  // loss spike that Adam at the learning rate does not recover from): the stage goes back to the
  // best epoch's weights and optimiser state and reduces the learning rate by lr_factor. 0: off
  // (the paper). A departure from the paper, a safety net for long runs (docs/training.md).
  double divergence_factor = 2.0;
  // So is an epoch whose training loss exceeds this many times the lowest of the epochs before it
  // while the validation loss did not improve: a spike Adam climbed back from only part of the way
  // before the validation. 0: off (the paper); a departure from it as above.
  double training_divergence_factor = 2.0;
  LossFunction loss = LossFunction::kEuclidean;
  double geodesic_alpha = 0.005;
  // Weights of the tilt, pan and roll errors in the Euclidean loss (see EuclideanLoss); the
  // paper's is [1, 1, 1]. Its public successor weighted pan for nuScenes; roll moves the radar
  // image least (docs/training.md).
  std::vector<double> loss_axis_weights = {1, 1, 1};
  double dropout = 0.5;
  int samples_per_frame = 1;  // decalibrated samples drawn from each frame
  // Draw fresh decalibrations for the training samples every epoch (the fine stage's residuals
  // are recomputed with the coarse net each epoch too). The paper fixes one dataset D; with the
  // few thousand frames a CPU budget allows, a fixed D is memorised within a few epochs, and
  // redrawing is what keeps the validation error falling. Validation samples stay fixed.
  bool redraw_each_epoch = true;
  // Wall-clock budget per stage in minutes (0: none): no epoch starts that would end past it,
  // judged by the last epoch's duration.
  double stage_budget_minutes = 0;
  // Seconds between progress lines inside an epoch (samples done, rate, the epoch's ETA) and
  // while RGB features are cached; an end-to-end epoch of 31,000 samples takes 21-35 min on a
  // 2-core AVX2 machine, its feature cache 13 min. 0: none.
  double progress_interval_s = 60;
  // Minutes between checkpoints inside an epoch: the weights, the optimiser, the random state and
  // the place in the epoch's order (MODEL/STAGE/partial.yaml), so that a run ended hard loses at
  // most this much of an end-to-end epoch (an hour on a busy 2-core machine) and, resumed, trains
  // on as the uninterrupted run would, bit for bit. 0: at the end of each epoch only. Not in a
  // distributed run (every rank would have to stop at the same batch).
  double checkpoint_minutes = 10;
  // Start the fine net from the trained coarse net's weights instead of a fresh initialisation
  // (the paper trains both from their own initialisation). The fine net's task is the coarse
  // one at a smaller scale, so on a CPU budget it starts where the coarse net ended.
  bool fine_starts_from_coarse = true;
  // Fine stages after the coarse one, each trained on the residuals of all the stages before it
  // and starting from the previous stage's weights (fine_starts_from_coarse); named fine,
  // fine2, fine3. The paper has one. Roll is learnt once tilt and pan are below ~0.3 deg
  // (bench/roll, experiment e), which the first fine stage leaves (docs/training.md). Raising it
  // on a trained model and resuming trains the new stages only.
  int fine_stages = 1;
  // Epochs trained end to end before the RGB stream (MobileNet + MlpConv) is frozen; after them
  // its output is computed once per frame and only the embeddings and the head train, many
  // times faster per epoch (docs/training.md). 0: never, the paper's end-to-end schedule. A
  // departure from the paper.
  int freeze_rgb_after_epochs = 0;
  // Each training frame's camera turned about its centre once, by tilt, pan and roll drawn
  // from U(+-these) degrees (TurnCamera: the image warped, the true extrinsic turned with it),
  // so the stations' views vary within a station too. Trained on a few stations' views, the
  // net also learns where their radar detections lie in the image, and on another station
  // that prior biases its tilt by ~0.45 deg per degree of camera pitch away from the training
  // stations' mean (docs/results.md). Validation frames are left as they are. [0, 0, 0]: off
  // (the paper). Needs undistorted images, as synthetic data has. A departure from the paper.
  std::vector<double> camera_turn_deg = {0, 0, 0};
  // Each training sample loses a share of its frame's radar detections, drawn from U(0, this)
  // per sample, each detection dropped with that probability (a sample that the drop would take
  // below the paper's filter keeps them all), so one frame and decalibration are seen with
  // different counts. Tried against the nets' count-dependent bias on unseen stations: at 0.5
  // it left that bias as it was (docs/training.md, "Dropped detections"). Validation samples
  // keep every detection. 0: off (the paper). A departure from the paper.
  double detection_dropout = 0;
  // The radar input of each sample also times R / its detections in the image, R the training
  // samples' mean count (Normalisation::radar_reference_detections): the radar embedding, a
  // sum over the detections in the paper's network, becomes an average. On stations a model was
  // not trained on, its offset grows with the count; applied at inference only to a summed
  // model it took T2's tilt from 0.46 to 0.38 deg (docs/results.md). false: the paper.
  bool radar_per_detection = false;
  std::uint64_t seed = 1;  // samples, initialisation, shuffling, camera turns, detection dropout
  int threads = 0;  // torch intra-op threads; 0: the cores other work leaves idle (IdleCores)
  int loader_threads = 1;  // threads building samples and batches beside the network
  Device device = Device::kCpu;
  ComputeOptions compute;  // how the network computes (same function, same checkpoints)
  SampleOptions sample;

  template <class A>
  void Serialize(A* a) {
    a->Visit("epochs", &epochs);
    a->Visit("batch_size", &batch_size);
    a->Visit("learning_rate", &learning_rate);
    a->Visit("lr_factor", &lr_factor);
    a->Visit("lr_patience_epochs", &lr_patience_epochs);
    a->Visit("early_stop_epochs", &early_stop_epochs);
    a->Visit("divergence_factor", &divergence_factor);
    a->Visit("training_divergence_factor", &training_divergence_factor);
    a->Visit("loss", &loss);
    a->Visit("geodesic_alpha", &geodesic_alpha);
    a->Visit("loss_axis_weights", &loss_axis_weights);
    a->Visit("dropout", &dropout);
    a->Visit("samples_per_frame", &samples_per_frame);
    a->Visit("redraw_each_epoch", &redraw_each_epoch);
    a->Visit("stage_budget_minutes", &stage_budget_minutes);
    a->Visit("progress_interval_s", &progress_interval_s);
    a->Visit("checkpoint_minutes", &checkpoint_minutes);
    a->Visit("fine_starts_from_coarse", &fine_starts_from_coarse);
    a->Visit("fine_stages", &fine_stages);
    a->Visit("freeze_rgb_after_epochs", &freeze_rgb_after_epochs);
    a->Visit("camera_turn_deg", &camera_turn_deg);
    a->Visit("detection_dropout", &detection_dropout);
    a->Visit("radar_per_detection", &radar_per_detection);
    a->Visit("seed", &seed);
    a->Visit("threads", &threads);
    a->Visit("loader_threads", &loader_threads);
    a->Visit("device", &device);
    a->Visit("compute", &compute);
    a->Visit("sample", &sample);
  }
  // The network these options train: the sample size and the dropout.
  NetworkOptions Network() const { return {sample.width_px, sample.height_px, dropout}; }

  // Messages name "train.KEY" and the value.
  bool IsValid(std::string* why) const;
  // The checks behind IsValid, with keys relative to this struct (core/validator.h).
  void Validate(const Validator& v) const;
};

// Reads a training config file strictly (unknown keys and bad values name file:line), then applies
// `overrides` ("key.path=value", as `radcam train --set`; an error names "--set key=value"). An
// empty path starts from the defaults.
TrainOptions LoadTrainOptions(const std::string& path,
                              const std::vector<std::string>& overrides = {});

// The name of the cascade's stage `index` (0: "coarse", 1: "fine", 2: "fine2", ...): its folder
// and its weights file NAME.pt in a model folder.
std::string StageName(int index);

struct TrainRequest {
  std::vector<std::string> train_data;  // dataset folders (shards or several datasets)
  std::vector<std::string> val_data;
  std::string out;                // the model folder
  Stage stage = Stage::kCascade;  // kFine: every fine stage (they need MODEL/coarse.pt)
  std::string init_from;          // a model folder whose weights start this run
  bool resume = false;            // continue from out's checkpoints
  TrainOptions options;
  // Distributed data-parallel training when world.size > 1 (WorldFromEnvironment): every rank
  // runs Train with the same request; rank 0 alone writes `out` and logs.
  World world;
};

struct StageSummary {
  std::string stage;
  int epochs_run = 0;
  int best_epoch = 0;
  double best_val_loss = 0;
  double best_val_total_deg = 0;  // mean total angle error of the predicted correction
  std::int64_t train_samples = 0, val_samples = 0;
  double seconds = 0;
  double samples_per_second = 0;
  StopReason stop_reason = StopReason::kEpochs;
};

// Trains and writes the model folder; progress goes to `log` (one line per epoch). Throws
// radcam::Error for bad input (empty datasets, no usable sample, a corrupt checkpoint, CUDA
// asked for but unavailable).
std::vector<StageSummary> Train(const TrainRequest& request,
                                const std::function<void(const std::string&)>& log);

}  // namespace radcam::train
