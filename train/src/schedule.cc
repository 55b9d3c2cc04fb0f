#include "schedule.h"

#include <algorithm>
#include <cstdio>

#include <ATen/CPUGeneratorImpl.h>

#include "radcam/core/config.h"
#include "radcam/core/csv.h"
#include "radcam/core/error.h"
#include "radcam/core/file.h"

namespace radcam::train {

namespace fs = std::filesystem;

void SetLearningRate(torch::optim::Adam& adam, double lr) {
  for (auto& group : adam.param_groups())
    static_cast<torch::optim::AdamOptions&>(group.options()).lr(lr);
}

std::vector<std::string> CompletedLogRows(const fs::path& log_file, int epochs) {
  std::vector<std::string> rows;
  const CsvTable t = CsvTable::Read(log_file.string());
  for (std::size_t r = 0; r < t.rows() && static_cast<int>(r) < epochs; ++r) {
    std::string row;
    for (std::size_t c = 0; c < t.header().size(); ++c)
      row += (c ? "," : "") + t.Text(r, static_cast<int>(c));
    rows.push_back(row);
  }
  return rows;
}

bool UpdateSchedule(const TrainOptions& o, double val_loss, int epoch, EpochState* state,
                    torch::optim::Adam& adam) {
  if (val_loss < state->best_val_loss - 1e-9) {
    state->best_val_loss = val_loss;
    state->best_epoch = epoch;
    state->bad_for_lr = state->bad_for_stop = 0;
    return true;
  }
  ++state->bad_for_stop;
  if (++state->bad_for_lr >= o.lr_patience_epochs) {
    state->lr *= o.lr_factor;
    state->bad_for_lr = 0;
    SetLearningRate(adam, state->lr);
  }
  return false;
}

std::string Divergence(const TrainOptions& o, const EpochState& s, double val_loss,
                       double train_loss) {
  char why[160];
  if (s.best_epoch == 0) {
    // Nothing better than the start yet: only a stage that started from existing weights has a
    // reference, their own validation loss (a fine stage diverging in its first epoch).
    if (o.divergence_factor > 0 && s.start_val_loss < 1e300 &&
        val_loss > o.divergence_factor * s.start_val_loss) {
      std::snprintf(why, sizeof(why),
                    "validation loss %.4f > %g x that of the weights it started from, %.4f",
                    val_loss, o.divergence_factor, s.start_val_loss);
      return why;
    }
    return "";
  }
  if (o.divergence_factor > 0 && val_loss > o.divergence_factor * s.best_val_loss) {
    std::snprintf(why, sizeof(why), "validation loss %.4f > %g x the best, %.4f at epoch %d",
                  val_loss, o.divergence_factor, s.best_val_loss, s.best_epoch);
    return why;
  }
  if (o.training_divergence_factor > 0 &&
      train_loss > o.training_divergence_factor * s.lowest_train_loss &&
      val_loss >= s.best_val_loss) {
    std::snprintf(why, sizeof(why),
                  "training loss %.4f > %g x the lowest before it, %.4f; validation not improved",
                  train_loss, o.training_divergence_factor, s.lowest_train_loss);
    return why;
  }
  return "";
}

std::string RollBack(CalibNet& net, torch::optim::Adam& adam, const fs::path& dir,
                     const StageContext& c, const std::string& why, EpochState* state) {
  // Before any improvement, back to the weights the stage started from.
  const bool to_start = state->best_epoch == 0;
  LoadCheckpoint(net, (dir / (to_start ? "start.pt" : "best.pt")).string());
  net->to(c.device);
  net->SetCompute(c.o.compute);
  const bool have_optimizer = !to_start && fs::exists(dir / "best_optimizer.pt");
  if (have_optimizer) {
    LoadCheckpoint(adam, (dir / "best_optimizer.pt").string());
  } else {
    adam.state().clear();  // Adam starts its moments afresh
  }
  state->lr *= c.o.lr_factor;
  state->bad_for_lr = 0;
  SetLearningRate(adam, state->lr);
  char line[400];
  std::snprintf(line, sizeof(line),
                "epoch %d diverged (%s): back to %s weights and %s, learning rate %.2g",
                state->epoch, why.c_str(),
                to_start ? "the stage's starting"
                         : ("epoch " + std::to_string(state->best_epoch) + "'s").c_str(),
                have_optimizer ? "optimiser state" : "a fresh optimiser", state->lr);
  return line;
}

std::vector<std::string> ResumeStage(CalibNet& net, torch::optim::Adam& adam, const fs::path& dir,
                                     const StageContext& c, EpochState* state,
                                     const std::function<void(const std::string&)>& log) {
  ConfigDocument::FromFile((dir / "state.yaml").string()).Read(state);
  LoadCheckpoint(net, (dir / "last.pt").string());
  LoadCheckpoint(adam, (dir / "optimizer.pt").string());
  net->to(c.device);
  net->SetCompute(c.o.compute);
  std::vector<std::string> rows = CompletedLogRows(dir / "log.csv", state->epoch);
  log("resuming after epoch " + std::to_string(state->epoch));
  if (rows.empty()) return rows;
  const CsvTable t = CsvTable::Read((dir / "log.csv").string());
  const std::size_t last = rows.size() - 1;
  for (std::size_t r = 0; r < last; ++r)
    state->lowest_train_loss =
        std::min(state->lowest_train_loss, t.Number(r, t.Column("train_loss")));
  const std::string why = Divergence(c.o, *state, t.Number(last, t.Column("val_loss")),
                                     t.Number(last, t.Column("train_loss")));
  state->lowest_train_loss =
      std::min(state->lowest_train_loss, t.Number(last, t.Column("train_loss")));
  if (!why.empty() && !state->last_epoch_taken_back) {
    log(RollBack(net, adam, dir, c, why, state));
    state->last_epoch_taken_back = true;
  }
  return rows;
}

namespace {

const char kPartialFile[] = "partial.yaml";

// The stage folder's checkpoint files inside epochs other than `keep`'s.
void RemovePartialFiles(const fs::path& dir, const std::string& keep) {
  if (!fs::is_directory(dir)) return;
  std::vector<fs::path> stale;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("partial-", 0) == 0 && (keep.empty() || name.rfind(keep, 0) != 0))
      stale.push_back(entry.path());
  }
  for (const fs::path& p : stale) fs::remove(p);
}

}  // namespace

