// Torch-free, so the config fuzzer (fuzz/train_config_fuzzer.cc) links it without libtorch.
#include "radcam/train/compute.h"

namespace radcam::train {

bool ComputeOptions::IsValid(std::string* why) const {
  if (precision == Precision::kBFloat16 && !fast_paths) {
    if (why)
      *why =
          "compute.precision bf16 needs compute.fast_paths true (ATen has no bf16 ReLU6 backward)";
    return false;
  }
  return true;
}

const std::vector<std::pair<Precision, std::string_view>>& EnumNames(Precision) {
  static const std::vector<std::pair<Precision, std::string_view>> names = {
      {Precision::kFloat32, "fp32"}, {Precision::kBFloat16, "bf16"}};
  return names;
}

}  // namespace radcam::train
