#include "stage_trainer.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <sstream>
#include <vector>

#include <torch/torch.h>

#include "batches.h"
#include "distributed.h"
#include "progress.h"
#include "radcam/core/config.h"
#include "radcam/core/error.h"
#include "radcam/core/file.h"
#include "radcam/core/format.h"
#include "radcam/core/random.h"
#include "radcam/core/rotation.h"
#include "radcam/train/network.h"
#include "rgb_features.h"
#include "schedule.h"
#include "training_set.h"

namespace radcam::train {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

torch::Tensor Loss(const TrainOptions& o, const torch::Tensor& pred, const torch::Tensor& label) {
  return o.loss == LossFunction::kGeodesic ? GeodesicLoss(pred, label, o.geodesic_alpha)
                                           : EuclideanLoss(pred, label, o.loss_axis_weights);
}

// The validation metrics. Distributed, each rank predicts its share of the samples (every
// size-th) and the sums are reduced, so every rank gets the same figures and the schedule and
// early stopping decide the same everywhere.
Metrics Evaluate(CalibNet& net, const RgbSource& rgb, const std::vector<Item>& all_items,
                 const StageContext& c) {
  const TrainOptions& o = c.o;
  std::vector<Item> share;
  if (c.group) {
    for (std::size_t i = c.group->rank(); i < all_items.size(); i += c.group->size())
      share.push_back(all_items[i]);
  }
  const std::vector<Item>& items = c.group ? share : all_items;
  const auto pred = Predict(net, rgb, items, c.norm, 64, c.device);
  Metrics m;
  torch::Tensor p = torch::empty({static_cast<long>(items.size()), 4}), l = torch::empty_like(p);
  for (std::size_t i = 0; i < items.size(); ++i) {
    const Eigen::Quaterniond q = CanonicalQuaternion(items[i].label);
    p[i] = torch::tensor({pred[i].w(), pred[i].x(), pred[i].y(), pred[i].z()}).to(torch::kFloat);
    l[i] = torch::tensor({q.w(), q.x(), q.y(), q.z()}).to(torch::kFloat);
    const double norm = pred[i].coeffs().norm();
    const Eigen::Matrix3d R_pred =
        norm > 1e-12 ? pred[i].normalized().toRotationMatrix() : Eigen::Matrix3d::Identity();
    const RotationError e = RotationErrorDeg(R_pred, q.toRotationMatrix());
    m.tilt += e.tilt_deg, m.pan += e.pan_deg, m.roll += e.roll_deg, m.total += e.total_deg;
  }
  double k = static_cast<double>(items.size());
  m.loss = items.empty() ? 0.0 : Loss(o, p, l).item<double>();
  if (c.group) {
    torch::Tensor sums = torch::tensor({m.loss * k, m.tilt, m.pan, m.roll, m.total, k},
                                       torch::TensorOptions().dtype(torch::kDouble));
    c.group->AllreduceSum(sums, "validation");
    const auto a = sums.accessor<double, 1>();
    k = a[5];
    m = Metrics{a[0] / k, a[1], a[2], a[3], a[4]};
  }
  m.tilt /= k, m.pan /= k, m.roll /= k, m.total /= k;
  return m;
}

// How far an epoch has come: its samples trained and the training loss summed over its batches.
struct EpochPlace {
  std::size_t done = 0;
  long batches = 0;
  double loss_sum = 0;
};

// One epoch's pass: the samples' shuffled order, where in it to start, and who is told.
struct EpochPass {
  std::vector<int> order;
  EpochPlace place;
  BatchProgress progress;
  std::function<void(const EpochPlace&)> after_batch;  // after each batch but the last
};

// One pass over the samples in `pass.order` from `pass.place` on (distributed: this rank's share
// of it, gradients averaged over the ranks every step); the mean training loss over all ranks.
double TrainEpoch(CalibNet& net, torch::optim::Adam& adam, const StageContext& c,
                  const RgbSource& rgb, const std::vector<Item>& items, EpochPass pass) {
  std::vector<int>& order = pass.order;
  const EpochPlace& place = pass.place;
  if (c.group) order = RankShare(order, c.group->rank(), c.group->size());
  const bool frozen = rgb.features.defined();
  net->train();
  if (frozen) {
    net->backbone->eval();
    net->mlpconv->eval();
  }
  double loss_sum = place.loss_sum;
  long batches = place.batches;
  std::size_t done = std::min(place.done, order.size());
  const std::size_t total = order.size();
  order.erase(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(done));
  Loader loader(rgb, items, std::move(order), c.o.batch_size, c.norm);
  Batch b;
  while (loader.Next(&b)) {
    adam.zero_grad();
    const torch::Tensor x = b.rgb.to(c.device), radar = b.radar.to(c.device);
    const torch::Tensor pred =
        frozen ? net->ForwardFromRgbFeatures(x, radar) : net->forward(x, radar);
    const torch::Tensor loss = Loss(c.o, pred, b.label.to(c.device));
    loss.backward();
    if (c.group) {
      std::vector<torch::Tensor> grads;
      for (auto& p : net->parameters()) {
        if (p.grad().defined()) grads.push_back(p.mutable_grad());
      }
      c.group->AllreduceMean(grads, "the gradient all-reduce");
    }
    adam.step();
    loss_sum += loss.item<double>();
    ++batches;
    done += static_cast<std::size_t>(b.label.size(0));
    pass.progress(done, total, loss_sum / batches);
    if (done < total) pass.after_batch({done, batches, loss_sum});
  }
  if (c.group) {
    torch::Tensor t = torch::tensor({loss_sum, static_cast<double>(batches)},
                                    torch::TensorOptions().dtype(torch::kDouble));
    c.group->AllreduceSum(t, "the training loss");
    loss_sum = t[0].item<double>();
    batches = static_cast<long>(t[1].item<double>());
  }
  return loss_sum / std::max(1L, batches);
}

// One epoch's figures, as the stage's log.csv row and its progress line.
struct EpochResult {
  int epoch = 0;
  double train_loss = 0;
  Metrics val;
  double lr = 0, seconds = 0, train_seconds = 0;
  std::size_t samples = 0;

