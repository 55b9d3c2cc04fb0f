#pragma once

// How the network computes, not what: every setting runs the same function (bf16 within its
// rounding) and loads the same checkpoints, so a model trained under one runs under any other.
// No torch here: the options live in train.yaml beside the training options.

#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace radcam::train {

enum class Precision {
  kFloat32,   // everything in fp32
  kBFloat16,  // convolutions and linear layers in bf16 (CPU autocast, oneDNN's bf16 / AMX
              // kernels), batch-norm statistics, weights, optimiser and loss in fp32
};
const std::vector<std::pair<Precision, std::string_view>>& EnumNames(Precision);

struct ComputeOptions {
  // Channels-last (NHWC) activations, oneDNN's grouped convolution for the depthwise layers and
  // batch norm + ReLU6 in one fused pass (training) or folded into the convolutions (inference).
  // false: NCHW, the nine-tap depthwise loop and separate BatchNorm2d and Hardtanh modules, the
  // paths radcam ran before; kept as the reference the fast paths are tested against.
  bool fast_paths = true;
  Precision precision = Precision::kFloat32;

  template <class A>
  void Serialize(A* a) {
    a->Visit("fast_paths", &fast_paths);
    a->Visit("precision", &precision);
  }
  // Messages name "compute.KEY" and the value.
  bool IsValid(std::string* why) const;
};

}  // namespace radcam::train
