#pragma once

// What the parts of a stage's training share: the run's context, the schedule's state, the
// validation figures and the data a stage trains on.

#include <cstddef>
#include <functional>
#include <vector>

#include <torch/torch.h>

#include "process_group.h"
#include "radcam/train/model.h"
#include "radcam/train/trainer.h"
#include "training_set.h"

namespace radcam::train {

struct EpochState {
  int epoch = 0;  // last completed
  double best_val_loss = 1e300;
  int best_epoch = 0;
  int bad_for_lr = 0, bad_for_stop = 0;
  double lr = 0;
  // Whether the divergence guard took the last epoch back, so that a resumed run does not take
  // it back (and cut the learning rate) a second time.
  bool last_epoch_taken_back = false;
  // A stage that starts from existing weights (--init-from, a fine stage from the coarse one):
  // their validation loss before epoch 1 (start.pt), the divergence guard's reference until an
  // epoch improves; 1e300 for a stage from fresh weights. Not part of the schedule.
  double start_val_loss = 1e300;
  // The lowest training loss of the epochs before the last one; not saved: a resumed run derives
  // it from the log, which older model folders have too.
  double lowest_train_loss = 1e300;
  template <class A>
  void Serialize(A* a) {
    a->Visit("epoch", &epoch);
    a->Visit("best_val_loss", &best_val_loss);
    a->Visit("best_epoch", &best_epoch);
    a->Visit("bad_for_lr", &bad_for_lr);
    a->Visit("bad_for_stop", &bad_for_stop);
    a->Visit("lr", &lr);
    a->Visit("last_epoch_taken_back", &last_epoch_taken_back);
    a->Visit("start_val_loss", &start_val_loss);
  }
};

struct Metrics {
  double loss = 0, tilt = 0, pan = 0, roll = 0, total = 0;
};

// What every phase of a stage reads.
struct StageContext {
  const TrainOptions& o;
  const Normalisation& norm;
  torch::Device device;
  ProcessGroup* group = nullptr;  // the other ranks of a distributed run; null: one process
  bool writer() const { return !group || group->rank() == 0; }  // rank 0 writes the files
};

// Training samples of one epoch (the epoch counts from 1).
using ItemSource = std::function<std::vector<Item>(int epoch)>;

// Called after each batch with the samples done and in all (this rank's) and the mean training
// loss so far.
using BatchProgress = std::function<void(std::size_t, std::size_t, double)>;

// What one stage trains and validates on. The samples may be redrawn each epoch (`redraw`).
struct StageData {
  const std::vector<Frame>& train_frames;
  const std::vector<Item>& train_items;
  const ItemSource& redraw;
  const std::vector<Frame>& val_frames;
  const std::vector<Item>& val_items;
};

}  // namespace radcam::train