  std::string LogRow() const {
    char row[256];
    std::snprintf(row, sizeof(row), "%d,%.6f,%.6f,%.4f,%.4f,%.4f,%.4f,%.6g,%.2f", epoch, train_loss,
                  val.loss, val.tilt, val.pan, val.roll, val.total, lr, seconds);
    return row;
  }
  std::string LogLine(const std::string& stage, int epochs, double eta_s) const {
    char line[256];
    std::snprintf(line, sizeof(line),
                  "%s epoch %d/%d: train loss %.4f, val loss %.4f, val error tilt %.2f pan %.2f "
                  "roll %.2f total %.2f deg, lr %.2g, %.1f s (%.0f samples/s), ETA <= %.0f s",
                  stage.c_str(), epoch, epochs, train_loss, val.loss, val.tilt, val.pan, val.roll,
                  val.total, lr, seconds, samples / std::max(1e-9, train_seconds), eta_s);
    return line;
  }
};

class StageTrainer {
 public:
  // `index`: the stage's place in the cascade (0: coarse), which seeds its initialisation.
  StageTrainer(std::string name, int index, const fs::path& model, const StageContext& context,
               const StageData& data, const std::function<void(const std::string&)>& log)
      : name_(std::move(name)),
        index_(index),
        model_(model),
        dir_(model / name_),
        context_(context),
        o_(context.o),
        data_(data),
        log_(log),
        net_(o_.Network()),
        train_rgb_{&data.train_frames, {}, o_.compute.fast_paths},
        val_rgb_{&data.val_frames, {}, o_.compute.fast_paths} {}

  StageSummary Run(const std::string& init_weights, bool resume) {
    Start(init_weights, resume);
    summary_.stop_reason = StopReason::kEpochs;
    for (int epoch = state_.epoch + 1; epoch <= o_.epochs; ++epoch) {
      if (StopsBefore(epoch)) break;
      RunEpoch(epoch);
    }
    return Finish();
  }

