#pragma once

// What a distributed run adds to a stage (process_group.h): every rank starting from rank 0's
// weights, the check that the replicas stay identical, and the decisions every rank must share.

#include <cstddef>
#include <filesystem>
#include <string>

#include "radcam/train/network.h"
#include "stage.h"

namespace radcam::train {

// Rank 0's weights and running statistics into every rank (DDP's start; before validation too,
// so that every rank validates, and rank 0 saves, the same network).
void SyncFromRankZero(CalibNet& net, const StageContext& c, bool with_parameters);

// Replicas that take the same averaged gradients stay bit-identical; a difference means they
// trained on different data or code, and every figure after it would be wrong.
void CheckReplicasAgree(CalibNet& net, const StageContext& c, int epoch);

// Distributed, every rank must resume from the same epoch: the model folder has to be one folder
// that every rank sees (a shared file system across machines).
void CheckResumeAgrees(const StageContext& c, const std::filesystem::path& state_file, int epoch);

// Whether the wall-clock budget ends the stage before the next epoch: rank 0's clock decides for
// every rank.
bool BudgetEnds(const StageContext& c, double elapsed_s, double last_epoch_s);

// "200" or "33-34": how many validation samples each rank predicts.
std::string ValidationShare(std::size_t n, int ranks);

}  // namespace radcam::train
