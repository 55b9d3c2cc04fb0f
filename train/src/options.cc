// The training options' enum names: torch-free, so the config fuzzer
// (fuzz/train_config_fuzzer.cc) links them without libtorch.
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

}  // namespace radcam::train
