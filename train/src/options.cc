// The training options: their enum names, checks and loading. Torch-free, so that the config
// fuzzer (fuzz/train_config_fuzzer.cc) reaches the same checks as `radcam train`.
#include <cmath>

#include "radcam/core/config.h"
#include "radcam/core/format.h"
#include "radcam/train/trainer.h"

namespace radcam::train {

const std::vector<std::pair<LossFunction, std::string_view>>& EnumNames(LossFunction) {
  static const std::vector<std::pair<LossFunction, std::string_view>> names = {
      {LossFunction::kEuclidean, "euclidean"}, {LossFunction::kGeodesic, "geodesic"}};
  return names;
}

const std::vector<std::pair<Device, std::string_view>>& EnumNames(Device) {
  static const std::vector<std::pair<Device, std::string_view>> names = {{Device::kCpu, "cpu"},
                                                                         {Device::kCuda, "cuda"}};
  return names;
}

const std::vector<std::pair<Stage, std::string_view>>& EnumNames(Stage) {
  static const std::vector<std::pair<Stage, std::string_view>> names = {
      {Stage::kCoarse, "coarse"}, {Stage::kFine, "fine"}, {Stage::kCascade, "cascade"}};
  return names;
}

const std::vector<std::pair<StopReason, std::string_view>>& EnumNames(StopReason) {
  static const std::vector<std::pair<StopReason, std::string_view>> names = {
      {StopReason::kEpochs, "epochs"},
      {StopReason::kEarlyStop, "early stop"},
      {StopReason::kBudget, "budget"}};
  return names;
}

std::string StageName(int index) {
  return index == 0 ? "coarse" : index == 1 ? "fine" : "fine" + std::to_string(index);
}

bool TrainOptions::IsValid(std::string* why) const {
  const Validator v("train.");
  Validate(v);
  return v.Report(why);
}

void TrainOptions::Validate(const Validator& v) const {
  if (epochs < 1) return v.Fail("epochs", " must be >= 1, got " + std::to_string(epochs));
  if (batch_size < 1)
    return v.Fail("batch_size", " must be >= 1, got " + std::to_string(batch_size));
  if (!(learning_rate > 0) || !std::isfinite(learning_rate))
    return v.Fail("learning_rate", " must be > 0, got " + FormatNumber(learning_rate));
  if (!(lr_factor > 0 && lr_factor <= 1))
    return v.Fail("lr_factor", " must be in (0, 1], got " + FormatNumber(lr_factor));
  if (lr_patience_epochs < 1)
    return v.Fail("lr_patience_epochs", " must be >= 1, got " + std::to_string(lr_patience_epochs));
  if (early_stop_epochs < 1)
    return v.Fail("early_stop_epochs", " must be >= 1, got " + std::to_string(early_stop_epochs));
  if (!(divergence_factor == 0 || divergence_factor > 1) || !std::isfinite(divergence_factor))
    return v.Fail("divergence_factor",
                  " must be 0 (off) or > 1, got " + FormatNumber(divergence_factor));
  if (!(training_divergence_factor == 0 || training_divergence_factor > 1) ||
      !std::isfinite(training_divergence_factor))
    return v.Fail("training_divergence_factor",
                  " must be 0 (off) or > 1, got " + FormatNumber(training_divergence_factor));
  if (!(geodesic_alpha >= 0))
    return v.Fail("geodesic_alpha", " must be >= 0, got " + FormatNumber(geodesic_alpha));
  if (loss_axis_weights.size() != 3)
    return v.Fail("loss_axis_weights", " must be [tilt, pan, roll], got " +
                                           std::to_string(loss_axis_weights.size()) + " values");
  for (double w : loss_axis_weights) {
    if (!(w > 0) || !std::isfinite(w))
      return v.Fail("loss_axis_weights", " must be > 0, got " + FormatNumber(w));
  }
  if (loss == LossFunction::kGeodesic &&
      (loss_axis_weights[0] != 1 || loss_axis_weights[1] != 1 || loss_axis_weights[2] != 1))
    return v.Fail("loss_axis_weights", " apply to the euclidean loss only");
  if (!(dropout >= 0 && dropout < 1))
    return v.Fail("dropout", " must be in [0, 1), got " + FormatNumber(dropout));
  if (fine_stages < 1 || fine_stages > 3)
    return v.Fail("fine_stages", " must be in [1, 3], got " + std::to_string(fine_stages));
  if (!(stage_budget_minutes >= 0) || !std::isfinite(stage_budget_minutes))
    return v.Fail("stage_budget_minutes",
                  " must be >= 0 (0: no budget), got " + FormatNumber(stage_budget_minutes));
  if (!(progress_interval_s >= 0) || !std::isfinite(progress_interval_s))
    return v.Fail("progress_interval_s",
                  " must be >= 0 (0: no progress lines), got " + FormatNumber(progress_interval_s));
  if (!(checkpoint_minutes >= 0) || !std::isfinite(checkpoint_minutes))
    return v.Fail("checkpoint_minutes", " must be >= 0 (0: at the end of each epoch only), got " +
                                            FormatNumber(checkpoint_minutes));
  if (freeze_rgb_after_epochs < 0)
    return v.Fail("freeze_rgb_after_epochs",
                  " must be >= 0 (0: never), got " + std::to_string(freeze_rgb_after_epochs));
  if (camera_turn_deg.size() != 3)
    return v.Fail("camera_turn_deg", " must be [tilt, pan, roll], got " +
                                         std::to_string(camera_turn_deg.size()) + " values");
  for (double a : camera_turn_deg) {
    if (!(a >= 0 && a <= 20))
      return v.Fail("camera_turn_deg", " must be in [0, 20] degrees, got " + FormatNumber(a));
  }
  if (!(detection_dropout >= 0 && detection_dropout < 1))
    return v.Fail("detection_dropout", " must be in [0, 1) (the largest share dropped), got " +
                                           FormatNumber(detection_dropout));
  if (samples_per_frame < 1)
    return v.Fail("samples_per_frame", " must be >= 1, got " + std::to_string(samples_per_frame));
  if (threads < 0) return v.Fail("threads", " must be >= 0, got " + std::to_string(threads));
  if (loader_threads < 0 || loader_threads > 64)
    return v.Fail("loader_threads", " must be in [0, 64], got " + std::to_string(loader_threads));
  compute.Validate(v.Scope("compute"));
  sample.Validate(v.Scope("sample"));
}

TrainOptions LoadTrainOptions(const std::string& path, const std::vector<std::string>& overrides) {
  ConfigDocument doc = path.empty() ? ConfigDocument::FromString("{}", "the training defaults")
                                    : ConfigDocument::FromFile(path);
  for (const std::string& assignment : overrides) doc.Override(assignment);
  TrainOptions o;
  doc.Read(&o);
  const Validator v;  // file keys: "sample.width_px", not "train.sample.width_px"
  o.Validate(v);
  if (!v.ok()) doc.ThrowInvalid(v);
  return o;
}

}  // namespace radcam::train
