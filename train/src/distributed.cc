#include "distributed.h"

#include <vector>

#include "radcam/core/error.h"
#include "radcam/core/format.h"

namespace radcam::train {

namespace fs = std::filesystem;

void SyncFromRankZero(CalibNet& net, const StageContext& c, bool with_parameters) {
  if (!c.group) return;
  torch::NoGradGuard no_grad;
  std::vector<torch::Tensor> tensors;
  if (with_parameters) tensors = net->parameters();
  for (const auto& b : net->buffers()) tensors.push_back(b);
  c.group->Broadcast(tensors, with_parameters ? "the broadcast of rank 0's weights"
                                              : "the broadcast of rank 0's batch-norm statistics");
}

void CheckReplicasAgree(CalibNet& net, const StageContext& c, int epoch) {
  if (!c.group) return;
  torch::NoGradGuard no_grad;
  double sum = 0;
  for (const auto& p : net->parameters()) sum += p.to(torch::kDouble).sum().item<double>();
  torch::Tensor lo = torch::tensor({sum}, torch::TensorOptions().dtype(torch::kDouble));
  torch::Tensor hi = lo.clone();
  c.group->AllreduceMin(lo, "the replica check");
  c.group->AllreduceMax(hi, "the replica check");
  if (lo.item<double>() != hi.item<double>()) {
    throw Error("distributed training: the ranks' weights differ after epoch " +
                std::to_string(epoch) + " (checksums " + FormatNumber(lo.item<double>()) + " .. " +
                FormatNumber(hi.item<double>()) +
                "); every rank must run the same radcam on the same data and config");
  }
}

void CheckResumeAgrees(const StageContext& c, const fs::path& state_file, int epoch) {
  if (!c.group) return;
  torch::Tensor e =
      torch::tensor({static_cast<double>(epoch)}, torch::TensorOptions().dtype(torch::kDouble));
  std::vector<torch::Tensor> v{e};
  c.group->Broadcast(v, "the resume check");
  const int rank0_epoch = static_cast<int>(e.item<double>());
  if (rank0_epoch != epoch) {
    throw Error(state_file.string() + ": " + c.group->world().RankName() +
                " would resume after epoch " + std::to_string(epoch) + ", rank 0 after epoch " +
                std::to_string(rank0_epoch) +
                "; every rank must see the same model folder (a shared file system)");
  }
}

bool BudgetEnds(const StageContext& c, double elapsed_s, double last_epoch_s) {
  double stop = c.o.stage_budget_minutes > 0 && last_epoch_s > 0 &&
                elapsed_s + last_epoch_s > 60 * c.o.stage_budget_minutes;
  if (c.group) {
    torch::Tensor t = torch::tensor({stop}, torch::TensorOptions().dtype(torch::kDouble));
    std::vector<torch::Tensor> v{t};
    c.group->Broadcast(v, "the budget decision");
    stop = t.item<double>();
  }
  return stop != 0;
}

std::string ValidationShare(std::size_t n, int ranks) {
  const std::size_t lo = n / ranks, hi = (n + ranks - 1) / ranks;
  return lo == hi ? std::to_string(lo) : std::to_string(lo) + "-" + std::to_string(hi);
}

}  // namespace radcam::train