 private:
  void Start(const std::string& init_weights, bool resume) {
    if (context_.writer()) fs::create_directories(dir_);
    net_->Initialise(DeriveSeed(o_.seed, Stream::kInitialisation, index_));
    if (!init_weights.empty()) LoadWeights(net_, init_weights);
    net_->to(context_.device);
    net_->SetCompute(o_.compute);
    adam_ = std::make_unique<torch::optim::Adam>(net_->parameters(),
                                                 torch::optim::AdamOptions(o_.learning_rate));
    state_.lr = o_.learning_rate;
    const fs::path state_file = dir_ / "state.yaml";
    if (resume && fs::exists(state_file)) {
      log_rows_ = ResumeStage(net_, *adam_, dir_, context_, &state_,
                              [&](const std::string& l) { log_(name_ + ": " + l); });
    }
    CheckResumeAgrees(context_, state_file, state_.epoch);
    SyncFromRankZero(net_, context_, true);
    SetLearningRate(*adam_, state_.lr);
    if (!init_weights.empty() && state_.epoch == 0 && o_.divergence_factor > 0) {
      // The divergence guard's reference for the first epochs: what the start already does.
      state_.start_val_loss = Evaluate(net_, val_rgb_, data_.val_items, context_).loss;
      if (context_.writer()) SaveAtomically(net_, dir_ / "start.pt");
      log_(name_ + ": starting weights (" + init_weights + ") at validation loss " +
           FormatNumber(state_.start_val_loss));
    }
    summary_.stage = name_;
    summary_.train_samples = static_cast<std::int64_t>(data_.train_items.size());
    summary_.val_samples = static_cast<std::int64_t>(data_.val_items.size());
    stage_start_ = Clock::now();
    if (o_.freeze_rgb_after_epochs > 0)
      CheckFeaturesFit(data_.train_frames.size() + data_.val_frames.size(), net_);
    // Last: the starting weights' validation above must not see the checkpoint's.
    if (resume && !context_.group) {
      partial_ = LoadPartialEpoch(net_, *adam_, dir_, state_.epoch + 1, &partial_rng_);
      if (partial_) {
        net_->to(context_.device);
        net_->SetCompute(o_.compute);
        SetLearningRate(*adam_, state_.lr);
      }
    }
  }

  double Elapsed() const {
    return std::chrono::duration<double>(Clock::now() - stage_start_).count();
  }

  // Early stopping, or the wall-clock budget, ends the stage before `epoch`.
  bool StopsBefore(int epoch) {
    if (state_.bad_for_stop >= o_.early_stop_epochs) {
      summary_.stop_reason = StopReason::kEarlyStop;
      return true;
    }
    if (BudgetEnds(context_, Elapsed(), last_epoch_s_)) {
      summary_.stop_reason = StopReason::kBudget;
      log_(name_ + ": stopping before epoch " + std::to_string(epoch) +
           ", which would end past the " + FormatNumber(o_.stage_budget_minutes) + " min budget");
      return true;
    }
    return false;
  }

  // Progress lines inside an epoch. Made when the batches start: the redraw and a feature cache
  // before them (13 min on the perspectives set) would make the rate and the end wrong.
  BatchProgress EpochProgress(int epoch, std::size_t resumed_at) {
    return [this, epoch, clock = ProgressClock(o_.progress_interval_s, resumed_at)](
               std::size_t done, std::size_t total, double loss) mutable {
      double per_s = 0, left_s = 0;
      if (!clock.Due(done, total, &per_s, &left_s)) return;
      char line[192];
      std::snprintf(line, sizeof(line),
                    "%s epoch %d/%d: %zu of %zu samples (%.0f %%), train loss so far %.4f, %.0f "
                    "samples/s, training ends in ~%.0f s",
                    name_.c_str(), epoch, o_.epochs, done, total, 100.0 * done / total, loss, per_s,
                    left_s);
      log_(line);
    };
  }