torch::Tensor CpuRandomState() {
  at::Generator g = at::detail::getDefaultCPUGenerator();
  std::lock_guard<std::mutex> lock(g.mutex());
  return g.get_state();
}

void SetCpuRandomState(const torch::Tensor& state) {
  at::Generator g = at::detail::getDefaultCPUGenerator();
  std::lock_guard<std::mutex> lock(g.mutex());
  g.set_state(state);
}

void SavePartialEpoch(CalibNet& net, torch::optim::Adam& adam, const fs::path& dir,
                      PartialEpoch p) {
  // Named by the place, so that the files partial.yaml names are never half overwritten.
  p.files = "partial-" + std::to_string(p.epoch) + "-" + std::to_string(p.samples_done) + "-";
  SaveAtomically(net, dir / (p.files + "weights.pt"));
  SaveAtomically(adam, dir / (p.files + "optimizer.pt"));
  torch::Tensor rng = CpuRandomState();
  SaveAtomically(rng, dir / (p.files + "rng.pt"));
  WriteFileAtomically((dir / kPartialFile).string(), ToYaml(p));
  RemovePartialFiles(dir, p.files);
}

std::optional<PartialEpoch> LoadPartialEpoch(CalibNet& net, torch::optim::Adam& adam,
                                             const fs::path& dir, int epoch,
                                             torch::Tensor* rng_state) {
  const fs::path file = dir / kPartialFile;
  if (!fs::exists(file)) return std::nullopt;
  PartialEpoch p;
  ConfigDocument::FromFile(file.string()).Read(&p);
  if (p.epoch != epoch || p.files.rfind("partial-", 0) != 0 || p.samples_done <= 0) {
    RemovePartialEpoch(dir);
    return std::nullopt;
  }
  LoadCheckpoint(net, (dir / (p.files + "weights.pt")).string());
  LoadCheckpoint(adam, (dir / (p.files + "optimizer.pt")).string());
  try {
    torch::load(*rng_state, (dir / (p.files + "rng.pt")).string());
  } catch (const std::exception& e) {
    throw Error((dir / (p.files + "rng.pt")).string() + ": not a random state (" +
                std::string(e.what()).substr(0, 200) +
                "); remove partial.yaml to redo that epoch from its start");
  }
  return p;
}

void RemovePartialEpoch(const fs::path& dir) {
  fs::remove(dir / kPartialFile);
  RemovePartialFiles(dir, "");
}

}  // namespace radcam::train
