#include "radcam/train/trainer.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>
#include <string>

#include "batches.h"
#include "distributed.h"
#include "learning_curves.h"
#include "process_group.h"
#include "radcam/core/config.h"
#include "radcam/core/error.h"
#include "radcam/core/file.h"
#include "radcam/core/memory.h"
#include "radcam/core/random.h"
#include "radcam/core/rotation.h"
#include "radcam/train/cascade.h"
#include "radcam/train/model.h"
#include "radcam/train/network.h"
#include "rgb_features.h"
#include "stage.h"
#include "stage_trainer.h"
#include "training_set.h"

namespace radcam::train {

namespace {

namespace fs = std::filesystem;

// D' from D: each sample corrected by a trained stage (the coarse net, or a fine one for the next
// fine stage), re-projected and relabelled with the residual.
std::vector<Item> Residuals(CalibNet& stage, const RgbSource& rgb, const std::vector<Item>& items,
                            const Normalisation& n, const SampleOptions& so,
                            const torch::Device& device) {
  const std::vector<Frame>& frames = *rgb.frames;
  const auto pred = Predict(stage, rgb, items, n, 64, device);
  std::vector<Item> out(items.size());
  for (std::size_t i = 0; i < items.size(); ++i) {
    const Frame& f = frames[items[i].frame];
    const Eigen::Quaterniond q_hat =
        pred[i].coeffs().norm() > 1e-12 ? pred[i].normalized() : Eigen::Quaterniond::Identity();
    out[i].frame = items[i].frame;
    out[i].kept = items[i].kept;
    out[i].H = ApplyCorrection(q_hat, items[i].H);
    std::vector<Eigen::Vector3d> subset;
    out[i].radar =
        SparseRadar::From(RadarImage(f.camera.Rescaled(so.width_px, so.height_px), out[i].H,
                                     PointsOf(f, items[i], &subset), &out[i].projected));
    out[i].label = ResidualLabel(items[i].label, q_hat);
  }
  return out;
}

// A trained stage, fixed while the stages after it train on its residuals. Its RGB features per
// training frame serve every epoch's residuals (the same predictions as from the images, a full
// forward pass cheaper).
struct FixedStage {
  CalibNet net;
  RgbSource train, val;
};

FixedStage LoadFixedStage(const fs::path& weights, const StageContext& c,
                          const std::vector<Frame>& train_frames,
                          const std::vector<Frame>& val_frames,
                          const std::function<void(const std::string&)>& log) {
  const TrainOptions& o = c.o;
  const Normalisation& norm = c.norm;
  const torch::Device& device = c.device;
  CalibNet net(o.Network());
  LoadCheckpoint(net, weights.string());
  net->to(device);
  net->eval();
  net->SetCompute(o.compute);
  net->FoldBatchNorm();
  FixedStage f{net,
               {&train_frames, {}, net->compute().fast_paths},
               {&val_frames, {}, net->compute().fast_paths}};
  if (o.redraw_each_epoch && FeaturesFit(train_frames.size(), net)) {
    const std::string stage = weights.stem().string() + " (fixed)";
    f.train.stream_key = StreamKey(net);
    const std::string how = CachedFeatures(
        weights.parent_path() / weights.stem() / kFixedFeatureFile,
        FeaturesKey(f.train.stream_key, {&train_frames}, norm), c.writer(), {&f.train.features},
        [&] {
          return std::vector<torch::Tensor>{
              RgbFeaturesOf(net, train_frames, norm, device,
                            FramesProgress(stage + ": caching its RGB stream's features",
                                           train_frames.size(), o.progress_interval_s, log))};
        },
        stage, log);
    log(stage + ": its features of " + std::to_string(train_frames.size()) + " training frames (" +
        how + ")");
  }
  return f;
}

// The model's input normalisation: its own when resuming or training the fine stage alone,
// else the --init-from model's, else computed from the training samples.
Normalisation StartingNormalisation(const TrainRequest& req, const fs::path& norm_file,
                                    const std::vector<Frame>& train_frames,
                                    const std::vector<Item>& train_items,
                                    const std::function<void(const std::string&)>& log) {
  const TrainOptions& o = req.options;
  Normalisation norm;
  if ((req.resume || req.stage == Stage::kFine) && fs::exists(norm_file)) {
    ConfigDocument::FromFile(norm_file.string()).Read(&norm);
  } else if (!req.init_from.empty() && fs::exists(fs::path(req.init_from) / "normalisation.yaml")) {
    ConfigDocument::FromFile((fs::path(req.init_from) / "normalisation.yaml").string()).Read(&norm);
    // The option decides how this run's radar input is scaled, not the model it starts from:
    // otherwise a summed model fine-tuned with radar_per_detection=true would silently go on
    // summing (and the reverse).
    const bool averaged = norm.radar_reference_detections > 0;
    if (averaged != o.radar_per_detection) {
      norm.radar_reference_detections = o.radar_per_detection ? MeanProjected(train_items) : 0;
      char reference[32];
      std::snprintf(reference, sizeof(reference), "%.1f", norm.radar_reference_detections);
      log("--init-from " + req.init_from + ": that model " + (averaged ? "averages" : "sums") +
          " its radar input over the detections, this run " +
          (o.radar_per_detection
               ? std::string("averages it (radar_per_detection=true, reference ") + reference +
                     " detections)"
               : std::string("sums it (radar_per_detection=false)")) +
          ": its radar weights start on another input scale");
    }
  } else {
    norm = ComputeNormalisation(train_frames, train_items, o.radar_per_detection);
  }
  // What this run's network learns from, whatever the model it starts from saw: a station model
  // fine-tuned on a 2D radar's flat frames (as stored; training never lifts them) expects them.
  norm.flat_radar_share = FlatRadarShare(train_frames);
  return norm;
}

// A model folder's train.yaml: the configuration it was trained with.
std::string TrainYaml(TrainOptions o) {
  return "# the training config of this model\n" + ToYaml(o);
}

// A model folder's configuration as today's radcam reads it (keys added since at their defaults),
// with how the run works rather than what it learns (threads, progress lines, checkpoints) taken
// from `now`: a run started before a key existed, or on more cores, is the same configuration.
std::string StoredConfiguration(const fs::path& file, const TrainOptions& now) {
  TrainOptions stored;
  try {
    ConfigDocument::FromFile(file.string()).Read(&stored);
  } catch (const Error&) {
    return ReadWholeFile(file.string());  // a key today's radcam no longer has: compared as text
  }
  stored.threads = now.threads;
  stored.loader_threads = now.loader_threads;
  stored.progress_interval_s = now.progress_interval_s;
  stored.checkpoint_minutes = now.checkpoint_minutes;
  return TrainYaml(stored);
}

// An unfinished run of the whole cascade with the same configuration resumes by itself (after a
// session or a job that ended hard, the same command continues it): true when `out` holds a run
// whose train.yaml is this configuration's. One of another configuration is refused rather than
// overwritten. (--stage coarse|fine train one stage into a folder on purpose, as before.)
bool HoldsARunOfThisConfiguration(const std::string& out, const TrainOptions& o) {
  const fs::path model(out);
  if (!fs::exists(model / "train.yaml") ||
      !(fs::exists(model / "coarse" / "state.yaml") || fs::exists(model / "fine" / "state.yaml"))) {
    return false;
  }
  const std::string here = StoredConfiguration(model / "train.yaml", o);
  const std::string now = TrainYaml(o);
  if (here == now) return true;
  std::istringstream a(here), b(now);
  std::string la, lb;
  int line = 0;
  while (true) {
    ++line;
    const bool more_a = static_cast<bool>(std::getline(a, la));
    const bool more_b = static_cast<bool>(std::getline(b, lb));
    if (la != lb || !more_a || !more_b) break;
  }
  throw Error(out + " holds a run of another configuration (" + out +
              "/train.yaml:" + std::to_string(line) + ": '" + la + "', this run: '" + lb +
              "'); continue that run with --resume, or choose another --out");
}

}  // namespace

std::vector<StageSummary> Train(const TrainRequest& request,
                                const std::function<void(const std::string&)>& rank_log) {
  // --init-from takes a shipped model's name too.
  TrainRequest resolved = request;
  if (!resolved.init_from.empty()) {
    try {
      resolved.init_from = ResolveModel(request.init_from);
    } catch (const Error& e) {
      throw Error("--init-from: " + std::string(e.what()));
    }
  }
  const TrainRequest& req = resolved;
  const TrainOptions& o = req.options;
  // Distributed, rank 0 alone logs and writes; the others fail loudly or stay quiet.
  const bool writer = req.world.rank == 0;
  const std::function<void(const std::string&)> log = writer ? rank_log : [](const std::string&) {};
  std::string why;
  if (!o.IsValid(&why)) throw Error(why);
  if (req.train_data.empty()) throw Error("no training data given (--data)");
  if (req.val_data.empty()) throw Error("no validation data given (--val)");
  if (o.device == Device::kCuda && !torch::cuda::is_available()) {
    throw Error(
        "--device cuda: CUDA is not available to this build (Debian's libtorch is CPU-only; build "
        "radcam "
        "against a CUDA libtorch through CMAKE_PREFIX_PATH and run on a machine with a GPU)");
  }
  const torch::Device device(o.device == Device::kCuda ? torch::kCUDA : torch::kCPU);
  KeepFreedMemoryForReuse();
  // A rank takes the cores its launcher gave it, else its share of the machine's idle ones.
  torch::set_num_threads(o.threads > 0 ? o.threads
                         : req.world.cpus_per_rank > 0
                             ? req.world.cpus_per_rank
                             : std::max(1, IdleCores() / req.world.local_size));
  const fs::path model(req.out);
  if (!req.resume && req.stage == Stage::kCascade && HoldsARunOfThisConfiguration(req.out, o)) {
    resolved.resume = true;
    log("resuming the unfinished run in " + req.out + " (the same configuration)");
  }
  if (writer) fs::create_directories(model);
  std::unique_ptr<ProcessGroup> group;
  if (req.world.distributed()) group = ProcessGroup::Connect(req.world);

  log("compute: " + o.compute.Describe() + ", " + std::to_string(torch::get_num_threads()) +
      " torch threads");
  const auto train_frames =
      LoadFrames(req.train_data, o.sample, o.loader_threads + 1, log,
                 CameraTurns{o.camera_turn_deg, DeriveSeed(o.seed, Stream::kCameraTurns, 0)});
  const auto val_frames = LoadFrames(req.val_data, o.sample, o.loader_threads + 1, log);
  const auto train_items = BuildItems(train_frames, o, DeriveSeed(o.seed, Stream::kTrainSamples, 0),
                                      req.train_data.front(), o.detection_dropout);
  const auto val_items =
      BuildItems(val_frames, o, DeriveSeed(o.seed, Stream::kValSamples, 0), req.val_data.front());
  char mean_detections[32];
  std::snprintf(mean_detections, sizeof(mean_detections), "%.1f", MeanProjected(train_items));
  log("samples: " + std::to_string(train_items.size()) + " for training (" + mean_detections +
      " detections in the image on average" +
      (o.detection_dropout > 0 ? ", after detection_dropout" : "") + "), " +
      std::to_string(val_items.size()) + " for validation (frames with fewer than " +
      std::to_string(o.sample.min_projected) + " projected detections after " +
      std::to_string(o.sample.max_draws) + " draws are dropped)");
  if (group) {
    const std::size_t share = train_items.size() / group->size();
    log("distributed: " + std::to_string(group->size()) + " ranks (" + req.world.launcher +
        ", c10d over Gloo, rendezvous at " + req.world.master_addr + ":" +
        std::to_string(req.world.master_port) + "); each rank trains on " + std::to_string(share) +
        " of every epoch's " + std::to_string(train_items.size()) + " samples in batches of " +
        std::to_string(o.batch_size) + " (" + std::to_string(o.batch_size * group->size()) +
        " per optimiser step) and validates " + ValidationShare(val_items.size(), group->size()) +
        " of the " + std::to_string(val_items.size()) + " validation samples");
  }

  const fs::path norm_file = model / "normalisation.yaml";
  Normalisation norm = StartingNormalisation(req, norm_file, train_frames, train_items, log);
  if (writer) {
    WriteFileAtomically(norm_file.string(), ToYaml(norm));
    WriteFileAtomically((model / "train.yaml").string(), TrainYaml(o));
  }
  const StageContext context{o, norm, device, group.get()};

  std::vector<StageSummary> summaries;
  auto init = [&](const char* stage) {
    if (req.init_from.empty()) return std::string();
    const std::string p = StageWeightsFile(req.init_from, stage);
    if (p.empty())
      throw Error("--init-from " + req.init_from + ": no " + stage + ".pt in that model folder");
    return p;
  };
  // Redrawn samples: epoch e of each stage draws from its own seed, so a resumed run sees the
  // same samples as an uninterrupted one.
  auto draw = [&](std::uint64_t stage, int epoch) {
    return BuildItems(train_frames, o,
                      Rng::DeriveSeed(DeriveSeed(o.seed, Stream::kRedraw, stage), epoch),
                      req.train_data.front(), o.detection_dropout);
  };
  if (req.stage != Stage::kFine) {
    ItemSource redraw;
    if (o.redraw_each_epoch) redraw = [&](int epoch) { return draw(0, epoch); };
    const StageData data{train_frames, train_items, redraw, val_frames, val_items};
    summaries.push_back(
        TrainStage({"coarse", 0, init("coarse"), req.resume}, model, context, data, log));
    if (writer) PlotCurves(model, o.fine_stages);
  }
  if (req.stage != Stage::kCoarse) {
    // The stages already trained, fixed from here on: each fine stage trains on the residuals
    // they leave, recomputed through all of them when the samples are redrawn.
    std::vector<FixedStage> fixed;
    auto fix = [&](const std::string& name) {
      const fs::path weights = model / (name + ".pt");
      if (!fs::exists(weights))
        throw Error(req.out + ": stage " + StageName(static_cast<int>(fixed.size()) + 1) +
                    " needs a trained " + name + ".pt there");
      fixed.push_back(LoadFixedStage(weights, context, train_frames, val_frames, log));
    };
    auto residuals = [&](std::vector<Item> items, bool val) {
      for (FixedStage& f : fixed)
        items = Residuals(f.net, val ? f.val : f.train, items, norm, o.sample, device);
      return items;
    };
    fix("coarse");
    for (int k = 1; k <= o.fine_stages; ++k) {
      const std::string name = StageName(k);
      const auto train_k = residuals(train_items, false);
      const auto val_k = residuals(val_items, true);
      ItemSource redraw;
      if (o.redraw_each_epoch)
        redraw = [&, k](int epoch) { return residuals(draw(k, epoch), false); };
      // --init-from a model with fewer fine stages starts the new ones as below.
      std::string start;
      if (!req.init_from.empty() && (k == 1 || !StageWeightsFile(req.init_from, name).empty()))
        start = init(name.c_str());
      if (start.empty() && o.fine_starts_from_coarse)
        start = (model / (StageName(k - 1) + ".pt")).string();
      const StageData data{train_frames, train_k, redraw, val_frames, val_k};
      summaries.push_back(TrainStage({name, k, start, req.resume}, model, context, data, log));
      if (writer) PlotCurves(model, o.fine_stages);
      if (k < o.fine_stages) fix(name);
    }
  }
  if (writer) RemoveFeatureFiles(model, log);
  return summaries;
}

}  // namespace radcam::train
