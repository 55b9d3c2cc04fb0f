#pragma once

// A stage's schedule across its epochs: reduce-on-plateau, early stopping, the divergence guard
// that takes a bad epoch back, and the checkpoints a resumed run starts from.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <torch/torch.h>

#include "radcam/train/network.h"
#include "radcam/train/trainer.h"
#include "stage.h"

namespace radcam::train {

// Through a temporary file and a rename: a run killed while saving leaves the last checkpoint.
template <class T>
void SaveAtomically(T& object, const std::filesystem::path& path) {
  const std::filesystem::path tmp = path.string() + ".tmp";
  torch::save(object, tmp.string());
  std::filesystem::rename(tmp, path);
}

void SetLearningRate(torch::optim::Adam& adam, double lr);

// The log rows of the completed epochs (a crash may have logged one more).
std::vector<std::string> CompletedLogRows(const std::filesystem::path& log_file, int epochs);

// Reduce-on-plateau and early-stopping bookkeeping after an epoch's validation; true when the
// epoch is the best so far.
bool UpdateSchedule(const TrainOptions& o, double val_loss, int epoch, EpochState* state,
                    torch::optim::Adam& adam);

// Why the epoch just trained is a divergence, or "" where it is not: its validation loss exceeds
// divergence_factor times the best, or its training loss training_divergence_factor times the
// lowest of the epochs before it while the validation did not improve. The second catches a spike
// inside the epoch that Adam climbed back from only part of the way before the validation (the
// perspectives fine stage: training 0.027 -> 0.93, validation 1.4x the best); an epoch that
// improved the validation is never taken back.
std::string Divergence(const TrainOptions& o, const EpochState& s, double val_loss,
                       double train_loss);

// After a divergence: the best epoch's weights and optimiser state (a fresh optimiser where a
// checkpoint before best_optimizer.pt existed has none), the learning rate reduced. Returns the
// log line.
std::string RollBack(CalibNet& net, torch::optim::Adam& adam, const std::filesystem::path& dir,
                     const StageContext& c, const std::string& why, EpochState* state);

// Where an epoch stopped between two batches: a checkpoint inside an end-to-end epoch, which
// takes an hour on a busy 2-core machine (TrainOptions::checkpoint_minutes). MODEL/STAGE/
// partial.yaml, written last, names the weights, optimiser and random-state files beside it.
struct PartialEpoch {
  int epoch = 0;         // the epoch it is inside (completed epochs + 1)
  int samples_done = 0;  // of the epoch's shuffled order, a whole number of batches
  int batches = 0;
  double loss_sum = 0;  // the training loss summed over those batches
  std::string files;    // the prefix of its checkpoint files, in the stage's folder
  template <class A>
  void Serialize(A* a) {
    a->Visit("epoch", &epoch);
    a->Visit("samples_done", &samples_done);
    a->Visit("batches", &batches);
    a->Visit("loss_sum", &loss_sum);
    a->Visit("files", &files);
  }
};

// Writes `p` (its files named from its epoch and place) and removes the previous one's files.
void SavePartialEpoch(CalibNet& net, torch::optim::Adam& adam, const std::filesystem::path& dir,
                      PartialEpoch p);

// The checkpoint inside `epoch`, where the stage's folder has one: the weights and optimiser
// loaded, *rng_state the CPU generator's state to set when the epoch's batches start again.
// A checkpoint of another epoch (a run killed after its epoch ended) is removed.
std::optional<PartialEpoch> LoadPartialEpoch(CalibNet& net, torch::optim::Adam& adam,
                                             const std::filesystem::path& dir, int epoch,
                                             torch::Tensor* rng_state);

void RemovePartialEpoch(const std::filesystem::path& dir);

// The state of the generator dropout draws from (the CPU's), saved and set again.
torch::Tensor CpuRandomState();
void SetCpuRandomState(const torch::Tensor& state);

// Resuming: the state, weights and optimiser of the last completed epoch, and the log rows up
// to it; a run stopped after a divergence it did not take back (the guard off, or a model folder
// from before it) goes back to its best epoch now.
std::vector<std::string> ResumeStage(CalibNet& net, torch::optim::Adam& adam,
                                     const std::filesystem::path& dir, const StageContext& c,
                                     EpochState* state,
                                     const std::function<void(const std::string&)>& log);

}  // namespace radcam::train