  void RunEpoch(int epoch) {
    const auto t0 = Clock::now();
    // Each epoch's dropout masks from its own seed: a resumed run trains as an uninterrupted one.
    torch::manual_seed(
        Rng::DeriveSeed(DeriveSeed(o_.seed, Stream::kNetworkDropout, index_), epoch));
    std::vector<Item> redrawn;
    if (data_.redraw && epoch > 1) redrawn = data_.redraw(epoch);
    const std::vector<Item>& epoch_items = redrawn.empty() ? data_.train_items : redrawn;
    const bool frozen = o_.freeze_rgb_after_epochs > 0 && epoch > o_.freeze_rgb_after_epochs;
    if (frozen && !train_rgb_.features.defined())
      log_(name_ + ": " +
           FreezeRgbStream(net_, context_, &train_rgb_, &val_rgb_, name_, dir_ / kFeatureFile,
                           log_));
    EpochPlace place;
    if (partial_ && partial_->epoch == epoch) {
      place = {static_cast<std::size_t>(partial_->samples_done),
               static_cast<long>(partial_->batches), partial_->loss_sum};
      SetCpuRandomState(partial_rng_);  // the dropout masks go on as they would have
      log_(name_ + " epoch " + std::to_string(epoch) + ": resuming after " +
           std::to_string(place.done) + " of its " + std::to_string(epoch_items.size()) +
           " samples (its checkpoint inside the epoch)");
    }
    partial_.reset();
    const double train_loss =
        TrainEpoch(net_, *adam_, context_, train_rgb_, epoch_items,
                   {ShuffledOrder(epoch_items.size(), o_.seed, epoch), place,
                    EpochProgress(epoch, place.done), CheckpointInside(epoch, epoch_items.size())});
    const double train_s = std::chrono::duration<double>(Clock::now() - t0).count();
    trained_samples_ += static_cast<double>(epoch_items.size());
    training_seconds_ += train_s;
    CheckReplicasAgree(net_, context_, epoch);
    SyncFromRankZero(net_, context_, false);
    const Metrics v = Evaluate(net_, val_rgb_, data_.val_items, context_);
    const double seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    last_epoch_s_ = seconds;
    state_.epoch = epoch;
    std::string rolled_back;
    const std::string why = Divergence(o_, state_, v.loss, train_loss);
    state_.lowest_train_loss = std::min(state_.lowest_train_loss, train_loss);
    state_.last_epoch_taken_back = !why.empty();
    if (!why.empty()) {
      ++state_.bad_for_stop;
      rolled_back = RollBack(net_, *adam_, dir_, context_, why, &state_);
      // Back to weights from before the freeze, the stream is another: features from this one
      // would train the head on inputs the saved model never computes.
      if (train_rgb_.features.defined() && StreamKey(net_) != train_rgb_.stream_key) {
        train_rgb_.features = val_rgb_.features = torch::Tensor();
        rolled_back += "; its RGB stream is that epoch's, so its features are cached again";
      }
    } else if (UpdateSchedule(o_, v.loss, epoch, &state_, *adam_)) {
      if (context_.writer()) {
        SaveAtomically(net_, dir_ / "best.pt");
        SaveAtomically(*adam_, dir_ / "best_optimizer.pt");
      }
      summary_.best_val_total_deg = v.total;
    }
    const EpochResult r{epoch, train_loss, v, state_.lr, seconds, train_s, epoch_items.size()};
    log_rows_.push_back(r.LogRow());
    if (context_.writer()) WriteEpoch();
    double eta = seconds * (o_.epochs - epoch);
    if (o_.stage_budget_minutes > 0)
      eta = std::min(eta, std::max(0.0, 60 * o_.stage_budget_minutes - Elapsed()));
    log_(r.LogLine(name_, o_.epochs, eta));
    if (!rolled_back.empty()) log_(name_ + ": " + rolled_back);
  }

  // Writes a checkpoint after a batch when checkpoint_minutes have passed since the epoch's
  // batches began or the last one.
  std::function<void(const EpochPlace&)> CheckpointInside(int epoch, std::size_t samples) {
    if (!(o_.checkpoint_minutes > 0) || context_.group) return [](const EpochPlace&) {};
    return [this, epoch, samples, last = Clock::now()](const EpochPlace& p) mutable {
      if (std::chrono::duration<double>(Clock::now() - last).count() < 60 * o_.checkpoint_minutes)
        return;
      PartialEpoch partial{epoch, static_cast<int>(p.done), static_cast<int>(p.batches), p.loss_sum,
                           ""};
      SavePartialEpoch(net_, *adam_, dir_, partial);
      last = Clock::now();
      log_(name_ + " epoch " + std::to_string(epoch) + "/" + std::to_string(o_.epochs) +
           ": checkpoint after " + std::to_string(p.done) + " of " + std::to_string(samples) +
           " samples");
    };
  }

  // The log, the last weights and optimiser state, and the schedule's state: what a resumed run
  // starts from.
  void WriteEpoch() {
    std::string text =
        "epoch,train_loss,val_loss,val_tilt_deg,val_pan_deg,val_roll_deg,val_total_deg,lr,"
        "seconds\n";
    for (const auto& row : log_rows_) text += row + "\n";
    WriteFileAtomically((dir_ / "log.csv").string(), text);
    SaveAtomically(net_, dir_ / "last.pt");
    SaveAtomically(*adam_, dir_ / "optimizer.pt");
    WriteFileAtomically((dir_ / "state.yaml").string(), ToYaml(state_));
    RemovePartialEpoch(dir_);
  }

  StageSummary Finish() {
    // Every epoch taken back to the weights it started from: the stage keeps those.
    const bool kept_start =
        state_.best_epoch == 0 && state_.epoch > 0 && fs::exists(dir_ / "start.pt");
    if (state_.best_epoch == 0 && !kept_start)
      throw Error(name_ + ": no epoch was trained (epochs = " + std::to_string(o_.epochs) + ")");
    if (kept_start) log_(name_ + ": no epoch improved on its starting weights; keeping them");
    if (context_.writer()) {
      fs::copy_file(dir_ / (kept_start ? "start.pt" : "best.pt"), model_ / (name_ + ".pt"),
                    fs::copy_options::overwrite_existing);
    }
    // The next stage (on every rank) reads what rank 0 has just written.
    if (context_.group) context_.group->Barrier("the end of the " + name_ + " stage");
    summary_.epochs_run = state_.epoch;
    summary_.best_epoch = state_.best_epoch;
    // A resumed stage whose best epoch came before this run: its error is in the log.
    const auto best_row = static_cast<std::size_t>(state_.best_epoch - 1);
    if (summary_.best_val_total_deg == 0 && best_row < log_rows_.size()) {
      std::vector<std::string> fields;
      std::stringstream row(log_rows_[best_row]);
      for (std::string f; std::getline(row, f, ',');) fields.push_back(f);
      if (fields.size() > 6) summary_.best_val_total_deg = std::stod(fields[6]);  // val_total_deg
    }
    summary_.best_val_loss = state_.best_val_loss;
    summary_.seconds = Elapsed();
    summary_.samples_per_second = training_seconds_ > 0 ? trained_samples_ / training_seconds_ : 0;
    return summary_;
  }

  const std::string name_;
  const int index_;
  const fs::path model_, dir_;
  const StageContext& context_;
  const TrainOptions& o_;
  const StageData& data_;
  const std::function<void(const std::string&)>& log_;
  CalibNet net_;
  std::unique_ptr<torch::optim::Adam> adam_;  // made after the weights are loaded
  EpochState state_;
  std::optional<PartialEpoch> partial_;  // a checkpoint inside the next epoch, resumed from
  torch::Tensor partial_rng_;
  std::vector<std::string> log_rows_;
  StageSummary summary_;
  RgbSource train_rgb_, val_rgb_;
  Clock::time_point stage_start_;
  double trained_samples_ = 0, training_seconds_ = 0, last_epoch_s_ = 0;
};

}  // namespace

StageSummary TrainStage(const StageRun& run, const fs::path& model, const StageContext& context,
                        const StageData& data, const std::function<void(const std::string&)>& log) {
  return StageTrainer(run.name, run.index, model, context, data, log)
      .Run(run.init_weights, run.resume);
}

}  // namespace radcam::train
